// Chapter "Russian roulette" (ロシアンルーレット, lecture 1.1): an infinite sum
// estimated term by term, stopped at random, without bias.
//
// The sum is the radiance inside a furnace: a closed unit sphere whose inner
// wall reflects diffusely with albedo rho everywhere, and emits radiance Le on
// a cap covering a fraction f of its area. A path starts on the wall at the
// bottom; every bounce adds one term of the series.
#pragma once
#include <cmath>

#include "core/rng.h"
#include "core/sampling.h"
#include "core/vec3.h"
#include "russian_roulette/roulette_step.h"

namespace edubpt {

struct Furnace {
    double albedo = 0.5;             // rho, the same on the whole wall
    double emitting_fraction = 1.0;  // f: the cap z > 1 - 2f emits (f = 1: the whole wall)
    double emission = 1.0;           // Le on the cap

    // ANCHOR: furnace_exact
    // Cosine-sampled directions from a point of a sphere's wall land uniformly
    // on the wall (chapter "probability"), so bounce k finds the light with
    // probability f whatever came before: term k has mean rho^k f Le and
    //   L = sum_k rho^k f Le = f Le / (1 - rho).
    double exact() const { return emitting_fraction * emission / (1 - albedo); }
    // Only the first `terms` terms, as a fixed maximum depth computes them.
    double truncated(int terms) const { return exact() * (1 - std::pow(albedo, terms)); }
    // Variance of one estimate with continuation probability q (finite for q > rho^2).
    double variance(double q) const {
        const double r = albedo, f = emitting_fraction, le2 = emission * emission;
        const double second_moment =
            le2 * (f * f * (1 + r) / ((1 - r) * (1 - r * r / q)) + f * (1 - f) / (1 - r * r / q));
        return second_moment - exact() * exact();
    }
    // Terms evaluated per estimate: 1 + q + q^2 + ... (each term traces one ray).
    static double expected_terms(double q) { return 1 / (1 - q); }
    // ANCHOR_END: furnace_exact
};

struct RouletteEstimate {
    double value = 0;  // the estimate of L
    int terms = 0;     // how many terms (rays) it evaluated
};

// ANCHOR: furnace_estimate
// One estimate of the radiance arriving at the bottom of the furnace, averaged
// over the cosine-weighted directions there. After each term, the walk goes on
// with probability q and what it finds later is divided by q (lecture 1.1).
// max_terms > 0 stops after that many terms instead: a fixed maximum depth,
// which is biased (with q = 1 it is the only way the walk ends).
inline RouletteEstimate furnace_estimate(const Furnace& furnace, double q, int max_terms, Rng& rng) {
    RouletteEstimate e;
    Vec3 x{0, 0, -1};       // on the wall; the inward normal is -x
    double throughput = 1;  // product of (f cos / p) / q over the bounces so far
    while (true) {
        const Vec3 n = -x;
        const auto [u1, u2] = rng.uniform2();
        const Vec3 d = Frame(n).to_world(sample_cosine_hemisphere(u1, u2));
        x = glm::normalize(x + d * (2 * glm::dot(d, n)));  // the chord of the unit sphere
        ++e.terms;
        if (x.z > 1 - 2 * furnace.emitting_fraction) e.value += throughput * furnace.emission;
        if (max_terms > 0 && e.terms == max_terms) break;
        if (!roulette_step(q, rng, throughput)) break;  // stop with probability 1 - q, else / q
        throughput *= furnace.albedo;                   // (rho/pi) cos / (cos/pi) = rho
    }
    return e;
}
// ANCHOR_END: furnace_estimate

// Mean, variance and cost of n estimates, with the standard errors a test needs.
struct RouletteStatistics {
    double mean = 0, standard_error = 0;
    double variance = 0, variance_error = 0;  // sample variance and its standard error
    double terms = 0, terms_error = 0;        // mean number of terms and its standard error
    double efficiency() const { return 1 / (variance * terms); }
};

inline RouletteStatistics run_furnace(const Furnace& furnace, double q, int max_terms, long n, Rng& rng) {
    // Shifted sums (by the exact value) keep the moments accurate.
    const double shift = furnace.exact();
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0, t1 = 0, t2 = 0;
    for (long i = 0; i < n; ++i) {
        const RouletteEstimate e = furnace_estimate(furnace, q, max_terms, rng);
        const double y = e.value - shift, y2 = y * y;
        s1 += y, s2 += y2, s3 += y2 * y, s4 += y2 * y2;
        t1 += e.terms, t2 += double(e.terms) * e.terms;
    }
    RouletteStatistics s;
    const double m = s1 / n;
    s.mean = shift + m;
    s.variance = (s2 / n - m * m) * n / (n - 1);
    s.standard_error = std::sqrt(s.variance / n);
    // Fourth central moment, from the raw moments about the shift.
    const double m4 = s4 / n - 4 * m * s3 / n + 6 * m * m * s2 / n - 3 * m * m * m * m;
    s.variance_error = std::sqrt(std::max(0.0, m4 - s.variance * s.variance) / n);
    s.terms = t1 / n;
    s.terms_error = std::sqrt(std::max(0.0, t2 / n - s.terms * s.terms) / n);
    return s;
}

}  // namespace edubpt
