// Images: linear RGB in memory; written as PNG (sRGB, 8 bit), PFM or OpenEXR
// (linear HDR) by the file's extension. Files are written to a temporary name
// and renamed, so a reader never sees a half-written image.
#pragma once
#include <string>
#include <vector>

#include "core/vec3.h"

namespace edubpt {

struct Image {
    int width = 0, height = 0;
    std::vector<Vec3> pixels;  // row 0 at the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h) {}
    Vec3& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
    const Vec3& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

enum class ImageFormat { Png, Pfm, Exr };

// The format named by a path's extension; throws std::runtime_error naming the
// path for an unknown one.
ImageFormat image_format_of(const std::string& path);

// Linear value -> 8-bit sRGB, after multiplying by 2^exposure.
unsigned char to_srgb8(double linear);

// Write atomically (temporary file, then rename). Throws std::runtime_error.
void write_image(const std::string& path, const Image& image, double exposure = 0.0);

// Read a linear image (PFM or EXR), e.g. a reference. Throws std::runtime_error.
Image read_image(const std::string& path);

// Write a text file atomically, e.g. a CSV or a side-car description.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace edubpt
