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
struct alignas(64) SampleCounters {  // own cache line: threads' ++rays never share one (false sharing)
    std::uint64_t samples = 0;       // pixel samples taken (one per pixel per pass)
    std::uint64_t non_finite = 0;    // NaN or infinite contributions (not added)
    std::uint64_t negative = 0;      // contributions with a negative component (not added)
    std::uint64_t lens_samples = 0;  // lens points drawn (0 for a pinhole)
    std::uint64_t rays = 0;          // rays cast, shadow rays included
    std::uint64_t shadow_rays = 0;   // of them, the visibility tests of connections

    SampleCounters& operator+=(const SampleCounters& o) {
        samples += o.samples; non_finite += o.non_finite; negative += o.negative;
        lens_samples += o.lens_samples; rays += o.rays; shadow_rays += o.shadow_rays;
        return *this;
    }
    std::uint64_t rejected() const { return non_finite + negative; }
};

// Whether a contribution may be added; counts it otherwise.
inline bool accept_contribution(const Vec3& v, SampleCounters& counters) {
    if (!is_finite(v)) [[unlikely]] { ++counters.non_finite; return false; }
    if (v.x < 0 || v.y < 0 || v.z < 0) [[unlikely]] { ++counters.negative; return false; }
    return true;
}

class Film {
public:
    Film(int width, int height)
        : width_(width), height_(height), sum_(size_t(width) * height), sum_sq_(size_t(width) * height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    std::int64_t passes() const { return passes_; }

    // A pass in pieces: pixels [begin, end) of it (threads may add disjoint pieces
    // at once), then end_pass() once the whole pass is in.
    void add_pixels(const std::vector<Vec3>& pass, std::size_t begin, std::size_t end);
    void end_pass() { ++passes_; }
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

// Per-strategy accumulation for the bidirectional path tracer (chapter "bdpt"):
// `slots` strategies per pixel, each with the sum of its MIS-weighted
// contributions (double, so that the slots add up to the image), the sum of its
// unweighted contributions and the sum and count of its MIS weights (float and
// 32-bit: for display, and to keep 640x480 under 512 MiB). Which (s, t) a slot
// is, is the bdpt chapter's business (src/bdpt/strategies.h).
class StrategyFilm {
public:
    StrategyFilm(int width, int height, int slots);

    int width() const { return width_; }
    int height() const { return height_; }
    int slots() const { return slots_; }
    std::int64_t passes() const { return passes_; }
    void end_pass() { ++passes_; }

    // ANCHOR: strategy_film_add
    // One contribution of strategy `slot` to pixel `pixel` (row-major index).
    void add(std::size_t pixel, int slot, const Vec3& weighted, const Vec3& unweighted, double weight) {
        const std::size_t i = pixel * slots_ + slot;
        weighted_[i] += weighted;
        float* u = &unweighted_[3 * i];
        u[0] += static_cast<float>(unweighted.x);
        u[1] += static_cast<float>(unweighted.y);
        u[2] += static_cast<float>(unweighted.z);
        weight_sum_[i] += static_cast<float>(weight);
        ++weight_count_[i];
    }
    // ANCHOR_END: strategy_film_add
    // Add another film's passes (same size and slots).
    void merge(const StrategyFilm& other);

    // Means over passes, as images.
    Image weighted(int slot) const;
    Image unweighted(int slot) const;
    // Mean MIS weight over the samples in which the strategy made a path to the pixel.
    Image mean_weight(int slot) const;
    // The same for one pixel.
    Vec3 weighted_at(int slot, int px, int py) const;
    Vec3 unweighted_at(int slot, int px, int py) const;
    double mean_weight_at(int slot, int px, int py) const;
    std::uint32_t count_at(int slot, int px, int py) const;

    std::size_t bytes() const { return bytes_for(width_, height_, slots_); }
    static std::size_t bytes_for(int width, int height, int slots) {
        return std::size_t(width) * height * slots *
               (sizeof(Vec3) + 3 * sizeof(float) + sizeof(float) + sizeof(std::uint32_t));
    }

private:
    int width_, height_, slots_;
    std::int64_t passes_ = 0;
    std::vector<Vec3> weighted_;
    std::vector<float> unweighted_;
    std::vector<float> weight_sum_;
    std::vector<std::uint32_t> weight_count_;
};

}  // namespace edubpt
