// The BDPT as the viewer sees it: the image and one image per strategy (s, t).
// The same pass loop as BdptRenderer::run (src/bdpt/bdpt.cpp), with the
// session's cancel flag, so that a restart never waits for a pass to finish.
#include <algorithm>

#include "bdpt/bdpt.h"
#include "viewer/backend.h"

namespace edubpt::viewer {

bool Session::algorithm_has_strategies(const std::string& name) { return name == "bdpt"; }

namespace {

class BdptBackend : public Backend {
public:
    BdptBackend(const Scene& scene, const RenderSettings& st)
        : scene_(scene), camera_(scene_.camera), settings_(st), film_(camera_.width(), camera_.height()) {
        BdptSettings bs;
        bs.heuristic = st.heuristic;
        // Paths longer than the scene allows would only give empty rows.
        K_ = std::clamp(st.grid_length, 1, 8);
        if (scene_.render.max_path_length > 0) K_ = std::min(K_, scene_.render.max_path_length);
        bs.strategy_max_length = K_;
        context_ = std::make_unique<BdptContext>(scene_, camera_, bs);
        strategy_film_ = std::make_unique<StrategyFilm>(camera_.width(), camera_.height(), strategy_slot_count(K_));
    }

    // ANCHOR: bdpt_pass
    bool render_pass(std::int64_t pass, std::atomic<bool>& cancel) override {
        RenderOptions o;
        o.seed = scene_.render.seed;
        o.threads = settings_.threads;
        o.strategies = strategy_film_.get();  // a cancelled pass leaves part of one: thrown away at restart
        return render_one_pass(camera_, o, pass, cancel, bdpt_estimator(*context_), film_, counters_);
    }
    // ANCHOR_END: bdpt_pass
    std::int64_t passes() const override { return film_.passes(); }
    Image mean() const override { return film_.mean(); }
    SampleCounters counters() const override { return counters_; }
    std::string unit() const override { return "paths"; }

    bool has_strategies() const override { return true; }
    int max_length_shown() const override { return K_; }
    std::vector<std::pair<int, int>> strategies() const override {
        std::vector<std::pair<int, int>> list;
        for (int k = 1; k <= K_; ++k)
            for (int s = 0; s <= k + 1; ++s) list.push_back({s, k + 1 - s});
        return list;
    }
    Image strategy_image(int index, TileKind kind) const override {
        const Strategy st = strategy_of_slot(index);  // slots follow the same order
        const int slot = strategy_slot(st.s, st.t);
        switch (kind) {
        case TileKind::Weighted: return strategy_film_->weighted(slot);
        case TileKind::Unweighted: return strategy_film_->unweighted(slot);
        case TileKind::Weight: return strategy_film_->mean_weight(slot);
        }
        return {};
    }
    // One sweep over the film in memory order (pixel by pixel, all slots of a
    // pixel together): much faster than one strided image per slot.
    std::vector<Image> strategy_tiles(TileKind kind, int width, Image& longer) const override {
        const int W = camera_.width(), H = camera_.height();
        const int f = std::max(1, (W + width - 1) / width);
        const int w = std::max(1, W / f), h = std::max(1, H / f);
        const int slots = strategy_slot_count(K_), longer_slot = longer_paths_slot(K_);
        std::vector<Image> tiles(slots - 1, Image(w, h));
        longer = Image(w, h);
        const double norm = 1.0 / (double(f) * f);
        for (int y = 0; y < h * f; ++y)
            for (int x = 0; x < w * f; ++x)
                for (int slot = 0; slot < slots; ++slot) {
                    Vec3 v;
                    if (slot == longer_slot || kind == TileKind::Weighted) v = strategy_film_->weighted_at(slot, x, y);
                    else if (kind == TileKind::Unweighted) v = strategy_film_->unweighted_at(slot, x, y);
                    else v = Vec3(strategy_film_->mean_weight_at(slot, x, y));
                    (slot == longer_slot ? longer : tiles[slot]).at(x / f, y / f) += v * norm;
                }
        return tiles;
    }
    std::vector<StrategyPixel> pixel_strategies(int x, int y) const override {
        std::vector<StrategyPixel> out;
        for (auto [s, t] : strategies()) {
            const int slot = strategy_slot(s, t);
            out.push_back({s, t, strategy_film_->weighted_at(slot, x, y), strategy_film_->unweighted_at(slot, x, y),
                           strategy_film_->mean_weight_at(slot, x, y)});
        }
        return out;
    }
    Image longer_paths() const override { return strategy_film_->weighted(longer_paths_slot(K_)); }
    Vec3 longer_paths_at(int x, int y) const override { return strategy_film_->weighted_at(longer_paths_slot(K_), x, y); }

private:
    Scene scene_;
    Camera camera_;
    RenderSettings settings_;
    int K_ = 5;
    std::unique_ptr<BdptContext> context_;
    std::unique_ptr<StrategyFilm> strategy_film_;
    Film film_;
    SampleCounters counters_;
};

}  // namespace

std::unique_ptr<Backend> make_bdpt_backend(const Scene& scene, const RenderSettings& st) {
    if (st.algorithm != "bdpt") return nullptr;
    return std::make_unique<BdptBackend>(scene, st);
}

}  // namespace edubpt::viewer
