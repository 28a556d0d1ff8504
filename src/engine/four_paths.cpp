// Chapter "path tracing", section "Four paths in flight": the path tracer of
// path_tracer.cpp for four pixels at once, one per lane of an AVX register
// (engine/lanes.h). Each lane does what trace_radiance() and continue_path() do,
// operation for operation, so the image is bit for bit the same: the test
// "four paths in flight ..." in tests/test_path_tracing.cpp checks it.
#include <vector>

#include "engine/surface_lanes.h"
#include "engine/four_paths.h"

namespace edubpt {

// ANCHOR: path_trace_row
void path_trace_row(const SceneLanes& lanes, const Camera& camera, RowContext& row, Vec3* out) {
    const Scene& scene = lanes.scene();
    const RenderSettings& settings = scene.render;
    const std::vector<SurfaceRow> rows = surface_rows(scene);
    // Lane k traces pixel pixel_of[k]'s path (-1: idle) with that pixel's stream.
    LaneVec3 origin{}, dir{}, throughput{}, radiance{};
    Lanes from{}, segments{};
    LaneRng rng{};
    LaneMask active{};
    int pixel_of[4];
    int next_pixel = 0, in_flight = 0;
    // Camera rays are made four pixels at a time, then handed out one by one to
    // the lanes whose paths have ended.
    RowCameraRays cameras(camera, row);
    auto start = [&](int k) {  // the next pixel's camera path in lane k
        if (next_pixel == row.width) {
            pixel_of[k] = -1;
            active &= ~lane_mask(k);
            return;
        }
        const auto [ray, stream] = cameras.next(next_pixel);
        pixel_of[k] = next_pixel++;
        if (!camera.is_pinhole()) ++row.counters.lens_samples;
        set_lane(origin, k, ray.origin);
        set_lane(dir, k, ray.dir);
        set_lane(throughput, k, Vec3(ray.weight));
        set_lane(radiance, k, Vec3());
        set_lane(from, k, -1.0), set_lane(segments, k, 0.0);
        set_lane_stream(rng, k, stream);
        active |= lane_mask(k);
        ++in_flight;
    };
    for (int k = 0; k < 4; ++k) start(k);

    while (in_flight > 0) {
        row.counters.rays += in_flight;
        Lanes t, sphere;
        lanes.nearest_hits(origin, dir, from, t, sphere);
        LaneMask ended = sphere < 0;  // the background is black
        sphere = select(ended, splat(0.0), sphere);  // a row to read, unused
        int sphere_of[4];
        for (int k = 0; k < 4; ++k) sphere_of[k] = static_cast<int>(sphere[k]);
        Lanes geometry[4], surface[4];
        read_rows(rows, sphere_of, 0, geometry);  // cx, cy, cz, radius
        read_rows(rows, sphere_of, 4, surface);   // inv_r, q, emits, specular

        // make_hit(), lane by lane: the normal by one Newton step, the point on the sphere.
        const Lanes inv_r = surface[0];
        const auto [position, n] = lane_make_hit(origin, dir, t, geometry, inv_r, ended);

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
        const auto [u1, u2] = rng.uniform2();
        const Lanes u3 = rng.uniform();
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
