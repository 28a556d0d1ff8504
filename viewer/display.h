// Display mapping: the linear values of an image as the 8-bit colours the viewer
// shows, and as text. Pure functions: no OpenGL, no ImGui (tests/test_viewer.cpp
// checks them with known values).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace edubpt::viewer {

// One pixel as OpenGL reads GL_RGBA bytes: red in the low byte, alpha 255.
using Rgba = std::vector<std::uint32_t>;
std::uint32_t pack_rgba(unsigned r, unsigned g, unsigned b);

// A linear value in 0..255 for the screen: sRGB (exactly to_srgb8, the command
// line's PNG) or gamma 2.2. 0 for NaN and values <= 0; 255 from 1 up.
unsigned char display_byte(double linear, bool srgb);

// The image at `exposure` stops, by display_byte.
Rgba tonemap(const Image& image, double exposure, bool srgb);
// MIS weights (the red channel) in [0, 1] as grey levels, linear: 0.5 is mid grey.
Rgba weight_map(const Image& image);

// A perceptual dark-to-bright ramp (close to "inferno") at u in [0, 1], clamped;
// NaN (an error that cannot be measured) gets the top colour. Components in [0, 1].
struct Colour {
    float r, g, b;
};
Colour error_ramp(double u);
// Relative squared errors (the red channel) on the ramp, on a log scale from 1e-4 to 10.
Rgba error_colours(const Image& image);

// "R G B" with four significant digits each.
std::string rgb_text(const Vec3& v);

}  // namespace edubpt::viewer
