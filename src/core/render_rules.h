// The rules every way of choosing render settings obeys: the scene file, the
// command line's flags, the viewer's controls and converge's runs all call these,
// and each names its own field in the message (a file's key, a flag, a run).
#pragma once
#include <sstream>
#include <string>

#include "core/scene.h"

namespace edubpt {

// The longest path (segments) a scene or a flag may ask for. Without Russian
// roulette one sample of a closed furnace makes paths this long, and the BDPT's
// connections grow with the square of the length (its memory only linearly): the
// limit keeps the engine's sample to seconds.
constexpr int kMaxPathLengthLimit = 10000;
// The lesson's BDPT computes each connection's MIS weight from the whole path: its
// time grows with the cube of the length. Without Russian roulette, paths run to
// the limit: then --engine lesson allows this much.
constexpr int kMaxLessonPathLengthWithoutRoulette = 500;

// Lengths and coordinates, in the scene's unit: far enough from the ends of the
// double range that squares, cross products and inverse squares stay finite.
constexpr double kMinLength = 1e-6, kMaxLength = 1e9;

// "" if `r` is a lens radius one may ask for (0, a pinhole, or a length), else what
// is wrong with it (NaN and the infinities are outside every range).
inline std::string lens_radius_problem(double r) {
    if (r == 0 || (r >= kMinLength && r <= kMaxLength)) return "";
    if (r < 0) return "must be >= 0 (0 is a pinhole)";
    std::ostringstream text;
    text << "must be 0 (a pinhole) or a length in [" << kMinLength << ", " << kMaxLength << "], found " << r;
    return text.str();
}

// "" if `k` is a maximum path length one may ask for, else what is wrong with it.
inline std::string max_path_length_problem(long long k) {
    if (k >= 0 && k <= kMaxPathLengthLimit) return "";
    return "must be in 0.." + std::to_string(kMaxPathLengthLimit) + " (0: no limit)";
}

// Paths end by Russian roulette or at the maximum length; with neither they never
// end. True when `s` lets them end.
inline bool paths_end(const RenderSettings& s) { return s.russian_roulette || s.max_path_length > 0; }

// "" if the lesson's BDPT can render with `s` in reasonable time, else why not.
inline std::string lesson_bdpt_length_problem(const RenderSettings& s) {
    if (s.russian_roulette || s.max_path_length <= kMaxLessonPathLengthWithoutRoulette) return "";
    return "lesson: without Russian roulette the paths run to the maximum length (" +
           std::to_string(s.max_path_length) + "), and the lesson's BDPT takes time cubic in it; at most " +
           std::to_string(kMaxLessonPathLengthWithoutRoulette) + " with --engine lesson (--engine fast: " +
           std::to_string(kMaxPathLengthLimit) + ")";
}

}  // namespace edubpt
