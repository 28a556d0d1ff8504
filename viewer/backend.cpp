#include "viewer/backend.h"

#include <stdexcept>

#include "app/algorithms.h"
#include "core/render_loop.h"
#include "core/render_rules.h"

namespace edubpt::viewer {

Scene apply_settings(const Scene& base, const ViewerSettings& settings) {
    if (const std::string problem = settings_problem(base, settings); !problem.empty())
        throw std::invalid_argument(problem);
    SceneOverrides o;
    o.lens_radius = settings.lens_radius;
    o.keep_brightness = settings.keep_brightness;
    o.focus_distance = settings.focus_distance;
    o.seed = settings.seed;
    o.sampler = settings.sampler;
    o.max_path_length = settings.max_path_length;
    return with_overrides(base, o);
}

namespace {

// The scene's render settings with the viewer's maximum path length.
edubpt::RenderSettings with_max_path_length(const Scene& base, int max_path_length) {
    edubpt::RenderSettings render = base.render;
    render.max_path_length = max_path_length;
    return render;
}

}  // namespace

std::string endless_paths_problem(const Scene& base, const ViewerSettings& settings) {
    if (paths_end(with_max_path_length(base, settings.max_path_length))) return "";
    return "the scene turns Russian roulette off: paths need a maximum length (> 0), or they never end";
}

std::string lesson_length_problem(const Scene& base, const ViewerSettings& settings) {
    if (settings.code != CodePath::Lesson || !Session::algorithm_has_strategies(settings.algorithm)) return "";
    return lesson_bdpt_length_problem(with_max_path_length(base, settings.max_path_length));
}

std::string settings_problem(const Scene& base, const ViewerSettings& settings) {
    const std::string endless = endless_paths_problem(base, settings);
    return endless.empty() ? lesson_length_problem(base, settings) : endless;
}

int lowest_max_path_length(const Scene& base) {
    return paths_end(with_max_path_length(base, 0)) ? 0 : 1;  // 0: no limit
}

namespace {

// Any algorithm of the command line: exactly the image `edubpt render` makes
// for the same seed and number of passes (RenderOptions::first_pass).
class EstimatorBackend : public Backend {
public:
    EstimatorBackend(const Scene& scene, const ViewerSettings& chosen)
        : scene_(scene), camera_(scene_.camera), threads_(chosen.threads),
          progressive_(camera_.width(), camera_.height(),
                       make_estimator(chosen.algorithm, scene_, camera_, {chosen.heuristic, chosen.code}),
                       scene_.render.seed, scene_.render.sampler) {}

    // ANCHOR: one_pass
    // The next pass, with the streams of that pass of the command line's render;
    // a cancelled one leaves nothing behind.
    bool render_pass(std::atomic<bool>& cancel) override {
        return progressive_.render_pass(&cancel, threads_);
    }
    // ANCHOR_END: one_pass
    std::int64_t passes() const override { return progressive_.passes(); }
    Image mean() const override { return progressive_.film().mean(); }
    SampleCounters counters() const override { return progressive_.counters(); }

private:
    Scene scene_;
    Camera camera_;
    int threads_;
    ProgressiveRender progressive_;
};

}  // namespace

std::unique_ptr<Backend> make_bdpt_backend(const Scene& scene, const ViewerSettings& settings);  // bdpt_backend.cpp

std::unique_ptr<Backend> make_backend(const Scene& scene, const ViewerSettings& settings) {
    if (auto b = make_bdpt_backend(scene, settings)) return b;
    if (!find_algorithm(settings.algorithm))
        throw std::invalid_argument("unknown algorithm \"" + settings.algorithm + "\"");
    return std::make_unique<EstimatorBackend>(scene, settings);
}

}  // namespace edubpt::viewer
