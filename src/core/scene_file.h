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
    SceneError(const std::string& file, int line, const std::string& field,
               const std::string& message)
        : std::runtime_error(format(file, line, field, message)),
          line_(line), field_(field) {}
    int line() const { return line_; }
    const std::string& field() const { return field_; }

private:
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
