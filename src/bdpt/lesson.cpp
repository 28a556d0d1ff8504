#include "bdpt/bdpt.h"

namespace edubpt {

// Placeholder until the lesson's BDPT lands: the engine's one-sample form.
Vec3 bdpt_lesson_pixel(const BdptContext& bc, int px, int py, SampleContext& ctx) {
    return bdpt_pixel(bc, px, py, ctx);
}

}  // namespace edubpt
