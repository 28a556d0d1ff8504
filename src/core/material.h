// Materials of the lecture (Part 3): Lambertian diffuse, ideal mirror, ideal
// glass with Schlick's Fresnel approximation and total internal reflection.
//
// Direction convention, used everywhere in edubpt: all directions at a vertex
// point AWAY from it. `wo` points back along the subpath being built (to the
// previous vertex), `wi` to the next vertex, the one being sampled.
#pragma once
#include "core/sampling.h"
#include "core/scene.h"

namespace edubpt {

// Which end a subpath starts from. It matters only at a refraction (lecture
// Part 5): an eye subpath gathers radiance, which is scaled by the squared ratio
// of the indices; a light subpath carries the adjoint, which is not.
enum class SubpathKind { Eye, Light };

struct BsdfSample {
    Vec3 wi;
    Vec3 weight;      // f |cos| / pdf (the throughput factor), incl. Fresnel and eta^2
    double pdf_w = 0; // solid-angle pdf; for a specular choice, its discrete probability
    bool specular = false;
    bool refracted = false;
};

// Russian roulette continuation probability at a surface (lecture 1.1): the
// largest component of its reflectance, a property of the surface alone. Kept
// below 1, so that a path trapped between lossless surfaces (total internal
// reflection in a clear ball, reflectance 1) still ends: chapter "hard cases".
// ANCHOR: continuation_probability
inline constexpr double kMaxContinuation = 1.0 - 1.0 / 1024;
inline double continuation_probability(const Sphere& s) {
    return std::clamp(max_component(s.reflectance), 0.0, kMaxContinuation);
}
// ANCHOR_END: continuation_probability

// ANCHOR: reflect
inline Vec3 reflect(const Vec3& wo, const Vec3& n) { return n * (2.0 * glm::dot(wo, n)) - wo; }
// ANCHOR_END: reflect

// ANCHOR: schlick_fresnel
// Schlick's approximation of the Fresnel reflectance between media of indices
// eta_a and eta_b, with cos_outer the cosine on the less dense side.
inline double schlick_fresnel(double eta_a, double eta_b, double cos_outer) {
    const double r0 = (eta_a - eta_b) * (eta_a - eta_b) / ((eta_a + eta_b) * (eta_a + eta_b));
    const double m = 1.0 - cos_outer;
    return r0 + (1.0 - r0) * m * m * m * m * m;
}
// ANCHOR_END: schlick_fresnel

// Lambertian BRDF f = rho / pi for wo, wi on the same side of the surface
// (spheres are two-sided: the lecture's walls are seen from inside).
inline Vec3 diffuse_f(const Sphere& s, const Vec3& n, const Vec3& wo, const Vec3& wi) {
    return glm::dot(wo, n) * glm::dot(wi, n) > 0 ? s.reflectance / kPi : Vec3{};
}

// Solid-angle pdf of sampling wi at a diffuse surface when arriving from wo.
inline double diffuse_pdf_w(const Vec3& n, const Vec3& wo, const Vec3& wi) {
    const double cos_o = glm::dot(wo, n), cos_i = glm::dot(wi, n);
    return cos_o * cos_i > 0 ? std::abs(cos_i) / kPi : 0.0;
}

// ANCHOR: glass_interface
// Glass: the refraction geometry for wo seen at a surface with outward normal n.
struct GlassInterface {
    double eta_o, eta_t;  // index on wo's side, and on the other side
    Vec3 n_o;             // normal on wo's side
    double cos_o;         // cos of wo to n_o (> 0)
    double cos_t;         // cos of the refracted direction (0 for TIR)
    bool total_internal_reflection;
    double fresnel;       // reflectance (1 under TIR)
};

inline GlassInterface glass_interface(const Sphere& s, const Vec3& n, const Vec3& wo) {
    GlassInterface g;
    const bool outside = glm::dot(wo, n) > 0;
    g.eta_o = outside ? 1.0 : s.ior;
    g.eta_t = outside ? s.ior : 1.0;
    g.n_o = outside ? n : -n;
    g.cos_o = std::abs(glm::dot(wo, n));
    const double ratio = g.eta_o / g.eta_t;
    const double sin2_t = ratio * ratio * std::max(0.0, 1.0 - g.cos_o * g.cos_o);
    g.total_internal_reflection = sin2_t >= 1.0;
    g.cos_t = g.total_internal_reflection ? 0.0 : std::sqrt(1.0 - sin2_t);
    // Schlick uses the angle on the less dense side, the same from either side.
    const double cos_outer = outside ? g.cos_o : g.cos_t;
    g.fresnel = g.total_internal_reflection ? 1.0 : schlick_fresnel(g.eta_o, g.eta_t, cos_outer);
    return g;
}
// ANCHOR_END: glass_interface

// ANCHOR: refract
inline Vec3 refract(const Vec3& wo, const GlassInterface& g) {
    const double ratio = g.eta_o / g.eta_t;
    return -wo * ratio + g.n_o * (ratio * g.cos_o - g.cos_t);
}
// ANCHOR_END: refract

// Probability that glass chooses wi (reflection or refraction) when arriving
// from wo: the Fresnel term or its complement, decided from the geometry. It is
// the same in both directions, so the BDPT can use it as a reverse pdf.
inline double glass_choice_probability(const Sphere& s, const Vec3& n, const Vec3& wo,
                                       const Vec3& wi) {
    const GlassInterface g = glass_interface(s, n, wo);
    const bool reflection = glm::dot(wo, n) * glm::dot(wi, n) > 0;
    return reflection ? g.fresnel : 1.0 - g.fresnel;
}

// Frame(n).to_world(l) (vec3.h, Duff et al. 2017) multiplied out: with s = sign(n.z),
// a = -1/(s + n.z) and m = s n.x l.x + n.y l.y, it is
// (l.x + n.x w, s l.y + n.y w, n.z l.z - m) with w = a m + l.z. Same directions, but
// the division overlaps with m: fewer steps after the hit's normal is known.
inline Vec3 to_world_around(const Vec3& n, const Vec3& l) {
    const double s = std::copysign(1.0, n.z);
    const double a = -1.0 / (s + n.z);
    const double m = s * n.x * l.x + n.y * l.y;
    const double w = a * m + l.z;
    return {l.x + n.x * w, s * l.y + n.y * w, n.z * l.z - m};
}

// ANCHOR: sample_bsdf_diffuse
// Sample the next direction at a surface. u1, u2, u3 uniform in [0, 1).
inline BsdfSample sample_bsdf(const Sphere& s, const Vec3& n, const Vec3& wo, double u1,
                              double u2, double u3, SubpathKind kind) {
    BsdfSample bs;
    switch (s.material) {
    case Material::Diffuse: {
        const Vec3 n_o = glm::dot(wo, n) > 0 ? n : -n;
        const Vec3 local = sample_cosine_hemisphere(u1, u2);
        bs.wi = to_world_around(n_o, local);  // = Frame(n_o).to_world(local)
        bs.pdf_w = cosine_hemisphere_pdf_w(local.z);
        bs.weight = s.reflectance;  // (rho/pi) cos / (cos/pi)
        break;
    }
// ANCHOR_END: sample_bsdf_diffuse
// ANCHOR: sample_bsdf_mirror
    case Material::Mirror:
        bs.wi = reflect(wo, n);
        bs.pdf_w = 1.0;  // the delta of f and of the pdf cancel (lecture Part 5)
        bs.weight = s.reflectance;
        bs.specular = true;
        break;
// ANCHOR_END: sample_bsdf_mirror
// ANCHOR: sample_bsdf_glass
    case Material::Glass: {
        const GlassInterface g = glass_interface(s, n, wo);
        bs.specular = true;
        if (u3 < g.fresnel) {  // choose reflection with probability F
            bs.wi = reflect(wo, n);
            bs.pdf_w = g.fresnel;
            bs.weight = s.reflectance;  // F / F
        } else {
            bs.wi = refract(wo, g);
            bs.pdf_w = 1.0 - g.fresnel;
            bs.refracted = true;
            // (1 - F) / (1 - F); radiance arriving on wo's side is (eta_o/eta_t)^2
            // times the radiance on the far side. Importance is not scaled.
            const double scale =
                kind == SubpathKind::Eye ? (g.eta_o * g.eta_o) / (g.eta_t * g.eta_t) : 1.0;
            bs.weight = s.reflectance * scale;
        }
        break;
    }
    }
    return bs;
}
// ANCHOR_END: sample_bsdf_glass

}  // namespace edubpt
