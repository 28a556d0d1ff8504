// The strategy grid, laid out like Veach's figure: one row per path length k,
// one tile per strategy (s light vertices, t eye vertices, s + t = k + 1), of the
// kind chosen (weighted, unweighted, MIS weight); a click enlarges a tile.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "viewer/gl_images.h"
#include "viewer/panel.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

namespace {

// The snapshot's tile of strategy st, or -1.
int tile_index(const Snapshot& snap, Strategy st) {
    int index = -1;
    for (size_t i = 0; i < snap.tiles.size(); ++i)
        if (snap.tiles[i].strategy == st) index = int(i);
    return index;
}

// Which image of the strategies the grid shows; true when the choice changed.
bool tile_kind_buttons(TileKind& kind) {
    int k = int(kind);
    bool changed = ImGui::RadioButton("weighted  w f/p", &k, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("unweighted  f/p", &k, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("MIS weight w", &k, 2);
    kind = TileKind(k);
    return changed;
}

}  // namespace

void ViewerUi::grid_window() {
    place(layout_.grid_view);
    ImGui::Begin("Strategies (s light vertices, t eye vertices)", nullptr,
                 kPanel | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    const bool changed = tile_kind_buttons(opt_.tile_kind);
    layout_.tiles.clear();
    layout_.enlarged_tile = {};
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    layout_.grid_view = {origin.x, origin.y, avail.x, avail.y};
    if (!snap_ || !snap_->has_strategies || snap_->mean.width == 0) {
        ImGui::TextWrapped(Session::algorithm_has_strategies("bdpt")
                               ? "Per-strategy images come from the BDPT: choose algorithm bdpt."
                               : "Per-strategy images need the BDPT, which this build does not have yet.");
        if (changed) session_.request_tiles(opt_.tile_kind, enlarged_, 128);
        ImGui::End();
        return;
    }
    const float aspect = float(snap_->mean.height) / float(snap_->mean.width);
    if (enlarged_) enlarged_tile_view(aspect);
    else tile_grid(aspect);
    session_.request_tiles(opt_.tile_kind, enlarged_,
                           int(layout_.tiles.empty() ? 128 : layout_.tiles.front().rect.w));
    ImGui::End();
}

// One strategy's image at full resolution; a click (or the button) goes back to the grid.
void ViewerUi::enlarged_tile_view(float aspect) {
    const Strategy shown = *enlarged_;
    if (ImGui::Button("Back to the grid")) enlarged_.reset();
    ImGui::SameLine();
    ImGui::Text("s = %d, t = %d: path length %d", shown.s, shown.t, shown.length());
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float w = std::min(avail.x, avail.y / aspect), h = w * aspect;
    const ImVec2 p{std::round(origin.x + (avail.x - w) / 2), origin.y};
    ImGui::SetCursorScreenPos(p);
    if (ImGui::InvisibleButton("##enlarged", {std::max(w, 1.0f), std::max(h, 1.0f)})) enlarged_.reset();
    if (snap_->enlarged >= 0 && snap_->tiles[snap_->enlarged].strategy == shown)
        ImGui::GetWindowDrawList()->AddImage(enlarged_tex_->handle(), p, {p.x + w, p.y + h});
    layout_.enlarged_tile = {p.x, p.y, w, h};
}

// Rows k = 1 .. K under a header s = 0 .. K + 1, each tile as wide as the cells allow.
void ViewerUi::tile_grid(float aspect) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const int K = std::max(1, snap_->max_length_shown);
    const float label_w = ImGui::CalcTextSize("k=00 ").x, head_h = ImGui::GetTextLineHeight() + 2;
    const float cell_w = (avail.x - label_w) / float(K + 2);
    const float cell_h = (avail.y - head_h) / float(K);
    const float tw = std::floor(std::min(cell_w - 2, (cell_h - 2) / aspect)), th = std::floor(tw * aspect);
    char b[32];
    for (int s = 0; s <= K + 1; ++s) {
        std::snprintf(b, sizeof b, "s=%d", s);
        dl->AddText({origin.x + label_w + s * cell_w + 2, origin.y}, IM_COL32(200, 200, 200, 255), b);
    }
    for (int k = 1; k <= K; ++k) {
        const float y = std::round(origin.y + head_h + (k - 1) * cell_h);
        std::snprintf(b, sizeof b, "k=%d", k);
        dl->AddText({origin.x, y + th / 2 - 6}, IM_COL32(200, 200, 200, 255), b);
        for (int s = 0; s <= k + 1; ++s) tile_cell({s, k + 1 - s}, std::round(origin.x + label_w + s * cell_w), y, tw, th);
    }
}

// The tile of strategy st at screen (x, y): its image (or grey while it has
// none), its label, a tooltip; a click enlarges it.
void ViewerUi::tile_cell(Strategy st, float x, float y, float tw, float th) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const auto [s, t] = st;
    const int k = st.length(), index = tile_index(*snap_, st);
    const ImVec2 p{x, y};
    ImGui::SetCursorScreenPos(p);
    ImGui::PushID(k * 100 + s);
    if (ImGui::InvisibleButton("##tile", {std::max(tw, 1.0f), std::max(th, 1.0f)})) enlarged_ = st;
    ImGui::PopID();
    if (index >= 0 && snap_->tiles[index].image.width > 0)
        dl->AddImage(tile_tex_[index]->handle(), p, {p.x + tw, p.y + th});
    else
        dl->AddRectFilled(p, {p.x + tw, p.y + th}, IM_COL32(40, 40, 40, 255));
    char b[32];
    std::snprintf(b, sizeof b, "%d,%d", s, t);
    const ImVec2 ts = ImGui::CalcTextSize(b);
    dl->AddRectFilled(p, {p.x + ts.x + 4, p.y + ts.y + 2}, IM_COL32(0, 0, 0, 170));
    dl->AddText({p.x + 2, p.y + 1}, IM_COL32(255, 255, 255, 255), b);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("s = %d light vertices, t = %d eye vertices\npath length %d\nclick to enlarge", s, t, k);
    layout_.tiles.push_back({st, {p.x, p.y, tw, th}});
}

}  // namespace edubpt::viewer
