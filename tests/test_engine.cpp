// The contract between the two layers (chapter "Making it fast"): with the same
// random numbers, the engine's BDPT (lanes, rows, cached MIS sums) and the
// lesson's (src/bdpt/lesson.cpp, plain code that computes every path's pdfs
// and weight by the lecture's formulas) build the same subpaths and give every connection (s, t) of every
// sample the same contribution and the same MIS weight, to a relative 1e-9;
// their images agree pixel by pixel to the same 1e-9.
#include <doctest/doctest.h>

#include <algorithm>
#include <map>

#include "app/bdpt_renderer.h"
#include "bdpt/bdpt.h"
#include "engine/bdpt_engine.h"
#include "support/relative_difference.h"
#include "support/test_scenes.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

// The scenes of the contract: the lecture's box with a thin lens and with a
// pinhole, the small light behind glass, and hard cases of chapter 9, each at
// a small resolution. Every connection's pdfs are computed from scratch (the
// lesson's way and the inspection's), so a sample costs the cube of its
// subpaths' length: the furnace's paths of about a hundred vertices get fewer
// pixels.
struct ContractScene {
    const char* file;
    int width, height;
    double lens_radius = -1;  // >= 0: instead of the file's
};
Scene contract_scene(const ContractScene& cs) {
    Scene scene = small_scene(cs.file, cs.width, cs.height);
    if (cs.lens_radius >= 0) {
        scene.camera.lens_radius = cs.lens_radius;
        scene.prepare();
    }
    return scene;
}
const ContractScene kScenes[] = {
    {"scenes/cornell.toml", 16, 12},
    {"scenes/cornell-pinhole.toml", 16, 12},
    // A wide aperture: light subpaths cross the lens often enough for t = 0.
    {"scenes/cornell.toml", 16, 12, 25.0},
    {"scenes/small-light-glass.toml", 16, 12},
    {"scenes/stability/camera-in-glass.toml", 16, 12},
    {"scenes/stability/light-in-glass.toml", 16, 12},
    {"scenes/stability/glass-grazing.toml", 16, 12},
    {"scenes/stability/tir-trapped.toml", 16, 12},
    {"scenes/stability/touching-spheres.toml", 16, 12},
    {"scenes/stability/furnace-099.toml", 3, 2},
};
const Heuristic kHeuristics[] = {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform};

// f(scene, heuristic, name) for every scene of the contract and every heuristic.
template <class F>
void for_each_case(F&& f) {
    for (const ContractScene& cs : kScenes)
        for (Heuristic h : kHeuristics) {
            const std::string name = std::string(cs.file) + (cs.lens_radius >= 0 ? " (wide lens) " : " ") +
                                     heuristic_name(h);
            CAPTURE(name);
            f(cs, contract_scene(cs), h, name);
        }
}
constexpr double kTolerance = 1e-9;

// Positions: relative to their size, and at least to 1 (a point near the origin).
double position_difference(const Vec3& a, const Vec3& b) {
    const auto largest = [](const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); };
    return largest(a - b) / std::max({1.0, largest(a), largest(b)});
}

// One connection as a layer made it: the two vertices it joins (the subpaths'
// ends z_{s-1} and z_s; every vertex is such an end in some connection), its
// unweighted contribution and its MIS weight. Whole paths would take memory
// cubic in the subpaths' length (furnace-099: paths of hundreds of vertices).
struct Connection {
    Vec3 first, second;
    Vec3 contribution;
    double weight = 0;
    std::size_t vertices = 0;
};
Connection connection_of(const ConnectionRecord& r) {
    const int k = static_cast<int>(r.path.size()) - 1;
    const int i = std::clamp(r.strategy.s - 1, 0, k - 1);  // s = 0: z_0 z_1; t = 0: z_{k-1} z_k
    return {r.path[i].p, r.path[i + 1].p, r.contribution, r.weight, r.path.size()};
}

// What one sample did: its connections by (s, t), its own value, its splats.
struct SampleTrace {
    std::map<std::pair<int, int>, Connection> connections;
    Vec3 value;
    std::vector<SplatBuffer::Entry> splats;
    Rng::State rng_after{};  // where its random stream stands: the same draws
    SampleCounters counters;
};

class TracedLayer {
public:
    TracedLayer(const Scene& scene, const Camera& camera, Heuristic h, CodePath engine) : engine_(engine) {
        BdptSettings settings;
        settings.heuristic = h;
        settings.inspect = [this](const ConnectionRecord& r) {
            if (r.status != ConnectionStatus::Contributes) return;  // the engine reports only these
            const auto [s, t] = r.strategy;
            const bool fresh = trace_.connections.emplace(std::make_pair(s, t), connection_of(r)).second;
            if (!fresh) ++duplicates;  // (s, t) is one connection per sample
        };
        context_ = std::make_unique<BdptContext>(scene, camera, settings);
        engine_context_ = std::make_unique<BdptEngineContext>(*context_);
    }
    SampleTrace sample(int px, int py, std::int64_t pass, std::uint64_t seed, Sampler sampler) {
        trace_ = {};
        SplatBuffer splats;
        const int width = context_->camera.width();
        SampleContext ctx{Rng::for_pixel(sampler, seed, pass, std::uint64_t(py) * width + px), trace_.counters,
                          splats, 0};
        trace_.value = engine_ == CodePath::Lesson ? bdpt_lesson_pixel(*context_, px, py, ctx)
                                                 : bdpt_pixel(*engine_context_, px, py, ctx);
        trace_.splats = splats.entries();
        trace_.rng_after = ctx.rng.state();
        return trace_;
    }
    int duplicates = 0;

private:
    CodePath engine_;
    std::unique_ptr<BdptContext> context_;
    std::unique_ptr<BdptEngineContext> engine_context_;
    SampleTrace trace_;
};

struct ContractFigures {
    long samples = 0, connections = 0, splats = 0;
    long by_kind[4] = {};  // s = 0, t = 0, t = 1, s and t >= 1
    long mismatched_samples = 0;  // other draws, other connections, or other splats
    double contribution = 0, weight = 0, position = 0, value = 0, splat = 0;  // worst relative differences
};

void compare(const SampleTrace& fast, const SampleTrace& lesson, ContractFigures& f) {
    ++f.samples;
    const auto same_stream = [](const Rng::State& a, const Rng::State& b) {
        return a.counter == b.counter && a.key == b.key && a.mirrored_pass == b.mirrored_pass && a.sampler == b.sampler;
    };
    if (!same_stream(fast.rng_after, lesson.rng_after) || fast.connections.size() != lesson.connections.size() ||
        fast.splats.size() != lesson.splats.size()) {
        ++f.mismatched_samples;
        return;
    }
    for (const auto& [key, a] : fast.connections) {
        const auto it = lesson.connections.find(key);
        if (it == lesson.connections.end() || it->second.vertices != a.vertices) {
            ++f.mismatched_samples;
            return;
        }
        const Connection& b = it->second;
        const auto [s, t] = key;
        ++f.connections;
        ++f.by_kind[s == 0 ? 0 : t == 0 ? 1 : t == 1 ? 2 : 3];
        f.position = std::max({f.position, position_difference(a.first, b.first),
                               position_difference(a.second, b.second)});
        f.contribution = std::max(f.contribution, relative(a.contribution, b.contribution));
        f.weight = std::max(f.weight, relative(a.weight, b.weight));
    }
    f.value = std::max(f.value, relative(fast.value, lesson.value));
    // Splats: the same pixels; the values to the tolerance.
    for (std::size_t i = 0; i < fast.splats.size(); ++i) {
        const auto &a = fast.splats[i], &b = lesson.splats[i];
        if (a.px != b.px || a.py != b.py) {
            ++f.mismatched_samples;
            return;
        }
        ++f.splats;
        f.splat = std::max(f.splat, relative(a.value, b.value));
    }
}

ContractFigures run_contract(const Scene& scene, Heuristic h, int passes, std::uint64_t seed,
                             Sampler sampler = Sampler::Independent) {
    const Camera camera(scene.camera);
    TracedLayer fast(scene, camera, h, CodePath::Engine), lesson(scene, camera, h, CodePath::Lesson);
    ContractFigures f;
    for (int pass = 0; pass < passes; ++pass)
        for (int py = 0; py < camera.height(); ++py)
            for (int px = 0; px < camera.width(); ++px)
                compare(fast.sample(px, py, pass, seed, sampler), lesson.sample(px, py, pass, seed, sampler), f);
    CHECK(fast.duplicates == 0);
    CHECK(lesson.duplicates == 0);
    return f;
}

// The contract on one case's figures: every sample traced, the same draws and
// connections, each within the tolerance; its connections counted by kind.
void check_contract(const ContractFigures& f, long samples, long totals[4]) {
    CHECK(f.samples == samples);
    CHECK(f.mismatched_samples == 0);
    CHECK(f.connections > 0);
    CHECK(f.position <= kTolerance);
    CHECK(f.contribution <= kTolerance);
    CHECK(f.weight <= kTolerance);
    CHECK(f.value <= kTolerance);
    CHECK(f.splat <= kTolerance);
    for (int k = 0; k < 4; ++k) totals[k] += f.by_kind[k];
}

// The contract for every case of for_each_case with heuristic in `heuristics`, each
// pixel's numbers made by `sampler`.
void check_connections(Sampler sampler, std::initializer_list<Heuristic> heuristics) {
    long totals[4] = {};
    for_each_case([&](const ContractScene& cs, const Scene& scene, Heuristic h, const std::string& name) {
        if (std::find(heuristics.begin(), heuristics.end(), h) == heuristics.end()) return;
        const ContractFigures f = run_contract(scene, h, 4, 7, sampler);
        check_contract(f, 4 * cs.width * cs.height, totals);
        MESSAGE(name << ": " << f.connections << " connections, " << f.splats << " splats; worst relative "
                     << "differences: contribution " << f.contribution << ", weight " << f.weight
                     << ", position " << f.position << ", own value " << f.value << ", splat " << f.splat);
    });
    // Every kind of strategy took part: s = 0, t = 0 (the lens scenes), t = 1, s, t >= 1.
    MESSAGE("connections compared: s = 0: " << totals[0] << ", t = 0: " << totals[1] << ", t = 1: " << totals[2]
                                            << ", s, t >= 1: " << totals[3]);
    for (long n : totals) CHECK(n > 20);
}

// The engine's row form (four samples in flight) against the lesson, image and
// per-strategy images, for the cases with heuristic in `heuristics`.
void check_images(Sampler sampler, std::initializer_list<Heuristic> heuristics) {
    for_each_case([&](const ContractScene&, const Scene& contract, Heuristic h, const std::string&) {
        if (std::find(heuristics.begin(), heuristics.end(), h) == heuristics.end()) return;
        Scene scene = contract;
        scene.render.sampler = sampler;
        BdptSettings settings;
        settings.heuristic = h;
        settings.strategy_max_length = 3;
        BdptRenderer fast(scene, settings, CodePath::Engine), lesson(scene, settings, CodePath::Lesson);
        // Without per-strategy buffers the engine adds a pixel's own contributions in
        // its lanes (add_own in src/engine/bdpt_engine.cpp), not one by one.
        BdptSettings plain_settings = settings;
        plain_settings.strategy_max_length = 0;
        BdptRenderer plain(scene, plain_settings, CodePath::Engine);
        fast.render(4, 2);  // the engine's row form, four samples in flight
        plain.render(4, 2);
        lesson.render(4, 2);
        const Image a = fast.image(), b = lesson.image(), c = plain.image();
        double worst = 0, worst_strategy = 0;
        int lit = 0;
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                worst = std::max({worst, relative(a.at(x, y), b.at(x, y)), relative(c.at(x, y), b.at(x, y))});
                lit += !is_black(a.at(x, y));
            }
        for (Strategy st : fast.strategies()) {
            const Image wa = fast.weighted(st), wb = lesson.weighted(st);
            for (int y = 0; y < a.height; ++y)
                for (int x = 0; x < a.width; ++x)
                    worst_strategy = std::max(worst_strategy, relative(wa.at(x, y), wb.at(x, y)));
        }
        CHECK(lit > 0);
        CHECK(worst <= kTolerance);
        CHECK(worst_strategy <= kTolerance);
        CHECK(fast.counters().rejected() == 0);
        CHECK(plain.counters().rejected() == 0);
        CHECK(lesson.counters().rejected() == 0);
    });
}

}  // namespace

TEST_CASE("the engine's BDPT equals the lesson's, connection by connection: two scenes, one pass") {
    // The contract below in short, for the quick label: the wide lens makes t = 0
    // connections, the glass specular vertices; every kind of strategy takes part.
    long totals[4] = {};
    const std::pair<ContractScene, Heuristic> cases[] = {{{"scenes/cornell.toml", 16, 12, 25.0}, Heuristic::Power},
                                                         {{"scenes/small-light-glass.toml", 12, 9}, Heuristic::Balance}};
    for (const auto& [cs, h] : cases) {
        CAPTURE(cs.file);
        check_contract(run_contract(contract_scene(cs), h, 1, 3), cs.width * cs.height, totals);
    }
    for (long n : totals) CHECK(n > 0);
}

TEST_CASE("the engine's BDPT equals the lesson's, connection by connection" * doctest::test_suite("slow")) {
    check_connections(Sampler::Independent, {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform});
}

// The sobol sampler's numbers (core/rng.h) are keyed by pixel, pass and the order of
// the draws, so the two layers, drawing in the same order, get the same ones.
TEST_CASE("with the sobol sampler, the engine's BDPT equals the lesson's, connection by connection" *
          doctest::test_suite("slow")) {
    check_connections(Sampler::Sobol, {Heuristic::Power});
}

TEST_CASE("the engine's and the lesson's BDPT images agree pixel by pixel" * doctest::test_suite("slow")) {
    check_images(Sampler::Independent, {Heuristic::Power, Heuristic::Balance, Heuristic::Uniform});
}

TEST_CASE("with the sobol sampler, the engine's and the lesson's BDPT images agree pixel by pixel" *
          doctest::test_suite("slow")) {
    check_images(Sampler::Sobol, {Heuristic::Power});
}
