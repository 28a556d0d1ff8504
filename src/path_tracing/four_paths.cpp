// Chapter "path tracing", section "Four paths in flight": the path tracer of
// path_tracer.cpp for four pixels at once, one per lane of an AVX register
// (core/lanes.h). Each lane does what trace_radiance() and continue_path() do,
// operation for operation, so the image is bit for bit the same: the test
// "four paths in flight ..." in tests/test_path_tracing.cpp checks it.
#include <vector>

#include "core/material.h"
#include "path_tracing/path_tracer.h"

namespace edubpt {
namespace {

// Per sphere, what a path needs at its hit, in rows of four: a lane reads its
// sphere's row, and transpose() turns four lanes' rows into four Lanes.
struct SurfaceRow {
    double cx, cy, cz, radius;
    double inv_r, q, emits, specular;  // emits: +1 to the outside, -1 to the inside, 0 none
    double le_x, le_y, le_z, unused0;
    double rho_x, rho_y, rho_z, unused1;
};
std::vector<SurfaceRow> surface_rows(const Scene& scene) {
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
void read_rows(const std::vector<SurfaceRow>& rows, const int sphere[4], int first, Lanes out[4]) {
    const double* at[4];
    for (int k = 0; k < 4; ++k) at[k] = &rows[sphere[k]].cx + first;
    transpose(at, out);
}

Vec3 lane(const LaneVec3& v, int k) { return {v.x[k], v.y[k], v.z[k]}; }
// Lane k of v set to x, in registers: storing one double into a vector in memory and
// then loading the whole vector would stall the processor (store forwarding).
LaneMask lane_mask(int k) { return LaneMask{0, 1, 2, 3} == k; }
void set_lane(Lanes& v, int k, double x) { v = select(lane_mask(k), splat(x), v); }
void set_lane(LaneVec3& v, int k, const Vec3& value) {
    set_lane(v.x, k, value.x), set_lane(v.y, k, value.y), set_lane(v.z, k, value.z);
}
LaneVec3 select3(LaneMask m, const LaneVec3& a, const LaneVec3& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace

// ANCHOR: path_trace_row
void path_trace_row(const Scene& scene, const Camera& camera, RowContext& row, Vec3* out) {
    const RenderSettings& settings = scene.render;
    const std::vector<SurfaceRow> rows = surface_rows(scene);
    // Lane k traces pixel pixel_of[k]'s path (-1: idle) with that pixel's stream.
    LaneVec3 origin{}, dir{}, throughput{}, radiance{};
    Lanes from{}, segments{};
    LaneRng rng{};
    LaneMask active{};
    int pixel_of[4];
    int next_pixel = 0, in_flight = 0;
    // Camera rays are made four pixels at a time (sample_camera_ray in lanes), then
    // handed out one by one to the lanes whose paths have ended.
    CameraRayOf<Lanes> cameras;
    LaneRng camera_rng;
    int cameras_first = 0;  // pixel of cameras' lane 0
    auto start = [&](int k) {  // the next pixel's camera path in lane k
        if (next_pixel == row.width) {
            pixel_of[k] = -1;
            active &= ~lane_mask(k);
            return;
        }
        if (next_pixel % 4 == 0) {
            cameras_first = next_pixel;
            for (int j = 0; j < 4; ++j) camera_rng.state[j] = row.pixel_rng(next_pixel + j).state();
            const Lanes px = splat(next_pixel) + Lanes{0, 1, 2, 3};
            cameras = sample_camera_ray(camera, px, splat(row.py), camera_rng);
        }
        const int j = next_pixel - cameras_first;  // this pixel's lane in `cameras`
        pixel_of[k] = next_pixel++;
        if (!camera.is_pinhole()) ++row.counters.lens_samples;
        set_lane(origin, k, lane(cameras.origin, j));
        set_lane(dir, k, lane(cameras.dir, j));
        set_lane(throughput, k, Vec3(cameras.weight[j]));
        set_lane(radiance, k, Vec3());
        set_lane(from, k, -1.0), set_lane(segments, k, 0.0);
        rng.state = (LaneBits)select(lane_mask(k), (Lanes)(LaneBits{} + camera_rng.state[j]), (Lanes)rng.state);
        active |= lane_mask(k);
        ++in_flight;
    };
    for (int k = 0; k < 4; ++k) start(k);

    while (in_flight > 0) {
        row.counters.rays += in_flight;
        Lanes t, sphere;
        scene.nearest_hits(origin, dir, from, t, sphere);
        LaneMask ended = sphere < 0;  // the background is black
        sphere = select(ended, splat(0.0), sphere);  // a row to read, unused
        int sphere_of[4];
        for (int k = 0; k < 4; ++k) sphere_of[k] = static_cast<int>(sphere[k]);
        Lanes geometry[4], surface[4];
        read_rows(rows, sphere_of, 0, geometry);  // cx, cy, cz, radius
        read_rows(rows, sphere_of, 4, surface);   // inv_r, q, emits, specular

        // make_hit(), lane by lane: the normal by one Newton step, the point on the sphere.
        const LaneVec3 center{geometry[0], geometry[1], geometry[2]};
        const LaneVec3 v{(origin.x - center.x) + dir.x * t, (origin.y - center.y) + dir.y * t,
                         (origin.z - center.z) + dir.z * t};
        const Lanes inv_r = surface[0];
        const Lanes e2 = (v.x * v.x + v.y * v.y + v.z * v.z) * (inv_r * inv_r) - 1.0;
        const Lanes newton = inv_r * (1.0 - 0.5 * e2);
        LaneVec3 n{v.x * newton, v.y * newton, v.z * newton};
        const LaneMask far_off = ~ended & ~((e2 < 1e-6) & (e2 > -1e-6));
        if (any(far_off))
            for (int k = 0; k < 4; ++k)
                if (far_off[k]) set_lane(n, k, normalize(lane(v, k)));
        const Lanes r = geometry[3];
        const LaneVec3 position{center.x + n.x * r, center.y + n.y * r, center.z + n.z * r};

        // continue_path(), lane by lane.
        segments += 1.0;
        const LaneMask from_outside = (dir.x * n.x + dir.y * n.y + dir.z * n.z) < 0;
        const Lanes emits = surface[2];
        const LaneMask emitting = ((emits > 0) & from_outside) | ((emits < 0) & ~from_outside);
        if (any(emitting & ~ended)) {
            Lanes emission[4];
            read_rows(rows, sphere_of, 8, emission);
            const LaneVec3 le{emission[0], emission[1], emission[2]};
            const LaneVec3 lit{radiance.x + throughput.x * le.x, radiance.y + throughput.y * le.y,
                               radiance.z + throughput.z * le.z};
            radiance = select3(emitting & ~ended, lit, radiance);
        }
        if (settings.max_path_length > 0) ended |= segments >= settings.max_path_length;
        if (settings.russian_roulette) {
            const Lanes q = surface[1];
            ended |= rng.uniform() >= q;
            const Lanes inv_q = 1.0 / q;
            throughput = {throughput.x * inv_q, throughput.y * inv_q, throughput.z * inv_q};
        }
        const Lanes u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
        // sample_bsdf(): diffuse in every lane, then mirror and glass one lane at a time.
        const LaneVec3 wo{-dir.x, -dir.y, -dir.z};
        const LaneMask n_faces_wo = (wo.x * n.x + wo.y * n.y + wo.z * n.z) > 0;
        const LaneVec3 n_o = select3(n_faces_wo, n, LaneVec3{-n.x, -n.y, -n.z});
        LaneVec3 wi = to_world_around(n_o, sample_cosine_hemisphere(u1, u2));
        Lanes reflectance[4];
        read_rows(rows, sphere_of, 12, reflectance);
        LaneVec3 weight{reflectance[0], reflectance[1], reflectance[2]};
        const LaneMask specular = (surface[3] > 0) & ~ended;
        if (any(specular))
            for (int k = 0; k < 4; ++k) {
                if (!specular[k]) continue;
                const Sphere& s = scene.spheres[sphere_of[k]];
                const BsdfSample bs = sample_bsdf(s, lane(n, k), lane(wo, k), u1[k], u2[k], u3[k], SubpathKind::Eye);
                set_lane(wi, k, bs.wi);
                set_lane(weight, k, bs.weight);
            }
        throughput = {throughput.x * weight.x, throughput.y * weight.y, throughput.z * weight.z};
        ended |= (throughput.x == 0) & (throughput.y == 0) & (throughput.z == 0);
        origin = position;
        dir = wi;
        from = sphere;

        // Paths that ended give their pixel its value; their lanes take the next pixels.
        ended &= active;
        if (any(ended))
            for (int k = 0; k < 4; ++k) {
                if (~ended[k]) continue;
                out[pixel_of[k]] = lane(radiance, k);
                --in_flight;
                start(k);
            }
    }
}
// ANCHOR_END: path_trace_row

}  // namespace edubpt
