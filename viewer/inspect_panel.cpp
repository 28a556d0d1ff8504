#include "viewer/inspect_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "viewer/backend.h"
#include "viewer/display.h"
#include "viewer/panel.h"

namespace edubpt::viewer {

namespace {

using clock = std::chrono::steady_clock;

ImU32 colour(const Vec3& c, int alpha = 255) {
    auto byte = [](double v) { return unsigned(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    return IM_COL32(byte(c.x), byte(c.y), byte(c.z), alpha);
}

// Where a drawing goes: pixel (x, y) at screen (left + x scale, top + y scale);
// line widths grow a little with the zoom (`ui`).
struct Canvas {
    ImDrawList* dl;
    float left, top, scale, ui;
    ImVec2 at(const Vec2& p) const { return {left + float(p.x) * scale, top + float(p.y) * scale}; }
};

// Solid, or dashed: dashes of 9 screen pixels, 5 drawn.
void paint_line(const Canvas& c, const DrawLine& l) {
    const ImVec2 a = c.at(l.a), b = c.at(l.b);
    const float width = float(l.width) * c.ui;
    if (!l.dashed) {
        c.dl->AddLine(a, b, colour(l.colour), width);
        return;
    }
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    for (float u = 0; u < len; u += 9) {
        const float u1 = std::min(len, u + 5);
        c.dl->AddLine({a.x + (b.x - a.x) * u / len, a.y + (b.y - a.y) * u / len},
                      {a.x + (b.x - a.x) * u1 / len, a.y + (b.y - a.y) * u1 / len}, colour(l.colour), width);
    }
}

// A connection's circle grows with the zoom as the lines do (up to 3x); a vertex's circle, with the image.
void paint_circle(const Canvas& c, const DrawCircle& circle) {
    const ImVec2 centre = c.at(circle.centre);
    const float r = circle.connection >= 0 ? float(circle.radius) * c.ui : float(circle.radius) * c.scale;
    if (!circle.dashed) {
        c.dl->AddCircle(centre, r, colour(circle.colour), 0, float(circle.width) * c.ui);
        return;
    }
    const int dashes = std::max(4, int(2 * 3.14159f * r / 9));
    for (int i = 0; i < dashes; ++i) {
        const float a0 = 2 * 3.14159f * i / dashes, a1 = a0 + 2 * 3.14159f * (5.0f / 9) / dashes;
        c.dl->PathArcTo(centre, r, a0, a1, 6);
        c.dl->PathStroke(colour(circle.colour), 0, float(circle.width) * c.ui);
    }
}

// A vertex's mark, outlined in black, its label beside it; a red cross when it is out of view.
void paint_mark(const Canvas& c, const DrawMark& m) {
    const ImVec2 p = c.at(m.at);
    const float r = (m.highlighted ? 6.0f : 4.5f) * std::max(1.0f, c.ui * 0.7f);
    const ImU32 fill = m.highlighted ? IM_COL32(255, 255, 255, 255) : colour(m.colour);
    const ImU32 black = IM_COL32(0, 0, 0, 255);
    switch (m.shape) {
    case DrawMark::Shape::Dot:
        c.dl->AddCircleFilled(p, r + 1, black);
        c.dl->AddCircleFilled(p, r, fill);
        break;
    case DrawMark::Shape::Square:
        c.dl->AddRectFilled({p.x - r - 1, p.y - r - 1}, {p.x + r + 1, p.y + r + 1}, black);
        c.dl->AddRectFilled({p.x - r, p.y - r}, {p.x + r, p.y + r}, fill);
        break;
    case DrawMark::Shape::Diamond:
        c.dl->AddQuadFilled({p.x, p.y - r - 2}, {p.x + r + 2, p.y}, {p.x, p.y + r + 2}, {p.x - r - 2, p.y}, black);
        c.dl->AddQuadFilled({p.x, p.y - r}, {p.x + r, p.y}, {p.x, p.y + r}, {p.x - r, p.y}, fill);
        break;
    case DrawMark::Shape::Ring:
        c.dl->AddCircle(p, r + 1, black, 0, 3.5f);
        c.dl->AddCircle(p, r + 1, fill, 0, 1.5f);
        break;
    }
    if (m.off_image) {
        const ImU32 red = IM_COL32(255, 50, 50, 255);
        c.dl->AddLine({p.x - 8, p.y - 8}, {p.x + 8, p.y + 8}, red, 2);
        c.dl->AddLine({p.x - 8, p.y + 8}, {p.x + 8, p.y - 8}, red, 2);
    }
    c.dl->AddText({p.x + 7, p.y - 18}, black, m.label.c_str());
    c.dl->AddText({p.x + 6, p.y - 19}, fill, m.label.c_str());
}

// The drawing's lists as ImGui draw calls: the circles of vertices under the
// lines, the connections' rings over them, the marks on top.
void paint(ImDrawList* dl, const Drawing& d, float left, float top, float scale) {
    const Canvas c{dl, left, top, scale, std::max(1.0f, std::min(scale, 3.0f))};
    for (const DrawCircle& circle : d.circles)
        if (circle.connection < 0) paint_circle(c, circle);
    for (const DrawLine& l : d.lines) paint_line(c, l);
    for (const DrawCircle& circle : d.circles)
        if (circle.connection >= 0) paint_circle(c, circle);
    for (const DrawMark& m : d.marks) paint_mark(c, m);
}

// p_0 ... p_k+1 of the connection's path, its own strategy's starred.
std::string pdfs_text(const InspectedConnection& c) {
    std::string ps;
    for (std::size_t j = 0; j < c.p.size(); ++j) {
        char b[32];
        std::snprintf(b, sizeof b, "%s%s%.3g", j ? " " : "", int(j) == c.strategy.s ? "*" : "", c.p[j]);
        ps += b;
    }
    return ps;
}

// A weight with four decimals; one too small for them (but not 0) in powers of ten.
std::string weight_text(double w) {
    char b[32];
    std::snprintf(b, sizeof b, w > 0 && w < 5e-5 ? "%.2e" : "%.4f", w);
    return b;
}

}  // namespace

void InspectPanel::inspect(int px, int py, std::int64_t sample, const ViewerSettings& settings) {
    pending_ = frame_start_;
    px_ = px;
    py_ = py;
    sample_ = std::max<std::int64_t>(0, sample);
    settings_ = settings;
    retrace();
}

void InspectPanel::settings_changed(const ViewerSettings& settings) {
    if (px_ < 0 || settings == settings_) return;
    settings_ = settings;
    retrace();
}

void InspectPanel::retrace() {
    const auto t0 = clock::now();
    std::optional<Strategy> keep;
    if (inspection_ && selected_ >= 0) keep = inspection_->connections[selected_].strategy;
    try {
        const Scene scene = apply_settings(base_, settings_);
        InspectRequest request;
        request.px = px_;
        request.py = py_;
        request.sample = sample_;
        request.heuristic = settings_.heuristic == Heuristic::Maximum ? Heuristic::Power : settings_.heuristic;
        inspection_ = inspect_sample(scene, request);
        error_.clear();
    } catch (const std::exception& e) {
        inspection_.reset();
        error_ = e.what();
    }
    selected_ = -1;
    if (keep) select(*keep);
    trace_ms_ = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    traces_.push_back(trace_ms_);
}

void InspectPanel::select(Strategy st) {
    selected_ = -1;
    if (!inspection_) return;
    for (int i = 0; i < int(inspection_->connections.size()); ++i)
        if (inspection_->connections[i].strategy == st) selected_ = i;
}

void InspectPanel::frame_drawn() {
    if (!pending_) return;
    latency_ms_ = std::chrono::duration<double, std::milli>(clock::now() - *pending_).count();
    latencies_.push_back(latency_ms_);
    pending_.reset();
}

void InspectPanel::draw_overlay(ImDrawList* dl, float left, float top, float scale) const {
    if (!active || !inspection_) return;
    paint(dl, image_view(*inspection_, selected_), left, top, scale);
}

void InspectPanel::side_window(const Rect& where) {
    place(where);
    ImGui::Begin("One sample, seen from the side", nullptr, kPanel | ImGuiWindowFlags_NoScrollbar);
    int view = view_ == SideView::Top ? 1 : 0;
    ImGui::RadioButton("side", &view, 0);
    ImGui::SameLine();
    ImGui::RadioButton("from above", &view, 1);
    view_ = view == 1 ? SideView::Top : SideView::Side;
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("eye subpath blue, light subpath orange; connections: green adds, red dashed blocked, "
                       "violet specular (impossible), grey adds 0; a ring: where a t <= 1 connection lands");
    ImGui::PopStyleColor();
    const ImVec2 origin = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(origin, {origin.x + avail.x, origin.y + avail.y}, IM_COL32(12, 12, 14, 255));
    if (inspection_ && avail.x > 16 && avail.y > 16) {
        side_ = side_view(*inspection_, view_, int(avail.x), int(avail.y), selected_);
        dl->PushClipRect(origin, {origin.x + avail.x, origin.y + avail.y}, true);
        paint(dl, side_, origin.x, origin.y, 1);
        dl->PopClipRect();
    } else {
        ImGui::TextWrapped("%s", error_.empty() ? "Click a pixel of the image to trace its sample." : error_.c_str());
    }
    ImGui::End();
}

void InspectPanel::list_window(const Rect& where) {
    place(where);
    ImGui::Begin("One sample: its connections (s, t)", nullptr, kPanel);
    if (inspection_) sample_lines();  // its buttons may trace another sample
    if (!inspection_) {
        ImGui::TextWrapped("%s", error_.empty() ? "Click a pixel of the image: the lesson's BDPT traces one sample "
                                                  "for it, and this lists every connection of its two subpaths."
                                                : error_.c_str());
        ImGui::End();
        return;
    }
    if (ImGui::BeginTable("connections", 9,
                          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                              ImGuiTableFlags_SizingStretchProp)) {
        connection_columns();
        for (int i = 0; i < int(inspection_->connections.size()); ++i) connection_row(i);
        ImGui::EndTable();
    }
    ImGui::End();
}

// Which pixel and sample, buttons to the previous and the next sample, what it holds.
void InspectPanel::sample_lines() {
    ImGui::Text("pixel (%d, %d), sample %lld:", px_, py_, static_cast<long long>(sample_));
    ImGui::SameLine();
    if (ImGui::ArrowButton("##previous", ImGuiDir_Left) && sample_ > 0) inspect(px_, py_, sample_ - 1, settings_);
    ImGui::SameLine();
    if (ImGui::ArrowButton("##next", ImGuiDir_Right)) inspect(px_, py_, sample_ + 1, settings_);
    if (!inspection_) return;
    const SampleInspection& in = *inspection_;
    ImGui::SameLine();
    ImGui::Text("%zu eye, %zu light vertices, %zu lens crossings; traced in %.2f ms, drawn %.1f ms after the click",
                in.eye.size(), in.light.size(), in.crossings.size(), trace_ms_, latency_ms_);
    ImGui::Text("adds %s to its own pixel, %zu splats (%s heuristic)", rgb_text(in.own_value).c_str(),
                in.splats.size(), heuristic_name(in.request.heuristic));
}

void InspectPanel::connection_columns() {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("s, t", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthFixed);
    for (Heuristic h : kBdptHeuristics)
        ImGui::TableSetupColumn((std::string("w ") + heuristic_name(h)).c_str(), ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("f / p (unweighted)");
    ImGui::TableSetupColumn("added");
    ImGui::TableSetupColumn("to pixel", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("p_0 ... p_k+1 (* this strategy)");
    ImGui::TableHeadersRow();
}

// Connection i: a click selects it (again: unselects); its weight under the
// heuristic in use in brackets.
void InspectPanel::connection_row(int i) {
    const InspectedConnection& c = inspection_->connections[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    char label[32];
    std::snprintf(label, sizeof label, "%d, %d##%d", c.strategy.s, c.strategy.t, i);
    if (ImGui::Selectable(label, selected_ == i, ImGuiSelectableFlags_SpanAllColumns))
        selected_ = selected_ == i ? -1 : i;
    ImGui::TableNextColumn();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colour(status_colour(c.status))), "%s",
                       connection_status_name(c.status));
    for (int h = 0; h < kInspectHeuristics; ++h) {
        ImGui::TableNextColumn();
        const std::string w = weight_text(c.weights[h][c.strategy.s]);
        if (kBdptHeuristics[h] == inspection_->request.heuristic) ImGui::Text("[%s]", w.c_str());
        else ImGui::TextUnformatted(w.c_str());
    }
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(rgb_text(c.contribution).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(rgb_text(c.added).c_str());
    ImGui::TableNextColumn();
    if (c.px >= 0) ImGui::Text("%d, %d%s", c.px, c.py, c.splat() ? " (splat)" : "");
    else ImGui::TextUnformatted("-");
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(pdfs_text(c).c_str());
}

}  // namespace edubpt::viewer
