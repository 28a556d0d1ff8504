#include "viewer/backend.h"

#include <stdexcept>

#include "app/algorithms.h"
#include "core/render_loop.h"
#include "core/render_rules.h"

namespace edubpt::viewer {

Scene apply_settings(const Scene& base, const RenderSettings& st) {
    Scene scene = base;
    CameraSettings& c = scene.camera;
    if (st.keep_brightness && st.lens_radius != c.lens_radius) {
        // Same exposure whatever the aperture: the sensitivity goes with 1 / lens area.
        // A pinhole's aperture counts as one unit of area (chapter "camera").
        auto area = [](double r) { return r > 0 ? 3.14159265358979323846 * r * r : 1.0; };
        c.sensitivity *= area(c.lens_radius) / area(st.lens_radius);
    }
    c.lens_radius = st.lens_radius;
    c.lens_to_object_plane = st.focus_distance;
    scene.render.seed = st.seed;
    scene.render.sampler = st.sampler;
    scene.render.max_path_length = st.max_path_length;
    if (const std::string problem = settings_problem(base, st); !problem.empty())
        throw std::invalid_argument(problem);
    scene.prepare();
    return scene;
}

namespace {

// The scene's render settings with the viewer's maximum path length.
edubpt::RenderSettings with_max_path_length(const Scene& base, int max_path_length) {
    edubpt::RenderSettings render = base.render;
    render.max_path_length = max_path_length;
    return render;
}

}  // namespace

std::string endless_paths_problem(const Scene& base, const RenderSettings& st) {
    if (paths_end(with_max_path_length(base, st.max_path_length))) return "";
    return "the scene turns Russian roulette off: paths need a maximum length (> 0), or they never end";
}

std::string lesson_length_problem(const Scene& base, const RenderSettings& st) {
    if (st.code != CodePath::Lesson || !Session::algorithm_has_strategies(st.algorithm)) return "";
    return lesson_bdpt_length_problem(with_max_path_length(base, st.max_path_length));
}

std::string settings_problem(const Scene& base, const RenderSettings& st) {
    const std::string endless = endless_paths_problem(base, st);
    return endless.empty() ? lesson_length_problem(base, st) : endless;
}

int lowest_max_path_length(const Scene& base) {
    return paths_end(with_max_path_length(base, 0)) ? 0 : 1;  // 0: no limit
}

// ANCHOR: one_pass
bool render_one_pass(const Camera& camera, RenderOptions options, std::int64_t pass, std::atomic<bool>& cancel,
                     const PixelEstimator& estimator, Film& film, SampleCounters& counters) {
    options.passes = 1;
    options.first_pass = pass;  // the same random streams as pass `pass` of the command line
    options.cancel = &cancel;
    const RenderResult r = render_passes(camera.width(), camera.height(), options, estimator);
    if (r.interrupted || r.film.passes() != 1) return false;
    film.merge(r.film);
    counters += r.counters;
    return true;
}
// ANCHOR_END: one_pass

namespace {

// Any algorithm of the command line: exactly the image `edubpt render` makes
// for the same seed and number of passes (RenderOptions::first_pass).
class EstimatorBackend : public Backend {
public:
    EstimatorBackend(const Scene& scene, const RenderSettings& st)
        : scene_(scene), camera_(scene_.camera), settings_(st),
          estimator_(make_estimator(st.algorithm, scene_, camera_, {st.heuristic, st.code})),
          film_(camera_.width(), camera_.height()) {}

    bool render_pass(std::int64_t pass, std::atomic<bool>& cancel) override {
        RenderOptions o;
        o.seed = settings_.seed;
        o.sampler = settings_.sampler;
        o.threads = settings_.threads;
        return render_one_pass(camera_, o, pass, cancel, estimator_, film_, counters_);
    }
    std::int64_t passes() const override { return film_.passes(); }
    Image mean() const override { return film_.mean(); }
    SampleCounters counters() const override { return counters_; }

private:
    Scene scene_;
    Camera camera_;
    RenderSettings settings_;
    PixelEstimator estimator_;
    Film film_;
    SampleCounters counters_;
};

}  // namespace

std::unique_ptr<Backend> make_bdpt_backend(const Scene& scene, const RenderSettings& st);  // bdpt_backend.cpp

std::unique_ptr<Backend> make_backend(const Scene& scene, const RenderSettings& st) {
    if (auto b = make_bdpt_backend(scene, st)) return b;
    if (!find_algorithm(st.algorithm))
        throw std::invalid_argument("unknown algorithm \"" + st.algorithm + "\"");
    return std::make_unique<EstimatorBackend>(scene, st);
}

}  // namespace edubpt::viewer
