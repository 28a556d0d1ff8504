// Chapter "bdpt": where a connection's contribution goes, for the lesson's BDPT
// and the engine's alike: the pixel's own value, or a splat onto the pixel the
// path images (t <= 1, divided by the number of light subpaths per pass, as in
// light tracing), and the per-strategy buffers when they are on.
#pragma once
#include "bdpt/bdpt.h"
#include "bdpt/strategies.h"
#include "core/film.h"
#include "core/render_loop.h"

namespace edubpt {

// ANCHOR: contribution_sink
// A finished contribution of strategy st: to the pixel's own value, or
// splatted (t <= 1, divided by the light subpaths per pass), and to the
// per-strategy buffers when they are on. Returns what it added (0 when
// accept_contribution refuses it).
struct ContributionSink {
    const BdptContext& bc;
    SampleContext& ctx;
    std::size_t own_pixel;
    Vec3 own_value;
    double inv_subpaths;

    // Forced inline: the engine's connection loops call it (chapter 11).
    [[gnu::always_inline]] Vec3 add(Strategy st, const Vec3& c, double w, bool splat, int px, int py) {
        Vec3 unweighted = c;
        Vec3 weighted = c * w;
        // c non-finite makes c w non-finite too (inf 0 is NaN): one check covers both.
        if (!accept_contribution(weighted, ctx.counters)) return Vec3(0);
        if (splat) {
            weighted *= inv_subpaths;
            unweighted *= inv_subpaths;
            ctx.splats.add(px, py, weighted);
        } else {
            own_value += weighted;
        }
        if (!ctx.slots) return weighted;
        const int K = bc.settings.strategy_max_length;
        const int slot = st.length() <= K ? strategy_slot(st) : longer_paths_slot(K);
        if (splat)
            ctx.splats.add_to_slot(px, py, slot, weighted, unweighted, w);
        else
            ctx.slots->add(own_pixel, slot, weighted, unweighted, w);
        return weighted;
    }
};
// ANCHOR_END: contribution_sink

}  // namespace edubpt
