// Tools of the stability tests (chapter "hard cases", tests/test_stability.cpp):
// a render that also records, per pixel, the largest single contribution it got
// (the firefly check), pixel values by quadrature for scenes whose radiance is
// known in closed form, and the z-test of tests/support/image_compare.h against them.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/algorithms.h"
#include "bdpt/bdpt.h"
#include "engine/bdpt_engine.h"
#include "camera/camera.h"
#include "core/render_loop.h"
#include "core/scene_file.h"
#include "support/image_compare.h"

namespace edubpt::testing {

struct StabilityRun {
    std::string algo;
    int width = 0, height = 0;
    std::int64_t passes = 0;    // in all batches together
    Batches batches;            // independent batches (tests/support/image_compare.h)
    Image mean;                 // over all batches
    SampleCounters counters;
    std::vector<Vec3> largest;  // per pixel, per channel: the largest single contribution
    std::vector<std::uint32_t> contributions;  // per pixel: how many were not 0
    // BDPT only (BdptSettings::inspect): the MIS weights it used.
    std::uint64_t connections = 0;
    double min_weight = INFINITY, max_weight = -INFINITY;
};

// Render `scene` with algorithm `algo` ("pt", "lt", "lt-connect", "bdpt") in
// `batches` batches of `passes` passes (seeds seed, seed + 1, ...). A single
// contribution is what one call of the pixel estimator returns for its own pixel,
// or one value it splats to a pixel.
inline StabilityRun stability_render(const Scene& scene, const std::string& algo, int batches,
                                     std::int64_t passes, std::uint64_t seed, bool inspect_weights = true) {
    const Camera camera(scene.camera);
    StabilityRun run;
    run.algo = algo;
    run.width = camera.width();
    run.height = camera.height();
    run.passes = passes * batches;
    const int threads = resolve_threads(0);
    const std::size_t pixels = static_cast<std::size_t>(run.width) * run.height;
    std::vector<std::vector<Vec3>> largest(threads, std::vector<Vec3>(pixels));
    std::vector<std::vector<std::uint32_t>> counts(threads, std::vector<std::uint32_t>(pixels));
    struct WeightRange {
        std::uint64_t n = 0;
        double lo = INFINITY, hi = -INFINITY;
    };
    std::vector<WeightRange> weights(std::max(omp_get_max_threads(), threads) + 1);

    PixelEstimator inner;
    std::unique_ptr<BdptContext> bdpt;
    std::unique_ptr<BdptEngineContext> engine;
    if (algo == "bdpt") {
        BdptSettings settings;
        if (inspect_weights) settings.inspect = [&weights](const ConnectionRecord& r) {
            if (r.status != ConnectionStatus::Contributes) return;
            WeightRange& w = weights[omp_get_thread_num()];
            ++w.n;
            const double x = std::isnan(r.weight) ? -1.0 : r.weight;  // NaN counts as out of range
            w.lo = std::min(w.lo, x);
            w.hi = std::max(w.hi, x);
        };
        bdpt = std::make_unique<BdptContext>(scene, camera, settings);
        engine = std::make_unique<BdptEngineContext>(*bdpt);
        inner = [&engine](int px, int py, SampleContext& ctx) { return bdpt_pixel(*engine, px, py, ctx); };
    } else {
        inner = make_estimator(algo, scene, camera);
    }
    const int width = run.width;
    auto keep = [](Vec3& m, const Vec3& v) {
        for (int c = 0; c < 3; ++c)
            if (std::isfinite(v[c])) m[c] = std::max(m[c], v[c]);
    };
    const PixelEstimator tracked = [&](int px, int py, SampleContext& ctx) {
        const std::size_t before = ctx.splats.entries().size();
        const Vec3 v = inner(px, py, ctx);
        std::vector<Vec3>& m = largest[ctx.thread];
        std::vector<std::uint32_t>& n = counts[ctx.thread];
        auto record = [&](int x, int y, const Vec3& c) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            keep(m[i], c);
            n[i] += !is_black(c);
        };
        record(px, py, v);
        const auto& entries = ctx.splats.entries();
        for (std::size_t i = before; i < entries.size(); ++i) record(entries[i].px, entries[i].py, entries[i].value);
        return v;
    };
    run.mean = Image(run.width, run.height);
    for (int b = 0; b < batches; ++b) {
        RenderOptions options;
        options.passes = passes;
        options.seed = seed + static_cast<std::uint64_t>(b);
        const RenderResult r = render_passes(run.width, run.height, options, tracked);
        run.counters += r.counters;
        run.batches.images.push_back(r.film.mean());
        for (std::size_t i = 0; i < pixels; ++i) run.mean.pixels[i] += run.batches.images.back().pixels[i] / double(batches);
    }
    run.largest.assign(pixels, Vec3{});
    run.contributions.assign(pixels, 0);
    for (int k = 0; k < threads; ++k)
        for (std::size_t i = 0; i < pixels; ++i) {
            keep(run.largest[i], largest[k][i]);
            run.contributions[i] += counts[k][i];
        }
    for (const auto& w : weights) {
        run.connections += w.n;
        run.min_weight = std::min(run.min_weight, w.lo);
        run.max_weight = std::max(run.max_weight, w.hi);
    }
    return run;
}

// ---------------------------------------------------------------- sanity
// Every pixel finite and >= 0, and the renderer rejected (counted) nothing.
inline std::string sanity_problem(const StabilityRun& r) {
    char buf[200];
    if (r.counters.rejected() != 0) {
        std::snprintf(buf, sizeof buf, "%s: %llu non-finite and %llu negative samples", r.algo.c_str(),
                      (unsigned long long)r.counters.non_finite, (unsigned long long)r.counters.negative);
        return buf;
    }
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            const Vec3 v = r.mean.at(x, y);
            if (!is_finite(v) || v.x < 0 || v.y < 0 || v.z < 0) {
                std::snprintf(buf, sizeof buf, "%s: pixel (%d, %d) = (%g, %g, %g)", r.algo.c_str(), x, y, v.x, v.y,
                              v.z);
                return buf;
            }
        }
    return "";
}

// ---------------------------------------------------------------- fireflies
// The largest share of a pixel's value that one contribution carries, times
// min(n, passes), n its non-zero contributions: 1 if they were all equal (or every
// pass gave the pixel the same), a few for an honest
// estimator's spread (cosines, roulette and MIS weights), thousands or more for a
// firefly (a 1 / r^2 that blows up, a weight divided by a pdf ~ 0). Over the
// pixels with at least `min_count` non-zero contributions (fewer say little either
// way), worst channel.
struct FireflyReport {
    double worst = 0, share = 0;
    int x = -1, y = -1;
    std::uint32_t count = 0;
    int pixels = 0;  // pixels checked
};
inline FireflyReport largest_contribution(const StabilityRun& r, std::uint32_t min_count = 16,
                                          const std::vector<char>& mask = {}) {
    FireflyReport f;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * r.width + x;
            const std::uint32_t n = r.contributions[i];
            if (n < min_count || (!mask.empty() && !mask[i])) continue;
            ++f.pixels;
            const double spread = std::min<double>(n, double(r.passes));
            const Vec3 m = r.mean.at(x, y);
            for (int c = 0; c < 3; ++c) {
                if (!(m[c] > 0)) continue;
                const double share = r.largest[i][c] / (double(r.passes) * m[c]);
                if (share * spread > f.worst) {
                    f.worst = share * spread;
                    f.share = share;
                    f.x = x, f.y = y, f.count = n;
                }
            }
        }
    return f;
}

// Pixels where the run has at least `min_count` non-zero contributions: where its
// variance estimate means something (a reference that never reached a pixel says
// its variance there is 0).
inline std::vector<char> well_sampled(const StabilityRun& r, std::uint32_t min_count = 16) {
    std::vector<char> mask(r.contributions.size());
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = r.contributions[i] >= min_count;
    return mask;
}

// Batches with the pixels outside `mask` set to 0 (for compare_images).
inline Batches masked(Batches b, const std::vector<char>& mask) {
    for (Image& im : b.images)
        for (std::size_t i = 0; i < im.pixels.size(); ++i)
            if (!mask[i]) im.pixels[i] = Vec3{};
    return b;
}

// ---------------------------------------------------------------- quadrature
// The measurement of pixel (px, py) of a pinhole camera for a radiance known in
// closed form, L(origin, direction) along the ray the path tracer would trace:
// I = W / B^2 * pixel area * mean over the pixel of cos^4(theta) L (lecture Part 2;
// tests/support/camera_quadrature.h for L = 1), by the midpoint rule on n x n points.
using RadianceFn = std::function<Vec3(const Vec3& origin, const Vec3& dir)>;
inline Vec3 pinhole_pixel(const Camera& camera, int px, int py, int n, const RadianceFn& L) {
    const Vec3 x0 = camera.lens_center();
    Vec3 sum;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const Vec3 x_sensor = camera.sensor_point(px + (i + 0.5) / n, py + (j + 0.5) / n);
            const double c = dot(normalize(x0 - x_sensor), camera.axis());
            sum += L(x0, normalize(camera.focus_point(x_sensor) - x0)) * (c * c * c * c);
        }
    const double B = camera.sensor_to_lens();
    return sum * (camera.sensitivity() / (B * B) * camera.pixel_area() / (n * n));
}

// The analytic image with its quadrature error (|I_2n - I_n|, taken as a
// standard error) as its "variance".
// Pixels where the closed form does not hold (L returned NaN for some point,
// e.g. a light partly below a far floor point's horizon) are marked unknown.
struct AnalyticImage {
    Image mean, variance;
    std::vector<char> known;
};
inline AnalyticImage analytic_image(const Camera& camera, int n, const RadianceFn& L) {
    AnalyticImage a{Image(camera.width(), camera.height()), Image(camera.width(), camera.height()),
                    std::vector<char>(camera.pixel_count(), 1)};
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const Vec3 coarse = pinhole_pixel(camera, x, y, n, L);
            const Vec3 fine = pinhole_pixel(camera, x, y, 2 * n, L);
            const Vec3 e = fine - coarse;
            if (!is_finite(fine) || !is_finite(coarse)) {
                a.known[static_cast<std::size_t>(y) * camera.width() + x] = 0;
                continue;
            }
            a.mean.at(x, y) = fine;
            a.variance.at(x, y) = e * e;
        }
    return a;
}

// ---------------------------------------------------------------- z-test
// A run against an analytic image, in the way of compare_images
// (tests/support/image_compare.h): per block and channel, the run's batch mean and
// its variance against the analytic block mean, whose quadrature error counts as a
// second standard error. Pixels where `mask` is 0 are left out of the blocks.
inline Comparison compare_analytic(const StabilityRun& run, const AnalyticImage& a, int bw, int bh,
                                   const std::vector<char>& mask = {}) {
    Comparison out;
    double z2 = 0;
    const int n = run.batches.count();
    double whole_run[64] = {}, whole_a = 0;  // per batch, channel sums over the image
    for (int y0 = 0; y0 + bh <= run.height; y0 += bh)
        for (int x0 = 0; x0 + bw <= run.width; x0 += bw)
            for (int c = 0; c < 3; ++c) {
                std::vector<double> m(n, 0.0);
                double ma = 0, err = 0;
                int count = 0;
                for (int y = y0; y < y0 + bh; ++y)
                    for (int x = x0; x < x0 + bw; ++x) {
                        const std::size_t i = static_cast<std::size_t>(y) * run.width + x;
                        if ((!mask.empty() && !mask[i]) || (!a.known.empty() && !a.known[i])) continue;
                        ++count;
                        for (int k = 0; k < n; ++k) m[k] += run.batches.images[k].at(x, y)[c];
                        ma += a.mean.at(x, y)[c];
                        err += std::sqrt(a.variance.at(x, y)[c]);
                    }
                if (count == 0) continue;
                if (c == 0) ++out.blocks;
                double mean = 0, ss = 0;
                for (double& v : m) v /= count, mean += v / n;
                for (double v : m) ss += (v - mean) * (v - mean);
                ma /= count;
                err /= count;
                for (int k = 0; k < n && k < 64; ++k) whole_run[k] += m[k] * count;
                whole_a += ma * count;
                const double var = (n > 1 ? ss / (n - 1) / n : 0.0) + err * err;
                if (!(var > 0)) {
                    if (mean != ma) ++out.degenerate;
                    continue;
                }
                const double z = (mean - ma) / std::sqrt(var);
                ++out.tests;
                z2 += z * z;
                if (std::abs(z) > out.max_abs_z) {
                    out.max_abs_z = std::abs(z);
                    char buf[160];
                    std::snprintf(buf, sizeof buf, "block at (%d, %d) channel %d: %.6g vs %.6g, z = %.2f", x0, y0,
                                  c, mean, ma, z);
                    out.worst = buf;
                }
            }
    out.mean_z2 = out.tests ? z2 / out.tests : 0.0;
    double wm = 0, wss = 0;
    for (int k = 0; k < n; ++k) wm += whole_run[k] / n;
    for (int k = 0; k < n; ++k) wss += (whole_run[k] - wm) * (whole_run[k] - wm);
    const double wv = n > 1 ? wss / (n - 1) / n : 0.0;
    out.whole_a = wm;
    out.whole_b = whole_a;
    out.whole_z = wv > 0 ? (wm - whole_a) / std::sqrt(wv) : (std::abs(wm - whole_a) <= 1e-9 * whole_a ? 0.0 : INFINITY);
    return out;
}

}  // namespace edubpt::testing
