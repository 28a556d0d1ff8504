#include "path_tracing/path_tracer.h"

#include "core/material.h"
#include "russian_roulette/roulette_step.h"

namespace edubpt {

// ANCHOR: path_trace_pixel
PathState start_camera_path(const Camera& camera, int px, int py, Rng& rng, SampleCounters& counters) {
    const CameraRay ray = sample_camera_ray(camera, double(px), double(py), rng);
    if (!camera.is_pinhole()) ++counters.lens_samples;
    PathState path;
    path.ray.origin = ray.origin;
    path.ray.dir = ray.dir;
    path.throughput = Vec3(ray.weight);
    return path;
}

Vec3 path_trace_pixel(const Scene& scene, const Camera& camera, int px, int py,
                      SampleContext& ctx) {
    const PathState path = start_camera_path(camera, px, py, ctx.rng, ctx.counters);
    return trace_radiance(scene, path.ray.origin, path.ray.dir, -1, path.throughput, 0, ctx);
}
// ANCHOR_END: path_trace_pixel

// ANCHOR: trace_radiance
Vec3 trace_radiance(const Scene& scene, Vec3 origin, Vec3 dir, int from_sphere,
                    Vec3 throughput, int segments, SampleContext& ctx) {
    PathState path{{origin, dir, from_sphere}, throughput, Vec3(), segments};
    while (true) {
        ++ctx.counters.rays;
        const auto hit = scene.intersect(path.ray.origin, path.ray.dir, path.ray.from_sphere);
        if (!hit) break;  // the background is black
        if (!continue_path(scene, *hit, path, ctx.rng)) break;
    }
    return path.radiance;
}

bool continue_path(const Scene& scene, const Hit& hit, PathState& path, Rng& rng) {
    const RenderSettings& settings = scene.render;
    ++path.segments;
    const Sphere& s = scene.spheres[hit.sphere];
    const bool from_outside = glm::dot(path.ray.dir, hit.normal) < 0;
    if (s.is_emitter() && from_outside != s.emits_inward)
        path.radiance += path.throughput * s.emission;  // Le(x -> previous vertex)

    if (settings.max_path_length > 0 && path.segments >= settings.max_path_length) return false;
    // Russian roulette (lecture 1.1), q = the largest reflectance.
    if (settings.russian_roulette && !roulette_step(continuation_probability(s), rng, path.throughput)) return false;
    const auto [u1, u2] = rng.uniform2();
    const double u3 = rng.uniform();
    const BsdfSample bs = sample_bsdf(s, hit.normal, -path.ray.dir, u1, u2, u3, SubpathKind::Eye);
    path.throughput *= bs.weight;
    if (is_black(path.throughput)) return false;
    path.ray.origin = hit.position;
    path.ray.dir = bs.wi;
    path.ray.from_sphere = hit.sphere;
    return true;
}
// ANCHOR_END: trace_radiance

}  // namespace edubpt
