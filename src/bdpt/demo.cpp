// build/chapters/bdpt: the lecture's worked MIS example (MISの重み計算の例) on a
// path the lesson's BDPT really made in scenes/cornell.toml, and the densities
// behind chapter 8's "next to a small light, light tracing wins".
// Its numbered sections of output, 0 to 8, cover:
// - One sample's two subpaths (pixel 420, 380, pass 8: 7 eye and 5 light
//   vertices) and what every join (s, t) of them gave (section 0, first, so
//   that the sections other chapters quote from 7 on keep their place).
// - A path of 5 vertices made by strategy (3, 2): its vertices, both area pdfs
//   of each (path_pdfs), every p_i, the balance and power weights from the p_i
//   and by the ratio recurrence (mis_weight), and its contribution two ways: the
//   code's stored throughputs (beta = f cos / p per vertex) and the lecture's
//   product of f and G over the product of the area pdfs.
// - The same path's pdfs and weights with Russian roulette played where the
//   original plays it, on arriving at a surface (roulette_at_arrival), beside
//   the lesson's, on leaving it: other weights, also summing to 1.
// - Direct light on the ceiling beside the light (pixel 160, 24): the eye's and
//   the light's density of the surface point, per subpath and per pass.
// - The lens, transparent to light subpaths here, where the original ends them:
//   how much of the image the light subpaths' vertices behind the lens carry.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "bdpt/bdpt.h"
#include "bdpt/inspect.h"
#include "core/material.h"
#include "core/scene_file.h"
#include "probability/pdf_conversion.h"
#include "russian_roulette/roulette_step.h"

using namespace edubpt;

namespace {

const char* vertex_name(const std::vector<PathPoint>& z, int i, int s) {
    static char name[32];
    const int k = static_cast<int>(z.size()) - 1;
    if (i < s) std::snprintf(name, sizeof name, "z%d = y%d", i, i);
    else std::snprintf(name, sizeof name, "z%d = x%d", i, k - i);
    return name;
}

const char* what(const Scene& scene, const PathPoint& p) {
    if (p.role == VertexRole::Lens) return "lens";
    if (p.role == VertexRole::Light) return "light";
    const Sphere& s = scene.spheres[p.sphere];
    if (s.material == Material::Mirror) return "mirror";
    if (s.material == Material::Glass) return "glass";
    return "diffuse";
}

// w_s = p_s^beta / sum_i p_i^beta straight from the p_i (beta 1: balance, 2: power).
double weight_from(const std::vector<double>& p, int s, double beta) {
    double sum = 0;
    for (double pi : p) sum += std::pow(pi, beta);
    return std::pow(p[s], beta) / sum;
}

// The same path's pdfs had Russian roulette been played on arriving at a
// surface, before the vertex is stored, as the original's pathtracing.h and
// lighttracing.h do, instead of on leaving it, as the lesson's trace_subpath
// does. path_pdfs puts q of the vertex that leaves into the pdf of the vertex it
// makes (light[i] gets q(z_{i-1}), eye[i] gets q(z_{i+1})); on arrival q(z_i)
// goes into both of z_i's own pdfs. The ends: the light and the lens play no
// roulette on leaving; an eye subpath arriving at a light plays it with the
// original's q = 1 for an emitter (its sampling.h), a light subpath arriving at
// the lens plays none (lighttracing.h).
PathPdfs roulette_at_arrival(const Scene& scene, const std::vector<PathPoint>& z, PathPdfs pdfs) {
    const int k = pdfs.length();
    auto q_leaving = [&](int i) {
        return z[i].role == VertexRole::Surface ? roulette_probability(scene, scene.spheres[z[i].sphere]) : 1.0;
    };
    auto q_arriving = [&](int i) {
        if (z[i].role != VertexRole::Surface || scene.spheres[z[i].sphere].is_emitter()) return 1.0;
        return roulette_probability(scene, scene.spheres[z[i].sphere]);
    };
    for (int i = 1; i <= k; ++i) pdfs.light[i] *= q_arriving(i) / q_leaving(i - 1);
    for (int i = 0; i < k; ++i) pdfs.eye[i] *= q_arriving(i) / q_leaving(i + 1);
    return pdfs;
}

// The lecture's measurement contribution of a path z_0 (light) ... z_k (lens):
// Le G f G ... f G W', the numerator of f / p.
Vec3 path_throughput(const Scene& scene, const Camera& camera, const std::vector<PathPoint>& z) {
    const int k = static_cast<int>(z.size()) - 1;
    const Sphere& light = scene.spheres[z[0].sphere];
    Vec3 f = emitted_radiance(light, z[0].n, glm::normalize(z[1].p - z[0].p));
    for (int i = 0; i < k; ++i) f *= geometry_factor(z[i].p, z[i].n, z[i + 1].p, z[i + 1].n);
    for (int i = 1; i < k; ++i)
        f *= diffuse_f(scene.spheres[z[i].sphere], z[i].n, glm::normalize(z[i - 1].p - z[i].p),
                       glm::normalize(z[i + 1].p - z[i].p));
    const auto proj = camera.project(z[k].p, z[k - 1].p);
    return proj ? f * camera.importance(*proj) : Vec3(0);
}

// The path the example takes: made by strategy (s, t), every vertex diffuse, no
// two neighbours on one sphere (two points of one wall see each other at a
// grazing angle), and its power weight shared: no strategy above 0.9.
bool instructive(const ConnectionRecord& r, int s, int t) {
    if (r.status != ConnectionStatus::Contributes || r.strategy.s != s || r.strategy.t != t) return false;
    for (unsigned char specular : r.pdfs.specular)
        if (specular) return false;
    for (std::size_t i = 1; i + 1 < r.path.size(); ++i)
        if (r.path[i].sphere == r.path[i + 1].sphere) return false;
    for (int i = 0; i <= r.pdfs.length() + 1; ++i)
        if (mis_weight(r.pdfs, i, Heuristic::Power) > 0.9) return false;
    return true;
}

void print_weights(const PathPdfs& pdfs, int made_by, int k) {
    const std::vector<double> p = strategy_pdfs(pdfs);
    std::printf("| s | (s, t) | p_s | p_s / p_%d | balance w | power w | balance, recurrence | power, recurrence |\n",
                made_by);
    std::printf("|--:|--------|----:|------:|----------:|--------:|----------:|----------:|\n");
    double sums[4] = {}, worst = 0;
    for (int s = 0; s <= k + 1; ++s) {
        const double wb = weight_from(p, s, 1), wp = weight_from(p, s, 2);
        const double rb = mis_weight(pdfs, s, Heuristic::Balance), rp = mis_weight(pdfs, s, Heuristic::Power);
        sums[0] += wb, sums[1] += wp, sums[2] += rb, sums[3] += rp;
        worst = std::max({worst, std::abs(wb - rb), std::abs(wp - rp),
                          std::abs(wb - mis_weight_explicit(pdfs, s, Heuristic::Balance)),
                          std::abs(wp - mis_weight_explicit(pdfs, s, Heuristic::Power))});
        std::printf("| %d | (%d, %d) | %.6e | %.6g | %.12f | %.12f | %.12f | %.12f |\n", s, s, k + 1 - s, p[s],
                    p[s] / p[made_by], wb, wp, rb, rp);
    }
    std::printf("| sum | | | | %.12f | %.12f | %.12f | %.12f |\n", sums[0], sums[1], sums[2], sums[3]);
    std::printf("\nlargest difference between the weights from the p_s, mis_weight_explicit and mis_weight: %.1e\n",
                worst);
}

// The light subpaths that cross the lens and go on: every connection of a sample
// whose light part has a vertex made after the subpath's first lens crossing
// (which the original would not have made), and its share of the light the
// samples put into the image (own contributions, and splats divided by N).
void lens_crossings(const Scene& scene, const Camera& camera, const char* name, long samples) {
    BdptSettings settings;
    const double n_paths = camera.pixel_count();
    int first_crossing = -1;  // the light vertex the first crossing left, -1: none yet
    double total = 0, behind = 0;
    long crossings = 0, subpaths_behind = 0;
    bool counted = false;
    settings.inspect = [&](const ConnectionRecord& r) {
        if (r.status != ConnectionStatus::Contributes) return;
        const auto [s, t] = r.strategy;
        const double value = (r.contribution.x + r.contribution.y + r.contribution.z) / 3 * r.weight /
                             (t <= 1 ? n_paths : 1.0);
        total += value;
        if (t == 0 && first_crossing < 0) first_crossing = s - 2, ++crossings;
        const int last_light_vertex = t == 0 ? s - 2 : s - 1;  // for t = 0: the vertex the crossing left
        if (first_crossing >= 0 && last_light_vertex > first_crossing) {
            behind += value;
            if (!counted) ++subpaths_behind, counted = true;
        }
    };
    const BdptContext bc(scene, camera, settings);
    SampleCounters counters;
    SplatBuffer splats;
    Rng pixels(scene.render.seed, 1u << 20);
    for (long i = 0; i < samples; ++i) {
        first_crossing = -1, counted = false;
        const int px = std::min(camera.width() - 1, int(pixels.uniform() * camera.width()));
        const int py = std::min(camera.height() - 1, int(pixels.uniform() * camera.height()));
        SampleContext ctx{Rng(scene.render.seed, std::uint64_t(i)), counters, splats, 0};
        bdpt_lesson_pixel(bc, px, py, ctx);
        splats.clear();
    }
    std::printf("| %s | %ld | %ld | %ld | %.3g %% |\n", name, samples, crossings, subpaths_behind, 100 * behind / total);
}

// Section 8: the Cornell box as it is (its front wall, behind the camera, is
// black) and with a grey front wall, where light passes the lens and comes back.
void lens_study(const Scene& scene, const Camera& camera) {
    const long samples = 40000;
    std::printf("\n8. The lens and light subpaths: BDPT samples at random pixels; a light subpath that crosses the lens\n");
    std::printf("   makes its t = 0 path and goes on (the original ends it there)\n\n");
    std::printf("| scene | samples | subpaths that crossed the lens | of them, went on to make vertices behind it |"
                " share of the light in those vertices' connections |\n");
    std::printf("|---|--:|--:|--:|--:|\n");
    lens_crossings(scene, camera, "scenes/cornell.toml (black front wall)", samples);
    Scene grey = scene;
    for (Sphere& s : grey.spheres)
        if (s.name == "front wall") s.reflectance = Vec3(0.75);
    grey.prepare();
    lens_crossings(grey, camera, "the same, front wall grey (0.75)", samples);
}

// The path the example takes, and where it was found.
struct Example {
    ConnectionRecord r;
    int px = 320, py = 240;
    std::uint64_t sample = 0;  // the pass of pixel (px, py)
};

// The first instructive path of strategy (3, 2) that the lesson's BDPT makes in
// pixel (320, 240), pass after pass; none in 100000 passes: nothing.
std::optional<Example> find_example(const Scene& scene, const Camera& camera) {
    BdptSettings settings;
    settings.heuristic = Heuristic::Power;
    std::optional<ConnectionRecord> found;
    const int s_made = 3, t_made = 2;
    settings.inspect = [&](const ConnectionRecord& r) {
        if (!found && instructive(r, s_made, t_made)) found = r;
    };
    const BdptContext bc(scene, camera, settings);
    SampleCounters counters;
    SplatBuffer splats;
    Example example;
    std::uint64_t sample = 0;
    for (; !found && sample < 100000; ++sample) {
        SampleContext ctx{Rng(scene.render.seed, sample), counters, splats, 0};
        bdpt_lesson_pixel(bc, example.px, example.py, ctx);
        splats.clear();
    }
    if (!found) return std::nullopt;
    example.r = *found;
    example.sample = sample - 1;
    return example;
}

// Section 1: the path's vertices, and the q of each.
void print_path(const Scene& scene, const Example& example) {
    const ConnectionRecord& r = example.r;
    const std::vector<PathPoint>& z = r.path;
    const int k = r.pdfs.length();
    std::printf("\n1. A path of %d vertices (k = %d segments) in scenes/cornell.toml, made by strategy (s, t) = (%d, %d)\n",
                k + 1, k, r.strategy.s, r.strategy.t);
    std::printf("   of the lesson's BDPT: pixel (%d, %d), sample %llu of the scene's seed %llu: the first such path with\n"
                "   every vertex diffuse, no two neighbours on one sphere, and no strategy's power weight above 0.9\n\n",
                example.px, example.py, static_cast<unsigned long long>(example.sample),
                static_cast<unsigned long long>(scene.render.seed));
    std::printf("| vertex | position | on | q |\n");
    std::printf("|--------|----------|----|--:|\n");
    for (int i = 0; i <= k; ++i) {
        char q[16] = "-";  // the ends play no roulette
        if (z[i].role == VertexRole::Surface)
            std::snprintf(q, sizeof q, "%.2f", roulette_probability(scene, scene.spheres[z[i].sphere]));
        std::printf("| %s | (%.3f, %.3f, %.3f) | %s | %s |\n", vertex_name(z, i, r.strategy.s), z[i].p.x, z[i].p.y, z[i].p.z,
                    what(scene, z[i]), q);
    }
    std::printf("\nThe light's own q, had an eye subpath reached it (roulette_probability): %.2f, its reflectance;\n"
                "the original gives an emitter q = 1\n",
                roulette_probability(scene, scene.spheres[z[0].sphere]));
}

// Section 2: both area pdfs of every vertex, with Russian roulette played on
// leaving a surface (the lesson, path_pdfs: q(z_i) in the pdfs of z_(i-1) and
// z_(i+1)) and, for chapter 7's comparison, on arriving at it (the original,
// roulette_at_arrival: q(z_i) in both of z_i's own pdfs).
void print_pdfs(const Scene& scene, const ConnectionRecord& r) {
    const PathPdfs& pdfs = r.pdfs;
    const PathPdfs arriving = roulette_at_arrival(scene, r.path, r.pdfs);
    std::printf("\n2. Both area pdfs of every vertex (path_pdfs): light = made from z_(i-1), eye = made from z_(i+1);\n");
    std::printf("   at the ends the light's position pdf and the lens pdf; Russian roulette q included, played on\n");
    std::printf("   leaving a surface (the lesson) or, in the last three columns, on arriving at it (the original)\n\n");
    std::printf("| i | light[i] | eye[i] | eye[i] / light[i] | light[i], arriving | eye[i], arriving |"
                " eye / light, arriving |\n");
    std::printf("|--:|---------:|-------:|------------------:|--:|--:|--:|\n");
    for (int i = 0; i <= pdfs.length(); ++i)
        std::printf("| %d | %.6e | %.6e | %.6g | %.6e | %.6e | %.6g |\n", i, pdfs.light[i], pdfs.eye[i],
                    pdfs.eye[i] / pdfs.light[i], arriving.light[i], arriving.eye[i], arriving.eye[i] / arriving.light[i]);
}

// Section 4: the ratios r_i = p_i / p_s, step by step from strategy s outwards.
void print_recurrence(const PathPdfs& pdfs, int s) {
    std::printf("\n4. The recurrence for s = %d: r_i = p_i / p_%d, one ratio of two pdfs per step\n\n", s, s);
    std::printf("| i | step | r_i |\n");
    std::printf("|--:|------|----:|\n");
    double ratio = 1.0;
    for (int i = s - 1; i >= 0; --i) {
        ratio *= pdfs.eye[i] / pdfs.light[i];
        std::printf("| %d | r_%d = r_%d * eye[%d] / light[%d] | %.6g |\n", i, i, i + 1, i, i, ratio);
    }
    ratio = 1.0;
    for (int i = s; i <= pdfs.length(); ++i) {
        ratio *= pdfs.light[i] / pdfs.eye[i];
        std::printf("| %d | r_%d = r_%d * light[%d] / eye[%d] | %.6g |\n", i + 1, i + 1, i, i, i, ratio);
    }
}

// Section 5: the path's contribution as the code stores it and as the lecture
// writes it. The eye subpath sampled x1 with its pixel's density, N times the
// whole sensor's that eye[3] holds for the weights (chapter 7, "why the whole sensor").
void print_contribution(const Scene& scene, const Camera& camera, const ConnectionRecord& r) {
    const Vec3 f = path_throughput(scene, camera, r.path);
    const double n_pixels = camera.pixel_count();
    const double p_made = r.pdfs.light[0] * r.pdfs.light[1] * r.pdfs.light[2] * (n_pixels * r.pdfs.eye[3]) * r.pdfs.eye[4];
    const Vec3 lecture = f / p_made;
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(lecture[c] - r.contribution[c]) / r.contribution[c]);
    std::printf("\n5. Its contribution f / p (red, green, blue), unweighted; N = %d x %d pixels\n\n", camera.width(),
                camera.height());
    std::printf("| computed as | red | green | blue |\n");
    std::printf("|-------------|----:|------:|-----:|\n");
    std::printf("| the code: beta_y * f(y2) * G * f(x1) * beta_x (throughput stored per vertex) | %.9g | %.9g | %.9g |\n",
                r.contribution.x, r.contribution.y, r.contribution.z);
    std::printf("| the lecture: Le G f G f G f G W' / (light[0] light[1] light[2] (N eye[3]) eye[4]) | %.9g | %.9g | %.9g |\n",
                lecture.x, lecture.y, lecture.z);
    std::printf("\nlargest relative difference: %.1e\n", worst);
}

// Section 7's table: the densities of x1 in the direct light path d, and how the
// pass's N light subpaths turn the comparison round.
void print_densities(const PathPdfs& d, double n_paths) {
    std::printf("| density of x1 (per unit area) | value |\n");
    std::printf("|-------------------------------|------:|\n");
    std::printf("| eye, one subpath in this pixel: N * eye[1] (about 1 / the patch the pixel sees) | %.6g |\n",
                d.eye[1] * n_paths);
    std::printf("| eye, as the MIS weights take it: eye[1], the whole sensor's density | %.6g |\n", d.eye[1]);
    std::printf("| light, one subpath: light[1] = p_A(y0) cos cos / (pi r^2) | %.6g |\n", d.light[1]);
    std::printf("| light, the pass's N subpaths: N * light[1] | %.6g |\n", n_paths * d.light[1]);
    std::printf("\nwithout N: light / eye = light[1] / (N * eye[1]) = %.3g (the eye would win)\n",
                d.light[1] / (n_paths * d.eye[1]));
    std::printf("with N:    light / eye = N * light[1] / (N * eye[1]) = light[1] / eye[1] = %.3g (the light wins)\n",
                d.light[1] / d.eye[1]);
    std::printf("power weights of this path: (1, 2) %.4f, (2, 1) %.4f\n", mis_weight(d, 1, Heuristic::Power),
                mis_weight(d, 2, Heuristic::Power));
}

// Section 7 (chapter 8): the ceiling beside the light, pixel (160, 24), through
// the lens centre: the eye's and the light's density of its point, per subpath
// and per pass. False when the ray meets nothing.
bool direct_light_study(const Scene& scene, const Camera& camera, int light_sphere) {
    const int gx = 160, gy = 24;
    const Vec3 x0 = camera.lens_center();
    const Vec3 dir = glm::normalize(camera.focus_point(camera.sensor_point(gx + 0.5, gy + 0.5)) - x0);
    const std::optional<Hit> hit = scene.intersect(x0, dir, -1);
    const Sphere& light = scene.spheres[light_sphere];
    if (!hit) return false;
    const Vec3 n_light = glm::normalize(hit->position - light.center);
    const std::vector<PathPoint> direct = {{light.center + n_light * light.radius, n_light, light_sphere, VertexRole::Light},
                                           {hit->position, hit->normal, hit->sphere, VertexRole::Surface},
                                           {x0, camera.axis(), -1, VertexRole::Lens}};
    const PathPdfs d = path_pdfs(scene, camera, LightSampler(scene), direct);
    const double n_paths = camera.pixel_count();
    const double r2 = glm::dot(direct[1].p - direct[0].p, direct[1].p - direct[0].p);
    std::printf("\n7. Direct light at pixel (%d, %d): the ray through the lens centre meets the %s at x1 = (%.2f, %.2f, %.2f),\n",
                gx, gy, hit->sphere == light_sphere ? "light" : "ceiling", hit->position.x, hit->position.y,
                hit->position.z);
    std::printf("   %.2f from the light point y0 that faces it; N = %d x %d = %.0f light subpaths per pass\n\n",
                std::sqrt(r2), camera.width(), camera.height(), n_paths);
    print_densities(d, n_paths);
    return true;
}

// Section 6: the same path's weights with Russian roulette played on leaving a
// surface (the lesson, path_pdfs) and on arriving at it (the original,
// roulette_at_arrival; both pdfs in table 2).
void print_roulette_placements(const Scene& scene, const ConnectionRecord& r) {
    const PathPdfs& leaving = r.pdfs;
    const PathPdfs arriving = roulette_at_arrival(scene, r.path, r.pdfs);
    const int k = leaving.length();
    std::printf("\n6. The same path's weights with Russian roulette played on leaving a surface (the lesson) and on\n"
                "   arriving at it (the original), from the pdfs of table 2\n\n");
    std::printf("| strategy | power w, leaving (the lesson) | power w, arriving (the original) |"
                " balance w, leaving | balance w, arriving |\n");
    std::printf("|---|--:|--:|--:|--:|\n");
    double sums[4] = {};
    for (int s = 0; s <= k + 1; ++s) {
        const double w[4] = {mis_weight(leaving, s, Heuristic::Power), mis_weight(arriving, s, Heuristic::Power),
                             mis_weight(leaving, s, Heuristic::Balance), mis_weight(arriving, s, Heuristic::Balance)};
        for (int j = 0; j < 4; ++j) sums[j] += w[j];
        std::printf("| (%d, %d) | %.12f | %.12f | %.12f | %.12f |\n", s, k + 1 - s, w[0], w[1], w[2], w[3]);
    }
    std::printf("| all strategies | %.12f | %.12f | %.12f | %.12f |\n", sums[0], sums[1], sums[2], sums[3]);
}

// Section 0: one sample's two subpaths and what every join (s, t) gave: the
// lesson's inspection of pixel (420, 380), pass 8 (7 eye and 5 light vertices).
void print_sample_joins(const Scene& scene) {
    const InspectRequest request{420, 380, 8, Heuristic::Power};
    const SampleInspection in = inspect_sample(scene, request);
    const int n_eye = int(in.eye.size()), n_light = int(in.light.size());
    std::printf("0. One sample's strategies: pixel (%d, %d), sample %lld of scenes/cornell.toml, %d eye and %d light"
                " vertices\n\n", request.px, request.py, static_cast<long long>(request.sample), n_eye, n_light);
    std::printf("| vertex | position | on |\n|---|---|---|\n");
    using Side = InspectedConnection::Side;
    for (const Side side : {Side::Eye, Side::Light})
        for (int i = 0; i < (side == Side::Eye ? n_eye : n_light); ++i) {
            const Vec3 p = in.point({side, i}).p;
            std::printf("| %c%d | (%.3f, %.3f, %.3f) | %s |\n", side == Side::Eye ? 'x' : 'y', i, p.x, p.y, p.z,
                        vertex_kind_name(in.kind({side, i})));
        }
    std::printf("\n| s \\ t |");
    for (int t = 0; t <= n_eye; ++t) std::printf(" t = %d |", t);
    std::printf("\n|---|");
    for (int t = 0; t <= n_eye; ++t) std::printf("---|");
    std::printf("\n");
    for (int s = 0; s <= n_light; ++s) {
        std::printf("| s = %d |", s);
        for (int t = 0; t <= n_eye; ++t) {
            char cell[48] = "no path";  // s + t < 2, (0, 1), (1, 0)
            if (s + t >= 2)
                std::snprintf(cell, sizeof cell, "%s", s == 0 ? "not on a light" : "no crossing");
            for (const InspectedConnection& c : in.connections) {
                if (c.strategy.s != s || c.strategy.t != t) continue;
                if (c.status == ConnectionStatus::Contributes)
                    std::snprintf(cell, sizeof cell, "adds, w = %.3f", c.weight_under(Heuristic::Power));
                else
                    std::snprintf(cell, sizeof cell, "%s", connection_status_name(c.status));
            }
            std::printf(" %s |", cell);
        }
        std::printf("\n");
    }
    std::printf("\nw: the power heuristic's weight; blocked: the shadow ray hit a surface; specular: the join would touch\n"
                "a mirror or glass vertex; not on a light: x_(t-1) does not lie on a light; no crossing: no light segment\n"
                "from y_(s-2) crossed the lens\n");
}

}  // namespace

int main() {
    const Scene scene = load_scene("scenes/cornell.toml");
    const Camera camera(scene.camera);
    const std::optional<Example> example = find_example(scene, camera);
    if (!example) {
        std::fprintf(stderr, "build/chapters/bdpt: no path for the example in 100000 samples\n");
        return 1;
    }
    const ConnectionRecord& r = example->r;
    print_sample_joins(scene);
    print_path(scene, *example);
    print_pdfs(scene, r);

    std::printf("\n3. Every strategy's p_s = light[0] ... light[s-1] * eye[s] ... eye[k], and the weights: from the p_s,\n");
    std::printf("   and by the ratio recurrence (mis_weight)\n\n");
    print_weights(r.pdfs, r.strategy.s, r.pdfs.length());
    print_recurrence(r.pdfs, r.strategy.s);
    print_contribution(scene, camera, r);

    print_roulette_placements(scene, r);

    if (!direct_light_study(scene, camera, r.path[0].sphere)) return 1;
    lens_study(scene, camera);
    return 0;
}
