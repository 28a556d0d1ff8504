// Chapter "bdpt" (双方向パストレーシング, lecture Parts 4-6): the bidirectional path
// tracer. One sample traces an eye subpath x0 x1 ... from the lens and a light
// subpath y0 y1 ... from a light, and connects every prefix of one with every
// prefix of the other: strategy (s, t) uses s light and t eye vertices. The
// strategies are combined by multiple importance sampling, the weights computed
// by the lecture's ratio recurrence.
//
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "bdpt/strategies.h"
#include "camera/camera.h"
#include "core/film.h"
#include "core/render_loop.h"
#include "light_tracing/light_tracer.h"
#include "mis/mis.h"

namespace edubpt {

// A vertex of a complete path as geometry only: where it is and what it is.
// The lens vertex has sphere -1 and normal = the camera axis.
enum class VertexRole : std::uint8_t { Lens, Light, Surface };
struct PathPoint {
    Vec3 p, n;  // position, geometric (outward) normal
    int sphere = -1;
    VertexRole role = VertexRole::Surface;
};

// The two area pdfs of every vertex z_i of a complete path z_0 = y0 ... z_k = x0
// (lecture Part 6): light[i] = p_A(z_i) when the light side makes it (from
// z_{i-1}, or the light's position pdf for i = 0); eye[i] = p_A(z_i) when the
// eye side makes it (from z_{i+1}, or the lens pdf for i = k); Russian roulette
// included. specular[i]: z_i is a mirror or glass vertex.
struct PathPdfs {
    std::vector<double> light, eye;
    std::vector<unsigned char> specular;
    int length() const { return static_cast<int>(light.size()) - 1; }
};

// Whether strategy s (s light vertices) can make the path at all: no connection
// touches a specular vertex. Pdfs that are zero (a pinhole's lens) come on top.
bool strategy_possible(const PathPdfs& pdfs, int s);
// p_i of every strategy i = 0 .. k+1 (i light vertices), 0 where it is not possible.
std::vector<double> strategy_pdfs(const PathPdfs& pdfs);

// ANCHOR: mis_weight_decl
// MIS weight of strategy s for a path, by the ratio recurrence (the lesson's BDPT
// calls it for every connection).
double mis_weight(const PathPdfs& pdfs, int s, Heuristic h);
// The same from the explicit products p_i = prod light[j<i] * prod eye[j>=i]
// (for the tests: it must agree with the recurrence).
double mis_weight_explicit(const PathPdfs& pdfs, int s, Heuristic h);
// ANCHOR_END: mis_weight_decl

// The lecture's calc_pdf_A: the area pdf with which the subpath at `from`
// (reached from `prev`, null at a subpath's first vertex) makes the vertex `to`,
// Russian roulette included; and whether z is a mirror or glass vertex.
double pdf_area(const Scene& scene, const Camera& camera, const PathPoint& from, const PathPoint* prev,
                const PathPoint& to);
bool is_specular_point(const Scene& scene, const PathPoint& z);

// The pdfs of a complete path, computed from its geometry alone (z[0] must be on
// an emitter, z[k] on the lens). Independent of how the renderer keeps them.
PathPdfs path_pdfs(const Scene& scene, const Camera& camera, const LightSampler& lights,
                   const std::vector<PathPoint>& z);
// The same into `out`, reusing its memory (the lesson's BDPT, once per connection).
void path_pdfs(const Scene& scene, const Camera& camera, const LightSampler& lights,
               const std::vector<PathPoint>& z, PathPdfs& out);

// ANCHOR: lesson_vertex
// A vertex of a subpath (lecture Part 5): the point (position, normal, sphere,
// and whether it is the lens, a light or a surface), the direction back along
// its subpath, the throughput the subpath carries on arrival (the product of
// f cos / p over the vertices before it, divided by the first vertex's p_A), and
// the area pdf with which its subpath made it: the lecture's total_pdf_A is the
// product of these over the subpath.
struct Vertex {
    PathPoint point;
    Vec3 wo;          // unit vector to the previous vertex of its subpath
    Vec3 throughput;  // beta; its own f (BSDF, Le or W') comes at connection
    bool specular = false;
    double pdf_a = 0;  // p_A as its subpath made it (calc_pdf_A from the vertex before)
};
using Subpath = std::vector<Vertex>;

// A light subpath segment that crossed the lens (strategy t = 0).
struct LensCrossing {
    Vec3 x0;          // where it crossed
    Vec3 throughput;  // what the light subpath carried on that segment
    int from = 0;     // the index of the light vertex it left
};
// ANCHOR_END: lesson_vertex

// Why strategy (s, t) of a sample added something or not, as the lesson decided.
enum class ConnectionStatus : std::uint8_t {
    Contributes,  // unoccluded, non-zero: added c w
    Blocked,      // the connecting segment hits another surface (V = 0)
    Specular,     // it would connect at a mirror or glass vertex: impossible (p_s = 0)
    NotOnSensor,  // t <= 1 and the light vertex is not imaged on the sensor
    Zero,         // f or G is zero (e.g. a light's back, grazing)
};
const char* connection_status_name(ConnectionStatus s);

// What the renderer did with one strategy of a sample (BdptSettings::inspect).
// `path` ... `added` are set only when it contributes.
struct ConnectionRecord {
    Strategy strategy;
    ConnectionStatus status = ConnectionStatus::Zero;
    int px = -1, py = -1;         // the pixel it lands on, -1 when not known (the lesson's records only)
    std::vector<PathPoint> path;  // z_0 = y0 ... z_k = x0
    PathPdfs pdfs;                // as the renderer assembled them from its subpaths
    Vec3 contribution;            // unweighted
    double weight = 0;            // the MIS weight it used
    Vec3 added;                   // what ContributionSink::add kept (the lesson's records only)
};

// Subpath lengths a path of at most max_path_length = L segments can use (no
// limit when L is 0): up to L + 1 eye vertices (s = 0), L light vertices (t = 1,
// and t = 0 lens crossings from the last of them); and whether strategy (s, t)
// makes a path longer than L. For both layers.
inline std::size_t max_eye_vertices(const Scene& scene) {
    const int max_length = scene.render.max_path_length;
    return max_length > 0 ? std::size_t(max_length) + 1 : std::size_t(-1);
}
inline std::size_t max_light_vertices(const Scene& scene) {
    const int max_length = scene.render.max_path_length;
    return max_length > 0 ? std::size_t(max_length) : std::size_t(-1);
}
inline bool longer_than_allowed(const Scene& scene, Strategy st) {
    return scene.render.max_path_length > 0 && st.length() > scene.render.max_path_length;
}

struct BdptSettings {
    Heuristic heuristic = Heuristic::Power;
    // Per-strategy buffers for path lengths 1 .. strategy_max_length; 0: off.
    int strategy_max_length = 0;
    // For tests and the inspector (they slow rendering down), called from the
    // rendering threads at the same time: render with one thread, or make them
    // thread-safe. `inspect` sees every strategy (s, t) of every sample, in the
    // order the lesson takes them, and what it decided (the engine reports only
    // those that contribute); `inspect_subpaths` sees the lesson's two subpaths
    // of every sample and its lens crossings, before their connections.
    std::function<void(const ConnectionRecord&)> inspect;
    std::function<void(const Subpath& eye, const Subpath& light, const std::vector<LensCrossing>& crossings)>
        inspect_subpaths;
};

// Everything bdpt_pixel needs that does not change from sample to sample.
struct BdptContext {
    const Scene& scene;
    const Camera& camera;
    LightSampler lights;
    BdptSettings settings;
    BdptContext(const Scene& s, const Camera& c, BdptSettings chosen)
        : scene(s), camera(c), lights(s), settings(std::move(chosen)) {}
};

// One BDPT sample for pixel (px, py), the lesson's (src/bdpt/lesson.cpp): its
// eye subpath starts in that pixel; the light subpath is the pass's
// (py * width + px)-th. Returns the pixel's own contributions (t >= 2), splats
// the others (t <= 1) divided by the number of light subpaths per pass. Feeds
// ctx.slots (the per-strategy buffers) when it is set. The engine's is src/engine/bdpt_engine.h.
Vec3 bdpt_lesson_pixel(const BdptContext& bc, int px, int py, SampleContext& ctx);

}  // namespace edubpt
