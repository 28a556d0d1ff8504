// Reading scene files (TOML; see scenes/cornell.toml for every field).
// Any problem is reported as one SceneError "file:line: field: what is wrong".
#pragma once
#include <stdexcept>
#include <string>

#include "core/render_rules.h"
#include "core/scene.h"

namespace edubpt {

class SceneError : public std::runtime_error {
public:
    // The field and the message are made printable: a key of the file may hold
    // anything (NUL, escape sequences, 100 KB).
    SceneError(const std::string& file, int line, const std::string& field,
               const std::string& message)
        : std::runtime_error(format(file, line, printable(field, kMaxFieldChars), printable(message, kMaxMessageChars))),
          line_(line), field_(printable(field, kMaxFieldChars)) {}
    int line() const { return line_; }
    const std::string& field() const { return field_; }

private:
    static constexpr std::size_t kMaxFieldChars = 120, kMaxMessageChars = 400;
    // `text` with control characters as \xHH, cut to `max` characters (then "...").
    static std::string printable(const std::string& text, std::size_t max) {
        static const char* const hex = "0123456789abcdef";
        std::string s;
        for (const char ch : text) {
            if (s.size() >= max) {
                s += "...";
                break;
            }
            const auto c = static_cast<unsigned char>(ch);
            if (c < 0x20 || c == 0x7f) {
                s += "\\x";
                s += hex[c >> 4];
                s += hex[c & 15];
            } else {
                s += ch;
            }
        }
        return s;
    }
    // "file:line: field: message", or "file: field: message" for line 0; appended
    // piece by piece (GCC 12 warns, -Wrestrict, on "literal" + std::string&&).
    static std::string format(const std::string& file, int line, const std::string& field, const std::string& message) {
        std::string s = file;
        if (line > 0) {
            s += ':';
            s += std::to_string(line);
        }
        s += ": ";
        s += field;
        s += ": ";
        s += message;
        return s;
    }
    int line_;
    std::string field_;
};

// The largest scene file read: anything longer is not a scene (/dev/zero, a video).
constexpr std::size_t kMaxSceneFileBytes = 1 << 20;

// Load and validate a scene file. Line 0 in an error means the file as a whole
// (the message then has no line: "file: field: message").
Scene load_scene(const std::string& path);
// The same for scene text held in memory; `name` is used in messages.
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace edubpt
