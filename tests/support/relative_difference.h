// The contracts' measure of how far two layers' numbers are apart (tests/test_engine.cpp,
// tests/test_light_tracing_engine.cpp): |a - b| relative to the larger of the two.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec3.h"

namespace edubpt::testing {

// |a - b| relative to the larger of the two (0 when both are 0).
inline double relative(double a, double b) {
    const double m = std::max(std::abs(a), std::abs(b));
    return m > 0 ? std::abs(a - b) / m : 0.0;
}
// The largest of the three components'.
inline double relative(const Vec3& a, const Vec3& b) {
    return std::max({relative(a.x, b.x), relative(a.y, b.y), relative(a.z, b.z)});
}

}  // namespace edubpt::testing
