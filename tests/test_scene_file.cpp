// Scene files: the lecture's scenes load exactly, and every kind of bad input
// gets one message "file:line: field: what is wrong".
#include <doctest/doctest.h>

#include <string>

#include "core/scene_file.h"
#include "support/test_scenes.h"

using namespace edubpt;

namespace {

// A small valid scene; each test breaks one thing in it.
const std::string kValid = R"(# comment
[camera]
resolution = [64, 48]
sensor_center = [50, 40.8, 220]
direction = [0, 0, -1]
up = [0, 1, 0]
sensor_height = 30
sensor_to_lens = 30
lens_to_object_plane = 140
lens_radius = 5
sensitivity = 28

[render]
seed = 3

[[sphere]]
radius = 7.5
center = [50, 72.5, 81.6]
emission = [16, 16, 16]
material = "diffuse"

[[sphere]]
radius = 16.5
center = [77, 16.5, 78]
reflectance = [0.99, 0.99, 0.99]
material = "glass"
ior = 1.5
)";

// The valid scene with the first `from` replaced by `to`.
std::string valid_with(const std::string& from, const std::string& to) {
    return testing::SceneText(kValid, "the test scene").replace(from, to).text();
}

// Parse `text` and expect one error at `line` about `field` containing `words`.
void expect_error(const std::string& text, int line, const std::string& field, const std::string& words) {
    try {
        parse_scene(text, "bad.toml");
        FAIL("no error for field " << field);
    } catch (const SceneError& e) {
        const std::string message = e.what();
        CHECK_MESSAGE(e.line() == line, message);
        CHECK_MESSAGE(e.field() == field, message);
        CHECK_MESSAGE(message.find(words) != std::string::npos, message);
        CHECK_MESSAGE(message.rfind("bad.toml:" + std::to_string(line) + ": " + field + ": ", 0) == 0, message);
        CHECK(message.find('\n') == std::string::npos);
    }
}

}  // namespace

TEST_CASE("the lecture's Cornell box is read with its numbers") {
    const Scene s = load_scene("scenes/cornell.toml");
    CHECK(s.camera.width == 640);
    CHECK(s.camera.height == 480);
    CHECK(s.camera.sensor_center == Vec3{50, 40.8, 220});
    CHECK(s.camera.lens_radius == 5);
    CHECK(s.camera.sensor_to_lens == 30);
    CHECK(s.camera.lens_to_object_plane == 140);
    CHECK(s.camera.sensitivity == 28);
    REQUIRE(s.spheres.size() == 10);
    CHECK(s.spheres[0].emission == Vec3{16, 16, 16});
    CHECK(s.spheres[1].center == Vec3{1e5 + 1, 40.8, 81.6});
    CHECK(s.spheres[2].center == Vec3{-1e5 + 99, 40.8, 81.6});
    CHECK(s.spheres[4].center == Vec3{50, 40.8, -1e5 + 250});
    CHECK(s.spheres[6].center == Vec3{50, -1e5 + 81.6, 81.6});
    CHECK(s.spheres[8].material == Material::Mirror);
    CHECK(s.spheres[9].material == Material::Glass);
    CHECK(s.spheres[9].ior == 1.5);
    CHECK(s.emitters == std::vector<int>{0});
    CHECK(s.has_specular);
    CHECK_FALSE(s.spheres[0].emits_inward);  // the camera is outside the light
}

TEST_CASE("the variants differ from the Cornell box where the lecture says") {
    const Scene pin = load_scene("scenes/cornell-pinhole.toml");
    CHECK(pin.camera.lens_radius == 0);
    const Scene glass = load_scene("scenes/small-light-glass.toml");
    REQUIRE(glass.spheres.size() == 9);
    CHECK(glass.spheres[0].radius == 0.5);
    CHECK(glass.spheres[0].center == Vec3{50, 78, 78});
    CHECK(glass.spheres[0].emission == Vec3{256, 256, 256});
    bool green = false, glass_ball = false;
    for (const Sphere& sp : glass.spheres) {
        CHECK(sp.material != Material::Mirror);
        green |= sp.radius == 16 && sp.center == Vec3{30, 16, 40};
        glass_ball |= sp.material == Material::Glass && sp.radius == 20 && sp.center == Vec3{50, 50, 78};
    }
    CHECK(green);
    CHECK(glass_ball);
}

TEST_CASE("the valid test scene parses") {
    const Scene s = parse_scene(kValid, "ok.toml");
    CHECK(s.spheres.size() == 2);
    CHECK(s.render.seed == 3);
    CHECK(s.render.sampler == Sampler::Independent);
    CHECK(parse_scene(valid_with("seed = 3", "seed = 3\nsampler = \"sobol\""), "ok.toml").render.sampler ==
          Sampler::Sobol);
}

TEST_CASE("render.sampler: independent or sobol, one line naming the file, line and field") {
    expect_error(valid_with("seed = 3", "seed = 3\nsampler = \"halton\""), 15, "render.sampler",
                 "expected \"independent\" or \"sobol\"");
    expect_error(valid_with("seed = 3", "seed = 3\nsampler = 1"), 15, "render.sampler", "expected a string");
}

TEST_CASE("unreadable file") {
    try {
        load_scene("scenes/does-not-exist.toml");
        FAIL("no error");
    } catch (const SceneError& e) {
        CHECK(std::string(e.what()).rfind("scenes/does-not-exist.toml: file: cannot be read", 0) == 0);
    }
}

TEST_CASE("syntax error") {
    expect_error(valid_with("seed = 3", "seed = = 3"), 14, "syntax", "");
}

TEST_CASE("unknown key") {
    expect_error(valid_with("seed = 3", "sed = 3"), 14, "render.sed", "unknown key");
    expect_error(valid_with("lens_radius = 5", "lens_raduis = 5"), 10, "camera.lens_raduis", "unknown key");
    expect_error("[cameras]\n" + kValid, 1, "cameras", "unknown key");
}

TEST_CASE("missing field") {
    expect_error(valid_with("sensitivity = 28\n", ""), 2, "camera.sensitivity", "missing field");
    expect_error(valid_with("radius = 7.5\n", ""), 16, "sphere[0].radius", "missing field");
    expect_error(valid_with("[camera]", "[cam]"), 2, "cam", "unknown key");
}

TEST_CASE("wrong type") {
    expect_error(valid_with("lens_radius = 5", "lens_radius = \"5\""), 10, "camera.lens_radius",
                 "expected a number, found a string");
    expect_error(valid_with("center = [50, 72.5, 81.6]", "center = [50, 72.5]"), 18, "sphere[0].center",
                 "expected an array of 3 numbers");
    expect_error(valid_with("resolution = [64, 48]", "resolution = [64.5, 48]"), 3,
                 "camera.resolution[0]", "expected an integer");
    expect_error(valid_with("material = \"diffuse\"", "material = 1"), 20, "sphere[0].material",
                 "expected a string");
}

TEST_CASE("values out of range") {
    expect_error(valid_with("radius = 7.5", "radius = -7.5"), 17, "sphere[0].radius", "must be in [1e-06, 1e+09]");
    expect_error(valid_with("ior = 1.5", "ior = 0"), 27, "sphere[1].ior", "must be in [0.1, 10]");
    expect_error(valid_with("ior = 1.5", "ior = -1.5"), 27, "sphere[1].ior", "must be in [0.1, 10]");
    expect_error(valid_with("resolution = [64, 48]", "resolution = [0, 48]"), 3, "camera.resolution",
                 "must be in 1..");
    expect_error(valid_with("lens_radius = 5", "lens_radius = -1"), 10, "camera.lens_radius", ">= 0");
    expect_error(valid_with("reflectance = [0.99, 0.99, 0.99]", "reflectance = [0.99, 1.5, 0.99]"), 25,
                 "sphere[1].reflectance", "[0, 1]");
    expect_error(valid_with("sensor_to_lens = 30", "sensor_to_lens = nan"), 8, "camera.sensor_to_lens",
                 "finite");
    expect_error(valid_with("material = \"glass\"", "material = \"metal\""), 26, "sphere[1].material",
                 "unknown material");
}

TEST_CASE("a camera looking nowhere") {
    expect_error(valid_with("direction = [0, 0, -1]", "direction = [0, 0, 0]"), 5, "camera.direction",
                 "zero direction");
    expect_error(valid_with("up = [0, 1, 0]", "up = [0, 0, 2]"), 6, "camera.up", "parallel");
}

TEST_CASE("no emitter") {
    expect_error(valid_with("emission = [16, 16, 16]", "emission = [0, 0, 0]"), 16, "sphere",
                 "no sphere emits light");
}

TEST_CASE("paths that never end") {
    expect_error(valid_with("seed = 3", "seed = 3\nrussian_roulette = false"), 13,
                 "render.max_path_length", "must be set");
}
