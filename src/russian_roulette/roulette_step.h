// Chapter "Russian roulette" (ロシアンルーレット, lecture 1.1): the step every
// path of the renderer takes at a surface, in one place.
#pragma once
#include "core/material.h"
#include "core/rng.h"
#include "core/scene.h"

namespace edubpt {

// ANCHOR: roulette_probability
// q at a surface: its continuation probability (the largest component of its
// reflectance, src/core/material.h), or 1 when the scene turns roulette off. A
// light subpath always leaves y0: no roulette there.
inline double roulette_probability(const Scene& scene, const Sphere& s) {
    return scene.render.russian_roulette ? continuation_probability(s) : 1.0;
}
// ANCHOR_END: roulette_probability

// ANCHOR: roulette_step
// One step of Russian roulette (lecture 1.1): the path goes on with probability
// q, and then what it carries is divided by q, so that its expectation does not
// change. False: the path ends here.
template <class Throughput>
bool roulette_step(double q, Rng& rng, Throughput& throughput) {
    if (!(rng.uniform() < q)) return false;
    throughput *= 1.0 / q;
    return true;
}
// ANCHOR_END: roulette_step

}  // namespace edubpt
