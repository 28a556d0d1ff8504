// build/chapters/path_tracing: the path tracer inside a white furnace, a closed
// diffuse sphere that emits Le and reflects rho everywhere. The exact radiance
// is Le (1 + rho + rho^2 + ...) = Le / (1 - rho); the path tracer must find it.
// Then the glass ball of scenes/cornell.toml seen along one ray, with reflection
// chosen with the Fresnel probability F (this code) and with 1/2 (the original's
// BDPT): the same mean, other variances.
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/film.h"
#include "core/material.h"
#include "core/render_loop.h"
#include "core/sampling.h"
#include "core/scene_file.h"
#include "path_tracing/path_tracer.h"
#include "russian_roulette/roulette_step.h"

using namespace edubpt;

namespace {

// Radiance arriving at `origin` from -dir, where dir meets the glass ball. At
// each glass vertex reflection is chosen with probability `choose` (F, as
// sample_bsdf does, or 1/2), the throughput weighted by F / choose or
// (1 - F) / (1 - choose); once the path has left the glass, the path tracer
// goes on (trace_radiance).
Vec3 through_glass(const Scene& scene, Vec3 origin, Vec3 dir, bool half, SampleContext& ctx) {
    Vec3 throughput(1.0);
    int from = -1, segments = 0;
    while (true) {
        const auto hit = scene.intersect(origin, dir, from);
        if (!hit) return Vec3(0);
        const Sphere& s = scene.spheres[hit->sphere];
        if (s.material != Material::Glass) return trace_radiance(scene, origin, dir, from, throughput, segments, ctx);
        ++segments;
        if (!roulette_step(continuation_probability(s), ctx.rng, throughput)) return Vec3(0);
        const GlassInterface g = glass_interface(s, hit->normal, -dir);
        const double choose = half && !g.total_internal_reflection ? 0.5 : g.fresnel;
        if (ctx.rng.uniform() < choose) {
            throughput *= s.reflectance * (g.fresnel / choose);
            dir = reflect(-dir, hit->normal);
        } else {
            throughput *= s.reflectance * ((1 - g.fresnel) / (1 - choose) * (g.eta_o * g.eta_o) / (g.eta_t * g.eta_t));
            dir = refract(-dir, g);
        }
        origin = hit->position;
        from = hit->sphere;
    }
}

// The glass ball of scenes/cornell.toml along one ray from the lens centre, by
// the path tracer and with both choices at the glass.
void glass_choice() {
    const Scene scene = load_scene("scenes/cornell.toml");
    const Sphere* ball = nullptr;
    for (const Sphere& s : scene.spheres)
        if (s.material == Material::Glass) ball = &s;
    const Vec3 origin = scene.camera.sensor_center + scene.camera.direction * scene.camera.sensor_to_lens;
    // Aimed beside the centre, 0.95 radii off: incidence 72 degrees, F = 0.19.
    const Vec3 dir = glm::normalize(ball->center + Vec3(0.95 * ball->radius, 0, 0) - origin);
    const long n = 1000000;
    std::printf("\nThe glass ball of scenes/cornell.toml along one ray from the lens centre, aimed 0.95 radii beside\n");
    std::printf("its centre: the radiance (mean of R, G, B), %ld paths per row, seed 1\n\n", n);
    std::printf("| glass chooses reflection with | mean | std. error | variance | std. error of the variance |"
                " z against the first row |\n");
    std::printf("|---|---:|---:|---:|---:|---:|\n");
    double first_mean = 0, first_se = 0;
    const char* names[] = {"F: the path tracer (trace_radiance)", "F: this code's choice, step by step",
                           "1/2: the original code's choice"};
    for (int row = 0; row < 3; ++row) {
        SampleCounters counters;
        SplatBuffer splats;
        SampleContext ctx{Rng(1, 100 + row), counters, splats, 0};
        std::vector<double> values(n);
        double sum = 0;
        for (long i = 0; i < n; ++i) {
            const Vec3 L = row == 0 ? trace_radiance(scene, origin, dir, -1, Vec3(1.0), 0, ctx)
                                    : through_glass(scene, origin, dir, row == 2, ctx);
            values[i] = (L.x + L.y + L.z) / 3;
            sum += values[i];
        }
        const double mean = sum / n;
        double m2 = 0, m4 = 0;
        for (double v : values) {
            const double d2 = (v - mean) * (v - mean);
            m2 += d2, m4 += d2 * d2;
        }
        m2 /= n, m4 /= n;
        const double variance = m2 * n / (n - 1), se = std::sqrt(variance / n);
        const double variance_se = std::sqrt((m4 - m2 * m2) / n);
        if (row == 0) first_mean = mean, first_se = se;
        const double z = row == 0 ? 0.0 : (mean - first_mean) / std::sqrt(se * se + first_se * first_se);
        std::printf("| %s | %.5f | %.5f | %.5f | %.5f | %.2f |\n", names[row], mean, se, variance, variance_se, z);
    }
}

}  // namespace

int main() {
    const double le = 1.0;
    const int n = 200000;
    std::printf("white furnace, Le = %g, %d paths per row, Russian roulette q = rho\n\n", le, n);
    std::printf("%6s %12s %12s %12s %8s %14s\n", "rho", "exact", "estimate", "std error", "z", "segments/path");
    for (double rho : {0.0, 0.5, 0.8, 0.9, 0.95, 0.99}) {
        Scene scene;
        Sphere room;
        room.radius = 100;
        room.emission = Vec3(le);
        room.reflectance = Vec3(rho);
        scene.spheres = {room};
        scene.camera.sensor_center = Vec3{0, 0, 0};
        scene.prepare();
        SampleCounters counters;
        SplatBuffer splats;
        SampleContext ctx{Rng(1, 0), counters, splats, 0};
        double sum = 0, sum_sq = 0;
        for (int i = 0; i < n; ++i) {
            const auto [u1, u2] = ctx.rng.uniform2();
            const Vec3 dir = sample_uniform_sphere(u1, u2);
            const double L = trace_radiance(scene, Vec3{10, -20, 5}, dir, -1, Vec3(1.0), 0, ctx).y;
            sum += L;
            sum_sq += L * L;
        }
        const double mean = sum / n, var = (sum_sq / n - mean * mean) * n / (n - 1);
        const double se = std::sqrt(var / n), exact = le / (1 - rho);
        // With rho = 0 every path sees exactly Le: zero variance, no z to print.
        const double z = se > 0 ? (mean - exact) / se : 0.0;
        std::printf("%6.2f %12.4f %12.4f %12.4f %8.2f %14.2f\n", rho, exact, mean, se, z,
                    double(counters.rays) / n);
    }
    glass_choice();
    return 0;
}
