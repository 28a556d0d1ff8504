// Chapter "path tracing" (パストレーシング): the reference path tracer of the
// lecture. Iterative, no recursion, no light sampling: a path scores only when
// it hits an emitter, so it is the plain estimator of the rendering equation.
#pragma once
#include "camera/camera.h"
#include "core/render_loop.h"
#include "core/material.h"

namespace edubpt {

// A camera path in progress: the ray of its next segment and what it carries.
struct PathState {
    Ray ray;                // from the last vertex (the lens point at first)
    Vec3 throughput;        // W / pdfs so far, times f cos / p of each vertex
    Vec3 radiance;          // what the path has scored
    int segments = 0;
};

// The first segment of a camera path for pixel (px, py): a sensor point x_I and a
// lens point x0, the ray from x0 through the focus point, and its weight.
struct CameraRay {
    Vec3 origin, dir;
    double weight;  // W cos^2(theta) / |x0 - x_I|^2 / (p_pixel p_lens)
};

// ANCHOR: sample_camera_ray
inline CameraRay sample_camera_ray(const Camera& camera, double px, double py, Rng& rng) {
    // x_I uniform in the pixel (p = 1 / pixel area), x0 uniform on the lens.
    const auto [u, v] = rng.uniform2();
    const Vec3 x_sensor = camera.sensor_point(px + u, py + v);
    const Vec3 x0 = camera.sample_lens(rng);
    const Vec3 dir = glm::normalize(camera.focus_point(x_sensor) - x0);

    // W cos^2(theta) / |x0 - x_I|^2 / (p_sensor p_lens)      (lecture Part 3)
    // with |x0 - x_I| cos(theta) = (x0 - x_I).axis, so no square root is needed.
    const Vec3 to_lens = x0 - x_sensor;
    const double axial = glm::dot(to_lens, camera.axis()), d2 = length_squared(to_lens);
    const double weight = camera.sensitivity() * (axial * axial) / (d2 * d2) * camera.pixel_area() /
                          camera.lens_pdf_a();
    return {x0, dir, weight};
}
// ANCHOR_END: sample_camera_ray

// The path in PathState form, counting its lens sample.
PathState start_camera_path(const Camera& camera, int px, int py, Rng& rng, SampleCounters& counters);

// After the path's ray has hit `hit`: add the emission seen there, then either
// end the path (false) or sample its next segment.
bool continue_path(const Scene& scene, const Hit& hit, PathState& path, Rng& rng);

// One sample of pixel (px, py): an unbiased estimate of its measurement I_j.
Vec3 path_trace_pixel(const Scene& scene, const Camera& camera, int px, int py,
                      SampleContext& ctx);

// Radiance arriving at `origin` (on sphere `from_sphere`, -1 for none) from
// direction -dir, estimated by a path that starts with `throughput` and has
// already `segments` segments. Shared by the pixel estimator and the tests.
Vec3 trace_radiance(const Scene& scene, Vec3 origin, Vec3 dir, int from_sphere,
                    Vec3 throughput, int segments, SampleContext& ctx);

}  // namespace edubpt
