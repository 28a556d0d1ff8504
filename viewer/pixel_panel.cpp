// The pixel table: what every strategy adds to the selected pixel (weighted),
// what it would give alone (unweighted) and its mean MIS weight, with the
// longer paths and the sum; bar charts of the first and the last below.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <sstream>
#include <string>
#include <vector>

#include "viewer/display.h"
#include "viewer/panel.h"
#include "viewer/ui.h"

namespace edubpt::viewer {

namespace {

// The probe's strategies by path length, then s; without those that add nothing when `hide_zero`.
std::vector<StrategyPixel> rows_shown(const Snapshot& snap, bool hide_zero) {
    std::vector<StrategyPixel> rows;
    for (const StrategyPixel& p : snap.probe)
        if (!hide_zero || !is_black(p.weighted) || !is_black(p.unweighted)) rows.push_back(p);
    std::stable_sort(rows.begin(), rows.end(), [](const StrategyPixel& a, const StrategyPixel& b) {
        return a.strategy.length() != b.strategy.length() ? a.strategy.length() < b.strategy.length() : a.strategy.s < b.strategy.s;
    });
    return rows;
}

void strategy_row(const StrategyPixel& p) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn(); ImGui::Text("%d", p.strategy.s);
    ImGui::TableNextColumn(); ImGui::Text("%d", p.strategy.t);
    ImGui::TableNextColumn(); ImGui::Text("%d", p.strategy.length());
    ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(p.weighted).c_str());
    ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(p.unweighted).c_str());
    ImGui::TableNextColumn(); ImGui::Text("%.3f", p.mean_weight);
}

// A row that is not a strategy: its name, "> K" for the paths longer than K
// (none for K < 0), a weighted value.
void summary_row(const char* name, int longer_than, const Vec3& weighted) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn(); ImGui::TextUnformatted(name);
    ImGui::TableNextColumn();
    ImGui::TableNextColumn();
    if (longer_than >= 0) ImGui::Text(">%d", longer_than);
    ImGui::TableNextColumn(); ImGui::TextUnformatted(rgb_text(weighted).c_str());
}

// The rows, the longer paths and their sum (the pixel's value), `height` high.
void strategy_table(const std::vector<StrategyPixel>& rows, const Snapshot& snap, float height) {
    if (!ImGui::BeginTable("strategies", 6,
                           ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                               ImGuiTableFlags_SizingStretchProp,
                           {0, height}))
        return;
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("s", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("t", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("weighted (RGB)");
    ImGui::TableSetupColumn("unweighted (RGB)");
    ImGui::TableSetupColumn("mean w", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableHeadersRow();
    Vec3 sum;
    for (const StrategyPixel& p : rows) {
        sum += p.weighted;
        strategy_row(p);
    }
    if (!is_black(snap.probe_longer)) {
        sum += snap.probe_longer;
        summary_row("longer", snap.max_length_shown, snap.probe_longer);
    }
    summary_row("sum", -1, sum);
    ImGui::EndTable();
}

// Over the histogram just drawn: the strategy under the mouse and its value.
void histogram_tooltip(const std::vector<StrategyPixel>& rows, const std::vector<float>& values, const char* format) {
    if (!ImGui::IsItemHovered() || rows.empty()) return;
    const float u = (ImGui::GetIO().MousePos.x - ImGui::GetItemRectMin().x) / ImGui::GetItemRectSize().x;
    const int i = std::clamp(int(u * rows.size()), 0, int(rows.size()) - 1);
    ImGui::SetTooltip(format, rows[i].strategy.s, rows[i].strategy.t, values[i]);
}

// Bar charts: the luminance of each strategy's weighted contribution, and its mean weight.
void bar_charts(const std::vector<StrategyPixel>& rows, float height) {
    std::vector<float> contrib, weights;
    for (const StrategyPixel& p : rows) {
        contrib.push_back(float(luminance(p.weighted)));
        weights.push_back(float(p.mean_weight));
    }
    const float bw = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    ImGui::PlotHistogram("##contrib", contrib.data(), int(contrib.size()), 0, "weighted (luminance)", 0, FLT_MAX,
                         {bw, height - 4});
    histogram_tooltip(rows, contrib, "s = %d, t = %d: %.4g");
    ImGui::SameLine();
    ImGui::PlotHistogram("##weights", weights.data(), int(weights.size()), 0, "mean MIS weight", 0, 1,
                         {bw, height - 4});
    histogram_tooltip(rows, weights, "s = %d, t = %d: %.3f");
}

}  // namespace

void ViewerUi::inspector_window() {
    place(layout_.inspector);
    ImGui::Begin("Pixel", nullptr, kPanel);
    const bool selected = snap_ && sel_x_ >= 0 && sel_x_ < snap_->mean.width && sel_y_ < snap_->mean.height;
    if (selected) {
        ImGui::Text("pixel (%d, %d): %s", sel_x_, sel_y_, rgb_text(snap_->mean.at(sel_x_, sel_y_)).c_str());
        ImGui::SameLine();
        ImGui::Checkbox("hide strategies that add nothing", &hide_zero_rows_);
    }
    if (!selected)
        ImGui::TextWrapped("Click a pixel of the image: this panel shows what every strategy adds to it.");
    else if (!snap_->has_strategies)
        ImGui::TextWrapped("Per-strategy values need the BDPT.");
    else if (snap_->probe_x != sel_x_ || snap_->probe_y != sel_y_)
        ImGui::TextUnformatted("reading the strategies ...");
    else {
        const std::vector<StrategyPixel> rows = rows_shown(*snap_, hide_zero_rows_);
        const float avail_h = ImGui::GetContentRegionAvail().y;
        const float chart_h = std::max(60.0f, avail_h * 0.32f);
        strategy_table(rows, *snap_, avail_h - chart_h - 8);
        bar_charts(rows, chart_h);
    }
    ImGui::End();
}

std::string ViewerUi::pixel_table_csv() const {
    std::ostringstream o;
    o.precision(17);
    o << "# pixel," << sel_x_ << "," << sel_y_ << "\n";
    if (snap_) {
        o << "# passes," << snap_->passes << "\n";
        if (sel_x_ >= 0 && sel_x_ < snap_->mean.width && sel_y_ >= 0 && sel_y_ < snap_->mean.height) {
            const Vec3& v = snap_->mean.at(sel_x_, sel_y_);
            o << "# image," << v.x << "," << v.y << "," << v.z << "\n";
        }
    }
    o << "s,t,length,weighted_r,weighted_g,weighted_b,unweighted_r,unweighted_g,unweighted_b,weight\n";
    const bool probed = snap_ && snap_->probe_x == sel_x_ && snap_->probe_y == sel_y_;
    if (probed)
        for (const StrategyPixel& p : snap_->probe)
            o << p.strategy.s << "," << p.strategy.t << "," << p.strategy.length() << "," << p.weighted.x << "," << p.weighted.y << ","
              << p.weighted.z << "," << p.unweighted.x << "," << p.unweighted.y << "," << p.unweighted.z << ","
              << p.mean_weight << "\n";
    if (probed && snap_->has_strategies)
        o << "# longer," << snap_->probe_longer.x << "," << snap_->probe_longer.y << "," << snap_->probe_longer.z
          << "\n";
    return o.str();
}

}  // namespace edubpt::viewer
