// The light tracers made fast (chapter "Making it fast", section "The light
// tracers in the engine"): the lesson's light_trace_lens_hits() and
// light_trace_connect() (src/light_tracing/light_tracer.cpp), four light
// subpaths of a row in flight, one per AVX lane, with the arithmetic of the BDPT's
// four samples in flight (bdpt_engine.cpp, bdpt_row) for their vertices.
#include "engine/light_tracing_engine.h"

#include <bit>

#include "engine/camera_lanes.h"
#include "engine/lane_sampling.h"
#include "probability/pdf_conversion.h"

namespace edubpt {

LightTracerEngineContext::LightTracerEngineContext(const Scene& s, const Camera& c)
    : scene(s), camera(c), lights(s), scene_lanes(s), rows(surface_rows(s)),
      lens_enclosing(scene_lanes.enclosing_ball(c.lens_center(), c.lens_radius(), -1)) {}

namespace {

// A connection to the lens (t = 1) whose shadow ray is still to be cast: what it
// splats where, and for which light subpath (the pixel whose buffer takes it).
struct PendingSplat {
    int subpath, px, py;
    Vec3 c;
};
// Shadow rays wait until this many are known, then are cast four at a time.
constexpr int kShadowBatch = 256;

// Per-thread buffers, reused from row to row: each light subpath's splats (by
// its pixel), and the connections waiting for their shadow rays.
struct Scratch {
    std::vector<SplatBuffer> splats_of;
    std::vector<PendingSplat> pending = std::vector<PendingSplat>(kShadowBatch);
    std::vector<SceneLanes::Segment> segments = std::vector<SceneLanes::Segment>(kShadowBatch);
    bool visible[kShadowBatch];
};
Scratch& scratch() {
    thread_local Scratch s;
    return s;
}

// Both light tracers, t = 0 (kConnect false: splat where a segment crosses the
// lens) or t = 1 (true: connect every light vertex to a point on the lens).
template <bool kConnect>
void light_trace_row(const LightTracerEngineContext& lt, RowContext& row, Vec3* out) {
    for (int px = 0; px < row.width; ++px) out[px] = Vec3{};  // every contribution is splatted
    if (lt.lights.empty()) return;
    const Scene& scene = lt.scene;
    const Camera& camera = lt.camera;
    const double n_subpaths = camera.pixel_count();
    const int max_length = scene.render.max_path_length;
    const bool roulette = scene.render.russian_roulette;
    const double beta_x0 = 1.0 / camera.lens_pdf_a();
    Scratch& sc = scratch();
    if (sc.splats_of.size() < std::size_t(row.width)) sc.splats_of.resize(row.width);
    for (int px = 0; px < row.width; ++px) sc.splats_of[px].clear();

    // Lane k traces light subpath subpath_of[k] (-1: idle) with that pixel's
    // stream; lens_point[k] is its x0 (t = 1).
    LaneVec3 origin{}, dir{}, beta{};
    Lanes from{}, segments{};
    LaneRng rng{};
    LaneMask active{};
    LaneVec3 lens_point{};
    int subpath_of[4];
    int next_subpath = 0, in_flight = 0;

    int n_pending = 0;
    auto flush = [&] {
        lt.scene_lanes.visible_segments(sc.segments.data(), n_pending, sc.visible);
        for (int i = 0; i < n_pending; ++i) {
            const PendingSplat& p = sc.pending[i];
            if (sc.visible[i] && accept_contribution(p.c, row.counters)) sc.splats_of[p.subpath].add(p.px, p.py, p.c);
        }
        n_pending = 0;
    };
    // A connection to the lens that adds c to pixel (px, py) if the segment from y
    // (on `sphere`) to the lens point x0 is clear: its shadow ray waits for others.
    auto keep = [&](int subpath, int px, int py, const Vec3& c, const Vec3& y, int sphere, const Vec3& x0,
                    std::uint64_t enclosing) {
        ++row.counters.rays;
        ++row.counters.shadow_rays;
        if (n_pending == kShadowBatch) flush();
        sc.pending[n_pending] = {subpath, px, py, c};
        sc.segments[n_pending++] = {y, sphere, x0, -1, lt.lens_enclosing ? *lt.lens_enclosing & enclosing : 0};
    };
    // light_trace_connect()'s connect for y0, the light's vertex (one per subpath).
    auto connect_light_vertex = [&](int subpath, const Vec3& x0, const LightPoint& y0) {
        const auto proj = camera.project(x0, y0.p);
        if (!proj) return;
        const Vec3 f = emitted_radiance(scene.spheres[y0.sphere], y0.n, glm::normalize(x0 - y0.p));
        if (is_black(f)) return;
        const double g = geometry_factor(y0.p, y0.n, x0, camera.axis());
        const Vec3 c = Vec3(1.0 / y0.pdf_a) * f * (g * camera.importance(*proj) * beta_x0 / n_subpaths);
        if (is_black(c)) return;
        const std::uint64_t enclosing =
            lt.lens_enclosing ? lt.scene_lanes.enclosing_spheres(y0.p, y0.sphere) : 0;
        keep(subpath, proj->px, proj->py, c, y0.p, y0.sphere, x0, enclosing);
    };
    // t = 1: the lens points of four subpaths at once (CameraLanes::sample_lens, each
    // lane from its subpath's stream, with Camera::sample_lens' bits), handed out one
    // by one with the stream as it stands after them.
    LaneRng lens_rng{};
    LaneVec3 lens_points{};
    int lens_first = -4;  // the subpath of lane 0 of lens_points
    auto start = [&](int k) {  // the next light subpath in lane k
        while (next_subpath < row.width) {
            const int i = next_subpath++;
            subpath_of[k] = i;
            Rng stream = row.pixel_rng(i);
            Vec3 x0;
            if constexpr (kConnect) {
                if (i >= lens_first + 4) {
                    lens_first = i;
                    for (int j = 0; j < 4; ++j) set_lane_stream(lens_rng, j, row.pixel_rng(i + j));
                    lens_points = CameraLanes::sample_lens(camera, lens_rng);
                }
                x0 = lane(lens_points, i - lens_first);
                stream = lane_rng_stream(lens_rng, i - lens_first);
                set_lane(lens_point, k, x0);
                if (!camera.is_pinhole()) ++row.counters.lens_samples;
            }
            const LightSubpathStart st = start_light_subpath(scene, lt.lights, stream);
            const LightPoint& y0 = st.y0;
            if constexpr (kConnect) {
                connect_light_vertex(i, x0, y0);
                if (max_length == 1) continue;  // no segment is allowed
            }
            set_lane(origin, k, y0.p), set_lane(dir, k, st.dir), set_lane(beta, k, st.throughput);
            set_lane(from, k, y0.sphere), set_lane(segments, k, 0.0);
            set_lane_stream(rng, k, stream);
            active |= lane_mask(k);
            ++in_flight;
            return;
        }
        subpath_of[k] = -1;
        active &= ~lane_mask(k);
    };
    for (int k = 0; k < 4; ++k) start(k);

    while (in_flight > 0) {
        row.counters.rays += in_flight;
        Lanes t, sphere;
        lt.scene_lanes.nearest_hits(origin, dir, from, t, sphere);
        LaneMask ended = (sphere < 0) | ~active;
        segments += 1.0;
        if constexpr (!kConnect) {
            // t = 0: a segment that crosses the lens from the front scores; the
            // lens is transparent, the path goes on.
            const Lanes t_max = select(sphere < 0, splat(INFINITY), t);
            for (int k : lanes_in(active & CameraLanes::crosses_lens(camera, origin, dir, t_max))) {
                const Vec3 o = lane(origin, k);
                const auto x0 = camera.intersect_lens(o, lane(dir, k), t_max[k]);
                if (!x0) continue;
                if (const auto proj = camera.project(*x0, o)) {
                    const Vec3 c = lane(beta, k) * (camera.importance(*proj) / n_subpaths);
                    if (accept_contribution(c, row.counters)) sc.splats_of[subpath_of[k]].add(proj->px, proj->py, c);
                }
            }
            if (max_length > 0) ended |= segments >= double(max_length);
        }
        sphere = select(sphere < 0, splat(0.0), sphere);  // a row to read, unused
        int sphere_of[4];
        for (int k = 0; k < 4; ++k) sphere_of[k] = static_cast<int>(sphere[k]);
        Lanes geometry[4], surface[4], rho[4];
        read_rows(lt.rows, sphere_of, 0, geometry);  // cx, cy, cz, radius
        read_rows(lt.rows, sphere_of, 4, surface);   // inv_r, q, emits, specular
        read_rows(lt.rows, sphere_of, 12, rho);      // reflectance
        const auto [position, n] = lane_make_hit(origin, dir, t, geometry, surface[0], ended);
        const LaneMask specular = surface[3] > 0;
        const LaneVec3 wo = negate(dir);
        if constexpr (kConnect) {
            // light_trace_connect()'s connect at the four lanes' vertices at once,
            // operation for operation; a specular vertex cannot be connected.
            const CameraLanes::Projection proj = CameraLanes::project(camera, lens_point, position);
            const LaneVec3 to_lens = lens_point - position;
            const LaneMask f_on = dot(wo, n) * dot(normalize(to_lens), n) > 0;  // diffuse_f()
            const LaneVec3 f{select(f_on, rho[0] / kPi, splat(0.0)), select(f_on, rho[1] / kPi, splat(0.0)),
                             select(f_on, rho[2] / kPi, splat(0.0))};
            const Lanes dist2 = dot(to_lens, to_lens);  // geometry_factor()
            const Lanes g = lane_abs(dot(n, to_lens)) * lane_abs(dot(to_lens, camera.axis())) / (dist2 * dist2);
            const Lanes scale = g * CameraLanes::importance(camera, proj) * beta_x0 / n_subpaths;
            const LaneVec3 c{beta.x * f.x * scale, beta.y * f.y * scale, beta.z * f.z * scale};
            const LaneMask adds = ~ended & ~specular & proj.on_sensor & ~is_black(f) & ~is_black(c);
            if (any(adds)) {
                const LaneBits enclosing = lt.lens_enclosing ? lt.scene_lanes.enclosing_spheres(position, sphere)
                                                             : LaneBits{};
                for (int k : lanes_in(adds))
                    keep(subpath_of[k], int(proj.px[k]), int(proj.py[k]), lane(c, k), lane(position, k),
                         sphere_of[k], lane(lens_point, k), enclosing[k]);
            }
            if (max_length > 0) ended |= segments + 1.0 >= double(max_length);
        }

        // scatter_light_subpath(): Russian roulette, then the next direction,
        // diffuse in every lane, mirror and glass one lane at a time.
        const Lanes q = roulette ? surface[1] : splat(1.0);
        ended |= uniform_where(rng, ~ended) >= q;
        const LaneMask going = ~ended;
        const auto [u1, u2] = uniform2_where(rng, going);
        const LazyUniform u3 = lazy_uniform_where(rng, going);  // read by the specular lanes only
        const LaneVec3 n_side = select3(dot(wo, n) > 0, n, negate(n));
        LaneVec3 wi = to_world_around(n_side, sample_cosine_hemisphere(u1, u2));
        LaneVec3 weight{rho[0], rho[1], rho[2]};
        for (int k : lanes_in(going & specular)) {
            const BsdfSample bs = sample_bsdf(scene.spheres[sphere_of[k]], lane(n, k), lane(wo, k), u1[k], u2[k],
                                              u3[k], SubpathKind::Light);
            set_lane(wi, k, bs.wi), set_lane(weight, k, bs.weight);
        }
        const Lanes inv_q = 1.0 / q;  // roulette_step()'s division, then the BSDF's weight
        beta = {beta.x * inv_q * weight.x, beta.y * inv_q * weight.y, beta.z * inv_q * weight.z};
        ended |= is_black(beta);
        origin = position, dir = wi, from = sphere;

        for (int k : lanes_in(ended & active)) {
            --in_flight;
            start(k);
        }
    }
    if constexpr (kConnect) flush();  // the last shadow rays
    for (int px = 0; px < row.width; ++px) row.splats.append(sc.splats_of[px]);
}

}  // namespace

void light_trace_lens_hits_row(const LightTracerEngineContext& lt, RowContext& row, Vec3* out) {
    light_trace_row<false>(lt, row, out);
}

void light_trace_connect_row(const LightTracerEngineContext& lt, RowContext& row, Vec3* out) {
    light_trace_row<true>(lt, row, out);
}

}  // namespace edubpt
