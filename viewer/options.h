// The viewer's command line, shared by the window and the headless program, and
// scripted input: mouse events fed to ImGui exactly where a mouse's would be.
#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "viewer/layout.h"
#include "viewer/session.h"
#include "viewer/ui.h"

struct ImGuiIO;

namespace edubpt::viewer {

struct ViewerArgs {
    std::string scene;
    std::string algorithm;  // empty: BDPT if built, else pt
    std::string heuristic = "power";
    std::string engine = "fast";
    int max_path_length = -1;  // -1: the scene's
    double focus_distance = -1, lens_radius = -1;
    std::string seed;  // empty: the scene's
    std::string sampler;  // empty: the scene's
    int threads = 0;
    std::int64_t spp = 0;  // stop rendering at this many samples per pixel (0: never)
    bool no_keep_brightness = false;
    bool start_paused = false;
    int grid_length = 5;

    double exposure = 0;
    bool gamma22 = false;
    double zoom = 0;
    double tile_exposure = 0;
    float grid_share = 0.5f;
    bool expect_rendered = false;
    float font_size = 16;
    std::string tile_kind = "weighted";
    std::string reference;

    int width = 1600, height = 900;  // window (or off-screen framebuffer) size
    int frames = 0;                  // run at least this many frames, then stop (0: no limit in the window)
    double seconds = 0;              // run at least this long, then stop (0: no limit in the window)
    bool no_vsync = false;
    double fps = 0;                  // frames per second at most (0: 60 in the window, 10 off-screen)
    double timeout = 300;            // headless: give up waiting for --spp after this long
    std::string screenshot;          // PNG of the whole interface at the end
    std::string save_image;          // the rendered image at the end (.png, .pfm, .exr)
    std::string save_strategies;     // directory: every strategy's images (PFM) at the end
    std::string dump_pixel_table;    // CSV of the pixel table at the end
    std::string dump_layout;         // JSON of the layout at the end
    bool inspect = false;            // start in the "inspect one sample" mode
    std::int64_t inspect_sample = 0;  // the sample a click traces
    bool inspect_sample_given = false;
    std::string inspect_select;      // "S,T": the connection highlighted
    std::string dump_inspection;     // JSON of the inspected sample at the end

    std::vector<std::string> clicks;        // "X,Y": window coordinates
    std::vector<std::string> click_pixels;  // "PX,PY": image pixels, through the layout
    std::vector<std::string> select_tiles;  // "S,T": click that tile of the grid
    bool quiet = false;
    double memory_limit_gib = 4;     // refuse to start above this (core/memory_budget.h)
};

// The flags, each with its rule (app/flag_rules.h): CLI11 checks them as it parses.
void add_viewer_options(CLI::App& app, ViewerArgs& args, bool headless);

// Scene + options -> the settings the render starts with. Throws InputError when
// they break a rule of core/render_rules.h (paths must end), std::invalid_argument
// for an unknown algorithm.
ViewerSettings initial_settings(const Scene& scene, const ViewerArgs& args);
UiOptions initial_ui_options(const ViewerArgs& args);

// Before any work: the flags that need another (--dump-inspection needs --inspect,
// --save-strategies and --select-tile an algorithm with strategies) and the
// scripted clicks' targets (in the window, in the image, in the grid). Throws
// InputError naming the flag.
void check_run_flags(const ViewerArgs& args, const Scene& scene, const ViewerSettings& settings);

// Scripted mouse input. apply() runs once per frame, after the platform backend
// has written its own input and before ImGui::NewFrame: it moves the mouse and
// presses and releases the left button through io.MousePos / io.MouseDown,
// the fields ImGui 1.86 reads a real mouse from.
class InputScript {
public:
    explicit InputScript(const ViewerArgs& args);
    void apply(ImGuiIO& io, const Layout& layout, bool ready);
    bool finished() const { return step_ >= steps_.size() && !holding_; }
    const std::vector<std::string>& log() const { return log_; }

private:
    struct Step {
        enum Kind { Screen, Pixel, Tile } kind;
        float a, b;
        int phase = 0;   // 0 move, 1 press, 2 release, 3.. idle
        int retries = 0;
    };
    std::vector<Step> steps_;
    size_t step_ = 0;
    bool holding_ = false;  // the script owns the mouse
    float x_ = -1, y_ = -1;
    bool down_ = false;
    std::vector<std::string> log_;
};

// Write every strategy's current image (PFM, linear) to `dir`; the names are
// s{S}_t{T}_{weighted,unweighted,weight}.pfm. Only the BDPT has them.
void save_strategy_images(Session& session, const std::string& dir);

// Statistics of frame times, printed at the end.
struct FrameTimes {
    std::vector<double> ui_ms, pickup_ms, draw_ms, present_ms, frame_ms;
    std::string summary() const;
};

}  // namespace edubpt::viewer
