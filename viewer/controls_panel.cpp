// The controls on the left: the render settings (a change restarts), pause and
// reset, the display (exposure, transfer, zoom), saving, and how the render goes.
#include <imgui.h>

#include <cstdio>
#include <iterator>
#include <string>

#include "core/progress.h"
#include "viewer/backend.h"
#include "viewer/inspect_panel.h"
#include "viewer/panel.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

void ViewerUi::controls_window() {
    place(layout_.controls);
    ImGui::Begin("edubpt viewer", nullptr, kPanel);
    const Scene& scene = session_.scene();
    ImGui::TextWrapped("%s", scene.source.c_str());
    ImGui::Text("%d x %d pixels", scene.camera.width, scene.camera.height);
    ImGui::Separator();
    rendering_controls();
    run_buttons();
    ImGui::Separator();
    display_controls();
    ImGui::Separator();
    save_controls();
    ImGui::Separator();
    status_lines();
    if (ImGui::Button("Quit")) quit_ = true;
    ImGui::End();
}

// Every one restarts the render; the path length cannot go below what lets paths end.
void ViewerUi::rendering_controls() {
    ImGui::TextUnformatted("Rendering (changes restart)");
    std::string items;
    for (const auto& a : algos_) items += a + '\0';
    const char* heuristics[std::size(kBdptHeuristics)];
    for (size_t i = 0; i < std::size(kBdptHeuristics); ++i) heuristics[i] = heuristic_name(kBdptHeuristics[i]);
    ImGui::PushItemWidth(-120);
    if (ImGui::Combo("algorithm", &algo_index_, items.c_str())) apply_settings_change();
    ImGui::BeginDisabled(!Session::algorithm_has_strategies(algos_[algo_index_]));
    if (ImGui::Combo("MIS heuristic", &heuristic_index_, heuristics, int(std::size(heuristics))))
        apply_settings_change();
    ImGui::EndDisabled();
    if (ImGui::Combo("engine", &engine_index_, "fast\0lesson\0")) apply_settings_change();
    if (ImGui::Combo("sampler", &sampler_index_, "independent\0sobol\0")) apply_settings_change();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("independent: the lecture's random numbers; sobol: stratified over\n"
                          "each pixel's passes (chapter 10, \"Stratified samples\").");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("fast: the engine (lanes, rows, caches); lesson: the plain code\n"
                          "the chapters quote, one sample at a time. The same image to 1e-9.");
    if (ImGui::SliderInt("max path length", &settings_.max_path_length, lowest_max_path_length(session_.scene()), 12,
                         settings_.max_path_length == 0 ? "no limit" : "%d"))
        apply_settings_change();
    float focus = float(settings_.focus_distance), lens = float(settings_.lens_radius);
    if (ImGui::SliderFloat("focus distance", &focus, 20, 400, "%.1f")) {
        settings_.focus_distance = focus;
        apply_settings_change();
    }
    if (ImGui::SliderFloat("lens radius", &lens, 0, 15, lens == 0 ? "pinhole" : "%.2f")) {
        settings_.lens_radius = lens;
        apply_settings_change();
    }
    if (ImGui::Checkbox("keep brightness", &settings_.keep_brightness)) apply_settings_change();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Scale the sensor's sensitivity with the lens area, so that\n"
                          "changing the aperture changes depth of field, not exposure.");
    int seed = int(settings_.seed);
    if (ImGui::InputInt("seed", &seed) && seed >= 0) {
        settings_.seed = std::uint64_t(seed);
        apply_settings_change();
    }
    ImGui::PopItemWidth();
}

void ViewerUi::run_buttons() {
    if (ImGui::Button(paused_ ? "Resume" : "Pause")) {
        paused_ = !paused_;
        session_.set_paused(paused_);
    }
    ImGui::SameLine();
    if (ImGui::Button("Reset")) session_.reset();
    ImGui::SameLine();
    ImGui::Checkbox("inspect one sample", &inspect_->active);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("A click on the image traces that pixel's sample with the lesson's BDPT\n"
                          "and shows its subpaths and every connection (s, t).");
}

void ViewerUi::display_controls() {
    ImGui::TextUnformatted("Display");
    ImGui::PushItemWidth(-120);
    float exposure = float(opt_.exposure);
    if (ImGui::SliderFloat("exposure", &exposure, -8, 8, "%+.1f EV")) opt_.exposure = exposure;
    float tile_exposure = float(opt_.tile_exposure);
    if (ImGui::SliderFloat("grid exposure", &tile_exposure, -4, 8, "%+.1f EV")) opt_.tile_exposure = tile_exposure;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("extra stops for the strategy tiles (not for the MIS weights)");
    int mode = opt_.srgb ? 0 : 1;
    if (ImGui::Combo("transfer", &mode, "sRGB\0gamma 2.2\0")) opt_.srgb = mode == 0;
    float zoom = float(opt_.zoom > 0 ? opt_.zoom : layout_.image_scale);
    if (ImGui::SliderFloat("zoom", &zoom, 0.1f, 16, "%.2fx", ImGuiSliderFlags_Logarithmic)) opt_.zoom = zoom;
    ImGui::PopItemWidth();
    if (ImGui::Button("Fit")) { opt_.zoom = 0; pan_x_ = pan_y_ = 0; }
    ImGui::SameLine();
    if (ImGui::Button("1:1")) { opt_.zoom = 1; pan_x_ = pan_y_ = 0; }
    ImGui::SameLine();
    ImGui::TextDisabled("(wheel: zoom, right drag: pan)");
}

void ViewerUi::save_controls() {
    ImGui::TextUnformatted("Save");
    ImGui::PushItemWidth(-1);
    ImGui::InputText("##prefix", save_prefix_, sizeof save_prefix_);
    ImGui::PopItemWidth();
    if (ImGui::Button("PNG")) save_image(".png");
    ImGui::SameLine();
    if (ImGui::Button("EXR")) save_image(".exr");
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) {
        char name[300];
        std::snprintf(name, sizeof name, "%s-window-%03d.png", save_prefix_, ++save_counter_);
        screenshot_request_ = name;
        status_ = std::string("screenshot: ") + name;
    }
    if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
}

void ViewerUi::save_image(const std::string& ext) {
    if (!snap_ || snap_->passes == 0) {
        status_ = "nothing rendered yet";
        return;
    }
    char name[300];
    std::snprintf(name, sizeof name, "%s-%lldspp%s", save_prefix_, static_cast<long long>(snap_->passes),
                  ext.c_str());
    try {
        write_image(name, snap_->mean, ext == ".png" ? opt_.exposure : 0.0);
        status_ = std::string("wrote ") + name;
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

// The snapshot's passes, speed, time and problems, and the interface's own cost.
void ViewerUi::status_lines() const {
    if (snap_) {
        ImGui::Text("%lld samples per pixel%s", static_cast<long long>(snap_->passes),
                    snap_->done ? " (done)" : snap_->paused ? " (paused)" : "");
        ImGui::Text("%s%s/s (%s code)", format_rate(snap_->samples_per_second).c_str(), snap_->algorithm_unit.c_str(),
                    code_path_name(snap_->settings.code));
        ImGui::Text("rendering time %s", format_duration(snap_->seconds).c_str());
        ImGui::Text("snapshot %.1f ms", snap_->snapshot_ms);
        if (snap_->counters.rejected() > 0)
            ImGui::Text("rejected: %llu non-finite, %llu negative",
                        static_cast<unsigned long long>(snap_->counters.non_finite),
                        static_cast<unsigned long long>(snap_->counters.negative));
        if (!snap_->error.empty()) ImGui::TextColored({1, 0.4f, 0.3f, 1}, "%s", snap_->error.c_str());
    }
    ImGui::Text("interface: %.1f ms to build, %.0f frames/s", frame_ms_, ImGui::GetIO().Framerate);
}

}  // namespace edubpt::viewer
