// Sampling routines shared by all chapters. Each returns a sample and has a
// matching pdf function that names its measure (solid angle, area).
// Every pair is checked by the chi-square harness in tests/test_sampling.cpp.
#pragma once
#include <numbers>

#include "core/vec3.h"

namespace edubpt {

inline constexpr double kPi = std::numbers::pi;

// Cosine-weighted direction on the hemisphere around +z (local frame).
// pdf w.r.t. solid angle: cos(theta) / pi  (lecture 1.2, importance sampling).
inline Vec3 sample_cosine_hemisphere(double u1, double u2) {
    const double r = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1))};
}
inline double cosine_hemisphere_pdf_w(double cos_theta) {
    return cos_theta > 0 ? cos_theta / kPi : 0.0;
}

// Uniform direction on the unit sphere. pdf w.r.t. solid angle: 1 / (4 pi).
inline Vec3 sample_uniform_sphere(double u1, double u2) {
    const double z = 1.0 - 2.0 * u1;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr double uniform_sphere_pdf_w() { return 1.0 / (4.0 * kPi); }

// Uniform point on the unit disk (polar mapping, radius sqrt(u1)).
// pdf w.r.t. area: 1 / pi; on a disk of radius R: 1 / (pi R^2).
inline Vec3 sample_uniform_disk(double u1, double u2) {
    const double r = std::sqrt(u1);
    const double phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), 0.0};
}
inline constexpr double uniform_disk_pdf_a(double radius) { return 1.0 / (kPi * radius * radius); }

}  // namespace edubpt
