// The book (label book): every program output a chapter quotes is what the
// program prints today; the claims the chapters make from those outputs hold
// (the worked MIS example of chapter 7, the densities of chapter 8, the glass's
// two choice rules of chapter 5); the book's lint (tools/excerpts check)
// fails when prose names code that is gone or an excerpt lost its cog markers; and
// the book's rules (tools/check_book.py) fail when a lecture section has no chapter
// section in the lecture map, chapter 7 passes its budget, or chapters 1-7 speak of lanes.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bdpt/bdpt.h"
#include "core/material.h"
#include "core/scene_file.h"
#include "mis/lobe_and_light.h"
#include "probability/pdf_conversion.h"
#include "support/camera_quadrature.h"
#include "russian_roulette/roulette_step.h"
#include "support/needs.h"
#include "support/process.h"
#include "support/test_scenes.h"

namespace fs = std::filesystem;
using namespace edubpt;

namespace {

const fs::path kSource = EDUBPT_SOURCE_DIR;
const fs::path kBinary = EDUBPT_BINARY_DIR;

using testing::ProcessResult;
using testing::read_text;

// `program` run from the top of the repository: its status, and its stdout and
// stderr together in `out`.
ProcessResult run_from_top(const std::string& program, const std::vector<std::string>& args,
                           testing::ProcessOptions options = {}) {
    options.cwd = kSource.string();
    options.merge_stderr = true;
    return testing::run_process(program, args, options);
}

// The chapters, chapters/*.md, in the order of their names (as the shell lists them).
std::vector<std::string> chapter_files() {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(kSource / "chapters"))
        if (e.path().extension() == ".md") files.push_back("chapters/" + e.path().filename().string());
    std::sort(files.begin(), files.end());
    return files;
}

// build/chapters/NAME reruns and prints, byte for byte, the file the chapters
// quote, chapters/results/NAME.txt (every chapter program is seeded and single-
// threaded).
void check_program_output(const std::string& name) {
    const fs::path program = kBinary / "chapters" / name;
    REQUIRE_MESSAGE(fs::exists(program), program.string() << " is not built");
    const ProcessResult run = run_from_top(program.string(), {});
    REQUIRE(run.status == 0);
    const std::string committed = read_text(kSource / "chapters" / "results" / (name + ".txt"));
    CHECK_MESSAGE(run.out == committed, "chapters/results/" << name << ".txt is stale: tools/make-figures --outputs");
}

// The cells of the Markdown table row that starts with `first` in `text`.
std::vector<std::string> row_cells(const std::string& text, const std::string& first) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| " + first + " |", 0) != 0) continue;
        std::vector<std::string> cells;
        std::stringstream row(line.substr(1));
        for (std::string cell; std::getline(row, cell, '|');) {
            const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
            cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
        }
        return cells;
    }
    FAIL("no row " << first);
    return {};
}

// The weights p_s^beta / sum_i p_i^beta of every strategy s = 0 .. k + 1 of a
// path whose vertices have the area pdfs light[i] and eye[i] (chapter 7), with
// p_s = prod light[j < s] prod eye[j >= s], written out.
std::vector<double> weights_from_pdfs(const std::vector<double>& light, const std::vector<double>& eye, double beta) {
    const int k = static_cast<int>(light.size()) - 1;
    std::vector<double> p(k + 2, 1.0);
    double total = 0;
    for (int s = 0; s <= k + 1; ++s) {
        for (int j = 0; j < s; ++j) p[s] *= light[j];
        for (int j = s; j <= k; ++j) p[s] *= eye[j];
        total += std::pow(p[s], beta);
    }
    for (double& w : p) w = std::pow(w, beta) / total;
    return p;
}

double cos_between(const Vec3& n, const Vec3& from, const Vec3& to) {
    return std::abs(glm::dot(n, glm::normalize(to - from)));
}

}  // namespace

TEST_CASE("build/chapters/camera and probability print what chapters/results holds") {
    for (const char* name : {"camera", "probability"}) {
        CAPTURE(name);
        check_program_output(name);
    }
}

TEST_CASE("build/chapters/mis prints what chapters/results holds" * doctest::test_suite("slow")) {
    check_program_output("mis");
}

TEST_CASE("build/chapters/bdpt prints what chapters/results holds" * doctest::test_suite("slow")) {
    check_program_output("bdpt");
}

TEST_CASE("build/chapters/russian_roulette prints what chapters/results holds" * doctest::test_suite("slow")) {
    check_program_output("russian_roulette");
}

TEST_CASE("build/chapters/path_tracing prints what chapters/results holds" * doctest::test_suite("slow")) {
    check_program_output("path_tracing");
}

TEST_CASE("build/chapters/light_tracing prints what chapters/results holds" * doctest::test_suite("slow")) {
    check_program_output("light_tracing");
}

TEST_CASE("chapter 2's chi-square lines are what test_sampling prints" * doctest::test_suite("slow")) {
    testing::ProcessOptions this_build;
    this_build.env = {{"EDUBPT_BUILD", kBinary.string()}};
    const ProcessResult run = run_from_top("tools/make-figures", {"--sampling-lines"}, this_build);
    REQUIRE(run.status == 0);
    CHECK(run.out == read_text(kSource / "chapters/results/sampling.txt"));
}

TEST_CASE("the worked MIS example: a traced 5-vertex path, its p_i recomputed, weights explicit = recurrence") {
    // The same search as build/chapters/bdpt: the first path of strategy (3, 2)
    // the lesson's BDPT makes at pixel (320, 240) with every vertex diffuse, no
    // two neighbours on one sphere and no power weight above 0.9.
    const Scene scene = load_scene((kSource / "scenes/cornell.toml").string());
    const Camera camera(scene.camera);
    BdptSettings settings;
    std::optional<ConnectionRecord> found;
    settings.inspect = [&](const ConnectionRecord& r) {
        if (found || r.status != ConnectionStatus::Contributes || r.strategy.s != 3 || r.strategy.t != 2) return;
        for (unsigned char specular : r.pdfs.specular)
            if (specular) return;
        for (std::size_t i = 1; i + 1 < r.path.size(); ++i)
            if (r.path[i].sphere == r.path[i + 1].sphere) return;
        for (int i = 0; i <= r.pdfs.length() + 1; ++i)
            if (mis_weight(r.pdfs, i, Heuristic::Power) > 0.9) return;
        found = r;
    };
    const BdptContext bc(scene, camera, settings);
    SampleCounters counters;
    SplatBuffer splats;
    for (std::uint64_t sample = 0; !found && sample < 100000; ++sample) {
        SampleContext ctx{Rng(scene.render.seed, sample), counters, splats, 0};
        bdpt_lesson_pixel(bc, 320, 240, ctx);
        splats.clear();
    }
    REQUIRE(found);
    const std::vector<PathPoint>& z = found->path;
    const PathPdfs& pdfs = found->pdfs;
    const int k = pdfs.length();
    REQUIRE(k == 4);

    // Every area pdf from its formula (lecture Parts 5 and 6), not through
    // pdf_area: a light point uniform on the light sphere, cosine emission and
    // cosine reflection times q, the lens uniform, the sensor's whole-sensor
    // density moved through the lens, B^2 / cos^3 theta_1 (chapter 4).
    const Sphere& light = scene.spheres[z[0].sphere];
    auto q = [&](int i) { return roulette_probability(scene, scene.spheres[z[i].sphere]); };
    auto d2 = [&](int a, int b) { return glm::dot(z[a].p - z[b].p, z[a].p - z[b].p); };
    std::vector<double> light_pdf(k + 1), eye_pdf(k + 1);
    light_pdf[0] = 1.0 / (4 * kPi * light.radius * light.radius);
    for (int i = 1; i <= k; ++i) {
        const double out = cos_between(z[i - 1].n, z[i - 1].p, z[i].p) / kPi * (i >= 2 ? q(i - 1) : 1.0);
        light_pdf[i] = out * cos_between(z[i].n, z[i].p, z[i - 1].p) / d2(i, i - 1);
    }
    eye_pdf[k] = 1.0 / (kPi * camera.lens_radius() * camera.lens_radius());
    const double cos_1 = cos_between(camera.axis(), z[k].p, z[k - 1].p), B = camera.sensor_to_lens();
    eye_pdf[k - 1] = B * B / (camera.sensor_area() * cos_1 * cos_1 * cos_1) *
                     cos_between(z[k - 1].n, z[k - 1].p, z[k].p) / d2(k - 1, k);
    for (int i = k - 2; i >= 0; --i)
        eye_pdf[i] = cos_between(z[i + 1].n, z[i + 1].p, z[i].p) / kPi * q(i + 1) *
                     cos_between(z[i].n, z[i].p, z[i + 1].p) / d2(i, i + 1);
    for (int i = 0; i <= k; ++i) {
        CAPTURE(i);
        CHECK(pdfs.light[i] == doctest::Approx(light_pdf[i]).epsilon(1e-12));
        CHECK(pdfs.eye[i] == doctest::Approx(eye_pdf[i]).epsilon(1e-12));
    }

    // p_i from the recomputed pdfs, the weights from them: the lesson's explicit
    // products and its recurrence agree with them and with each other to 1e-12,
    // and each heuristic's weights add up to 1.
    for (Heuristic h : {Heuristic::Balance, Heuristic::Power}) {
        const std::vector<double> mine = weights_from_pdfs(light_pdf, eye_pdf, h == Heuristic::Power ? 2.0 : 1.0);
        double sum_recurrence = 0, sum_explicit = 0;
        for (int s = 0; s <= k + 1; ++s) {
            CAPTURE(s);
            const double recurrence = mis_weight(pdfs, s, h), explicit_weight = mis_weight_explicit(pdfs, s, h);
            CHECK(std::abs(recurrence - explicit_weight) < 1e-12);
            CHECK(std::abs(recurrence - mine[s]) < 1e-12);
            sum_recurrence += recurrence, sum_explicit += explicit_weight;
        }
        CHECK(std::abs(sum_recurrence - 1) < 1e-12);
        CHECK(std::abs(sum_explicit - 1) < 1e-12);
    }
    CHECK(found->weight == doctest::Approx(mis_weight(pdfs, 3, Heuristic::Power)).epsilon(1e-12));

    // Where Russian roulette is played (chapter 7, "Where the roulette is played:
    // arrival or leaving"; build/chapters/bdpt's section 6). The lesson plays it
    // on leaving a surface: q(z_i) is in the pdfs of z_i's neighbours, as above.
    // The original plays it on arriving (its pathtracing.h, lighttracing.h):
    // q(z_i) is in both of z_i's own pdfs, the emitter's q is 1, the lens's none.
    // Both weight sets sum to 1 (both unbiased); q cancels in the arrival model's
    // ratios at inner vertices; the weights differ. The committed table holds
    // the arrival weights computed here, and the lesson's mis_weight.
    std::vector<double> light_arriving(k + 1), eye_arriving(k + 1);
    light_arriving[0] = light_pdf[0];
    eye_arriving[k] = eye_pdf[k];
    for (int i = 1; i <= k; ++i)
        light_arriving[i] = light_pdf[i] / (i >= 2 ? q(i - 1) : 1.0) * (i < k ? q(i) : 1.0);
    for (int i = 0; i < k; ++i)
        eye_arriving[i] = eye_pdf[i] / (i + 1 < k ? q(i + 1) : 1.0) * (i > 0 ? q(i) : 1.0);
    for (int i = 1; i < k; ++i) {
        const double geometric_ratio = (eye_pdf[i] / (i + 1 < k ? q(i + 1) : 1.0)) / (light_pdf[i] / (i >= 2 ? q(i - 1) : 1.0));
        CHECK(eye_arriving[i] / light_arriving[i] == doctest::Approx(geometric_ratio).epsilon(1e-12));
    }
    const std::string bdpt_text = read_text(kSource / "chapters/results/bdpt.txt");
    for (Heuristic h : {Heuristic::Power, Heuristic::Balance}) {
        const int column = h == Heuristic::Power ? 2 : 4;  // leaving; arriving is the next
        const std::vector<double> arriving_weights =
            weights_from_pdfs(light_arriving, eye_arriving, h == Heuristic::Power ? 2.0 : 1.0);
        double sum_arriving = 0, largest_change = 0;
        for (int s = 0; s <= k + 1; ++s) {
            CAPTURE(s);
            const double arriving = arriving_weights[s], leaving = mis_weight(pdfs, s, h);
            char strategy[16];
            std::snprintf(strategy, sizeof strategy, "(%d, %d)", s, k + 1 - s);
            const std::vector<std::string> row = row_cells(bdpt_text, strategy);
            REQUIRE(row.size() >= 5);
            CHECK(std::stod(row[column - 1]) == doctest::Approx(leaving).epsilon(1e-9));
            CHECK(std::stod(row[column]) == doctest::Approx(arriving).epsilon(1e-9));
            sum_arriving += arriving;
            largest_change = std::max(largest_change, std::abs(arriving - leaving));
        }
        CHECK(std::abs(sum_arriving - 1) < 1e-12);
        CHECK(largest_change > 0.01);
    }

    // The contribution the code made from its stored throughputs (beta) equals the
    // lecture's Le G f G f G f G W' over the product of the sampled area pdfs, the
    // eye's x1 with its pixel's density: N times the whole sensor's.
    Vec3 f = emitted_radiance(light, z[0].n, glm::normalize(z[1].p - z[0].p));
    for (int i = 0; i < k; ++i) f *= geometry_factor(z[i].p, z[i].n, z[i + 1].p, z[i + 1].n);
    for (int i = 1; i < k; ++i) f *= scene.spheres[z[i].sphere].reflectance / kPi;
    const auto proj = camera.project(z[k].p, z[k - 1].p);
    REQUIRE(proj);
    f *= camera.importance(*proj);
    const double p_made = light_pdf[0] * light_pdf[1] * light_pdf[2] * (camera.pixel_count() * eye_pdf[3]) * eye_pdf[4];
    for (int c = 0; c < 3; ++c) CHECK(found->contribution[c] == doctest::Approx(f[c] / p_made).epsilon(1e-12));
}

TEST_CASE("chapter 8: beside the light, N light subpaths per pass outweigh the pixel's one eye subpath") {
    const Scene scene = load_scene((kSource / "scenes/cornell.toml").string());
    const Camera camera(scene.camera);
    const LightSampler lights(scene);
    const Vec3 x0 = camera.lens_center();
    const Vec3 dir = glm::normalize(camera.focus_point(camera.sensor_point(160.5, 24.5)) - x0);
    const auto hit = scene.intersect(x0, dir, -1);
    REQUIRE(hit);
    int light_sphere = -1;
    for (int i = 0; i < int(scene.spheres.size()); ++i)
        if (scene.spheres[i].is_emitter()) light_sphere = i;
    const Sphere& light = scene.spheres[light_sphere];
    CHECK(hit->sphere != light_sphere);
    CHECK(scene.spheres[hit->sphere].name == "ceiling");
    const Vec3 n = glm::normalize(hit->position - light.center);
    const PathPdfs d = path_pdfs(scene, camera, lights,
                                 {{light.center + n * light.radius, n, light_sphere, VertexRole::Light},
                                  {hit->position, hit->normal, hit->sphere, VertexRole::Surface},
                                  {x0, camera.axis(), -1, VertexRole::Lens}});
    const double N = camera.pixel_count();
    // The eye's density of x1 for this pixel's own sample: one over the patch of
    // ceiling the pixel sees through the lens centre, from the pixel's solid angle.
    const double cos_1 = glm::dot(dir, camera.axis());
    const double pixel_solid_angle = camera.pixel_area() * cos_1 * cos_1 * cos_1 /
                                     (camera.sensor_to_lens() * camera.sensor_to_lens());
    const double patch = pixel_solid_angle * hit->t * hit->t / std::abs(glm::dot(hit->normal, dir));
    CHECK(N * d.eye[1] == doctest::Approx(1.0 / patch).epsilon(1e-9));
    CHECK(d.light[1] < N * d.eye[1]);  // per subpath, the eye's density is the larger
    CHECK(d.light[1] > d.eye[1]);      // per pass (N light subpaths) the light's is
    CHECK(mis_weight(d, 2, Heuristic::Power) > 0.5);
}

TEST_CASE("chapter 5: glass choosing reflection by F or by 1/2 gives the same mean, a larger variance by 1/2") {
    // chapters/results/path_tracing.txt, rerun by the test above.
    const std::string text = read_text(kSource / "chapters/results/path_tracing.txt");
    const std::vector<std::string> exact = row_cells(text, "F: the path tracer (trace_radiance)");
    const std::vector<std::string> fresnel = row_cells(text, "F: this code's choice, step by step");
    const std::vector<std::string> half = row_cells(text, "1/2: the original code's choice");
    REQUIRE(exact.size() >= 6);
    REQUIRE(half.size() >= 6);
    // Columns: name, mean, std. error, variance, its std. error, z against row 1.
    for (const auto* row : {&fresnel, &half}) {
        const double z = (std::stod((*row)[1]) - std::stod(exact[1])) /
                         std::hypot(std::stod((*row)[2]), std::stod(exact[2]));
        CHECK(std::abs(z) < 4);
    }
    const double var_f = std::stod(fresnel[3]), var_half = std::stod(half[3]);
    CHECK(var_half - var_f > 4 * std::hypot(std::stod(fresnel[4]), std::stod(half[4])));
    CHECK(std::abs(var_f - std::stod(exact[3])) < 4 * std::hypot(std::stod(fresnel[4]), std::stod(exact[4])));
}

TEST_CASE("chapter 6: in glass, unscaled light subpaths agree with the path tracer; the original's nnt2 is eta^2 off") {
    // chapters/results/light_tracing.txt, rerun by the test above, against the
    // furnace's closed form: inside lossless glass the radiance is eta^2 Le / (1 - rho),
    // times the camera's response to a unit radiance (by quadrature, chapter 4).
    const std::string text = read_text(kSource / "chapters/results/light_tracing.txt");
    const Scene scene = load_scene((kSource / "scenes/camera-in-glass-furnace.toml").string());
    const Camera camera(scene.camera);
    const Sphere& furnace = scene.spheres[0];
    const Sphere& glass = scene.spheres[1];
    REQUIRE(glass.material == Material::Glass);
    double response = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) response += testing::uniform_radiance_response(camera, x, y);
    response /= camera.pixel_count();
    const double eta2 = glass.ior * glass.ior;
    const double expected = eta2 * furnace.emission.y / (1 - furnace.reflectance.y) * response;
    // Columns: name, samples, image mean, std. error, ratio.
    auto mean_and_error = [&](const std::string& row) {
        const std::vector<std::string> cells = row_cells(text, row);
        REQUIRE(cells.size() >= 4);
        return std::pair{std::stod(cells[2]), std::stod(cells[3])};
    };
    const auto [eye, eye_se] = mean_and_error("path tracing (eye subpath times (eta_o/eta_t)^2 at a refraction)");
    const auto [lesson, lesson_se] = mean_and_error("light tracing, t = 0, this code (light subpath not scaled)");
    const auto [original, original_se] = mean_and_error("light tracing, t = 0, the original's nnt2 = (eta_t/eta_o)^2");
    CAPTURE(expected);
    CHECK(std::abs(eye - expected) < 4 * eye_se);
    CHECK(std::abs(lesson - expected) < 4 * lesson_se);
    CHECK(lesson_se < 0.02 * expected);  // sharp enough to see a factor eta^2 = 2.25
    // Every light subpath that reaches the lens has entered the glass once more than
    // it left it: the original's rule gives eta^2 times the right value.
    CHECK(std::abs(original - eta2 * expected) < 4 * original_se);
    CHECK(std::abs(original - expected) > 10 * original_se);
}

TEST_CASE("chapter 3: uniform weights 1/M lose the sky's share that only one technique samples") {
    // chapters/results/mis.txt, rerun by the test above: the rough lobe with the
    // small light under a sky; the expectations recomputed here from the lesson's
    // integrand, not read from the table.
    const std::string text = read_text(kSource / "chapters/results/mis.txt");
    std::smatch m;
    REQUIRE(std::regex_search(text, m, std::regex("(rough lobe, small light) under a sky of radiance ([0-9.]+)")));
    const double sky = std::stod(m[2]);
    const auto set = lobe_and_light_set();
    const auto s = std::find_if(set.begin(), set.end(), [&](const LobeAndLight& l) { return l.name == m[1].str(); });
    REQUIRE(s != set.end());
    const double exact = s->exact() + sky;  // the lobe integrates to 1
    const double lobe_on_light =
        s->lobe_cdf(s->light_center + s->light_width / 2) - s->lobe_cdf(s->light_center - s->light_width / 2);
    // Columns: name, mean, std. error, expectation, z against it, z against I.
    const std::vector<std::string> possible = row_cells(text, "1 / (techniques that can make x)");
    const std::vector<std::string> over_m = row_cells(text, "1 / M, M = 2");
    REQUIRE(possible.size() >= 3);
    REQUIRE(over_m.size() >= 3);
    CHECK(std::abs(std::stod(possible[1]) - exact) < 4 * std::stod(possible[2]));
    const double biased = exact - sky * (1 - lobe_on_light) / 2;
    CHECK(std::abs(std::stod(over_m[1]) - biased) < 4 * std::stod(over_m[2]));
    CHECK(std::abs(std::stod(over_m[1]) - exact) > 10 * std::stod(over_m[2]));
}

TEST_CASE("the book's lint passes on the chapters and fails on deliberate drifts") {
    testing::require_tools({"python3"});
    std::vector<std::string> lint = {"tools/excerpts.py"};
    for (const std::string& chapter : chapter_files()) lint.push_back(chapter);
    const ProcessResult clean = run_from_top("python3", lint);
    CHECK_MESSAGE(clean.status == 0, clean.out);

    // Copies of chapter 1, each with one drift, linted in one run: each must get
    // its own problem line, "FILE:LINE: message".
    const std::string chapter = read_text(kSource / "chapters/01-russian-roulette.md");
    auto replaced = [&](const std::string& text, const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        REQUIRE_MESSAGE(at != std::string::npos, from);
        return text.substr(0, at) + to + text.substr(at + from.size());
    };
    struct Drift {
        std::string name, text;
        std::vector<std::string> problems;
    };
    std::vector<Drift> drifts;
    // Prose that names a function that no longer exists. (The made-up names are
    // put together here, so that this file does not hold them as words: the lint
    // looks for every name in tests/ too.)
    const std::string gone = std::string("continue") + "_probability", member_name = std::string("focal") + "_length";
    drifts.push_back({"renamed.md", replaced(chapter, "(`continuation_probability` in", "(`" + gone + "` in"),
                      {"`" + gone + "`: " + gone + " is in none of"}});
    // A member that does not exist, and a file that does not.
    drifts.push_back({"member.md", chapter + "\nSee `Camera::" + member_name + "()` in `src/camera/lens.cpp`.\n",
                      {"`Camera::" + member_name + "()`: " + member_name + " is in none of",
                       "`src/camera/lens.cpp`: no such file"}});
    // An excerpt whose cog markers were removed: the code is left, as if typed by hand.
    const std::string start = "<!-- [[[cog include(\"src/russian_roulette/roulette_step.h\", \"roulette_step\") ]]] -->";
    std::string unmarked = replaced(chapter, start, "");
    unmarked = unmarked.substr(0, unmarked.find("bool roulette_step(")) +
               replaced(unmarked.substr(unmarked.find("bool roulette_step(")), "<!-- [[[end]]] -->", "");
    drifts.push_back({"no-markers.md", unmarked,
                      {"a block copied from the sources without its cog markers",
                       "an excerpt's header without cog markers around it"}});
    // Only the end marker removed.
    drifts.push_back({"no-end.md", replaced(chapter, "```\n<!-- [[[end]]] -->", "```\n"),
                      {"cog block without [[[end]]]"}});
    // Program output pasted by hand.
    drifts.push_back({"pasted.md", chapter + "\n```\n| 0.95 | 1.999809 |   0.000268 |\n```\n",
                      {"block typed by hand"}});

    const fs::path dir = testing::scratch_dir("book", "drifts");
    std::vector<std::string> files = {"tools/excerpts.py"};
    for (const Drift& d : drifts) {
        std::ofstream(dir / d.name) << d.text;
        files.push_back((dir / d.name).string());
    }
    const ProcessResult run = run_from_top("python3", files);
    fs::remove_all(dir);
    CHECK(run.status == 1);
    const std::vector<std::string> lines = testing::lines_of(run.out);
    for (const Drift& d : drifts)
        for (const std::string& problem : d.problems) {
            CAPTURE(d.name);
            CAPTURE(problem);
            const std::string prefix = (dir / d.name).string() + ":";
            CHECK(std::any_of(lines.begin(), lines.end(), [&](const std::string& line) {
                return line.rfind(prefix, 0) == 0 && line.find(problem) != std::string::npos;
            }));
        }
}

// tools/check_book.py: the lecture map in chapters/README.md names a chapter heading
// for every section of the lecture, chapter 7 keeps to its 600 lines, and chapters 1
// to 7 leave the engine's lanes to chapter 11 (but for one line per chapter that links
// to it). The rules and their word list are in the tool's docstring.
TEST_CASE("the book's rules: every lecture section mapped, chapter 7 within its budget, no lanes in 1-7") {
    testing::require_tools({"python3"});
    const ProcessResult run = run_from_top("python3", {"tools/check_book.py"});
    CHECK_MESSAGE(run.status == 0, run.out);
}

TEST_CASE("the book's rules fail on planted faults") {
    testing::require_tools({"python3"});
    const fs::path dir = testing::scratch_dir("book", "rules");
    fs::create_directories(dir / "chapters");
    for (const std::string& chapter : chapter_files()) fs::copy_file(kSource / chapter, dir / chapter);
    auto rewrite = [&](const std::string& name, auto change) {
        const fs::path path = dir / "chapters" / name;
        const std::string text = change(read_text(path));
        std::ofstream(path, std::ios::trunc) << text;
    };
    auto line_count = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
    auto line_of = [](const std::string& text, const std::string& what) {
        const auto at = text.find(what);
        REQUIRE_MESSAGE(at != std::string::npos, what);
        return std::count(text.begin(), text.begin() + at, '\n') + 1;
    };
    auto problems = [&] {
        const ProcessResult run = run_from_top("python3", {"tools/check_book.py", dir.string()});
        return run.out;
    };
    auto has = [](const std::string& out, const std::string& problem) {
        CAPTURE(problem);
        CHECK(out.find(problem) != std::string::npos);
    };
    // (a) A map link to a heading that does not exist, and a section without a row.
    const std::string readme = read_text(dir / "chapters/README.md");
    const long wrong_link = line_of(readme, "01-russian-roulette.md#the-estimator");
    const std::string geometry_row = "| 1.4 | ジオメトリファクタ |";
    rewrite("README.md", [&](std::string text) {
        text.replace(text.find("01-russian-roulette.md#the-estimator"), 36, "01-russian-roulette.md#the-estimatr");
        const auto row = text.find(geometry_row);
        REQUIRE(row != std::string::npos);
        return text.erase(row, text.find('\n', row) + 1 - row);
    });
    // (b) Chapter 7 at 600 lines passes, at 601 it fails.
    auto bdpt_lines = [&](long lines) {
        rewrite("07-bdpt.md", [&](std::string text) {
            while (line_count(text) > lines) text.erase(text.rfind('\n', text.size() - 2) + 1);
            while (line_count(text) < lines) text += "\n";
            return text;
        });
    };
    bdpt_lines(600);
    const std::string at_budget = problems();
    CHECK(at_budget.find("chapters/07-bdpt.md:600:") == std::string::npos);
    bdpt_lines(601);
    // (c) Lane words in chapter 3: one on a line of its own, and two pointer lines to
    // chapter 11 of which only the first is allowed.
    const std::string pointer = "The engine runs four lanes at once ([chapter 11](11-making-it-fast.md)).\n";
    const long lesson_lines = line_count(read_text(dir / "chapters/03-mis.md"));
    rewrite("03-mis.md", [&](std::string text) {
        return text + "\nEach lane of an AVX register holds one sample.\n" + pointer + pointer;
    });
    const std::string out = problems();
    fs::remove_all(dir);
    has(out, "chapters/README.md:" + std::to_string(wrong_link) +
                 ": 01-russian-roulette.md#the-estimatr: 01-russian-roulette.md has no heading with this anchor");
    has(out, "the lecture map has no row for section 1.4 ジオメトリファクタ");
    has(out, "chapters/07-bdpt.md:601: 601 lines, more than its budget of 600");
    has(out, "chapters/03-mis.md:" + std::to_string(lesson_lines + 2) + ": speaks of lanes (lane, AVX)");
    CHECK(out.find("chapters/03-mis.md:" + std::to_string(lesson_lines + 3) + ":") == std::string::npos);
    has(out, "chapters/03-mis.md:" + std::to_string(lesson_lines + 4) + ": speaks of lanes (four lanes at once)");
}
