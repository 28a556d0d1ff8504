// The path tracer made fast (chapter "Making it fast"): four camera paths in
// flight, one per AVX lane (src/engine/lanes.h), each computing what
// path_trace_pixel() computes for its pixel, bit for bit.
#pragma once
#include "camera/camera.h"
#include "engine/camera_lanes.h"
#include "core/render_loop.h"
#include "engine/scene_lanes.h"
#include "engine/surface_lanes.h"
#include "path_tracing/path_tracer.h"

namespace edubpt {

// sample_camera_ray() (src/path_tracing/path_tracer.h) for four pixels at once,
// lane k from its pixel's stream: the same operations in the same order, so
// that every lane has the bits of the one-ray form (tests/test_path_tracing.cpp).
struct CameraRays {
    LaneVec3 origin, dir;
    Lanes weight;
};
inline CameraRays sample_camera_rays(const Camera& camera, Lanes px, Lanes py, LaneRng& rng) {
    const auto [u, v] = rng.uniform2();
    const LaneVec3 x_sensor = CameraLanes::sensor_point(camera, px + u, py + v);
    const LaneVec3 x0 = CameraLanes::sample_lens(camera, rng);
    const LaneVec3 dir = normalize(CameraLanes::focus_point(camera, x_sensor) - x0);
    const LaneVec3 to_lens = x0 - x_sensor;
    const Lanes axial = dot(to_lens, camera.axis()), d2 = length_squared(to_lens);
    const Lanes weight = camera.sensitivity() * (axial * axial) / (d2 * d2) * camera.pixel_area() /
                         camera.lens_pdf_a();
    return {x0, dir, weight};
}

// A row's camera rays, pixel after pixel, made four pixels at a time with
// sample_camera_rays (each lane from its pixel's own stream) and handed out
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
            for (int j = 0; j < 4; ++j) set_lane_stream(rng_, j, row_.pixel_rng(px + j));
            rays_ = sample_camera_rays(camera_, splat(px) + Lanes{0, 1, 2, 3}, splat(row_.py), rng_);
        }
        const int j = px - first_;  // this pixel's lane
        return {{lane(rays_.origin, j), lane(rays_.dir, j), rays_.weight[j]}, lane_rng_stream(rng_, j)};
    }

private:
    const Camera& camera_;
    const RowContext& row_;
    CameraRays rays_{};
    LaneRng rng_{};
    int first_ = 0;  // pixel of lane 0 of rays_
};


// path_trace_pixel() for a whole row, four paths in flight at once: out[px] is
// bit for bit what path_trace_pixel() returns for (px, row.py).
void path_trace_row(const SceneLanes& lanes, const Camera& camera, RowContext& row, Vec3* out);

}  // namespace edubpt
