#include "core/image.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <stb_image_write.h>
#include <tinyexr.h>

namespace edubpt {
namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// A temporary file beside `path`, so that the final rename stays on one file system.
std::string temporary_name(const std::string& path) {
    return path + ".tmp-" + std::to_string(::getpid());
}

void commit(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp);
        throw std::runtime_error(path + ": cannot write: " + ec.message());
    }
}

void write_pfm(const std::string& file, const Image& im) {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f) throw std::runtime_error(file + ": cannot write: " + std::strerror(errno));
    std::fprintf(f, "PF\n%d %d\n-1.0\n", im.width, im.height);  // -1: little endian
    std::vector<float> row(3 * static_cast<size_t>(im.width));
    bool ok = true;
    for (int y = im.height - 1; y >= 0 && ok; --y) {  // PFM stores the bottom row first
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) row[3 * x + c] = static_cast<float>(im.at(x, y)[c]);
        ok = std::fwrite(row.data(), sizeof(float), row.size(), f) == row.size();
    }
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw std::runtime_error(file + ": write failed");
}

void write_exr(const std::string& file, const Image& im) {
    std::vector<float> rgb(3 * im.pixels.size());
    for (size_t i = 0; i < im.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = static_cast<float>(im.pixels[i][c]);
    const char* err = nullptr;
    // save_as_fp16 = 0: full 32-bit floats.
    if (SaveEXR(rgb.data(), im.width, im.height, 3, 0, file.c_str(), &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "unknown error";
        if (err) FreeEXRErrorMessage(err);
        throw std::runtime_error(file + ": cannot write EXR: " + msg);
    }
}

void write_png(const std::string& file, const Image& im, double exposure) {
    std::vector<unsigned char> rgb(3 * im.pixels.size());
    const double scale = std::exp2(exposure);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = to_srgb8(im.pixels[i][c] * scale);
    if (!stbi_write_png(file.c_str(), im.width, im.height, 3, rgb.data(), 3 * im.width))
        throw std::runtime_error(file + ": cannot write PNG");
}

Image read_pfm(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    in.get();
    if (!in || (magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || scale == 0)
        throw std::runtime_error(path + ": not a PFM file");
    if (scale > 0) throw std::runtime_error(path + ": big-endian PFM is not supported");
    const int channels = magic == "PF" ? 3 : 1;
    Image im(w, h);
    std::vector<float> row(static_cast<size_t>(channels) * w);
    for (int y = h - 1; y >= 0; --y) {
        if (!in.read(reinterpret_cast<char*>(row.data()), row.size() * sizeof(float)))
            throw std::runtime_error(path + ": truncated PFM file");
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) im.at(x, y)[c] = row[channels * x + (channels == 3 ? c : 0)];
    }
    return im;
}

Image read_exr(const std::string& path) {
    float* rgba = nullptr;
    int w = 0, h = 0;
    const char* err = nullptr;
    if (LoadEXR(&rgba, &w, &h, path.c_str(), &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "unknown error";
        if (err) FreeEXRErrorMessage(err);
        throw std::runtime_error(path + ": cannot read EXR: " + msg);
    }
    Image im(w, h);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        im.pixels[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]};
    std::free(rgba);
    return im;
}

}  // namespace

ImageFormat image_format_of(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".pfm") return ImageFormat::Pfm;
    if (ext == ".exr") return ImageFormat::Exr;
    throw std::runtime_error(path + ": unknown image format \"" + ext +
                             "\" (use .png, .pfm or .exr)");
}

unsigned char to_srgb8(double v) {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 255;
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    return static_cast<unsigned char>(std::lround(s * 255.0));
}

void write_image(const std::string& path, const Image& image, double exposure) {
    const ImageFormat format = image_format_of(path);
    const std::string tmp = temporary_name(path);
    try {
        switch (format) {
        case ImageFormat::Png: write_png(tmp, image, exposure); break;
        case ImageFormat::Pfm: write_pfm(tmp, image); break;
        case ImageFormat::Exr: write_exr(tmp, image); break;
        }
    } catch (...) {
        std::filesystem::remove(tmp);
        throw;
    }
    commit(tmp, path);
}

Image read_image(const std::string& path) {
    switch (image_format_of(path)) {
    case ImageFormat::Pfm: return read_pfm(path);
    case ImageFormat::Exr: return read_exr(path);
    default: throw std::runtime_error(path + ": PNG is 8-bit sRGB; use a linear PFM or EXR");
    }
}

void write_text_file(const std::string& path, const std::string& text) {
    const std::string tmp = temporary_name(path);
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) {
            std::filesystem::remove(tmp);
            throw std::runtime_error(path + ": cannot write");
        }
    }
    commit(tmp, path);
}

}  // namespace edubpt
