// A 5x7 bitmap font for labels drawn into images: the per-strategy grid's
// "s=1 t=2" and the inspection's vertex names "x1", "y0". Digits and the few
// letters and signs those use; any other character is a blank.
#pragma once
#include <string>

#include "core/image.h"

namespace edubpt {

// Draw `text` with its top left corner at (x, y), each font pixel `scale` image
// pixels wide; 6 * scale pixels per character. Clipped to the image.
void draw_text(Image& im, int x, int y, const std::string& text, int scale, const Vec3& colour);

}  // namespace edubpt
