#include "bdpt/strategy_film.h"

namespace edubpt {

StrategyFilm::StrategyFilm(int width, int height, int slots)
    : width_(width), height_(height), slots_(slots) {
    const std::size_t n = std::size_t(width) * height * slots;
    weighted_.assign(n, Vec3{});
    unweighted_.assign(3 * n, 0.0f);
    weight_sum_.assign(n, 0.0f);
    weight_count_.assign(n, 0);
}

void StrategyFilm::merge(const StrategyFilm& o) {
    for (std::size_t i = 0; i < weighted_.size(); ++i) weighted_[i] += o.weighted_[i];
    for (std::size_t i = 0; i < unweighted_.size(); ++i) unweighted_[i] += o.unweighted_[i];
    for (std::size_t i = 0; i < weight_sum_.size(); ++i) {
        weight_sum_[i] += o.weight_sum_[i];
        weight_count_[i] += o.weight_count_[i];
    }
    passes_ += o.passes_;
}

Vec3 StrategyFilm::weighted_at(int slot, int px, int py) const {
    if (passes_ == 0) return {};
    return weighted_[(std::size_t(py) * width_ + px) * slots_ + slot] / double(passes_);
}

Vec3 StrategyFilm::unweighted_at(int slot, int px, int py) const {
    if (passes_ == 0) return {};
    const float* u = &unweighted_[3 * ((std::size_t(py) * width_ + px) * slots_ + slot)];
    return Vec3{u[0], u[1], u[2]} / double(passes_);
}

double StrategyFilm::mean_weight_at(int slot, int px, int py) const {
    const std::size_t i = (std::size_t(py) * width_ + px) * slots_ + slot;
    return weight_count_[i] ? double(weight_sum_[i]) / weight_count_[i] : 0.0;
}

std::uint32_t StrategyFilm::count_at(int slot, int px, int py) const {
    return weight_count_[(std::size_t(py) * width_ + px) * slots_ + slot];
}

Image StrategyFilm::weighted(int slot) const {
    Image im(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) im.at(x, y) = weighted_at(slot, x, y);
    return im;
}

Image StrategyFilm::unweighted(int slot) const {
    Image im(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) im.at(x, y) = unweighted_at(slot, x, y);
    return im;
}

Image StrategyFilm::mean_weight(int slot) const {
    Image im(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) im.at(x, y) = Vec3(mean_weight_at(slot, x, y));
    return im;
}

}  // namespace edubpt
