#include "viewer/display.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <functional>

namespace edubpt::viewer {

namespace {

// 8-bit display values by table lookup: thresholds[k] is the smallest linear
// value that maps to k + 1, found by bisection on the mapping itself, so the
// sRGB table gives exactly the command line's PNG (to_srgb8), only faster.
struct DisplayTable {
    std::array<double, 255> thresholds;
    std::vector<unsigned char> guess;  // by the float's top bits: within a step or two
    explicit DisplayTable(const std::function<int(double)>& f) : guess(kBuckets) {
        for (int k = 1; k <= 255; ++k) {
            double lo = 0, hi = 1;
            for (;;) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                (f(mid) >= k ? hi : lo) = mid;
            }
            thresholds[k - 1] = hi;
        }
        for (std::uint32_t b = 0; b < kBuckets; ++b) {
            const double v = std::bit_cast<float>(b << kShift);
            guess[b] = static_cast<unsigned char>(
                std::upper_bound(thresholds.begin(), thresholds.end(), v) - thresholds.begin());
        }
    }
    unsigned char operator()(double v) const {
        if (!(v > 0)) return 0;
        if (v >= 1) return 255;
        int k = guess[std::bit_cast<std::uint32_t>(static_cast<float>(v)) >> kShift];
        while (k < 255 && v >= thresholds[k]) ++k;     // exact: the same answer as
        while (k > 0 && v < thresholds[k - 1]) --k;    // a binary search on thresholds
        return static_cast<unsigned char>(k);
    }
    static constexpr int kShift = 15;
    static constexpr std::uint32_t kBuckets = (0x3f800000u >> kShift) + 1;  // floats below 1
};

const DisplayTable& srgb_table() {
    static const DisplayTable t([](double v) { return int(to_srgb8(v)); });
    return t;
}
const DisplayTable& gamma_table() {
    static const DisplayTable t([](double v) {
        if (!(v > 0)) return 0;
        if (v >= 1) return 255;
        return int(std::lround(std::pow(v, 1 / 2.2) * 255));
    });
    return t;
}

}  // namespace

std::uint32_t pack_rgba(unsigned r, unsigned g, unsigned b) { return r | (g << 8) | (b << 16) | (0xffu << 24); }

unsigned char display_byte(double linear, bool srgb) { return (srgb ? srgb_table() : gamma_table())(linear); }

Rgba tonemap(const Image& im, double exposure, bool srgb) {
    const DisplayTable& t = srgb ? srgb_table() : gamma_table();
    const double scale = std::exp2(exposure);
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const Vec3& v = im.pixels[i];
        out[i] = pack_rgba(t(v.x * scale), t(v.y * scale), t(v.z * scale));
    }
    return out;
}

Rgba weight_map(const Image& im) {
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const auto g = static_cast<unsigned>(std::lround(std::clamp(im.pixels[i].x, 0.0, 1.0) * 255));
        out[i] = pack_rgba(g, g, g);
    }
    return out;
}

Colour error_ramp(double u) {
    static const float stops[][3] = {{0.00f, 0.00f, 0.02f}, {0.26f, 0.04f, 0.41f}, {0.58f, 0.15f, 0.40f},
                                     {0.87f, 0.32f, 0.23f}, {0.99f, 0.65f, 0.04f}, {0.99f, 1.00f, 0.64f}};
    // NaN is tested first: int(NaN) would index anywhere.
    u = std::isnan(u) ? 5.0 : std::clamp(u, 0.0, 1.0) * 5;
    const int i = std::min(4, int(u));
    const float f = float(u - i);
    return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
            stops[i][2] + f * (stops[i + 1][2] - stops[i][2])};
}

Rgba error_colours(const Image& im) {
    Rgba out(im.pixels.size());
    for (size_t i = 0; i < out.size(); ++i) {
        const double e = im.pixels[i].x;
        const Colour c = error_ramp((std::log10(std::max(e, 1e-12)) + 4) / 5);
        out[i] = pack_rgba(unsigned(c.r * 255), unsigned(c.g * 255), unsigned(c.b * 255));
    }
    return out;
}

std::string rgb_text(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g %.4g %.4g", v.x, v.y, v.z);
    return buf;
}

}  // namespace edubpt::viewer
