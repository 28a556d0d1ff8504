// The tests' cosine-weighted directions, the 2-D sample's two numbers drawn in
// order (Rng::uniform2): `f(rng.uniform(), rng.uniform())` would leave that order to
// the compiler (tools/check_draw_order.py). Uniform directions on the sphere:
// kUniformSphere.sample(rng) (src/probability/probability.h).
#pragma once
#include "core/rng.h"
#include "core/sampling.h"

namespace edubpt::testing {

inline Vec3 cosine_hemisphere_direction(Rng& rng) {
    const auto [u1, u2] = rng.uniform2();
    return sample_cosine_hemisphere(u1, u2);
}

}  // namespace edubpt::testing
