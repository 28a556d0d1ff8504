// Writing the per-strategy images: one linear HDR file per (s, t) and kind, and
// the grids laid out like Veach's figure (thesis, figure 10.3): one row per path
// length k, one column per s, each cell labelled with its (s, t).
#include <filesystem>
#include <stdexcept>

#include "app/bdpt_renderer.h"
#include "bdpt/bitmap_font.h"

namespace edubpt {
namespace {

// Box-filter `src` down by an integer factor.
Image downscale(const Image& src, int factor) {
    if (factor <= 1) return src;
    Image out(src.width / factor, src.height / factor);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            Vec3 sum;
            for (int dy = 0; dy < factor; ++dy)
                for (int dx = 0; dx < factor; ++dx) sum += src.at(x * factor + dx, y * factor + dy);
            out.at(x, y) = sum / double(factor * factor);
        }
    return out;
}

// ANCHOR: strategy_grid
// Row k (path length 1 .. K) holds the k + 2 strategies s = 0 .. k + 1 of that
// length, s growing to the right, as in Veach's figure.
Image strategy_grid(const BdptRenderer& r, Image (BdptRenderer::*kind)(Strategy) const) {
    const int K = r.strategy_max_length();
    const int factor = std::max(1, (r.camera().width() + 319) / 320);
    const int scale = r.camera().width() / factor >= 160 ? 2 : 1;  // label size
    const int cw = r.camera().width() / factor, ch = r.camera().height() / factor;
    const int gap = 4, label = 9 * scale, margin = 6 * 4 * scale + gap;
    Image grid(margin + (K + 2) * (cw + gap), K * (ch + label + gap) + gap);
    const Vec3 white(1.0);
    for (int k = 1; k <= K; ++k) {
        const int y0 = gap + (k - 1) * (ch + label + gap);
        draw_text(grid, gap, y0 + label + ch / 2 - 3 * scale, "k=" + std::to_string(k), scale, white);
        for (int s = 0; s <= k + 1; ++s) {
            const int t = k + 1 - s;
            const int x0 = margin + s * (cw + gap);
            draw_text(grid, x0, y0, "s=" + std::to_string(s) + " t=" + std::to_string(t), scale, white);
            const Image cell = downscale((r.*kind)({s, t}), factor);
            for (int y = 0; y < ch; ++y)
                for (int x = 0; x < cw; ++x) grid.at(x0 + x, y0 + label + y) = cell.at(x, y);
        }
    }
    return grid;
}
// ANCHOR_END: strategy_grid

}  // namespace

std::vector<std::string> write_strategy_images(const BdptRenderer& r, const std::string& dir,
                                               double exposure, const std::function<bool()>& keep_going,
                                               std::vector<std::string>* failed) {
    if (!r.has_strategies()) throw std::runtime_error("the renderer has no per-strategy buffers");
    std::filesystem::create_directories(dir);
    const std::filesystem::path base(dir);
    std::vector<std::string> written;
    auto write = [&](const std::string& name, const Image& im, double ev) {
        if (keep_going && !keep_going()) return;
        const std::string path = (base / name).string();
        try {
            write_image(path, im, ev);
        } catch (const std::runtime_error& e) {
            if (!failed) throw;
            failed->push_back(e.what());
            return;
        }
        written.push_back(path);
    };
    for (Strategy st : r.strategies()) {
        const std::string stem = strategy_name(st);
        write("weighted_" + stem + ".exr", r.weighted(st), 0);
        write("unweighted_" + stem + ".exr", r.unweighted(st), 0);
        write("weight_" + stem + ".exr", r.mean_weight(st), 0);
    }
    write("weighted_longer.exr", r.longer_paths(), 0);
    write("strategies.png", strategy_grid(r, &BdptRenderer::weighted), exposure);
    write("strategies_unweighted.png", strategy_grid(r, &BdptRenderer::unweighted), exposure);
    write("strategies_weight.png", strategy_grid(r, &BdptRenderer::mean_weight), 0);
    return written;
}

}  // namespace edubpt
