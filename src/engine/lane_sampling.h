// The lesson's sampling routines (src/core/sampling.h) for four values at once,
// one per lane: the same operations in the same order, so that each lane has
// the bits of the one-value form (tests/test_sampling.cpp compares them).
#pragma once
#include "core/material.h"
#include "core/sampling.h"
#include "engine/lanes.h"

namespace edubpt {

template <class T> struct CosSinOf { T cos, sin; };

// cos_sin_2pi() in each lane, without branches.
inline CosSinOf<Lanes> cos_sin_2pi(Lanes u) {
    const Lanes x = 4.0 * u;
    const Lanes k = lane_round(x);
    const Lanes a = (x - k) * (kPi / 2);
    const Lanes z = a * a;
    const Lanes sin_a =
        a + a * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 +
            z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 +
            z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const Lanes cos_a =
        1.0 - 0.5 * z + z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 +
            z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 +
            z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    const LaneMask odd = (k == 1.0) | (k == 3.0), back = (k == 2.0) | (k == 3.0);
    const Lanes c = select(odd, -sin_a, cos_a);
    const Lanes s = select(odd, cos_a, sin_a);
    return {select(back, -c, c), select(back, -s, s)};
}

// sample_cosine_hemisphere() in each lane.
inline LaneVec3 sample_cosine_hemisphere(Lanes u1, Lanes u2) {
    const Lanes r = lane_sqrt(u1);
    const CosSinOf<Lanes> phi = cos_sin_2pi(u2);
    return {r * phi.cos, r * phi.sin, lane_sqrt(lane_max(0.0, 1.0 - u1))};
}

// sample_uniform_disk() in each lane.
inline LaneVec3 sample_uniform_disk(Lanes u1, Lanes u2) {
    const Lanes r = lane_sqrt(u1);
    const CosSinOf<Lanes> phi = cos_sin_2pi(u2);
    return {r * phi.cos, r * phi.sin, Lanes{}};
}

// to_world_around() (src/core/material.h) in each lane.
inline LaneVec3 to_world_around(const LaneVec3& n, const LaneVec3& l) {
    const Lanes s = lane_copysign(1.0, n.z);
    const Lanes a = -1.0 / (s + n.z);
    const Lanes m = s * n.x * l.x + n.y * l.y;
    const Lanes w = a * m + l.z;
    return {l.x + n.x * w, s * l.y + n.y * w, n.z * l.z - m};
}

}  // namespace edubpt
