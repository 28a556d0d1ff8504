// Chapter "light tracing" (ライトトレーシング, lecture Parts 4 and 5): paths built from
// the light. A light subpath starts at y0, uniform on an emitting sphere, leaves
// it in a cosine-distributed direction, and scatters like an eye path, carrying
// importance's adjoint (the light's power) instead of radiance. It scores
//  - t = 0: when a segment crosses the lens (the lecture's light tracer), on the
//    pixel its sensor point falls in;
//  - t = 1: at every light vertex, by a shadow ray to a point on the lens.
// Either way the contribution lands on some pixel, not a chosen one: it is
// splatted, and divided by the number of light subpaths in a pass.
#pragma once
#include <vector>

#include "camera/camera.h"
#include "core/material.h"
#include "core/render_loop.h"
#include "russian_roulette/roulette_step.h"

namespace edubpt {

// ANCHOR: light_sampler
// Choosing an emitter: by its power, Phi = pi * area * luminance(Le), so that
// bright and large lights start more subpaths. p_A(y0) is the choice probability
// times 1 / (4 pi R^2), the uniform density on the chosen sphere.
class LightSampler {
public:
    explicit LightSampler(const Scene& scene);
    bool empty() const { return emitters_.empty(); }
    // Pick an emitter for u in [0, 1); returns its sphere index.
    int choose(double u) const;
    // Probability that choose() returns sphere `sphere` (0 for a non-emitter).
    double probability(int sphere) const;
    // Area pdf of y0 on sphere `sphere`, the emitter choice included.
    double position_pdf_a(int sphere) const;

private:
    const Scene& scene_;
    std::vector<int> emitters_;
    std::vector<double> cdf_;          // over emitters_
    std::vector<double> probability_;  // per sphere
};
// ANCHOR_END: light_sampler

// The first vertex of a light subpath.
struct LightPoint {
    int sphere = -1;
    Vec3 p, n;       // position, outward normal
    Vec3 n_emit;     // normal on the side that emits (Sphere::emits_inward)
    double pdf_a = 0;
};
LightPoint sample_light_point(const Scene& scene, const LightSampler& lights, Rng& rng);

// The start of every light subpath (light tracing and the BDPT alike): y0 on a
// light, and the first direction, cosine-distributed about its emitting normal.
struct LightSubpathStart {
    LightPoint y0;
    Vec3 dir;          // the first segment's direction
    double pdf_w = 0;  // its solid-angle pdf, cos / pi
    // The throughput on the first segment: Le cos / (p_A(y0) p_w) = Le pi / p_A(y0).
    Vec3 throughput;
};
LightSubpathStart start_light_subpath(const Scene& scene, const LightSampler& lights, Rng& rng);

// The normal on the emitting side of sphere s at outward normal n.
inline Vec3 emitting_normal(const Sphere& s, const Vec3& n) { return s.emits_inward ? -n : n; }
// Le(y0 -> w): the sphere's emission on its emitting side, 0 on the other.
inline Vec3 emitted_radiance(const Sphere& s, const Vec3& n, const Vec3& w) {
    return glm::dot(w, emitting_normal(s, n)) > 0 ? s.emission : Vec3{};
}

// One step of a light subpath after it hit a surface: Russian roulette, then a
// new direction; updates dir and beta, false when the subpath ends.
bool scatter_light_subpath(const Scene& scene, const Hit& hit, Vec3& dir, Vec3& beta, Rng& rng);

// The lecture's light tracer, t = 0: returns 0 for its own pixel and splats
// every lens crossing. `pixel` is only the index of the light subpath.
Vec3 light_trace_lens_hits(const Scene& scene, const Camera& camera, const LightSampler& lights,
                           SampleContext& ctx);
// t = 1: connects every light vertex to a point on the lens (also with a pinhole).
Vec3 light_trace_connect(const Scene& scene, const Camera& camera, const LightSampler& lights,
                         SampleContext& ctx);

}  // namespace edubpt

