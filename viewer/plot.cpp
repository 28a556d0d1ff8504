#include "viewer/plot.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace edubpt::viewer {

namespace {

// Times below a millisecond are drawn at a millisecond.
double plotted_time(double seconds) { return std::max(seconds, 1e-3); }

// The powers of ten `first` .. `last` (their exponents) around lo .. hi: at least one decade.
struct Decades {
    double first, last;
};
Decades decades_around(double lo, double hi) {
    const double first = std::floor(std::log10(lo));
    return {first, std::max(first + 1, std::ceil(std::log10(hi)))};
}

// Screen positions of times (x) and errors (y) on log-log axes in `where`,
// with room for the labels on the left and at the bottom.
struct LogAxes {
    Rect where;
    Decades time, error;
    static constexpr float kLeft = 44, kBottom = 20;
    float x(double seconds) const {
        return where.x + kLeft +
               float((std::log10(plotted_time(seconds)) - time.first) / (time.last - time.first)) *
                   (where.w - kLeft - 6);
    }
    float y(double e) const {
        return where.y + 4 +
               float(1 - (std::log10(e) - error.first) / (error.last - error.first)) * (where.h - kBottom - 8);
    }
};

// The axes for `history`; false while no error is above 0.
bool axes_for(const std::vector<ErrorPoint>& history, const Rect& where, LogAxes& axes) {
    double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
    for (const ErrorPoint& e : history) {
        tmin = std::min(tmin, plotted_time(e.seconds));
        tmax = std::max(tmax, plotted_time(e.seconds));
        for (double v : {e.relmse, e.rmse})
            if (v > 0) {
                emin = std::min(emin, v);
                emax = std::max(emax, v);
            }
    }
    if (!(emax > 0)) return false;
    axes = {where, decades_around(tmin, tmax), decades_around(emin, emax)};
    return true;
}

void draw_grid(ImDrawList* dl, const LogAxes& a) {
    const Rect& r = a.where;
    const ImU32 line = IM_COL32(60, 60, 70, 255), label = IM_COL32(170, 170, 170, 255);
    char b[32];
    for (double l = a.error.first; l <= a.error.last; ++l) {
        const float y = a.y(std::pow(10, l));
        dl->AddLine({r.x + LogAxes::kLeft, y}, {r.x + r.w - 6, y}, line);
        std::snprintf(b, sizeof b, "1e%d", int(l));
        dl->AddText({r.x + 2, y - 7}, label, b);
    }
    for (double l = a.time.first; l <= a.time.last; ++l) {
        const float x = a.x(std::pow(10, l));
        dl->AddLine({x, r.y + 4}, {x, r.y + r.h - LogAxes::kBottom}, line);
        std::snprintf(b, sizeof b, "%gs", std::pow(10, l));
        dl->AddText({x - 8, r.y + r.h - LogAxes::kBottom + 2}, label, b);
    }
}

// One curve: relMSE (series 0) or RMSE (series 1), its points above 0 joined.
void draw_curve(ImDrawList* dl, const LogAxes& a, const std::vector<ErrorPoint>& history, int series, ImU32 colour) {
    std::vector<ImVec2> points;
    for (const ErrorPoint& e : history) {
        const double v = series == 0 ? e.relmse : e.rmse;
        if (v > 0) points.push_back({a.x(e.seconds), a.y(v)});
    }
    if (points.size() >= 2) dl->AddPolyline(points.data(), int(points.size()), colour, 0, 2);
    else if (points.size() == 1) dl->AddCircleFilled(points[0], 3, colour);
}

}  // namespace

void draw_error_plot(ImDrawList* dl, const Rect& where, const std::vector<ErrorPoint>& history) {
    dl->AddRectFilled({where.x, where.y}, {where.x + where.w, where.y + where.h}, IM_COL32(20, 20, 24, 255));
    LogAxes axes;
    if (!axes_for(history, where, axes)) return;
    draw_grid(dl, axes);
    const ImU32 relmse = IM_COL32(255, 170, 60, 255), rmse = IM_COL32(90, 200, 255, 255);
    draw_curve(dl, axes, history, 0, relmse);
    draw_curve(dl, axes, history, 1, rmse);
    dl->AddText({where.x + LogAxes::kLeft + 6, where.y + 6}, relmse, "relMSE");
    dl->AddText({where.x + LogAxes::kLeft + 70, where.y + 6}, rmse, "RMSE");
}

}  // namespace edubpt::viewer
