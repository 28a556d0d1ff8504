// What every window of the viewer has in common: a fixed place on the screen
// (viewer/layout.h), no moving, resizing, collapsing or remembered settings.
#pragma once
#include <imgui.h>

#include "viewer/layout.h"

namespace edubpt::viewer {

constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

// The next window (ImGui::Begin) goes at `where`.
inline void place(const Rect& where) {
    ImGui::SetNextWindowPos({where.x, where.y}, ImGuiCond_Always);
    ImGui::SetNextWindowSize({where.w, where.h}, ImGuiCond_Always);
}

}  // namespace edubpt::viewer
