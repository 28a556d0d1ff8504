#include "viewer/inspect_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "viewer/backend.h"

namespace edubpt::viewer {

namespace {

using clock = std::chrono::steady_clock;

ImU32 colour(const Vec3& c, int alpha = 255) {
    auto byte = [](double v) { return unsigned(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    return IM_COL32(byte(c.x), byte(c.y), byte(c.z), alpha);
}

// The drawing's lists as ImGui draw calls, drawing pixel (x, y) at screen
// (left + x scale, top + y scale); dashes of 9 screen pixels, 5 drawn.
void paint(ImDrawList* dl, const Drawing& d, float left, float top, float scale) {
    auto at = [&](const Vec2& p) { return ImVec2{left + float(p.x) * scale, top + float(p.y) * scale}; };
    const float ui = std::max(1.0f, std::min(scale, 3.0f));  // line widths grow a little with the zoom
    auto line = [&](const DrawLine& l) {
        const ImVec2 a = at(l.a), b = at(l.b);
        const float width = float(l.width) * ui;
        if (!l.dashed) {
            dl->AddLine(a, b, colour(l.colour), width);
            return;
        }
        const float len = std::hypot(b.x - a.x, b.y - a.y);
        for (float u = 0; u < len; u += 9) {
            const float u1 = std::min(len, u + 5);
            dl->AddLine({a.x + (b.x - a.x) * u / len, a.y + (b.y - a.y) * u / len},
                        {a.x + (b.x - a.x) * u1 / len, a.y + (b.y - a.y) * u1 / len}, colour(l.colour), width);
        }
    };
    auto circle = [&](const DrawCircle& c) {
        const ImVec2 centre = at(c.centre);
        const float r = c.connection >= 0 ? float(c.radius) * ui : float(c.radius) * scale;
        if (!c.dashed) {
            dl->AddCircle(centre, r, colour(c.colour), 0, float(c.width) * ui);
            return;
        }
        const int dashes = std::max(4, int(2 * 3.14159f * r / 9));
        for (int i = 0; i < dashes; ++i) {
            const float a0 = 2 * 3.14159f * i / dashes, a1 = a0 + 2 * 3.14159f * (5.0f / 9) / dashes;
            dl->PathArcTo(centre, r, a0, a1, 6);
            dl->PathStroke(colour(c.colour), 0, float(c.width) * ui);
        }
    };
    for (const DrawCircle& c : d.circles)
        if (c.connection < 0) circle(c);
    for (const DrawLine& l : d.lines) line(l);
    for (const DrawCircle& c : d.circles)
        if (c.connection >= 0) circle(c);
    for (const DrawMark& m : d.marks) {
        const ImVec2 p = at(m.at);
        const float r = (m.highlighted ? 6.0f : 4.5f) * std::max(1.0f, ui * 0.7f);
        const ImU32 fill = m.highlighted ? IM_COL32(255, 255, 255, 255) : colour(m.colour);
        const ImU32 black = IM_COL32(0, 0, 0, 255);
        switch (m.shape) {
        case DrawMark::Shape::Dot:
            dl->AddCircleFilled(p, r + 1, black);
            dl->AddCircleFilled(p, r, fill);
            break;
        case DrawMark::Shape::Square:
            dl->AddRectFilled({p.x - r - 1, p.y - r - 1}, {p.x + r + 1, p.y + r + 1}, black);
            dl->AddRectFilled({p.x - r, p.y - r}, {p.x + r, p.y + r}, fill);
            break;
        case DrawMark::Shape::Diamond:
            dl->AddQuadFilled({p.x, p.y - r - 2}, {p.x + r + 2, p.y}, {p.x, p.y + r + 2}, {p.x - r - 2, p.y}, black);
            dl->AddQuadFilled({p.x, p.y - r}, {p.x + r, p.y}, {p.x, p.y + r}, {p.x - r, p.y}, fill);
            break;
        case DrawMark::Shape::Ring:
            dl->AddCircle(p, r + 1, black, 0, 3.5f);
            dl->AddCircle(p, r + 1, fill, 0, 1.5f);
            break;
        }
        if (m.off_image) {  // out of view: a red cross at the border
            const ImU32 red = IM_COL32(255, 50, 50, 255);
            dl->AddLine({p.x - 8, p.y - 8}, {p.x + 8, p.y + 8}, red, 2);
            dl->AddLine({p.x - 8, p.y + 8}, {p.x + 8, p.y - 8}, red, 2);
        }
        dl->AddText({p.x + 7, p.y - 18}, black, m.label.c_str());
        dl->AddText({p.x + 6, p.y - 19}, fill, m.label.c_str());
    }
}

// A weight with four decimals; one too small for them (but not 0) in powers of ten.
std::string weight_text(double w) {
    char b[32];
    std::snprintf(b, sizeof b, w > 0 && w < 5e-5 ? "%.2e" : "%.4f", w);
    return b;
}

std::string rgb(const Vec3& v) {
    char b[96];
    std::snprintf(b, sizeof b, "%.4g %.4g %.4g", v.x, v.y, v.z);
    return b;
}

}  // namespace

void InspectPanel::inspect(int px, int py, std::int64_t sample, const RenderSettings& settings) {
    pending_ = frame_start_;
    px_ = px;
    py_ = py;
    sample_ = std::max<std::int64_t>(0, sample);
    settings_ = settings;
    retrace();
}

void InspectPanel::settings_changed(const RenderSettings& settings) {
    if (px_ < 0 || settings == settings_) return;
    settings_ = settings;
    retrace();
}

void InspectPanel::retrace() {
    const auto t0 = clock::now();
    int keep_s = -1, keep_t = -1;
    if (inspection_ && selected_ >= 0) {
        keep_s = inspection_->connections[selected_].s;
        keep_t = inspection_->connections[selected_].t;
    }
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
    select(keep_s, keep_t);
    trace_ms_ = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    traces_.push_back(trace_ms_);
}

void InspectPanel::select(int s, int t) {
    selected_ = -1;
    if (!inspection_) return;
    for (int i = 0; i < int(inspection_->connections.size()); ++i)
        if (inspection_->connections[i].s == s && inspection_->connections[i].t == t) selected_ = i;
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
    ImGui::SetNextWindowPos({where.x, where.y}, ImGuiCond_Always);
    ImGui::SetNextWindowSize({where.w, where.h}, ImGuiCond_Always);
    ImGui::Begin("One sample, seen from the side", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoScrollbar);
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
    ImGui::SetNextWindowPos({where.x, where.y}, ImGuiCond_Always);
    ImGui::SetNextWindowSize({where.w, where.h}, ImGuiCond_Always);
    ImGui::Begin("One sample: its connections (s, t)", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings);
    if (!inspection_) {
        ImGui::TextWrapped("%s", error_.empty() ? "Click a pixel of the image: the lesson's BDPT traces one sample "
                                                  "for it, and this lists every connection of its two subpaths."
                                                : error_.c_str());
        ImGui::End();
        return;
    }
    const SampleInspection& in = *inspection_;
    ImGui::Text("pixel (%d, %d), sample %lld:", px_, py_, static_cast<long long>(sample_));
    ImGui::SameLine();
    if (ImGui::ArrowButton("##previous", ImGuiDir_Left) && sample_ > 0) inspect(px_, py_, sample_ - 1, settings_);
    ImGui::SameLine();
    if (ImGui::ArrowButton("##next", ImGuiDir_Right)) inspect(px_, py_, sample_ + 1, settings_);
    ImGui::SameLine();
    ImGui::Text("%zu eye, %zu light vertices, %zu lens crossings; traced in %.2f ms, drawn %.1f ms after the click",
                in.eye.size(), in.light.size(), in.crossings.size(), trace_ms_, latency_ms_);
    ImGui::Text("adds %s to its own pixel, %zu splats (%s heuristic)", rgb(in.own_value).c_str(), in.splats.size(),
                heuristic_name(in.request.heuristic));
    const int heuristic_column = in.request.heuristic == Heuristic::Balance ? 1
                                 : in.request.heuristic == Heuristic::Uniform ? 2 : 0;
    if (ImGui::BeginTable("connections", 9,
                          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                              ImGuiTableFlags_SizingStretchProp)) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("s, t", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("w power", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("w balance", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("w uniform", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("f / p (unweighted)");
        ImGui::TableSetupColumn("added");
        ImGui::TableSetupColumn("to pixel", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableSetupColumn("p_0 ... p_k+1 (* this strategy)");
        ImGui::TableHeadersRow();
        for (int i = 0; i < int(in.connections.size()); ++i) {
            const InspectedConnection& c = in.connections[i];
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            char label[32];
            std::snprintf(label, sizeof label, "%d, %d##%d", c.s, c.t, i);
            if (ImGui::Selectable(label, selected_ == i, ImGuiSelectableFlags_SpanAllColumns))
                selected_ = selected_ == i ? -1 : i;
            ImGui::TableNextColumn();
            ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colour(status_colour(c.status))), "%s",
                               connection_status_name(c.status));
            for (int h = 0; h < kInspectHeuristics; ++h) {
                ImGui::TableNextColumn();
                const std::string w = weight_text(c.weights[h][c.s]);
                if (h == heuristic_column) ImGui::Text("[%s]", w.c_str());
                else ImGui::TextUnformatted(w.c_str());
            }
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(rgb(c.contribution).c_str());
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(rgb(c.added).c_str());
            ImGui::TableNextColumn();
            if (c.pixel_x >= 0) ImGui::Text("%d, %d%s", c.pixel_x, c.pixel_y, c.splat ? " (splat)" : "");
            else ImGui::TextUnformatted("-");
            ImGui::TableNextColumn();
            std::string ps;
            for (std::size_t j = 0; j < c.p.size(); ++j) {
                char b[32];
                std::snprintf(b, sizeof b, "%s%s%.3g", j ? " " : "", int(j) == c.s ? "*" : "", c.p[j]);
                ps += b;
            }
            ImGui::TextUnformatted(ps.c_str());
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

}  // namespace edubpt::viewer
