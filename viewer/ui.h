// The viewer's interface, drawn with Dear ImGui and shown through OpenGL
// textures. The same code runs in the window (GLFW) and off-screen (OSMesa):
// this library calls OpenGL 1.x functions but links no GL library; each
// executable links the one it runs on.
//
// ViewerUi holds what the windows share (the snapshot shown, its textures, the
// user's choices) and builds the five windows, one file each: controls_panel.cpp,
// image_panel.cpp (the main view), grid_panel.cpp (the strategies), pixel_panel.cpp
// (the per-strategy table of one pixel) and error_panel.cpp; inspect_panel.cpp
// replaces the last three in the "inspect one sample" mode. ui.cpp is the glue.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bdpt/strategies.h"
#include "viewer/layout.h"
#include "viewer/session.h"

namespace edubpt::viewer {

struct UiOptions {
    double exposure = 0;
    bool srgb = true;        // sRGB, else gamma 2.2
    double zoom = 0;         // screen pixels per image pixel; 0: fit the view
    float grid_share = 0.5f;   // of the width right of the controls, for the grid
    double tile_exposure = 0;  // extra stops for the grid: one strategy is a fraction of the image
    float font_size = 16;
    TileKind tile_kind = TileKind::Weighted;
    std::string save_prefix = "edubpt-viewer";
    std::string reference;   // shown in the reference field
    // Inspect one sample (viewer/inspect_panel.h): on at the start, which sample
    // a click traces, and the connection "S,T" highlighted after it.
    bool inspect = false;
    std::int64_t inspect_sample = 0;
    std::optional<Strategy> inspect_select;
};

// Fonts and style; call after ImGui::CreateContext, before the first frame.
void setup_imgui(float font_size);

class InspectPanel;
class Texture;

class ViewerUi {
public:
    ViewerUi(Session& session, const ViewerSettings& settings, const UiOptions& options);
    ~ViewerUi();

    // Build this frame's windows (between ImGui::NewFrame and ImGui::Render).
    void frame();

    const Layout& layout() const { return layout_; }
    // A screenshot the user asked for this frame: the caller saves it after drawing.
    std::string take_screenshot_request();
    bool quit_requested() const { return quit_; }

    // The per-pixel table as shown (CSV). Empty rows when no pixel is selected.
    std::string pixel_table_csv() const;
    const Snapshot* shown() const { return snap_.get(); }
    double last_frame_ms() const { return frame_ms_; }
    double last_pickup_ms() const { return pick_ms_; }  // of which: taking up a new snapshot
    // The screen shows the latest snapshot and it answers every request made
    // (pixel probe, tile kind, enlarged tile): what a script waits for.
    bool settled() const;
    // The "inspect one sample" mode; call frame_drawn() when a frame's drawing is done.
    const InspectPanel& inspect_panel() const { return *inspect_; }
    void frame_drawn();

private:
    // ui.cpp
    void pick_up_snapshot();
    void upload_textures();
    void show_settings_in_controls();
    void apply_settings_change();
    // controls_panel.cpp
    void controls_window();
    void rendering_controls();
    void run_buttons();
    void display_controls();
    void save_controls();
    void save_image(const std::string& ext);
    void status_lines() const;
    // image_panel.cpp
    void main_window();
    void zoom_and_pan(const Rect& view, float& scale, float& left, float& top);
    void select_pixel(int px, int py);
    void draw_image(const Rect& view, float scale, float left, float top) const;
    // grid_panel.cpp
    void grid_window();
    void enlarged_tile_view(float aspect);
    void tile_grid(float aspect);
    void tile_cell(Strategy st, float x, float y, float width, float height);
    // pixel_panel.cpp
    void inspector_window();
    // error_panel.cpp
    void error_window();
    void reference_field();

    Session& session_;
    ViewerSettings settings_;
    ViewerSettings valid_settings_;  // the last settings that obey render_rules.h
    UiOptions opt_;
    std::shared_ptr<const Snapshot> snap_;
    std::uint64_t shown_serial_ = 0;
    std::unique_ptr<Texture> main_tex_, enlarged_tex_, error_tex_;
    std::vector<std::unique_ptr<Texture>> tile_tex_;
    Layout layout_;
    int sel_x_ = -1, sel_y_ = -1;
    std::optional<Strategy> enlarged_;  // the strategy shown alone, instead of the grid
    double pan_x_ = 0, pan_y_ = 0;
    bool paused_ = false;
    bool hide_zero_rows_ = true;
    bool quit_ = false;
    std::string screenshot_request_;
    char reference_path_[512] = {};
    char save_prefix_[256] = {};
    std::string status_;
    int save_counter_ = 0;
    double frame_ms_ = 0, pick_ms_ = 0;
    double last_exposure_ = 1e9;
    bool last_srgb_ = true;
    int algo_index_ = 0, heuristic_index_ = 0, engine_index_ = 0, sampler_index_ = 0;
    std::vector<std::string> algos_;
    std::unique_ptr<InspectPanel> inspect_;
};

}  // namespace edubpt::viewer
