#include "path_tracing/path_tracer.h"

#include "core/material.h"

namespace edubpt {

// ANCHOR: path_trace_pixel
Vec3 path_trace_pixel(const Scene& scene, const Camera& camera, int px, int py,
                      SampleContext& ctx) {
    // x_I uniform in the pixel (p = 1 / pixel area), x0 uniform on the lens.
    const Vec3 x_sensor = camera.sensor_point(px + ctx.rng.uniform(), py + ctx.rng.uniform());
    const Vec3 x0 = camera.sample_lens(ctx.rng);
    if (!camera.is_pinhole()) ++ctx.counters.lens_samples;
    const Vec3 dir = normalize(camera.focus_point(x_sensor) - x0);

    // W cos^2(theta) / |x0 - x_I|^2 / (p_sensor p_lens)      (lecture Part 3)
    const Vec3 to_lens = x0 - x_sensor;
    const double cos_theta = dot(normalize(to_lens), camera.axis());
    const double weight = camera.sensitivity() * cos_theta * cos_theta /
                          length_squared(to_lens) * camera.pixel_area() / camera.lens_pdf_a();
    return trace_radiance(scene, x0, dir, -1, Vec3(weight), 0, ctx);
}
// ANCHOR_END: path_trace_pixel

// ANCHOR: trace_radiance
Vec3 trace_radiance(const Scene& scene, Vec3 origin, Vec3 dir, int from_sphere,
                    Vec3 throughput, int segments, SampleContext& ctx) {
    const RenderSettings& settings = scene.render;
    Vec3 radiance;
    while (true) {
        ++ctx.counters.rays;
        const auto hit = scene.intersect(origin, dir, from_sphere);
        if (!hit) break;  // the background is black
        ++segments;
        const Sphere& s = scene.spheres[hit->sphere];
        const bool from_outside = dot(dir, hit->normal) < 0;
        if (s.is_emitter() && from_outside != s.emits_inward)
            radiance += throughput * s.emission;  // Le(x -> previous vertex)

        if (settings.max_path_length > 0 && segments >= settings.max_path_length) break;
        if (settings.russian_roulette) {  // lecture 1.1: q = max reflectance
            const double q = continuation_probability(s);
            if (ctx.rng.uniform() >= q) break;
            throughput *= 1.0 / q;
        }
        const double u1 = ctx.rng.uniform(), u2 = ctx.rng.uniform(), u3 = ctx.rng.uniform();
        const BsdfSample bs = sample_bsdf(s, hit->normal, -dir, u1, u2, u3, SubpathKind::Eye);
        throughput *= bs.weight;
        if (is_black(throughput)) break;
        origin = hit->position;
        dir = bs.wi;
        from_sphere = hit->sphere;
    }
    return radiance;
}
// ANCHOR_END: trace_radiance

}  // namespace edubpt
