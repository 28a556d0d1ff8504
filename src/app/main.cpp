// edubpt: the command line. `edubpt --help` lists the commands.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/algorithms.h"
#include "app/bench.h"
#include "app/inspect_command.h"
#include "app/cli_errors.h"
#include "convergence/converge_command.h"
#include "bdpt/bdpt.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/memory_budget.h"
#include "core/progress.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

using namespace edubpt;

namespace {

struct RenderArgs {
    std::string scene;
    std::string algo = "pt";
    std::int64_t spp = 0;
    double seconds = 0;
    int threads = 0;
    std::string seed;  // text: all of the unsigned 64-bit range, nothing clamped
    int max_path_length = -1;
    bool no_russian_roulette = false;
    std::vector<std::string> outputs;
    double exposure = 0;
    bool quiet = false;
    bool spp_given = false, seconds_given = false, seed_given = false, max_path_length_given = false;
    bool heuristic_given = false, strategy_max_length_given = false;
    std::string heuristic = "power";
    std::string engine = "fast";
    std::string strategies_dir;
    int strategy_max_length = 5;
    double memory_limit_gib = kDefaultMemoryLimitGiB;
};

// Per-strategy images for path lengths 1 .. this at most: 3 files per strategy, and
// 44 bytes per pixel and slot (10: 229 files, 85 slots, 1.1 GiB at 640x480).
constexpr int kMaxStrategyLength = 10;

// Bytes of one BDPT sample's subpaths at the longest path a thread may make, for
// the memory estimate: both subpaths, for the row form's four lanes and the
// one-sample scratch (an engine vertex is under 400 bytes).
std::size_t per_thread_path_bytes(int max_path_length) {
    return max_path_length > 0 ? std::size_t(max_path_length + 2) * 2 * 5 * 400 : 0;
}

// Everything about the flags that needs no file: before the scene is read.
void check_render_flags(const RenderArgs& a) {
    if (!find_algorithm(a.algo)) throw InputError("--algo", a.algo + ": unknown algorithm (see edubpt render --help)");
    // Ranges, so that no number is silently replaced, crashes or never ends.
    constexpr std::int64_t kMaxSpp = 1'000'000'000;
    constexpr double kMaxSeconds = 1e6;  // 11.6 days
    constexpr int kMaxThreads = 1024;
    if (a.spp_given && a.seconds_given) throw InputError("--time", "give --time or --spp, not both");
    if (a.spp_given && (a.spp < 1 || a.spp > kMaxSpp))
        throw InputError("--spp", "must be between 1 and " + std::to_string(kMaxSpp));
    if (a.seconds_given && !(a.seconds > 0 && a.seconds <= kMaxSeconds))
        throw InputError("--time", "must be a number of seconds > 0 and <= 1e6");
    if (a.threads < 0 || a.threads > kMaxThreads)
        throw InputError("--threads", "must be between 0 (all cores) and " + std::to_string(kMaxThreads));
    if (a.seed_given) parse_seed("--seed", a.seed);
    if (a.max_path_length_given)
        if (const std::string problem = max_path_length_problem(a.max_path_length); !problem.empty())
            throw InputError("--max-path-length", problem);
    if (!(std::abs(a.exposure) <= 64)) throw InputError("--exposure", "must be a number of stops within +-64");
    check_memory_limit_flag(a.memory_limit_gib);
    if (a.heuristic_given && a.algo != "bdpt")
        throw InputError("--heuristic", "only bdpt weighs strategies (the " + a.algo + " algorithm has none)");
    try {
        if (parse_heuristic(a.heuristic) == Heuristic::Maximum && a.algo == "bdpt")
            throw InputError("--heuristic", "maximum: the BDPT's ratio recurrence supports power, balance and uniform");
    } catch (const std::invalid_argument& e) {
        if (dynamic_cast<const InputError*>(&e)) throw;
        throw InputError("--heuristic", e.what());
    }
    if (!a.strategies_dir.empty() && a.algo != "bdpt") throw InputError("--strategies", "needs --algo bdpt");
    if (a.strategy_max_length_given && a.strategies_dir.empty())
        throw InputError("--strategy-max-length", "needs --strategies DIR");
    if (a.strategy_max_length < 1 || a.strategy_max_length > kMaxStrategyLength)
        throw InputError("--strategy-max-length", "must be in 1.." + std::to_string(kMaxStrategyLength));
}

// Every output can be written: before any work.
void check_render_outputs(const RenderArgs& a, const std::vector<std::string>& outputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        check_output_file("-o", outputs[i]);
        std::error_code ec;
        const auto canonical = std::filesystem::weakly_canonical(outputs[i], ec);
        for (std::size_t j = 0; j < i; ++j)
            if (outputs[j] == outputs[i] || (!ec && std::filesystem::weakly_canonical(outputs[j], ec) == canonical))
                throw InputError("-o", outputs[i] + ": given twice");
    }
    if (!a.strategies_dir.empty()) check_creatable_directory("--strategies", a.strategies_dir);
}

int run_render(const RenderArgs& a) {
    check_render_flags(a);
    std::vector<std::string> outputs = a.outputs;
    if (outputs.empty()) outputs.push_back(std::filesystem::path(a.scene).stem().string() + ".png");
    check_render_outputs(a, outputs);

    Scene scene = load_scene(a.scene);
    if (a.seed_given) scene.render.seed = parse_seed("--seed", a.seed);
    if (a.max_path_length >= 0) scene.render.max_path_length = a.max_path_length;
    if (a.no_russian_roulette) scene.render.russian_roulette = false;
    if (!paths_end(scene.render))
        throw InputError("--no-russian-roulette", "needs --max-path-length K (K > 0), or paths never end");
    if (a.algo == "bdpt" && a.engine == "lesson")
        if (const std::string problem = lesson_bdpt_length_problem(scene.render); !problem.empty())
            throw InputError("--engine", problem);
    scene.prepare();
    const Camera camera(scene.camera);
    const Heuristic heuristic = parse_heuristic(a.heuristic);  // checked above
    int strategy_max_length = a.strategy_max_length;
    if (scene.render.max_path_length > 0)
        strategy_max_length = std::min(strategy_max_length, scene.render.max_path_length);

    // The largest allocations, before they are made.
    const int threads = resolve_threads(a.threads);
    std::size_t bytes = render_image_bytes(camera.width(), camera.height()) +
                        std::size_t(threads) * per_thread_path_bytes(scene.render.max_path_length);
    if (!a.strategies_dir.empty())
        bytes += StrategyFilm::bytes_for(camera.width(), camera.height(), strategy_slot_count(strategy_max_length));
    check_memory(bytes, "rendering " + std::to_string(camera.width()) + "x" + std::to_string(camera.height()) +
                            (a.strategies_dir.empty() ? "" : " with per-strategy buffers"),
                 a.memory_limit_gib);

    const Engine engine = *parse_engine(a.engine);  // CLI11 checked the name
    const AlgorithmInfo* algo = find_algorithm(a.algo);

    RenderOptions options;
    options.seed = scene.render.seed;
    options.threads = a.threads;
    options.seconds = a.seconds;
    options.passes = a.seconds > 0 ? 0 : (a.spp > 0 ? a.spp : 16);

    for (const auto& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    if (!a.quiet) {
        std::fprintf(stderr, "edubpt: %s, %dx%d, %s (%s code), %d threads, seed %llu\n", a.scene.c_str(),
                     camera.width(), camera.height(), algo->name.c_str(), engine_name(engine), threads,
                     static_cast<unsigned long long>(options.seed));
        for (const auto& line : describe_effects(scene)) std::fprintf(stderr, "  %s\n", line.c_str());
    }
    install_stop_handlers();  // until the end: the outputs are written under it too
    ProgressBar bar(algo->unit, !a.quiet);
    auto on_progress = [&](const ProgressInfo& p) { bar.update(p); };
    Image image;
    SampleCounters counters;
    double seconds = 0;
    std::int64_t passes = 0;
    bool interrupted = false;
    std::unique_ptr<BdptRenderer> renderer;  // kept for the per-strategy images
    if (a.algo == "bdpt") {
        // The progressive renderer: the same image, and the per-strategy buffers.
        BdptSettings settings;
        settings.heuristic = heuristic;
        settings.engine = engine;
        if (!a.strategies_dir.empty()) settings.strategy_max_length = strategy_max_length;
        renderer = std::make_unique<BdptRenderer>(scene, settings);
        if (!a.quiet && renderer->has_strategies())
            std::fprintf(stderr, "  per-strategy buffers: path lengths 1..%d, %.1f MiB\n", strategy_max_length,
                         double(renderer->strategy_bytes()) / (1024.0 * 1024.0));
        interrupted = !(a.seconds > 0 ? renderer->render_for(a.seconds, a.threads, on_progress)
                                      : renderer->render(options.passes, a.threads, on_progress));
        bar.finish();
        image = renderer->image();
        counters = renderer->counters();
        seconds = renderer->seconds();
        passes = renderer->passes();
    } else {
        AlgorithmOptions ao;
        ao.heuristic = heuristic;
        ao.engine = engine;
        const RenderResult r = render_passes(camera.width(), camera.height(), options,
                                             make_estimator(a.algo, scene, camera, ao), on_progress);
        bar.finish();
        image = r.film.mean();
        counters = r.counters;
        seconds = r.seconds;
        passes = r.film.passes();
        interrupted = r.interrupted;
    }

    // What the outputs cannot hold, and an image that shows nothing, said before they are written.
    const UnwritablePixels unwritable = unwritable_pixels(image);
    if (unwritable.total() > 0)
        std::fprintf(stderr,
                     "edubpt: warning: %zu pixels are not finite and %zu are above the 32-bit float range (3.4e38): "
                     "PFM and EXR hold them as infinity or NaN, PNG as white or black\n",
                     unwritable.non_finite, unwritable.above_float);
    if (passes > 0 && std::all_of(image.pixels.begin(), image.pixels.end(), [](const Vec3& v) { return is_black(v); }))
        std::fprintf(stderr, "edubpt: warning: the image is black (every pixel is 0): check the camera "
                             "(sensitivity, lens) and the lights\n");

    // The outputs, the -o images first. A signal during the writing lets the file
    // being written finish and stops before the next one (a second signal, or one
    // after a signal that stopped the render, stops at once: see core/stop_signals.h).
    const bool signalled_before_writing = stop_signal() != 0;
    auto keep_writing = [&] { return signalled_before_writing || stop_signal() == 0; };
    std::vector<std::string> written, not_written;
    for (const auto& o : outputs) {
        if (!keep_writing()) {
            not_written.push_back(o);
            continue;
        }
        write_image(o, image, a.exposure);
        written.push_back(o);
    }
    std::size_t strategy_files = 0;
    if (renderer && renderer->has_strategies()) {
        if (keep_writing()) {
            const auto files = write_strategy_images(*renderer, a.strategies_dir, a.exposure, keep_writing);
            strategy_files = files.size();
            if (!keep_writing())
                not_written.push_back("the rest of the per-strategy images in " + a.strategies_dir);
        } else {
            not_written.push_back("the per-strategy images in " + a.strategies_dir);
        }
    }
    std::string wrote;
    for (const auto& w : written) wrote += (wrote.empty() ? "" : ", ") + w;
    if (strategy_files > 0)
        wrote += (wrote.empty() ? "" : ", ") + std::to_string(strategy_files) + " per-strategy images in " +
                 a.strategies_dir;
    const double rate = seconds > 0 ? double(counters.samples) / seconds : 0;
    std::fprintf(stderr, "%s%lld spp in %s (%s%s/s); rejected samples: %llu non-finite, %llu negative; wrote %s\n",
                 interrupted ? "interrupted: " : "", static_cast<long long>(passes),
                 format_duration(seconds).c_str(), format_rate(rate).c_str(), algo->unit.c_str(),
                 static_cast<unsigned long long>(counters.non_finite),
                 static_cast<unsigned long long>(counters.negative), wrote.empty() ? "nothing" : wrote.c_str());
    if (!not_written.empty()) {
        std::string list;
        for (const auto& n : not_written) list += (list.empty() ? "" : ", ") + n;
        std::fprintf(stderr, "edubpt: interrupted while writing: not written: %s\n", list.c_str());
    }
    if (counters.rejected() > 0)
        std::fprintf(stderr, "edubpt: warning: %llu contributions were not finite or negative and were left out\n",
                     static_cast<unsigned long long>(counters.rejected()));
    return stop_signal() != 0 ? exit_status_for(stop_signal()) : 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"edubpt: a small bidirectional path tracer that follows a lecture, chapter by chapter.\n"
                 "Scenes are TOML files (see scenes/cornell.toml)."};
    app.require_subcommand(1);
    app.footer("Run `edubpt COMMAND --help` for a command's options.");

    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render a scene to an image");
    render->add_option("scene", ra.scene, "scene file (TOML)")->required();
    std::string algo_help = "algorithm:";
    for (const auto& al : algorithms()) algo_help += "\n  " + al.name + ": " + al.description;
    render->add_option("--algo", ra.algo, algo_help)->capture_default_str();
    render->add_option("--spp", ra.spp, "samples (passes) per pixel [default 16]");
    render->add_option("--time", ra.seconds, "render for this many seconds instead of --spp (whole passes)");
    render->add_option("--threads", ra.threads, "threads (0: all cores); the image does not depend on it")
        ->capture_default_str();
    render->add_option("--seed", ra.seed, "random seed (default: the scene's render.seed)");
    render->add_option("--max-path-length", ra.max_path_length,
                       "at most this many segments per path (0: no limit); overrides the scene");
    render->add_flag("--no-russian-roulette", ra.no_russian_roulette,
                     "do not use Russian roulette (needs --max-path-length; biased)");
    render->add_option("-o,--output", ra.outputs,
                       "output image(s): .png (sRGB), .pfm or .exr (linear HDR); repeatable [default SCENE.png]");
    render->add_option("--exposure", ra.exposure, "PNG only: multiply by 2^EXPOSURE before sRGB")
        ->capture_default_str();
    render->add_flag("-q,--quiet", ra.quiet, "no progress bar");
    render->add_option("--heuristic", ra.heuristic, "bdpt: MIS heuristic, power (beta = 2), balance or uniform")
        ->capture_default_str();
    render->add_option("--engine", ra.engine,
                       "fast: the engine (lanes, rows, caches); lesson: the plain code the chapters quote, "
                       "one sample at a time (slower, the same image to 1e-9)")
        ->check(CLI::IsMember({"fast", "lesson"}))
        ->capture_default_str();
    render->add_option("--strategies", ra.strategies_dir,
                       "bdpt: write every strategy's weighted, unweighted and mean-weight image (linear EXR) "
                       "and the grids strategies*.png into directory DIR");
    render->add_option("--strategy-max-length", ra.strategy_max_length,
                       "bdpt --strategies: path lengths 1..K get their own images (K = 5: 6 vertices; at most " +
                           std::to_string(kMaxStrategyLength) + ")")
        ->capture_default_str();
    render->add_option("--memory-limit", ra.memory_limit_gib,
                       "refuse to start when the image buffers would take more than this many GiB")
        ->capture_default_str();

    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "measure the speed of every algorithm and of bare ray casting");
    add_bench_options(*bench, ba);

    ConvergeArgs ca;
    CLI::App* converge = add_converge_command(app, ca);

    InspectArgs ia;
    CLI::App* inspect = add_inspect_command(app, ia);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return report_parse_error(app, e, "edubpt");
    }
    ra.spp_given = render->count("--spp") > 0;
    ra.heuristic_given = render->count("--heuristic") > 0;
    ra.strategy_max_length_given = render->count("--strategy-max-length") > 0;
    ra.seconds_given = render->count("--time") > 0;
    ra.seed_given = render->count("--seed") > 0;
    ra.max_path_length_given = render->count("--max-path-length") > 0;
    try {
        if (*render) return run_render(ra);
        if (*bench) return run_bench(ba);
        if (*converge) return run_converge_command(ca);
        if (*inspect) return run_inspect_command(ia);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {  // InputError: "--flag: message"
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "edubpt: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
