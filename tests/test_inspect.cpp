// Issue "See one sample": the inspection of one BDPT sample (src/bdpt/inspect.h)
// against the renderer itself. Its sample is the renderer's (the same vertices,
// the same image when every pixel's sample is added up), its drawn vertices sit
// on the pixels Camera::project maps them to, the weights of each listed path
// sum to 1, a blocked connection adds nothing and is drawn dashed, t = 0 and
// specular vertices are listed; `edubpt inspect` prints it as JSON and refuses
// bad input. Every comparison is exact up to rounding: the inspection re-runs
// the renderer's own arithmetic, no statistics are involved.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <stb/stb_image.h>

#include "app/bdpt_renderer.h"
#include "bdpt/inspect.h"
#include "bdpt/inspect_drawing.h"
#include "support/needs.h"
#include "support/process.h"
#include "support/test_scenes.h"

using namespace edubpt;
using namespace edubpt::testing;
namespace fs = std::filesystem;

namespace {

const char* const kScenes[] = {"scenes/cornell.toml", "scenes/cornell-pinhole.toml", "scenes/small-light-glass.toml"};

double rel_diff(const Vec3& a, const Vec3& b) {
    const double scale = std::max({1e-300, std::abs(a.x), std::abs(a.y), std::abs(a.z), std::abs(b.x), std::abs(b.y),
                                   std::abs(b.z)});
    return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)}) / scale;
}

// Every pixel's sample of one pass, inspected.
std::vector<SampleInspection> inspect_pass(const Scene& scene, std::int64_t pass, Heuristic h = Heuristic::Power) {
    std::vector<SampleInspection> out;
    for (int py = 0; py < scene.camera.height; ++py)
        for (int px = 0; px < scene.camera.width; ++px) out.push_back(inspect_sample(scene, {px, py, pass, h}));
    return out;
}

// A wider lens: more light subpaths cross it (t = 0), so that small tests see some.
Scene wide_lens(const char* file, int w, int h) {
    Scene s = small_scene(file, w, h);
    s.camera.lens_radius = 20;
    s.prepare();
    return s;
}

}  // namespace

TEST_CASE("the inspected sample is the renderer's: every pixel's listed additions make the lesson's image of that pass") {
    for (const char* file : kScenes) {
        for (Heuristic h : {Heuristic::Power, Heuristic::Balance}) {
            CAPTURE(file);
            CAPTURE(heuristic_name(h));
            const Scene scene = small_scene(file, 16, 12);
            const std::int64_t pass = 3;
            // The lesson renders passes 0 .. 3; passes 0 .. 2 alone: their difference is pass 3.
            BdptSettings settings;
            settings.heuristic = h;
            BdptRenderer four(scene, settings, CodePath::Lesson), three(scene, settings, CodePath::Lesson);
            four.render(pass + 1, 1);
            three.render(pass, 1);
            Image expected(scene.camera.width, scene.camera.height);
            for (std::size_t i = 0; i < expected.pixels.size(); ++i)
                expected.pixels[i] = four.image().pixels[i] * double(pass + 1) - three.image().pixels[i] * double(pass);

            Image listed(scene.camera.width, scene.camera.height);
            int contributing = 0, splatted = 0;
            for (const SampleInspection& in : inspect_pass(scene, pass, h)) {
                Vec3 own;
                std::map<std::pair<int, int>, Vec3> splats;
                for (const InspectedConnection& c : in.connections) {
                    if (c.status != ConnectionStatus::Contributes) {
                        CHECK(is_black(c.added));
                        continue;
                    }
                    ++contributing;
                    CHECK(c.weight == doctest::Approx(c.weight_under(h)).epsilon(1e-12));
                    const Vec3 expect = c.contribution * c.weight * (c.splat() ? 1.0 / (in.width * in.height) : 1.0);
                    CHECK(rel_diff(c.added, expect) < 1e-15);
                    listed.at(c.px, c.py) += c.added;
                    if (c.splat()) {
                        ++splatted;
                        splats[{c.px, c.py}] += c.added;
                    } else {
                        own += c.added;
                    }
                }
                // What the lesson returned and splatted for this sample.
                CHECK(rel_diff(own, in.own_value) < 1e-12);
                std::map<std::pair<int, int>, Vec3> got;
                for (const auto& s : in.splats) got[{s.px, s.py}] += s.value;
                CHECK(got.size() == splats.size());
                for (const auto& [pixel, v] : splats) CHECK(rel_diff(v, got[pixel]) < 1e-12);
            }
            CHECK(contributing > 100);
            CHECK(splatted > 10);
            // The pass's image from the difference of two renders: rounding of sums of
            // four values per pixel, far below 1e-9 of the image's largest value.
            double largest = 0, worst = 0;
            for (const Vec3& v : expected.pixels) largest = std::max(largest, max_component(v));
            for (std::size_t i = 0; i < expected.pixels.size(); ++i)
                worst = std::max(worst, max_component(glm::abs(listed.pixels[i] - expected.pixels[i])));
            CHECK(largest > 0);
            CHECK(worst <= 1e-9 * largest);
        }
    }
}

TEST_CASE("the inspection's subpaths are the ones the lesson connected") {
    for (const char* file : kScenes) {
        CAPTURE(file);
        const Scene scene = small_scene(file, 16, 12);
        int compared = 0;
        BdptSettings settings;
        for (int pass = 0; pass < 2; ++pass)
            for (const SampleInspection& in : inspect_pass(scene, pass)) {
                // The lesson's own records, from a second run of the same sample.
                std::vector<ConnectionRecord> records;
                settings.inspect = [&](const ConnectionRecord& r) { records.push_back(r); };
                const Camera camera(scene.camera);
                const BdptContext bc(scene, camera, settings);
                SampleCounters counters;
                SplatBuffer splats;
                SampleContext ctx{Rng(scene.render.seed,
                                      pixel_stream(pass, std::uint64_t(in.request.py) * in.width + in.request.px)),
                                  counters, splats, 0};
                bdpt_lesson_pixel(bc, in.request.px, in.request.py, ctx);
                // Each of its strategies, in its order, with its status; the path the
                // inspection lays out from the subpaths is the one the lesson joined.
                REQUIRE(records.size() == in.connections.size());
                for (std::size_t j = 0; j < records.size(); ++j) {
                    const ConnectionRecord& r = records[j];
                    const InspectedConnection& c = in.connections[j];
                    CHECK(c.strategy == r.strategy);
                    CHECK(c.status == r.status);
                    REQUIRE(c.vertices.size() == std::size_t(r.strategy.length() + 1));
                    if (r.status != ConnectionStatus::Contributes) continue;
                    REQUIRE(c.vertices.size() == r.path.size());
                    for (std::size_t i = 0; i < r.path.size(); ++i) CHECK(in.point(c.vertices[i]).p == r.path[i].p);
                    ++compared;
                }
            }
        CHECK(compared > 100);
    }
}

TEST_CASE("drawn vertices sit on the pixels the camera maps them to, those out of view at the border with a mark") {
    for (const char* file : kScenes) {
        CAPTURE(file);
        const Scene scene = small_scene(file, 24, 18);
        const Camera camera(scene.camera);
        int inside = 0, outside = 0, rings = 0;
        for (const SampleInspection& in : inspect_pass(scene, 1)) {
            const Vec3 x0 = in.eye[0].point.p;
            const Drawing d = image_view(in, -1);
            for (const DrawMark& m : d.marks) {
                REQUIRE(in.kind(m.vertex) != VertexKind::Lens);
                const auto proj = camera.project(x0, in.point(m.vertex).p);
                if (m.off_image) {
                    ++outside;
                    CHECK(!proj);
                    // At the border: within 8 pixels of an edge, inside the image.
                    CHECK(std::min({m.at.x, m.at.y, d.width - m.at.x, d.height - m.at.y}) <= 8);
                    CHECK((m.at.x >= 0 && m.at.y >= 0 && m.at.x <= d.width && m.at.y <= d.height));
                    continue;
                }
                ++inside;
                REQUIRE(proj);
                CHECK(int(std::floor(m.at.x)) == proj->px);
                CHECK(int(std::floor(m.at.y)) == proj->py);
                if (m.vertex.side == InspectedConnection::Side::Eye && m.vertex.index == 1) {
                    CHECK(proj->px == in.request.px);  // x1 is seen in the sample's own pixel
                    CHECK(proj->py == in.request.py);
                }
            }
            // t <= 1: a ring on the pixel the connection added to.
            for (const DrawCircle& c : d.circles) {
                const InspectedConnection& conn = in.connections.at(c.connection);
                if (conn.px < 0) continue;
                ++rings;
                CHECK(int(std::floor(c.centre.x)) == conn.px);
                CHECK(int(std::floor(c.centre.y)) == conn.py);
            }
        }
        CHECK(inside > 1000);
        CHECK(outside > 10);
        CHECK(rings > 100);
    }
}

TEST_CASE("the listed weights of each path sum to 1 under power, balance and uniform, and impossible strategies weigh 0") {
    for (const char* file : kScenes) {
        CAPTURE(file);
        const Scene scene = small_scene(file, 16, 12);
        int paths = 0, impossible = 0;
        for (const SampleInspection& in : inspect_pass(scene, 2)) {
            for (const InspectedConnection& c : in.connections) {
                ++paths;
                const int k = c.pdfs.length();
                REQUIRE(int(c.p.size()) == k + 2);
                for (int h = 0; h < kInspectHeuristics; ++h) {
                    double sum = 0;
                    for (int i = 0; i <= k + 1; ++i) {
                        sum += c.weights[h][i];
                        if (!c.possible[i]) CHECK(c.weights[h][i] == 0);
                    }
                    if (std::find(c.possible.begin(), c.possible.end(), true) != c.possible.end())
                        CHECK(sum == doctest::Approx(1).epsilon(1e-12));
                }
                // p_i: the area pdfs' products, 0 where the strategy cannot make the path.
                for (int i = 0; i <= k + 1; ++i) {
                    double p = 1;
                    for (int j = 0; j < i; ++j) p *= c.pdfs.light[j];
                    for (int j = i; j <= k; ++j) p *= c.pdfs.eye[j];
                    CHECK(c.p[i] == (c.possible[i] ? p : 0.0));
                }
                // Balance: the weights are the p_i normalised (lecture 1.5).
                double total = 0;
                for (double p : c.p) total += p;
                if (total > 0)
                    for (int i = 0; i <= k + 1; ++i)
                        CHECK(c.weights[1][i] == doctest::Approx(c.p[i] / total).epsilon(1e-9));
                if (c.status == ConnectionStatus::Specular) {
                    ++impossible;
                    CHECK(!c.possible[c.strategy.s]);
                    CHECK(c.weight_under(Heuristic::Power) == 0);
                    CHECK(is_black(c.added));
                }
            }
        }
        CHECK(paths > 1000);
        if (scene.has_specular) CHECK(impossible > 100);
    }
}

TEST_CASE("every strategy of the sample is listed: blocked ones add nothing and are drawn dashed") {
    const Scene scene = small_scene("scenes/cornell.toml", 24, 18);
    int blocked = 0, dashed_lines = 0;
    for (const SampleInspection& in : inspect_pass(scene, 0)) {
        // Every (s, t) with s, t >= 1 and one segment, specular or not.
        int joined = 0;
        for (const InspectedConnection& c : in.connections) joined += c.strategy.s >= 1 && c.strategy.t >= 1;
        CHECK(joined == int(in.eye.size() * in.light.size()));
        const Drawing image = image_view(in, -1), side = side_view(in, SideView::Side, 400, 300, -1);
        for (int i = 0; i < int(in.connections.size()); ++i) {
            const InspectedConnection& c = in.connections[i];
            const bool is_blocked = c.status == ConnectionStatus::Blocked;
            if (is_blocked) {
                ++blocked;
                CHECK(is_black(c.added));
                CHECK(is_black(c.contribution));
                const PathPoint a = in.point(*c.from), b = in.point(*c.to);
                CHECK(!scene.visible(a.p, a.sphere, b.p, b.sphere));
            }
            for (const Drawing* d : {&image, &side}) {
                for (const DrawLine& l : d->lines)
                    if (l.connection == i) {
                        CHECK(l.dashed == is_blocked);
                        dashed_lines += l.dashed;
                    }
                for (const DrawCircle& r : d->circles)
                    if (r.connection == i) CHECK(r.dashed == is_blocked);
            }
        }
    }
    CHECK(blocked > 100);
    CHECK(dashed_lines > 100);
}

TEST_CASE("selecting a connection highlights its path's vertices and its segment, and nothing else") {
    const Scene scene = small_scene("scenes/cornell.toml", 16, 12);
    int selections = 0;
    for (const SampleInspection& in : inspect_pass(scene, 0)) {
        for (int i = 0; i < int(in.connections.size()); ++i) {
            const InspectedConnection& c = in.connections[i];
            auto view = [&](int which, int selected) {
                return which == 0 ? image_view(in, selected) : side_view(in, SideView::Top, 300, 300, selected);
            };
            for (int which = 0; which < 2; ++which) {
                const Drawing d = view(which, i), plain = view(which, -1);
                for (const DrawMark& m : d.marks) {
                    bool on_path = false;
                    for (const auto& r : c.vertices) on_path |= r.side == m.vertex.side && r.index == m.vertex.index;
                    CHECK(m.highlighted == on_path);
                }
                for (const DrawLine& l : d.lines)
                    if (l.connection == i)
                        for (const DrawLine& p : plain.lines)
                            if (p.connection == i) CHECK(l.width > p.width);
            }
            ++selections;
        }
    }
    CHECK(selections > 500);
}

TEST_CASE("a dashed line is painted with gaps, a solid one without") {
    for (bool dashed : {false, true}) {
        Drawing d;
        d.width = 200;
        d.height = 50;
        d.lines.push_back({{10, 25}, {190, 25}, Vec3(1), 1, dashed, 0});
        Image canvas(200, 50);
        rasterize(d, canvas);
        int lit = 0;
        for (int x = 10; x < 190; ++x) lit += canvas.at(x, 25).x > 0.5;
        const double share = lit / 180.0;
        CAPTURE(dashed);
        if (dashed)
            CHECK((share > 0.4 && share < 0.75));  // 5 of every 9 pixels
        else
            CHECK(share == 1.0);
    }
}

TEST_CASE("t = 0: a light subpath that crosses the lens is listed with the pixel it images and its pdfs") {
    for (const char* file : {"scenes/cornell.toml", "scenes/small-light-glass.toml"}) {
        CAPTURE(file);
        const Scene scene = wide_lens(file, 16, 12);
        const Camera camera(scene.camera);
        int crossings = 0, landed = 0;
        for (int pass = 0; pass < 4; ++pass)
            for (const SampleInspection& in : inspect_pass(scene, pass))
                for (const InspectedConnection& c : in.connections) {
                    if (c.strategy.t != 0) continue;
                    ++crossings;
                    const InspectedConnection::Ref lens_ref{InspectedConnection::Side::Crossing, c.crossing};
                    const PathPoint lens = in.point(lens_ref);
                    const Vertex& y = in.light.at(in.crossings.at(c.crossing).from);
                    CHECK(c.strategy.s == in.crossings[c.crossing].from + 2);
                    CHECK(in.kind(lens_ref) == VertexKind::Lens);
                    // On the lens disc.
                    CHECK(std::abs(glm::dot(lens.p - camera.lens_center(), camera.axis())) < 1e-9);
                    CHECK(glm::length(lens.p - camera.lens_center()) <= camera.lens_radius() + 1e-9);
                    const auto proj = camera.project(lens.p, y.point.p);
                    if (c.status == ConnectionStatus::Contributes) {
                        ++landed;
                        REQUIRE(proj);
                        CHECK(c.splat());
                        CHECK(c.px == proj->px);
                        CHECK(c.py == proj->py);
                        CHECK(c.possible[c.strategy.s]);
                        CHECK(c.weight_under(Heuristic::Power) > 0);
                    } else {
                        CHECK(is_black(c.added));
                    }
                }
        CHECK(crossings > 5);
        CHECK(landed > 5);
    }
}

TEST_CASE("edubpt inspect prints the sample as JSON and refuses bad input before writing anything") {
    const fs::path dir = scratch_dir("inspect", "command");
    ProcessResult last;  // of the last run: its stdout and stderr
    auto run = [&](const std::vector<std::string>& args) {
        last = run_edubpt(args);
        REQUIRE(last.started);
        return last.status;
    };
    const std::string image = (dir / "image.png").string(), side = (dir / "side.png").string();
    REQUIRE(run({"inspect", "scenes/cornell.toml", "--pixel", "320", "300", "--sample", "2", "--json", "--png-image",
                 image, "--background-spp", "0", "--png-side", side}) == 0);
    const auto j = nlohmann::json::parse(last.out);
    Scene scene = load_scene("scenes/cornell.toml");
    scene.prepare();
    const SampleInspection in = inspect_sample(scene, {320, 300, 2, Heuristic::Power});
    CHECK(j["pixel"] == nlohmann::json::array({320, 300}));
    CHECK(j["eye_subpath"].size() == in.eye.size());
    CHECK(j["light_subpath"].size() == in.light.size());
    REQUIRE(j["connections"].size() == in.connections.size());
    CHECK(j["spheres"].size() == scene.spheres.size());
    for (std::size_t i = 0; i < in.connections.size(); ++i) {
        const auto& c = j["connections"][i];
        CHECK(c["s"] == in.connections[i].strategy.s);
        CHECK(c["status"] == connection_status_name(in.connections[i].status));
        CHECK(c["weight"]["balance"].get<double>() == in.connections[i].weight_under(Heuristic::Balance));
        CHECK(c["p"].size() == in.connections[i].p.size());
    }
    CHECK(fs::file_size(image) > 1000);
    CHECK(fs::file_size(side) > 1000);

    struct Bad {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Bad> bad = {
        {{"--pixel", "640", "0"}, "edubpt: --pixel: (640, 0) is outside the 640x480 image"},
        {{"--pixel", "1", "1", "--sample", "-1"}, "edubpt: --sample: must be >= 0"},
        {{"--pixel", "1", "1", "--heuristic", "maximum"}, "edubpt: --heuristic:"},
        {{"--pixel", "1", "1", "--side-size", "20x20"}, "edubpt: --side-size:"},
        {{"--pixel", "1", "1", "--select", "a,b"}, "edubpt: --select:"},
        {{"--pixel", "1", "1", "--view", "front"}, "edubpt: --view:"},
    };
    for (const Bad& b : bad) {
        CAPTURE(b.message);
        const std::string fresh = (dir / "fresh.png").string();
        std::vector<std::string> args = {"inspect", "scenes/cornell.toml", "--png-image", fresh};
        args.insert(args.end(), b.args.begin(), b.args.end());
        CHECK(run(args) == 2);
        const std::string e = last.err;
        CHECK(e.rfind(b.message, 0) == 0);
        CHECK(last.err_lines() == 1);
        CHECK(!fs::exists(fresh));
        CHECK(last.out.empty());
    }
    fs::remove_all(dir);
}

TEST_CASE("the viewer's inspect mode: a scripted click traces the sample and draws x1 on the clicked pixel" *
          doctest::test_suite("slow")) {
    if (!fs::exists(kViewerHeadless)) {
        skip_test(kViewerHeadless + " was not built (EDUBPT_VIEWER=OFF?)");
        return;
    }
    const fs::path dir = fs::path(EDUBPT_BINARY_DIR) / "test-inspect";
    fs::create_directories(dir);
    // The Cornell box at 96 x 72 pixels: one pass takes a fraction of a second.
    const SceneText small = SceneText::file("scenes/cornell.toml").resolution(96, 72);
    Scene scene = small.scene();
    const fs::path scene_file = small.write(dir / "cornell-small.toml");

    const int px = 50, py = 44, sample = 3;
    const fs::path json = dir / "inspection.json", layout = dir / "layout.json", shot = dir / "screen.png";
    fs::remove(json);
    const ProcessResult viewer = run_process(
        kViewerHeadless, {scene_file.string(), "--spp", "1", "--fps", "30", "--width", "1200", "--height", "700", "-q",
                            "--inspect", "--inspect-sample", std::to_string(sample), "--click-pixel",
                            std::to_string(px) + "," + std::to_string(py), "--dump-inspection", json.string(),
                            "--dump-layout", layout.string(), "--screenshot", shot.string()});
    CAPTURE(viewer.err);
    REQUIRE(viewer.exited);
    REQUIRE(viewer.status == 0);

    // The sample the viewer shows is the one inspect_sample traces for the same pixel and pass.
    std::ifstream json_in(json);
    const auto j = nlohmann::json::parse(json_in);
    const SampleInspection expected = inspect_sample(scene, {px, py, sample, Heuristic::Power});
    CHECK(j["pixel"] == nlohmann::json::array({px, py}));
    CHECK(j["sample"] == sample);
    REQUIRE(j["eye_subpath"].size() == expected.eye.size());
    for (std::size_t i = 0; i < expected.eye.size(); ++i)
        for (int c = 0; c < 3; ++c) CHECK(j["eye_subpath"][i]["position"][c].get<double>() == expected.eye[i].point.p[c]);
    REQUIRE(j["connections"].size() == expected.connections.size());
    for (std::size_t i = 0; i < expected.connections.size(); ++i)
        CHECK(j["connections"][i]["weight"]["power"].get<double>() == expected.connections[i].weight_under(Heuristic::Power));

    // On screen: x1's mark, in the eye subpath's colour, at the centre of the clicked pixel.
    std::ifstream layout_in(layout);
    const auto l = nlohmann::json::parse(layout_in);
    const double left = l["main_image"][0], top = l["main_image"][1], scale = l["image_scale"];
    REQUIRE(expected.eye.size() >= 2);
    const ImagePoint x1 = expected.image({InspectedConnection::Side::Eye, 1});
    REQUIRE(x1.in_image);
    int w = 0, h = 0, n = 0;
    unsigned char* rgb = stbi_load(shot.string().c_str(), &w, &h, &n, 3);
    REQUIRE(rgb != nullptr);
    const int sx = int(left + x1.fx * scale), sy = int(top + x1.fy * scale);
    REQUIRE((sx >= 0 && sy >= 0 && sx < w && sy < h));
    const unsigned char* c = rgb + (std::size_t(sy) * w + sx) * 3;
    const Vec3 eye = eye_colour() * 255.0;
    CAPTURE(int(c[0]));
    CAPTURE(int(c[1]));
    CAPTURE(int(c[2]));
    CHECK(std::abs(c[0] - eye.x) < 30);
    CHECK(std::abs(c[1] - eye.y) < 30);
    CHECK(std::abs(c[2] - eye.z) < 30);
    stbi_image_free(rgb);
}
