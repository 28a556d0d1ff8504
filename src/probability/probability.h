// Chapter "probability" (レンダリングのための確率論, 確率密度の変換, ジオメトリファクタ):
// the demonstrations of the chapter. The conversion itself is to_area_pdf in
// pdf_conversion.h, the one function every later chapter calls.
#pragma once
#include <cmath>
#include <optional>

#include "core/rng.h"
#include "core/sampling.h"
#include "core/scene.h"
#include "probability/pdf_conversion.h"

namespace edubpt {

// ------------------------------------------------ one distribution, two measures
// ANCHOR: two_measures
// The integral of the demonstration: a sky radiance L(w) = 1 + w_z over the
// whole sphere of directions, weighted by |cos theta|:
//   I = integral over S^2 of L |cos theta| dsigma = integral of L dsigma_perp = 2 pi.
inline double sky_radiance(const Vec3& w) { return 1 + w.z; }

// A distribution of directions with its density in both measures.
struct DirectionDistribution {
    const char* name;
    Vec3 (*sample)(Rng&);
    double (*pdf_w)(const Vec3&);  // p_sigma
    // p_sigma_perp = p_sigma / |cos theta|: the same distribution, another measure.
    double pdf_proj(const Vec3& w) const { return pdf_w(w) / std::abs(w.z); }
};

inline const DirectionDistribution kUniformSphere{
    "uniform sphere",
    [](Rng& g) {
        const auto [u1, u2] = g.uniform2();
        return sample_uniform_sphere(u1, u2);
    },
    [](const Vec3&) { return uniform_sphere_pdf_w(); }};
// Cosine-weighted on the upper or the lower hemisphere, each with probability 1/2:
// p_sigma = |cos theta| / (2 pi), so p_sigma_perp = 1 / (2 pi) is constant.
inline const DirectionDistribution kTwoSidedCosine{
    "two-sided cosine",
    [](Rng& g) {
        const auto [u1, u2] = g.uniform2();
        Vec3 w = sample_cosine_hemisphere(u1, u2);
        if (g.uniform() < 0.5) w.z = -w.z;
        return w;
    },
    [](const Vec3& w) { return std::abs(w.z) / (2 * kPi); }};

// The four ways of pairing an integrand with a pdf. Only the first two keep
// integrand and pdf in the same measure.
struct MeasureEstimates {
    double solid_angle;  // L |cos| / p_sigma        -> I
    double projected;    // L / p_sigma_perp         -> I
    double mixed_a;      // L / p_sigma              -> integral of L dsigma (wrong)
    double mixed_b;      // L |cos| / p_sigma_perp   -> integral of L cos^2 dsigma (wrong)
};
inline MeasureEstimates estimate_measures(const DirectionDistribution& d, const Vec3& w) {
    const double L = sky_radiance(w), c = std::abs(w.z);
    return {L * c / d.pdf_w(w), L / d.pdf_proj(w), L / d.pdf_w(w), L * c / d.pdf_proj(w)};
}
// ANCHOR_END: two_measures
inline constexpr double kSkyIntegral = 2 * kPi;              // integral of (1 + z)|z| dsigma
inline constexpr double kSkyIntegralNoCosine = 4 * kPi;      // integral of (1 + z) dsigma
inline constexpr double kSkyIntegralCosSquared = 4 * kPi / 3;  // integral of (1 + z) z^2 dsigma

// ------------------------------------------------ solid angle to area
// ANCHOR: hit_density
// A point x with normal n_x shoots cosine-weighted directions (p_sigma =
// cos theta_x / pi) and traces them to a surface. The hit points y have the
// area density p_A(y) = p_sigma |cos theta_y| / |x - y|^2.
struct DirectionsToSurface {
    Vec3 x, normal_x;

    Vec3 sample_direction(Rng& rng) const {
        const auto [u1, u2] = rng.uniform2();
        return Frame(normal_x).to_world(sample_cosine_hemisphere(u1, u2));
    }
    double pdf_w(const Vec3& w) const { return cosine_hemisphere_pdf_w(dot(w, normal_x)); }
    // The density of the hit point y (with normal n_y) over area.
    double pdf_a(const Vec3& y, const Vec3& normal_y) const {
        return to_area_pdf(pdf_w(normalize(y - x)), x, y, normal_y);
    }
};
// ANCHOR_END: hit_density

// The plane z = 0, hit from above: the hit point, or nothing when the ray misses.
inline std::optional<Vec3> trace_to_plane(const Vec3& origin, const Vec3& dir) {
    if (!(dir.z < 0)) return std::nullopt;
    const Vec3 y = origin + dir * (-origin.z / dir.z);
    return Vec3{y.x, y.y, 0};
}
// A sphere: the nearest hit point, or nothing.
inline std::optional<Vec3> trace_to_sphere(const Sphere& s, const Vec3& origin, const Vec3& dir) {
    const double t = intersect_sphere(s, origin, dir);
    if (!std::isfinite(t)) return std::nullopt;
    return origin + dir * t;
}

// The two set-ups of the chapter (and of tests/test_probability.cpp).
inline DirectionsToSurface plane_setup() {
    return {.x = {0, 0, 1}, .normal_x = normalize(Vec3{0.4, 0, -1})};  // tilted, 1 above z = 0
}
inline Sphere sphere_target() {
    Sphere s;
    s.center = {0.5, 0, 3};
    s.radius = 1;
    return s;
}
inline DirectionsToSurface sphere_setup() { return {.x = {0, 0, 0}, .normal_x = normalize(Vec3{0.2, 0.1, 1})}; }

// ------------------------------------------------ the solid angle of a sphere
// ANCHOR: sphere_solid_angle
// The solid angle a sphere (centre c, radius R) subtends from x, two ways.
// Exact: the cone of half-angle alpha, sin(alpha) = R / d, covers 2 pi (1 - cos alpha).
inline double sphere_solid_angle(const Vec3& x, const Vec3& c, double R) {
    const double d = length(c - x);
    return 2 * kPi * (1 - std::sqrt(1 - (R * R) / (d * d)));
}
// As an area integral of dsigma = |cos theta_y| / |x - y|^2 dA(y) over the part
// of the sphere x sees: the cap whose height along (x - c)/d exceeds R/d, cut
// into nz x nphi cells of equal area R^2 dz dphi, one midpoint per cell.
inline double sphere_solid_angle_by_area(const Vec3& x, const Vec3& c, double R, int nz, int nphi) {
    const double d = length(c - x), z_min = R / d;
    const Frame frame((x - c) / d);
    const double dz = (1 - z_min) / nz, dphi = 2 * kPi / nphi, dA = R * R * dz * dphi;
    double sum = 0;
    for (int i = 0; i < nz; ++i) {
        const double z = z_min + (i + 0.5) * dz, s = std::sqrt(1 - z * z);
        for (int j = 0; j < nphi; ++j) {
            const double phi = (j + 0.5) * dphi;
            const Vec3 normal = frame.to_world({s * std::cos(phi), s * std::sin(phi), z});
            // to_area_pdf with p_sigma = 1 is exactly |cos theta_y| / |x - y|^2.
            sum += to_area_pdf(1.0, x, c + normal * R, normal) * dA;
        }
    }
    return sum;
}
// ANCHOR_END: sphere_solid_angle

}  // namespace edubpt
