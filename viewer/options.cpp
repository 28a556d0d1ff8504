#include "viewer/options.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/algorithms.h"
#include "app/cli_errors.h"
#include "app/flag_rules.h"
#include "core/input_error.h"
#include "core/scene_file.h"
#include "viewer/backend.h"

namespace edubpt::viewer {

namespace {

// --font-size: 0 (ImGui's own small font) or 6 to 64 pixels.
CLI::Validator font_size_rule() {
    return flag_rules::number_rule<double>("0 or [6, 64]", [](double v) -> std::string {
        if (v == 0 || (v >= 6 && v <= 64)) return "";
        std::ostringstream found;
        found << v;
        return "must be 0 (ImGui's default font) or in [6, 64], found " + found.str();
    });
}

// What the render does: algorithm, its settings, when it stops.
void add_render_options(CLI::App& app, ViewerArgs& a) {
    app.add_option("scene", a.scene, "scene file (TOML)")->required();
    std::string algo_help = "algorithm (default: bdpt when built, else pt):";
    for (const auto& al : algorithms()) algo_help += "\n  " + al.name + ": " + al.description;
    app.add_option("--algo", a.algorithm, algo_help);
    app.add_option("--heuristic", a.heuristic, "MIS heuristic of the BDPT: power, balance or uniform")
        ->check(flag_rules::bdpt_heuristic())
        ->capture_default_str();
    app.add_option("--engine", a.engine,
                   "fast: the engine (lanes, rows, caches); lesson: the plain code the chapters quote (slower, "
                   "the same image to 1e-9)")
        ->check(flag_rules::engine())
        ->capture_default_str();
    app.add_option("--max-path-length", a.max_path_length, "at most this many segments (0: no limit)")
        ->check(flag_rules::max_path_length());
    app.add_option("--focus-distance", a.focus_distance, "lens to the plane in focus (A); default: the scene's")
        ->check(flag_rules::number_in(1e-6, 1e9));
    app.add_option("--lens-radius", a.lens_radius, "lens radius (0: pinhole); default: the scene's")
        ->check(flag_rules::lens_radius());
    app.add_flag("--no-keep-brightness", a.no_keep_brightness,
                 "changing the lens radius changes the exposure too, as on a real camera");
    app.add_option("--seed", a.seed, "random seed (default: the scene's)")->check(flag_rules::seed());
    app.add_option("--sampler", a.sampler, flag_rules::kSamplerHelp)->check(flag_rules::sampler());
    app.add_option("--threads", a.threads, "render threads (0: all cores)")
        ->check(flag_rules::threads())
        ->capture_default_str();
    app.add_option("--spp", a.spp, "stop at this many samples per pixel (0: render until paused)")
        ->check(flag_rules::number_in(0, 1e9));
    app.add_option("--grid-length", a.grid_length, "per-strategy images for path lengths 1 .. K (BDPT)")
        ->check(flag_rules::whole_number_in(1, 8))
        ->capture_default_str();
    app.add_flag("--paused", a.start_paused, "start paused");
    app.add_option("--memory-limit", a.memory_limit_gib,
                   "refuse to start when the image and per-strategy buffers would take more than this many GiB")
        ->check(flag_rules::memory_limit())
        ->capture_default_str();
}

// How the interface shows it.
void add_display_options(CLI::App& app, ViewerArgs& a) {
    app.add_option("--exposure", a.exposure, "display exposure in stops")
        ->check(flag_rules::exposure_stops())
        ->capture_default_str();
    app.add_flag("--gamma22", a.gamma22, "display with gamma 2.2 instead of sRGB");
    app.add_option("--zoom", a.zoom, "screen pixels per image pixel (0: fit)")
        ->check(flag_rules::number_in(0, 64))
        ->capture_default_str();
    app.add_option("--tile-exposure", a.tile_exposure, "extra display exposure of the strategy tiles, in stops")
        ->check(flag_rules::exposure_stops())
        ->capture_default_str();
    app.add_option("--grid-share", a.grid_share, "share of the width (right of the controls) for the grid, 0.2 to 0.8")
        ->check(flag_rules::number_in(0.2, 0.8))
        ->capture_default_str();
    app.add_option("--font-size", a.font_size, "font size in pixels (0: ImGui's small default font)")
        ->check(font_size_rule())
        ->capture_default_str();
    app.add_option("--tiles", a.tile_kind, "the grid shows: weighted, unweighted or weight")
        ->check(flag_rules::one_of({tile_kind_name(TileKind::Weighted), tile_kind_name(TileKind::Unweighted),
                                    tile_kind_name(TileKind::Weight)}))
        ->capture_default_str();
    app.add_option("--reference", a.reference, "reference image (PFM or EXR) for the error plot")
        ->check(flag_rules::linear_image_input());
    app.add_option("--width", a.width, "window width in pixels")
        ->check(flag_rules::whole_number_in(64, 8192))
        ->capture_default_str();
    app.add_option("--height", a.height, "window height in pixels")
        ->check(flag_rules::whole_number_in(64, 8192))
        ->capture_default_str();
}

// How long the program runs, what it writes at the end, and scripted input.
void add_run_options(CLI::App& app, ViewerArgs& a, bool headless) {
    app.add_flag("--expect-rendered", a.expect_rendered,
                 "exit with status 3 unless the last frame shows a rendered, non-blank image (for tests)");
    app.add_option("--frames", a.frames, headless ? "draw at least this many frames (default 3)"
                                                  : "quit after this many frames (0: when closed)")
        ->check(flag_rules::whole_number_in(0, 1000000));
    app.add_option("--seconds", a.seconds, headless ? "run at least this many seconds"
                                                    : "quit after this many seconds (0: when closed)")
        ->check(flag_rules::number_in(0, 1e5));
    if (!headless) app.add_flag("--no-vsync", a.no_vsync, "do not wait for the display's refresh");
    app.add_option("--fps", a.fps, "frames per second at most (default: 60 in a window, 10 off-screen)")
        ->check(flag_rules::number_in(0.1, 1000));
    app.add_option("--screenshot", a.screenshot, "at the end, write a PNG of the whole interface")
        ->check(flag_rules::output_png("a screenshot"));
    app.add_option("--save-image", a.save_image, "at the end, write the rendered image (.png, .pfm, .exr)")
        ->check(flag_rules::output_image());
    app.add_option("--save-strategies", a.save_strategies,
                   "at the end, write every strategy's images (PFM) into this directory (BDPT)")
        ->check(flag_rules::output_directory());
    app.add_option("--dump-pixel-table", a.dump_pixel_table, "at the end, write the pixel table as CSV")
        ->check(flag_rules::output_file());
    app.add_option("--dump-layout", a.dump_layout, "at the end, write where the panels and tiles are (JSON)")
        ->check(flag_rules::output_file());
    app.add_flag("--inspect", a.inspect, "start in the inspect-one-sample mode: a click traces that pixel's sample");
    app.add_option("--inspect-sample", a.inspect_sample, "--inspect: the sample (pass) a click traces")
        ->check(flag_rules::whole_number_at_least(0))
        ->each([&a](const std::string&) { a.inspect_sample_given = true; })
        ->capture_default_str();
    app.add_option("--inspect-select", a.inspect_select, "--inspect: highlight connection S,T of the sample")
        ->check(flag_rules::connection());
    app.add_option("--dump-inspection", a.dump_inspection, "at the end, write the inspected sample (JSON)")
        ->check(flag_rules::output_file());
    app.add_option("--click", a.clicks, "click the left button at window position X,Y (repeatable)");
    app.add_option("--click-pixel", a.click_pixels, "click image pixel PX,PY where the main view shows it");
    app.add_option("--select-tile", a.select_tiles, "click the grid tile of strategy S,T");
    if (headless)
        app.add_option("--timeout", a.timeout, "give up waiting for --spp after this many seconds")
            ->check(flag_rules::number_in(0.1, 1e5))
            ->capture_default_str();
    app.add_flag("-q,--quiet", a.quiet, "print nothing but errors");
}

}  // namespace

void add_viewer_options(CLI::App& app, ViewerArgs& a, bool headless) {
    add_render_options(app, a);
    add_display_options(app, a);
    add_run_options(app, a, headless);
}

ViewerSettings initial_settings(const Scene& scene, const ViewerArgs& a) {
    ViewerSettings s = Session::defaults_for(scene);
    if (!a.algorithm.empty()) {
        if (!find_algorithm(a.algorithm) && !Session::algorithm_has_strategies(a.algorithm))
            throw InputError("--algo", flag_rules::algorithm_problem(a.algorithm));
        s.algorithm = a.algorithm;
    }
    s.heuristic = parse_heuristic(a.heuristic);  // CLI11 checked the names (add_render_options)
    s.code = *parse_code_path(a.engine);
    if (a.max_path_length >= 0) s.max_path_length = a.max_path_length;  // and the ranges
    if (a.focus_distance > 0) s.focus_distance = a.focus_distance;
    if (a.lens_radius >= 0) s.lens_radius = a.lens_radius;
    if (!a.seed.empty()) s.seed = parse_seed("--seed", a.seed);
    if (!a.sampler.empty()) s.sampler = *parse_sampler(a.sampler);
    s.threads = a.threads;
    s.target_passes = a.spp;
    s.keep_brightness = !a.no_keep_brightness;
    s.grid_length = a.grid_length;
    if (const std::string problem = endless_paths_problem(scene, s); !problem.empty())
        throw InputError("--max-path-length", problem);
    if (const std::string problem = lesson_length_problem(scene, s); !problem.empty())
        throw InputError("--engine", problem);
    return s;
}

UiOptions initial_ui_options(const ViewerArgs& a) {
    UiOptions o;
    o.exposure = a.exposure;
    o.srgb = !a.gamma22;
    o.zoom = a.zoom;
    o.tile_exposure = a.tile_exposure;
    o.grid_share = a.grid_share;
    o.reference = a.reference;
    o.font_size = a.font_size;
    for (TileKind kind : {TileKind::Weighted, TileKind::Unweighted, TileKind::Weight})
        if (a.tile_kind == tile_kind_name(kind)) o.tile_kind = kind;  // CLI11 checked the name
    o.inspect = a.inspect;
    o.inspect_sample = a.inspect_sample;  // CLI11 checked it and --inspect-select
    if (!a.inspect_select.empty()) {
        const auto [s, t] = *flag_rules::parse_whole_pair(a.inspect_select, ',');
        o.inspect_select = Strategy{s, t};
    }
    return o;
}

// ---------------------------------------------------------------- scripted input
namespace {
// "A,B": two finite numbers, nothing else; InputError(option, ...) for anything else.
std::pair<float, float> parse_pair(const std::string& text, const char* option) {
    float a = 0, b = 0;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%f,%f%c", &a, &b, &extra) != 2 || !std::isfinite(a) || !std::isfinite(b))
        throw InputError(option, text + ": expected two finite numbers A,B");
    return {a, b};
}

// Each scripted click of `option` at (a, b) inside `inside`, said "X,Y: `where`".
template <typename Inside>
void check_targets(const std::vector<std::string>& texts, const char* option, const std::string& where,
                   Inside inside) {
    for (const auto& text : texts) {
        const auto [a, b] = parse_pair(text, option);
        if (!inside(a, b)) throw InputError(option, text + ": " + where);
    }
}
}  // namespace

void check_run_flags(const ViewerArgs& a, const Scene& scene, const ViewerSettings& settings) {
    const bool strategies = Session::algorithm_has_strategies(settings.algorithm);
    if (!a.dump_inspection.empty() && !a.inspect) throw InputError("--dump-inspection", "needs --inspect");
    if (!a.inspect_select.empty() && !a.inspect) throw InputError("--inspect-select", "needs --inspect");
    if (a.inspect_sample_given && !a.inspect) throw InputError("--inspect-sample", "needs --inspect");
    if (!a.save_strategies.empty() && !strategies)
        throw InputError("--save-strategies", settings.algorithm + " has no strategies (bdpt has)");
    if (!a.select_tiles.empty() && !strategies)
        throw InputError("--select-tile", settings.algorithm + " has no strategies (bdpt has)");
    const int w = scene.camera.width, h = scene.camera.height, k = settings.grid_length;
    check_targets(a.clicks, "--click", "outside the " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                           " window", [&](float x, float y) {
        return x >= 0 && y >= 0 && x < a.width && y < a.height;
    });
    check_targets(a.click_pixels, "--click-pixel",
                  "outside the " + std::to_string(w) + "x" + std::to_string(h) + " image", [&](float x, float y) {
                      return x >= 0 && y >= 0 && x < w && y < h;
                  });
    check_targets(a.select_tiles, "--select-tile",
                  "no such tile: the grid shows s + t - 1 = 1.." + std::to_string(k) + " (--grid-length)",
                  [&](float s, float t) {
                      return s >= 0 && t >= 0 && s == std::floor(s) && t == std::floor(t) && s + t - 1 >= 1 &&
                             s + t - 1 <= k;
                  });
}

InputScript::InputScript(const ViewerArgs& args) {
    // Order: pixels first (they fill the table), then tiles, then raw clicks.
    for (const auto& c : args.click_pixels) {
        auto [a, b] = parse_pair(c, "--click-pixel");
        steps_.push_back({Step::Pixel, a, b});
    }
    for (const auto& c : args.select_tiles) {
        auto [a, b] = parse_pair(c, "--select-tile");
        steps_.push_back({Step::Tile, a, b});
    }
    for (const auto& c : args.clicks) {
        auto [a, b] = parse_pair(c, "--click");
        steps_.push_back({Step::Screen, a, b});
    }
}

void InputScript::apply(ImGuiIO& io, const Layout& layout, bool ready) {
    if (step_ >= steps_.size()) {
        if (holding_) {  // hand the mouse back
            holding_ = false;
            io.MouseDown[0] = false;
        }
        return;
    }
    if (!ready) return;
    Step& step = steps_[step_];
    if (step.phase == 0) {
        float x = step.a, y = step.b;
        bool ok = true;
        if (step.kind == Step::Pixel) {
            ok = layout.pixel_to_screen(int(step.a), int(step.b), x, y);
        } else if (step.kind == Step::Tile) {
            ok = false;
            for (const auto& t : layout.tiles)
                if (t.strategy == Strategy{int(step.a), int(step.b)}) {
                    x = t.rect.x + t.rect.w / 2;
                    y = t.rect.y + t.rect.h / 2;
                    ok = true;
                }
        }
        if (!ok) {
            if (++step.retries > 200) {  // about two seconds of frames: give up on this step
                log_.push_back("could not find the target of a scripted click");
                ++step_;
            }
            return;
        }
        x_ = x;
        y_ = y;
        holding_ = true;
        char b[128];
        std::snprintf(b, sizeof b, "click at (%.1f, %.1f)", x, y);
        log_.push_back(b);
    }
    // ANCHOR: scripted_mouse
    // The fields a platform backend writes for a real mouse (ImGui 1.86 has no
    // AddMousePosEvent yet): frame 0 moves, frame 1 presses, frame 2 releases.
    down_ = step.phase == 1;
    if (holding_) {
        io.MousePos = {x_, y_};
        io.MouseDown[0] = down_;
    }
    if (++step.phase > 4) ++step_;  // move, press, release, two idle frames
    // ANCHOR_END: scripted_mouse
}

void save_strategy_images(Session& session, const std::string& dir) {
    std::filesystem::create_directories(dir);
    for (TileKind kind : {TileKind::Weighted, TileKind::Unweighted, TileKind::Weight}) {
        session.request_tiles(kind, std::nullopt, 1 << 30);  // full resolution
        std::shared_ptr<const Snapshot> snap;
        for (int i = 0; i < 20000; ++i) {
            snap = session.snapshot();
            if (snap->tile_kind == kind && !snap->tiles.empty() && snap->tiles[0].image.width == snap->mean.width)
                break;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (!snap->has_strategies) throw std::runtime_error("--save-strategies: this algorithm has no strategies");
        for (const StrategyTile& t : snap->tiles)
            write_image((std::filesystem::path(dir) / ("s" + std::to_string(t.strategy.s) + "_t" + std::to_string(t.strategy.t) + "_" +
                                                       tile_kind_name(kind) + ".pfm"))
                            .string(),
                        t.image);
    }
}

std::string FrameTimes::summary() const {
    auto stats = [](const std::vector<double>& v) {
        if (v.empty()) return std::string("-");
        std::vector<double> s = v;
        std::sort(s.begin(), s.end());
        const double mean = std::accumulate(s.begin(), s.end(), 0.0) / s.size();
        char b[160];
        std::snprintf(b, sizeof b, "mean %.2f ms, median %.2f ms, 99%% %.2f ms, max %.2f ms", mean, s[s.size() / 2],
                      s[std::min(s.size() - 1, size_t(s.size() * 0.99))], s.back());
        return std::string(b);
    };
    return std::to_string(frame_ms.size()) + " frames\n  whole frame (without present): " + stats(frame_ms) +
           "\n  building the interface: " + stats(ui_ms) + "\n    of which taking up snapshots: " + stats(pickup_ms) +
           "\n  drawing it (OpenGL): " + stats(draw_ms) + "\n  present (swap buffers): " + stats(present_ms);
}

}  // namespace edubpt::viewer
