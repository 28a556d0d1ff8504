// Chapter "path tracing" (パストレーシング): the reference path tracer of the
// lecture. Iterative, no recursion, no light sampling: a path scores only when
// it hits an emitter, so it is the plain estimator of the rendering equation.
#pragma once
#include "camera/camera.h"
#include "core/render_loop.h"
#include "core/surface_lanes.h"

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
// T is double, or Lanes for four pixels at once with a LaneRng (four_paths.cpp).
template <class T> struct CameraRayOf {
    Vec3Of<T> origin, dir;
    T weight;  // W cos^2(theta) / |x0 - x_I|^2 / (p_pixel p_lens)
};
using CameraRay = CameraRayOf<double>;

// ANCHOR: sample_camera_ray
template <class T, class R>
CameraRayOf<T> sample_camera_ray(const Camera& camera, T px, T py, R& rng) {
    // x_I uniform in the pixel (p = 1 / pixel area), x0 uniform on the lens.
    const T u = rng.uniform(), v = rng.uniform();
    const Vec3Of<T> x_sensor = camera.sensor_point(px + u, py + v);
    const Vec3Of<T> x0 = camera.sample_lens(rng);
    const Vec3Of<T> dir = normalize(camera.focus_point(x_sensor) - x0);

    // W cos^2(theta) / |x0 - x_I|^2 / (p_sensor p_lens)      (lecture Part 3)
    // with |x0 - x_I| cos(theta) = (x0 - x_I).axis, so no square root is needed.
    const Vec3Of<T> to_lens = x0 - x_sensor;
    const T axial = dot(to_lens, camera.axis()), d2 = length_squared(to_lens);
    const T weight = camera.sensitivity() * (axial * axial) / (d2 * d2) * camera.pixel_area() /
                     camera.lens_pdf_a();
    return {x0, dir, weight};
}
// ANCHOR_END: sample_camera_ray

// A row's camera rays, pixel after pixel, made four pixels at a time with
// sample_camera_ray<Lanes> (each lane from its pixel's own stream) and handed out
// one by one: for the four-lane loops of the path tracer and the BDPT.
class RowCameraRays {
public:
    RowCameraRays(const Camera& camera, const RowContext& row) : camera_(camera), row_(row) {}
    // The ray of pixel px, the next pixel of the row after the last one asked for
    // (0 first), and the pixel's stream as it stands after the ray's draws.
    struct Start {
        CameraRay ray;
        Rng stream;
    };
    Start next(int px) {
        if (px % 4 == 0) {
            first_ = px;
            for (int j = 0; j < 4; ++j) rng_.state[j] = row_.pixel_rng(px + j).state();
            rays_ = sample_camera_ray(camera_, splat(px) + Lanes{0, 1, 2, 3}, splat(row_.py), rng_);
        }
        const int j = px - first_;  // this pixel's lane
        return {{lane(rays_.origin, j), lane(rays_.dir, j), rays_.weight[j]}, lane_rng_stream(rng_, j)};
    }

private:
    const Camera& camera_;
    const RowContext& row_;
    CameraRayOf<Lanes> rays_{};
    LaneRng rng_{};
    int first_ = 0;  // pixel of lane 0 of rays_
};

// The path in PathState form, counting its lens sample.
PathState start_camera_path(const Camera& camera, int px, int py, Rng& rng, SampleCounters& counters);

// After the path's ray has hit `hit`: add the emission seen there, then either
// end the path (false) or sample its next segment.
bool continue_path(const Scene& scene, const Hit& hit, PathState& path, Rng& rng);

// One sample of pixel (px, py): an unbiased estimate of its measurement I_j.
Vec3 path_trace_pixel(const Scene& scene, const Camera& camera, int px, int py,
                      SampleContext& ctx);

// The same samples for a whole row, four paths in flight at once (for speed):
// out[px] is bit for bit what path_trace_pixel() returns for (px, row.py).
void path_trace_row(const Scene& scene, const Camera& camera, RowContext& row, Vec3* out);

// Radiance arriving at `origin` (on sphere `from_sphere`, -1 for none) from
// direction -dir, estimated by a path that starts with `throughput` and has
// already `segments` segments. Shared by the pixel estimator and the tests.
Vec3 trace_radiance(const Scene& scene, Vec3 origin, Vec3 dir, int from_sphere,
                    Vec3 throughput, int segments, SampleContext& ctx);

}  // namespace edubpt
