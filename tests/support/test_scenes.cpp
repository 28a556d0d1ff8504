#include "support/test_scenes.h"

#include <doctest/doctest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

namespace edubpt::testing {

SceneText SceneText::file(const std::string& path) {
    const std::filesystem::path full = std::filesystem::path(EDUBPT_SOURCE_DIR) / path;
    REQUIRE_MESSAGE(std::filesystem::is_regular_file(full), full.string() << ": no such scene file");
    return SceneText(read_text(full), path);
}

SceneText::SceneText(std::string text, std::string name) : text_(std::move(text)), name_(std::move(name)) {}

SceneText& SceneText::replace(const std::string& from, const std::string& to) {
    const auto at = text_.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, name_ << " lacks: " << from);
    text_.replace(at, from.size(), to);
    return *this;
}

SceneText& SceneText::resolution(int width, int height) {
    static const std::regex line(R"(resolution = \[\d+, \d+\])");
    std::smatch found;
    REQUIRE_MESSAGE(std::regex_search(text_, found, line), name_ << " has no line resolution = [W, H]");
    return replace(found.str(), "resolution = [" + std::to_string(width) + ", " + std::to_string(height) + "]");
}

// Written beside `path` and renamed onto it: a test program running at the same time
// that reads `path` (the viewer's tests share one small scene) sees a whole file.
std::filesystem::path SceneText::write(const std::filesystem::path& path) const {
    std::filesystem::path part = path;
    part += ".writing-" + std::to_string(::getpid());
    std::ofstream(part, std::ios::binary) << text_;
    std::filesystem::rename(part, path);
    return path;
}

Scene SceneText::scene() const { return parse_scene(text_, name_); }

Scene small_scene(const std::string& file, int width, int height) {
    return SceneText::file(file).resolution(width, height).scene();
}

Scene furnace_scene(double lens_radius, bool glass) {
    Scene s = load_scene("scenes/cornell.toml");
    s.camera.width = 16;
    s.camera.height = 12;
    s.camera.lens_radius = lens_radius;
    Sphere room;
    room.radius = 80;
    room.center = s.camera.sensor_center + Vec3{3, -2, -40};
    room.emission = Vec3(0.5);
    room.reflectance = Vec3(0.5);
    s.spheres = {room};
    if (glass) {
        Sphere g;
        g.radius = 60;
        g.center = s.camera.sensor_center + Vec3{0, 0, -30};
        g.material = Material::Glass;
        g.reflectance = Vec3(1.0);
        s.spheres.push_back(g);
    }
    s.prepare();
    return s;
}

Scene diffuse_cornell(int width, int height) {
    Scene s = small_scene("scenes/cornell.toml", width, height);
    for (Sphere& sp : s.spheres)
        if (sp.is_specular()) {
            sp.material = Material::Diffuse;
            sp.reflectance = Vec3(0.6);
        }
    s.prepare();
    return s;
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::filesystem::path scratch_dir(const std::string& program, const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("edubpt-" + program + "-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace edubpt::testing
