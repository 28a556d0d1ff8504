// Chapter "bdpt" (双方向パストレーシング, lecture Parts 4-6): the bidirectional path
// tracer. One sample traces an eye subpath x0 x1 ... from the lens and a light
// subpath y0 y1 ... from a light, and connects every prefix of one with every
// prefix of the other: strategy (s, t) uses s light and t eye vertices. The
// strategies are combined by multiple importance sampling, the weights computed
// by the lecture's ratio recurrence.
//
// ---------------------------------------------------------------------------
// API for other programs (the viewer):
//
//   Scene scene = load_scene("scenes/cornell.toml");
//   BdptSettings settings;                 // heuristic, per-strategy buffers
//   settings.heuristic = Heuristic::Balance;
//   settings.strategy_max_length = 5;      // 0: no per-strategy buffers
//   BdptRenderer r(scene, settings);       // keeps its own copy of the scene
//   r.render(4);                           // 4 more passes (progressive: the
//                                          // streams continue, the image equals
//                                          // one run of the same total passes)
//   Image final_image = r.image();         // mean over all passes so far
//   for (Strategy st : r.strategies()) {   // (s, t) for path lengths 1 .. K
//       Image w = r.weighted(st);          // MIS-weighted contribution
//       Image u = r.unweighted(st);        // the strategy alone, unweighted
//       Image m = r.mean_weight(st);       // mean MIS weight (grey)
//   }
//   Image rest = r.longer_paths();         // weighted, paths longer than K
//   // the weighted images and `rest` add up to final_image.
//   auto values = r.pixel_strategies(px, py);  // the same numbers at one pixel
//   r.counters().rejected();               // non-finite samples (must be 0)
//
//   std::atomic<bool> cancel{false};      // the viewer: one pass at a time, and
//   r.render_pass(&cancel);                // a restart sets `cancel` to stop it at once
//
// render() blocks; run it on a worker thread and call it again for more passes.
// The accessors must not be called while render() runs on another thread.
//
// Underneath, one pass is render_passes() with bdpt_estimator() on a BdptContext
// (its row form: four samples in flight), RenderOptions::first_pass = passes so
// far (the random streams continue) and RenderOptions::strategies = a StrategyFilm
// of strategy_slot_count(K) slots (src/bdpt/strategies.h names them).
// ---------------------------------------------------------------------------
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "bdpt/strategies.h"
#include "camera/camera.h"
#include "core/film.h"
#include "core/render_loop.h"
#include "light_tracing/light_tracer.h"
#include "mis/mis.h"

namespace edubpt {

// A vertex of a complete path as geometry only: where it is and what it is.
// The lens vertex has sphere -1 and normal = the camera axis.
enum class VertexRole : std::uint8_t { Lens, Light, Surface };
struct PathPoint {
    Vec3 p, n;  // position, geometric (outward) normal
    int sphere = -1;
    VertexRole role = VertexRole::Surface;
};

// The two area pdfs of every vertex z_i of a complete path z_0 = y0 ... z_k = x0
// (lecture Part 6): light[i] = p_A(z_i) when the light side makes it (from
// z_{i-1}, or the light's position pdf for i = 0); eye[i] = p_A(z_i) when the
// eye side makes it (from z_{i+1}, or the lens pdf for i = k); Russian roulette
// included. specular[i]: z_i is a mirror or glass vertex.
struct PathPdfs {
    std::vector<double> light, eye;
    std::vector<unsigned char> specular;
    int length() const { return static_cast<int>(light.size()) - 1; }
};

// Whether strategy s (s light vertices) can make the path at all: no connection
// touches a specular vertex. Pdfs that are zero (a pinhole's lens) come on top.
bool strategy_possible(const PathPdfs& pdfs, int s);
// p_i of every strategy i = 0 .. k+1 (i light vertices), 0 where it is not possible.
std::vector<double> strategy_pdfs(const PathPdfs& pdfs);

// ANCHOR: mis_weight_decl
// MIS weight of strategy s for a path, by the ratio recurrence (the lesson's BDPT
// calls it for every connection).
double mis_weight(const PathPdfs& pdfs, int s, Heuristic h);
// The same from the explicit products p_i = prod light[j<i] * prod eye[j>=i]
// (for the tests: it must agree with the recurrence).
double mis_weight_explicit(const PathPdfs& pdfs, int s, Heuristic h);
// ANCHOR_END: mis_weight_decl

// The pdfs of a complete path, computed from its geometry alone (z[0] must be on
// an emitter, z[k] on the lens). Independent of how the renderer keeps them.
PathPdfs path_pdfs(const Scene& scene, const Camera& camera, const LightSampler& lights,
                   const std::vector<PathPoint>& z);

// What the renderer did for one connection, for tests (BdptSettings::inspect).
struct ConnectionRecord {
    int s = 0, t = 0;
    std::vector<PathPoint> path;  // z_0 = y0 ... z_k = x0
    PathPdfs pdfs;                // as the renderer assembled them from its subpaths
    Vec3 contribution;            // unweighted
    double weight = 0;            // the MIS weight it used
};

// The subpaths bdpt_lesson_pixel traces for pixel (px, py) with the random
// numbers of ctx.rng: the same vertices, as the lesson keeps them. For the
// inspection of one sample (src/bdpt/inspect.h).
struct LessonVertex {
    PathPoint point;
    Vec3 throughput;  // beta on arrival
    bool specular = false;
};
struct LessonLensCrossing {
    Vec3 x0;       // where a light subpath segment crossed the lens
    int from = 0;  // the index of the light vertex that segment left
};
struct LessonSubpaths {
    std::vector<LessonVertex> eye, light;
    std::vector<LessonLensCrossing> crossings;
};

// Subpath lengths a path of at most max_path_length = L segments can use (no
// limit when L is 0): up to L + 1 eye vertices (s = 0), L light vertices (t = 1,
// and t = 0 lens crossings from the last of them); and whether strategy (s, t)
// makes a path longer than L. For both layers.
inline std::size_t max_eye_vertices(const Scene& scene) {
    const int max_length = scene.render.max_path_length;
    return max_length > 0 ? std::size_t(max_length) + 1 : std::size_t(-1);
}
inline std::size_t max_light_vertices(const Scene& scene) {
    const int max_length = scene.render.max_path_length;
    return max_length > 0 ? std::size_t(max_length) : std::size_t(-1);
}
inline bool longer_than_allowed(const Scene& scene, int s, int t) {
    return scene.render.max_path_length > 0 && s + t - 1 > scene.render.max_path_length;
}

struct BdptSettings {
    Heuristic heuristic = Heuristic::Power;
    Engine engine = Engine::Fast;  // the lesson's code or the engine's, the same image
    // Per-strategy buffers for path lengths 1 .. strategy_max_length; 0: off.
    int strategy_max_length = 0;
    // Called for every non-zero connection (tests only; slows rendering down),
    // from the rendering threads at the same time: render with one thread, or
    // make it thread-safe.
    std::function<void(const ConnectionRecord&)> inspect;
};

// Everything bdpt_pixel needs that does not change from sample to sample.
struct BdptContext {
    const Scene& scene;
    const Camera& camera;
    LightSampler lights;
    BdptSettings settings;
    // The spheres that hold every point of the lens, and of each light sphere (by
    // index), when that is one mask (Scene::enclosing_ball): the subpaths' first
    // vertices then need no Scene::enclosing_spheres() of their own.
    std::optional<std::uint64_t> lens_enclosing;
    std::vector<std::optional<std::uint64_t>> light_enclosing;
    BdptContext(const Scene& s, const Camera& c, BdptSettings st);
};

// One BDPT sample for pixel (px, py), the lesson's (src/bdpt/lesson.cpp): its
// eye subpath starts in that pixel; the light subpath is the pass's
// (py * width + px)-th. Returns the pixel's own contributions (t >= 2), splats
// the others (t <= 1) divided by the number of light subpaths per pass. Feeds
// ctx.strategies when it is set. The engine's is src/engine/bdpt_engine.h.
Vec3 bdpt_lesson_pixel(const BdptContext& bc, int px, int py, SampleContext& ctx);
// The estimator of bc.settings.engine, for render_passes: the lesson's one
// sample at a time, or the engine's both forms (render_passes uses the row
// form). bc must outlive it.
PixelEstimator bdpt_estimator(const BdptContext& bc);

// Progressive BDPT for the viewer and the command line (see the top of this file).
class BdptRenderer {
public:
    BdptRenderer(const Scene& scene, BdptSettings settings);
    BdptRenderer(const BdptRenderer&) = delete;  // holds references to its own members
    BdptRenderer& operator=(const BdptRenderer&) = delete;

    const Scene& scene() const { return scene_; }
    const Camera& camera() const { return camera_; }
    const BdptSettings& settings() const { return context_->settings; }

    // Render `passes` more passes with `threads` threads (0: all cores).
    // Returns false if interrupted (interrupt_flag()); completed passes are kept.
    bool render(std::int64_t passes, int threads = 0,
                const std::function<void(const ProgressInfo&)>& progress = {});
    // Render for about `seconds` (whole passes).
    bool render_for(double seconds, int threads = 0,
                    const std::function<void(const ProgressInfo&)>& progress = {});
    // Render one more pass, stopped as soon as *cancel is set (RenderOptions::cancel):
    // the viewer's restart never waits for a pass to end. Returns false if stopped;
    // nothing of that pass is kept. Its own contributions are in the per-strategy
    // buffers already and cannot be taken out: with the buffers on, a stopped pass
    // forgets every pass (reset()), as the viewer's restart does anyway.
    bool render_pass(std::atomic<bool>* cancel, int threads = 0);

    std::int64_t passes() const { return film_.passes(); }
    const Film& film() const { return film_; }
    Image image() const { return film_.mean(); }
    const SampleCounters& counters() const { return counters_; }
    double seconds() const { return seconds_; }

    bool has_strategies() const { return strategy_max_length() > 0; }
    int strategy_max_length() const { return context_->settings.strategy_max_length; }
    std::vector<Strategy> strategies() const;  // every (s, t) with 1 <= s+t-1 <= K
    Image weighted(Strategy st) const;
    Image unweighted(Strategy st) const;
    Image mean_weight(Strategy st) const;
    Image longer_paths() const;  // weighted sum of all paths longer than K
    Vec3 longer_paths_at(int px, int py) const;
    struct PixelStrategy {
        Strategy strategy;
        Vec3 weighted, unweighted;
        double mean_weight = 0;
        std::uint32_t samples = 0;  // samples in which the strategy reached this pixel
    };
    std::vector<PixelStrategy> pixel_strategies(int px, int py) const;
    // The buffers themselves (slots: src/bdpt/strategies.h); null after reset()
    // until the next pass (the accessors above then give empty images).
    const StrategyFilm* strategy_film() const { return strategy_film_.get(); }
    // Memory of the per-strategy buffers, in bytes.
    std::size_t strategy_bytes() const { return strategy_film_ ? strategy_film_->bytes() : 0; }

    // Forget all passes (e.g. after the scene changed: make a new renderer instead).
    // The per-strategy buffers are freed and made again, empty, by the next pass:
    // making them costs more than a restart should wait for.
    void reset();

private:
    RenderResult run(const RenderOptions& options, const std::function<void(const ProgressInfo&)>& progress);
    void make_strategy_film();  // when they are on and not made yet

    Scene scene_;
    Camera camera_;
    std::unique_ptr<BdptContext> context_;
    Film film_;
    std::unique_ptr<StrategyFilm> strategy_film_;
    SampleCounters counters_;
    double seconds_ = 0;
};

// Write the per-strategy images of `r` into directory `dir`: for each (s, t)
// weighted_sK_tT.exr, unweighted_... and weight_... (linear HDR), plus
// strategies.png, the grid laid out like Veach's figure (row: path length,
// column: s), labelled. Returns the files written. `keep_going`, when given, is
// asked before each file: false stops (a signal came; the files so far are whole).
// `failed`, when given, takes the message of each file that could not be written
// (a full disk), and the files after it are still tried; without it the first throws.
std::vector<std::string> write_strategy_images(const BdptRenderer& r, const std::string& dir,
                                               double exposure = 0.0,
                                               const std::function<bool()>& keep_going = {},
                                               std::vector<std::string>* failed = nullptr);

}  // namespace edubpt
