#include "cli/bench.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/algorithms.h"
#include "app/flag_rules.h"
#include "app/bdpt_renderer.h"
#include "bdpt/bdpt.h"
#include "convergence/convergence.h"
#include "engine/scene_lanes.h"
#include "core/memory_budget.h"
#include "core/progress.h"
#include "core/scene_file.h"

namespace edubpt {

namespace {

constexpr double kMaxBenchSeconds = 3600;

// The engines of --engines, fast first whatever the order given.
std::vector<CodePath> parse_engines(const std::string& list) {
    std::vector<CodePath> engines;
    std::stringstream in(list);
    std::string name;
    while (std::getline(in, name, ','))
        if (const auto engine = parse_code_path(name)) engines.push_back(*engine);
        else throw std::invalid_argument("unknown engine \"" + name + "\" (fast or lesson)");
    if (engines.empty()) throw std::invalid_argument("no engine (fast, lesson or fast,lesson)");
    std::sort(engines.begin(), engines.end());
    engines.erase(std::unique(engines.begin(), engines.end()), engines.end());
    return engines;
}

struct Measurement {
    SampleCounters counters;
    std::int64_t passes = 0;
    double seconds = 0, cpu_seconds = 0;
    double per_second() const { return double(counters.samples) / seconds; }
};

Measurement measure(const std::string& name, const Scene& scene, const Camera& camera, CodePath engine,
                    const RenderOptions& options) {
    AlgorithmOptions ao;
    ao.code = engine;
    const double cpu_start = process_cpu_seconds();
    const RenderResult r =
        render_passes(camera.width(), camera.height(), options, make_estimator(name, scene, camera, ao));
    return {r.counters, r.film.passes(), r.seconds, process_cpu_seconds() - cpu_start};
}

// "pt   7.512 M paths/s   40.1 M rays/s   (... passes in 3.00 s; 3.756 M per CPU second)":
// tools/excerpts.py (bench_table), tools/bench-original, tools/bench-compare and
// tests/test_cli.cpp read these lines.
void print_rate(const std::string& label, const std::string& unit, const Measurement& m, const std::string& tail) {
    std::printf("%-10s %10.3f M %s/s   %8.1f M rays/s   (%lld passes in %.2f s; %.3f M per CPU second)%s\n",
                label.c_str(), m.per_second() / 1e6, unit.c_str(), double(m.counters.rays) / m.seconds / 1e6,
                static_cast<long long>(m.passes), m.seconds, double(m.counters.samples) / m.cpu_seconds / 1e6,
                tail.c_str());
}

}  // namespace

void add_bench_options(CLI::App& app, BenchArgs& a) {
    namespace fr = flag_rules;
    app.add_option("scene", a.scene, "scene file")->capture_default_str();
    app.add_option("--seconds", a.seconds, "time per measurement")
        ->check(fr::seconds(kMaxBenchSeconds, "3600"))
        ->capture_default_str();
    app.add_option("--threads", a.threads, "threads (0: all cores)")->check(fr::threads())->capture_default_str();
    app.add_option("--algos", a.algos,
                   "comma-separated algorithms to measure; bdpt is measured twice, the second time with "
                   "the per-strategy buffers on")
        ->check(fr::algorithm_list())
        ->capture_default_str();
    app.add_option("--strategy-max-length", a.strategy_max_length,
                   "path lengths with their own buffers in the second bdpt run")
        ->check(fr::strategy_max_length())
        ->capture_default_str();
    app.add_option("--engines", a.engines,
                   "fast (the engine), lesson (the chapters' plain code) or both: each algorithm is measured "
                   "with each, the lesson's line named NAME lesson with the engine's rate over the lesson's; "
                   "the buffers' run, the ray shares and the BDPT's ray budget are the engine's")
        ->check([](const std::string& list) {
            try {
                parse_engines(list);
                return std::string();
            } catch (const std::invalid_argument& e) {
                return std::string(e.what());
            }
        })
        ->capture_default_str();
    app.add_option("--sampler", a.sampler, fr::kSamplerHelp)->check(fr::sampler());
    app.add_option("--memory-limit", a.memory_limit_gib,
                   "refuse to start when the image buffers would take more than this many GiB")
        ->check(fr::memory_limit())
        ->capture_default_str();
}

namespace {

// The largest allocations, refused above --memory-limit before they are made: a
// render's images, and the BDPT's per-strategy buffers in its second run.
void check_bench_memory(const BenchArgs& a, const Camera& camera) {
    const int w = camera.width(), h = camera.height();
    std::size_t bytes = render_image_bytes(w, h);
    const bool bdpt = ("," + a.algos + ",").find(",bdpt,") != std::string::npos;
    if (bdpt) bytes += StrategyFilm::bytes_for(w, h, strategy_slot_count(a.strategy_max_length));
    check_memory(bytes, "bench at " + std::to_string(w) + "x" + std::to_string(h) + (bdpt ? " with per-strategy buffers" : ""),
                 a.memory_limit_gib);
}

// The BDPT once more, with every strategy's buffers filled as well: their cost.
void measure_strategy_buffers(const BenchArgs& a, const Scene& scene, int threads, const std::string& unit,
                              double fast_rate) {
    BdptSettings settings;
    settings.strategy_max_length = a.strategy_max_length;
    BdptRenderer renderer(scene, settings);
    renderer.render_for(a.seconds, threads);
    const double with = double(renderer.counters().samples) / renderer.seconds();
    std::printf("%-10s %10.3f M %s/s   with per-strategy buffers for lengths 1..%d (%.0f MiB): %+.0f %%\n",
                "bdpt+strat", with / 1e6, unit.c_str(), a.strategy_max_length,
                double(renderer.strategy_bytes()) / (1024.0 * 1024.0), 100.0 * (with / fast_rate - 1.0));
}

// What the algorithms' measurements leave for the comparisons after them.
struct AlgorithmRates {
    std::vector<std::pair<std::string, double>> ray_rates;  // fast engine, all but the BDPT
    SampleCounters bdpt_counters;                            // for the BDPT's ray budget
    double bdpt_seconds = 0;
};

// One algorithm with each engine: its rate lines, the lesson's beside the engine's.
void measure_algorithm(const BenchArgs& a, const std::string& name, const Scene& scene, const Camera& camera,
                       const RenderOptions& options, AlgorithmRates& rates) {
    const AlgorithmInfo& info = *find_algorithm(name);  // CLI11 checked the names
    double fast_rate = 0;
    for (CodePath engine : parse_engines(a.engines)) {
        const Measurement m = measure(name, scene, camera, engine, options);
        if (engine == CodePath::Lesson) {
            char ratio[64] = "";
            if (fast_rate > 0) std::snprintf(ratio, sizeof ratio, "   fast / lesson = %.2f", fast_rate / m.per_second());
            print_rate(name + " lesson", info.unit, m, ratio);
            continue;
        }
        print_rate(name, info.unit, m, "");
        fast_rate = m.per_second();
        if (name != "bdpt") {
            rates.ray_rates.emplace_back(name, double(m.counters.rays) / m.seconds);
            continue;
        }
        // Its rays are of two kinds: its ray budget, at the end. One BDPT sample:
        // one eye subpath, one light subpath, all their connections.
        rates.bdpt_counters = m.counters;
        rates.bdpt_seconds = m.seconds;
        measure_strategy_buffers(a, scene, options.threads, info.unit, fast_rate);
    }
}

// Bare ray casting (chapter results): Scene::intersect alone on random rays through
// the scene, one at a time and four at once. Each algorithm's ray rate as a
// fraction of the bare rate of the way it casts rays is what its bookkeeping
// around the rays (sampling, BSDFs, pdfs, MIS, splatting) leaves of it.
void compare_with_bare_rays(const BenchArgs& a, const Scene& scene, int threads, const AlgorithmRates& rates) {
    const double bare = bare_ray_rate(scene, threads, a.seconds);
    const double bare4 = bare_ray_rate(scene, threads, a.seconds, true);
    const double bare_shadow = bare_shadow_ray_rate(scene, threads, a.seconds);
    if (!(bare > 0 && bare4 > 0 && bare_shadow > 0)) {  // no ray cast in so short a time: no rate to divide by
        std::printf("bare-ray rates not measured: --seconds %g is too short to cast a ray; no ray shares\n", a.seconds);
        return;
    }
    std::printf("%-10s %10s   %8.1f M rays/s   (SceneLanes::intersect only, random rays through the scene)\n", "bare rays",
                "", bare / 1e6);
    std::printf("%-10s %10s   %8.1f M rays/s   (SceneLanes::intersect_rays, the same rays four at once)\n", "bare rays4",
                "", bare4 / 1e6);
    std::printf("%-10s %10s   %8.1f M rays/s   (SceneLanes::visible_from, random segments in the room, four "
                "sharing one end)\n",
                "bare shadow", "", bare_shadow / 1e6);
    for (const auto& [algo, rate] : rates.ray_rates) {
        const bool four = algo == "pt";  // the path tracer casts four rays at once
        std::printf("%-10s ray rate = %5.1f %% of the bare rate%s\n", algo.c_str(),
                    100.0 * rate / (four ? bare4 : bare), four ? " (four at once)" : "");
    }
    if (rates.bdpt_counters.samples == 0) return;
    // The BDPT's rays alone, cast at the bare rates (its own rays four at once as
    // intersect_rays, its connections as visible_from): a bound on its rate
    // that no bookkeeping around the rays can pass.
    const SampleCounters& c = rates.bdpt_counters;
    const double samples = double(c.samples);
    const double per_sample = double(c.rays - c.shadow_rays) / samples, shadow = double(c.shadow_rays) / samples;
    const double seconds = per_sample / bare4 + shadow / bare_shadow;  // per sample, all threads
    std::printf("bdpt       rays per sample: %.2f + %.2f shadow rays; at the bare rates they take %.0f %% of its "
                "time: at most %.2f M %s/s\n",
                per_sample, shadow, 100.0 * seconds * samples / rates.bdpt_seconds, 1e-6 / seconds,
                find_algorithm("bdpt")->unit.c_str());
}

}  // namespace

int run_bench(const BenchArgs& a) {
    SceneOverrides overrides;
    if (!a.sampler.empty()) overrides.sampler = *parse_sampler(a.sampler);  // CLI11 checked the name
    const Scene scene = with_overrides(load_scene(a.scene), overrides);
    const Camera camera(scene.camera);
    check_bench_memory(a, camera);
    const int threads = resolve_threads(a.threads);
    check_thread_stacks(threads, render_image_bytes(camera.width(), camera.height()));
    std::printf("machine: %s, %u hardware threads; using %d threads\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), threads);
    RenderOptions options;  // every measurement's: its time, its threads, the scene's sampler
    options.seconds = a.seconds;
    options.threads = threads;
    options.sampler = scene.render.sampler;
    std::printf("scene: %s at %dx%d; sampler: %s\n", a.scene.c_str(), camera.width(), camera.height(),
                sampler_name(options.sampler));
    AlgorithmRates rates;
    std::stringstream names(a.algos);
    for (std::string name; std::getline(names, name, ',');) measure_algorithm(a, name, scene, camera, options, rates);
    compare_with_bare_rays(a, scene, threads, rates);
    return 0;
}

}  // namespace edubpt
