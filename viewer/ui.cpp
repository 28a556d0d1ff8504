// The glue of the viewer's interface: the snapshot taken up at every frame and
// uploaded as textures, the windows built in order, the settings sent back.
#include "viewer/ui.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iterator>

#include "viewer/backend.h"
#include "viewer/display.h"
#include "viewer/gl_images.h"
#include "viewer/inspect_panel.h"

namespace edubpt::viewer {

void setup_imgui(float font_size) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0;
    style.WindowBorderSize = 1;
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    if (font_size > 0 && std::filesystem::exists(font))
        io.Fonts->AddFontFromFileTTF(font, font_size);
    else
        io.Fonts->AddFontDefault();
}

ViewerUi::ViewerUi(Session& session, const ViewerSettings& settings, const UiOptions& options)
    : session_(session), settings_(settings), valid_settings_(settings), opt_(options) {
    algos_ = Session::available_algorithms();
    show_settings_in_controls();
    std::snprintf(save_prefix_, sizeof save_prefix_, "%s", opt_.save_prefix.c_str());
    std::snprintf(reference_path_, sizeof reference_path_, "%s", opt_.reference.c_str());
    main_tex_ = std::make_unique<Texture>();
    enlarged_tex_ = std::make_unique<Texture>();
    error_tex_ = std::make_unique<Texture>();
    error_tex_->filter(false);
    session_.request_tiles(opt_.tile_kind, std::nullopt, 128);
    inspect_ = std::make_unique<InspectPanel>(session_.scene());
    inspect_->active = opt_.inspect;
}

ViewerUi::~ViewerUi() = default;

void ViewerUi::frame_drawn() { inspect_->frame_drawn(); }

std::string ViewerUi::take_screenshot_request() {
    std::string r;
    std::swap(r, screenshot_request_);
    return r;
}

// The combo boxes' choices for settings_.
void ViewerUi::show_settings_in_controls() {
    for (size_t i = 0; i < algos_.size(); ++i)
        if (algos_[i] == settings_.algorithm) algo_index_ = int(i);
    const auto h = std::find(std::begin(kBdptHeuristics), std::end(kBdptHeuristics), settings_.heuristic);
    heuristic_index_ = h == std::end(kBdptHeuristics) ? 0 : int(h - std::begin(kBdptHeuristics));
    engine_index_ = settings_.code == CodePath::Lesson ? 1 : 0;
    sampler_index_ = settings_.sampler == Sampler::Sobol ? 1 : 0;
}

// A control changed the settings: restart with them if they obey the rules
// (render_rules.h), else say why and go back to the last settings that did.
void ViewerUi::apply_settings_change() {
    settings_.algorithm = algos_[algo_index_];
    settings_.heuristic = kBdptHeuristics[heuristic_index_];
    settings_.code = engine_index_ == 1 ? CodePath::Lesson : CodePath::Engine;
    settings_.sampler = sampler_index_ == 1 ? Sampler::Sobol : Sampler::Independent;
    if (const std::string problem = settings_problem(session_.scene(), settings_); !problem.empty()) {
        status_ = problem;
        settings_ = valid_settings_;
        show_settings_in_controls();
        return;
    }
    valid_settings_ = settings_;
    session_.restart(settings_);
    inspect_->settings_changed(settings_);
}

// The session's latest snapshot, as textures; again when the display changed.
void ViewerUi::pick_up_snapshot() {
    auto s = session_.snapshot();
    const double exposures = opt_.exposure + 1000 * opt_.tile_exposure;
    const bool display_changed = exposures != last_exposure_ || opt_.srgb != last_srgb_;
    if (s->serial == shown_serial_ && !display_changed) return;
    shown_serial_ = s->serial;
    last_exposure_ = exposures;
    last_srgb_ = opt_.srgb;
    snap_ = std::move(s);
    upload_textures();
}

void ViewerUi::upload_textures() {
    const Snapshot& s = *snap_;
    if (s.mean.width > 0) main_tex_->upload(tonemap(s.mean, opt_.exposure, opt_.srgb), s.mean.width, s.mean.height);
    const bool weights = s.tile_kind == TileKind::Weight;
    auto tile_pixels = [&](const Image& im) {
        return weights ? weight_map(im) : tonemap(im, opt_.exposure + opt_.tile_exposure, opt_.srgb);
    };
    while (tile_tex_.size() < s.tiles.size()) tile_tex_.push_back(std::make_unique<Texture>());
    for (size_t i = 0; i < s.tiles.size(); ++i) {
        const Image& im = s.tiles[i].image;
        if (im.width > 0) tile_tex_[i]->upload(tile_pixels(im), im.width, im.height);
    }
    if (s.enlarged >= 0 && s.enlarged_image.width > 0)
        enlarged_tex_->upload(tile_pixels(s.enlarged_image), s.enlarged_image.width, s.enlarged_image.height);
    if (s.error_map.width > 0) error_tex_->upload(error_colours(s.error_map), s.error_map.width, s.error_map.height);
}

bool ViewerUi::settled() const {
    if (!snap_ || snap_->serial != session_.snapshot()->serial) return false;
    if (!snap_->has_strategies) return true;
    if (snap_->tile_kind != opt_.tile_kind) return false;
    if (sel_x_ >= 0 && (snap_->probe_x != sel_x_ || snap_->probe_y != sel_y_)) return false;
    if (enlarged_ && (snap_->enlarged < 0 || snap_->tiles[snap_->enlarged].strategy != *enlarged_))
        return false;
    return true;
}

void ViewerUi::frame() {
    const auto t0 = std::chrono::steady_clock::now();
    inspect_->frame_started();
    pick_up_snapshot();
    pick_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    place_windows(layout_, display.x, display.y, opt_.grid_share);
    controls_window();
    main_window();
    if (inspect_->active) {  // the sample's views instead of the grid, the pixel table and the error plot
        inspect_->side_window(layout_.grid_view);
        const Rect& a = layout_.inspector;
        inspect_->list_window({a.x, a.y, layout_.error_view.x + layout_.error_view.w - a.x, a.h});
    } else {
        grid_window();
        inspector_window();
        error_window();
    }
    frame_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace edubpt::viewer
