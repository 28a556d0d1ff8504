// build/chapters/engine (chapter "Making it fast"): each technique of the engine
// timed against the code it replaces, in one run, on one thread, the two forms
// in turns (before, after; the next round after, before), so that both see the
// same moments of a shared machine. Every kernel does the same work both ways
// (the same rows, rays, segments, connections, values, splats), and the facts
// at the end check that both ways give the same numbers.
//
//   build/chapters/engine [--rounds N] [--seconds S] [--scene FILE]
//
// Output, one line each (tools/excerpts.py's kernel_table reads them,
// tests/test_engine_figures.cpp parses every one):
//   machine: CPU, one thread
//   settings: N rounds, S s per form and round, scene FILE at WxH
//   kernel: NAME | BEFORE | AFTER | ns per ITEM | before B | after A | speedup R (LOW-HIGH)
//   fact: NAME = VALUE | what it is
// B and A are the medians over the rounds of the CPU time per item (ns); R is the
// median over the rounds of B / A in that round, LOW and HIGH its range.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bdpt/bdpt.h"
#include "camera/camera.h"
#include "core/render_loop.h"
#include "core/sampling.h"
#include "core/scene_file.h"
#include "engine/bdpt_engine.h"
#include "engine/four_paths.h"
#include "engine/lane_sampling.h"
#include "path_tracing/path_tracer.h"

using namespace edubpt;

namespace {

constexpr const char* kName = "build/chapters/engine";

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// What the kernels compute goes here, so that the compiler cannot leave it out.
volatile double g_sink = 0;

// One technique: its form before and after, each a batch of work that returns
// how many items (paths, samples, rays, ...) it did. start() puts both forms
// back at the same first item, before each form's turn in a round.
struct Kernel {
    std::string name, before, after, unit;
    std::function<std::size_t()> run_before, run_after;
    std::function<void()> start = [] {};
};

// CPU ns per item of `batch`, run for at least `seconds` (and once untimed first).
double time_form(const Kernel& k, const std::function<std::size_t()>& batch, double seconds) {
    k.start();
    batch();  // warm the caches
    k.start();
    std::size_t items = 0;
    const double t0 = thread_cpu_seconds();
    double t = 0;
    do {
        items += batch();
        t = thread_cpu_seconds() - t0;
    } while (t < seconds);
    return 1e9 * t / double(items);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The rows the row kernels render, in an order that spreads them over the image
// (7919 is prime, so every row comes once in `height`).
int spread_row(std::size_t i, int height) { return int((i * 7919) % std::size_t(height)); }

// Points on the scene's surfaces with the direction that reached them: the ends of
// rays from random points in the room (the box around the small spheres and the
// lens, as bare_ray_rate's) in random directions.
struct SurfacePoint {
    Vec3 p, n, incoming;
    int sphere;
};
std::vector<SurfacePoint> surface_points(const Scene& scene, const Camera& camera, std::size_t n, Rng& rng) {
    Vec3 lo = camera.lens_center(), hi = lo;
    for (const Sphere& s : scene.spheres) {
        if (s.radius > 1e3) continue;  // the walls
        lo = glm::min(lo, s.center - Vec3(s.radius));
        hi = glm::max(hi, s.center + Vec3(s.radius));
    }
    std::vector<SurfacePoint> points;
    while (points.size() < n) {
        const Vec3 o{lo.x + (hi.x - lo.x) * rng.uniform(), lo.y + (hi.y - lo.y) * rng.uniform(),
                     lo.z + (hi.z - lo.z) * rng.uniform()};
        const auto [u1, u2] = rng.uniform2();
        const Vec3 d = sample_uniform_sphere(u1, u2);
        if (const auto hit = scene.intersect(o, d, -1)) points.push_back({hit->position, hit->normal, d, hit->sphere});
    }
    return points;
}

struct Options {
    int rounds = 5;
    double seconds = 0.2;
    std::string scene = "scenes/cornell.toml";
};

[[noreturn]] void usage_error(const std::string& what) {
    std::fprintf(stderr, "%s: %s (see --help)\n", kName, what.c_str());
    std::exit(2);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::printf(
                "%s [--rounds N] [--seconds S] [--scene FILE]\n"
                "Times each technique of the engine (chapter 11, Making it fast) against the code it\n"
                "replaces, on one thread, the two forms in turns, and prints one line per kernel:\n"
                "the median CPU time per item of each form over the rounds and the median of their\n"
                "ratio (before / after) with its range; then facts that check both forms agree.\n"
                "  --rounds N    rounds of both forms (default 5)\n"
                "  --seconds S   CPU seconds per form and round, at least one batch (default 0.2)\n"
                "  --scene FILE  the scene of the renderer's kernels (default scenes/cornell.toml)\n",
                kName);
            std::exit(0);
        }
        const bool known = a == "--rounds" || a == "--seconds" || a == "--scene";
        if (!known) usage_error("unknown option \"" + a + "\"");
        if (i + 1 >= argc) usage_error(a + " needs a value");
        const std::string v = argv[++i];
        char* end = nullptr;
        if (a == "--rounds") {
            const long n = std::strtol(v.c_str(), &end, 10);
            if (*end || end == v.c_str() || n < 1 || n > 1000) usage_error("--rounds: \"" + v + "\" is not 1 .. 1000");
            o.rounds = int(n);
        } else if (a == "--seconds") {
            const double s = std::strtod(v.c_str(), &end);
            if (*end || end == v.c_str() || !(s > 0) || s > 60) usage_error("--seconds: \"" + v + "\" is not in (0, 60]");
            o.seconds = s;
        } else {
            o.scene = v;
        }
    }
    return o;
}

struct Fact {
    std::string name;
    double value;
    std::string what;
};

// What the kernels share: the scene, its camera and the BDPT on it, a row's
// values, the kernels and the facts so far, and the rows the row kernels render.
// The kernels keep references to it: it stays where it was made.
struct Bench {
    explicit Bench(const Scene& s)
        : scene(s), camera(s.camera), width(camera.width()), height(camera.height()),
          bc(scene, camera, bdpt_settings), engine(bc), out(width) {}
    Bench(const Bench&) = delete;
    Bench& operator=(const Bench&) = delete;

    void fact(const std::string& name, double value, const std::string& what) { facts.push_back({name, value, what}); }

    // Row i of a form's turn is spread_row(i); pass i / height: the same rows and
    // the same random numbers both ways.
    RowContext next_row() {
        const std::size_t i = row_index++;
        row_splats.clear();
        return RowContext{spread_row(i, height), width, scene.render.seed, std::int64_t(i / height), counters,
                          row_splats, 0};
    }

    const Scene& scene;
    const Camera camera;
    const int width, height;
    const BdptSettings bdpt_settings;  // the power heuristic, no per-strategy buffers
    const BdptContext bc;
    const BdptEngineContext engine;
    SampleCounters counters;
    std::vector<Vec3> out;
    std::vector<Kernel> kernels;
    std::vector<Fact> facts;
    std::size_t row_index = 0;
    SplatBuffer row_splats;
};

// --- The renderer's kernels: a row of the image at a time --------------------

// A batch of one row, one sample at a time: estimate(px, py, ctx) per pixel.
template <class Estimate>
std::function<std::size_t()> one_at_a_time(Bench& b, Estimate estimate) {
    return [&b, estimate]() -> std::size_t {
        RowContext row = b.next_row();
        for (int px = 0; px < b.width; ++px) {
            SampleContext ctx{row.pixel_rng(px), b.counters, b.row_splats, 0};
            b.out[px] = estimate(px, row.py, ctx);
        }
        g_sink = g_sink + b.out[b.width / 2].x;
        return std::size_t(b.width);
    };
}

// A batch of one row, by a row kernel: render_row(row, out).
template <class RenderRow>
std::function<std::size_t()> by_rows(Bench& b, RenderRow render_row) {
    return [&b, render_row]() -> std::size_t {
        RowContext row = b.next_row();
        render_row(row, b.out.data());
        g_sink = g_sink + b.out[b.width / 2].x;
        return std::size_t(b.width);
    };
}

void add_row_kernels(Bench& b) {
    auto rows_from_start = [&b] { b.row_index = 0; };
    auto path_pixel = [&b](int px, int py, SampleContext& ctx) {
        return path_trace_pixel(b.scene, b.camera, px, py, ctx);
    };
    auto lesson_pixel = [&b](int px, int py, SampleContext& ctx) { return bdpt_lesson_pixel(b.bc, px, py, ctx); };
    auto engine_pixel = [&b](int px, int py, SampleContext& ctx) { return bdpt_pixel(b.engine, px, py, ctx); };
    b.kernels.push_back({"pt_four_paths", "path_trace_pixel, one path at a time", "path_trace_row, four paths in flight",
                         "path", one_at_a_time(b, path_pixel),
                         by_rows(b, [&b](RowContext& row, Vec3* o) { path_trace_row(b.engine.scene_lanes, b.camera, row, o); }),
                         rows_from_start});
    b.kernels.push_back({"bdpt_engine_sample", "bdpt_lesson_pixel, the lesson's sample",
                         "bdpt_pixel, the engine's sample, one at a time", "sample", one_at_a_time(b, lesson_pixel),
                         one_at_a_time(b, engine_pixel), rows_from_start});
    b.kernels.push_back({"bdpt_four_samples", "bdpt_pixel, one sample at a time",
                         "bdpt_pixels_of_row, four samples in flight", "sample", one_at_a_time(b, engine_pixel),
                         by_rows(b, [&b](RowContext& row, Vec3* o) { bdpt_pixels_of_row(b.engine, row, o); }),
                         rows_from_start});
}

// Whether the row forms give the one-at-a-time values bit for bit, on rows
// spread over the image (tests/test_path_tracing.cpp and tests/test_bdpt.cpp
// check it on whole images).
void row_facts(Bench& b) {
    std::vector<Vec3> rows_out(b.width);
    int differ_pt = 0, differ_bdpt = 0;
    for (std::size_t i = 0; i < 8; ++i) {
        SplatBuffer rows_splats, pixels_splats;
        const int py = spread_row(i, b.height);
        RowContext row{py, b.width, b.scene.render.seed, 0, b.counters, rows_splats, 0};
        path_trace_row(b.engine.scene_lanes, b.camera, row, rows_out.data());
        for (int px = 0; px < b.width; ++px) {
            SampleContext ctx{row.pixel_rng(px), b.counters, pixels_splats, 0};
            differ_pt += !(path_trace_pixel(b.scene, b.camera, px, py, ctx) == rows_out[px]);
        }
        bdpt_pixels_of_row(b.engine, row, rows_out.data());
        for (int px = 0; px < b.width; ++px) {
            SampleContext ctx{row.pixel_rng(px), b.counters, pixels_splats, 0};
            differ_bdpt += !(bdpt_pixel(b.engine, px, py, ctx) == rows_out[px]);
        }
        const auto &ea = rows_splats.entries(), &eb = pixels_splats.entries();
        differ_bdpt += ea.size() != eb.size();
        for (std::size_t j = 0; j < std::min(ea.size(), eb.size()); ++j)
            differ_bdpt += !(ea[j].value == eb[j].value && ea[j].px == eb[j].px && ea[j].py == eb[j].py);
    }
    b.fact("pt_row_pixels_differ", differ_pt, "pixels of 8 rows where path_trace_row and path_trace_pixel differ");
    b.fact("bdpt_row_values_differ", differ_bdpt,
           "pixels and splats of 8 rows where bdpt_pixels_of_row and bdpt_pixel differ");
}

// --- The MIS weight of a connection -----------------------------------------

// The connections the MIS kernels weigh, in turn.
struct Connections {
    std::vector<ConnectionRecord> records;
    std::size_t next = 0;
};

// Real connections: every one the lesson's BDPT makes in a few rows (up to
// 8192), with the path's geometry and the pdfs it assembled.
std::shared_ptr<Connections> record_connections(Bench& b) {
    auto c = std::make_shared<Connections>();
    std::vector<ConnectionRecord>& records = c->records;
    BdptSettings record = b.bdpt_settings;
    record.inspect = [&](const ConnectionRecord& r) {
        if (r.status == ConnectionStatus::Contributes && records.size() < 8192) records.push_back(r);
    };
    const BdptContext recording(b.scene, b.camera, record);
    SplatBuffer splats;
    for (std::size_t i = 0; records.size() < 8192 && i < std::size_t(b.height); ++i) {
        const int py = spread_row(i, b.height);
        for (int px = 0; px < b.width && records.size() < 8192; px += 7) {
            SampleContext ctx{Rng(b.scene.render.seed, pixel_stream(0, std::uint64_t(py) * b.width + px)),
                              b.counters, splats, 0};
            bdpt_lesson_pixel(recording, px, py, ctx);
        }
    }
    return c;
}

void mis_facts(Bench& b, const std::vector<ConnectionRecord>& records) {
    double vertices = 0, worst = 0;
    for (const ConnectionRecord& r : records) {
        vertices += double(r.path.size());
        const double w = mis_weight(r.pdfs, r.strategy.s, b.bdpt_settings.heuristic);
        const double w_explicit = mis_weight_explicit(r.pdfs, r.strategy.s, b.bdpt_settings.heuristic);
        worst = std::max(worst, std::abs(w - w_explicit));
    }
    b.fact("mis_connections", double(records.size()), "connections timed, from the lesson's BDPT on the scene");
    b.fact("mis_path_vertices", vertices / double(records.size()), "vertices per connection's path, on average");
    b.fact("mis_recurrence_vs_explicit", worst, "largest difference between mis_weight and mis_weight_explicit");
}

// A batch of 1024 connections, the next ones in turn: weight(record) of each.
template <class Weight>
std::function<std::size_t()> each_record(const std::shared_ptr<Connections>& c, Weight weight) {
    return [c, weight]() -> std::size_t {
        double sum = 0;
        for (int j = 0; j < 1024; ++j) {
            const ConnectionRecord& r = c->records[c->next++ % c->records.size()];
            sum += weight(r);
        }
        g_sink = g_sink + sum;
        return 1024;
    };
}

void add_mis_kernels(Bench& b, const std::shared_ptr<Connections>& c) {
    auto records_from_start = [c] { c->next = 0; };
    const Heuristic h = b.bdpt_settings.heuristic;
    auto cached = [h](const ConnectionRecord& r) { return mis_weight(r.pdfs, r.strategy.s, h); };
    b.kernels.push_back({"mis_pdfs_cached", "path_pdfs + mis_weight, the pdfs from the path's geometry",
                         "mis_weight, the pdfs kept from the subpaths", "connection",
                         each_record(c,
                                     [&b, h](const ConnectionRecord& r) {
                                         return mis_weight(path_pdfs(b.scene, b.camera, b.bc.lights, r.path), r.strategy.s, h);
                                     }),
                         each_record(c, cached), records_from_start});
    b.kernels.push_back({"mis_recurrence", "mis_weight_explicit, the products of all pdfs",
                         "mis_weight, the ratio recurrence", "connection",
                         each_record(c, [h](const ConnectionRecord& r) { return mis_weight_explicit(r.pdfs, r.strategy.s, h); }),
                         each_record(c, cached), records_from_start});
}

// --- Rays and shadow rays ----------------------------------------------------
constexpr int kItems = 4096;  // a multiple of four, as a sample's rays: in the cache

// Shadow rays between consecutive points, with the masks of the spheres that
// hold both ends, as the engine makes them with each vertex.
struct Segments {
    std::vector<SceneLanes::Segment> all = std::vector<SceneLanes::Segment>(kItems);
    std::unique_ptr<bool[]> visible{new bool[kItems]};
};

void add_shadow_ray_kernels(Bench& b, const std::vector<SurfacePoint>& points) {
    const Scene& scene = b.scene;
    const SceneLanes& lanes = b.engine.scene_lanes;
    auto segments = std::make_shared<Segments>();
    for (int i = 0; i < kItems; ++i) {
        const SurfacePoint &p = points[i], &q = points[i + 1];
        segments->all[i] = {p.p, p.sphere, q.p, q.sphere,
                            lanes.enclosing_spheres(p.p, p.sphere) & lanes.enclosing_spheres(q.p, q.sphere)};
    }
    b.kernels.push_back({"shadow_rays", "Scene::visible, one segment at a time",
                         "SceneLanes::visible_segments, eight (AVX-512) or four at a time", "segment",
                         [&scene, segments]() -> std::size_t {
                             int n = 0;
                             for (const SceneLanes::Segment& s : segments->all)
                                 n += scene.visible(s.p, int(s.a), s.q, int(s.b));
                             g_sink = g_sink + n;
                             return kItems;
                         },
                         [&lanes, segments]() -> std::size_t {
                             lanes.visible_segments(segments->all.data(), kItems, segments->visible.get());
                             g_sink = g_sink + segments->visible[kItems / 2];
                             return kItems;
                         }});
    lanes.visible_segments(segments->all.data(), kItems, segments->visible.get());
    int differ = 0, seen = 0;
    for (int i = 0; i < kItems; ++i) {
        const SceneLanes::Segment& s = segments->all[i];
        differ += segments->visible[i] != scene.visible(s.p, int(s.a), s.q, int(s.b));
        seen += segments->visible[i];
    }
    b.fact("shadow_rays_differ", differ, "segments where visible_segments and visible disagree");
    b.fact("shadow_rays_visible", double(seen) / kItems, "share of the timed segments that are unblocked");
}

// Rays leaving the points into the side they were reached from, and the same
// rays four per register, as the engine keeps them.
struct Rays {
    std::vector<Ray> rays = std::vector<Ray>(kItems);
    std::vector<LaneVec3> lane_origin = std::vector<LaneVec3>(kItems / 4), lane_dir = lane_origin;
    std::vector<Lanes> lane_from = std::vector<Lanes>(kItems / 4);
    std::vector<Hit> hits = std::vector<Hit>(kItems);
};

std::shared_ptr<Rays> rays_from(const std::vector<SurfacePoint>& points, Rng& rng) {
    auto r = std::make_shared<Rays>();
    for (int i = 0; i < kItems; ++i) {
        const SurfacePoint& p = points[i];
        const Vec3 side = glm::dot(p.incoming, p.n) < 0 ? p.n : -p.n;
        const auto [u1, u2] = rng.uniform2();
        Vec3 d = sample_uniform_sphere(u1, u2);
        if (glm::dot(d, side) < 0) d = -d;
        r->rays[i] = {p.p, d, p.sphere};
    }
    for (int i = 0; i < kItems; ++i) {
        const Ray& ray = r->rays[i];
        const int g = i / 4, k = i % 4;
        r->lane_origin[g].x[k] = ray.origin.x, r->lane_origin[g].y[k] = ray.origin.y;
        r->lane_origin[g].z[k] = ray.origin.z;
        r->lane_dir[g].x[k] = ray.dir.x, r->lane_dir[g].y[k] = ray.dir.y, r->lane_dir[g].z[k] = ray.dir.z;
        r->lane_from[g][k] = ray.from_sphere;
    }
    return r;
}

void add_ray_kernels(Bench& b, const std::shared_ptr<Rays>& r) {
    const SceneLanes& lanes = b.engine.scene_lanes;
    auto intersect_one_at_a_time = [&lanes, r]() -> std::size_t {
        double sum = 0;
        for (const Ray& ray : r->rays)
            if (const auto hit = lanes.intersect(ray.origin, ray.dir, ray.from_sphere)) sum += hit->t;
        g_sink = g_sink + sum;
        return kItems;
    };
    b.kernels.push_back({"rays_four", "SceneLanes::intersect, one ray at a time", "SceneLanes::intersect_rays, four at once",
                         "ray", intersect_one_at_a_time, [&lanes, r]() -> std::size_t {
                             for (int i = 0; i < kItems; i += 4) {
                                 const Ray* four[4] = {&r->rays[i], &r->rays[i + 1], &r->rays[i + 2], &r->rays[i + 3]};
                                 lanes.intersect_rays(four, &r->hits[i]);
                             }
                             g_sink = g_sink + r->hits[kItems / 2].t;
                             return kItems;
                         }});
    b.kernels.push_back({"nearest_hits", "SceneLanes::intersect, one ray at a time",
                         "SceneLanes::nearest_hits, four rays, two spheres (AVX-512) or one per step", "ray",
                         intersect_one_at_a_time,
                         [&lanes, r]() -> std::size_t {
                             Lanes sum = splat(0.0);
                             for (int g = 0; g < kItems / 4; ++g) {
                                 Lanes t, sphere;
                                 lanes.nearest_hits(r->lane_origin[g], r->lane_dir[g], r->lane_from[g], t, sphere);
                                 sum += select(sphere >= 0, t, splat(0.0));
                             }
                             g_sink = g_sink + sum[0] + sum[1] + sum[2] + sum[3];
                             return kItems;
                         }});
}

void ray_facts(Bench& b, Rays& r) {
    const Scene& scene = b.scene;
    const SceneLanes& lanes = b.engine.scene_lanes;
    int differ = 0;
    for (int g = 0; g < kItems / 4; ++g) {
        Lanes t, sphere;
        lanes.nearest_hits(r.lane_origin[g], r.lane_dir[g], r.lane_from[g], t, sphere);
        const Ray* four[4] = {&r.rays[4 * g], &r.rays[4 * g + 1], &r.rays[4 * g + 2], &r.rays[4 * g + 3]};
        lanes.intersect_rays(four, &r.hits[4 * g]);
        for (int k = 0; k < 4; ++k) {
            const Ray& ray = r.rays[4 * g + k];
            const auto hit = scene.intersect(ray.origin, ray.dir, ray.from_sphere);
            const int s = hit ? hit->sphere : -1;
            differ += !(int(sphere[k]) == s && r.hits[4 * g + k].sphere == s &&
                        (!hit || (t[k] == hit->t && r.hits[4 * g + k].t == hit->t)));
        }
    }
    b.fact("rays_differ", differ, "rays whose nearest hit intersect_rays or nearest_hits finds other than intersect");
}

// --- cos and sin of 2 pi u ---------------------------------------------------
constexpr int kAngles = 16384;

struct Angles {
    std::vector<double> u = std::vector<double>(kAngles), cos_out = u, sin_out = u;
};

void add_cos_sin_kernels(Bench& b, Rng& rng) {
    auto a = std::make_shared<Angles>();
    for (double& x : a->u) x = rng.uniform();
    auto std_cos_sin = [a]() -> std::size_t {
        for (int i = 0; i < kAngles; ++i) {
            const double phi = 2 * kPi * a->u[i];
            a->cos_out[i] = std::cos(phi);
            a->sin_out[i] = std::sin(phi);
        }
        g_sink = g_sink + a->cos_out[kAngles / 2];
        return kAngles;
    };
    b.kernels.push_back({"cos_sin", "std::cos + std::sin of 2 pi u", "cos_sin_2pi(u), one value at a time", "value",
                         std_cos_sin, [a]() -> std::size_t {
                             for (int i = 0; i < kAngles; ++i) {
                                 const CosSin cs = cos_sin_2pi(a->u[i]);
                                 a->cos_out[i] = cs.cos;
                                 a->sin_out[i] = cs.sin;
                             }
                             g_sink = g_sink + a->cos_out[kAngles / 2];
                             return kAngles;
                         }});
    b.kernels.push_back({"cos_sin_lanes", "std::cos + std::sin of 2 pi u", "cos_sin_2pi(u), four values in the lanes",
                         "value", std_cos_sin, [a]() -> std::size_t {
                             for (int i = 0; i < kAngles; i += 4) {
                                 const CosSinOf<Lanes> cs = cos_sin_2pi(load_lanes(&a->u[i]));
                                 std::memcpy(&a->cos_out[i], &cs.cos, sizeof cs.cos);
                                 std::memcpy(&a->sin_out[i], &cs.sin, sizeof cs.sin);
                             }
                             g_sink = g_sink + a->cos_out[kAngles / 2];
                             return kAngles;
                         }});
}

// Over a million values spread evenly over [0, 1): the largest difference from
// the library's, and whether the lanes give the scalar form's bits.
void cos_sin_facts(Bench& b) {
    constexpr int n = 1 << 20;
    double worst = 0;
    int lanes_differ = 0;
    for (int i = 0; i < n; i += 4) {
        const Lanes v{(i + 0.5) / n, (i + 1.5) / n, (i + 2.5) / n, (i + 3.5) / n};
        const CosSinOf<Lanes> four = cos_sin_2pi(v);
        for (int k = 0; k < 4; ++k) {
            const CosSin one = cos_sin_2pi(v[k]);
            worst = std::max({worst, std::abs(one.cos - std::cos(2 * kPi * v[k])),
                              std::abs(one.sin - std::sin(2 * kPi * v[k]))});
            lanes_differ += !(one.cos == four.cos[k] && one.sin == four.sin[k]);
        }
    }
    b.fact("cos_sin_largest_error", worst, "largest |difference| from std::cos, std::sin over 2^20 values");
    b.fact("cos_sin_lanes_differ", lanes_differ, "of the 2^20 values, those where the lanes' bits differ");
}

// --- Splats merged by bands ----------------------------------------------------
constexpr int kRowsPerChunk = 4, kRowsPerBand = 16;

// One pass of the engine's BDPT, chunk by chunk of 4 rows, as the render loop
// makes it: the splats (t <= 1) land anywhere in the image.
struct PassSplats {
    explicit PassSplats(Bench& b)
        : width(b.width), bands((b.height + kRowsPerBand - 1) / kRowsPerBand),
          chunks((b.height + kRowsPerChunk - 1) / kRowsPerChunk), counters(b.counters) {
        for (std::size_t c = 0; c < chunks.size(); ++c)
            for (int py = int(c) * kRowsPerChunk; py < std::min(b.height, int(c + 1) * kRowsPerChunk); ++py) {
                RowContext row{py, width, b.scene.render.seed, 0, counters, chunks[c], 0};
                bdpt_pixels_of_row(b.engine, row, b.out.data());
            }
        grouped = chunks;
        for (const SplatBuffer& s : chunks) count += s.entries().size();
        before.resize(std::size_t(width) * b.height);
        after.resize(before.size());
    }
    void merge_in_chunk_order(std::vector<Vec3>& pass) {
        for (const SplatBuffer& s : chunks)
            for (const auto& e : s.entries())
                if (accept_contribution(e.value, counters)) pass[std::size_t(e.py) * width + e.px] += e.value;
    }
    void merge_by_bands(std::vector<Vec3>& pass) {
        for (SplatBuffer& s : grouped) s.group_by_band(kRowsPerBand, bands);
        for (int band = 0; band < bands; ++band)
            for (const SplatBuffer& s : grouped)
                for (const auto& e : s.band_entries(band))
                    if (accept_contribution(e.value, counters)) pass[std::size_t(e.py) * width + e.px] += e.value;
    }

    const int width, bands;
    std::vector<SplatBuffer> chunks, grouped;
    SampleCounters& counters;
    std::size_t count = 0;
    std::vector<Vec3> before, after;  // the pass, merged each way
};

void add_splat_kernels(Bench& b) {
    auto splats = std::make_shared<PassSplats>(b);
    if (splats->count == 0) return;
    b.kernels.push_back({"splats_banded", "the splats in chunk order",
                         "grouped by bands of 16 rows (group_by_band), band after band", "splat",
                         [splats]() -> std::size_t {
                             splats->merge_in_chunk_order(splats->before);
                             return splats->count;
                         },
                         [splats]() -> std::size_t {
                             splats->merge_by_bands(splats->after);
                             return splats->count;
                         }});
    std::vector<Vec3> in_chunk_order(splats->before.size()), by_bands(splats->before.size());
    splats->merge_in_chunk_order(in_chunk_order);
    splats->merge_by_bands(by_bands);
    int differ = 0;
    for (std::size_t i = 0; i < in_chunk_order.size(); ++i) differ += !(in_chunk_order[i] == by_bands[i]);
    b.fact("splats_per_pass", double(splats->count), "splats of one pass of the BDPT at the scene's resolution");
    b.fact("splats_pixels_differ", differ, "pixels whose sums differ between the two orders of the merge");
}

// --- a * b + c rounded twice, or fused ---------------------------------------
// Three-term dot products of random vectors, as written ((x + y) + z, each
// product rounded: -ffp-contract=off) and with products fused into the sums
// (std::fma, what contraction makes of it; which products it fuses is the
// compiler's choice, and it chose differently for double and for Lanes).
constexpr int kDots = 4096;

double fused(const Vec3& a, const Vec3& b) { return std::fma(a.z, b.z, std::fma(a.y, b.y, a.x * b.x)); }
double fused_other(const Vec3& a, const Vec3& b) { return std::fma(a.z, b.z, std::fma(a.x, b.x, a.y * b.y)); }
double as_written(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct Dots {
    std::vector<Vec3> a = std::vector<Vec3>(kDots), b = a;
    std::vector<double> out = std::vector<double>(kDots);
};

void add_fp_contract_kernels(Bench& bench, Rng& rng) {
    auto d = std::make_shared<Dots>();
    for (int i = 0; i < kDots; ++i) {
        d->a[i] = {2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
        d->b[i] = {2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
    }
    bench.kernels.push_back({"fp_contract", "fused into two fma (-ffp-contract=fast)",
                             "rounded as written (-ffp-contract=off)", "dot product",
                             [d]() -> std::size_t {
                                 for (int i = 0; i < kDots; ++i) d->out[i] = fused(d->a[i], d->b[i]);
                                 g_sink = g_sink + d->out[kDots / 2];
                                 return kDots;
                             },
                             [d]() -> std::size_t {
                                 for (int i = 0; i < kDots; ++i) d->out[i] = as_written(d->a[i], d->b[i]);
                                 g_sink = g_sink + d->out[kDots / 2];
                                 return kDots;
                             }});
    int changed = 0, disagree = 0;
    for (int i = 0; i < kDots; ++i) {
        changed += fused(d->a[i], d->b[i]) != as_written(d->a[i], d->b[i]);
        disagree += fused(d->a[i], d->b[i]) != fused_other(d->a[i], d->b[i]);
    }
    bench.fact("fp_contract_changes", double(changed) / kDots,
               "share of the dot products whose fused result differs from the one rounded as written");
    bench.fact("fp_contract_fusings_disagree", double(disagree) / kDots,
               "share where fusing the first or the second product gives different results");
}

// --- The rounds ----------------------------------------------------------------

// Each kernel's CPU ns per item of each form, and their ratio, per round.
struct Timings {
    std::vector<std::vector<double>> before, after, ratio;
};

// The two forms of every kernel in turns: before, after; the next round after, before.
Timings time_rounds(const std::vector<Kernel>& kernels, const Options& options) {
    Timings t;
    t.before.resize(kernels.size());
    t.after.resize(kernels.size());
    t.ratio.resize(kernels.size());
    for (int round = 0; round < options.rounds; ++round)
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            const Kernel& kernel = kernels[k];
            double b, a;
            if (round % 2 == 0) {
                b = time_form(kernel, kernel.run_before, options.seconds);
                a = time_form(kernel, kernel.run_after, options.seconds);
            } else {
                a = time_form(kernel, kernel.run_after, options.seconds);
                b = time_form(kernel, kernel.run_before, options.seconds);
            }
            t.before[k].push_back(b);
            t.after[k].push_back(a);
            t.ratio[k].push_back(b / a);
        }
    return t;
}

void print_results(const Bench& b, const Options& options, const Timings& t) {
    std::printf("machine: %s, one thread\n", cpu_model().c_str());
    std::printf("settings: %d round%s, %g s per form and round, scene %s at %dx%d\n", options.rounds,
                options.rounds == 1 ? "" : "s", options.seconds, options.scene.c_str(), b.width, b.height);
    for (std::size_t k = 0; k < b.kernels.size(); ++k) {
        const Kernel& kernel = b.kernels[k];
        const auto [low, high] = std::minmax_element(t.ratio[k].begin(), t.ratio[k].end());
        std::printf("kernel: %s | %s | %s | ns per %s | before %.5g | after %.5g | speedup %.3f (%.3f-%.3f)\n",
                    kernel.name.c_str(), kernel.before.c_str(), kernel.after.c_str(), kernel.unit.c_str(),
                    median(t.before[k]), median(t.after[k]), median(t.ratio[k]), *low, *high);
    }
    for (const Fact& f : b.facts) std::printf("fact: %s = %.6g | %s\n", f.name.c_str(), f.value, f.what.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    Scene scene;
    try {
        scene = load_scene(options.scene);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", kName, e.what());
        return 2;
    }
    Bench bench(scene);
    add_row_kernels(bench);
    row_facts(bench);
    const std::shared_ptr<Connections> connections = record_connections(bench);
    if (connections->records.empty()) {
        std::fprintf(stderr, "%s: the scene's BDPT made no connection\n", kName);
        return 1;
    }
    mis_facts(bench, connections->records);
    add_mis_kernels(bench, connections);

    Rng rng(0xe6617e, 0);
    const std::vector<SurfacePoint> points = surface_points(scene, bench.camera, kItems + 1, rng);
    add_shadow_ray_kernels(bench, points);
    const std::shared_ptr<Rays> rays = rays_from(points, rng);
    add_ray_kernels(bench, rays);
    ray_facts(bench, *rays);
    add_cos_sin_kernels(bench, rng);
    cos_sin_facts(bench);
    add_splat_kernels(bench);
    add_fp_contract_kernels(bench, rng);

    print_results(bench, options, time_rounds(bench.kernels, options));
    return 0;
}
