// Three-component vector in double precision: positions, directions and RGB.
// Double precision keeps the lecture's radius-1e5 walls exact enough (chapter
// "hard cases"); every quantity in the renderer is a double.
//
// The lesson layer's vectors are GLM's: Vec3 is glm::dvec3, with glm::dot,
// glm::cross, glm::normalize and glm::length (found unqualified through ADL).
// Below only the helpers GLM lacks. GLM's configuration comes from the top
// CMakeLists.txt (add_compile_definitions), the same for every translation unit.
#pragma once
#include <algorithm>
#include <cmath>

#ifndef GLM_FORCE_CTOR_INIT
#error "GLM_FORCE_CTOR_INIT must be defined for every target (top CMakeLists.txt): Vec3 v; is (0, 0, 0)"
#endif
#ifndef GLM_FORCE_XYZW_ONLY
#error "GLM_FORCE_XYZW_ONLY must be defined for every target (top CMakeLists.txt): one layout of Vec3"
#endif
#ifdef GLM_FORCE_INTRINSICS
#error "GLM_FORCE_INTRINSICS is not used: lanes.h mirrors GLM's plain C++ code"
#endif
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

namespace edubpt {

// Component-wise arithmetic, as GLM defines it; v * w is the colour product.
// Note v / s divides each component; where four-lane code (lanes.h) multiplies
// by an inverse, the scalar side writes v * (1.0 / s) to compute the same bits.
// glm::dot(a, b) is (a.x * b.x + a.y * b.y) + a.z * b.z, glm::normalize(v) is
// v * (1.0 / sqrt(dot(v, v))): the order of LaneVec3's dot and normalize.
using Vec3 = glm::dvec3;

inline double length_squared(const Vec3& v) { return glm::dot(v, v); }
constexpr double max_component(const Vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
constexpr bool is_black(const Vec3& v) { return v.x == 0 && v.y == 0 && v.z == 0; }
inline bool is_finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
constexpr double luminance(const Vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// An orthonormal basis (t, b, n) around a unit vector n, without branches that
// break near the poles (Duff et al. 2017, "Building an orthonormal basis, revisited").
struct Frame {
    Vec3 t, b, n;
    explicit Frame(const Vec3& n_) : n(n_) {
        const double sign = std::copysign(1.0, n.z);
        const double a = -1.0 / (sign + n.z);
        const double c = n.x * n.y * a;
        t = {1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x};
        b = {c, sign + n.y * n.y * a, -n.y};
    }
    Vec3 to_world(const Vec3& local) const { return t * local.x + b * local.y + n * local.z; }
    Vec3 to_local(const Vec3& w) const { return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)}; }
};

}  // namespace edubpt
