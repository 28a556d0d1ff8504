// build/chapters/light_tracing: a camera inside a lossless glass ball inside a
// white furnace (scenes/camera-in-glass-furnace.toml), where the radiance at the
// lens is eta^2 = 2.25 times the furnace's. The mean over the image by the path
// tracer, by the lesson's light tracer (light subpaths not scaled at a
// refraction), and by the same light tracer with the original's rule (its
// lighttracing.h multiplies a refracted light subpath by nnt2 = (eta_t / eta_o)^2).
#include <cmath>
#include <cstdio>

#include "core/material.h"
#include "core/scene_file.h"
#include "light_tracing/light_tracer.h"
#include "path_tracing/path_tracer.h"

using namespace edubpt;

namespace {

// The t = 0 score of one light subpath, as light_trace_lens_hits makes it, but
// with the original's factor nnt2 = (eta_t / eta_o)^2 at every refraction: the
// sum of beta W' / N over its lens crossings (N light subpaths per pass).
double lens_hits_scaled_at_refraction(const Scene& scene, const Camera& camera, const LightSampler& lights,
                                      Rng& rng) {
    const LightSubpathStart start = start_light_subpath(scene, lights, rng);
    Vec3 dir = start.dir, beta = start.throughput, origin = start.y0.p;
    int from = start.y0.sphere;
    double score = 0;
    while (true) {
        const auto hit = scene.intersect(origin, dir, from);
        if (const auto x0 = camera.intersect_lens(origin, dir, hit ? hit->t : INFINITY))
            if (const auto proj = camera.project(*x0, origin)) score += beta.y * camera.importance(*proj);
        if (!hit) break;
        const Sphere& s = scene.spheres[hit->sphere];
        const Vec3 wo = -dir;
        if (!scatter_light_subpath(scene, *hit, dir, beta, rng)) break;
        const bool refracted = s.material == Material::Glass && glm::dot(wo, hit->normal) * glm::dot(dir, hit->normal) < 0;
        if (refracted) {
            const GlassInterface g = glass_interface(s, hit->normal, wo);
            beta *= (g.eta_t * g.eta_t) / (g.eta_o * g.eta_o);  // the original's nnt2
        }
        origin = hit->position;
        from = hit->sphere;
    }
    return score / camera.pixel_count();
}

struct Mean {
    double mean, se;
};

// The mean and standard error of n samples of `one`.
template <class Sample>
Mean mean_of(long n, Sample&& one) {
    double sum = 0, sum2 = 0;
    for (long i = 0; i < n; ++i) {
        const double v = one();
        sum += v, sum2 += v * v;
    }
    const double mean = sum / n;
    return {mean, std::sqrt((sum2 / n - mean * mean) / (n - 1))};
}

}  // namespace

int main() {
    const Scene scene = load_scene("scenes/camera-in-glass-furnace.toml");
    const Camera camera(scene.camera);
    const LightSampler lights(scene);
    const long n_pt = 200000, n_lt = 10000000;
    SampleCounters counters;
    SplatBuffer splats;

    // The path tracer: one sample of a pixel chosen uniformly estimates the image's mean.
    SampleContext pt{Rng(1, 0), counters, splats, 0};
    const Mean eye = mean_of(n_pt, [&] {
        const int px = static_cast<int>(pt.rng.uniform() * camera.width());
        const int py = static_cast<int>(pt.rng.uniform() * camera.height());
        return path_trace_pixel(scene, camera, px, py, pt).y;
    });
    // The lesson's light tracer: one light subpath's splats, summed, estimate the
    // image's mean (a pass of N subpaths adds N of them to N pixels).
    SampleContext lt{Rng(1, 1), counters, splats, 0};
    const Mean lesson = mean_of(n_lt, [&] {
        splats.clear();
        light_trace_lens_hits(scene, camera, lights, lt);
        double sum = 0;
        for (const auto& e : splats.entries()) sum += e.value.y;
        return sum;
    });
    Rng original_rng(1, 2);
    const Mean original = mean_of(n_lt, [&] { return lens_hits_scaled_at_refraction(scene, camera, lights, original_rng); });

    std::printf("A camera inside a lossless glass ball (eta = 1.5) inside a white furnace (Le = 0.5, rho = 0.5):\n");
    std::printf("scenes/camera-in-glass-furnace.toml, the mean of the image (%dx%d), seed 1\n\n", camera.width(),
                camera.height());
    std::printf("| estimator | samples | image mean | std. error | ratio to the path tracer |\n");
    std::printf("|---|--:|--:|--:|--:|\n");
    const struct { const char* name; long n; Mean m; } rows[] = {
        {"path tracing (eye subpath times (eta_o/eta_t)^2 at a refraction)", n_pt, eye},
        {"light tracing, t = 0, this code (light subpath not scaled)", n_lt, lesson},
        {"light tracing, t = 0, the original's nnt2 = (eta_t/eta_o)^2", n_lt, original},
    };
    for (const auto& r : rows) {
        const double ratio = r.m.mean / eye.mean;
        const double ratio_se = ratio * std::hypot(r.m.se / r.m.mean, eye.se / eye.mean);
        std::printf("| %s | %ld | %.5f | %.5f | %.3f +- %.3f |\n", r.name, r.n, r.m.mean, r.m.se, ratio, ratio_se);
    }
    std::printf("\nlight-tracing contributions rejected (not finite, or negative): %llu\n",
                static_cast<unsigned long long>(counters.non_finite + counters.negative));
    return 0;
}
