// The contract of the engine's light tracers (chapter "Making it fast", section
// "The light tracers in the engine"): with the same random numbers, a row of
// light_trace_lens_hits_row() / light_trace_connect_row() (four light subpaths in
// flight) splats what the lesson's light_trace_lens_hits() / light_trace_connect()
// splat one light subpath at a time, pixel after pixel: the same pixels in the same
// order, the same values to a relative 1e-9, the same rays; and the images of
// `--engine fast` and `--engine lesson` agree pixel by pixel to the same 1e-9.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "app/algorithms.h"
#include "engine/light_tracing_engine.h"
#include "support/relative_difference.h"
#include "support/test_scenes.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

constexpr double kTolerance = 1e-9;

struct Case {
    const char* file;
    int width, height;
    double lens_radius = -1;  // >= 0: instead of the file's (a wide lens: many t = 0 crossings)
    int max_path_length = 0;
    bool russian_roulette = true;
    Sampler sampler = Sampler::Independent;
};
Scene case_scene(const Case& c) {
    Scene scene = small_scene(c.file, c.width, c.height);
    if (c.lens_radius >= 0) scene.camera.lens_radius = c.lens_radius;
    scene.render.max_path_length = c.max_path_length;
    scene.render.russian_roulette = c.russian_roulette;
    scene.render.sampler = c.sampler;
    scene.prepare();
    return scene;
}

struct Figures {
    long splats = 0, mismatches = 0;
    double worst = 0;  // the largest relative difference of a splat's value
};

// Every row of `passes` passes, both ways; the splats compared entry by entry.
void compare_rows(const Scene& scene, bool connect, int passes, Figures& f) {
    const Camera camera(scene.camera);
    const LightTracerEngineContext lt(scene, camera);
    const int width = camera.width();
    for (int pass = 0; pass < passes; ++pass)
        for (int py = 0; py < camera.height(); ++py) {
            SampleCounters lesson_counters, engine_counters;
            SplatBuffer lesson_splats, engine_splats;
            RowContext row{py, width, 11, pass, engine_counters, engine_splats, 0, nullptr, scene.render.sampler};
            for (int px = 0; px < width; ++px) {
                SampleContext ctx{row.pixel_rng(px), lesson_counters, lesson_splats, 0};
                const Vec3 v = connect ? light_trace_connect(scene, camera, lt.lights, ctx)
                                       : light_trace_lens_hits(scene, camera, lt.lights, ctx);
                CHECK(is_black(v));
            }
            std::vector<Vec3> out(width, Vec3(1));
            if (connect) light_trace_connect_row(lt, row, out.data());
            else light_trace_lens_hits_row(lt, row, out.data());
            for (const Vec3& v : out) CHECK(is_black(v));
            CHECK(engine_counters.rays == lesson_counters.rays);
            CHECK(engine_counters.shadow_rays == lesson_counters.shadow_rays);
            CHECK(engine_counters.lens_samples == lesson_counters.lens_samples);
            CHECK(engine_counters.rejected() == lesson_counters.rejected());
            const auto &a = engine_splats.entries(), &b = lesson_splats.entries();
            if (a.size() != b.size()) {
                ++f.mismatches;
                continue;
            }
            for (std::size_t i = 0; i < a.size(); ++i) {
                if (a[i].px != b[i].px || a[i].py != b[i].py) {
                    ++f.mismatches;
                    break;
                }
                ++f.splats;
                f.worst = std::max(f.worst, relative(a[i].value, b[i].value));
            }
        }
}

void check_contract(const Case* cases, std::size_t n, int passes) {
    for (const std::string algorithm : {"lt", "lt-connect"}) {
        long splats = 0;  // over all cases: lt's t = 0 needs a wide lens to score at all
        for (std::size_t i = 0; i < n; ++i) {
            const Case& c = cases[i];
            CAPTURE(algorithm);
            CAPTURE(std::string(c.file));
            CAPTURE(c.lens_radius);
            CAPTURE(c.max_path_length);
            const Scene scene = case_scene(c);
            Figures f;
            compare_rows(scene, algorithm == "lt-connect", passes, f);
            CHECK(f.mismatches == 0);
            CHECK(f.worst <= kTolerance);
            splats += f.splats;
            MESSAGE(algorithm << " " << c.file << ": " << f.splats << " splats, worst relative difference "
                              << f.worst);
        }
        CHECK(splats > 20);
    }
}

// The images of both engines, from the registry, through the render loop; returns
// how many pixels are lit (t = 0 lights none through a pinhole).
int check_images(const Case& c, int passes) {
    int lit = 0;
    const Scene scene = case_scene(c);
    const Camera camera(scene.camera);
    for (const char* algorithm : {"lt", "lt-connect"}) {
        CAPTURE(std::string(algorithm));
        CAPTURE(std::string(c.file));
        RenderOptions options;
        options.passes = passes;
        options.threads = 2;
        options.sampler = scene.render.sampler;
        AlgorithmOptions fast, lesson;
        lesson.code = CodePath::Lesson;
        const PixelEstimator a = make_estimator(algorithm, scene, camera, fast);
        const PixelEstimator b = make_estimator(algorithm, scene, camera, lesson);
        REQUIRE(a.row());
        REQUIRE(!b.row());
        const RenderResult ra = render_passes(camera.width(), camera.height(), options, a);
        const RenderResult rb = render_passes(camera.width(), camera.height(), options, b);
        const auto &pa = ra.film.mean().pixels, &pb = rb.film.mean().pixels;
        REQUIRE(pa.size() == pb.size());
        double worst = 0;
        for (std::size_t i = 0; i < pa.size(); ++i) {
            worst = std::max(worst, relative(pa[i], pb[i]));
            lit += !is_black(pa[i]);
        }
        CHECK(worst <= kTolerance);
        CHECK(ra.counters.rays == rb.counters.rays);
    }
    return lit;
}

}  // namespace

TEST_CASE("the engine's light tracers splat what the lesson's splat, on the Cornell box") {
    // A row of 13: the last lanes of a row run idle. The wide lens: t = 0 crossings.
    // Both samplers: the stratified one's numbers follow the pixel, the pass and the
    // order of draws, which the engine keeps.
    const Case cases[] = {{"scenes/cornell.toml", 13, 6},
                          {"scenes/cornell.toml", 17, 12, 25.0},
                          {"scenes/cornell.toml", 13, 6, -1, 0, true, Sampler::Sobol},
                          {"scenes/cornell.toml", 17, 12, 25.0, 0, true, Sampler::Sobol}};
    check_contract(cases, std::size(cases), 4);
    CHECK(check_images(cases[1], 4) > 20);
    CHECK(check_images(cases[3], 4) > 20);
}

TEST_CASE("the engine's light tracers splat what the lesson's splat, on every kind of scene" *
          doctest::test_suite("slow")) {
    const Case cases[] = {
        {"scenes/cornell.toml", 16, 12},
        {"scenes/cornell.toml", 16, 12, 25.0},
        {"scenes/cornell-pinhole.toml", 16, 12},
        {"scenes/small-light-glass.toml", 16, 12, 25.0},
        {"scenes/cornell.toml", 16, 12, 25.0, 1},
        {"scenes/cornell.toml", 16, 12, 25.0, 3},
        {"scenes/small-light-glass.toml", 16, 12, 25.0, 5, false},
        {"scenes/stability/camera-in-glass.toml", 16, 12},
        {"scenes/stability/light-in-glass.toml", 16, 12},
        {"scenes/stability/tir-trapped.toml", 16, 12},
        {"scenes/stability/touching-spheres.toml", 16, 12},
        {"scenes/stability/furnace-099.toml", 5, 3},
    };
    check_contract(cases, std::size(cases), 4);
    int lit = 0;
    for (const Case& c : cases) lit += check_images(c, 4);
    CHECK(lit > 100);
}
