// Comparing two estimators' images with a z-test that uses both images' variances.
//
// Each estimator renders B independent batches (different seeds). The image is
// cut into blocks of bw x bh pixels; for every block and channel the batches give
// B independent block means, hence a mean and an estimated variance of that mean
// that is reliable even where neighbouring pixels are correlated (a light
// subpath splats into several pixels) or where single pixels are too noisy.
// Then z = (mean_a - mean_b) / sqrt(var_a + var_b) per block and channel, and
// for the whole image. Two unbiased estimators of the same image give z that are
// roughly standard normal (Student's t with about B - 1 degrees of freedom).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/render_loop.h"

namespace edubpt::testing {

// B independent images of one estimator.
struct Batches {
    std::vector<Image> images;
    int width() const { return images.empty() ? 0 : images[0].width; }
    int height() const { return images.empty() ? 0 : images[0].height; }
    int count() const { return static_cast<int>(images.size()); }
    // Batch-wise combination, e.g. the difference of two estimators run with the
    // same seeds (a - b): the batches stay independent of each other.
    Batches combine(const Batches& other, double scale_other) const {
        Batches out = *this;
        for (int b = 0; b < count(); ++b)
            for (std::size_t i = 0; i < out.images[b].pixels.size(); ++i)
                out.images[b].pixels[i] += other.images[b].pixels[i] * scale_other;
        return out;
    }
};

// Render `batches` batches of `passes` passes, batch b with seed seed + b.
// rejected (if given) accumulates the run's non-finite and negative counts.
inline Batches render_batches(int width, int height, const PixelEstimator& estimator, int batches,
                              std::int64_t passes, std::uint64_t seed, std::uint64_t* rejected = nullptr,
                              Sampler sampler = Sampler::Independent) {
    Batches out;
    for (int b = 0; b < batches; ++b) {
        RenderOptions options;
        options.passes = passes;
        options.seed = seed + static_cast<std::uint64_t>(b);
        options.sampler = sampler;
        const RenderResult r = render_passes(width, height, options, estimator);
        if (rejected) *rejected += r.counters.rejected();
        out.images.push_back(r.film.mean());
    }
    return out;
}

// Mean over batches of one region's mean, with the estimated variance of it.
struct RegionEstimate {
    double mean = 0, variance = 0;
};
// Channel c of the region, or with kAllChannels the sum of its three channels.
inline constexpr int kAllChannels = -1;
inline RegionEstimate region_estimate(const Batches& b, int x0, int y0, int x1, int y1, int c) {
    const int n = b.count();
    std::vector<double> m(n, 0.0);
    for (int k = 0; k < n; ++k) {
        double sum = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const Vec3& v = b.images[k].at(x, y);
                sum += c == kAllChannels ? v.x + v.y + v.z : v[c];
            }
        m[k] = sum / ((x1 - x0) * (y1 - y0));
    }
    RegionEstimate e;
    for (double v : m) e.mean += v / n;
    double ss = 0;
    for (double v : m) ss += (v - e.mean) * (v - e.mean);
    e.variance = n > 1 ? ss / (n - 1) / n : 0.0;
    return e;
}

struct Comparison {
    int tests = 0;          // blocks x channels with a non-zero variance
    double max_abs_z = 0;   // worst block
    int blocks = 0;         // blocks with a non-zero variance of the channel sum
    double mean_z2 = 0;     // over blocks, of the channel sum: about 1 if they agree
    double whole_z = 0;     // the whole image, luminance-like sum of channels
    double whole_a = 0, whole_b = 0;  // the whole image's means (sum of channels)
    std::string worst;      // where the worst block is
    int degenerate = 0;     // blocks whose means differ while both variances are 0
};

inline Comparison compare_images(const Batches& a, const Batches& b, int bw, int bh) {
    Comparison out;
    double z2 = 0;
    // Batch means of a region's channel sum (channels are correlated: one z per block).
    auto sum_estimate = [](const Batches& bt, int x0, int y0, int x1, int y1) {
        return region_estimate(bt, x0, y0, x1, y1, kAllChannels);
    };
    for (int y0 = 0; y0 + bh <= a.height(); y0 += bh)
        for (int x0 = 0; x0 + bw <= a.width(); x0 += bw) {
            const RegionEstimate sa = sum_estimate(a, x0, y0, x0 + bw, y0 + bh);
            const RegionEstimate sb = sum_estimate(b, x0, y0, x0 + bw, y0 + bh);
            if (sa.variance + sb.variance > 0) {
                ++out.blocks;
                z2 += (sa.mean - sb.mean) * (sa.mean - sb.mean) / (sa.variance + sb.variance);
            }
            for (int c = 0; c < 3; ++c) {
                const RegionEstimate ea = region_estimate(a, x0, y0, x0 + bw, y0 + bh, c);
                const RegionEstimate eb = region_estimate(b, x0, y0, x0 + bw, y0 + bh, c);
                const double var = ea.variance + eb.variance;
                if (!(var > 0)) {
                    if (ea.mean != eb.mean) ++out.degenerate;
                    continue;
                }
                const double z = (ea.mean - eb.mean) / std::sqrt(var);
                ++out.tests;
                if (std::abs(z) > out.max_abs_z) {
                    out.max_abs_z = std::abs(z);
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "block at (%d, %d) channel %d: %.6g vs %.6g, z = %.2f", x0, y0,
                                  c, ea.mean, eb.mean, z);
                    out.worst = buf;
                }
            }
        }
    out.mean_z2 = out.blocks ? z2 / out.blocks : 0.0;
    // The whole image, all channels summed: catches a small global bias.
    const RegionEstimate wa = sum_estimate(a, 0, 0, a.width(), a.height());
    const RegionEstimate wb = sum_estimate(b, 0, 0, b.width(), b.height());
    out.whole_a = wa.mean;
    out.whole_b = wb.mean;
    const double wv = wa.variance + wb.variance;
    out.whole_z = wv > 0 ? (wa.mean - wb.mean) / std::sqrt(wv) : (wa.mean == wb.mean ? 0.0 : INFINITY);
    return out;
}

// The usual verdict: no block and channel beyond z_max, the blocks' mean z^2
// not much above 1 (a generous bound: 1.2 for the t distribution, plus four
// standard deviations of a mean of `blocks` chi-square(1) values), and the
// whole image within 4 standard errors.
inline bool agree(const Comparison& c, double z_max = 5.0) {
    const double z2_limit = 1.2 + 4.0 * std::sqrt(2.0 / std::max(c.blocks, 1));
    return c.tests > 0 && c.degenerate == 0 && c.max_abs_z < z_max && c.mean_z2 < z2_limit &&
           std::abs(c.whole_z) < 4.0;
}

inline std::string describe(const Comparison& c) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%d block tests, max |z| = %.2f (%s), mean z^2 = %.2f over %d blocks, whole image %.6g vs %.6g "
                  "(z = %.2f), %d degenerate",
                  c.tests, c.max_abs_z, c.worst.c_str(), c.mean_z2, c.blocks, c.whole_a, c.whole_b, c.whole_z, c.degenerate);
    return buf;
}

}  // namespace edubpt::testing
