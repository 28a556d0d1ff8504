// The viewer's "inspect one sample" mode: a click on
// the image traces that pixel's sample with the lesson's BDPT
// (src/bdpt/inspect.h), draws its subpaths and connections over the image, the
// scene from the side (or above) with the same paths in a second view, and lists
// every connection (s, t); a row of the list highlights its path in both views.
// Next and previous replay the pixel's other samples (passes).
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bdpt/inspect.h"
#include "bdpt/inspect_drawing.h"
#include "viewer/session.h"
#include "viewer/layout.h"

struct ImDrawList;

namespace edubpt::viewer {

class InspectPanel {
public:
    explicit InspectPanel(const Scene& base) : base_(base) {}

    bool active = false;
    // Trace the sample of pixel (px, py), pass `sample`, with the render settings in use.
    void inspect(int px, int py, std::int64_t sample, const ViewerSettings& settings);
    // Re-trace the current pixel when the settings changed (focus, lens, seed, ...).
    void settings_changed(const ViewerSettings& settings);
    void select(Strategy st);  // highlight the connection of strategy st, if the sample has it

    // Over the image: its top left corner on screen and screen pixels per image pixel.
    void draw_overlay(ImDrawList* dl, float left, float top, float scale) const;
    void side_window(const Rect& where);
    void list_window(const Rect& where);
    // Called when a frame starts (the click it takes arrived before) and once its
    // drawing is done: the latency measured from one to the other.
    void frame_started() { frame_start_ = std::chrono::steady_clock::now(); }
    void frame_drawn();

    const SampleInspection* inspection() const { return inspection_ ? &*inspection_ : nullptr; }
    // Every click's milliseconds from the frame that took it to the end of its
    // drawing, and the inspection's own share (tracing and listing the sample).
    const std::vector<double>& latencies_ms() const { return latencies_; }
    const std::vector<double>& trace_ms() const { return traces_; }

private:
    void retrace();
    void sample_lines();
    void connection_columns();
    void connection_row(int i);
    Scene base_;
    ViewerSettings settings_;
    int px_ = -1, py_ = -1;
    std::int64_t sample_ = 0;
    std::optional<SampleInspection> inspection_;
    int selected_ = -1;
    SideView view_ = SideView::Side;
    Drawing side_;
    std::string error_;
    std::chrono::steady_clock::time_point frame_start_ = std::chrono::steady_clock::now();
    std::optional<std::chrono::steady_clock::time_point> pending_;
    double latency_ms_ = 0, trace_ms_ = 0;
    std::vector<double> latencies_, traces_;
};

}  // namespace edubpt::viewer
