// Chapter "bdpt": naming the strategies. A path of length k (k segments, k+1
// vertices) can be made by k+2 strategies (s, t), s = 0 .. k+1 light vertices
// and t = k+1-s eye vertices. The per-strategy buffers number them path length
// by path length, s ascending, for k = 1 .. K; one last slot holds all paths
// longer than K (their weighted sum only matters: it closes the sum).
#pragma once
#include <cstdint>
#include <string>

#include "core/vec3.h"

namespace edubpt {

struct Strategy {
    int s = 0, t = 0;
    int length() const { return s + t - 1; }  // segments
    bool operator==(const Strategy&) const = default;
};

// Slots for path lengths 1 .. max_length, plus the one for longer paths.
inline int strategy_slot_count(int max_length) {
    return (max_length * (max_length + 1)) / 2 + 2 * max_length + 1;
}
// Slot of st with 1 <= st.length() <= max_length.
inline int strategy_slot(Strategy st) {
    const int k = st.length();
    return ((k - 1) * k) / 2 + 2 * (k - 1) + st.s;
}
inline int longer_paths_slot(int max_length) { return strategy_slot_count(max_length) - 1; }
inline Strategy strategy_of_slot(int slot) {
    int k = 1;
    while (slot >= k + 2) {
        slot -= k + 2;
        ++k;
    }
    return {slot, k + 1 - slot};
}
// "s2_t3": the stem of the strategy's file names.
inline std::string strategy_name(Strategy st) {
    std::string name = "s";  // appended piece by piece: GCC 12 warns (-Wrestrict) on "s" + ...
    name += std::to_string(st.s);
    name += "_t";
    name += std::to_string(st.t);
    return name;
}

// One strategy's numbers at one pixel, as the per-strategy buffers hold them (the
// progressive BDPT's pixel_strategies(), the viewer's pixel table).
struct StrategyPixel {
    Strategy strategy;
    Vec3 weighted, unweighted;  // means of w f / p (what it adds) and of f / p (it alone)
    double mean_weight = 0;     // mean MIS weight of its samples
    std::uint32_t samples = 0;  // samples in which the strategy reached this pixel
};

}  // namespace edubpt
