// edubpt: the command line. `edubpt --help` lists the commands.
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/algorithms.h"
#include "app/bench.h"
#include "app/inspect_command.h"
#include "convergence/converge_command.h"
#include "bdpt/bdpt.h"
#include "core/image.h"
#include "core/progress.h"
#include "core/scene_file.h"

using namespace edubpt;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

struct RenderArgs {
    std::string scene;
    std::string algo = "pt";
    std::int64_t spp = 0;
    double seconds = 0;
    int threads = 0;
    std::int64_t seed = -1;
    int max_path_length = -1;
    bool no_russian_roulette = false;
    std::vector<std::string> outputs;
    double exposure = 0;
    bool quiet = false;
    bool spp_given = false, seconds_given = false, seed_given = false, max_path_length_given = false;
    std::string heuristic = "power";
    std::string engine = "fast";
    std::string strategies_dir;
    int strategy_max_length = 5;
};

void on_sigint(int) {
    if (interrupt_flag().exchange(true)) std::_Exit(kExitInterrupted);  // second Ctrl-C: now
}

// Problems the user can fix: printed as one line, exit status 2.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void check_output_path(const std::string& path) {
    try {
        image_format_of(path);
    } catch (const std::runtime_error& e) {
        throw InputError(std::string("-o ") + e.what());
    }
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
        throw InputError("-o " + path + ": directory " + dir.string() + " does not exist");
}

int run_render(const RenderArgs& a) {
    const AlgorithmInfo* algo = find_algorithm(a.algo);
    if (!algo) throw InputError("--algo " + a.algo + ": unknown algorithm (see edubpt render --help)");
    // Ranges, so that no number is silently replaced, crashes or never ends.
    constexpr std::int64_t kMaxSpp = 1'000'000'000;
    constexpr double kMaxSeconds = 1e6;  // 11.6 days
    constexpr int kMaxThreads = 1024;
    if (a.spp_given && (a.spp < 1 || a.spp > kMaxSpp))
        throw InputError("--spp must be between 1 and " + std::to_string(kMaxSpp));
    if (a.seconds_given && !(a.seconds > 0 && a.seconds <= kMaxSeconds))
        throw InputError("--time must be a number of seconds > 0 and <= 1e6");
    if (a.threads < 0 || a.threads > kMaxThreads)
        throw InputError("--threads must be between 0 (all cores) and " + std::to_string(kMaxThreads));
    if (a.seed_given && a.seed < 0) throw InputError("--seed must be >= 0");
    if (a.max_path_length_given && a.max_path_length < 0)
        throw InputError("--max-path-length must be >= 0 (0: no limit)");
    if (!std::isfinite(a.exposure)) throw InputError("--exposure must be a finite number");
    std::vector<std::string> outputs = a.outputs;
    if (outputs.empty()) outputs.push_back(std::filesystem::path(a.scene).stem().string() + ".png");
    for (const auto& o : outputs) check_output_path(o);

    Scene scene = load_scene(a.scene);
    if (a.seed >= 0) scene.render.seed = static_cast<std::uint64_t>(a.seed);
    if (a.max_path_length >= 0) scene.render.max_path_length = a.max_path_length;
    if (a.no_russian_roulette) scene.render.russian_roulette = false;
    if (!scene.render.russian_roulette && scene.render.max_path_length == 0)
        throw InputError("--no-russian-roulette needs --max-path-length K (K > 0), or paths never end");
    scene.prepare();
    const Camera camera(scene.camera);
    Heuristic heuristic;
    try {
        heuristic = parse_heuristic(a.heuristic);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--heuristic: ") + e.what());
    }
    if (heuristic == Heuristic::Maximum && a.algo == "bdpt")
        throw InputError("--heuristic maximum: the BDPT's ratio recurrence supports power, balance and uniform");
    if (!a.strategies_dir.empty() && a.algo != "bdpt")
        throw InputError("--strategies needs --algo bdpt");
    if (a.strategy_max_length < 1) throw InputError("--strategy-max-length must be >= 1");
    int strategy_max_length = a.strategy_max_length;
    if (scene.render.max_path_length > 0)
        strategy_max_length = std::min(strategy_max_length, scene.render.max_path_length);

    const Engine engine = *parse_engine(a.engine);  // CLI11 checked the name

    RenderOptions options;
    options.seed = scene.render.seed;
    options.threads = a.threads;
    options.seconds = a.seconds;
    options.passes = a.seconds > 0 ? 0 : (a.spp > 0 ? a.spp : 16);

    if (!a.quiet) {
        std::fprintf(stderr, "edubpt: %s, %dx%d, %s (%s code), %d threads, seed %llu\n", a.scene.c_str(),
                     camera.width(), camera.height(), algo->name.c_str(), engine_name(engine),
                     resolve_threads(a.threads), static_cast<unsigned long long>(options.seed));
        for (const auto& line : describe_effects(scene)) std::fprintf(stderr, "  %s\n", line.c_str());
    }
    std::signal(SIGINT, on_sigint);
    ProgressBar bar(algo->unit, !a.quiet);
    auto on_progress = [&](const ProgressInfo& p) { bar.update(p); };
    Image image;
    SampleCounters counters;
    double seconds = 0;
    std::int64_t passes = 0;
    bool interrupted = false;
    if (a.algo == "bdpt") {
        // The progressive renderer: the same image, and the per-strategy buffers.
        BdptSettings settings;
        settings.heuristic = heuristic;
        settings.engine = engine;
        if (!a.strategies_dir.empty()) settings.strategy_max_length = strategy_max_length;
        BdptRenderer renderer(scene, settings);
        if (!a.quiet && renderer.has_strategies())
            std::fprintf(stderr, "  per-strategy buffers: path lengths 1..%d, %.1f MiB\n", strategy_max_length,
                         double(renderer.strategy_bytes()) / (1024.0 * 1024.0));
        interrupted = !(a.seconds > 0 ? renderer.render_for(a.seconds, a.threads, on_progress)
                                      : renderer.render(options.passes, a.threads, on_progress));
        bar.finish();
        image = renderer.image();
        counters = renderer.counters();
        seconds = renderer.seconds();
        passes = renderer.passes();
        if (renderer.has_strategies()) {
            const auto files = write_strategy_images(renderer, a.strategies_dir, a.exposure);
            std::fprintf(stderr, "wrote %zu per-strategy images and the grid %s/strategies.png\n", files.size(),
                         a.strategies_dir.c_str());
        }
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
    std::signal(SIGINT, SIG_DFL);

    for (const auto& o : outputs) write_image(o, image, a.exposure);
    const double rate = seconds > 0 ? double(counters.samples) / seconds : 0;
    std::fprintf(stderr, "%s%lld spp in %s (%s%s/s); rejected samples: %llu non-finite, %llu negative; wrote %s\n",
                 interrupted ? "interrupted: " : "", static_cast<long long>(passes),
                 format_duration(seconds).c_str(), format_rate(rate).c_str(), algo->unit.c_str(),
                 static_cast<unsigned long long>(counters.non_finite),
                 static_cast<unsigned long long>(counters.negative), outputs.front().c_str());
    if (counters.rejected() > 0)
        std::fprintf(stderr, "edubpt: warning: %llu contributions were not finite or negative and were left out\n",
                     static_cast<unsigned long long>(counters.rejected()));
    return interrupted ? kExitInterrupted : 0;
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
                       "bdpt --strategies: path lengths 1..K get their own images (K = 5: 6 vertices)")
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
        return app.exit(e) == 0 ? 0 : kExitBadInput;
    }
    ra.spp_given = render->count("--spp") > 0;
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
    } catch (const InputError& e) {
        std::fprintf(stderr, "edubpt: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "edubpt: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
