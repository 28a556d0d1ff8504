#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <limits>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

#include "core/input_error.h"
#include "core/stop_signals.h"

#include <stb_image_write.h>
#include <tinyexr.h>

namespace edubpt {
namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// A temporary file beside `path`, so that the final rename stays on one file system;
// its name cut so that it is never longer than a name may be (NAME_MAX) when `path`'s is not.
std::string temporary_name(const std::string& path) {
    constexpr std::size_t kNameMax = 255;
    const std::string suffix = ".tmp-" + std::to_string(::getpid());
    const std::filesystem::path p(path);
    std::string name = p.filename().string();
    if (name.size() + suffix.size() > kNameMax) name.resize(kNameMax - suffix.size());
    return (p.parent_path() / (name + suffix)).string();
}

void commit(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp);
        throw std::runtime_error(path + ": cannot write: " + ec.message());
    }
}

// tinyexr's error `err` (freed here) as "PATH: WHAT: MESSAGE".
[[noreturn]] void throw_exr_error(const std::string& path, const char* what, const char* err) {
    const std::string message = err ? err : "unknown error";
    if (err) FreeEXRErrorMessage(err);
    throw std::runtime_error(path + ": " + what + ": " + message);
}

// A file written to the last byte: each write checked, then flushed, synced to the
// disk and closed, each step's failure (a full disk shows at any of them) thrown as
// "PATH: cannot write: REASON". `file` is the name written, `path` the one named.
class CheckedFile {
public:
    CheckedFile(const std::string& file, const std::string& path) : path_(path), f_(std::fopen(file.c_str(), "wb")) {
        if (!f_) fail();
    }
    CheckedFile(const CheckedFile&) = delete;
    CheckedFile& operator=(const CheckedFile&) = delete;
    ~CheckedFile() {
        if (f_) std::fclose(f_);
    }
    void write(const void* data, std::size_t bytes) {
        if (bytes > 0 && std::fwrite(data, 1, bytes, f_) != bytes) fail();
    }
    void close() {
        const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
        const int error = errno;
        const bool closed = std::fclose(f_) == 0;
        f_ = nullptr;
        if (!ok || !closed) {
            errno = ok ? errno : error;
            fail();
        }
    }

private:
    [[noreturn]] void fail() const {
        throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno ? errno : EIO));
    }
    std::string path_;
    std::FILE* f_;
};

// The writers write `file` (the temporary name) and name `path` (the final one) in messages.
void write_pfm(const std::string& file, const std::string& path, const Image& im) {
    CheckedFile out(file, path);
    const std::string header = "PF\n" + std::to_string(im.width) + " " + std::to_string(im.height) + "\n-1.0\n";
    out.write(header.data(), header.size());  // -1: little endian
    std::vector<float> row(3 * static_cast<size_t>(im.width));
    for (int y = im.height - 1; y >= 0; --y) {  // PFM stores the bottom row first
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) row[3 * x + c] = static_cast<float>(im.at(x, y)[c]);
        out.write(row.data(), row.size() * sizeof(float));
    }
    out.close();
}

// The EXR file's bytes: 32-bit float channels B, G, R (the order viewers expect),
// uncompressed below 16x16 pixels, else ZIP (as tinyexr's SaveEXR makes them).
std::vector<unsigned char> exr_bytes(const std::string& path, const Image& im) {
    const std::size_t n = im.pixels.size();
    std::vector<float> channels[3];  // B, G, R
    for (int c = 0; c < 3; ++c) {
        channels[c].resize(n);
        for (std::size_t i = 0; i < n; ++i) channels[c][i] = static_cast<float>(im.pixels[i][2 - c]);
    }
    float* planes[3] = {channels[0].data(), channels[1].data(), channels[2].data()};
    EXRImage image;
    InitEXRImage(&image);
    image.num_channels = 3;
    image.images = reinterpret_cast<unsigned char**>(planes);
    image.width = im.width;
    image.height = im.height;
    EXRHeader header;
    InitEXRHeader(&header);
    header.compression_type =
        im.width < 16 && im.height < 16 ? TINYEXR_COMPRESSIONTYPE_NONE : TINYEXR_COMPRESSIONTYPE_ZIP;
    EXRChannelInfo info[3] = {};
    int types[3] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
    int requested[3] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
    for (int c = 0; c < 3; ++c) info[c].name[0] = "BGR"[c];
    header.num_channels = 3;
    header.channels = info;
    header.pixel_types = types;
    header.requested_pixel_types = requested;
    unsigned char* memory = nullptr;
    const char* err = nullptr;
    const std::size_t size = SaveEXRImageToMemory(&image, &header, &memory, &err);
    if (size == 0 || !memory) throw_exr_error(path, "cannot write EXR", err);
    std::vector<unsigned char> bytes(memory, memory + size);
    std::free(memory);
    return bytes;
}

void write_exr(const std::string& file, const std::string& path, const Image& im) {
    const std::vector<unsigned char> bytes = exr_bytes(path, im);
    CheckedFile out(file, path);
    out.write(bytes.data(), bytes.size());
    out.close();
}

void write_png(const std::string& file, const std::string& path, const Image& im, double exposure) {
    std::vector<unsigned char> rgb(3 * im.pixels.size());
    const double scale = std::exp2(exposure);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = to_srgb8(im.pixels[i][c] * scale);
    std::vector<unsigned char> bytes;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &bytes, im.width, im.height, 3, rgb.data(), 3 * im.width))
        throw std::runtime_error(path + ": cannot write PNG");
    CheckedFile out(file, path);
    out.write(bytes.data(), bytes.size());
    out.close();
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
    check_image_size(path, w, h);
    const int channels = magic == "PF" ? 3 : 1;
    // The header promises this many bytes of pixels: the file must hold them
    // before anything is allocated for them.
    const auto data_begin = static_cast<std::uintmax_t>(in.tellg());
    const std::uintmax_t promised = std::uintmax_t(w) * std::uintmax_t(h) * channels * sizeof(float);
    const std::uintmax_t size = std::filesystem::file_size(path);
    if (size < data_begin || size - data_begin < promised)
        throw std::runtime_error(path + ": truncated PFM file: its header promises " + std::to_string(w) + "x" +
                                 std::to_string(h) + " pixels (" + std::to_string(promised) + " bytes), the file has " +
                                 std::to_string(size - std::min(size, data_begin)));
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
    // The size from the header first, so that a header that claims a huge image is
    // refused before LoadEXR allocates it.
    EXRVersion version;
    if (ParseEXRVersionFromFile(&version, path.c_str()) != TINYEXR_SUCCESS)
        throw std::runtime_error(path + ": not an EXR file");
    EXRHeader header;
    InitEXRHeader(&header);
    const char* header_err = nullptr;
    if (ParseEXRHeaderFromFile(&header, &version, path.c_str(), &header_err) != TINYEXR_SUCCESS) {
        throw_exr_error(path, "cannot read EXR", header_err);
    }
    const long long hw = (long long)header.data_window.max_x - header.data_window.min_x + 1;
    const long long hh = (long long)header.data_window.max_y - header.data_window.min_y + 1;
    FreeEXRHeader(&header);
    if (hw <= 0 || hh <= 0) throw std::runtime_error(path + ": an EXR file without pixels");
    check_image_size(path, hw, hh);
    float* rgba = nullptr;
    int w = 0, h = 0;
    const char* err = nullptr;
    if (LoadEXR(&rgba, &w, &h, path.c_str(), &err) != TINYEXR_SUCCESS) {
        throw_exr_error(path, "cannot read EXR", err);
    }
    Image im(w, h);
    for (size_t i = 0; i < im.pixels.size(); ++i)
        im.pixels[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]};
    std::free(rgba);
    return im;
}

}  // namespace

void check_image_size(const std::string& path, long long width, long long height) {
    if (width > kMaxImageSide || height > kMaxImageSide)
        throw std::runtime_error(path + ": " + std::to_string(width) + "x" + std::to_string(height) +
                                 " pixels: more than " + std::to_string(kMaxImageSide) + " on a side");
}

std::string first_bad_pixel(const Image& image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Vec3& v = image.at(x, y);
            const auto where = [&] { return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") "; };
            for (int c = 0; c < 3; ++c) {
                if (std::isnan(v[c])) return where() + "is NaN";
                if (std::isinf(v[c])) return where() + "is infinite";
                if (v[c] < 0) return where() + "is negative";
            }
        }
    return {};
}

UnwritablePixels unwritable_pixels(const Image& image) {
    UnwritablePixels u;
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    for (const Vec3& v : image.pixels) {
        if (!is_finite(v)) ++u.non_finite;
        else if (std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}) > kFloatMax) ++u.above_float;
    }
    return u;
}

bool writes_black(const Image& image, ImageFormat format, double exposure) {
    const double scale = std::exp2(exposure);
    return std::all_of(image.pixels.begin(), image.pixels.end(), [&](const Vec3& v) {
        for (int c = 0; c < 3; ++c)
            if (format == ImageFormat::Png ? to_srgb8(v[c] * scale) != 0 : static_cast<float>(v[c]) != 0.0f)
                return false;
        return true;
    });
}

void check_output_file(const std::string& flag, const std::string& path) {
    try {
        image_format_of(path);
    } catch (const std::runtime_error& e) {
        throw InputError(flag, e.what());
    }
    check_writable_file(flag, path);
}

void check_writable_file(const std::string& flag, const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(flag, path + " is a directory");
    const fs::path dir = fs::path(path).parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
        throw InputError(flag, path + ": directory " + dir.string() + " does not exist");
    if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
        throw InputError(flag, path + " is not a regular file");
    // The temporary file it will be written through, made and removed at once: the
    // surest test that the directory takes a new file (permissions, /proc, a
    // read-only file system).
    const std::string probe = temporary_name(path);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) throw InputError(flag, path + ": cannot write there: " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
}

void check_creatable_directory(const std::string& flag, const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec);
    if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec)) throw InputError(flag, dir + " exists and is not a directory");
        if (::access(p.c_str(), W_OK | X_OK) != 0)
            throw InputError(flag, dir + ": cannot write there: " + std::strerror(errno));
        return;
    }
    // The nearest ancestor that exists must be a directory that takes new entries.
    fs::path up = p.parent_path();
    while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) up = up.parent_path();
    if (!fs::is_directory(up, ec))
        throw InputError(flag, dir + ": cannot be made: " + up.string() + " is not a directory");
    const std::string probe = (up / (".edubpt-probe-" + std::to_string(::getpid()))).string();
    if (::mkdir(probe.c_str(), 0755) != 0)
        throw InputError(flag, dir + ": cannot be made in " + up.string() + ": " + std::strerror(errno));
    ::rmdir(probe.c_str());
}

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

// Writes `path` through a temporary file beside it, renamed into place when
// `write(tmp)` has written it whole: a reader never sees half a file, and a
// second Ctrl-C during the writing removes the temporary (core/stop_signals.h).
template <typename Write>
void write_through_temporary(const std::string& path, Write write) {
    const std::string tmp = temporary_name(path);
    set_file_being_written(tmp.c_str());
    try {
        write(tmp);
        commit(tmp, path);
    } catch (...) {
        std::filesystem::remove(tmp);
        set_file_being_written(nullptr);
        throw;
    }
    set_file_being_written(nullptr);
}

void write_image(const std::string& path, const Image& image, double exposure) {
    const ImageFormat format = image_format_of(path);
    write_through_temporary(path, [&](const std::string& tmp) {
        switch (format) {
        case ImageFormat::Png: write_png(tmp, path, image, exposure); break;
        case ImageFormat::Pfm: write_pfm(tmp, path, image); break;
        case ImageFormat::Exr: write_exr(tmp, path, image); break;
        }
    });
}

std::string input_file_problem(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return path + ": no such file";
    if (std::filesystem::is_directory(status)) return path + ": is a directory";
    if (!std::filesystem::is_regular_file(status)) return path + ": is not a regular file (a device or a pipe)";
    if (::access(path.c_str(), R_OK) != 0) return path + ": cannot read: " + std::strerror(errno);
    return "";
}

Image read_image(const std::string& path) {
    if (const std::string problem = input_file_problem(path); !problem.empty()) throw std::runtime_error(problem);
    switch (image_format_of(path)) {
    case ImageFormat::Pfm: return read_pfm(path);
    case ImageFormat::Exr: return read_exr(path);
    default: throw std::runtime_error(path + ": PNG is 8-bit sRGB; use a linear PFM or EXR");
    }
}

void write_text_file(const std::string& path, const std::string& text) {
    write_through_temporary(path, [&](const std::string& tmp) {
        CheckedFile out(tmp, path);
        out.write(text.data(), text.size());
        out.close();
    });
}

}  // namespace edubpt
