// The progressive viewer (chapter 08), tested through its headless twin
// build/edubpt-viewer-headless: what it draws, that its image is the command
// line's, and that a click on the image (scripted, through ImGui's mouse input)
// fills the pixel table with the per-strategy images' numbers. Its render session
// is driven in-process too, for its images in double precision.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <stb/stb_image.h>

#include "app/algorithms.h"
#include "core/image.h"
#include "support/process.h"
#include "support/test_scenes.h"
#ifdef EDUBPT_VIEWER_SESSION  // viewer/CMakeLists.txt links the session library
#include "convergence/convergence.h"
#include "core/scene_file.h"
#include "viewer/session.h"
#endif

using namespace edubpt;
namespace fs = std::filesystem;

namespace {

const fs::path kWork = fs::path(EDUBPT_BINARY_DIR) / "test-viewer";

std::string algo() { return find_algorithm("bdpt") ? "bdpt" : "pt"; }
bool has_grid() { return algo() == "bdpt"; }

// The Cornell box at 96 x 72 pixels: a few passes take well under a second.
fs::path small_scene() {
    fs::create_directories(kWork);
    return testing::SceneText::file("scenes/cornell.toml").resolution(96, 72).write(kWork / "cornell-small.toml");
}

// Run `program` with `args` (words separated by spaces): its exit status (-1 if it
// did not exit); what it wrote to stderr goes to `err` if given.
int run(const std::string& program, const std::string& args, std::string* err = nullptr) {
    const testing::ProcessResult r = testing::run_process(program, testing::words(args));
    if (err) *err = r.err;
    if (r.status != 0) MESSAGE("exit status " << r.status << ": " << program << " " << args << "\n" << r.err);
    return r.status;
}

const fs::path kHeadless = fs::path(EDUBPT_BINARY_DIR) / "edubpt-viewer-headless";
int run_headless(const std::string& args, std::string* err = nullptr) {
    return run(kHeadless.string(), "--fps 30 " + args, err);
}
int run_cli(const std::string& args) { return run(testing::kEdubpt, args); }
// Configured with -DEDUBPT_VIEWER=OFF there is no viewer to test.
bool no_viewer() {
    if (fs::exists(kHeadless)) return false;
    MESSAGE("skipped: " << kHeadless << " was not built (EDUBPT_VIEWER=OFF?)");
    return true;
}

struct Png {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    const unsigned char* at(int x, int y) const { return &rgb[(size_t(y) * w + x) * 3]; }
};

Png read_png(const fs::path& path) {
    Png p;
    int n = 0;
    unsigned char* data = stbi_load(path.string().c_str(), &p.w, &p.h, &n, 3);
    REQUIRE_MESSAGE(data != nullptr, "cannot read " << path);
    p.rgb.assign(data, data + size_t(p.w) * p.h * 3);
    stbi_image_free(data);
    return p;
}

// The numbers after `"key": [` in the layout's JSON.
std::vector<double> json_array(const std::string& json, const std::string& key, size_t from = 0) {
    const auto k = json.find("\"" + key + "\": [", from);
    REQUIRE_MESSAGE(k != std::string::npos, "no " << key << " in the layout");
    std::vector<double> v;
    std::istringstream in(json.substr(json.find('[', k) + 1, json.find(']', k) - json.find('[', k) - 1));
    std::string item;
    while (std::getline(in, item, ',')) v.push_back(std::stod(item));
    return v;
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Spread of the grey levels in a screen region: a blank panel has none.
double region_stddev(const Png& png, int x0, int y0, int w, int h) {
    double sum = 0, sq = 0;
    int n = 0;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const unsigned char* c = png.at(x, y);
            const double g = (c[0] + c[1] + c[2]) / 3.0;
            sum += g;
            sq += g * g;
            ++n;
        }
    const double m = sum / n;
    return std::sqrt(std::max(0.0, sq / n - m * m));
}

// How many pixel values of two images (of one size) differ by more than `relative`.
int values_apart(const Image& a, const Image& b, double relative) {
    REQUIRE(a.pixels.size() == b.pixels.size());
    int apart = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[i][c], y = b.pixels[i][c];
            if (!(std::abs(x - y) <= relative * std::max(std::abs(x), std::abs(y)))) ++apart;
        }
    return apart;
}

#ifdef EDUBPT_VIEWER_SESSION
// The viewer's render session, in-process: its running image after `passes` passes.
Image session_image(const Scene& scene, viewer::RenderSettings settings, std::int64_t passes) {
    viewer::Session session(scene);
    settings.target_passes = passes;
    session.start(settings);
    REQUIRE(session.wait_until_done(300));
    const auto snap = session.snapshot();
    REQUIRE(snap->error.empty());
    REQUIRE(snap->passes == passes);
    return snap->mean;
}
#endif

}  // namespace

TEST_CASE("the headless viewer draws the image and the strategy grid, and its image is the command line's" * doctest::test_suite("slow")) {
    if (no_viewer()) return;
    const fs::path scene = small_scene();
    const fs::path dir = kWork / "screenshot";
    fs::create_directories(dir);
    const int spp = 4;
    const std::string common = " --spp " + std::to_string(spp) + " --seed 7 --algo " + algo();
    REQUIRE(run_headless(scene.string() + common + " --width 1000 --height 620 --zoom 1 -q" +
                " --screenshot " + (dir / "shot.png").string() + " --dump-layout " + (dir / "layout.json").string() +
                " --save-image " + (dir / "viewer.pfm").string()) == 0);
    REQUIRE(run_cli("render " + scene.string() + " --spp " + std::to_string(spp) + " --seed 7 --algo " + algo() +
                    " -q -o " + (dir / "cli.png").string() + " -o " + (dir / "cli.pfm").string()) == 0);

    const Png shot = read_png(dir / "shot.png");
    CHECK(shot.w == 1000);
    CHECK(shot.h == 620);
    const std::string layout = read_text(dir / "layout.json");
    const auto img = json_array(layout, "main_image");
    REQUIRE(img.size() == 4);

    SUBCASE("the main image sits where the layout says, and equals the command line's PNG") {
        const Png cli = read_png(dir / "cli.png");
        REQUIRE(img[2] == doctest::Approx(cli.w));
        REQUIRE(img[3] == doctest::Approx(cli.h));
        const int x0 = int(img[0]), y0 = int(img[1]);
        CHECK(region_stddev(shot, x0, y0, cli.w, cli.h) > 5);
        int worst = 0;
        for (int y = 0; y < cli.h; ++y)
            for (int x = 0; x < cli.w; ++x)
                for (int c = 0; c < 3; ++c)
                    worst = std::max(worst, std::abs(int(shot.at(x0 + x, y0 + y)[c]) - int(cli.at(x, y)[c])));
        CHECK(worst == 0);
    }
    SUBCASE("the progressive image equals one run of the same passes, number for number") {
        const Image a = read_image((dir / "viewer.pfm").string()), b = read_image((dir / "cli.pfm").string());
        REQUIRE(a.pixels.size() == b.pixels.size());
        double worst = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a.pixels[i][c] - b.pixels[i][c]));
        CHECK(worst == 0);
    }
    SUBCASE("the strategy grid has tiles, laid out like Veach's figure, none of them blank") {
        if (!has_grid()) return;
        size_t at = layout.find("\"tiles\"");
        int tiles = 0, nonblank = 0;
        std::map<int, double> row_y;  // path length -> top of its row
        while ((at = layout.find("{\"s\": ", at)) != std::string::npos) {
            const int s = std::stoi(layout.substr(at + 6));
            const int t = std::stoi(layout.substr(layout.find("\"t\": ", at) + 5));
            const auto r = json_array(layout, "rect", at);
            ++tiles;
            const int k = s + t - 1;
            if (row_y.count(k)) CHECK(r[1] == doctest::Approx(row_y[k]));  // one row per path length
            row_y[k] = r[1];
            if (region_stddev(shot, int(r[0]), int(r[1]), int(r[2]), int(r[3])) > 1) ++nonblank;
            ++at;
        }
        CHECK(tiles >= 3 + 4 + 5);  // path lengths 1 .. 3 at least
        CHECK(nonblank >= tiles / 2);
        for (auto it = row_y.begin(); std::next(it) != row_y.end(); ++it) CHECK(it->second < std::next(it)->second);
    }
}

TEST_CASE("a click on the image fills the pixel table with the per-strategy images' numbers") {
    if (no_viewer()) return;
    if (!has_grid()) {
        MESSAGE("skipped: needs the BDPT");
        return;
    }
    const fs::path scene = small_scene();
    const fs::path dir = kWork / "click";
    fs::remove_all(dir);
    fs::create_directories(dir / "strategies");
    const int px = 60, py = 55;  // on the floor, lit directly and through the glass ball
    REQUIRE(run_headless(scene.string() + " --spp 6 --algo bdpt --width 1000 --height 620 -q" +
                " --click-pixel " + std::to_string(px) + "," + std::to_string(py) + " --dump-pixel-table " +
                (dir / "table.csv").string() + " --save-strategies " + (dir / "strategies").string() +
                " --save-image " + (dir / "image.pfm").string()) == 0);
    std::ifstream in(dir / "table.csv");
    std::string line;
    int rows = 0;
    Vec3 sum, longer, shown_image;
    bool has_image = false;
    while (std::getline(in, line)) {
        std::vector<double> v;
        std::string head = line.substr(0, line.find(','));
        std::istringstream cells(line.substr(line.find(',') + 1));
        std::string cell;
        while (std::getline(cells, cell, ',')) v.push_back(std::atof(cell.c_str()));
        if (head == "# pixel") {
            CHECK(int(v[0]) == px);
            CHECK(int(v[1]) == py);
            continue;
        }
        if (head == "# image") { shown_image = {v[0], v[1], v[2]}; has_image = true; continue; }
        if (head == "# longer") { longer = {v[0], v[1], v[2]}; continue; }
        if (head[0] == '#' || head == "s") continue;
        const int s = std::stoi(head), t = int(v[0]);
        ++rows;
        const std::string stem = "s" + std::to_string(s) + "_t" + std::to_string(t) + "_";
        const Image w = read_image((dir / "strategies" / (stem + "weighted.pfm")).string());
        const Image u = read_image((dir / "strategies" / (stem + "unweighted.pfm")).string());
        const Image m = read_image((dir / "strategies" / (stem + "weight.pfm")).string());
        for (int c = 0; c < 3; ++c) {  // PFM keeps floats: relative 1e-6
            CHECK(v[2 + c] == doctest::Approx(w.at(px, py)[c]).epsilon(1e-6));
            CHECK(v[5 + c] == doctest::Approx(u.at(px, py)[c]).epsilon(1e-6));
        }
        CHECK(v[8] == doctest::Approx(m.at(px, py)[0]).epsilon(1e-6));
        CHECK(v[8] >= 0);
        CHECK(v[8] <= 1 + 1e-12);
        sum += Vec3{v[2], v[3], v[4]};
    }
    CHECK(rows >= 3 + 4 + 5);
    REQUIRE(has_image);
    const Image image = read_image((dir / "image.pfm").string());
    for (int c = 0; c < 3; ++c) {
        CHECK(shown_image[c] == doctest::Approx(image.at(px, py)[c]).epsilon(1e-6));
        // The weighted strategies and the longer paths add up to the pixel.
        CHECK(sum[c] + longer[c] == doctest::Approx(shown_image[c]).epsilon(1e-9));
    }
    CHECK(shown_image[0] + shown_image[1] + shown_image[2] > 0);
}

TEST_CASE("clicking a tile of the grid enlarges it") {
    if (no_viewer()) return;
    if (!has_grid()) {
        MESSAGE("skipped: needs the BDPT");
        return;
    }
    const fs::path scene = small_scene();
    const fs::path dir = kWork / "tile";
    fs::create_directories(dir);
    REQUIRE(run_headless(scene.string() + " --spp 2 --algo bdpt --width 1000 --height 620 -q" +
                " --select-tile 2,2 --dump-layout " + (dir / "layout.json").string() + " --screenshot " +
                (dir / "shot.png").string()) == 0);
    const std::string layout = read_text(dir / "layout.json");
    const auto r = json_array(layout, "enlarged_tile");
    CHECK(r[2] > 100);
    CHECK(region_stddev(read_png(dir / "shot.png"), int(r[0]), int(r[1]), int(r[2]), int(r[3])) > 1);
}

TEST_CASE("for every algorithm, the viewer's progressive image is the command line's, number for number") {
    if (no_viewer()) return;
    const fs::path scene = small_scene();
    const fs::path dir = kWork / "algorithms";
    fs::create_directories(dir);
    for (const auto& a : algorithms()) {
        CAPTURE(a.name);
        const std::string v = (dir / (a.name + "-viewer.pfm")).string(), c = (dir / (a.name + "-cli.pfm")).string();
        REQUIRE(run_headless(scene.string() + " --spp 3 --seed 11 --algo " + a.name +
                    " --width 640 --height 400 -q --save-image " + v) == 0);
        REQUIRE(run_cli("render " + scene.string() + " --spp 3 --seed 11 --algo " + a.name + " -q -o " + c) == 0);
        const Image x = read_image(v), y = read_image(c);
        REQUIRE(x.pixels.size() == y.pixels.size());
        int differ = 0;
        for (size_t i = 0; i < x.pixels.size(); ++i)
            if (!(x.pixels[i] == y.pixels[i])) ++differ;
        CHECK(differ == 0);
    }
}

TEST_CASE("the lesson engine renders in the viewer: the engine's image, to a relative 1e-9" * doctest::test_suite("slow")) {
    if (no_viewer()) return;
    const fs::path scene = small_scene();
    const fs::path dir = kWork / "engine";
    fs::create_directories(dir);
    // The program takes --engine and says which code renders.
    std::map<std::string, Image> saved;
    for (const std::string engine : {"fast", "lesson"}) {
        const fs::path image = dir / (engine + ".pfm");
        std::string err;
        REQUIRE(run_headless(scene.string() + " --spp 3 --seed 5 --algo " + algo() + " --engine " + engine +
                                 " --width 640 --height 400 --save-image " + image.string(),
                             &err) == 0);
        CHECK(err.find(algo() + " (" + engine + " code)") != std::string::npos);
        saved[engine] = read_image(image.string());
    }
    CHECK(values_apart(saved["fast"], saved["lesson"], 1e-6) == 0);  // PFM keeps floats: relative 1e-6
#ifdef EDUBPT_VIEWER_SESSION
    // The session's images themselves, in doubles, for every algorithm.
    const Scene loaded = load_scene(scene.string());
    for (const auto& a : algorithms()) {
        CAPTURE(a.name);
        viewer::RenderSettings settings = viewer::Session::defaults_for(loaded);
        settings.algorithm = a.name;
        settings.seed = 5;
        const Image fast = session_image(loaded, settings, 3);
        settings.engine = Engine::Lesson;
        const Image lesson = session_image(loaded, settings, 3);
        CHECK(values_apart(fast, lesson, 1e-9) == 0);
        double sum = 0;
        for (const Vec3& v : lesson.pixels) sum += v.x + v.y + v.z;
        CHECK(sum > 0);
    }
#else
    MESSAGE("the session's double-precision images were not compared: no viewer session library");
#endif
}

TEST_CASE("against a reference, the viewer's relMSE is the convergence report's") {
#ifdef EDUBPT_VIEWER_SESSION
    const Scene scene = load_scene(small_scene().string());
    viewer::RenderSettings settings = viewer::Session::defaults_for(scene);
    settings.algorithm = "pt";
    settings.seed = 3;
    const Image reference = session_image(scene, settings, 4);  // another seed: a noisy "reference"
    settings.seed = 4;
    settings.target_passes = 2;
    viewer::Session session(scene);
    session.set_reference(reference, "reference");
    session.start(settings);
    REQUIRE(session.wait_until_done(300));
    const auto snap = session.snapshot();
    REQUIRE(snap->error_history.size() >= 1);
    const viewer::ErrorPoint& e = snap->error_history.back();
    CHECK(e.passes == 2);
    const ErrorMetrics m = measure_error(snap->mean, Image(), reference, Image());
    CHECK(e.relmse == m.rel_mse);
    CHECK(e.rmse == m.rmse);
    CHECK(e.relmse > 0);
    const Image map = relative_error_map(snap->mean, reference);
    CHECK(snap->error_map.pixels == map.pixels);
#else
    MESSAGE("skipped: no viewer session library");
#endif
}
