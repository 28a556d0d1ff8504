// What four paths in flight (one per lane, engine/lanes.h) need at their hits: the
// path tracer's four paths (src/engine/four_paths.cpp) and the BDPT's four
// samples (src/engine/bdpt_engine.cpp). Each lane computes exactly what the one-path code
// computes, so that the images stay the same bit for bit.
#pragma once
#include <vector>

#include "engine/lane_sampling.h"
#include "engine/lanes.h"
#include "core/material.h"

namespace edubpt {

// Per sphere, what a path needs at its hit, in rows of four: a lane reads its
// sphere's row, and transpose() turns four lanes' rows into four Lanes.
struct SurfaceRow {
    double cx, cy, cz, radius;
    double inv_r, q, emits, specular;  // emits: +1 to the outside, -1 to the inside, 0 none
    double le_x, le_y, le_z, unused0;
    double rho_x, rho_y, rho_z, unused1;
};
inline std::vector<SurfaceRow> surface_rows(const Scene& scene) {
    std::vector<SurfaceRow> rows;
    for (const Sphere& s : scene.spheres)
        rows.push_back({s.center.x, s.center.y, s.center.z, s.radius,
                        1.0 / s.radius, continuation_probability(s),
                        !s.is_emitter() ? 0.0 : s.emits_inward ? -1.0 : 1.0, s.is_specular() ? 1.0 : 0.0,
                        s.emission.x, s.emission.y, s.emission.z, 0.0,
                        s.reflectance.x, s.reflectance.y, s.reflectance.z, 0.0});
    return rows;
}
// Columns `first` .. `first + 3` of the rows of the lanes' spheres.
inline void read_rows(const std::vector<SurfaceRow>& rows, const int sphere[4], int first, Lanes out[4]) {
    const double* at[4];
    for (int k = 0; k < 4; ++k) at[k] = &rows[sphere[k]].cx + first;
    transpose(at, out);
}

inline Vec3 lane(const LaneVec3& v, int k) { return {v.x[k], v.y[k], v.z[k]}; }
// Lane k of v set to x, in registers: storing one double into a vector in memory and
// then loading the whole vector would stall the processor (store forwarding).
inline LaneMask lane_mask(int k) { return LaneMask{0, 1, 2, 3} == k; }
inline void set_lane(Lanes& v, int k, double x) { v = select(lane_mask(k), splat(x), v); }
inline void set_lane(LaneVec3& v, int k, const Vec3& value) {
    set_lane(v.x, k, value.x), set_lane(v.y, k, value.y), set_lane(v.z, k, value.z);
}
inline LaneVec3 select3(LaneMask m, const LaneVec3& a, const LaneVec3& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
inline LaneVec3 negate(const LaneVec3& v) { return {-v.x, -v.y, -v.z}; }

// make_hit() in each lane, for the lanes' spheres' rows 0..3 (cx, cy, cz, radius)
// and their 1 / radius: the normal by one Newton step (normalize() where the
// point is far off the sphere), and the point put back on the sphere. Lanes in
// `ended` are not computed exactly (they have no hit).
struct LaneSurfacePoint {
    LaneVec3 position, normal;
};
inline LaneSurfacePoint lane_make_hit(const LaneVec3& origin, const LaneVec3& dir, Lanes t,
                                      const Lanes geometry[4], Lanes inv_r, LaneMask ended) {
    const LaneVec3 center{geometry[0], geometry[1], geometry[2]};
    const LaneVec3 v{(origin.x - center.x) + dir.x * t, (origin.y - center.y) + dir.y * t,
                     (origin.z - center.z) + dir.z * t};
    const Lanes e2 = (v.x * v.x + v.y * v.y + v.z * v.z) * (inv_r * inv_r) - 1.0;
    const Lanes newton = inv_r * (1.0 - 0.5 * e2);
    LaneVec3 n{v.x * newton, v.y * newton, v.z * newton};
    const LaneMask far_off = ~ended & ~((e2 < 1e-6) & (e2 > -1e-6));
    if (any(far_off))
        for (int k = 0; k < 4; ++k)
            if (far_off[k]) set_lane(n, k, normalize(lane(v, k)));
    const Lanes r = geometry[3];
    return {{center.x + n.x * r, center.y + n.y * r, center.z + n.z * r}, n};
}

// The states of four Rng streams (Rng::state()) in one LaneRng, and back. All four
// lanes draw by one sampler: a render has one.
inline Rng lane_rng_stream(const LaneRng& rng, int k) {
    return Rng::with_state({rng.state[k], rng.key[k], rng.mirrored_pass[k], rng.sampler});
}
inline void set_lane_stream(LaneRng& rng, int k, const Rng& stream) {
    const Rng::State s = stream.state();
    rng.state[k] = s.counter, rng.key[k] = s.key, rng.mirrored_pass[k] = s.mirrored_pass;
    rng.sampler = s.sampler;
}
// What draw_from(rng) draws, with only the lanes in `draw` moving on; the others'
// streams stay where they are.
template <class Draw>
auto drawn_where(LaneRng& rng, LaneMask draw, Draw&& draw_from) {
    const LaneBits before = rng.state;
    const auto u = draw_from(rng);
    rng.state = (LaneBits)select(draw, (Lanes)rng.state, (Lanes)before);
    return u;
}
// LaneRng::uniform() and uniform2() for the lanes in `draw`.
inline Lanes uniform_where(LaneRng& rng, LaneMask draw) {
    return drawn_where(rng, draw, [](LaneRng& r) { return r.uniform(); });
}
inline LaneRng::Pair uniform2_where(LaneRng& rng, LaneMask draw) {
    return drawn_where(rng, draw, [](LaneRng& r) { return r.uniform2(); });
}
// uniform_where() for a number that few lanes read, sample_bsdf()'s u3 (only glass
// reads it: reflection or refraction). A sobol number costs a point of the sequence:
// the lanes in `draw` move on as uniform_where() moves them, without computing the
// numbers, and u3[k] computes lane k's from where its stream stood, the number
// uniform_where() would have given it. An independent number costs less to draw in
// every lane at once than in one lane later: those are drawn at once.
struct LazyUniform {
    Lanes drawn;     // the independent sampler's
    LaneRng before;  // the sobol sampler's lanes before they moved on
    double operator[](int k) const {
        return before.sampler == Sampler::Sobol ? lane_rng_stream(before, k).uniform() : drawn[k];
    }
};
inline LazyUniform lazy_uniform(LaneRng& rng) {
    if (rng.sampler != Sampler::Sobol) return {rng.uniform(), rng};
    const LazyUniform lazy{Lanes{}, rng};
    rng.skip();
    return lazy;
}
inline LazyUniform lazy_uniform_where(LaneRng& rng, LaneMask draw) {
    return drawn_where(rng, draw, [](LaneRng& r) { return lazy_uniform(r); });
}

}  // namespace edubpt
