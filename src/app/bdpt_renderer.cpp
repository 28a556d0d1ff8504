#include "app/bdpt_renderer.h"

namespace edubpt {

BdptRenderer::BdptRenderer(const Scene& scene, BdptSettings settings, CodePath code)
    : scene_(scene), camera_(scene_.camera), code_(code),
      context_(std::make_unique<BdptContext>(scene_, camera_, std::move(settings))),
      progressive_(camera_.width(), camera_.height(), bdpt_estimator(*context_, code_), scene_.render.seed,
                   scene_.render.sampler) {
    make_strategy_film();
}

void BdptRenderer::make_strategy_film() {
    if (has_strategies() && !strategy_film_)
        strategy_film_ = std::make_unique<StrategyFilm>(camera_.width(), camera_.height(),
                                                        strategy_slot_count(strategy_max_length()));
}

RenderResult BdptRenderer::run(RenderOptions options, const std::function<void(const ProgressInfo&)>& progress) {
    make_strategy_film();
    options.slots = strategy_film_.get();
    return progressive_.run(options, progress);
}

bool BdptRenderer::render(std::int64_t passes, int threads,
                          const std::function<void(const ProgressInfo&)>& progress) {
    RenderOptions options;
    options.passes = passes;
    options.threads = threads;
    return !run(options, progress).interrupted;
}

bool BdptRenderer::render_for(double seconds, int threads,
                              const std::function<void(const ProgressInfo&)>& progress) {
    RenderOptions options;
    options.passes = 0;
    options.seconds = seconds;
    options.threads = threads;
    return !run(options, progress).interrupted;
}

bool BdptRenderer::render_pass(std::atomic<bool>* cancel, int threads) {
    make_strategy_film();
    if (progressive_.render_pass(cancel, threads, strategy_film_.get())) return true;
    // Stopped by `cancel`, the buffers hold part of the pass (Ctrl-C stops only
    // between passes while they are on: then nothing of it went in).
    if (strategy_film_ && cancel && cancel->load()) reset();
    return false;
}

std::vector<Strategy> BdptRenderer::strategies() const {
    std::vector<Strategy> list;
    const int K = strategy_max_length();
    for (int slot = 0; K > 0 && slot < longer_paths_slot(K); ++slot) list.push_back(strategy_of_slot(slot));
    return list;
}

Image BdptRenderer::weighted(Strategy st) const {
    return strategy_film_ ? strategy_film_->weighted(strategy_slot(st)) : Image();
}
Image BdptRenderer::unweighted(Strategy st) const {
    return strategy_film_ ? strategy_film_->unweighted(strategy_slot(st)) : Image();
}
Image BdptRenderer::mean_weight(Strategy st) const {
    return strategy_film_ ? strategy_film_->mean_weight(strategy_slot(st)) : Image();
}
Image BdptRenderer::longer_paths() const {
    return strategy_film_ ? strategy_film_->weighted(longer_paths_slot(strategy_max_length())) : Image();
}
Vec3 BdptRenderer::longer_paths_at(int px, int py) const {
    return strategy_film_ ? strategy_film_->weighted_at(longer_paths_slot(strategy_max_length()), px, py) : Vec3();
}

std::vector<StrategyPixel> BdptRenderer::pixel_strategies(int px, int py) const {
    std::vector<StrategyPixel> out;
    if (!strategy_film_) return out;
    for (Strategy st : strategies()) {
        const int slot = strategy_slot(st);
        out.push_back({st, strategy_film_->weighted_at(slot, px, py), strategy_film_->unweighted_at(slot, px, py),
                       strategy_film_->mean_weight_at(slot, px, py), strategy_film_->count_at(slot, px, py)});
    }
    return out;
}

void BdptRenderer::reset() {
    progressive_.reset();
    strategy_film_.reset();  // made again by the next pass (make_strategy_film)
}

}  // namespace edubpt
