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

// The largest side of an image any command reads or makes (the scene's resolution too).
constexpr int kMaxImageSide = 16384;

// Throws std::runtime_error naming `path` if width or height is above kMaxImageSide.
void check_image_size(const std::string& path, long long width, long long height);

// "pixel (x, y) is NaN" (or infinite, or negative) for the first such pixel; empty if none.
std::string first_bad_pixel(const Image& image);

// Pixels that PFM and EXR (32-bit floats) cannot hold: NaN or infinite, or finite
// in double but above the float range (written as infinity).
struct UnwritablePixels {
    std::size_t non_finite = 0, above_float = 0;
    std::size_t total() const { return non_finite + above_float; }
};
UnwritablePixels unwritable_pixels(const Image& image);

// Whether every pixel of `image` is 0 in the file `format` writes: as a 32-bit float
// (PFM, EXR), or as 8-bit sRGB after 2^exposure (PNG).
bool writes_black(const Image& image, ImageFormat format, double exposure = 0.0);

// Before any work: `path` can be written as an image (a known extension, not a
// directory, its directory exists and takes a new file). Throws InputError(flag, ...).
void check_output_file(const std::string& flag, const std::string& path);
// The same for any file (CSV, JSON), whatever its extension.
void check_writable_file(const std::string& flag, const std::string& path);
// `dir` is a directory that takes new files, or can be made (its nearest existing
// ancestor is a writable directory). Throws InputError(flag, ...).
void check_creatable_directory(const std::string& flag, const std::string& dir);

// Write atomically (temporary file, then rename). Throws std::runtime_error.
void write_image(const std::string& path, const Image& image, double exposure = 0.0);

// "" if `path` is a regular file (after symbolic links) one may read, else "PATH:
// what is wrong": no such file, a directory, a device or a pipe (which would block
// or never end). Every image a command reads is checked by it before it is opened.
std::string input_file_problem(const std::string& path);

// Read a linear image (PFM or EXR), e.g. a reference. Throws std::runtime_error.
Image read_image(const std::string& path);

// Write a text file atomically, e.g. a CSV or a side-car description.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace edubpt
