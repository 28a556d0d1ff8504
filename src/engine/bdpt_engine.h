// The BDPT made fast (chapter "Making it fast"): the same estimate as the
// lesson's bdpt_lesson_pixel() (src/bdpt/bdpt.h), from other code.
#pragma once
#include "bdpt/bdpt.h"

namespace edubpt {

// One sample for pixel (px, py), as bdpt_lesson_pixel() makes it (to 1e-9,
// tests/test_engine.cpp), but with the engine's cached MIS sums, its four
// light vertices per register and its shadow rays four at a time.
Vec3 bdpt_pixel(const BdptContext& bc, int px, int py, SampleContext& ctx);
// The same for a whole row, four samples in flight (one per AVX lane): out[px]
// and the splats bit for bit bdpt_pixel()'s, for every pixel of the row.
void bdpt_pixels_of_row(const BdptContext& bc, RowContext& row, Vec3* out);

}  // namespace edubpt
