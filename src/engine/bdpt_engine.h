// The BDPT made fast (chapter "Making it fast"): the same estimate as the
// lesson's bdpt_lesson_pixel() (src/bdpt/bdpt.h), from other code.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "bdpt/bdpt.h"
#include "engine/scene_lanes.h"

namespace edubpt {

// The lesson's BdptContext and what the engine derives from it once: the scene
// in lanes, and the spheres that hold every point of the lens, and of each light
// sphere (by index), when that is one mask (SceneLanes::enclosing_ball), so that
// the subpaths' first vertices need no enclosing_spheres() of their own.
// `lesson` must outlive it.
struct BdptEngineContext {
    explicit BdptEngineContext(const BdptContext& lesson);
    const BdptContext& lesson;
    const Scene& scene;
    const Camera& camera;
    const LightSampler& lights;
    const BdptSettings& settings;
    SceneLanes scene_lanes;
    std::optional<std::uint64_t> lens_enclosing;
    std::vector<std::optional<std::uint64_t>> light_enclosing;
};

// One sample for pixel (px, py), as bdpt_lesson_pixel() makes it (to 1e-9,
// tests/test_engine.cpp), but with the engine's cached MIS sums, its four
// light vertices per register and its shadow rays four at a time.
Vec3 bdpt_pixel(const BdptEngineContext& bc, int px, int py, SampleContext& ctx);
// The same for a whole row, four samples in flight (one per AVX lane): out[px]
// and the splats bit for bit bdpt_pixel()'s, for every pixel of the row.
void bdpt_pixels_of_row(const BdptEngineContext& bc, RowContext& row, Vec3* out);
// Both forms for render_passes, on an engine context of their own made from
// `lesson`, which must outlive the estimator.
PixelEstimator bdpt_engine_estimator(const BdptContext& lesson);

}  // namespace edubpt
