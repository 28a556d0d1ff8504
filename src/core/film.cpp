#include "core/film.h"

namespace edubpt {

void Film::add_pixels(const std::vector<Vec3>& pass, std::size_t begin, std::size_t end) {
    for (size_t i = begin; i < end; ++i) {
        sum_[i] += pass[i];
        sum_sq_[i] += pass[i] * pass[i];
    }
}

void Film::merge(const Film& other) {
    for (size_t i = 0; i < sum_.size(); ++i) {
        sum_[i] += other.sum_[i];
        sum_sq_[i] += other.sum_sq_[i];
    }
    passes_ += other.passes_;
}

Image Film::mean() const {
    Image im(width_, height_);
    if (passes_ == 0) return im;
    for (size_t i = 0; i < sum_.size(); ++i) im.pixels[i] = sum_[i] / double(passes_);
    return im;
}

Image Film::variance_of_mean() const {
    Image im(width_, height_);
    if (passes_ < 2) return im;
    const double n = double(passes_);
    for (size_t i = 0; i < sum_.size(); ++i) {
        const Vec3 m = sum_[i] / n;
        const Vec3 var = (sum_sq_[i] / n - m * m) * (n / (n - 1));
        im.pixels[i] = Vec3{std::max(var.x, 0.0), std::max(var.y, 0.0), std::max(var.z, 0.0)} / n;
    }
    return im;
}

}  // namespace edubpt
