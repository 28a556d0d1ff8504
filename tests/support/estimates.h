// Means of rendered regions with their standard errors, from a film's per-pixel
// variance of the mean, for z-tests against analytic values.
#pragma once
#include <cmath>

#include "core/film.h"

namespace edubpt::testing {

struct Estimate {
    double mean = 0, std_error = 0;
    // How many standard errors `expected` is away.
    double z(double expected) const { return (mean - expected) / std_error; }
};

// Mean of channel c over the rectangle [x0, x1) x [y0, y1) of an image whose
// pixels are independent estimates with the given variances of the mean.
inline Estimate region_mean(const Image& mean, const Image& variance, int x0, int y0, int x1, int y1,
                            int c = 1) {
    double sum = 0, var = 0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x, ++n) {
            sum += mean.at(x, y)[c];
            var += variance.at(x, y)[c];
        }
    return {sum / n, std::sqrt(var) / n};
}

}  // namespace edubpt::testing
