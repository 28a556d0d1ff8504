// Chapter "MIS" (マルチプルインポータンスサンプリング): a one-dimensional
// integrand where each of two sampling techniques fails somewhere, in the
// spirit of Veach's glossy plates lit by lights of several sizes.
//
// x is an angle-like coordinate. A glossy lobe (BSDF) of half-width h and
// sharpness n is centred on x = 0; a light covers [c - w/2, c + w/2] with
// radiance 1/w, so that every light has the same power. The integrand is
// lobe times radiance.
#pragma once
#include <array>
#include <cmath>

#include "core/rng.h"
#include "mis/mis.h"

namespace edubpt {

// ANCHOR: lobe_and_light
struct LobeAndLight {
    const char* name;
    double lobe_half_width;  // h: the lobe is zero for |x| >= h
    double sharpness;        // n: lobe(x) = (n + 1)/(2h) (1 - |x|/h)^n, which integrates to 1
    double light_center, light_width;

    double lobe_pdf(double x) const {
        const double t = std::abs(x) / lobe_half_width;
        return t < 1 ? (sharpness + 1) / (2 * lobe_half_width) * std::pow(1 - t, sharpness) : 0.0;
    }
    double light_pdf(double x) const {
        const double t = (x - light_center) / light_width;
        return t >= -0.5 && t < 0.5 ? 1 / light_width : 0.0;
    }
    // The integrand: the lobe (already normalised) times the radiance 1/w, i.e.
    // f = lobe_pdf * light_pdf, so each technique samples one of its factors exactly.
    double f(double x) const { return lobe_pdf(x) * light_pdf(x); }

    // Technique 0, light sampling: uniform over the light.
    double sample_light(double u) const { return light_center + (u - 0.5) * light_width; }
    // Technique 1, BSDF sampling: invert the lobe's distribution of |x|,
    // P(|x| < t h) = 1 - (1 - t)^(n+1), and choose the side with a second number.
    double sample_lobe(double u1, double u2) const {
        const double t = 1 - std::pow(1 - u1, 1 / (sharpness + 1));
        return (u2 < 0.5 ? -t : t) * lobe_half_width;
    }
    // A sample of technique 0 or 1.
    double sample(int technique, Rng& rng) const {
        if (technique == 0) return sample_light(rng.uniform());
        const auto [u1, u2] = rng.uniform2();
        return sample_lobe(u1, u2);
    }

    // The exact integral: the lobe's probability of landing on the light, over w.
    double lobe_cdf(double x) const {
        const double t = std::min(1.0, std::abs(x) / lobe_half_width);
        return 0.5 + std::copysign(0.5 * (1 - std::pow(1 - t, sharpness + 1)), x);
    }
    double exact() const {
        return (lobe_cdf(light_center + light_width / 2) - lobe_cdf(light_center - light_width / 2)) /
               light_width;
    }
};
// ANCHOR_END: lobe_and_light

// ANCHOR: mis_estimate
// One estimate from two samples. A single technique (`technique` 0 or 1) takes
// both samples itself; an MIS combination takes one from each (n_1 = n_2 = 1)
// and weights them with the heuristic: F = sum_i w_i(X_i) f(X_i) / p_i(X_i).
inline double single_estimate(const LobeAndLight& s, int technique, Rng& rng) {
    double sum = 0;
    for (int k = 0; k < 2; ++k) {
        const double x = s.sample(technique, rng);
        const double p = technique == 0 ? s.light_pdf(x) : s.lobe_pdf(x);
        if (p > 0) sum += s.f(x) / p;
    }
    return sum / 2;
}

inline double mis_estimate(const LobeAndLight& s, Heuristic h, Rng& rng) {
    double sum = 0;
    for (std::size_t i = 0; i < 2; ++i) {
        const double x = s.sample(static_cast<int>(i), rng);
        const std::array<double, 2> pdfs{s.light_pdf(x), s.lobe_pdf(x)};  // n_k p_k, n_k = 1
        const double fx = s.f(x);
        if (fx != 0) sum += heuristic_weight(h, pdfs, i) * fx / pdfs[i];
    }
    return sum;
}
// ANCHOR_END: mis_estimate

// ANCHOR: integrand_set
// The set of integrands of the chapter. In each, one technique fails: a light
// much larger than the lobe defeats light sampling, a light far smaller than the
// lobe defeats BSDF sampling. The lights begin at the lobe's peak or sit on its
// flank, so that the other technique is good but not exact either.
inline LobeAndLight make_lobe_and_light(const char* name, double h, double n, double a, double b) {
    return {name, h, n, (a + b) / 2, b - a};  // the light covers [a, b]
}
inline std::array<LobeAndLight, 6> lobe_and_light_set() {
    return {{make_lobe_and_light("sharp lobe, large light", 0.05, 20, 0.0, 0.6),
             make_lobe_and_light("sharp lobe, medium light", 0.05, 20, 0.0, 0.1),
             make_lobe_and_light("glossy lobe, large light", 0.3, 8, 0.0, 1.2),
             make_lobe_and_light("glossy lobe, small light", 0.3, 8, 0.2, 0.22),
             make_lobe_and_light("rough lobe, small light", 1.0, 3, 0.6, 0.65),
             make_lobe_and_light("rough lobe, light at edge", 1.0, 1, 0.95, 1.05)}};
}
// ANCHOR_END: integrand_set

}  // namespace edubpt
