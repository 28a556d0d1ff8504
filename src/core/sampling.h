// Sampling routines shared by all chapters. Each returns a sample and has a
// matching pdf function that names its measure (solid angle, area).
// Every pair is checked by the chi-square harness in tests/test_sampling.cpp.
#pragma once
#include <numbers>

#include "engine/lanes.h"
#include "core/vec3.h"

namespace edubpt {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInvPi = 1.0 / kPi;

// (cos(2 pi u), sin(2 pi u)) for u in [0, 1), to about 1 ulp. Faster than std::sincos
// (whose range reduction branches unpredictably: ~6 mispredicted branches per camera
// path in callgrind's branch simulation, ~10 % of the path tracer's time):
// a quarter turn k = round(4u) is split off exactly, the rest, |a| <= pi/4, goes
// through the minimax polynomials of fdlibm's __kernel_sin / __kernel_cos.
// A template, so that the path tracer's four lanes (engine/lanes.h) compute the same bits.
template <class T> struct CosSinOf { T cos, sin; };
using CosSin = CosSinOf<double>;
template <class T>
CosSinOf<T> cos_sin_2pi(T u) {
    const T x = 4.0 * u;                    // quarter turns; exact
    const T k = lane_round(x);              // the nearest quarter turn, 0 .. 4
    const T a = (x - k) * (kPi / 2);        // x - k is exact, in [-1/2, 1/2]
    const T z = a * a;
    const T sin_a =
        a + a * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 +
            z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 +
            z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const T cos_a =
        1.0 - 0.5 * z + z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
            z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 +
            z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    // Turn (cos a, sin a) by k quarter turns (k = 4 is k = 0), without branches.
    const auto odd = (k == 1.0) | (k == 3.0), back = (k == 2.0) | (k == 3.0);
    const T c = select(odd, -sin_a, cos_a);
    const T s = select(odd, cos_a, sin_a);
    return {select(back, -c, c), select(back, -s, s)};
}

// Cosine-weighted direction on the hemisphere around +z (local frame).
// pdf w.r.t. solid angle: cos(theta) / pi  (lecture 1.2, importance sampling).
template <class T>
Vec3Of<T> sample_cosine_hemisphere(T u1, T u2) {
    const T r = lane_sqrt(u1);
    const CosSinOf<T> phi = cos_sin_2pi(u2);  // phi = 2 pi u2
    return {r * phi.cos, r * phi.sin, lane_sqrt(lane_max(0.0, 1.0 - u1))};
}
inline double cosine_hemisphere_pdf_w(double cos_theta) {
    return cos_theta > 0 ? cos_theta / kPi : 0.0;
}

// Uniform direction on the unit sphere. pdf w.r.t. solid angle: 1 / (4 pi).
inline Vec3 sample_uniform_sphere(double u1, double u2) {
    const double z = 1.0 - 2.0 * u1;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const CosSin phi = cos_sin_2pi(u2);  // phi = 2 pi u2
    return {r * phi.cos, r * phi.sin, z};
}
inline constexpr double uniform_sphere_pdf_w() { return 1.0 / (4.0 * kPi); }

// Uniform point on the unit disk (polar mapping, radius sqrt(u1)).
// pdf w.r.t. area: 1 / pi; on a disk of radius R: 1 / (pi R^2).
template <class T>
Vec3Of<T> sample_uniform_disk(T u1, T u2) {
    const T r = lane_sqrt(u1);
    const CosSinOf<T> phi = cos_sin_2pi(u2);  // phi = 2 pi u2
    return {r * phi.cos, r * phi.sin, T{}};
}
inline constexpr double uniform_disk_pdf_a(double radius) { return 1.0 / (kPi * radius * radius); }

}  // namespace edubpt
