// The BDPT made fast (chapter "Making it fast"): the lesson's algorithm
// (src/bdpt/lesson.cpp) with four samples of a row in flight, one per AVX lane
// (bdpt_row), the connections of four light vertices at once (LightGroup), the
// MIS recurrence cached on the vertices (mis_partial_sums), and the shadow rays of
// those four connections tested together as they are made (SceneLanes::visible_from).
// tests/test_engine.cpp holds it to the lesson connection by connection;
// tests/test_bdpt.cpp holds its row form to its one-sample form bit for bit.
#include "engine/bdpt_engine.h"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>
#include <memory>
#include <type_traits>

#include "bdpt/contribution_sink.h"
#include "core/material.h"
#include "engine/surface_lanes.h"
#include "engine/camera_lanes.h"
#include "engine/four_paths.h"
#include "probability/pdf_conversion.h"

namespace edubpt {

// ---------------------------------------------------------------------------
// Subpaths (lecture Part 5)

namespace {

// ANCHOR: vertex
// Six rows of four doubles first, each a 3-vector and a number, so that bdpt_row
// writes a new vertex from the lanes with transposes, a row at a time.
struct Vertex {
    Vec3 p;              // position
    double sphere_row = -1;  // the sphere it lies on (sphere, below), as a double
    Vec3 n;              // outward normal (the lens: the camera axis)
    double pdf_fwd = 0;  // p_A of this vertex as its own subpath made it
    Vec3 wo;             // unit direction to the previous vertex of its subpath
    double inv_pdf_fwd = 0;  // 1 / pdf_fwd, for the ratios
    Vec3 beta;           // throughput up to this vertex, its own f excluded
    // For connections: the Russian roulette probability, the side a connection may
    // leave on (the light's emitting side, a diffuse surface's side of wo, the
    // lens's front), the throughput times f (Le, rho / pi; the lens: 1, W' comes at
    // connection), and (connectible, below) whether it can be connected at all.
    double q = 1;
    Vec3 n_side;
    // p_A of the previous vertex had this (diffuse) vertex sampled it, Russian
    // roulette included: for a diffuse surface it does not depend on where the
    // path came from, so it is known before any connection.
    double prev_rev = 0;
    Vec3 beta_f;
    double pdf_rev = 0;  // p_A of this vertex had the other subpath made it
    double mis = 0;      // partial sum of the ratio recurrence (see mis_partial_sums)
    double inner = 0;    // the part of its side's sum a connection here does not change
    int sphere = -1;
    std::uint64_t enclosing = 0;  // the spheres that hold p: no shadow ray tests them (chapter 9)
    VertexRole role = VertexRole::Surface;
    bool specular = false;
    bool connectible = false;
    PathPoint point() const { return {p, n, sphere, role}; }
    void set_sphere(int i) { sphere = i, sphere_row = i; }
};
// ANCHOR_END: vertex
// The rows: each 3-vector with the number after it.
static_assert(offsetof(Vertex, sphere_row) == offsetof(Vertex, p) + 3 * sizeof(double) &&
              offsetof(Vertex, pdf_fwd) == offsetof(Vertex, n) + 3 * sizeof(double) &&
              offsetof(Vertex, inv_pdf_fwd) == offsetof(Vertex, wo) + 3 * sizeof(double) &&
              offsetof(Vertex, q) == offsetof(Vertex, beta) + 3 * sizeof(double) &&
              offsetof(Vertex, prev_rev) == offsetof(Vertex, n_side) + 3 * sizeof(double) &&
              offsetof(Vertex, pdf_rev) == offsetof(Vertex, beta_f) + 3 * sizeof(double));
// bdpt_row writes every field of a vertex it adds (add_for_overwrite): a field added
// here must be written there too.
static_assert(sizeof(Vertex) == 6 * 4 * sizeof(double) + 40);

// A subpath's vertices, kept from sample to sample (the storage only grows). Not a
// std::vector: its emplace_back() is compiled out of line and zero-fills all of a
// vertex, which the caller then writes again; add() resets the new vertex where it
// is built, inlined, so that the compiler drops the stores the caller overwrites.
class Subpath {
public:
    std::size_t size() const { return size_; }
    Vertex& operator[](std::size_t i) { return vertices_[i]; }
    const Vertex& operator[](std::size_t i) const { return vertices_[i]; }
    Vertex& back() { return vertices_[size_ - 1]; }
    const Vertex& back() const { return vertices_[size_ - 1]; }
    void clear() { size_ = 0; }
    // A new vertex (its fields' defaults) at the end; references to the others may move.
    Vertex& add() {
        Vertex& x = add_for_overwrite();
        x = Vertex{};
        return x;
    }
    // The same with whatever the vertex held before, for a caller that writes all of it.
    Vertex& add_for_overwrite() {
        if (size_ == vertices_.size()) [[unlikely]] grow();
        return vertices_[size_++];
    }

private:
    [[gnu::noinline]] void grow() { vertices_.resize(2 * vertices_.size() + 16); }
    std::vector<Vertex> vertices_;
    std::size_t size_ = 0;
};

// Whether a path from the scene can end on v: every vertex but a pinhole's lens point.
bool reachable(const Camera& camera, const Vertex& v) {
    return !(v.role == VertexRole::Lens && camera.is_pinhole());
}

// The reverse area pdf of `prev` from the vertex after it, `at`: the pdf at
// `at` of the direction back to prev (pdf_w, Russian roulette included), moved
// to prev. A pinhole lens cannot be reached.
double reverse_area_pdf(const Camera& camera, const Vertex& at, const Vertex& prev, double pdf_w) {
    if (!reachable(camera, prev)) return 0.0;
    return to_area_pdf(pdf_w, at.p, prev.p, prev.n);
}

// Continue a subpath from its last vertex: trace, store, sample, until Russian
// roulette or the length limit ends it. `dir` and `pdf_w` (Russian roulette
// included) are the first direction and its pdf. on_segment(from, dir, t_hit,
// beta, pdf_w) sees every segment (the light subpath's lens crossings, t = 0).
template <SubpathKind kind, typename OnSegment>
void extend_subpath(const SceneLanes& lanes, const Camera& camera, SampleContext& ctx, Subpath& v,
                    Vec3 dir, double pdf_w, Vec3 beta, std::size_t max_vertices, OnSegment&& on_segment) {
    const Scene& scene = lanes.scene();
    while (true) {
        const Vertex& last = v.back();
        ++ctx.counters.rays;
        const auto hit = lanes.intersect(last.p, dir, last.sphere);
        on_segment(last, dir, hit ? hit->t : INFINITY, beta, pdf_w);
        if (!hit || v.size() >= max_vertices) return;
        const Sphere& surface = scene.spheres[hit->sphere];
        const double q = roulette_probability(scene, surface);  // lecture 1.1
        // to_area_pdf both ways along this segment of length t (dir is a unit
        // vector): one division for both.
        const double inv_t2 = 1.0 / (hit->t * hit->t);
        Vertex& x = v.add();  // built in place; `last` may have moved, use `from`
        const Vertex& from = v[v.size() - 2];
        x.p = hit->position;
        x.n = hit->normal;
        x.wo = -dir;
        x.beta = beta;
        x.pdf_fwd = area_pdf_from_solid_angle(pdf_w, std::abs(dot(x.n, dir)), inv_t2);
        x.inv_pdf_fwd = 1.0 / x.pdf_fwd;
        x.set_sphere(hit->sphere);
        x.enclosing = lanes.enclosing_spheres(x.p, x.sphere);
        x.specular = surface.is_specular();
        x.q = q;
        if (!x.specular) {
            const double cos_x = dot(x.wo, x.n);
            if (reachable(camera, from))
                x.prev_rev = area_pdf_from_solid_angle(std::abs(cos_x) * kInvPi * q, std::abs(dot(from.n, dir)), inv_t2);
            x.n_side = cos_x > 0 ? x.n : -x.n;
            x.beta_f = beta * surface.reflectance * kInvPi;
            x.connectible = !is_black(x.beta_f);
        }
        if (kind == SubpathKind::Eye && v.size() >= max_vertices) return;

        if (!roulette_step(q, ctx.rng, beta)) return;
        const auto [u1, u2] = ctx.rng.uniform2();
        const double u3 = ctx.rng.uniform();
        const BsdfSample bs = sample_bsdf(surface, x.n, x.wo, u1, u2, u3, kind);
        if (!(bs.pdf_w > 0)) return;
        // The previous vertex's reverse pdf: for a specular surface its choice
        // probability, the same in both directions (src/core/material.h).
        Vertex& prev = v[v.size() - 2];
        prev.pdf_rev = x.specular ? reverse_area_pdf(camera, v.back(), prev, bs.pdf_w * q) : x.prev_rev;
        beta *= bs.weight;
        if (is_black(beta)) return;
        dir = bs.wi;
        pdf_w = bs.pdf_w * q;
    }
}

// Where a subpath goes on from its first vertex: direction, its pdf (solid
// angle) and the throughput, for extend_subpath (or the four lanes' loop).
struct SubpathStart {
    Vec3 dir;
    double pdf_w;
    Vec3 beta;
};

// ANCHOR: eye_subpath
// x0 on the lens, x_I in the pixel: the path tracer's camera ray (its throughput
// at x1 is the path tracer's weight), while the pdf of x1 uses the whole
// sensor's density (see the chapter).
SubpathStart start_eye_subpath(const BdptEngineContext& bc, const CameraRay& ray, SampleCounters& counters,
                               Subpath& v) {
    const Camera& camera = bc.camera;
    // Built in place: a copy would read it back with wide loads that wait for its
    // narrow stores (store forwarding fails).
    v.clear();
    Vertex& x0 = v.add();
    x0.p = ray.origin;
    if (!camera.is_pinhole()) ++counters.lens_samples;
    x0.n = camera.axis();
    x0.enclosing = bc.lens_enclosing ? *bc.lens_enclosing : bc.scene_lanes.enclosing_spheres(x0.p, -1);
    x0.role = VertexRole::Lens;
    x0.pdf_fwd = camera.lens_pdf_a();
    x0.inv_pdf_fwd = 1.0 / x0.pdf_fwd;
    x0.beta = Vec3(x0.inv_pdf_fwd);
    x0.n_side = camera.axis();
    x0.beta_f = x0.beta;
    x0.connectible = true;
    x0.mis = 1, x0.inner = 1;  // mis_partial_sums() at the first vertex
    Camera::Projection proj;
    proj.axial = dot(ray.dir, camera.axis());  // ray.dir is a unit vector: dist2 = 1
    return {ray.dir, camera.direction_pdf_w(proj, 1.0 / camera.sensor_area()), Vec3(ray.weight)};
}

void eye_subpath(const BdptEngineContext& bc, int px, int py, SampleContext& ctx, Subpath& v,
                 std::size_t max_vertices) {
    const CameraRay ray = sample_camera_ray(bc.camera, double(px), double(py), ctx.rng);
    const SubpathStart x = start_eye_subpath(bc, ray, ctx.counters, v);
    extend_subpath<SubpathKind::Eye>(bc.scene_lanes, bc.camera, ctx, v, x.dir, x.pdf_w, x.beta, max_vertices,
                                     [](auto&&...) {});
}
// ANCHOR_END: eye_subpath

// A light subpath segment that crossed the lens (strategy t = 0).
struct LensHit {
    Vec3 x0;
    Vec3 beta;         // throughput on arrival at the lens
    double pdf_light;  // p_A(x0) as the light subpath made it
    int from;          // index of the light vertex it left
};

// ANCHOR: light_subpath
// The light subpath's first vertex, from the lesson's start (start_light_subpath):
// y0 stored in place, the first direction handed on.
SubpathStart begin_light_subpath(const BdptEngineContext& bc, Rng& rng, Subpath& v,
                                 std::vector<LensHit>& lens_hits) {
    const Scene& scene = bc.scene;
    v.clear();
    lens_hits.clear();
    const LightSubpathStart start = start_light_subpath(scene, bc.lights, rng);
    const LightPoint& y = start.y0;
    Vertex& y0 = v.add();  // in place, as x0 in start_eye_subpath
    y0.p = y.p;
    y0.n = y.n;
    y0.set_sphere(y.sphere);
    const std::optional<std::uint64_t>& known = bc.light_enclosing[y.sphere];
    y0.enclosing = known ? *known : bc.scene_lanes.enclosing_spheres(y0.p, y0.sphere);
    y0.role = VertexRole::Light;
    y0.pdf_fwd = y.pdf_a;
    y0.inv_pdf_fwd = 1.0 / y0.pdf_fwd;
    y0.beta = Vec3(y0.inv_pdf_fwd);  // the light's "BSDF" is Le, applied at connection
    y0.n_side = y.n_emit;
    y0.beta_f = y0.beta * scene.spheres[y.sphere].emission;
    y0.connectible = !is_black(y0.beta_f);
    y0.mis = 1, y0.inner = 1;
    return {start.dir, start.pdf_w, start.throughput};
}

// The segment from the light subpath's last vertex along d, t_hit long, with
// throughput beta and pdf_w: if it crosses the lens, strategy t = 0.
void record_lens_crossing(const Camera& camera, const Subpath& v, std::vector<LensHit>& lens_hits,
                          const Vec3& d, double t_hit, const Vec3& beta, double pdf_w) {
    if (camera.is_pinhole()) return;
    const Vertex& from = v.back();
    if (const auto x0 = camera.intersect_lens(from.p, d, t_hit)) [[unlikely]]
        lens_hits.push_back({*x0, beta, to_area_pdf(pdf_w, from.p, *x0, camera.axis()),
                             static_cast<int>(v.size()) - 1});
}

void light_subpath(const BdptEngineContext& bc, SampleContext& ctx, Subpath& v,
                   std::vector<LensHit>& lens_hits, std::size_t max_vertices) {
    const SubpathStart y = begin_light_subpath(bc, ctx.rng, v, lens_hits);
    extend_subpath<SubpathKind::Light>(
        bc.scene_lanes, bc.camera, ctx, v, y.dir, y.pdf_w, y.beta, max_vertices,
        [&](const Vertex&, const Vec3& d, double t_hit, const Vec3& b, double pdf_w) {
            record_lens_crossing(bc.camera, v, lens_hits, d, t_hit, b, pdf_w);
        });
}
// ANCHOR_END: light_subpath

// ANCHOR: mis_partial_sums
// The ratio recurrence, cached. For a connection of y_{s-1} with x_{t-1}, the
// light side's share of the MIS denominator is
//   S_L(s) = a_{s-1} (v_{s-1} + a_{s-2} (v_{s-2} + a_{s-3} (v_{s-3} + ...)))
// with a_i = term(eye[i] / light[i]) the ratio that moves z_i from the light to
// the eye subpath, and v_i = 1 if strategy i is possible (no specular vertex at
// its connection), 0 if not. Only a_{s-1} depends on the connection: for a
// diffuse y_{s-1}, eye[s-2] is prev_rev, known in advance. So the rest,
// M[i] = v_i + a_{i-1} M[i-1] with M[0] = 1, is stored on vertex i once the
// subpath is built, and the bracket after a_{s-1} as `inner` (with prev_rev;
// for s = 0 or t = 0 side_sum computes it with that strategy's own pdf). The eye
// side is the same with the roles swapped. The weight is then 1 / (1 + S_L + S_E):
// O(1) per connection instead of O(k). (bdpt_row computes the same terms in the
// lanes, a vertex as soon as the one before it has its pdf_rev.)
template <Heuristic h>
double inner_sum(const Subpath& v, int i, double rev_before, bool last_possible) {
    double inner = last_possible ? 1.0 : 0.0;
    if (i >= 1) inner += heuristic_term(h, rev_before * v[i - 1].inv_pdf_fwd) * v[i - 1].mis;
    return inner;
}

template <Heuristic h>
void mis_partial_sums(Subpath& v) {
    for (int i = 0; i < static_cast<int>(v.size()); ++i) {
        Vertex& x = v[i];
        if (i == 0) {
            x.mis = 1.0;
        } else {
            const Vertex& prev = v[i - 1];
            const double possible = !prev.specular && !x.specular ? 1.0 : 0.0;
            x.mis = possible + heuristic_term(h, prev.pdf_rev * prev.inv_pdf_fwd) * prev.mis;
        }
        x.inner = inner_sum<h>(v, i, x.prev_rev, i == 0 || !v[i - 1].specular);
    }
}

// One side's share of the denominator, given the connection's own pdfs:
// rev_last = the other side's pdf of the connected vertex `last` (index i),
// rev_before = the other side's pdf of the vertex before it (i - 1).
template <Heuristic h>
double side_sum(const Subpath& v, int i, double rev_last, double rev_before, bool last_possible) {
    return heuristic_term(h, rev_last * v[i].inv_pdf_fwd) * inner_sum<h>(v, i, rev_before, last_possible);
}
// ANCHOR_END: mis_partial_sums

// heuristic_term() in each lane.
template <Heuristic h>
Lanes lane_heuristic_term(Lanes r) {
    if constexpr (h == Heuristic::Uniform) return select(r > 0, splat(1.0), splat(0.0));
    else if constexpr (h == Heuristic::Balance) return r;
    else return r * r;
}

// Four light vertices, one per lane, for the connection loops of connect_subpaths:
// the fields of Vertex they read.
struct LightGroup {
    LaneVec3 p, n_side, beta_f;
    Lanes q, inv_pdf_fwd, inner;
    Lanes sphere;  // the sphere each lies on, for the shadow rays
    LaneMask connectible;
    std::uint64_t enclosing;  // the spheres that hold all four (SceneLanes::enclosing_spheres)
};

// The largest component of v, NaN if any component is NaN.
double max_component_or_nan(const Vec3& v) {
    double m = v.x;
    for (double c : {v.y, v.z}) m = (c > m || c != c) ? c : m;
    return m;
}

// Light vertex i into lane i % 4 of groups[i / 4]. The lanes past the last vertex
// hold it again, unconnectible.
// onward[g]: the largest component of beta_f in group g and every later one (NaN if
// any is NaN): once its product with an eye vertex's is 0 in double, so is every
// connection of that eye vertex with these light vertices. (Beside the groups, not
// in them: a LightGroup is 416 bytes of registers, and a double more would pad it to
// 448, which every connection loop reads.)
void fill_light_groups(const Subpath& light, LightGroup* groups, double* onward_max = nullptr) {
    const int n = static_cast<int>(light.size());
    for (int g = 0; 4 * g < n; ++g) {
        LightGroup& lg = groups[g];
        lg.connectible = LaneMask{};
        lg.enclosing = ~std::uint64_t(0);
        for (int k = 0; k < 4; ++k) {  // always four: a loop as long as the group would end at random
            const bool past_end = 4 * g + k >= n;
            const Vertex& y = light[past_end ? n - 1 : 4 * g + k];
            lg.p.x[k] = y.p.x, lg.p.y[k] = y.p.y, lg.p.z[k] = y.p.z;
            lg.n_side.x[k] = y.n_side.x, lg.n_side.y[k] = y.n_side.y, lg.n_side.z[k] = y.n_side.z;
            lg.beta_f.x[k] = y.beta_f.x, lg.beta_f.y[k] = y.beta_f.y, lg.beta_f.z[k] = y.beta_f.z;
            lg.q[k] = y.q, lg.inv_pdf_fwd[k] = y.inv_pdf_fwd, lg.inner[k] = y.inner;
            lg.sphere[k] = y.sphere_row, lg.enclosing &= y.enclosing;
            lg.connectible[k] = y.connectible && !past_end ? -1 : 0;
        }
    }
    if (!onward_max) return;
    double onward = 0;
    for (int g = (n + 3) / 4 - 1; g >= 0; --g) {
        for (int k = 0; k < 4 && 4 * g + k < n; ++k) {
            const double m = max_component_or_nan(light[4 * g + k].beta_f);
            onward = (m > onward || m != m) ? m : onward;
        }
        onward_max[g] = onward;
    }
}

// ANCHOR: connection_geometry
// What both connection loops of connect_subpaths compute of the segments d = x.p - y.p
// from one eye vertex x to four light vertices y, from |d| cos at each end, with one
// division and no sqrt: G = cos_y cos_x / |d|^2, and the area pdf with which a
// diffuse end (or the light) makes the other end: its direction pdf q cos / pi
// moved to the other end's area (area_pdf_from_solid_angle with both cosines
// times |d|, so 1 / |d|^4 is left over), which is G q / pi either way.
struct ConnectionGeometry {
    Lanes cos_y_dist, cos_x_dist, inv_dist4, g;
    ConnectionGeometry(const LaneVec3& d, Lanes cos_y_dist_, Lanes cos_x_dist_)
        : cos_y_dist(cos_y_dist_), cos_x_dist(cos_x_dist_) {
        const Lanes inv_dist2 = 1.0 / dot(d, d);
        inv_dist4 = inv_dist2 * inv_dist2;
        g = cos_y_dist * cos_x_dist * inv_dist4;
    }
    template <class Q>  // one q (the eye vertex's) or four (the light vertices')
    Lanes cosine_area_pdf(Q q) const {
        return area_pdf_from_solid_angle(q * kInvPi * cos_y_dist, cos_x_dist, inv_dist4);
    }
};

// The MIS weights of connecting the light vertices y with x, given their area pdfs
// as the other side would make them; the vertices before them are in `inner`
// (mis_partial_sums).
template <Heuristic h>
Lanes connection_weight(const LightGroup& y, Lanes pdf_y, const Vertex& x, Lanes pdf_x) {
    return 1.0 / (1.0 + lane_heuristic_term<h>(pdf_y * y.inv_pdf_fwd) * y.inner +
                  lane_heuristic_term<h>(pdf_x * x.inv_pdf_fwd) * x.inner);
}
// ANCHOR_END: connection_geometry

// Per-thread scratch space, reused from sample to sample.
struct Scratch {
    std::vector<LightGroup> light_groups;
    std::vector<double> beta_f_max_onward;  // per light group (fill_light_groups)
    Subpath eye, light;
    std::vector<LensHit> lens_hits;
};
Scratch& scratch() {
    thread_local Scratch per_thread;
    return per_thread;
}

// For BdptSettings::inspect: the path as geometry, and its pdfs from scratch.
void inspect(const BdptEngineContext& bc, int s, int t, const Subpath& light,
             const Subpath& eye, const PathPoint* lens, const Vec3& c, double w) {
    ConnectionRecord r;
    r.strategy = {s, t};
    r.status = ConnectionStatus::Contributes;
    for (int i = 0; i < s - (lens ? 1 : 0); ++i) r.path.push_back(light[i].point());
    if (lens) r.path.push_back(*lens);
    for (int j = t - 1; j >= 0; --j) r.path.push_back(eye[j].point());
    r.path[0].role = VertexRole::Light;  // for s = 0, the eye subpath's last vertex
    r.pdfs = path_pdfs(bc.scene, bc.camera, bc.lights, r.path);
    r.contribution = c;
    r.weight = w;
    bc.settings.inspect(r);
}

}  // namespace

// ---------------------------------------------------------------------------
// Connections (lecture Part 6)

namespace {
// ContributionSink::add() of contributions to the pixel's own value, in the lanes
// set in `lanes`: accept_contribution() (core/film.h) in each, what it refuses
// counted, the rest added to `own` lane by lane.
void add_own(LaneVec3& own, const LaneVec3& weighted, LaneMask lanes, SampleCounters& counters) {
    const LaneMask finite = (lane_abs(weighted.x) < INFINITY) & (lane_abs(weighted.y) < INFINITY) &
                            (lane_abs(weighted.z) < INFINITY);
    const LaneMask negative = finite & ((weighted.x < 0) | (weighted.y < 0) | (weighted.z < 0));
    if (lane_bits(lanes & ~(finite & ~negative))) [[unlikely]] {
        counters.non_finite += std::popcount(lane_bits(lanes & ~finite));
        counters.negative += std::popcount(lane_bits(lanes & negative));
    }
    const LaneMask accepted = lanes & finite & ~negative;
    own.x += select(accepted, weighted.x, splat(0.0));
    own.y += select(accepted, weighted.y, splat(0.0));
    own.z += select(accepted, weighted.z, splat(0.0));
}
Vec3 horizontal_sum(const LaneVec3& v) {
    return {(v.x[0] + v.x[1]) + (v.x[2] + v.x[3]), (v.y[0] + v.y[1]) + (v.y[2] + v.y[3]),
            (v.z[0] + v.z[1]) + (v.z[2] + v.z[3])};
}

template <Heuristic h>
Vec3 connect_subpaths(const BdptEngineContext& bc, int px, int py, SampleContext& ctx, Subpath& eye,
                      Subpath& light, const std::vector<LensHit>& lens_hits);

template <Heuristic h>
Vec3 bdpt_sample(const BdptEngineContext& bc, int px, int py, SampleContext& ctx) {
    Scratch& sc = scratch();
    eye_subpath(bc, px, py, ctx, sc.eye, max_eye_vertices(bc.scene));
    if (bc.lights.empty()) return {};
    light_subpath(bc, ctx, sc.light, sc.lens_hits, max_light_vertices(bc.scene));
    mis_partial_sums<h>(sc.eye);
    mis_partial_sums<h>(sc.light);
    return connect_subpaths<h>(bc, px, py, ctx, sc.eye, sc.light, sc.lens_hits);
}

// Every connection of one sample's subpaths (the heuristic as a template
// parameter, so that its terms compile to r, r^2 or [r > 0]).
template <Heuristic h>
Vec3 connect_subpaths(const BdptEngineContext& bc, int px, int py, SampleContext& ctx, Subpath& eye,
                      Subpath& light, const std::vector<LensHit>& lens_hits) {
    const Scene& scene = bc.scene;
    const Camera& camera = bc.camera;
    const int max_length = scene.render.max_path_length;  // 0: none
    Scratch& sc = scratch();

    ContributionSink sink{bc.lesson, ctx, std::size_t(py) * camera.width() + px, {}, 1.0 / camera.pixel_count()};
    const int n_eye = static_cast<int>(eye.size());
    const int n_light = static_cast<int>(light.size());
    const double sensor_pdf_a = 1.0 / camera.sensor_area();

    // ANCHOR: strategy_s0
    // s = 0: the eye subpath itself reaches a light (from its emitting side).
    // Its other strategies all lie on the "eye side" of the recurrence.
    for (int t = 2; t <= n_eye; ++t) {
        const Vertex& x = eye[t - 1];
        const Sphere& e = scene.spheres[x.sphere];
        if (!e.is_emitter()) continue;
        const Vec3 c = x.beta * emitted_radiance(e, x.n, x.wo);
        if (is_black(c)) continue;
        // As the light would make them: x as y0, and the vertex before it.
        const double pdf_x = bc.lights.position_pdf_a(x.sphere);
        const Vertex& prev = eye[t - 2];
        const double pdf_prev =
            reverse_area_pdf(camera, x, prev, cosine_hemisphere_pdf_w(dot(x.wo, emitting_normal(e, x.n))));
        const double w = 1.0 / (1.0 + side_sum<h>(eye, t - 1, pdf_x, pdf_prev, !prev.specular));
        if (bc.settings.inspect) [[unlikely]] inspect(bc, 0, t, light, eye, nullptr, c, w);
        sink.add({0, t}, c, w, false, px, py);
    }
    // ANCHOR_END: strategy_s0

    // ANCHOR: strategy_t0
    // t = 0: the light subpath crossed the lens (strategy s = from + 2); all its
    // other strategies lie on the "light side".
    for (const LensHit& hit : lens_hits) {
        const int s = hit.from + 2;
        if (longer_than_allowed(scene, {s, 0})) continue;
        const Vertex& y = light[hit.from];
        const auto proj = camera.project(hit.x0, y.p);
        if (!proj) continue;
        const Vec3 c = hit.beta * camera.importance(*proj);
        if (is_black(c)) continue;
        // The eye's pdfs: the lens point, and y as the lens would make it.
        const double pdf_y = to_area_pdf(camera.direction_pdf_w(*proj, sensor_pdf_a), hit.x0, y.p, y.n);
        const double a_lens = heuristic_term(h, camera.lens_pdf_a() / hit.pdf_light);
        const double possible = !y.specular ? 1.0 : 0.0;
        const double w = 1.0 / (1.0 + a_lens * (possible + heuristic_term(h, pdf_y / y.pdf_fwd) * y.mis));
        if (bc.settings.inspect) [[unlikely]] {
            const PathPoint lens{hit.x0, camera.axis(), -1, VertexRole::Lens};
            inspect(bc, s, 0, light, eye, &lens, c, w);
        }
        sink.add({s, 0}, c, w, true, proj->px, proj->py);
    }
    // ANCHOR_END: strategy_t0

    // ANCHOR: strategy_connect
    // s >= 1, t >= 1: connect light vertex y = y_{s-1} with eye vertex x = x_{t-1},
    // four light vertices at once, one per lane (LightGroup). t = 1, x the lens: W'
    // instead of a BSDF, onto whichever pixel y images. The four connections'
    // contributions and weights first, then their shadow rays, together
    // (SceneLanes::visible_from), then what the visible ones add.
    const int n_groups = (n_light + 3) / 4;
    if (sc.light_groups.size() < std::size_t(n_groups)) [[unlikely]] {
        sc.light_groups.resize(2 * n_groups);
        sc.beta_f_max_onward.resize(2 * n_groups);
    }
    LightGroup* const groups = sc.light_groups.data();
    double* const onward_max = sc.beta_f_max_onward.data();
    // The exact-zero stop pays only for long light subpaths (a few groups cost less
    // to loop over than to search).
    constexpr int kGroupsWorthSearching = 16;
    const bool search_zeros = n_groups > kGroupsWorthSearching;
    fill_light_groups(light, groups, search_zeros ? onward_max : nullptr);
    // The connections of group g with x that add something (bit k of `adds`: s =
    // 4 g + k + 1): their shadow rays, then what the visible ones add, c w. Splats
    // (t = 1) and, when a connection must be seen on its own (inspect, per-strategy
    // buffers), every one, go through the sink one by one; the rest to the pixel's
    // own value in the lanes (add_own), summed at the end.
    const bool each_connection = bc.settings.inspect || ctx.slots;
    LaneVec3 own{};
    auto add = [&](LaneMask adds, int g, int t, const LaneVec3& c, Lanes w, const Vertex& x,
                   const CameraLanes::Projection* proj) {
        const std::uint64_t adding = lane_bits(adds);
        if (!adding) return;
        const int n = std::popcount(adding);
        ctx.counters.rays += n;
        ctx.counters.shadow_rays += n;
        const LightGroup& y = groups[g];
        const LaneMask visible =
            adds & bc.scene_lanes.visible_from(y.p, y.sphere, x.p, x.sphere_row, y.enclosing & x.enclosing);
        if (proj || each_connection) {
            for (int k : lanes_in(visible)) {
                const int s = 4 * g + k + 1;
                const Vec3 ck = lane(c, k);
                if (bc.settings.inspect) [[unlikely]] inspect(bc, s, t, light, eye, nullptr, ck, w[k]);
                sink.add({s, t}, ck, w[k], proj != nullptr, proj ? int(proj->px[k]) : px,
                         proj ? int(proj->py[k]) : py);
            }
            return;
        }
        add_own(own, c * w, visible, ctx.counters);
    };
    // The groups of light vertices y_0 .. y_{s_end - 1}: a lane past s_end is off.
    // Without a length limit s_end is the subpath's end, past which no lane is
    // connectible (fill_light_groups): nothing to mask.
    auto in_range = [&](int g, int s_end) {
        return max_length > 0 ? LaneMask(Lanes{0, 1, 2, 3} < double(s_end - 4 * g)) : ~LaneMask{};
    };
    // A contribution starts with y.beta_f times x.beta_f: from the first group where
    // that is 0 in every component of every later light vertex on (onward_max never
    // grows with g: a binary search finds it), the eye vertex's loop has nothing but
    // exact zeros left. (x's largest component only when searching.)
    auto zero_from = [&](const Vertex& x) {
        if (!search_zeros) return n_groups;
        const double x_max = max_component_or_nan(x.beta_f);
        return int(std::partition_point(onward_max, onward_max + n_groups,
                                        [&](double y_max) { return !(y_max * x_max == 0); }) -
                   onward_max);
    };
    const Vertex& lens = eye[0];
    const int s_end_lens = max_length > 0 ? std::min(n_light, max_length) : n_light;
    const int g_end_lens = zero_from(lens);
    for (int g = 0; 4 * g < s_end_lens && g < g_end_lens; ++g) {
        const LightGroup& y = groups[g];
        const LaneVec3 d = lens.p - y.p;
        // Both ends must face each other on their connectible sides:
        // |d| cos at y and at the lens.
        const Lanes cos_y_dist = dot(d, y.n_side);
        const LaneMask facing = y.connectible & in_range(g, s_end_lens) & (cos_y_dist > 0);
        if (!lane_bits(facing)) continue;
        const CameraLanes::Projection proj = CameraLanes::project(camera, lens.p, y.p);
        const ConnectionGeometry geo(d, cos_y_dist, -dot(d, lens.n_side));  // > 0 at the lens once projected
        const Lanes g_w = geo.g * CameraLanes::importance(camera, proj);
        const LaneVec3 c{y.beta_f.x * lens.beta_f.x * g_w, y.beta_f.y * lens.beta_f.y * g_w,
                         y.beta_f.z * lens.beta_f.z * g_w};
        // MIS: y as the lens would make it (the sensor's direction pdf moved to y's
        // area, CameraLanes::area_pdf), the lens point as y would (a pinhole: never).
        const Lanes pdf_y = CameraLanes::area_pdf(camera, proj, sensor_pdf_a, cos_y_dist);
        const Lanes pdf_x = reachable(camera, lens) ? geo.cosine_area_pdf(y.q) : splat(0.0);
        add(facing & proj.on_sensor & ~is_black(c), g, 1, c, connection_weight<h>(y, pdf_y, lens, pdf_x),
            lens, &proj);
    }
    // t >= 2: x a diffuse surface, f = rho / pi at both ends (or Le at y0), both
    // direction pdfs the cosine's.
    for (int t = 2; t <= n_eye; ++t) {
        const Vertex& x = eye[t - 1];
        if (!x.connectible) continue;  // specular or black
        const int s_end = max_length > 0 ? std::min(n_light, max_length - t + 1) : n_light;
        const int g_end = zero_from(x);
        for (int g = 0; 4 * g < s_end && g < g_end; ++g) {
            const LightGroup& y = groups[g];
            const LaneVec3 d = x.p - y.p;
            const Lanes cos_y_dist = dot(d, y.n_side), cos_x_dist = -dot(d, x.n_side);
            const LaneMask facing = y.connectible & in_range(g, s_end) & (cos_y_dist > 0) & (cos_x_dist > 0);
            if (!lane_bits(facing)) continue;
            const ConnectionGeometry geo(d, cos_y_dist, cos_x_dist);
            const LaneVec3 c{y.beta_f.x * x.beta_f.x * geo.g, y.beta_f.y * x.beta_f.y * geo.g,
                             y.beta_f.z * x.beta_f.z * geo.g};
            const Lanes pdf_y = geo.cosine_area_pdf(x.q);  // the eye side makes y
            const Lanes pdf_x = geo.cosine_area_pdf(y.q);  // the light side makes x
            add(facing & ~is_black(c), g, t, c, connection_weight<h>(y, pdf_y, x, pdf_x), x, nullptr);
        }
    }
    sink.own_value += horizontal_sum(own);
    // ANCHOR_END: strategy_connect
    return sink.own_value;
}
}  // namespace

// ---------------------------------------------------------------------------
// Four samples in flight (chapter "bdpt", section "Four samples in flight")

namespace {

// One lane's sample: its subpaths so far, and which of them the lane is tracing.
struct LaneSample {
    Subpath eye, light;
    std::vector<LensHit> lens_hits;
    int px = -1;
};

// ANCHOR: bdpt_row
// A row's samples, four at a time: lane k traces one sample's eye subpath, then,
// from where its stream stands, its light subpath, as bdpt_sample() does; each
// step intersects the four lanes' rays at once (SceneLanes::nearest_hits) and builds
// their vertices lane by lane in the registers, with extend_subpath()'s
// arithmetic, so that every vertex has the same bits. A sample whose light
// subpath has ended is connected (connect_subpaths, one sample at a time) and
// its lane takes the next pixel. Its splats wait in its pixel's buffer, so that
// they join the row's in pixel order, as one sample at a time adds them (sums in
// another order would round differently).
template <Heuristic h>
void bdpt_row(const BdptEngineContext& bc, RowContext& row, Vec3* out) {
    const Scene& scene = bc.scene;
    const Camera& camera = bc.camera;
    if (bc.lights.empty()) {  // bdpt_sample() returns after the eye subpath
        SampleContext ctx{Rng(0), row.counters, row.splats, row.thread, row.slots};
        for (int px = 0; px < row.width; ++px) {
            ctx.rng = row.pixel_rng(px);
            out[px] = bdpt_sample<h>(bc, px, row.py, ctx);
        }
        return;
    }
    thread_local std::vector<SplatBuffer> pixel_splats;
    if (pixel_splats.size() < std::size_t(row.width)) pixel_splats.resize(row.width);
    const std::vector<SurfaceRow> rows = surface_rows(scene);
    const bool roulette = scene.render.russian_roulette;
    const std::size_t eye_max = max_eye_vertices(scene), light_max = max_light_vertices(scene);
    thread_local LaneSample samples[4];

    // Each lane's subpath: the last vertex's point, sphere and normal, whether a
    // path may end on it (reachable), the direction on, its pdf, the throughput.
    LaneVec3 origin{}, last_n{}, dir{}, beta{};
    Lanes from{}, pdf_w{};
    // The last vertex's share of the MIS recurrence, 1 / its pdf_fwd, whether specular.
    Lanes last_mis{}, last_inv_pdf_fwd{};
    LaneMask last_specular{};
    LaneMask last_reachable{}, active{}, light_phase{};  // light_phase: tracing the light subpath
    Subpath* path[4];                         // the subpath each lane is tracing
    const bool limited = scene.render.max_path_length > 0;
    LaneRng rng{};
    int next_pixel = 0, in_flight = 0;
    auto begin = [&](int k, const SubpathStart& st, const Subpath& v, const Rng& stream) {
        const Vertex& x = v.back();
        set_lane(origin, k, x.p), set_lane(last_n, k, x.n), set_lane(from, k, x.sphere);
        last_reachable = select_mask(lane_mask(k), LaneMask{} - reachable(camera, x), last_reachable);
        set_lane(dir, k, st.dir), set_lane(pdf_w, k, st.pdf_w), set_lane(beta, k, st.beta);
        set_lane(last_mis, k, x.mis), set_lane(last_inv_pdf_fwd, k, x.inv_pdf_fwd);
        last_specular = select_mask(lane_mask(k), LaneMask{} - x.specular, last_specular);
        set_lane_stream(rng, k, stream);
    };
    // Camera rays are made four pixels at a time, as the path tracer's, then handed
    // out one by one to the lanes that take a new pixel.
    RowCameraRays cameras(camera, row);
    auto start = [&](int k) {  // the next pixel's eye subpath in lane k
        LaneSample& ls = samples[k];
        if (next_pixel == row.width) {
            ls.px = -1;
            active &= ~lane_mask(k);
            return;
        }
        ls.px = next_pixel++;
        light_phase &= ~lane_mask(k);
        path[k] = &ls.eye;
        const auto [ray, stream] = cameras.next(ls.px);
        begin(k, start_eye_subpath(bc, ray, row.counters, ls.eye), ls.eye, stream);
        active |= lane_mask(k);
        ++in_flight;
    };
    auto subpath_ended = [&](int k) {  // the light subpath next, or the connections
        LaneSample& ls = samples[k];
        if (!light_phase[k]) {
            light_phase |= lane_mask(k);
            path[k] = &ls.light;
            Rng stream = lane_rng_stream(rng, k);
            begin(k, begin_light_subpath(bc, stream, ls.light, ls.lens_hits), ls.light, stream);
            return;
        }
        SplatBuffer& splats = pixel_splats[ls.px];
        splats.clear();
        SampleContext ctx{Rng(0), row.counters, splats, row.thread, row.slots};  // no draws
        out[ls.px] = connect_subpaths<h>(bc, ls.px, row.py, ctx, ls.eye, ls.light, ls.lens_hits);
        --in_flight;
        start(k);
    };
    for (int k = 0; k < 4; ++k) start(k);

    while (in_flight > 0) {
        row.counters.rays += in_flight;
        Lanes t, sphere;
        bc.scene_lanes.nearest_hits(origin, dir, from, t, sphere);
        LaneMask ended = (sphere < 0) | ~active;
        if (!camera.is_pinhole()) {  // t = 0: light subpath segments that cross the lens
            const Lanes t_max = select(sphere < 0, splat(INFINITY), t);
            for (int k : lanes_in(active & light_phase & CameraLanes::crosses_lens(camera, origin, dir, t_max)))
                record_lens_crossing(camera, samples[k].light, samples[k].lens_hits, lane(dir, k), t_max[k],
                                     lane(beta, k), pdf_w[k]);
        }
        if (limited)
            for (int k : lanes_in(active))
                if (path[k]->size() >= (light_phase[k] ? light_max : eye_max)) ended |= lane_mask(k);
        sphere = select(sphere < 0, splat(0.0), sphere);  // a row to read, unused
        int sphere_of[4];
        for (int k = 0; k < 4; ++k) sphere_of[k] = static_cast<int>(sphere[k]);
        Lanes geometry[4], surface[4], rho[4];
        read_rows(rows, sphere_of, 0, geometry);  // cx, cy, cz, radius
        read_rows(rows, sphere_of, 4, surface);   // inv_r, q, emits, specular
        read_rows(rows, sphere_of, 12, rho);      // reflectance
        const auto [position, n] = lane_make_hit(origin, dir, t, geometry, surface[0], ended);

        // The new vertex x, as extend_subpath() makes it.
        const Lanes q = roulette ? surface[1] : splat(1.0);
        const LaneMask specular = surface[3] > 0;
        const LaneVec3 wo = negate(dir);
        const Lanes inv_t2 = 1.0 / (t * t);
        const Lanes pdf_fwd = area_pdf_from_solid_angle(pdf_w, lane_abs(dot(n, dir)), inv_t2);
        const Lanes inv_pdf_fwd = 1.0 / pdf_fwd;
        const LaneBits enclosing = bc.scene_lanes.enclosing_spheres(position, sphere);
        const Lanes cos_x = dot(wo, n);
        const Lanes prev_rev =
            select(last_reachable,
                   area_pdf_from_solid_angle(lane_abs(cos_x) * kInvPi * q, lane_abs(dot(last_n, dir)), inv_t2),
                   splat(0.0));
        const LaneVec3 n_side = select3(cos_x > 0, n, negate(n));
        const LaneVec3 beta_f{beta.x * rho[0] * kInvPi, beta.y * rho[1] * kInvPi, beta.z * rho[2] * kInvPi};
        const LaneMask connectible = ~specular & ~is_black(beta_f);
        // A specular vertex keeps its defaults of what only connections read.
        const Lanes kept_prev_rev = select(specular, splat(0.0), prev_rev);
        const LaneVec3 kept_n_side = select3(specular, LaneVec3{}, n_side);
        const LaneVec3 kept_beta_f = select3(specular, LaneVec3{}, beta_f);
        // Every lane that has not ended adds x. The eye subpath ends at x if it is long
        // enough (x is added all the same).
        const LaneMask adds = ~ended;
        if (limited)
            for (int k : lanes_in(adds & ~light_phase))
                if (samples[k].eye.size() + 1 >= eye_max) ended |= lane_mask(k);

        // Russian roulette, then the next direction: diffuse in every lane, mirror
        // and glass one lane at a time.
        ended |= uniform_where(rng, ~ended) >= q;
        const LaneMask going = ~ended;
        const auto [u1, u2] = uniform2_where(rng, going);
        const LazyUniform u3 = lazy_uniform_where(rng, going);  // read by the specular lanes only
        const LaneVec3 local = sample_cosine_hemisphere(u1, u2);
        LaneVec3 wi = to_world_around(n_side, local);
        Lanes bs_pdf = select(local.z > 0, local.z / kPi, splat(0.0));
        LaneVec3 weight{rho[0], rho[1], rho[2]};
        // The previous vertex's reverse pdf, once x has sampled a direction: for a
        // diffuse x prev_rev, for a specular x its choice probability moved to the
        // previous vertex (as extend_subpath()); 0 where x samples none.
        Lanes last_pdf_rev = prev_rev;
        for (int k : lanes_in(going & specular)) {
            const BsdfSample bs = sample_bsdf(scene.spheres[sphere_of[k]], lane(n, k), lane(wo, k), u1[k], u2[k], u3[k],
                                              light_phase[k] ? SubpathKind::Light : SubpathKind::Eye);
            set_lane(wi, k, bs.wi), set_lane(weight, k, bs.weight), set_lane(bs_pdf, k, bs.pdf_w);
            Vertex at;
            at.p = lane(position, k);
            last_pdf_rev[k] = reverse_area_pdf(camera, at, path[k]->back(), bs.pdf_w * q[k]);
        }
        ended |= ~(bs_pdf > 0);
        last_pdf_rev = select(going & (bs_pdf > 0), last_pdf_rev, splat(0.0));
        // x's share of the MIS recurrence (mis_partial_sums), now that the vertex
        // before it has its reverse pdf.
        const Lanes x_mis = select(last_specular | specular, splat(0.0), splat(1.0)) +
                            lane_heuristic_term<h>(last_pdf_rev * last_inv_pdf_fwd) * last_mis;
        const Lanes x_inner = select(last_specular, splat(0.0), splat(1.0)) +
                              lane_heuristic_term<h>(kept_prev_rev * last_inv_pdf_fwd) * last_mis;

        // Each lane's vertex as Vertex's six rows (the lanes transposed), then the rest.
        Lanes vertex_rows[6][4];
        transpose(position.x, position.y, position.z, sphere, vertex_rows[0]);  // p, sphere_row
        transpose(n.x, n.y, n.z, pdf_fwd, vertex_rows[1]);
        transpose(wo.x, wo.y, wo.z, inv_pdf_fwd, vertex_rows[2]);
        transpose(beta.x, beta.y, beta.z, q, vertex_rows[3]);
        transpose(kept_n_side.x, kept_n_side.y, kept_n_side.z, kept_prev_rev, vertex_rows[4]);
        transpose(kept_beta_f.x, kept_beta_f.y, kept_beta_f.z, splat(0.0), vertex_rows[5]);  // pdf_rev: 0
        for (int k : lanes_in(adds)) {
            Subpath& v = *path[k];
            Vertex& x = v.add_for_overwrite();
            char* const at = reinterpret_cast<char*>(&x);  // the rows, by their offsets
            std::memcpy(at + offsetof(Vertex, p), &vertex_rows[0][k], sizeof(Lanes));
            std::memcpy(at + offsetof(Vertex, n), &vertex_rows[1][k], sizeof(Lanes));
            std::memcpy(at + offsetof(Vertex, wo), &vertex_rows[2][k], sizeof(Lanes));
            std::memcpy(at + offsetof(Vertex, beta), &vertex_rows[3][k], sizeof(Lanes));
            std::memcpy(at + offsetof(Vertex, n_side), &vertex_rows[4][k], sizeof(Lanes));
            std::memcpy(at + offsetof(Vertex, beta_f), &vertex_rows[5][k], sizeof(Lanes));
            x.mis = x_mis[k], x.inner = x_inner[k];
            x.sphere = sphere_of[k];
            x.enclosing = enclosing[k];
            x.role = VertexRole::Surface;
            x.specular = specular[k];
            x.connectible = connectible[k];
            v[v.size() - 2].pdf_rev = last_pdf_rev[k];
        }
        const Lanes inv_q = 1.0 / q;  // roulette_step()'s division, then the BSDF's weight
        beta = {beta.x * inv_q * weight.x, beta.y * inv_q * weight.y, beta.z * inv_q * weight.z};
        ended |= is_black(beta);
        origin = position, last_n = n, from = sphere, dir = wi, pdf_w = bs_pdf * q;
        last_reachable = ~LaneMask{};
        last_mis = x_mis, last_inv_pdf_fwd = inv_pdf_fwd, last_specular = specular;

        for (int k : lanes_in(ended & active)) subpath_ended(k);
    }
    for (int px = 0; px < row.width; ++px) row.splats.append(pixel_splats[px]);
}
// ANCHOR_END: bdpt_row

}  // namespace

namespace {
// f(constant<h>) with the settings' heuristic h as a compile-time constant.
template <class F>
decltype(auto) with_heuristic(Heuristic h, F&& f) {
    switch (h) {
    case Heuristic::Power: return f(std::integral_constant<Heuristic, Heuristic::Power>{});
    case Heuristic::Balance: return f(std::integral_constant<Heuristic, Heuristic::Balance>{});
    case Heuristic::Uniform: return f(std::integral_constant<Heuristic, Heuristic::Uniform>{});
    case Heuristic::Maximum: break;
    }
    throw std::invalid_argument("BDPT: the maximum heuristic has no ratio form; use power, balance or uniform");
}
}  // namespace

Vec3 bdpt_pixel(const BdptEngineContext& bc, int px, int py, SampleContext& ctx) {
    return with_heuristic(bc.settings.heuristic, [&](auto h) { return bdpt_sample<h()>(bc, px, py, ctx); });
}

void bdpt_pixels_of_row(const BdptEngineContext& bc, RowContext& row, Vec3* out) {
    with_heuristic(bc.settings.heuristic, [&](auto h) { bdpt_row<h()>(bc, row, out); });
}

BdptEngineContext::BdptEngineContext(const BdptContext& l)
    : lesson(l), scene(l.scene), camera(l.camera), lights(l.lights), settings(l.settings), scene_lanes(scene),
      lens_enclosing(scene_lanes.enclosing_ball(camera.lens_center(), camera.lens_radius(), -1)),
      light_enclosing(scene.spheres.size()) {
    for (int i : scene.emitters)
        light_enclosing[i] = scene_lanes.enclosing_ball(scene.spheres[i].center, scene.spheres[i].radius, i);
}

PixelEstimator bdpt_engine_estimator(const BdptContext& lesson) {
    auto bc = std::make_shared<const BdptEngineContext>(lesson);
    return PixelEstimator([bc](int px, int py, SampleContext& ctx) { return bdpt_pixel(*bc, px, py, ctx); },
                          [bc](RowContext& row, Vec3* out) { bdpt_pixels_of_row(*bc, row, out); });
}

}  // namespace edubpt
