#include "viewer/app.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "app/cli_errors.h"
#include "bdpt/inspect.h"
#include "bdpt/strategies.h"
#include "bdpt/strategy_film.h"
#include "convergence/convergence.h"
#include "core/film.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/memory_budget.h"
#include "core/render_loop.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"
#include "viewer/gl_images.h"
#include "viewer/inspect_panel.h"
#include "viewer/options.h"
#include "viewer/session.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

namespace {

using clock = std::chrono::steady_clock;

double ms_since(clock::time_point t0) { return std::chrono::duration<double, std::milli>(clock::now() - t0).count(); }

// The largest buffers: the image's, the per-strategy buffers when the algorithm
// has strategies, and the snapshots the interface is drawn from (as many again).
void check_viewer_memory(const Scene& scene, const ViewerSettings& settings, double limit_gib) {
    const int w = scene.camera.width, h = scene.camera.height;
    const bool strategies = Session::algorithm_has_strategies(settings.algorithm);
    const std::size_t strategy_bytes =
        strategies ? StrategyFilm::bytes_for(w, h, strategy_slot_count(settings.grid_length)) : 0;
    check_thread_stacks(resolve_threads(settings.threads), 2 * (render_image_bytes(w, h) + strategy_bytes));
    check_memory(2 * (render_image_bytes(w, h) + strategy_bytes),
                 "the viewer at " + std::to_string(w) + "x" + std::to_string(h) +
                     (strategies ? " with per-strategy buffers" : ""),
                 limit_gib);
}

void announce(const ViewerArgs& a, const ViewerSettings& settings, bool headless) {
    if (a.quiet) return;
    std::fprintf(stderr, "edubpt-viewer%s: %s, %s (%s code), %d threads%s\n", headless ? "-headless" : "",
                 a.scene.c_str(), settings.algorithm.c_str(), code_path_name(settings.code),
                 resolve_threads(settings.threads),
                 settings.target_passes > 0 ? (", until " + std::to_string(settings.target_passes) + " spp").c_str()
                                            : "");
}

// Whether the program is done after `frames` frames and `elapsed` seconds: the
// user quit, or the run asked for is over; the headless program also gives up
// after --timeout (then `status` is 1).
bool should_stop(const ViewerArgs& a, const ViewerUi& ui, const InputScript& script, bool headless, int frames,
                 double elapsed, int& status) {
    if (ui.quit_requested() || stop_signal() != 0) return true;  // a signal stops as a quit does
    const bool rendered = a.spp == 0 || (ui.shown() && ui.shown()->done);
    const bool settled = rendered && script.finished() && ui.settled();
    if (headless) {
        if (settled && frames >= std::max(a.frames, 3) && elapsed >= a.seconds) return true;
        if (elapsed <= a.timeout) return false;
        std::fprintf(stderr, "edubpt-viewer-headless: timed out after %.0f s (rendering %s)\n", elapsed,
                     rendered ? "done" : "not done");
        status = 1;
        return true;
    }
    return (a.frames > 0 || a.seconds > 0) && (a.frames == 0 || frames >= a.frames) && elapsed >= a.seconds &&
           settled;
}

// --expect-rendered: the last frame shows passes and an image that is not blank.
bool image_rendered(const ViewerArgs& a, const ViewerUi& ui, const Platform& platform) {
    const double spread = framebuffer_spread(ui.layout().main_image, platform.framebuffer_height());
    const long long passes = ui.shown() ? static_cast<long long>(ui.shown()->passes) : 0;
    if (passes == 0 || spread < 2) {
        std::fprintf(stderr, "edubpt-viewer: --expect-rendered: %lld passes shown, image region spread %.2f\n", passes,
                     spread);
        return false;
    }
    if (!a.quiet)
        std::fprintf(stderr, "edubpt-viewer: the image shows %lld passes (grey-level spread %.1f)\n", passes, spread);
    return true;
}

// Leave the cores to the renderer: a window needs no more than 60 frames per
// second, and off-screen (software OpenGL) 10 are plenty.
void wait_for_next_frame(const ViewerArgs& a, bool headless, clock::time_point frame_start) {
    const double fps = a.fps > 0 ? a.fps : headless ? 10 : 60;
    const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1 / fps));
    const auto spent = clock::now() - frame_start;
    if (spent < period) std::this_thread::sleep_for(period - spent);
}

// The main loop: input (the platform's, then the script's), the interface, its
// drawing and the screenshots, until should_stop. Returns the exit status.
int run_frames(const ViewerArgs& a, Platform& platform, ViewerUi& ui, InputScript& script, FrameTimes& times) {
    const bool headless = platform.headless();
    const auto start = clock::now();
    int frames = 0, status = 0;
    for (;;) {
        const auto f0 = clock::now();
        if (!platform.begin_frame()) break;
        script.apply(ImGui::GetIO(), ui.layout(), frames >= 2 && ui.shown() && ui.shown()->passes > 0);
        ImGui::NewFrame();
        ui.frame();
        ImGui::Render();
        const auto d0 = clock::now();
        platform.draw();
        times.draw_ms.push_back(ms_since(d0));
        const std::string shot = ui.take_screenshot_request();
        if (!shot.empty()) save_framebuffer_png(shot, platform.framebuffer_width(), platform.framebuffer_height());
        ++frames;
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        const bool stop = should_stop(a, ui, script, headless, frames, elapsed, status);
        times.ui_ms.push_back(ui.last_frame_ms());
        times.pickup_ms.push_back(ui.last_pickup_ms());
        times.frame_ms.push_back(ms_since(f0));
        if (stop && !a.screenshot.empty())
            save_framebuffer_png(a.screenshot, platform.framebuffer_width(), platform.framebuffer_height());
        if (stop && a.expect_rendered && !image_rendered(a, ui, platform)) status = 3;
        const auto p0 = clock::now();
        platform.present();
        times.present_ms.push_back(ms_since(p0));
        ui.frame_drawn();  // drawn and presented
        if (stop) break;
        wait_for_next_frame(a, headless, f0);
    }
    return status;
}

// What the flags asked to write at the end: the image, the pixel table, the
// layout, the inspected sample, the strategies' images, in turn (core/stop_signals.h).
// Returns false when one could not be written.
bool write_outputs(const ViewerArgs& a, const ViewerUi& ui, Session& session, const char* program) {
    if (stop_signal() != 0) session.set_paused(true);  // stopped: the session still answers the tiles' requests
    const Snapshot* shown = ui.shown();
    const bool rendered = shown && shown->passes > 0;
    std::string unrendered;  // the images of a render that has no pass yet: not written over what is there
    for (const std::string* path : {&a.save_image, &a.save_strategies})
        if (!path->empty() && !rendered) unrendered += (unrendered.empty() ? "" : ", ") + *path;
    if (!unrendered.empty())
        std::fprintf(stderr, "%s: no pass was rendered: not written: %s; the files there are as they were\n", program,
                     unrendered.c_str());
    std::vector<Output> outputs;
    if (!a.save_image.empty() && rendered)
        outputs.push_back({a.save_image, [&] {
                               write_image(a.save_image, shown->mean,
                                           image_format_of(a.save_image) == ImageFormat::Png ? a.exposure : 0);
                           }});
    if (!a.dump_pixel_table.empty())
        outputs.push_back({a.dump_pixel_table, [&] { write_text_file(a.dump_pixel_table, ui.pixel_table_csv()); }});
    if (!a.dump_layout.empty())
        outputs.push_back({a.dump_layout, [&] { write_text_file(a.dump_layout, ui.layout().to_json()); }});
    const InspectPanel& inspect = ui.inspect_panel();
    if (!a.dump_inspection.empty() && inspect.inspection())
        outputs.push_back(
            {a.dump_inspection, [&] { write_text_file(a.dump_inspection, inspection_json(*inspect.inspection())); }});
    if (!a.save_strategies.empty() && rendered)
        outputs.push_back({a.save_strategies, [&] { save_strategy_images(session, a.save_strategies); }});
    return report_outputs(program, write_in_turn(outputs));
}

std::string median_and_max(std::vector<double> ms) {
    std::sort(ms.begin(), ms.end());
    char b[64];
    std::snprintf(b, sizeof b, "median %.2f ms, max %.2f ms", ms.empty() ? 0.0 : ms[ms.size() / 2],
                  ms.empty() ? 0.0 : ms.back());
    return b;
}

// The script's clicks, the inspection's latency, the render and the frame times.
void print_summary(const ViewerArgs& a, const ViewerUi& ui, const InputScript& script, const FrameTimes& times) {
    if (a.quiet) return;
    for (const auto& line : script.log()) std::fprintf(stderr, "  script: %s\n", line.c_str());
    const InspectPanel& inspect = ui.inspect_panel();
    if (inspect.inspection())
        std::fprintf(stderr, "edubpt-viewer: inspection of %zu clicks: from the frame that takes the click to "
                     "its drawing presented %s; tracing and listing the sample %s\n",
                     inspect.latencies_ms().size(), median_and_max(inspect.latencies_ms()).c_str(),
                     median_and_max(inspect.trace_ms()).c_str());
    if (const Snapshot* shown = ui.shown())
        std::fprintf(stderr, "edubpt-viewer: %lld spp in %.2f s of rendering (restarts: %llu, last snapshot %.0f ms); %s\n",
                     static_cast<long long>(shown->passes), shown->seconds,
                     static_cast<unsigned long long>(shown->generation - 1), shown->snapshot_ms, times.summary().c_str());
}

int run(const ViewerArgs& a, Platform& platform) {
    Scene scene = load_scene(a.scene);
    const ViewerSettings settings = initial_settings(scene, a);
    const UiOptions ui_options = initial_ui_options(a);
    InputScript script(a);
    check_run_flags(a, scene, settings);
    check_viewer_memory(scene, settings, a.memory_limit_gib);
    Image reference;
    if (!a.reference.empty())
        reference = read_given_reference_image(a.reference, scene.camera.width, scene.camera.height, "the image is");
    for (const auto& warning : scene.warnings) std::fprintf(stderr, "%s\n", warning.c_str());
    Session session(std::move(scene));
    if (!a.reference.empty()) session.set_reference(std::move(reference), a.reference);
    if (a.start_paused) session.set_paused(true);
    install_stop_handlers();  // until the end: the outputs are written under it too
    session.start(settings);
    announce(a, settings, platform.headless());

    ImGui::CreateContext();
    setup_imgui(a.font_size);
    platform.set_vsync(!a.no_vsync);
    platform.open(a.width, a.height, "edubpt viewer");
    int status = 0;
    {
        ViewerUi ui(session, settings, ui_options);
        FrameTimes times;
        status = run_frames(a, platform, ui, script, times);
        if (!write_outputs(a, ui, session, platform.headless() ? "edubpt-viewer-headless" : "edubpt-viewer") &&
            status == 0)
            status = 1;
        print_summary(a, ui, script, times);
    }
    platform.close();
    ImGui::DestroyContext();
    return stop_signal() != 0 ? exit_status_for(stop_signal()) : status;
}

}  // namespace

int run_viewer(int argc, char** argv, Platform& platform) {
    CLI::App app{platform.headless()
                     ? "edubpt-viewer-headless: the progressive viewer drawn off-screen (OSMesa), for tests and "
                       "screenshots."
                     : "edubpt-viewer: watch a render converge, strategy by strategy."};
    ViewerArgs args;
    add_viewer_options(app, args, platform.headless());
    const char* program = platform.headless() ? "edubpt-viewer-headless" : "edubpt-viewer";
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return report_parse_error(app, e, program);
    }
    try {
        return run(args, platform);
    } catch (const SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const InputError& e) {  // "program: --flag: message", as CLI11's errors
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 2;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", program, e.what());
        return 1;
    }
}

}  // namespace edubpt::viewer
