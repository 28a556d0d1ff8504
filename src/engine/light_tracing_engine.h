// The light tracers made fast (chapter "Making it fast", section "The light
// tracers in the engine"): light_trace_lens_hits() (t = 0) and
// light_trace_connect() (t = 1) of src/light_tracing/light_tracer.h for a whole
// row, four light subpaths in flight (one per AVX lane), their rays intersected
// four at once (SceneLanes::nearest_hits) and, for t = 1, their shadow rays to the
// lens tested eight at a time with AVX-512, four without (SceneLanes::visible_segments). Each lane draws from
// its own pixel's stream what the lesson draws, and every splat lands in its
// pixel's buffer, which join the row's in pixel order: the same splats, in the
// same order, as one light subpath at a time (tests/test_light_tracing_engine.cpp).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "camera/camera.h"
#include "core/render_loop.h"
#include "engine/scene_lanes.h"
#include "engine/surface_lanes.h"
#include "light_tracing/light_tracer.h"

namespace edubpt {

// What the light tracers read, made once: the lesson's light sampler (for the
// lesson's one-subpath form too), the scene in lanes, its spheres' rows
// (surface_lanes.h), and the spheres that hold every lens point when that is one
// mask. `scene` and `camera` must outlive it.
struct LightTracerEngineContext {
    LightTracerEngineContext(const Scene& scene, const Camera& camera);
    const Scene& scene;
    const Camera& camera;
    LightSampler lights;
    SceneLanes scene_lanes;
    std::vector<SurfaceRow> rows;
    std::optional<std::uint64_t> lens_enclosing;
};

// light_trace_lens_hits() for every pixel of the row (its light subpath index):
// out[px] = 0, the splats those of one light subpath at a time, pixel after pixel.
void light_trace_lens_hits_row(const LightTracerEngineContext& lt, RowContext& row, Vec3* out);
// light_trace_connect() the same way.
void light_trace_connect_row(const LightTracerEngineContext& lt, RowContext& row, Vec3* out);

}  // namespace edubpt
