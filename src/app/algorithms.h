// The algorithms the command line and the viewer can run, by name.
#pragma once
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

// Settings some algorithms take.
struct AlgorithmOptions {
    Heuristic heuristic = Heuristic::Power;  // bdpt
    Engine engine = Engine::Fast;            // every algorithm: the lesson's code or the engine's
};

// The pixel estimator of algorithm `name` for a scene; the scene and camera must
// outlive it. Throws std::invalid_argument for an unknown name.
PixelEstimator make_estimator(const std::string& name, const Scene& scene, const Camera& camera,
                              const AlgorithmOptions& options = {});

// The BDPT's estimator for render_passes: the lesson's one sample at a time
// (bdpt_lesson_pixel), or the engine's both forms (its row form: four samples in
// flight). The one place, with make_estimator, where the engine or the lesson is
// chosen. bc must outlive it.
PixelEstimator bdpt_estimator(const BdptContext& bc, Engine engine);

// One line per effect the scene calls for, and what is skipped because it does not.
std::vector<std::string> describe_effects(const Scene& scene);

}  // namespace edubpt
