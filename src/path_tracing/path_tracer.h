// Chapter "path tracing" (パストレーシング): the reference path tracer of the
// lecture. Iterative, no recursion, no light sampling: a path scores only when
// it hits an emitter, so it is the plain estimator of the rendering equation.
#pragma once
#include "camera/camera.h"
#include "core/render_loop.h"

namespace edubpt {

// One sample of pixel (px, py): an unbiased estimate of its measurement I_j.
Vec3 path_trace_pixel(const Scene& scene, const Camera& camera, int px, int py,
                      SampleContext& ctx);

// Radiance arriving at `origin` (on sphere `from_sphere`, -1 for none) from
// direction -dir, estimated by a path that starts with `throughput` and has
// already `segments` segments. Shared by the pixel estimator and the tests.
Vec3 trace_radiance(const Scene& scene, Vec3 origin, Vec3 dir, int from_sphere,
                    Vec3 throughput, int segments, SampleContext& ctx);

}  // namespace edubpt
