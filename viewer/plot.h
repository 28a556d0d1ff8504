// The error plot of the viewer: relMSE and RMSE against the rendering time, both
// axes logarithmic with a grid line at every power of ten, drawn with ImGui's
// draw list into a rectangle of the screen.
#pragma once
#include <vector>

#include "viewer/layout.h"
#include "viewer/session.h"

struct ImDrawList;

namespace edubpt::viewer {

// The background, and once an error is above 0 the axes and both curves.
void draw_error_plot(ImDrawList* dl, const Rect& where, const std::vector<ErrorPoint>& history);

}  // namespace edubpt::viewer
