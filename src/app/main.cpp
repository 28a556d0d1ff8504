// edubpt: the command line. `edubpt --help` lists the commands.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/algorithms.h"
#include "app/bench.h"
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
    if (a.spp < 0) throw InputError("--spp must be > 0");
    if (a.seconds < 0) throw InputError("--time must be > 0");
    if (a.threads < 0) throw InputError("--threads must be >= 0 (0: all cores)");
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

    RenderOptions options;
    options.seed = scene.render.seed;
    options.threads = a.threads;
    options.seconds = a.seconds;
    options.passes = a.seconds > 0 ? 0 : (a.spp > 0 ? a.spp : 16);

    if (!a.quiet) {
        std::fprintf(stderr, "edubpt: %s, %dx%d, %s, %d threads, seed %llu\n", a.scene.c_str(),
                     camera.width(), camera.height(), algo->name.c_str(), resolve_threads(a.threads),
                     static_cast<unsigned long long>(options.seed));
        for (const auto& line : describe_effects(scene)) std::fprintf(stderr, "  %s\n", line.c_str());
    }
    std::signal(SIGINT, on_sigint);
    ProgressBar bar(algo->unit, !a.quiet);
    const RenderResult r = render_passes(camera.width(), camera.height(), options,
                                         make_estimator(a.algo, scene, camera),
                                         [&](const ProgressInfo& p) { bar.update(p); });
    bar.finish();
    std::signal(SIGINT, SIG_DFL);

    const Image image = r.film.mean();
    for (const auto& o : outputs) write_image(o, image, a.exposure);
    const double rate = r.seconds > 0 ? double(r.counters.samples) / r.seconds : 0;
    std::fprintf(stderr, "%s%lld spp in %s (%s%s/s); rejected samples: %llu non-finite, %llu negative; wrote %s\n",
                 r.interrupted ? "interrupted: " : "", static_cast<long long>(r.film.passes()),
                 format_duration(r.seconds).c_str(), format_rate(rate).c_str(), algo->unit.c_str(),
                 static_cast<unsigned long long>(r.counters.non_finite),
                 static_cast<unsigned long long>(r.counters.negative), outputs.front().c_str());
    return r.interrupted ? kExitInterrupted : 0;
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

    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "measure the speed of every algorithm and of bare ray casting");
    add_bench_options(*bench, ba);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kExitBadInput;
    }
    try {
        if (*render) return run_render(ra);
        if (*bench) return run_bench(ba);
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
