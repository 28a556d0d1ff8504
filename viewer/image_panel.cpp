// The main view: the running image, zoomed (wheel) and panned (right or middle
// drag); a left click selects the pixel the pixel table and the inspection show.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "viewer/display.h"
#include "viewer/gl_images.h"
#include "viewer/inspect_panel.h"
#include "viewer/panel.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

namespace {

// The image's top left corner on screen: centred in `view`, moved by the pan,
// on whole screen pixels.
ImVec2 image_top_left(const Rect& view, int w, int h, float scale, double pan_x, double pan_y) {
    return {std::round(view.x + (view.w - w * scale) * 0.5f + float(pan_x)),
            std::round(view.y + (view.h - h * scale) * 0.5f + float(pan_y))};
}

// The image pixel under the mouse; false off the image.
bool pixel_under_mouse(ImVec2 top_left, float scale, int w, int h, int& px, int& py) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    px = int(std::floor((mouse.x - top_left.x) / scale));
    py = int(std::floor((mouse.y - top_left.y) / scale));
    return px >= 0 && py >= 0 && px < w && py < h;
}

}  // namespace

void ViewerUi::main_window() {
    place(layout_.main_view);
    ImGui::Begin("Image", nullptr, kPanel | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImVec2 avail = ImGui::GetContentRegionAvail();
    avail.x = std::max(avail.x, 1.0f);
    avail.y = std::max(avail.y, 1.0f);
    ImGui::InvisibleButton("##image", avail,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    const Rect view{origin.x, origin.y, avail.x, avail.y};
    layout_.main_view = view;
    if (!snap_ || snap_->mean.width == 0) {
        ImGui::End();
        return;
    }
    const int w = snap_->mean.width, h = snap_->mean.height;
    float scale = 1;
    ImVec2 pos;
    zoom_and_pan(view, scale, pos.x, pos.y);
    int px = 0, py = 0;
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && pixel_under_mouse(pos, scale, w, h, px, py))
        select_pixel(px, py);
    layout_.main_image = {pos.x, pos.y, w * scale, h * scale};
    layout_.image_scale = scale;
    draw_image(view, scale, pos.x, pos.y);
    if (ImGui::IsItemHovered() && pixel_under_mouse(pos, scale, w, h, px, py))
        ImGui::SetTooltip("pixel (%d, %d)\n%s", px, py, rgb_text(snap_->mean.at(px, py)).c_str());
    ImGui::End();
}

// The scale (screen pixels per image pixel) and the image's top left corner,
// after this frame's wheel (zoom around the cursor) and drag (pan).
void ViewerUi::zoom_and_pan(const Rect& view, float& scale, float& left, float& top) {
    const int w = snap_->mean.width, h = snap_->mean.height;
    const float fit = std::min(view.w / w, view.h / h);
    scale = opt_.zoom > 0 ? float(opt_.zoom) : fit;
    const ImGuiIO& io = ImGui::GetIO();
    ImVec2 pos = image_top_left(view, w, h, scale, pan_x_, pan_y_);
    if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
        const float u = (io.MousePos.x - pos.x) / scale, v = (io.MousePos.y - pos.y) / scale;
        const float next = std::clamp(scale * std::pow(1.25f, io.MouseWheel), 0.05f, 64.0f);
        opt_.zoom = next;
        const ImVec2 p0 = image_top_left(view, w, h, next, pan_x_, pan_y_);
        pan_x_ += (io.MousePos.x - u * next) - p0.x;
        pan_y_ += (io.MousePos.y - v * next) - p0.y;
        scale = next;
        pos = image_top_left(view, w, h, scale, pan_x_, pan_y_);
    }
    if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0) ||
                                  ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0))) {
        pan_x_ += io.MouseDelta.x;
        pan_y_ += io.MouseDelta.y;
        pos = image_top_left(view, w, h, scale, pan_x_, pan_y_);
    }
    left = pos.x;
    top = pos.y;
}

// The pixel table probes it; in the inspect mode its sample is traced.
void ViewerUi::select_pixel(int px, int py) {
    sel_x_ = px;
    sel_y_ = py;
    session_.request_probe(px, py);
    if (inspect_->active) {
        inspect_->inspect(px, py, opt_.inspect_sample, settings_);
        if (opt_.inspect_select) inspect_->select(*opt_.inspect_select);
    }
}

// The image, the selected pixel's mark and the inspected sample's paths, clipped to the view.
void ViewerUi::draw_image(const Rect& view, float scale, float left, float top) const {
    const int w = snap_->mean.width, h = snap_->mean.height;
    main_tex_->filter(scale >= 1);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect({view.x, view.y}, {view.x + view.w, view.y + view.h}, true);
    dl->AddImage(main_tex_->handle(), {left, top}, {left + w * scale, top + h * scale});
    if (sel_x_ >= 0) {  // the selected pixel: a small open square
        const ImVec2 c{left + (sel_x_ + 0.5f) * scale, top + (sel_y_ + 0.5f) * scale};
        const float r = std::max(4.0f, scale);
        dl->AddRect({c.x - r - 1, c.y - r - 1}, {c.x + r + 1, c.y + r + 1}, IM_COL32(0, 0, 0, 255));
        dl->AddRect({c.x - r, c.y - r}, {c.x + r, c.y + r}, IM_COL32(255, 255, 0, 255));
    }
    inspect_->draw_overlay(dl, left, top, scale);
    dl->PopClipRect();
}

}  // namespace edubpt::viewer
