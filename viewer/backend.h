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
    // Render pass number `pass` (0, 1, ...). False if cancelled: nothing was added.
    virtual bool render_pass(std::int64_t pass, std::atomic<bool>& cancel) = 0;
    virtual std::int64_t passes() const = 0;
    virtual Image mean() const = 0;
    virtual SampleCounters counters() const = 0;

    // Per-strategy images, for algorithms that have them.
    virtual bool has_strategies() const { return false; }
    virtual int max_length_shown() const { return 0; }
    // The strategies (s, t), in the order of the grid.
    virtual std::vector<std::pair<int, int>> strategies() const { return {}; }
    virtual Image strategy_image(int /*index*/, TileKind /*kind*/) const { return {}; }
    // Every strategy's image of `kind`, box-filtered down to at most `width`
    // columns, and the same for the longer paths (weighted): what the grid shows.
    virtual std::vector<Image> strategy_tiles(TileKind kind, int width, Image& longer) const;
    // Every strategy at one pixel, in the order of strategies().
    virtual std::vector<StrategyPixel> pixel_strategies(int /*x*/, int /*y*/) const { return {}; }
    // The weighted sum of the paths longer than the grid shows (they close the sum).
    virtual Image longer_paths() const { return {}; }
    virtual Vec3 longer_paths_at(int /*x*/, int /*y*/) const { return {}; }
};

// One pass, number `pass`, of `estimator` added to film and counters, with the
// caller's seed and threads in `options`; it stops as soon as `cancel` is set.
// False if cancelled: then nothing was added to film and counters. (The BDPT's
// backend has BdptRenderer::render_pass, which minds its per-strategy buffers too.)
bool render_one_pass(const Camera& camera, RenderOptions options, std::int64_t pass, std::atomic<bool>& cancel,
                     const PixelEstimator& estimator, Film& film, SampleCounters& counters);

// The scene with the settings applied (focus, lens, path length, seed).
Scene apply_settings(const Scene& base, const RenderSettings& settings);

// Throws std::invalid_argument for an unknown algorithm.
std::unique_ptr<Backend> make_backend(const Scene& scene, const RenderSettings& settings);

}  // namespace edubpt::viewer
