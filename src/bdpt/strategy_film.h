// Chapter "reading the strategy grid": the per-strategy buffers the BDPT fills
// beside the image, one slot per strategy (src/bdpt/strategies.h numbers them).
#pragma once
#include <cstdint>
#include <vector>

#include "core/film.h"

namespace edubpt {

// Per-strategy accumulation for the bidirectional path tracer (chapter "reading
// the strategy grid"): the render loop's SlotFilm (core/film.h) with `slots`
// strategies per pixel, each with the sum of its MIS-weighted
// contributions (double, so that the slots add up to the image), the sum of its
// unweighted contributions and the sum and count of its MIS weights (float and
// 32-bit: for display, and to keep 640x480 under 512 MiB). Which (s, t) a slot
// is, is the bdpt chapter's business (src/bdpt/strategies.h).
class StrategyFilm final : public SlotFilm {
public:
    StrategyFilm(int width, int height, int slots);

    int width() const { return width_; }
    int height() const { return height_; }
    int slots() const { return slots_; }
    std::int64_t passes() const { return passes_; }
    void end_pass() override { ++passes_; }

    // ANCHOR: strategy_film_add
    // One contribution of strategy `slot` to pixel `pixel` (row-major index).
    void add(std::size_t pixel, int slot, const Vec3& weighted, const Vec3& unweighted, double weight) override {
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
