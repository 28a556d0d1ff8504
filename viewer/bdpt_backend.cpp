// The BDPT as the viewer sees it: the image and one image per strategy (s, t),
// from a BdptRenderer (src/app/bdpt_renderer.h) driven one pass at a time with the
// session's cancel flag, so that a restart never waits for a pass to finish.
#include <algorithm>

#include "app/bdpt_renderer.h"
#include "viewer/backend.h"

namespace edubpt::viewer {

bool Session::algorithm_has_strategies(const std::string& name) { return name == "bdpt"; }

namespace {

BdptSettings bdpt_settings(const Scene& scene, const ViewerSettings& settings) {
    BdptSettings bs;
    bs.heuristic = settings.heuristic;
    // Paths longer than the scene allows would only give empty rows.
    bs.strategy_max_length = std::clamp(settings.grid_length, 1, 8);
    if (scene.render.max_path_length > 0)
        bs.strategy_max_length = std::min(bs.strategy_max_length, scene.render.max_path_length);
    return bs;
}

class BdptBackend : public Backend {
public:
    BdptBackend(const Scene& scene, const ViewerSettings& settings)
        : renderer_(scene, bdpt_settings(scene, settings)), threads_(settings.threads) {}

    // ANCHOR: bdpt_pass
    // The renderer's next pass. A cancelled pass leaves nothing behind, in the
    // per-strategy buffers neither.
    bool render_pass(std::atomic<bool>& cancel) override {
        return renderer_.render_pass(&cancel, threads_);
    }
    // ANCHOR_END: bdpt_pass
    std::int64_t passes() const override { return renderer_.passes(); }
    Image mean() const override { return renderer_.image(); }
    SampleCounters counters() const override { return renderer_.counters(); }

    bool has_strategies() const override { return true; }
    int max_length_shown() const override { return renderer_.strategy_max_length(); }
    std::vector<Strategy> strategies() const override { return renderer_.strategies(); }
    Image strategy_image(int index, TileKind kind) const override {
        const Strategy st = renderer_.strategies()[index];
        switch (kind) {
        case TileKind::Weighted: return renderer_.weighted(st);
        case TileKind::Unweighted: return renderer_.unweighted(st);
        case TileKind::Weight: return renderer_.mean_weight(st);
        }
        return {};
    }
    // One sweep over the film in memory order (pixel by pixel, all slots of a
    // pixel together): much faster than one strided image per slot.
    std::vector<Image> strategy_tiles(TileKind kind, int width) const override {
        const Camera& camera = renderer_.camera();
        const int W = camera.width(), H = camera.height(), K = renderer_.strategy_max_length();
        const int f = std::max(1, (W + width - 1) / width);
        const int w = std::max(1, W / f), h = std::max(1, H / f);
        const int strategies = longer_paths_slot(K);  // the slots before the longer paths'
        std::vector<Image> tiles(strategies, Image(w, h));
        const StrategyFilm* film = renderer_.strategy_film();
        if (!film) return tiles;  // forgotten after a cancelled pass: nothing yet
        const double norm = 1.0 / (double(f) * f);
        for (int y = 0; y < h * f; ++y)
            for (int x = 0; x < w * f; ++x)
                for (int slot = 0; slot < strategies; ++slot) {
                    Vec3 v;
                    if (kind == TileKind::Weighted) v = film->weighted_at(slot, x, y);
                    else if (kind == TileKind::Unweighted) v = film->unweighted_at(slot, x, y);
                    else v = Vec3(film->mean_weight_at(slot, x, y));
                    tiles[slot].at(x / f, y / f) += v * norm;
                }
        return tiles;
    }
    std::vector<StrategyPixel> pixel_strategies(int x, int y) const override {
        return renderer_.pixel_strategies(x, y);
    }
    Vec3 longer_paths_at(int x, int y) const override { return renderer_.longer_paths_at(x, y); }

private:
    BdptRenderer renderer_;
    int threads_;
};

}  // namespace

std::unique_ptr<Backend> make_bdpt_backend(const Scene& scene, const ViewerSettings& settings) {
    if (settings.algorithm != "bdpt") return nullptr;
    return std::make_unique<BdptBackend>(scene, settings);
}

}  // namespace edubpt::viewer
