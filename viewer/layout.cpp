#include "viewer/layout.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace edubpt::viewer {

namespace {
nlohmann::ordered_json rect_json(const Rect& r) { return {r.x, r.y, r.w, r.h}; }
}  // namespace

std::string Layout::to_json() const {
    nlohmann::ordered_json j;
    j["controls"] = rect_json(controls);
    j["main_view"] = rect_json(main_view);
    j["main_image"] = rect_json(main_image);
    j["grid_view"] = rect_json(grid_view);
    j["inspector"] = rect_json(inspector);
    j["error_view"] = rect_json(error_view);
    j["enlarged_tile"] = rect_json(enlarged_tile);
    j["image_scale"] = image_scale;
    j["tiles"] = nlohmann::ordered_json::array();
    for (const Tile& t : tiles) j["tiles"].push_back({{"s", t.strategy.s}, {"t", t.strategy.t}, {"rect", rect_json(t.rect)}});
    return j.dump(2) + "\n";
}

bool Layout::pixel_to_screen(int px, int py, float& x, float& y) const {
    // ImGui floors the mouse position: aim at a whole screen pixel inside the image pixel.
    auto aim = [&](float origin, int p) {
        float v = std::floor(origin + (p + 0.5f) * image_scale);
        while (std::floor((v - origin) / image_scale) < p) v += 1;
        while (std::floor((v - origin) / image_scale) > p) v -= 1;
        return v;
    };
    x = aim(main_image.x, px);
    y = aim(main_image.y, py);
    return main_view.contains(x, y) && main_image.contains(x, y);
}

void place_windows(Layout& layout, float width, float height, float grid_share) {
    const float cw = std::min(340.0f, std::floor(width * 0.24f));
    const float rw = width - cw, half = std::floor(rw * (1 - std::clamp(grid_share, 0.2f, 0.8f)));
    const float top = std::floor(height * 0.62f);
    layout.controls = {0, 0, cw, height};
    layout.main_view = {cw, 0, half, top};  // whole windows; the panels narrow them to their contents
    layout.grid_view = {cw + half, 0, rw - half, top};
    layout.inspector = {cw, top, half, height - top};
    layout.error_view = {cw + half, top, rw - half, height - top};
}

}  // namespace edubpt::viewer
