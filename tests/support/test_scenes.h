// Scenes for the tests, made one way: the project's scene files with a few values
// changed (a smaller resolution, a broken value), as TOML text, written to a file,
// or parsed as the programs parse it.
#pragma once
#include <filesystem>
#include <string>

#include "core/scene_file.h"

namespace edubpt::testing {

class SceneText {
public:
    // A scene file of the project, by its path from the top of the repository.
    static SceneText file(const std::string& path);
    // Any text (a mutated scene, say); `name` is what errors call it.
    explicit SceneText(std::string text, std::string name = "test.toml");

    // The first `from` replaced by `to` (a test fails if `from` is not there).
    SceneText& replace(const std::string& from, const std::string& to);
    // camera.resolution set to [width, height].
    SceneText& resolution(int width, int height);

    const std::string& text() const { return text_; }
    // The text written to `path` (whole, even for a reader at the same moment); returns `path`.
    std::filesystem::path write(const std::filesystem::path& path) const;
    // The text parsed as a scene file (and prepared).
    Scene scene() const;

private:
    std::string text_, name_;
};

// A scene file at a smaller resolution (same sensor, fewer pixels): fast tests.
Scene small_scene(const std::string& file, int width, int height);

// The camera inside a closed diffuse sphere that emits 0.5 and reflects 0.5, and
// optionally inside a glass ball as well, through which it sees eta^2 = 2.25 times the
// radiance Le / (1 - rho) = 1.
Scene furnace_scene(double lens_radius, bool glass);

// The Cornell box with its mirror and glass balls made diffuse: every path then
// has a diffuse vertex before the lens, so t = 1 can make it too.
Scene diffuse_cornell(int width, int height);

// The whole of a file, as bytes.
std::string read_text(const std::filesystem::path& path);
// A fresh, empty directory for one case, in the system's temporary directory:
// edubpt-PROGRAM-NAME-PID (the process id keeps parallel runs apart).
std::filesystem::path scratch_dir(const std::string& program, const std::string& name);

}  // namespace edubpt::testing
