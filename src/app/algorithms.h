// The algorithms the command line and the viewer can run, by name.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "bdpt/bdpt.h"
#include "camera/camera.h"
#include "core/render_loop.h"
#include "mis/mis.h"

namespace edubpt {

struct AlgorithmInfo {
    std::string name;         // as given to --algo
    std::string description;
    std::string unit;         // what one pixel sample is, for rates ("paths", "samples")
};

const std::vector<AlgorithmInfo>& algorithms();
const AlgorithmInfo* find_algorithm(const std::string& name);

// Which code renders: the lesson's (plain scalar code, one sample at a time, the
// code the chapters quote) or the engine's (the same algorithm made fast: lanes,
// rows, caches; chapter "Making it fast"). Both give the same image to 1e-9. On
// the command line, --engine fast or lesson.
enum class CodePath { Engine, Lesson };
inline const char* code_path_name(CodePath c) { return c == CodePath::Lesson ? "lesson" : "fast"; }
// The code path named "fast" or "lesson"; nothing for any other name.
inline std::optional<CodePath> parse_code_path(const std::string& name) {
    if (name == "fast") return CodePath::Engine;
    if (name == "lesson") return CodePath::Lesson;
    return std::nullopt;
}

// Settings some algorithms take.
struct AlgorithmOptions {
    Heuristic heuristic = Heuristic::Power;  // bdpt
    CodePath code = CodePath::Engine;            // every algorithm: the lesson's code or the engine's
};

// The pixel estimator of algorithm `name` for a scene; the scene and camera must
// outlive it. Throws std::invalid_argument for an unknown name.
PixelEstimator make_estimator(const std::string& name, const Scene& scene, const Camera& camera,
                              const AlgorithmOptions& options = {});

// The BDPT's estimator for render_passes: the lesson's one sample at a time
// (bdpt_lesson_pixel), or the engine's both forms (its row form: four samples in
// flight). The one place, with make_estimator, where the engine or the lesson is
// chosen. bc must outlive it.
PixelEstimator bdpt_estimator(const BdptContext& bc, CodePath code);

// One line per effect the scene calls for, and what is skipped because it does not.
std::vector<std::string> describe_effects(const Scene& scene);

}  // namespace edubpt
