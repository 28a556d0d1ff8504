// Where the viewer's windows, its image and the grid's tiles are on the screen:
// computed at every frame, written as JSON for tests and scripts (--dump-layout).
// No ImGui here: the interface fills it in.
#pragma once
#include <string>
#include <vector>

#include "bdpt/strategies.h"

namespace edubpt::viewer {

struct Rect {
    float x = 0, y = 0, w = 0, h = 0;
    bool contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

// Where things are on the screen, as of the last frame.
struct Layout {
    Rect controls, main_view, main_image, grid_view, inspector, error_view;
    struct Tile { Strategy strategy; Rect rect; };
    std::vector<Tile> tiles;
    Rect enlarged_tile;
    float image_scale = 1;  // screen pixels per image pixel
    // {"controls": [x, y, w, h], ..., "image_scale": S, "tiles": [{"s": S, "t": T, "rect": [...]}, ...]}
    std::string to_json() const;
    // Screen position of the centre of image pixel (px, py); false when off-screen.
    bool pixel_to_screen(int px, int py, float& x, float& y) const;
};

// The five windows on a screen of `width` x `height`: the controls on the left;
// right of them the image and the grid side by side (the grid takes `grid_share`
// of the width, 0.2 to 0.8) above the pixel table and the error plot.
void place_windows(Layout& layout, float width, float height, float grid_share);

}  // namespace edubpt::viewer
