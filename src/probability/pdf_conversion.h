// Chapter "probability" (確率密度の変換, ジオメトリファクタ): the one place where a
// solid-angle pdf becomes an area pdf, and the geometry factor G.
#pragma once
#include "core/scene.h"
#include "core/vec3.h"

namespace edubpt {

// ANCHOR: to_area_pdf
// p_A(y) = p_w(x -> y) |cos theta_y| / |x - y|^2     (lecture 1.3)
// The conversion itself, the one place every caller goes through. A caller
// that knows p_w and the cosine only times powers of |x - y| (to spare a square
// root) passes them so, with inv_dist2 the power that is left over.
template <class T, class C, class D>
T area_pdf_from_solid_angle(T pdf_w, C abs_cos_y, D inv_dist2) {
    return pdf_w * inv_dist2 * abs_cos_y;
}

// The same from the points: `pdf_w` is the solid-angle density at `from` of the
// direction towards `to`, `normal_to` the surface normal at `to` (either
// orientation).
inline double to_area_pdf(double pdf_w, const Vec3& from, const Vec3& to, const Vec3& normal_to) {
    const Vec3 d = to - from;
    const double dist2 = glm::dot(d, d);
    const double abs_cos_to = std::abs(glm::dot(normal_to, d)) / std::sqrt(dist2);
    return area_pdf_from_solid_angle(pdf_w, abs_cos_to, 1.0 / dist2);
}
// ANCHOR_END: to_area_pdf

// ANCHOR: geometry_factor
// G(x <-> y) = |cos theta_x| |cos theta_y| / |x - y|^2, without the visibility V
// (lecture 1.4). Symmetric in x and y.
inline double geometry_factor(const Vec3& x, const Vec3& normal_x, const Vec3& y,
                              const Vec3& normal_y) {
    const Vec3 d = y - x;
    const double dist2 = glm::dot(d, d);
    return std::abs(glm::dot(normal_x, d)) * std::abs(glm::dot(normal_y, d)) / (dist2 * dist2);
}
// ANCHOR_END: geometry_factor

// ANCHOR: geometry_term
// G with the visibility V(x <-> y) of lecture 1.4: zero when a surface of the
// scene lies between x (on sphere sx) and y (on sphere sy).
inline double geometry_term(const Scene& scene, const Vec3& x, const Vec3& normal_x, int sx,
                            const Vec3& y, const Vec3& normal_y, int sy) {
    return scene.visible(x, sx, y, sy) ? geometry_factor(x, normal_x, y, normal_y) : 0.0;
}
// ANCHOR_END: geometry_term

}  // namespace edubpt
