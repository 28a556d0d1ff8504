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

// Sums an estimator keeps per pixel in numbered slots beside the image, each a
// share of the pixel's value with the weight it had (the BDPT keeps one slot per
// strategy: src/bdpt/strategy_film.h). What the render loop needs of them: it
// hands on the shares that land on other pixels, and closes each pass. Which
// slot means what is the estimator's business.
class SlotFilm {
public:
    virtual ~SlotFilm() = default;
    // One share of pixel `pixel` (row-major index) in slot `slot`.
    virtual void add(std::size_t pixel, int slot, const Vec3& weighted, const Vec3& unweighted, double weight) = 0;
    virtual void end_pass() = 0;
};

}  // namespace edubpt
