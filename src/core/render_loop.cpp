#include "core/render_loop.h"

#include <fstream>

#include <omp.h>
#include <time.h>

namespace edubpt {

std::atomic<bool>& interrupt_flag() {
    static std::atomic<bool> flag{false};
    return flag;
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

int resolve_threads(int requested) {
    return requested > 0 ? requested : omp_get_num_procs();
}

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

namespace {

constexpr int kRowsPerChunk = 4;
// The merge's bands of rows (see merge_splats): 16 rows each, so that the pixels
// a band's splats land on stay in the core's cache.
constexpr int kRowsPerBand = 16;

// Whether a chunk must not start. Ctrl-C stops mid-pass only without slots
// (they would keep part of the pass); `cancel` always does: its caller
// starts over.
bool stop_mid_pass(const RenderOptions& options) {
    return (!options.slots && interrupt_flag().load(std::memory_order_relaxed)) ||
           (options.cancel && options.cancel->load(std::memory_order_relaxed));
}

// One render's passes: the image in chunks of rows that the threads take one at a
// time, each chunk with its own splats, each thread with its own counters.
class Passes {
public:
    Passes(int image_width, int image_height, const RenderOptions& render_options, const PixelEstimator& pixel_estimator)
        : width(image_width), height(image_height), threads(resolve_threads(render_options.threads)),
          options(render_options), estimator(pixel_estimator), splats(chunks), thread_counters(threads),
          pass(static_cast<size_t>(width) * height) {}

    // Pass p into `pass` and the chunks' splats; false when it was stopped before
    // every chunk was done.
    bool render(std::int64_t p) {
        std::atomic<bool> stopped{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
        for (int c = 0; c < chunks; ++c) {
            if (stopped.load(std::memory_order_relaxed)) continue;
            if (stop_mid_pass(options)) {
                stopped = true;
                continue;
            }
            render_chunk(c, p, omp_get_thread_num());
        }
        return !stopped;
    }

    void merge_splats(Film& film);

    SampleCounters total_counters() const {
        SampleCounters sum;
        for (const auto& c : thread_counters) sum += c;
        return sum;
    }

private:
    void render_chunk(int c, std::int64_t p, int t) {
        SampleCounters& counters = thread_counters[t];
        splats[c].clear();
        for (int py = c * kRowsPerChunk; py < std::min(height, (c + 1) * kRowsPerChunk); ++py) {
            if (estimator.row()) render_row(py, p, t, splats[c], counters);
            else render_pixels(py, p, t, splats[c], counters);
        }
        splats[c].group_by_band(kRowsPerBand, bands);  // while they are in this core's cache
    }

    // Row py of pass p by the estimator's row form.
    void render_row(int py, std::int64_t p, int t, SplatBuffer& chunk_splats, SampleCounters& counters) {
        RowContext row{py,           width, options.seed, options.first_pass + p, counters, chunk_splats, t,
                       options.slots, options.sampler};
        Vec3* out = &pass[static_cast<size_t>(py) * width];
        estimator.row()(row, out);
        for (int px = 0; px < width; ++px) {
            ++counters.samples;
            if (!accept_contribution(out[px], counters)) out[px] = Vec3{};
        }
    }

    // Row py of pass p one pixel sample at a time, each pixel with its own stream.
    void render_pixels(int py, std::int64_t p, int t, SplatBuffer& chunk_splats, SampleCounters& counters) {
        for (int px = 0; px < width; ++px) {
            const std::uint64_t pixel = static_cast<std::uint64_t>(py) * width + px;
            SampleContext ctx{Rng::for_pixel(options.sampler, options.seed, options.first_pass + p, pixel), counters, chunk_splats,
                              t, options.slots};
            const Vec3 v = estimator(px, py, ctx);
            ++counters.samples;
            pass[pixel] = accept_contribution(v, counters) ? v : Vec3{};
        }
    }

    const int width, height, threads;
    const int chunks = (height + kRowsPerChunk - 1) / kRowsPerChunk;
    const int bands = (height + kRowsPerBand - 1) / kRowsPerBand;
    const RenderOptions& options;
    const PixelEstimator& estimator;
    std::vector<SplatBuffer> splats;  // one buffer per chunk
    std::vector<SampleCounters> thread_counters;
    std::vector<Vec3> pass;
};

// ANCHOR: merge_splats
// Splats, chunk after chunk: the same order whatever the thread count. Each
// thread takes a band of 16 rows at a time and adds the splats that land in
// it, so that no two threads touch one pixel, and the band's pixels stay in
// the core's cache; each chunk has grouped its splats by band already.
void Passes::merge_splats(Film& film) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int band = 0; band < bands; ++band) {
        const int first_row = band * kRowsPerBand, end_row = std::min(height, first_row + kRowsPerBand);
        SampleCounters& counters = thread_counters[omp_get_thread_num()];
        for (const SplatBuffer& b : splats)
            for (const auto& e : b.band_entries(band))
                if (accept_contribution(e.value, counters))
                    pass[static_cast<size_t>(e.py) * width + e.px] += e.value;
        if (options.slots)
            for (const SplatBuffer& b : splats)
                for (const auto& e : b.band_slot_entries(band))
                    options.slots->add(static_cast<size_t>(e.py) * width + e.px, e.slot, e.weighted,
                                            e.unweighted, e.weight);
        // The finished band into the film, by the same thread.
        film.add_pixels(pass, static_cast<size_t>(first_row) * width, static_cast<size_t>(end_row) * width);
    }
    if (options.slots) options.slots->end_pass();
    film.end_pass();
}
// ANCHOR_END: merge_splats

}  // namespace

RenderResult render_passes(int width, int height, const RenderOptions& options,
                           const PixelEstimator& estimator,
                           const std::function<void(const ProgressInfo&)>& progress) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
    Passes passes(width, height, options, estimator);
    RenderResult result{Film(width, height), {}, 0, false};
    for (std::int64_t p = 0;; ++p) {
        if (options.seconds > 0 ? (p > 0 && elapsed() >= options.seconds) : p >= options.passes) break;
        // With slots on, Ctrl-C stops here, between passes.
        if (options.slots && interrupt_flag().load(std::memory_order_relaxed)) {
            result.interrupted = true;
            break;
        }
        if (!passes.render(p)) {  // a partial pass is discarded: every pixel keeps the same count
            result.interrupted = true;
            break;
        }
        passes.merge_splats(result.film);
        if (progress)
            progress({p + 1, options.seconds > 0 ? 0 : options.passes, elapsed(), options.seconds,
                      passes.total_counters().samples});
    }
    result.counters = passes.total_counters();
    result.seconds = elapsed();
    return result;
}

ProgressiveRender::ProgressiveRender(int width, int height, PixelEstimator estimator, std::uint64_t seed,
                                     Sampler sampler)
    : width_(width), height_(height), estimator_(std::move(estimator)), seed_(seed), sampler_(sampler),
      film_(width, height) {}

RenderResult ProgressiveRender::run(RenderOptions options, const std::function<void(const ProgressInfo&)>& progress) {
    options.seed = seed_;
    options.sampler = sampler_;
    options.first_pass = film_.passes();  // the streams continue
    RenderResult r = render_passes(width_, height_, options, estimator_, progress);
    film_.merge(r.film);
    counters_ += r.counters;
    seconds_ += r.seconds;
    return r;
}

bool ProgressiveRender::render_pass(std::atomic<bool>* cancel, int threads, SlotFilm* slots) {
    RenderOptions options;
    options.passes = 1;
    options.threads = threads;
    options.cancel = cancel;
    options.slots = slots;
    const SampleCounters counters = counters_;
    const double seconds = seconds_;
    if (!run(options).interrupted) return true;
    counters_ = counters;  // the film took nothing of the stopped pass (render_passes)
    seconds_ = seconds;
    return false;
}

void ProgressiveRender::reset() {
    film_ = Film(width_, height_);
    counters_ = {};
    seconds_ = 0;
}

}  // namespace edubpt
