// `edubpt render` (src/cli/render_command.h): flags -> outputs -> scene -> memory
// check -> render -> outputs written -> summary.
#include "cli/render_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/algorithms.h"
#include "app/flag_rules.h"
#include "app/bdpt_renderer.h"
#include "bdpt/bdpt.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/progress.h"
#include "core/render_rules.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

namespace edubpt {

namespace fr = flag_rules;

CLI::App* add_render_command(CLI::App& app, RenderArgs& a) {
    CLI::App* c = app.add_subcommand("render", "render a scene to an image");
    c->add_option("scene", a.scene, "scene file (TOML)")->required();
    std::string algo_help = "algorithm:";
    for (const auto& al : algorithms()) algo_help += "\n  " + al.name + ": " + al.description;
    c->add_option("--algo", a.algo, algo_help)->check(fr::algorithm())->capture_default_str();
    c->add_option("--spp", a.spp, "samples (passes) per pixel [default 16]")->check(fr::samples_per_pixel());
    c->add_option("--time", a.seconds, "render for this many seconds instead of --spp (whole passes)")
        ->check(fr::seconds());
    c->add_option("--threads", a.threads, "threads (0: all cores); the image does not depend on it")
        ->check(fr::threads())
        ->capture_default_str();
    c->add_option("--seed", a.seed, "random seed (default: the scene's render.seed)")->check(fr::seed());
    c->add_option("--sampler", a.sampler, fr::kSamplerHelp)->check(fr::sampler());
    c->add_option("--max-path-length", a.max_path_length,
                  "at most this many segments per path (0: no limit); overrides the scene")
        ->check(fr::max_path_length());
    c->add_flag("--no-russian-roulette", a.no_russian_roulette,
                "do not use Russian roulette (needs --max-path-length; biased)");
    c->add_option("-o,--output", a.outputs,
                  "output image(s): .png (sRGB), .pfm or .exr (linear HDR); repeatable [default SCENE.png]");
    c->add_option("--exposure", a.exposure, "PNG only: multiply by 2^EXPOSURE before sRGB")
        ->check(fr::exposure_stops())
        ->each([&a](const std::string&) { a.exposure_given = true; })
        ->capture_default_str();
    c->add_flag("-q,--quiet", a.quiet, "no progress bar");
    c->add_option("--heuristic", a.heuristic, "bdpt: MIS heuristic, power (beta = 2), balance or uniform")
        ->check(fr::bdpt_heuristic())
        ->each([&a](const std::string&) { a.heuristic_given = true; })
        ->capture_default_str();
    c->add_option("--engine", a.engine,
                  "fast: the engine (lanes, rows, caches); lesson: the plain code the chapters quote, "
                  "one sample at a time (slower, the same image to 1e-9)")
        ->check(fr::engine())
        ->capture_default_str();
    c->add_option("--strategies", a.strategies_dir,
                  "bdpt: write every strategy's weighted, unweighted and mean-weight image (linear EXR) "
                  "and the grids strategies*.png into directory DIR")
        ->check(fr::output_directory());
    c->add_option("--strategy-max-length", a.strategy_max_length,
                  "bdpt --strategies: path lengths 1..K get their own images (K = 5: 6 vertices)")
        ->check(fr::strategy_max_length())
        ->each([&a](const std::string&) { a.strategy_max_length_given = true; })
        ->capture_default_str();
    c->add_option("--memory-limit", a.memory_limit_gib,
                  "refuse to start when the image buffers would take more than this many GiB")
        ->check(fr::memory_limit())
        ->capture_default_str();
    return c;
}

namespace {

constexpr std::int64_t kDefaultSpp = 16;

// The rules between flags; CLI11 has checked each flag alone.
void check_flag_combinations(const RenderArgs& a) {
    if (a.spp > 0 && a.seconds > 0) throw InputError("--time", "give --time or --spp, not both");
    if (a.heuristic_given && a.algo != "bdpt")
        throw InputError("--heuristic", "only bdpt weighs strategies (the " + a.algo + " algorithm has none)");
    if (!a.strategies_dir.empty() && a.algo != "bdpt") throw InputError("--strategies", "needs --algo bdpt");
    if (a.strategy_max_length_given && a.strategies_dir.empty())
        throw InputError("--strategy-max-length", "needs --strategies DIR");
}

// The -o images (SCENE.png if none is given), each one writable and given once.
std::vector<std::string> checked_outputs(const RenderArgs& a) {
    std::vector<std::string> outputs = a.outputs;
    if (outputs.empty()) outputs.push_back(std::filesystem::path(a.scene).stem().string() + ".png");
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        check_output_file("-o", outputs[i]);
        std::error_code ec;
        const auto canonical = std::filesystem::weakly_canonical(outputs[i], ec);
        for (std::size_t j = 0; j < i; ++j)
            if (outputs[j] == outputs[i] || (!ec && std::filesystem::weakly_canonical(outputs[j], ec) == canonical))
                throw InputError("-o", outputs[i] + ": given twice");
    }
    // --exposure acts on the PNGs only (the -o images and the per-strategy grids).
    const bool png = !a.strategies_dir.empty() || std::any_of(outputs.begin(), outputs.end(), [](const std::string& o) {
                         return image_format_of(o) == ImageFormat::Png;
                     });
    if (a.exposure_given && !png) throw InputError("--exposure", "acts on PNG images only, and no -o is a .png");
    return outputs;
}

// The scene with the flags' settings, checked by the rules of render_rules.h, prepared.
Scene load_render_scene(const RenderArgs& a) {
    SceneOverrides o;
    if (!a.seed.empty()) o.seed = parse_seed("--seed", a.seed);
    if (!a.sampler.empty()) o.sampler = *parse_sampler(a.sampler);  // CLI11 checked the name
    if (a.max_path_length >= 0) o.max_path_length = a.max_path_length;
    if (a.no_russian_roulette) o.russian_roulette = false;
    const Scene scene = with_overrides(load_scene(a.scene), o);
    if (!paths_end(scene.render))
        throw InputError("--no-russian-roulette", "needs --max-path-length K (K > 0), or paths never end");
    if (a.algo == "bdpt" && a.engine == "lesson")
        if (const std::string problem = lesson_bdpt_length_problem(scene.render); !problem.empty())
            throw InputError("--engine", problem);
    return scene;
}

// What the flags and the scene decide about the render.
struct RenderPlan {
    const AlgorithmInfo* algo = nullptr;
    CodePath code = CodePath::Engine;
    Heuristic heuristic = Heuristic::Power;
    int threads = 0;                // resolved: 0 became the number of cores
    int strategy_max_length = 0;    // 0: no per-strategy buffers
    RenderOptions options;
};

RenderPlan plan_render(const RenderArgs& a, const Scene& scene) {
    RenderPlan p;
    p.algo = find_algorithm(a.algo);        // CLI11 checked the name,
    p.code = *parse_code_path(a.engine);     // this one
    p.heuristic = parse_heuristic(a.heuristic);  // and this one
    p.threads = resolve_threads(a.threads);
    if (!a.strategies_dir.empty()) {
        p.strategy_max_length = a.strategy_max_length;
        if (scene.render.max_path_length > 0)
            p.strategy_max_length = std::min(p.strategy_max_length, scene.render.max_path_length);
    }
    p.options.seed = scene.render.seed;
    p.options.sampler = scene.render.sampler;
    p.options.threads = a.threads;
    p.options.seconds = a.seconds;
    p.options.passes = a.seconds > 0 ? 0 : (a.spp > 0 ? a.spp : kDefaultSpp);
    return p;
}

// Bytes of one BDPT sample's subpaths at the longest path a thread may make, for
// the memory estimate: both subpaths, for the row form's four lanes and the
// one-sample scratch (an engine vertex is under 400 bytes).
std::size_t per_thread_path_bytes(int max_path_length) {
    return max_path_length > 0 ? std::size_t(max_path_length + 2) * 2 * 5 * 400 : 0;
}

// The largest allocations, refused above --memory-limit before they are made.
void check_render_memory(const RenderArgs& a, const Scene& scene, const Camera& camera, const RenderPlan& p) {
    const int w = camera.width(), h = camera.height();
    std::size_t bytes =
        render_image_bytes(w, h) + std::size_t(p.threads) * per_thread_path_bytes(scene.render.max_path_length);
    if (p.strategy_max_length > 0) bytes += StrategyFilm::bytes_for(w, h, strategy_slot_count(p.strategy_max_length));
    check_memory(bytes,
                 "rendering " + std::to_string(w) + "x" + std::to_string(h) +
                     (p.strategy_max_length > 0 ? " with per-strategy buffers" : ""),
                 a.memory_limit_gib);
    check_thread_stacks(p.threads, bytes);
}

void print_start(const RenderArgs& a, const Scene& scene, const Camera& camera, const RenderPlan& p) {
    for (const auto& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    if (a.quiet) return;
    std::fprintf(stderr, "edubpt: %s, %dx%d, %s (%s code), %d threads, seed %llu\n", a.scene.c_str(), camera.width(),
                 camera.height(), p.algo->name.c_str(), code_path_name(p.code), p.threads,
                 static_cast<unsigned long long>(p.options.seed));
    for (const auto& line : describe_effects(scene)) std::fprintf(stderr, "  %s\n", line.c_str());
}

// A finished (or interrupted) render.
struct Rendered {
    Image image;
    SampleCounters counters;
    double seconds = 0;
    std::int64_t passes = 0;
    bool interrupted = false;
    std::unique_ptr<BdptRenderer> renderer;  // the BDPT's, kept for the per-strategy images
};

// The BDPT's progressive renderer: the same image, and the per-strategy buffers.
Rendered render_bdpt(const RenderArgs& a, const Scene& scene, const RenderPlan& p, ProgressBar& bar) {
    BdptSettings settings;
    settings.heuristic = p.heuristic;
    settings.strategy_max_length = p.strategy_max_length;
    Rendered r;
    r.renderer = std::make_unique<BdptRenderer>(scene, settings, p.code);
    BdptRenderer& renderer = *r.renderer;
    if (!a.quiet && renderer.has_strategies())
        std::fprintf(stderr, "  per-strategy buffers: path lengths 1..%d, %.1f MiB\n", p.strategy_max_length,
                     double(renderer.strategy_bytes()) / (1024.0 * 1024.0));
    auto on_progress = [&bar](const ProgressInfo& info) { bar.update(info); };
    r.interrupted = !(a.seconds > 0 ? renderer.render_for(a.seconds, a.threads, on_progress)
                                    : renderer.render(p.options.passes, a.threads, on_progress));
    bar.finish();
    r.image = renderer.image();
    r.counters = renderer.counters();
    r.seconds = renderer.seconds();
    r.passes = renderer.passes();
    return r;
}

// Every other algorithm: its pixel estimator in the render loop.
Rendered render_estimator(const RenderArgs& a, const Scene& scene, const Camera& camera, const RenderPlan& p,
                          ProgressBar& bar) {
    AlgorithmOptions ao;
    ao.heuristic = p.heuristic;
    ao.code = p.code;
    const RenderResult result = render_passes(camera.width(), camera.height(), p.options,
                                              make_estimator(a.algo, scene, camera, ao),
                                              [&bar](const ProgressInfo& info) { bar.update(info); });
    bar.finish();
    Rendered r;
    r.image = result.film.mean();
    r.counters = result.counters;
    r.seconds = result.seconds;
    r.passes = result.film.passes();
    r.interrupted = result.interrupted;
    return r;
}

std::string comma_separated(const std::vector<std::string>& items) {
    std::string list;
    for (const auto& item : items) list += (list.empty() ? "" : ", ") + item;
    return list;
}

// What the outputs cannot hold, and an image that shows nothing, said before they are written.
void warn_about_image(const RenderArgs& a, const std::vector<std::string>& outputs, const Rendered& r) {
    const UnwritablePixels unwritable = unwritable_pixels(r.image);
    if (unwritable.total() > 0)
        std::fprintf(stderr,
                     "edubpt: warning: %zu pixels are not finite and %zu are above the 32-bit float range (3.4e38): "
                     "PFM and EXR hold them as infinity or NaN, PNG as white or black\n",
                     unwritable.non_finite, unwritable.above_float);
    // What the files hold: a pixel finite in double may be 0 in 32-bit floats, or in 8-bit sRGB.
    std::vector<std::string> black;
    for (const auto& o : outputs)
        if (writes_black(r.image, image_format_of(o), a.exposure)) black.push_back(o);
    if (r.passes > 0 && !black.empty())
        std::fprintf(stderr, "edubpt: warning: the image is black (every pixel written is 0) in %s: check the camera "
                             "(sensitivity, lens) and the lights\n", comma_separated(black).c_str());
}

struct Written {
    OutputsWritten images;  // the -o images
    std::vector<std::string> not_written;  // the per-strategy images, when a signal stopped them
    std::vector<std::string> strategy_failures;
    std::size_t strategy_files = 0;
};

// The outputs, the -o images first, written in turn (core/stop_signals.h). A render
// stopped before its first pass is over has nothing to write: the files already
// there are left as they are.
Written write_outputs(const RenderArgs& a, const std::vector<std::string>& outputs, const Rendered& r) {
    Written w;
    const bool strategies = r.renderer && r.renderer->has_strategies();
    if (r.passes == 0) {
        w.images.not_written = outputs;
        if (strategies) w.not_written.push_back("the per-strategy images in " + a.strategies_dir);
        return w;
    }
    const bool signalled_before_writing = stop_signal() != 0;
    std::vector<Output> images;
    for (const auto& o : outputs) images.push_back({o, [&a, &r, o] { write_image(o, r.image, a.exposure); }});
    w.images = write_in_turn(images);
    if (!strategies) return w;
    auto keep_writing = [signalled_before_writing] { return may_write_next(signalled_before_writing); };
    if (!keep_writing()) {
        w.not_written.push_back("the per-strategy images in " + a.strategies_dir);
        return w;
    }
    w.strategy_files =
        write_strategy_images(*r.renderer, a.strategies_dir, a.exposure, keep_writing, &w.strategy_failures).size();
    if (!keep_writing()) w.not_written.push_back("the rest of the per-strategy images in " + a.strategies_dir);
    return w;
}

// The last lines: what was rendered, at what rate, what was written and what not.
// False when a file could not be written.
bool print_summary(const RenderArgs& a, const RenderPlan& p, const Rendered& r, const Written& w) {
    std::vector<std::string> wrote = w.images.written;
    if (w.strategy_files > 0)
        wrote.push_back(std::to_string(w.strategy_files) + " per-strategy images in " + a.strategies_dir);
    const double rate = r.seconds > 0 ? double(r.counters.samples) / r.seconds : 0;
    std::fprintf(stderr, "%s%lld spp in %s (%s%s/s); rejected samples: %llu non-finite, %llu negative; wrote %s\n",
                 r.interrupted ? "interrupted: " : "", static_cast<long long>(r.passes),
                 format_duration(r.seconds).c_str(), format_rate(rate).c_str(), p.algo->unit.c_str(),
                 static_cast<unsigned long long>(r.counters.non_finite),
                 static_cast<unsigned long long>(r.counters.negative),
                 wrote.empty() ? "nothing" : comma_separated(wrote).c_str());
    OutputsWritten all = w.images;
    all.not_written.insert(all.not_written.end(), w.not_written.begin(), w.not_written.end());
    all.failed.insert(all.failed.end(), w.strategy_failures.begin(), w.strategy_failures.end());
    if (r.passes == 0 && !all.not_written.empty()) {
        std::fprintf(stderr, "edubpt: interrupted before the first pass ended: not written: %s; the files there are "
                             "as they were\n", comma_separated(all.not_written).c_str());
        all.not_written.clear();
    }
    report_outputs("edubpt", all);
    if (r.counters.rejected() > 0)
        std::fprintf(stderr, "edubpt: warning: %llu contributions were not finite or negative and were left out\n",
                     static_cast<unsigned long long>(r.counters.rejected()));
    return all.failed.empty();
}

}  // namespace

int run_render_command(const RenderArgs& a) {
    check_flag_combinations(a);
    const std::vector<std::string> outputs = checked_outputs(a);
    const Scene scene = load_render_scene(a);
    const Camera camera(scene.camera);
    const RenderPlan plan = plan_render(a, scene);
    check_render_memory(a, scene, camera, plan);
    print_start(a, scene, camera, plan);

    install_stop_handlers();  // until the end: the outputs are written under it too
    ProgressBar bar(plan.algo->unit, !a.quiet);
    const Rendered rendered =
        a.algo == "bdpt" ? render_bdpt(a, scene, plan, bar) : render_estimator(a, scene, camera, plan, bar);
    warn_about_image(a, outputs, rendered);
    const Written written = write_outputs(a, outputs, rendered);
    const bool none_failed = print_summary(a, plan, rendered, written);
    if (stop_signal() != 0) return exit_status_for(stop_signal());
    return none_failed ? 0 : 1;
}

}  // namespace edubpt
