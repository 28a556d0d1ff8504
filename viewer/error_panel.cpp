// The error against a reference image: relMSE and RMSE against the rendering
// time (viewer/plot.h) and the map of the per-pixel relative squared error.
#include <imgui.h>

#include <algorithm>
#include <string>

#include "viewer/gl_images.h"
#include "viewer/panel.h"
#include "viewer/plot.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

void ViewerUi::error_window() {
    place(layout_.error_view);
    ImGui::Begin("Error against a reference", nullptr, kPanel);
    reference_field();
    if (!snap_ || !snap_->has_reference) {
        ImGui::TextWrapped("Load a reference image (PFM or EXR of the same size, e.g. a long render of "
                           "`edubpt render`) to plot relMSE and RMSE against time.");
        ImGui::End();
        return;
    }
    const auto& history = snap_->error_history;
    if (!history.empty())
        ImGui::Text("relMSE %.4g   RMSE %.4g   (%lld spp)", history.back().relmse, history.back().rmse,
                    static_cast<long long>(history.back().passes));
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const Image& map = snap_->error_map;
    const float map_w = map.width > 0 ? std::min(avail.x * 0.45f, avail.y * map.width / map.height) : 0;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size{avail.x - map_w - 8, avail.y};
    draw_error_plot(ImGui::GetWindowDrawList(), {p0.x, p0.y, size.x, size.y}, history);
    ImGui::Dummy(size);
    if (map_w > 0) {
        ImGui::SameLine();
        ImGui::Image(error_tex_->handle(), {map_w, map_w * map.height / map.width});
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("relative squared error per pixel\nlog scale: 1e-4 (dark) to 10 (bright)");
    }
    ImGui::End();
}

// The reference's path and the button that loads it.
void ViewerUi::reference_field() {
    ImGui::PushItemWidth(-70);
    ImGui::InputText("##reference", reference_path_, sizeof reference_path_);
    ImGui::PopItemWidth();
    ImGui::SameLine();
    if (ImGui::Button("Load")) {
        try {
            session_.set_reference(reference_path_);
            status_ = std::string("reference: ") + reference_path_;
        } catch (const std::exception& e) {
            status_ = e.what();
        }
    }
}

}  // namespace edubpt::viewer
