// The progressive BDPT (chapter "reading the strategy grid"), for the viewer and
// the command line: the BDPT of src/bdpt/bdpt.h run pass after pass, the
// per-strategy buffers kept beside the image, and its per-strategy images.
//
// ---------------------------------------------------------------------------
//   Scene scene = load_scene("scenes/cornell.toml");
//   BdptSettings settings;                 // heuristic, per-strategy buffers
//   settings.heuristic = Heuristic::Balance;
//   settings.strategy_max_length = 5;      // 0: no per-strategy buffers
//   BdptRenderer r(scene, settings);       // keeps its own copy of the scene;
//                                          // a third argument, CodePath::Lesson,
//                                          // renders with the lesson's code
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
// Underneath, a ProgressiveRender (core/render_loop.h) of bdpt_estimator()
// (src/app/algorithms.h) on a BdptContext (its row form: four samples in flight),
// with RenderOptions::slots = a StrategyFilm of strategy_slot_count(K) slots
// (src/bdpt/strategies.h names them).
// ---------------------------------------------------------------------------
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/algorithms.h"
#include "bdpt/bdpt.h"
#include "bdpt/strategy_film.h"

namespace edubpt {

class BdptRenderer {
public:
    BdptRenderer(const Scene& scene, BdptSettings settings, CodePath code = CodePath::Engine);
    BdptRenderer(const BdptRenderer&) = delete;  // holds references to its own members
    BdptRenderer& operator=(const BdptRenderer&) = delete;

    const Scene& scene() const { return scene_; }
    const Camera& camera() const { return camera_; }
    const BdptSettings& settings() const { return context_->settings; }
    CodePath code() const { return code_; }  // the engine's code or the lesson's, the same image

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

    std::int64_t passes() const { return progressive_.passes(); }
    const Film& film() const { return progressive_.film(); }
    Image image() const { return progressive_.film().mean(); }
    const SampleCounters& counters() const { return progressive_.counters(); }
    double seconds() const { return progressive_.seconds(); }

    bool has_strategies() const { return strategy_max_length() > 0; }
    int strategy_max_length() const { return context_->settings.strategy_max_length; }
    std::vector<Strategy> strategies() const;  // every (s, t) with 1 <= s+t-1 <= K
    Image weighted(Strategy st) const;
    Image unweighted(Strategy st) const;
    Image mean_weight(Strategy st) const;
    Image longer_paths() const;  // weighted sum of all paths longer than K
    Vec3 longer_paths_at(int px, int py) const;
    std::vector<StrategyPixel> pixel_strategies(int px, int py) const;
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
    RenderResult run(RenderOptions options, const std::function<void(const ProgressInfo&)>& progress);
    void make_strategy_film();  // when they are on and not made yet

    Scene scene_;
    Camera camera_;
    CodePath code_;
    std::unique_ptr<BdptContext> context_;
    ProgressiveRender progressive_;  // of bdpt_estimator() on context_
    std::unique_ptr<StrategyFilm> strategy_film_;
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
