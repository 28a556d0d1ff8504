// Chapter "bdpt" (双方向パストレーシング, lecture Parts 4-6): the bidirectional
// path tracer as the lecture teaches it, one sample at a time.
//
// One sample traces an eye subpath x0 x1 ... from the lens and a light subpath
// y0 y1 ... from a light, then joins every prefix of one with every prefix of
// the other: strategy (s, t) takes s light and t eye vertices and makes a path
// of s + t vertices. Each path is weighted by MIS (lecture Part 6) over every
// strategy that could have made it. This is the code chapter 7 reads; the
// engine (src/engine/) computes the same numbers faster, and
// tests/test_engine.cpp holds the two to each other connection by connection.
#include <optional>
#include <vector>

#include "bdpt/bdpt.h"
#include "bdpt/contribution_sink.h"
#include "core/material.h"
#include "path_tracing/path_tracer.h"
#include "probability/pdf_conversion.h"
#include "russian_roulette/roulette_step.h"

namespace edubpt {
namespace {

// ANCHOR: lesson_vertex
// A vertex of a subpath (lecture Part 5): the point (position, normal, sphere,
// and whether it is the lens, a light or a surface), the direction back along
// its subpath, and the throughput the subpath carries on arrival: the product of
// f cos / p over the vertices before it, divided by the first vertex's p_A.
struct Vertex {
    PathPoint point;
    Vec3 wo;          // unit vector to the previous vertex of its subpath
    Vec3 throughput;  // beta; its own f (BSDF, Le or W') comes at connection
    bool specular = false;
};
using Subpath = std::vector<Vertex>;

// A light subpath segment that crossed the lens (strategy t = 0).
struct LensCrossing {
    Vec3 x0;          // where it crossed
    Vec3 throughput;  // what the light subpath carried on that segment
    int from = 0;     // the index of the light vertex it left
};
// ANCHOR_END: lesson_vertex

// ANCHOR: lesson_trace_subpath
// Extend a subpath from its last vertex along `dir` (lecture Part 5): find the
// next surface and store it as a vertex; then Russian roulette and the BSDF
// choose the direction on, until the subpath ends or has max_vertices
// vertices. A light subpath's segments that cross the lens are kept (t = 0).
void trace_subpath(const BdptContext& bc, SubpathKind kind, Vec3 dir, Vec3 throughput, std::size_t max_vertices,
                   SampleContext& ctx, Subpath& path, std::vector<LensCrossing>* crossings) {
    const Scene& scene = bc.scene;
    const Camera& camera = bc.camera;
    while (true) {
        const PathPoint& last = path.back().point;
        ++ctx.counters.rays;
        const std::optional<Hit> hit = scene.intersect(last.p, dir, last.sphere);
        if (crossings && !camera.is_pinhole()) {
            if (const auto x0 = camera.intersect_lens(last.p, dir, hit ? hit->t : INFINITY))
                crossings->push_back({*x0, throughput, static_cast<int>(path.size()) - 1});
        }
        if (!hit || path.size() >= max_vertices) return;
        const Sphere& s = scene.spheres[hit->sphere];
        path.push_back({{hit->position, hit->normal, hit->sphere, VertexRole::Surface}, -dir, throughput,
                        s.is_specular()});
        if (kind == SubpathKind::Eye && path.size() >= max_vertices) return;

        if (!roulette_step(roulette_probability(scene, s), ctx.rng, throughput)) return;
        const double u1 = ctx.rng.uniform(), u2 = ctx.rng.uniform(), u3 = ctx.rng.uniform();
        const BsdfSample bs = sample_bsdf(s, hit->normal, -dir, u1, u2, u3, kind);
        if (!(bs.pdf_w > 0)) return;
        throughput *= bs.weight;  // f cos / p_w
        if (is_black(throughput)) return;
        dir = bs.wi;
    }
}
// ANCHOR_END: lesson_trace_subpath

// ANCHOR: lesson_subpaths
// The eye subpath: x0 on the lens (p_A = lens_pdf_a), then the path tracer's
// camera ray, whose weight is the throughput at x1 (chapter "path tracing").
void eye_subpath(const BdptContext& bc, int px, int py, SampleContext& ctx, Subpath& eye) {
    const Camera& camera = bc.camera;
    const CameraRay ray = sample_camera_ray(camera, double(px), double(py), ctx.rng);
    if (!camera.is_pinhole()) ++ctx.counters.lens_samples;
    eye.push_back({{ray.origin, camera.axis(), -1, VertexRole::Lens}, Vec3(0), Vec3(1.0 / camera.lens_pdf_a())});
    trace_subpath(bc, SubpathKind::Eye, ray.dir, Vec3(ray.weight), max_eye_vertices(bc.scene), ctx, eye, nullptr);
}

// The light subpath: y0 on a light (p_A = LightSampler's), then the light
// tracer's first direction (chapter "light tracing").
void light_subpath(const BdptContext& bc, SampleContext& ctx, Subpath& light, std::vector<LensCrossing>& crossings) {
    const LightSubpathStart start = start_light_subpath(bc.scene, bc.lights, ctx.rng);
    const LightPoint& y0 = start.y0;
    light.push_back({{y0.p, y0.n, y0.sphere, VertexRole::Light}, Vec3(0), Vec3(1.0 / y0.pdf_a)});
    trace_subpath(bc, SubpathKind::Light, start.dir, start.throughput, max_light_vertices(bc.scene), ctx, light,
                  &crossings);
}
// ANCHOR_END: lesson_subpaths

// ANCHOR: lesson_path_weight
// The complete path of strategy (s, t), z_0 = y_0 ... z_{s-1} = y_{s-1},
// z_s = x_{t-1} ... z_k = x_0, and its MIS weight: every vertex's two area pdfs
// (path_pdfs, the lecture's calc_pdf_A) and the ratio recurrence over them
// (mis_weight). The path's first vertex is where light leaves: for s = 0 the eye
// subpath's last vertex, on a light.
std::vector<PathPoint> join(const Subpath& light, int s, const Subpath& eye, int t) {
    std::vector<PathPoint> z;
    for (int i = 0; i < s; ++i) z.push_back(light[i].point);
    for (int j = t - 1; j >= 0; --j) z.push_back(eye[j].point);
    z[0].role = VertexRole::Light;
    return z;
}

// Weight the contribution c of strategy (s, t) for path z and hand it on: to
// the pixel's own value, or splatted onto (px, py) when t <= 1.
void add_path(const BdptContext& bc, ContributionSink& sink, int s, int t, const std::vector<PathPoint>& z,
              const Vec3& c, bool splat, int px, int py) {
    const PathPdfs pdfs = path_pdfs(bc.scene, bc.camera, bc.lights, z);
    const double w = mis_weight(pdfs, s, bc.settings.heuristic);
    if (bc.settings.inspect) bc.settings.inspect({s, t, z, pdfs, c, w});
    sink.add(s, t, c, w, splat, px, py);
}
// ANCHOR_END: lesson_path_weight

// ANCHOR: lesson_s0
// s = 0: the eye subpath itself reached a light at x_{t-1}; it sees Le there.
void strategy_s0(const BdptContext& bc, const Subpath& eye, int t, ContributionSink& sink, int px, int py) {
    const Vertex& x = eye[t - 1];
    const Sphere& e = bc.scene.spheres[x.point.sphere];
    if (!e.is_emitter()) return;
    const Vec3 c = x.throughput * emitted_radiance(e, x.point.n, x.wo);
    if (is_black(c)) return;
    add_path(bc, sink, 0, t, join({}, 0, eye, t), c, false, px, py);
}
// ANCHOR_END: lesson_s0

// ANCHOR: lesson_t0
// t = 0: a light subpath segment crossed the lens at x0 (the lecture's light
// tracer): the throughput already holds G / p_A(x0), only W' is left. It lands
// on the pixel x0 and y_{s-2} image.
void strategy_t0(const BdptContext& bc, const Subpath& light, const LensCrossing& crossing, ContributionSink& sink) {
    const int s = crossing.from + 2;
    if (longer_than_allowed(bc.scene, s, 0)) return;
    const Vertex& y = light[crossing.from];
    const auto proj = bc.camera.project(crossing.x0, y.point.p);
    if (!proj) return;
    const Vec3 c = crossing.throughput * bc.camera.importance(*proj);
    if (is_black(c)) return;
    std::vector<PathPoint> z = join(light, s - 1, {}, 0);
    z.push_back({crossing.x0, bc.camera.axis(), -1, VertexRole::Lens});
    add_path(bc, sink, s, 0, z, c, true, proj->px, proj->py);
}
// ANCHOR_END: lesson_t0

// ANCHOR: lesson_connect
// f at a subpath's end vertex v for the direction towards `to` (lecture Part 6):
// Le at a light's y0, the BRDF rho / pi at a diffuse surface, nothing at a
// mirror or glass vertex (its BSDF is a delta: no connection can hit it).
Vec3 end_f(const Scene& scene, const Vertex& v, const Vec3& to) {
    if (v.specular) return Vec3(0);
    const Sphere& s = scene.spheres[v.point.sphere];
    const Vec3 wi = glm::normalize(to - v.point.p);
    if (v.point.role == VertexRole::Light) return emitted_radiance(s, v.point.n, wi);
    return diffuse_f(s, v.point.n, v.wo, wi);
}

// ANCHOR: lesson_join
// s >= 1, t >= 1: join y = y_{s-1} and x = x_{t-1} by one segment (パスの接続).
// Its contribution is beta_y f(y) G(y <-> x) f(x) beta_x, where f at the lens
// x0 (t = 1) is the importance W'(x0 -> y), and the path lands on the pixel y
// images; zero when the segment is blocked (V in G, lecture 1.4).
void strategy_connect(const BdptContext& bc, const Subpath& light, int s, const Subpath& eye, int t,
                      ContributionSink& sink, int px, int py) {
    const Scene& scene = bc.scene;
    const Camera& camera = bc.camera;
    const Vertex& y = light[s - 1];
    const Vertex& x = eye[t - 1];
    std::optional<Camera::Projection> proj;
    Vec3 f_x;
    if (t == 1) {
        proj = camera.project(x.point.p, y.point.p);
        if (!proj) return;  // y is not imaged on the sensor
        f_x = Vec3(camera.importance(*proj));
    } else {
        f_x = end_f(scene, x, y.point.p);
    }
    const double g = geometry_factor(y.point.p, y.point.n, x.point.p, x.point.n);
    const Vec3 c = y.throughput * end_f(scene, y, x.point.p) * g * f_x * x.throughput;
    if (is_black(c)) return;
    ++sink.ctx.counters.rays;
    ++sink.ctx.counters.shadow_rays;
    if (!scene.visible(y.point.p, y.point.sphere, x.point.p, x.point.sphere)) return;
    add_path(bc, sink, s, t, join(light, s, eye, t), c, t == 1, proj ? proj->px : px, proj ? proj->py : py);
}
// ANCHOR_END: lesson_join
// ANCHOR_END: lesson_connect

}  // namespace

// ANCHOR: lesson_sample
// One BDPT sample for pixel (px, py): both subpaths, then every strategy (s, t).
// Returns what lands on the pixel itself (t >= 2); t <= 1 splat onto the pixels
// their paths image.
Vec3 bdpt_lesson_pixel(const BdptContext& bc, int px, int py, SampleContext& ctx) {
    Subpath eye, light;
    std::vector<LensCrossing> crossings;
    eye_subpath(bc, px, py, ctx, eye);
    if (bc.lights.empty()) return {};
    light_subpath(bc, ctx, light, crossings);

    const Camera& camera = bc.camera;
    ContributionSink sink{bc, ctx, std::size_t(py) * camera.width() + px, {}, 1.0 / camera.pixel_count()};
    const int n_eye = static_cast<int>(eye.size()), n_light = static_cast<int>(light.size());
    for (int t = 2; t <= n_eye; ++t) strategy_s0(bc, eye, t, sink, px, py);
    for (const LensCrossing& crossing : crossings) strategy_t0(bc, light, crossing, sink);
    for (int t = 1; t <= n_eye; ++t)
        for (int s = 1; s <= n_light && !longer_than_allowed(bc.scene, s, t); ++s)
            strategy_connect(bc, light, s, eye, t, sink, px, py);
    return sink.own_value;
}
// ANCHOR_END: lesson_sample

// ANCHOR: lesson_subpaths_for_inspection
// For the inspection of one sample (src/bdpt/inspect.h): the subpaths
// bdpt_lesson_pixel traces, from the same random numbers in the same order.
LessonSubpaths lesson_subpaths(const BdptContext& bc, int px, int py, SampleContext& ctx) {
    Subpath eye, light;
    std::vector<LensCrossing> crossings;
    eye_subpath(bc, px, py, ctx, eye);
    if (!bc.lights.empty()) light_subpath(bc, ctx, light, crossings);
    LessonSubpaths out;
    for (const Vertex& v : eye) out.eye.push_back({v.point, v.throughput, v.specular});
    for (const Vertex& v : light) out.light.push_back({v.point, v.throughput, v.specular});
    for (const LensCrossing& c : crossings) out.crossings.push_back({c.x0, c.from});
    return out;
}
// ANCHOR_END: lesson_subpaths_for_inspection

}  // namespace edubpt
