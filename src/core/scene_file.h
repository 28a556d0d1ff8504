// Reading scene files (TOML; see scenes/cornell.toml for every field).
// Any problem is reported as one SceneError "file:line: field: what is wrong".
#pragma once
#include <stdexcept>
#include <string>

#include "core/scene.h"

namespace edubpt {

class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& file, int line, const std::string& field,
               const std::string& message)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " + field + ": " + message),
          line_(line), field_(field) {}
    int line() const { return line_; }
    const std::string& field() const { return field_; }

private:
    int line_;
    std::string field_;
};

// Load and validate a scene file. Line 0 in an error means the file as a whole.
Scene load_scene(const std::string& path);
// The same for scene text held in memory; `name` is used in messages.
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace edubpt
