// Chapter "bdpt": the MIS weights (they sum to one, the recurrence equals the
// explicit products, the renderer's cached sums equal both), every strategy
// alone against the path tracer's transport of its path length, the combined
// image against the path tracer, and the per-strategy images' bookkeeping.
#include <doctest/doctest.h>

#include <map>

#include "app/algorithms.h"
#include "app/bdpt_renderer.h"
#include "bdpt/bdpt.h"
#include "engine/bdpt_engine.h"
#include "core/scene_file.h"
#include "support/camera_quadrature.h"
#include "support/image_compare.h"
#include "support/test_scenes.h"
#include "probability/probability.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

Batches pt_batches(const Scene& scene, int batches, int passes, std::uint64_t seed) {
    const Camera camera(scene.camera);
    std::uint64_t rejected = 0;
    Batches b = render_batches(camera.width(), camera.height(), make_estimator("pt", scene, camera), batches, passes,
                               seed, &rejected);
    CHECK(rejected == 0);
    return b;
}

// BDPT in batches (batch b: seed + b); optionally the per-strategy images.
struct BdptBatches {
    Batches image;
    std::map<std::pair<int, int>, Batches> unweighted, weighted;
};
BdptBatches bdpt_batches(Scene scene, BdptSettings settings, int batches, int passes, std::uint64_t seed,
                         CodePath engine = CodePath::Engine) {
    BdptBatches out;
    for (int b = 0; b < batches; ++b) {
        scene.render.seed = seed + static_cast<std::uint64_t>(b);
        BdptRenderer r(scene, settings, engine);
        r.render(passes);
        CHECK(r.counters().rejected() == 0);  // no sample is ever dropped
        out.image.images.push_back(r.image());
        for (Strategy st : r.strategies()) {
            out.unweighted[{st.s, st.t}].images.push_back(r.unweighted(st));
            out.weighted[{st.s, st.t}].images.push_back(r.weighted(st));
        }
    }
    return out;
}

}  // namespace

TEST_CASE("MIS weights of the renderer's paths: sum to 1, recurrence = explicit pdfs = renderer" * doctest::test_suite("slow")) {
    for (const char* file : {"scenes/cornell.toml", "scenes/cornell-pinhole.toml", "scenes/small-light-glass.toml"}) {
        for (Heuristic h : {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform}) {
            const std::string name = std::string(file) + " " + heuristic_name(h);
            CAPTURE(name);
            Scene scene = small_scene(file, 24, 18);
            BdptSettings settings;
            settings.heuristic = h;
            int records = 0, specular_paths = 0, long_paths = 0, failures = 0;
            double worst_sum = 0, worst_explicit = 0, worst_renderer = 0;
            std::string worst_case;
            const bool pinhole = scene.camera.lens_radius == 0;
            settings.inspect = [&](const ConnectionRecord& r) {
                if (r.status != ConnectionStatus::Contributes) return;
                ++records;
                const int k = r.pdfs.length();
                long_paths += k >= 5;
                for (unsigned char sp : r.pdfs.specular) specular_paths += sp;
                double sum = 0;
                for (int s = 0; s <= k + 1; ++s) {
                    // The recurrence starts from a strategy that made the path: skip
                    // the ones whose pdf is 0 (their weight is 0).
                    double p = 1;
                    for (int j = 0; j < s; ++j) p *= r.pdfs.light[j];
                    for (int j = s; j <= k; ++j) p *= r.pdfs.eye[j];
                    if (!(p > 0) || !strategy_possible(r.pdfs, s)) {
                        if (mis_weight_explicit(r.pdfs, s, h) != 0) ++failures;
                        continue;
                    }
                    const double w = mis_weight(r.pdfs, s, h);
                    sum += w;
                    const double d = std::abs(w - mis_weight_explicit(r.pdfs, s, h));
                    if (d > worst_explicit) {
                        worst_explicit = d;
                        worst_case = "k=" + std::to_string(k) + " s=" + std::to_string(s) + " w=" + std::to_string(w);
                        for (int j = 0; j <= k; ++j)
                            worst_case += " [" + std::to_string(r.pdfs.light[j]) + "," + std::to_string(r.pdfs.eye[j]) + "," +
                                          std::to_string(r.pdfs.specular[j]) + "]";
                    }
                }
                worst_sum = std::max(worst_sum, std::abs(sum - 1.0));
                worst_renderer = std::max(worst_renderer, std::abs(r.weight - mis_weight(r.pdfs, r.strategy.s, h)) / r.weight);
                // A pinhole cannot be hit: t = 0 gets weight 0 and never happens.
                if (pinhole && (r.strategy.t == 0 || mis_weight_explicit(r.pdfs, k + 1, h) != 0)) ++failures;
            };
            BdptRenderer renderer(scene, settings);
            renderer.render(2, 1);  // one thread: the callback above is not thread-safe
            CHECK(records > 1000);
            CHECK(specular_paths > 0);
            CHECK(long_paths > 0);
            CHECK(failures == 0);
            CHECK(worst_sum < 1e-9);
            CAPTURE(worst_case);
            CHECK(worst_explicit < 1e-9);
            CHECK(worst_renderer < 1e-7);  // the cached sums against the pdfs from scratch
        }
    }
}

TEST_CASE("the lesson's pdfs, stored on the subpaths' vertices and completed per connection, are path_pdfs' bits") {
    // strategy_path_pdfs (src/bdpt/lesson.cpp) takes each vertex's pdf in its own
    // subpath's direction from the vertex and computes only the others; path_pdfs
    // computes all of them from the path's geometry. The same calls of pdf_area
    // with the same points: the same bits, for every kind of strategy.
    long by_kind[4] = {};  // s = 0, t = 0, t = 1, s and t >= 1, over all scenes
    for (const char* file : {"scenes/cornell.toml", "scenes/cornell-pinhole.toml", "scenes/small-light-glass.toml"}) {
        CAPTURE(std::string(file));
        Scene scene = small_scene(file, 16, 12);
        if (scene.camera.lens_radius > 0) scene.camera.lens_radius = 25;  // wide: t = 0 crossings
        scene.prepare();
        const Camera camera(scene.camera);
        const LightSampler lights(scene);
        BdptSettings settings;
        long records = 0, differing = 0;
        settings.inspect = [&](const ConnectionRecord& r) {
            if (r.status != ConnectionStatus::Contributes) return;
            ++records;
            const auto [s, t] = r.strategy;
            ++by_kind[s == 0 ? 0 : t == 0 ? 1 : t == 1 ? 2 : 3];
            const PathPdfs scratch = path_pdfs(scene, camera, lights, r.path);
            differing += scratch.light != r.pdfs.light || scratch.eye != r.pdfs.eye ||
                         scratch.specular != r.pdfs.specular;
        };
        const BdptContext bc(scene, camera, settings);
        SampleCounters counters;
        SplatBuffer splats;
        for (int pass = 0; pass < 2; ++pass)
            for (int py = 0; py < camera.height(); ++py)
                for (int px = 0; px < camera.width(); ++px) {
                    SampleContext ctx{Rng(3, pixel_stream(pass, std::uint64_t(py) * camera.width() + px)), counters,
                                      splats, 0};
                    bdpt_lesson_pixel(bc, px, py, ctx);
                }
        CHECK(records > 500);
        CHECK(differing == 0);
    }
    for (long n : by_kind) CHECK(n > 0);
}

TEST_CASE("MIS weights of random paths: sum to 1 and the recurrence equals the explicit pdfs") {
    // Paths that no renderer made: random points on random spheres of the box.
    const Scene scene = small_scene("scenes/cornell.toml", 16, 12);
    const Camera camera(scene.camera);
    const LightSampler lights(scene);
    Rng rng(99);
    int tested = 0;
    double worst_sum = 0, worst_explicit = 0;
    for (int n = 0; n < 20000; ++n) {
        const int k = 1 + static_cast<int>(rng.uniform() * 7);
        std::vector<PathPoint> z(k + 1);
        const int light = scene.emitters[0];
        const Sphere& ls = scene.spheres[light];
        z[0].n = kUniformSphere.sample(rng);
        z[0].p = ls.center + z[0].n * ls.radius;
        z[0].sphere = light;
        z[0].role = VertexRole::Light;
        for (int i = 1; i < k; ++i) {
            // A random point inside the box, pushed onto a random sphere along a random direction.
            const Vec3 o{10 + 80 * rng.uniform(), 5 + 70 * rng.uniform(), 20 + 120 * rng.uniform()};
            const auto hit = scene.intersect(o, kUniformSphere.sample(rng), -1);
            if (!hit) break;
            z[i] = {hit->position, hit->normal, hit->sphere, VertexRole::Surface};
        }
        z[k] = {camera.sample_lens(rng), camera.axis(), -1, VertexRole::Lens};
        const PathPdfs pdfs = path_pdfs(scene, camera, lights, z);
        double sum = 0;
        bool any = false;
        for (int s = 0; s <= k + 1; ++s) {
            double p = 1;
            for (int j = 0; j < s; ++j) p *= pdfs.light[j];
            for (int j = s; j <= k; ++j) p *= pdfs.eye[j];
            if (!(p > 0) || !strategy_possible(pdfs, s)) continue;
            any = true;
            for (Heuristic h : {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform}) {
                const double w = mis_weight(pdfs, s, h);
                worst_explicit = std::max(worst_explicit, std::abs(w - mis_weight_explicit(pdfs, s, h)));
                if (h == Heuristic::Power) sum += w;
            }
        }
        if (!any) continue;
        ++tested;
        worst_sum = std::max(worst_sum, std::abs(sum - 1.0));
    }
    CHECK(tested > 1000);
    CHECK(worst_sum < 1e-9);
    CHECK(worst_explicit < 1e-9);
}

TEST_CASE("each strategy alone, unweighted, agrees with the path tracer's transport of its length" * doctest::test_suite("slow")) {
    // Without specular surfaces every strategy can make every path (t = 0 with
    // the thin lens too). Path tracing with at most k and k - 1 segments from the
    // same seeds differ by exactly its paths of length k.
    Scene scene = diffuse_cornell(32, 24);
    const int K = 5;  // paths of up to 6 vertices, as in the grid
    BdptSettings settings;
    settings.strategy_max_length = K;
    const BdptBatches bd = bdpt_batches(scene, settings, 24, 96, 500);
    std::map<int, Batches> pt_length;
    Batches previous;
    for (int k = 1; k <= K; ++k) {
        Scene s = scene;
        s.render.max_path_length = k;
        const Batches upto = pt_batches(s, 24, 96, 600);
        pt_length[k] = k == 1 ? upto : upto.combine(previous, -1.0);
        previous = upto;
    }
    for (int k = 1; k <= K; ++k)
        for (int s = 0; s <= k + 1; ++s) {
            const int t = k + 1 - s;
            CAPTURE(s);
            CAPTURE(t);
            const Comparison c = compare_images(bd.unweighted.at({s, t}), pt_length[k], 16, 12);
            INFO(describe(c));
            CHECK(agree(c));
        }
}

TEST_CASE("BDPT agrees with path tracing, for the power and the balance heuristic (and uniform weights)" * doctest::test_suite("slow")) {
    for (const std::string file : {"scenes/cornell.toml", "scenes/small-light-glass.toml"}) {
        CAPTURE(file);
        const Scene scene = small_scene(file.c_str(), 64, 48);
        // The small light seen through the glass ball makes the path tracer's caustic
        // heavy-tailed: rare paths carry it. At 128 passes per batch its batch
        // variance could miss them (a caustic block at 0.0019 against the BDPT's
        // 0.0070, z = 5.7, where a 40000-pass path tracer gives 0.0060), so the
        // path tracer gets 8 times the passes there.
        const bool caustic = file == "scenes/small-light-glass.toml";
        const Batches pt = pt_batches(scene, 24, caustic ? 1024 : 128, 700);
        for (Heuristic h : {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform}) {
            const std::string heuristic = heuristic_name(h);
            CAPTURE(heuristic);
            BdptSettings settings;
            settings.heuristic = h;
            const BdptBatches bd = bdpt_batches(scene, settings, 24, 12, 800);
            const Comparison c = compare_images(bd.image, pt, 8, 8);
            INFO(describe(c));
            if (h != Heuristic::Uniform) {
                CHECK(agree(c));
            } else {
                // Uniform weights give every strategy its share, the noisiest too:
                // rare, large values whose block variances 24 batches cannot
                // estimate. Only the whole image and the spread of z are checked.
                CHECK(std::abs(c.whole_z) < 4.0);
                CHECK(c.mean_z2 < 1.2 + 4.0 * std::sqrt(2.0 / c.blocks));
            }
        }
    }
}

namespace {

// The image's mean against the camera's response to that radiance; `sharpness` is the
// largest standard error allowed, as a fraction of the expected value (the test can tell
// a bias of 4 times that).
void check_furnace(const Scene& s, bool glass, CodePath engine, int passes, double sharpness) {
    const Camera camera(s.camera);
    double expected = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x)
            expected += uniform_radiance_response(camera, x, y) * (glass ? 2.25 : 1.0);
    expected /= camera.pixel_count();
    const BdptBatches bd = bdpt_batches(s, BdptSettings{}, 16, passes, 900, engine);
    const RegionEstimate e = region_estimate(bd.image, 0, 0, camera.width(), camera.height(), 1);
    CAPTURE(code_path_name(engine));
    CAPTURE(glass);
    CAPTURE(e.mean);
    CAPTURE(expected);
    CHECK(std::abs(e.mean - expected) < 4.5 * std::sqrt(e.variance));
    CHECK(std::sqrt(e.variance) < sharpness * expected);
}

}  // namespace

TEST_CASE("white furnace: BDPT sees Le / (1 - rho), also through glass") {
    for (double lens : {5.0, 0.0}) {
        for (bool glass : {false, true}) {
            CAPTURE(lens);
            check_furnace(furnace_scene(lens, glass), glass, CodePath::Engine, 8, 0.02);
        }
    }
}

TEST_CASE("white furnace: the lesson's BDPT sees Le / (1 - rho), also through glass") {
    // The chapter's code, quickly: fewer samples than above, sharp enough to see an 18 %
    // error (tests/test_engine.cpp, a slow test, holds the engine to it connection by
    // connection).
    for (bool glass : {false, true}) check_furnace(furnace_scene(5.0, glass), glass, CodePath::Lesson, 2, 0.04);
}

TEST_CASE("the weighted per-strategy images add up to the final image, whatever the threads") {
    Scene scene = small_scene("scenes/cornell.toml", 40, 30);
    BdptSettings settings;
    settings.strategy_max_length = 4;
    BdptRenderer one(scene, settings), two(scene, settings);
    one.render(3, 1);
    for (int p = 0; p < 3; ++p) two.render(1, 2);  // progressive, two threads: the same numbers
    const Image final_image = one.image();
    CHECK(final_image.pixels == two.image().pixels);
    Image sum(40, 30);
    for (Strategy st : one.strategies()) {
        const Image w = one.weighted(st);
        CHECK(w.pixels == two.weighted(st).pixels);
        for (std::size_t i = 0; i < w.pixels.size(); ++i) sum.pixels[i] += w.pixels[i];
        // The mean weight lies in [0, 1].
        for (const Vec3& m : one.mean_weight(st).pixels) CHECK((m.x >= 0 && m.x <= 1 + 1e-6));
    }
    const Image rest = one.longer_paths();
    double worst = 0, total = 0;
    for (std::size_t i = 0; i < sum.pixels.size(); ++i) {
        const Vec3 d = sum.pixels[i] + rest.pixels[i] - final_image.pixels[i];
        worst = std::max(worst, std::abs(d.x) + std::abs(d.y) + std::abs(d.z));
        total += final_image.pixels[i].x + final_image.pixels[i].y + final_image.pixels[i].z;
    }
    CHECK(total > 0);
    CHECK(worst < 1e-12 * total);  // equal up to the order of the additions
    // The per-pixel accessor reports the same numbers.
    const auto at = one.pixel_strategies(20, 15);
    REQUIRE(at.size() == one.strategies().size());
    for (const auto& ps : at) CHECK(ps.weighted == one.weighted(ps.strategy).at(20, 15));
    CHECK(one.counters().rejected() == 0);
}


TEST_CASE("a cancelled pass leaves nothing of itself: the passes before it stay, or with buffers all start over") {
    Scene scene = small_scene("scenes/cornell.toml", 40, 30);
    for (int K : {0, 3}) {
        CAPTURE(K);
        // Stopped in its first chunk (one thread: the first connection that reaches
        // a pixel sets the flag, the other chunks are skipped): part of a pass.
        std::atomic<bool> cancel{false};
        bool arm = false;
        BdptSettings settings;
        settings.strategy_max_length = K;
        settings.inspect = [&](const ConnectionRecord& r) {
            if (arm && r.status == ConnectionStatus::Contributes) cancel = true;
        };
        BdptRenderer r(scene, settings), fresh(scene, settings);
        r.render(2, 1);
        const Image before = r.image();
        const std::uint64_t samples = r.counters().samples;
        arm = true;
        CHECK_FALSE(r.render_pass(&cancel, 1));
        CHECK(cancel);
        if (K == 0) {
            CHECK(r.passes() == 2);
            CHECK(r.image().pixels == before.pixels);
            CHECK(r.counters().samples == samples);
        } else {  // the stopped pass's own contributions were in the buffers: gone with them
            CHECK(r.passes() == 0);
            CHECK(r.strategy_film() == nullptr);
            CHECK(r.counters().samples == 0);
        }
        // Rendering on gives the numbers of a renderer that was never stopped.
        arm = false;
        cancel = false;
        const std::int64_t passes = r.passes() + 2;
        while (r.passes() < passes) REQUIRE(r.render_pass(&cancel, 1));
        fresh.render(passes, 1);
        CHECK(r.image().pixels == fresh.image().pixels);
        CHECK(r.counters().samples == fresh.counters().samples);
        for (Strategy st : fresh.strategies()) CHECK(r.weighted(st).pixels == fresh.weighted(st).pixels);
        if (K > 0) CHECK(r.longer_paths_at(20, 15) == fresh.longer_paths().at(20, 15));
    }
}

TEST_CASE("the per-strategy buffers at 640x480 fit in 512 MiB") {
    const double mib = 1024.0 * 1024.0;
    // K = 5 (paths of up to 6 vertices): 25 strategies and the slot for longer paths.
    CHECK(strategy_slot_count(5) == 26);
    CHECK(StrategyFilm::bytes_for(640, 480, strategy_slot_count(5)) / mib == doctest::Approx(335.2).epsilon(1e-3));
    CHECK(StrategyFilm::bytes_for(640, 480, strategy_slot_count(6)) / mib == doctest::Approx(438.3).epsilon(1e-3));
    CHECK(StrategyFilm::bytes_for(640, 480, strategy_slot_count(6)) / mib < 512);
    // The slots name every (s, t) once, in order.
    int slot = 0;
    for (int k = 1; k <= 6; ++k)
        for (int s = 0; s <= k + 1; ++s, ++slot) {
            CHECK(strategy_slot({s, k + 1 - s}) == slot);
            CHECK(strategy_of_slot(slot).s == s);
            CHECK(strategy_of_slot(slot).t == k + 1 - s);
        }
}

TEST_CASE("four samples in flight give bit for bit the image of one sample at a time") {
    // bdpt_pixels_of_row() against bdpt_pixel(): the same streams, the same
    // arithmetic, so the same image, splats and ray count, also where the row's
    // width is not a multiple of the four lanes, with glass, a mirror, a pinhole,
    // a length limit and without Russian roulette.
    struct Case {
        const char* file;
        int max_path_length;
        bool russian_roulette;
    };
    for (const Case c : {Case{"scenes/cornell.toml", 0, true}, Case{"scenes/small-light-glass.toml", 0, true},
                         Case{"scenes/cornell-pinhole.toml", 0, true}, Case{"scenes/cornell.toml", 3, true},
                         Case{"scenes/small-light-glass.toml", 4, false}}) {
        for (const int width : {61, 3}) {
            for (const Heuristic h : {Heuristic::Power, Heuristic::Balance}) {
                Scene scene = load_scene(c.file);
                scene.camera.width = width;
                scene.camera.height = 23;
                scene.render.max_path_length = c.max_path_length;
                scene.render.russian_roulette = c.russian_roulette;
                scene.prepare();
                const Camera camera(scene.camera);
                BdptSettings settings;
                settings.heuristic = h;
                const BdptContext bc(scene, camera, settings);
                const BdptEngineContext engine(bc);
                RenderOptions options;
                options.passes = 4;
                options.threads = 2;
                const PixelEstimator both = bdpt_estimator(bc, CodePath::Engine);
                REQUIRE(both.row());
                const PixelEstimator one_at_a_time = [&](int px, int py, SampleContext& ctx) {
                    return bdpt_pixel(engine, px, py, ctx);
                };
                const RenderResult rows = render_passes(width, 23, options, both);
                const RenderResult pixels = render_passes(width, 23, options, one_at_a_time);
                CAPTURE(c.file);
                CAPTURE(c.max_path_length);
                CAPTURE(width);
                const auto& a = rows.film.mean().pixels;
                const auto& b = pixels.film.mean().pixels;
                REQUIRE(a.size() == b.size());
                int differ = 0;
                for (std::size_t i = 0; i < a.size(); ++i) differ += !(a[i] == b[i]);
                CHECK(differ == 0);
                CHECK(rows.counters.rays == pixels.counters.rays);
                CHECK(rows.counters.lens_samples == pixels.counters.lens_samples);
                CHECK(rows.counters.samples == pixels.counters.samples);
                CHECK(rows.counters.non_finite == 0);
                CHECK(rows.counters.rays > 5 * rows.counters.samples);  // subpaths and connections
            }
        }
    }
}
