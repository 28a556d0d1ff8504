// build/chapters/path_tracing: the path tracer inside a white furnace, a closed
// diffuse sphere that emits Le and reflects rho everywhere. The exact radiance
// is Le (1 + rho + rho^2 + ...) = Le / (1 - rho); the path tracer must find it.
#include <cstdio>

#include "core/film.h"
#include "core/render_loop.h"
#include "core/sampling.h"
#include "path_tracing/path_tracer.h"

using namespace edubpt;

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
            const Vec3 dir = sample_uniform_sphere(ctx.rng.uniform(), ctx.rng.uniform());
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
    return 0;
}
