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
        const Sphere& sphere = scene.spheres[hit->sphere];
        const PathPoint x{hit->position, hit->normal, hit->sphere, VertexRole::Surface};
        const PathPoint* before_last = path.size() >= 2 ? &path[path.size() - 2].point : nullptr;
        path.push_back({x, -dir, throughput, sphere.is_specular(), pdf_area(scene, camera, last, before_last, x)});
        if (kind == SubpathKind::Eye && path.size() >= max_vertices) return;

        if (!roulette_step(roulette_probability(scene, sphere), ctx.rng, throughput)) return;
        const auto [u1, u2] = ctx.rng.uniform2();
        const double u3 = ctx.rng.uniform();
        const BsdfSample bs = sample_bsdf(sphere, hit->normal, -dir, u1, u2, u3, kind);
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
    eye.push_back({{ray.origin, camera.axis(), -1, VertexRole::Lens}, Vec3(0), Vec3(1.0 / camera.lens_pdf_a()), false,
                   camera.lens_pdf_a()});
    trace_subpath(bc, SubpathKind::Eye, ray.dir, Vec3(ray.weight), max_eye_vertices(bc.scene), ctx, eye, nullptr);
}

// The light subpath: y0 on a light (p_A = LightSampler's), then the light
// tracer's first direction (chapter "light tracing").
void light_subpath(const BdptContext& bc, SampleContext& ctx, Subpath& light, std::vector<LensCrossing>& crossings) {
    const LightSubpathStart start = start_light_subpath(bc.scene, bc.lights, ctx.rng);
    const LightPoint& y0 = start.y0;
    light.push_back({{y0.p, y0.n, y0.sphere, VertexRole::Light}, Vec3(0), Vec3(1.0 / y0.pdf_a), false, y0.pdf_a});
    trace_subpath(bc, SubpathKind::Light, start.dir, start.throughput, max_light_vertices(bc.scene), ctx, light,
                  &crossings);
}
// ANCHOR_END: lesson_subpaths

// ANCHOR: lesson_path_weight
// The complete path of strategy (s, t), z_0 = y_0 ... z_{s-1} = y_{s-1},
// z_s = x_{t-1} ... z_k = x_0, and its pdfs, in buffers every join reuses. z_0 is
// where light leaves: for s = 0 the eye subpath's last vertex, on a light.
struct PathBuffers {
    std::vector<PathPoint> z;
    PathPdfs pdfs;
};

void join(const Subpath& light, int s, const Subpath& eye, int t, std::vector<PathPoint>& z) {
    z.clear();
    for (int i = 0; i < s; ++i) z.push_back(light[i].point);
    for (int j = t - 1; j >= 0; --j) z.push_back(eye[j].point);
    z[0].role = VertexRole::Light;
}

// Weight c of strategy st by the path's pdfs (mis_weight) and hand it on: to
// the pixel's own value, or splatted onto (px, py) when t <= 1.
void add_path(const BdptContext& bc, ContributionSink& sink, Strategy st, PathBuffers& path, const Vec3& c,
              bool splat, int px, int py) {
    const double w = mis_weight(path.pdfs, st.s, bc.settings.heuristic);
    const Vec3 added = sink.add(st, c, w, splat, px, py);
    if (bc.settings.inspect)
        bc.settings.inspect({st, ConnectionStatus::Contributes, px, py, path.z, path.pdfs, c, w, added});
}
// ANCHOR_END: lesson_path_weight

// Strategy st adds nothing, and why; it would have landed on (px, py), -1 when
// that is not known (for BdptSettings::inspect).
void skipped(const BdptContext& bc, Strategy st, ConnectionStatus why, int px = -1, int py = -1) {
    if (!bc.settings.inspect) return;
    ConnectionRecord r;
    r.strategy = st;
    r.status = why;
    r.px = px;
    r.py = py;
    bc.settings.inspect(r);
}

// ANCHOR: lesson_strategy_pdfs
// Both area pdfs of every vertex of the path in path.z (lecture Part 6), for the
// n_light light and n_eye eye subpath vertices it holds (a t = 0 path ends on the
// lens point it crossed). Each subpath vertex's pdf in its own subpath's
// direction was stored as the subpath was built (Vertex::pdf_a); every other
// pdf depends on the connection and is computed here by calc_pdf_A (pdf_area),
// as path_pdfs computes all of them from the geometry alone (test_bdpt.cpp holds
// the two to each other, bit for bit).
void strategy_path_pdfs(const BdptContext& bc, const Subpath& light, int n_light, const Subpath& eye, int n_eye,
                        PathBuffers& path) {
    const std::vector<PathPoint>& z = path.z;
    const int k = static_cast<int>(z.size()) - 1;
    PathPdfs& out = path.pdfs;
    out.light.resize(k + 1);
    out.eye.resize(k + 1);
    out.specular.resize(k + 1);
    for (int i = 0; i <= k; ++i) {  // light[i]: as z_{i-1} makes z_i
        if (i < n_light) out.light[i] = light[i].pdf_a;
        else if (i == 0) out.light[i] = bc.lights.position_pdf_a(z[0].sphere);  // s = 0: x_{t-1} as y0
        else out.light[i] = pdf_area(bc.scene, bc.camera, z[i - 1], i >= 2 ? &z[i - 2] : nullptr, z[i]);
    }
    for (int i = k; i >= 0; --i) {  // eye[i]: as z_{i+1} makes z_i
        if (k - i < n_eye) out.eye[i] = eye[k - i].pdf_a;
        else if (i == k) out.eye[i] = bc.camera.lens_pdf_a();  // t = 0: the lens point
        else out.eye[i] = pdf_area(bc.scene, bc.camera, z[i + 1], i + 2 <= k ? &z[i + 2] : nullptr, z[i]);
    }
    for (int i = 0; i <= k; ++i) out.specular[i] = is_specular_point(bc.scene, z[i]);
}
// ANCHOR_END: lesson_strategy_pdfs

// ANCHOR: lesson_s0
// s = 0: the eye subpath itself reached a light at x_{t-1}; it sees Le there.
void strategy_s0(const BdptContext& bc, const Subpath& eye, int t, PathBuffers& path, ContributionSink& sink, int px,
                 int py) {
    const Vertex& x = eye[t - 1];
    const Sphere& e = bc.scene.spheres[x.point.sphere];
    if (!e.is_emitter()) return;
    const Vec3 c = x.throughput * emitted_radiance(e, x.point.n, x.wo);
    if (is_black(c)) return skipped(bc, {0, t}, ConnectionStatus::Zero, px, py);
    join({}, 0, eye, t, path.z);
    strategy_path_pdfs(bc, {}, 0, eye, t, path);
    add_path(bc, sink, {0, t}, path, c, false, px, py);
}
// ANCHOR_END: lesson_s0

// ANCHOR: lesson_t0
// t = 0: a light subpath segment crossed the lens at x0 (the lecture's light
// tracer): the throughput already holds G / p_A(x0), only W' is left. It lands
// on the pixel x0 and y_{s-2} image.
void strategy_t0(const BdptContext& bc, const Subpath& light, const LensCrossing& crossing, PathBuffers& path,
                 ContributionSink& sink) {
    const int s = crossing.from + 2;
    if (longer_than_allowed(bc.scene, {s, 0})) return;
    const Vertex& y = light[crossing.from];
    const auto proj = bc.camera.project(crossing.x0, y.point.p);
    if (!proj) return skipped(bc, {s, 0}, ConnectionStatus::NotOnSensor);
    const Vec3 c = crossing.throughput * bc.camera.importance(*proj);
    if (is_black(c)) return skipped(bc, {s, 0}, ConnectionStatus::Zero, proj->px, proj->py);
    join(light, s - 1, {}, 0, path.z);
    path.z.push_back({crossing.x0, bc.camera.axis(), -1, VertexRole::Lens});
    strategy_path_pdfs(bc, light, s - 1, {}, 0, path);
    add_path(bc, sink, {s, 0}, path, c, true, proj->px, proj->py);
}
// ANCHOR_END: lesson_t0

// ANCHOR: lesson_connect
// f at a subpath's end vertex v for the direction towards `to` (lecture Part 6):
// Le at a light's y0, the BRDF rho / pi at a diffuse surface.
Vec3 end_f(const Scene& scene, const Vertex& v, const Vec3& to) {
    const Sphere& sphere = scene.spheres[v.point.sphere];
    const Vec3 wi = glm::normalize(to - v.point.p);
    if (v.point.role == VertexRole::Light) return emitted_radiance(sphere, v.point.n, wi);
    return diffuse_f(sphere, v.point.n, v.wo, wi);
}

// ANCHOR: lesson_join
// s >= 1, t >= 1: join y = y_{s-1} and x = x_{t-1} by one segment (パスの接続):
// c = beta_y f(y) G(y <-> x) f(x) beta_x, f at the lens x0 (t = 1) the importance
// W'(x0 -> y), on the pixel y images; zero when blocked (V in G, lecture 1.4).
void strategy_connect(const BdptContext& bc, const Subpath& light, int s, const Subpath& eye, int t,
                      PathBuffers& path, ContributionSink& sink, int px, int py) {
    const Scene& scene = bc.scene;
    const Vertex& y = light[s - 1];
    const Vertex& x = eye[t - 1];
    // A mirror or glass vertex's BSDF is a delta: no connection can hit it.
    if (y.specular || x.specular) return skipped(bc, {s, t}, ConnectionStatus::Specular);
    Vec3 f_x;
    if (t == 1) {  // x is x0 on the lens: W', and the path lands where y images
        const auto proj = bc.camera.project(x.point.p, y.point.p);
        if (!proj) return skipped(bc, {s, t}, ConnectionStatus::NotOnSensor);
        f_x = Vec3(bc.camera.importance(*proj));
        px = proj->px;
        py = proj->py;
    } else {
        f_x = end_f(scene, x, y.point.p);
    }
    const double g = geometry_factor(y.point.p, y.point.n, x.point.p, x.point.n);
    const Vec3 c = y.throughput * end_f(scene, y, x.point.p) * g * f_x * x.throughput;
    if (is_black(c)) return skipped(bc, {s, t}, ConnectionStatus::Zero, px, py);
    ++sink.ctx.counters.rays;
    ++sink.ctx.counters.shadow_rays;
    if (!scene.visible(y.point.p, y.point.sphere, x.point.p, x.point.sphere))
        return skipped(bc, {s, t}, ConnectionStatus::Blocked, px, py);
    join(light, s, eye, t, path.z);
    strategy_path_pdfs(bc, light, s, eye, t, path);
    add_path(bc, sink, {s, t}, path, c, t == 1, px, py);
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
    if (!bc.lights.empty()) light_subpath(bc, ctx, light, crossings);
    if (bc.settings.inspect_subpaths) bc.settings.inspect_subpaths(eye, light, crossings);

    ContributionSink sink{bc, ctx, std::size_t(py) * bc.camera.width() + px, {}, 1.0 / bc.camera.pixel_count()};
    PathBuffers path;  // for every connection of this sample
    const int n_eye = static_cast<int>(eye.size()), n_light = static_cast<int>(light.size());
    for (int t = 2; t <= n_eye; ++t) strategy_s0(bc, eye, t, path, sink, px, py);
    for (const LensCrossing& crossing : crossings) strategy_t0(bc, light, crossing, path, sink);
    for (int t = 1; t <= n_eye; ++t)
        for (int s = 1; s <= n_light && !longer_than_allowed(bc.scene, {s, t}); ++s)
            strategy_connect(bc, light, s, eye, t, path, sink, px, py);
    return sink.own_value;
}
// ANCHOR_END: lesson_sample

const char* connection_status_name(ConnectionStatus s) {
    switch (s) {
    case ConnectionStatus::Contributes: return "contributes";
    case ConnectionStatus::Blocked: return "blocked";
    case ConnectionStatus::Specular: return "specular";
    case ConnectionStatus::NotOnSensor: return "not_on_sensor";
    case ConnectionStatus::Zero: return "zero";
    }
    return "?";
}

}  // namespace edubpt
