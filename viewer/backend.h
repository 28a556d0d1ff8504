// A renderer the session can drive pass by pass: any algorithm of the command
// line (through make_estimator), and the BDPT with its per-strategy images.
#pragma once
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "core/film.h"
#include "core/render_loop.h"
#include "core/scene.h"
#include "viewer/session.h"

namespace edubpt::viewer {

class Backend {
public:
    virtual ~Backend() = default;
    // Render the next pass, number passes() (with the streams of that pass of the
    // command line's render). False if cancelled: nothing was added.
    virtual bool render_pass(std::atomic<bool>& cancel) = 0;
    virtual std::int64_t passes() const = 0;
    virtual Image mean() const = 0;
    virtual SampleCounters counters() const = 0;

    // Per-strategy images, for algorithms that have them.
    virtual bool has_strategies() const { return false; }
    virtual int max_length_shown() const { return 0; }
    // The strategies (s, t), in the order of the grid.
    virtual std::vector<Strategy> strategies() const { return {}; }
    virtual Image strategy_image(int /*index*/, TileKind /*kind*/) const { return {}; }
    // Every strategy's image of `kind`, box-filtered down to at most `width`
    // columns: what the grid shows.
    virtual std::vector<Image> strategy_tiles(TileKind /*kind*/, int /*width*/) const { return {}; }
    // Every strategy at one pixel, in the order of strategies().
    virtual std::vector<StrategyPixel> pixel_strategies(int /*x*/, int /*y*/) const { return {}; }
    // The weighted sum at one pixel of the paths longer than the grid shows (they close the sum).
    virtual Vec3 longer_paths_at(int /*x*/, int /*y*/) const { return {}; }
};

// The scene with the settings applied (focus, lens, path length, seed). Throws
// std::invalid_argument when the settings break a rule (settings_problem).
Scene apply_settings(const Scene& base, const ViewerSettings& settings);

// The rules of core/render_rules.h for the viewer's settings on the scene `base`,
// whose Russian roulette they keep: "" or what is wrong. Paths must end (without
// roulette at a maximum length), and the lesson's BDPT must finish in time.
std::string endless_paths_problem(const Scene& base, const ViewerSettings& settings);
std::string lesson_length_problem(const Scene& base, const ViewerSettings& settings);
std::string settings_problem(const Scene& base, const ViewerSettings& settings);  // either
// The smallest maximum path length the controls offer: 0 (no limit) when the
// scene's paths end by Russian roulette, else 1.
int lowest_max_path_length(const Scene& base);

// Throws std::invalid_argument for an unknown algorithm.
std::unique_ptr<Backend> make_backend(const Scene& scene, const ViewerSettings& settings);

}  // namespace edubpt::viewer
