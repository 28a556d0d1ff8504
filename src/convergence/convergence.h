// Chapter "results" (レンダリング結果, lecture Part 7): what accuracy costs in time.
// An algorithm renders progressively; at log-spaced moments its image is scored
// against a reference, with the reference's own noise taken out, so that error
// against seconds can be plotted, compared at equal time, and read as a rate.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/film.h"
#include "core/render_loop.h"
#include "core/scene.h"

namespace edubpt {

// ANCHOR: error_metrics
// The relative error divides by R^2 + eps Rbar^2, Rbar the reference's mean over
// pixels and channels, so that dark pixels do not dominate and the number does not
// depend on the image's overall brightness (a pinhole's image is darker than a lens's):
//   relMSE = mean over pixels and channels of ((I - R)^2 - Var R) / (R^2 + eps Rbar^2).
constexpr double kRelMseEpsilon = 1e-2;

struct ErrorMetrics {
    double rel_mse = 0;         // corrected for the reference's noise
    double rmse = 0;            // sqrt(max(0, mean((I - R)^2 - Var R)))
    double rel_mse_raw = 0;     // without the correction: what a noisy reference reports
    double rmse_raw = 0;
    double reference_floor = 0; // mean Var R / (R^2 + eps Rbar^2): the reference's own relMSE
    // mean Var I / (R^2 + eps Rbar^2): the image's own variance, estimated from its passes.
    // For an unbiased image E[relMSE] = own_rel_var; what is left over is bias^2.
    double own_rel_var = 0;
    double excess = 0;            // rel_mse - own_rel_var: the relative bias^2
    double excess_std_error = 0;  // its standard error over the pixels
};

// Score `image` against `reference`. For independent I and R,
// E[(I - R)^2] = (I - T)^2 + Var R (T the true value), so subtracting the
// reference's variance of the mean leaves the error against the truth.
// `image_variance` and `reference_variance` may be empty (taken as zero).
ErrorMetrics measure_error(const Image& image, const Image& image_variance, const Image& reference,
                           const Image& reference_variance);
// ANCHOR_END: error_metrics
// eps Rbar^2: what the relative error adds to R^2 (eps = kRelMseEpsilon; 1 for a black reference).
double rel_mse_offset(const Image& reference);
// Each pixel's relative squared error (I - R)^2 / (R^2 + eps Rbar^2), the mean over its
// channels, no variance taken out: the terms whose mean is measure_error's rel_mse_raw
// (the viewer's error map). Same size as `image`, which must be the reference's.
Image relative_error_map(const Image& image, const Image& reference);

// One run of the report: an algorithm of the registry and the choices it makes,
// written "bdpt:heuristic=balance", "pt:max_path_length=2", "pt:rr=off:max_path_length=8",
// "pt:lens=pinhole" (or lens=RADIUS), "bdpt:sampler=sobol".
struct RunSpec {
    std::string label;      // as written
    std::string algorithm;  // registry name: pt, lt, lt-connect, bdpt
    std::optional<std::string> heuristic;
    std::optional<int> max_path_length;
    std::optional<bool> russian_roulette;
    std::optional<double> lens_radius;
    std::optional<Sampler> sampler;  // sampler=independent|sobol
};
// Throws std::invalid_argument naming what is wrong; max_path_length=K obeys
// max_path_length_problem (core/render_rules.h).
RunSpec parse_run_spec(const std::string& text);
std::vector<RunSpec> parse_run_list(const std::string& comma_separated);
// The scene a run renders: the base scene with the run's choices applied.
Scene apply_run_spec(const Scene& base, const RunSpec& spec);
// Whether the run changes the image itself (a different camera), not only how it is estimated:
// such runs need their own reference. Returns the key of that reference ("" for the scene's own).
std::string reference_key(const Scene& base, const RunSpec& spec);
// Whether the settings make the estimator biased by construction (a hard path-length cut).
bool biased_by_construction(const Scene& base, const RunSpec& spec);

// The studies of the report: which runs answer which question.
struct Study {
    std::string name;      // algorithms, heuristics, path-length, lens, sampler
    std::string question;  // one line for the report
    std::vector<RunSpec> runs;
};
// `available(name)` tells whether the registry has an algorithm. Unknown name: invalid_argument.
Study make_study(const std::string& name, const std::function<bool(const std::string&)>& available);
std::vector<std::string> study_names();

// A reference image with its per-pixel variance of the mean.
struct Reference {
    Image mean, variance;
    std::string algorithm;
    std::int64_t spp = 0;
    std::uint64_t seed = 0;
    double seconds = 0;
};
// Write FILE (.exr), FILE's stem + "-variance.exr" and stem + ".json" beside it.
void write_reference(const std::string& exr_path, const Reference& ref, const std::string& scene);
// Read them back; the variance is zero (with a warning to stderr) when its file is missing,
// the record (algorithm, spp, seed, seconds) empty when the side-car is.
Reference read_reference(const std::string& exr_path);
// The same with the image at `exr_path` already read (`mean`): its side files only.
Reference read_reference_beside(Image mean, const std::string& exr_path);
// The side-car's record into `ref`. Throws InputError naming the file and the field:
// "ref.json: spp: expected an integer, found \"lots\"", "ref.json: byte 12: parse error ...".
void read_reference_record(const std::string& json_path, Reference& ref);
std::string reference_variance_path(const std::string& exr_path);
std::string reference_json_path(const std::string& exr_path);
// A reference image given by --reference, read and checked before any work: readable,
// of the size `width` x `height` (what has that size: "the runs", "the image"),
// every pixel finite and not negative. Throws InputError("--reference", ...).
Image read_given_reference_image(const std::string& path, int width, int height, const std::string& sized);

struct Checkpoint {
    double seconds = 0;     // render time so far (scoring excluded)
    std::int64_t spp = 0;   // passes so far
    ErrorMetrics error;
};

struct ConvergenceOptions {
    double seconds = 0;          // stop after this much render time ...
    std::int64_t max_spp = 0;    // ... or after this many passes (the first limit reached)
    int threads = 0;
    std::uint64_t seed = 1;
    // The runs' sampler; a reference keeps the independent one, whose passes are
    // independent, so that its variance of the mean is what the film estimates.
    Sampler sampler = Sampler::Independent;
    double first_checkpoint = 0.05;  // seconds (time schedule)
    int checkpoints_per_decade = 8;
    // Checkpoints by passes (1, 2, 3, 4, 6, ...: log-spaced) instead of by time:
    // deterministic, for the tests.
    bool schedule_by_spp = false;
    // Measure time as the process's CPU time divided by the threads: on a shared
    // machine, what the run would take on `threads` cores of its own.
    bool cpu_clock = false;
    std::atomic<bool>* cancel = nullptr;
};

struct ConvergenceResult {
    std::vector<Checkpoint> checkpoints;
    Film film{0, 0};
    SampleCounters counters;
    double seconds = 0;
    bool interrupted = false;
};

// Render pass after pass (RenderOptions::first_pass continues the streams, so the
// image equals one long run's) and score at log-spaced moments. The last pass is
// always scored. `on_checkpoint` is called after each one (progress display).
// With an empty reference nothing is scored: that is how references are rendered.
ConvergenceResult run_convergence(int width, int height, const PixelEstimator& estimator,
                                  const Reference& reference, const ConvergenceOptions& options,
                                  const std::function<void(const Checkpoint&)>& on_checkpoint = {});

// Least-squares slope of log(y) against log(x) over the points with x >= x_min.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y, double x_min = 0);

// What a run's checkpoints say about it.
struct Verdict {
    bool biased = false;          // the error levels off above the noise: bias^2 dominates
    bool undecided = false;       // too few passes, or the reference's noise unknown: "cannot tell"
    double bias2 = 0;             // the relative bias^2 estimate at the end (excess)
    double bias2_z = 0;           // excess / its standard error
    double slope_rmse = 0;        // of RMSE against seconds, over the second half of the run
    std::optional<double> seconds_to_1e2, seconds_to_1e3;  // first time relMSE <= 1e-2, 1e-3
    std::string text;             // one line for the report
};
// Fewer passes than this leave the image's own variance unmeasured: no verdict.
constexpr std::int64_t kMinPassesToJudge = 4;
// `reference_variance_known`: false for a reference given without its variance image,
// whose own noise then cannot be told from a bias.
Verdict judge_run(const std::vector<Checkpoint>& checkpoints, bool reference_variance_known = true);

// Where the hard regions of a scene appear in the image (pixels, top-left origin):
// the caustic under the glass ball, the mirror ball's reflection, the area near
// the light. Found by projecting scene points through the camera's lens centre;
// a region the scene does not have, or that falls outside the image, is left out.
struct CropRegion {
    std::string name, description;
    int x = 0, y = 0, width = 0, height = 0;
};
std::vector<CropRegion> crop_regions(const Scene& scene);

// Bare ray-scene intersection rate: random rays through the scene (origins in the
// box around its small spheres and the lens, directions uniform), SceneLanes::intersect
// only, nothing else; with four_at_once, SceneLanes::intersect_rays on four rays at a
// time (as the path tracer casts them). Rays per second over `threads` threads
// (0: all cores). The rays are made before the clock starts, then cast again and
// again: only the casting is timed.
double bare_ray_rate(const Scene& scene, int threads, double seconds, bool four_at_once = false);
// The same for shadow rays: random segments between two points of that box,
// SceneLanes::visible_segments kSegmentLanes at a time, the spheres that hold both ends (in a
// box of walls, the walls) skipped as the BDPT's connections skip them.
double bare_shadow_ray_rate(const Scene& scene, int threads, double seconds);

// Text for the CSV files: a number with 6 significant digits.
std::string number(double v);
// Write `value` as an indented JSON file, atomically (write_text_file); text that is
// not UTF-8 is written with U+FFFD in its place.
void write_json_file(const std::string& path, const nlohmann::ordered_json& value);

}  // namespace edubpt
