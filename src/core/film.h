// Accumulation of passes. One pass gives every pixel one sample (one eye
// subpath, and for light tracing and BDPT one light subpath too). The film keeps
// the sum and the sum of squares of the per-pass values, so every pixel has a
// mean and an estimated variance of that mean (used by the z-tests).
#pragma once
#include <cstdint>
#include <vector>

#include "core/image.h"

namespace edubpt {

// Samples that could not be added, counted rather than dropped silently.
struct SampleCounters {
    std::uint64_t samples = 0;       // pixel samples taken (one per pixel per pass)
    std::uint64_t non_finite = 0;    // NaN or infinite contributions (not added)
    std::uint64_t negative = 0;      // contributions with a negative component (not added)
    std::uint64_t lens_samples = 0;  // lens points drawn (0 for a pinhole)
    std::uint64_t rays = 0;          // rays cast, shadow rays included

    SampleCounters& operator+=(const SampleCounters& o) {
        samples += o.samples; non_finite += o.non_finite; negative += o.negative;
        lens_samples += o.lens_samples; rays += o.rays;
        return *this;
    }
    std::uint64_t rejected() const { return non_finite + negative; }
};

// Whether a contribution may be added; counts it otherwise.
inline bool accept_contribution(const Vec3& v, SampleCounters& counters) {
    if (!is_finite(v)) { ++counters.non_finite; return false; }
    if (v.x < 0 || v.y < 0 || v.z < 0) { ++counters.negative; return false; }
    return true;
}

class Film {
public:
    Film(int width, int height)
        : width_(width), height_(height), sum_(size_t(width) * height), sum_sq_(size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    std::int64_t passes() const { return passes_; }

    void add_pass(const std::vector<Vec3>& pass);
    // Add another film's passes (same size): rendering in pieces sums the same.
    void merge(const Film& other);

    // Mean over passes: the pixel estimate.
    Image mean() const;
    // Estimated variance of the mean of each pixel (sample variance / passes).
    Image variance_of_mean() const;

private:
    int width_, height_;
    std::int64_t passes_ = 0;
    std::vector<Vec3> sum_, sum_sq_;
};

}  // namespace edubpt
