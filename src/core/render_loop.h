// The one render loop every algorithm runs in: passes over all pixels, in
// parallel, deterministic for a seed whatever the number of threads, stoppable
// (Ctrl-C, time limit) between chunks without ever adding a partial pass.
#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/film.h"
#include "core/rng.h"

namespace edubpt {

// Contributions to pixels other than the one being sampled (light tracing's
// t <= 1 strategies). Kept per chunk and added in chunk order: deterministic.
// With a SlotFilm on, the same for each contribution's share in its slot.
// On a cache line of its own, so that two threads' chunks never share one.
class alignas(64) SplatBuffer {
public:
    void add(int px, int py, const Vec3& v) { entries_.push_back({px, py, v}); }
    void add_to_slot(int px, int py, int slot, const Vec3& weighted, const Vec3& unweighted, double weight) {
        slot_entries_.push_back({px, py, slot, weight, weighted, unweighted});
    }
    void clear() {
        entries_.clear();
        slot_entries_.clear();
    }
    void append(const SplatBuffer& other) {
        entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
        slot_entries_.insert(slot_entries_.end(), other.slot_entries_.begin(), other.slot_entries_.end());
    }
    struct Entry { int px, py; Vec3 value; };
    struct SlotEntry { int px, py, slot; double weight; Vec3 weighted, unweighted; };
    const std::vector<Entry>& entries() const { return entries_; }

    // The entries reordered by the band of rows they land in (band py / rows_per_band
    // of `bands`), each band's in the order they were added, so that the thread that
    // merges a band reads only its own: band_entries(b). Until the next add() or clear().
    void group_by_band(int rows_per_band, int bands) {
        group(entries_, band_begin_, rows_per_band, bands);
        group(slot_entries_, slot_band_begin_, rows_per_band, bands);
    }
    std::span<const Entry> band_entries(int band) const { return band_span(entries_, band_begin_, band); }
    std::span<const SlotEntry> band_slot_entries(int band) const {
        return band_span(slot_entries_, slot_band_begin_, band);
    }

private:
    // A stable counting sort by band; begin[b] .. begin[b + 1] is band b.
    template <class E>
    static void group(std::vector<E>& v, std::vector<std::size_t>& begin, int rows_per_band, int bands) {
        begin.assign(bands + 1, 0);
        for (const E& e : v) ++begin[e.py / rows_per_band + 1];
        for (int b = 0; b < bands; ++b) begin[b + 1] += begin[b];
        if (bands == 1) return;
        std::vector<std::size_t> at(begin.begin(), begin.end() - 1);
        thread_local std::vector<E> sorted;
        sorted.resize(v.size());
        for (const E& e : v) sorted[at[e.py / rows_per_band]++] = e;
        v.swap(sorted);
    }
    template <class E>
    static std::span<const E> band_span(const std::vector<E>& v, const std::vector<std::size_t>& begin, int band) {
        return {v.data() + begin[band], v.data() + begin[band + 1]};
    }

    std::vector<Entry> entries_;
    std::vector<SlotEntry> slot_entries_;
    std::vector<std::size_t> band_begin_, slot_band_begin_;
};

// What an estimator gets for one pixel sample.
struct SampleContext {
    Rng rng;
    SampleCounters& counters;
    SplatBuffer& splats;
    int thread;  // 0 .. threads-1, for per-thread scratch space
    // The estimator's slots (the BDPT's per-strategy buffers), or null: off, and
    // then nothing is spent on them. A pixel's own shares go straight in (only this
    // sample touches that pixel during the pass); shares of other pixels go
    // through `splats`.
    SlotFilm* slots = nullptr;
};

struct RenderOptions {
    std::int64_t passes = 16;   // samples per pixel; ignored when seconds > 0
    double seconds = 0;         // run until this much time has passed (whole passes)
    int threads = 0;            // 0: all cores
    std::uint64_t seed = 1;
    Sampler sampler = Sampler::Independent;  // what makes each pixel's numbers (core/rng.h)
    // Index of the first pass: a progressive caller that renders pass after pass
    // continues the same random streams, so its image equals one long run's.
    std::int64_t first_pass = 0;
    // Per-render stop request (the viewer's restart), checked with interrupt_flag().
    std::atomic<bool>* cancel = nullptr;
    // Slots to accumulate into (the BDPT's per-strategy buffers), or null. They
    // are kept across calls, like first_pass. While they are on, Ctrl-C stops
    // between passes only, so that they never hold part of a pass; `cancel` stops
    // at once, and then they do hold part of one: its caller must discard them
    // (BdptRenderer::render_pass does, for the viewer's restart).
    SlotFilm* slots = nullptr;
};

struct ProgressInfo {
    std::int64_t passes_done;
    std::int64_t passes_total;  // 0 when running for a time
    double elapsed_seconds;
    double time_budget;         // 0 when running for a pass count
    std::uint64_t samples;
};

struct RenderResult {
    Film film;
    SampleCounters counters;
    double seconds = 0;
    bool interrupted = false;
};

// Set by the command line's SIGINT handler; the loop stops at the next chunk.
std::atomic<bool>& interrupt_flag();

int resolve_threads(int requested);

// The processor's name (/proc/cpuinfo's "model name"), for benchmarks' output.
std::string cpu_model();

// The process's CPU time so far, all threads together (for rates per CPU second).
double process_cpu_seconds();

// What a row estimator gets: one row of one pass, each pixel with its own stream,
// and what SampleContext has besides the stream.
struct RowContext {
    int py, width;
    std::uint64_t seed;
    std::int64_t pass;
    SampleCounters& counters;
    SplatBuffer& splats;
    int thread;
    SlotFilm* slots = nullptr;
    Sampler sampler = Sampler::Independent;
    // The random stream of pixel (px, py) in this pass, as SampleContext::rng has it.
    Rng pixel_rng(int px) const {
        return Rng::for_pixel(sampler, seed, pass, static_cast<std::uint64_t>(py) * width + px);
    }
};

// One pixel sample: returns the value for pixel (px, py) and may splat.
// Optionally also a row form, for speed: all of a row's samples at once, each
// out[px] bit for bit the value the per-pixel form returns, and the same splats
// (the path tracer's four paths and the BDPT's four samples in flight).
class PixelEstimator {
public:
    using One = std::function<Vec3(int px, int py, SampleContext&)>;
    using Row = std::function<void(RowContext&, Vec3* out)>;
    PixelEstimator() = default;
    template <class F, class = std::enable_if_t<std::is_invocable_r_v<Vec3, F&, int, int, SampleContext&>>>
    PixelEstimator(F one) : one_(std::move(one)) {}
    PixelEstimator(One one, Row row) : one_(std::move(one)), row_(std::move(row)) {}

    Vec3 operator()(int px, int py, SampleContext& ctx) const { return one_(px, py, ctx); }
    const Row& row() const { return row_; }  // empty: none
    explicit operator bool() const { return static_cast<bool>(one_); }

private:
    One one_;
    Row row_;
};

RenderResult render_passes(int width, int height, const RenderOptions& options,
                           const PixelEstimator& estimator,
                           const std::function<void(const ProgressInfo&)>& progress = {});

// ANCHOR: progressive_render
// An estimator's passes added up, more at a time or one by one, for the callers
// that render progressively (the BDPT's renderer, the viewer, the convergence
// runs): pass n gets the random streams of pass n of one long render
// (RenderOptions::first_pass), so that after N passes the image is the one
// `edubpt render --spp N` makes with the same seed and sampler.
class ProgressiveRender {
public:
    ProgressiveRender(int width, int height, PixelEstimator estimator, std::uint64_t seed, Sampler sampler);

    // More passes, as `options` asks for them (passes or seconds, threads,
    // cancel, the slots); the seed, the sampler and the first pass
    // are this render's. Completed passes are kept when it is interrupted.
    RenderResult run(RenderOptions options, const std::function<void(const ProgressInfo&)>& progress = {});
    // One more pass, stopped as soon as *cancel is set; false when stopped: then
    // the film, the counters and the time keep nothing of it (the slots, when
    // given, hold part of it: their owner discards them).
    bool render_pass(std::atomic<bool>* cancel, int threads, SlotFilm* slots = nullptr);

    std::int64_t passes() const { return film_.passes(); }
    const Film& film() const { return film_; }
    const SampleCounters& counters() const { return counters_; }
    double seconds() const { return seconds_; }  // wall time of the passes kept
    void reset();  // forget every pass

private:
    int width_, height_;
    PixelEstimator estimator_;
    std::uint64_t seed_;
    Sampler sampler_;
    Film film_;
    SampleCounters counters_;
    double seconds_ = 0;
};
// ANCHOR_END: progressive_render

}  // namespace edubpt
