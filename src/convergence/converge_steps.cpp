#include "convergence/converge_steps.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "app/algorithms.h"
#include "app/cli_errors.h"
#include "app/flag_rules.h"
#include "core/image.h"
#include "core/input_error.h"
#include "core/memory_budget.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

#ifndef EDUBPT_SOURCE_DIR
#define EDUBPT_SOURCE_DIR "."
#endif

namespace edubpt {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// The references' seed: independent of every run's.
constexpr std::uint64_t kReferenceSeedOffset = 1000003;

// A run's scene, camera and estimator; the estimator refers to the first two.
struct RunSetup {
    Scene scene;
    std::unique_ptr<Camera> camera;
    PixelEstimator estimator;
};

// Throws std::invalid_argument for a run the registry cannot make.
std::unique_ptr<RunSetup> setup_run(const Scene& base, const RunSpec& spec) {
    if (!find_algorithm(spec.algorithm))
        throw std::invalid_argument("run \"" + spec.label + "\": unknown algorithm \"" + spec.algorithm + "\"");
    if (spec.heuristic && spec.algorithm != "bdpt")
        throw std::invalid_argument("run \"" + spec.label + "\": heuristic= is a bdpt setting");
    auto r = std::make_unique<RunSetup>();
    r->scene = apply_run_spec(base, spec);
    r->camera = std::make_unique<Camera>(r->scene.camera);
    AlgorithmOptions ao;
    if (spec.heuristic) ao.heuristic = parse_heuristic(*spec.heuristic);
    r->estimator = make_estimator(spec.algorithm, r->scene, *r->camera, ao);
    return r;
}

bool available(const std::string& algorithm) { return find_algorithm(algorithm) != nullptr; }

// Runs `write`; a file it cannot write is said and noted in the plan, and the work goes on.
void write_or_note(const ConvergePlan& plan, const std::function<void()>& write) {
    try {
        write();
    } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "edubpt converge: error: %s; the file there before, if any, is as it was\n", e.what());
        plan.failed_writes.push_back(e.what());
    }
}

// "256 passes" or "10 s".
std::string budget_text(const ConvergenceOptions& o) {
    return o.max_spp > 0 ? std::to_string(o.max_spp) + " passes" : number(o.seconds) + " s";
}

// --- plan ---

Scene report_scene(const ConvergeArgs& a) {
    SceneOverrides o;
    if (!a.resolution.empty()) std::tie(o.width, o.height) = parse_resolution(a.resolution);
    if (!a.seed.empty()) o.seed = parse_seed("--seed", a.seed);
    return with_overrides(load_scene(a.scene), o);
}

// --algos is the study "algorithms" with the runs it names; --study all is every study.
std::vector<Study> plan_studies(const ConvergeArgs& a) {
    std::vector<std::string> names;
    for (const auto& s : a.studies)
        if (s == "all")
            for (const auto& n : study_names()) names.push_back(n);
        else
            names.push_back(s);
    std::vector<Study> studies;
    if (!a.algos.empty())
        studies.push_back({"algorithms", "Which run reaches a given error first?", parse_run_list(a.algos)});
    else if (names.empty())
        studies.push_back(make_study("algorithms", available));
    for (const auto& n : names)
        if (!(n == "algorithms" && !a.algos.empty())) studies.push_back(make_study(n, available));
    return studies;
}

// Each run once (a run several studies name renders once), each set up once to check it:
// what is wrong with a run is said with the flag that named it.
std::vector<RunSpec> distinct_runs(const ConvergeArgs& a, const std::vector<Study>& studies, const Scene& base) {
    std::vector<RunSpec> runs;
    std::set<std::string> seen;
    for (const auto& study : studies)
        for (const auto& r : study.runs)
            if (seen.insert(r.label).second) {
                try {
                    setup_run(base, r);
                } catch (const InputError&) {
                    throw;
                } catch (const std::invalid_argument& e) {
                    throw InputError(study.name == "algorithms" && !a.algos.empty() ? "--algos" : "--study", e.what());
                }
                runs.push_back(r);
            }
    return runs;
}

ConvergenceOptions run_options(const ConvergeArgs& a, int threads, std::uint64_t seed) {
    ConvergenceOptions o;
    o.seconds = a.spp > 0 ? 0 : a.seconds;
    o.max_spp = a.spp;
    o.schedule_by_spp = a.spp > 0;
    o.cpu_clock = a.clock == "cpu";
    o.threads = threads;
    o.seed = seed;
    o.first_checkpoint = o.seconds > 0 ? std::min(0.05, o.seconds / 100) : 0.05;
    return o;
}

// --reference-spp, else --reference-time, else 8 times a run's budget.
ConvergenceOptions reference_options(const ConvergeArgs& a, int threads, std::uint64_t seed) {
    ConvergenceOptions o;
    if (a.reference_spp > 0) o.max_spp = a.reference_spp;
    else if (a.reference_seconds > 0) o.seconds = a.reference_seconds;
    else if (a.spp > 0) o.max_spp = 8 * a.spp;
    else o.seconds = 8 * a.seconds;
    o.cpu_clock = a.clock == "cpu";
    o.threads = threads;
    o.seed = seed;
    return o;
}

// --- references ---

// A given reference, read and checked before any work: readable, the runs' size,
// every pixel finite and not negative (and its variance beside it).
Reference checked_reference(const std::string& path, int width, int height) {
    // The image alone first: refused before its side files are read and said anything about.
    Image mean = read_given_reference_image(path, width, height, "the runs are");
    try {
        Reference ref = read_reference_beside(std::move(mean), path);
        if (const std::string bad = first_bad_pixel(ref.variance); !bad.empty())
            throw InputError("--reference", path + ": its variance image: " + bad);
        return ref;
    } catch (const std::runtime_error& e) {
        throw InputError("--reference", e.what());
    }
}

std::string reference_png(const std::string& key) {
    return fs::path(reference_file_name(key)).replace_extension(".png").string();
}

// The reference of the camera with `lens_radius` (the scene's if none), rendered and written.
Reference render_reference(const ConvergePlan& plan, const std::string& key, std::optional<double> lens_radius) {
    RunSpec spec = parse_run_spec(plan.reference_algorithm);
    spec.lens_radius = lens_radius;
    const auto setup = setup_run(plan.base, spec);
    const ConvergenceOptions& o = plan.reference_options;
    if (!plan.quiet)
        std::fprintf(stderr, "  reference%s%s: %s, %s ...\n", key.empty() ? "" : " ", key.c_str(),
                     plan.reference_algorithm.c_str(), budget_text(o).c_str());
    const ConvergenceResult r = run_convergence(plan.width, plan.height, setup->estimator, Reference{}, o);
    if (r.interrupted) throw std::runtime_error("interrupted while making the reference");
    Reference ref{r.film.mean(), r.film.variance_of_mean(), plan.reference_algorithm, r.film.passes(), o.seed,
                  r.seconds};
    write_or_note(plan, [&] { write_reference((fs::path(plan.dir) / reference_file_name(key)).string(), ref, plan.scene_path); });
    return ref;
}

// --- runs ---

ConvergenceResult render_run(const ConvergePlan& plan, const RunSpec& run, const Reference& reference) {
    const auto setup = setup_run(plan.base, run);
    const bool tty = !plan.quiet && isatty(2);
    const auto progress = [&](const Checkpoint& c) {
        if (tty)
            std::fprintf(stderr, "\r  %-28s %7.2f s %6lld spp  relMSE %.3e   ", run.label.c_str(), c.seconds,
                         static_cast<long long>(c.spp), c.error.rel_mse);
    };
    ConvergenceOptions options = plan.run_options;
    options.sampler = setup->scene.render.sampler;
    ConvergenceResult r = run_convergence(plan.width, plan.height, setup->estimator, reference, options, progress);
    if (r.interrupted) throw std::runtime_error("interrupted during run " + run.label);
    return r;
}

// images/RUN.exr (linear) and images/RUN.png (sRGB, with the exposure).
void write_run_images(const ConvergePlan& plan, const std::string& label, const Image& image) {
    const fs::path exr = fs::path(plan.dir) / run_image_path(label);
    write_or_note(plan, [&] { write_image(exr.string(), image); });
    write_or_note(plan, [&] { write_image(fs::path(exr).replace_extension(".png").string(), image, plan.exposure); });
}

// The run's last line on stderr, and its rejected samples if any.
void print_run_end(const ConvergePlan& plan, const RunSpec& run, const ConvergenceResult& r, const Verdict& verdict) {
    if (!plan.quiet) {
        const auto& last = r.checkpoints.back();
        std::fprintf(stderr, "%s  %-28s %7.2f s %6lld spp  relMSE %.3e  RMSE %.3e  %s%s\n", isatty(2) ? "\r" : "",
                     run.label.c_str(), last.seconds, static_cast<long long>(last.spp), last.error.rel_mse,
                     last.error.rmse, verdict.undecided ? "cannot tell" : verdict.biased ? "BIASED" : "unbiased",
                     biased_by_construction(plan.base, run) ? " (by its settings)" : "");
    }
    if (r.counters.rejected() > 0)
        std::fprintf(stderr, "  %s: rejected samples: %llu non-finite, %llu negative\n", run.label.c_str(),
                     static_cast<unsigned long long>(r.counters.non_finite),
                     static_cast<unsigned long long>(r.counters.negative));
}

// --- files ---

std::string opt_number(const std::optional<double>& v) { return v ? number(*v) : ""; }

// Every checkpoint of every run (each run once).
std::string convergence_csv(const std::vector<ConvergeReport::Run>& runs) {
    std::ostringstream csv;
    csv << "algorithm,seconds,spp,rel_mse,rmse,rel_mse_raw,rmse_raw,reference_floor,own_rel_var,bias2,"
           "bias2_std_error\n";
    std::set<std::string> seen;
    for (const auto& run : runs) {
        if (!seen.insert(run.label).second) continue;
        for (const auto& c : run.result.checkpoints)
            csv << run.label << ',' << number(c.seconds) << ',' << c.spp << ',' << number(c.error.rel_mse) << ','
                << number(c.error.rmse) << ',' << number(c.error.rel_mse_raw) << ',' << number(c.error.rmse_raw) << ','
                << number(c.error.reference_floor) << ',' << number(c.error.own_rel_var) << ','
                << number(c.error.excess) << ',' << number(c.error.excess_std_error) << '\n';
    }
    return csv.str();
}

// One row per run of each study: its last checkpoint, its rates and its verdict.
std::string summary_csv(const std::vector<ConvergeReport::Run>& runs) {
    std::ostringstream sum;
    sum << "study,algorithm,base_algorithm,reference,seconds,spp,samples_per_second,rays_per_second,rel_mse,rmse,"
           "reference_floor,bias2,bias2_z,slope_rmse,seconds_to_1e-2,seconds_to_1e-3,biased_by_settings,biased,verdict,"
           "image\n";
    for (const auto& run : runs) {
        const auto& last = run.result.checkpoints.back();
        const double secs = run.result.seconds;
        const Verdict& v = run.verdict;
        sum << run.study << ',' << run.label << ',' << run.algorithm << ',' << run.reference << ',' << number(secs)
            << ',' << last.spp << ',' << number(double(run.result.counters.samples) / secs) << ','
            << number(double(run.result.counters.rays) / secs) << ',' << number(last.error.rel_mse) << ','
            << number(last.error.rmse) << ',' << number(last.error.reference_floor) << ',' << number(v.bias2) << ','
            << number(v.bias2_z) << ',' << number(v.slope_rmse) << ',' << opt_number(v.seconds_to_1e2) << ','
            << opt_number(v.seconds_to_1e3) << ',' << (run.biased_by_settings ? "yes" : "no") << ','
            << (v.undecided ? "cannot tell" : v.biased ? "biased" : "unbiased") << ",\"" << v.text << "\"," << run.image << '\n';
    }
    return sum.str();
}

Json crops_json(const std::vector<CropRegion>& regions) {
    Json crops = Json::array();
    for (const auto& c : regions)
        crops.push_back({{"name", c.name},
                         {"description", c.description},
                         {"x", c.x},
                         {"y", c.y},
                         {"width", c.width},
                         {"height", c.height}});
    return crops;
}

// Each reference by its key ("scene" for the scene's camera): its file and how it was made.
Json references_json(const ConvergePlan& plan, const ReferenceSet& references) {
    Json out = Json::object();
    for (const auto& [key, ref] : references) {
        const bool given = key.empty() && !plan.given_reference.empty();
        out[key.empty() ? "scene" : key] = {{"file", given ? plan.given_reference : reference_file_name(key)},
                                            {"png", reference_png(key)},
                                            {"algorithm", ref.algorithm},
                                            {"spp", ref.spp},
                                            {"seed", ref.seed},
                                            {"seconds", ref.seconds}};
    }
    return out;
}

Json studies_json(const std::vector<Study>& studies) {
    Json out = Json::array();
    for (const auto& study : studies) {
        Json labels = Json::array();
        for (const auto& r : study.runs) labels.push_back(r.label);
        out.push_back({{"name", study.name}, {"question", study.question}, {"runs", labels}});
    }
    return out;
}

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    return date;
}

// What the plotting script and report.md say about the report as a whole.
Json meta_json(const ConvergePlan& plan, const ReferenceSet& references) {
    const ConvergenceOptions& o = plan.run_options;
    return {{"scene", plan.scene_path},
            {"width", plan.width},
            {"height", plan.height},
            {"seconds", o.seconds},
            {"spp", o.max_spp},
            {"threads", o.threads},
            {"hardware_threads", std::thread::hardware_concurrency()},
            {"machine", cpu_model()},
            {"date", utc_now()},
            {"exposure", plan.exposure},
            {"clock", o.cpu_clock ? "cpu" : "wall"},
            {"seed", o.seed},
            {"rel_mse_epsilon", kRelMseEpsilon},
            {"references", references_json(plan, references)},
            {"studies", studies_json(plan.studies)}};
}

}  // namespace

std::string reference_file_name(const std::string& key) {
    return key.empty() ? "reference.exr" : "reference-" + key + ".exr";
}

// "bdpt:heuristic=balance" -> "images/bdpt_heuristic-balance.exr".
std::string run_image_path(const std::string& label) {
    std::string stem = label;
    for (char& c : stem) {
        if (c == ':') c = '_';
        else if (c == '=') c = '-';
        else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
    }
    return (fs::path("images") / (stem + ".exr")).string();
}

std::pair<int, int> parse_resolution(const std::string& text) {
    if (const std::string problem = flag_rules::image_size_problem(text, 2, kMaxImageSide, "320x240"); !problem.empty())
        throw InputError("--resolution", problem);
    return *flag_rules::parse_whole_pair(text, 'x');
}

ConvergePlan plan_converge(const ConvergeArgs& a) {
    ConvergePlan p;
    p.scene_path = a.scene;
    p.base = report_scene(a);
    const Camera camera(p.base.camera);
    p.width = camera.width();
    p.height = camera.height();
    p.studies = plan_studies(a);
    p.runs = distinct_runs(a, p.studies, p.base);
    p.reference_algorithm = !a.reference_algo.empty() ? a.reference_algo : (available("bdpt") ? "bdpt" : "pt");
    setup_run(p.base, parse_run_spec(p.reference_algorithm));
    p.dir = a.out.empty() ? (fs::path("out") / "converge" / fs::path(a.scene).stem()).string() : a.out;
    check_creatable_directory(a.out.empty() ? "--out" : "-o", p.dir);
    // Each run's film, the references, their images.
    check_memory(render_image_bytes(p.width, p.height) * 3,
                 "converge at " + std::to_string(p.width) + "x" + std::to_string(p.height), a.memory_limit_gib);
    const int threads = resolve_threads(a.threads);
    check_thread_stacks(threads, render_image_bytes(p.width, p.height) * 3);
    p.run_options = run_options(a, threads, p.base.render.seed);
    p.reference_options = reference_options(a, threads, p.base.render.seed + kReferenceSeedOffset);
    p.given_reference = a.reference;
    p.exposure = a.exposure;
    p.quiet = a.quiet;
    p.plot = !a.no_plot;
    return p;
}

std::optional<Reference> load_given_reference(const ConvergePlan& plan) {
    if (plan.given_reference.empty()) return std::nullopt;
    return checked_reference(plan.given_reference, plan.width, plan.height);
}

void start_converge(const ConvergePlan& plan) {
    for (const auto& w : plan.base.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    install_stop_handlers();  // a signal stops the runs; the files written so far stay whole
    fs::create_directories(fs::path(plan.dir) / "images");
    if (!plan.quiet)
        std::fprintf(stderr, "edubpt converge: %s at %dx%d, %zu runs of %s, %d threads -> %s\n",
                     plan.scene_path.c_str(), plan.width, plan.height, plan.runs.size(),
                     budget_text(plan.run_options).c_str(), plan.run_options.threads, plan.dir.c_str());
}

ReferenceSet make_references(const ConvergePlan& plan, const std::optional<Reference>& given) {
    ReferenceSet references;
    for (const auto& run : plan.runs) {
        const std::string key = reference_key(plan.base, run);
        if (references.count(key)) continue;
        references[key] = key.empty() && given ? *given : render_reference(plan, key, run.lens_radius);
        write_or_note(plan, [&] {
            write_image((fs::path(plan.dir) / reference_png(key)).string(), references[key].mean, plan.exposure);
        });
    }
    return references;
}

RunResults render_runs(const ConvergePlan& plan, const ReferenceSet& references) {
    RunResults results;
    for (const auto& run : plan.runs) {
        const Reference& reference = references.at(reference_key(plan.base, run));
        ConvergenceResult r = render_run(plan, run, reference);
        write_run_images(plan, run.label, r.film.mean());
        print_run_end(plan, run, r, judge_run(r.checkpoints, reference.variance.width > 0));
        results.emplace(run.label, std::move(r));
    }
    return results;
}

std::vector<ConvergeReport::Run> measure_runs(const ConvergePlan& plan, const ReferenceSet& references,
                                              const RunResults& results) {
    std::vector<ConvergeReport::Run> runs;
    for (const auto& study : plan.studies)
        for (const auto& spec : study.runs) {
            ConvergeReport::Run run;
            run.study = study.name;
            run.label = spec.label;
            run.algorithm = spec.algorithm;
            run.reference = reference_file_name(reference_key(plan.base, spec));  // its PNG is beside it
            run.image = run_image_path(spec.label);
            run.biased_by_settings = biased_by_construction(plan.base, spec);
            run.result = results.at(spec.label);
            run.verdict = judge_run(run.result.checkpoints, references.at(reference_key(plan.base, spec)).variance.width > 0);
            runs.push_back(std::move(run));
        }
    return runs;
}

ConvergeReport write_report_files(const ConvergePlan& plan, const ReferenceSet& references,
                                  std::vector<ConvergeReport::Run> runs) {
    const fs::path dir(plan.dir);
    ConvergeReport report;
    report.dir = plan.dir;
    report.csv = (dir / "convergence.csv").string();
    report.summary_csv = (dir / "summary.csv").string();
    report.runs = std::move(runs);
    write_or_note(plan, [&] { write_text_file(report.csv, convergence_csv(report.runs)); });
    write_or_note(plan, [&] { write_text_file(report.summary_csv, summary_csv(report.runs)); });
    write_or_note(plan, [&] { write_json_file((dir / "crops.json").string(), crops_json(crop_regions(plan.base))); });
    write_or_note(plan, [&] { write_json_file((dir / "meta.json").string(), meta_json(plan, references)); });
    return report;
}

std::string plot_report(const ConvergePlan& plan) {
    if (!plan.plot) return "";
    const fs::path source(EDUBPT_SOURCE_DIR);
    const fs::path python = source / ".venv" / "bin" / "python", script = source / "tools" / "plot_convergence.py";
    if (!fs::exists(python) || !fs::exists(script)) {
        std::fprintf(stderr, "edubpt converge: no plots: %s not found (run tools/setup); then: %s %s %s\n",
                     python.string().c_str(), python.string().c_str(), script.string().c_str(), plan.dir.c_str());
        return "";
    }
    const std::string cmd = "'" + python.string() + "' '" + script.string() + "' '" + plan.dir + "'" +
                            (plan.quiet ? " >/dev/null" : "");
    if (std::system(cmd.c_str()) == 0) return (fs::path(plan.dir) / "report.md").string();
    std::fprintf(stderr, "edubpt converge: %s failed; the CSV and images are in %s\n", script.string().c_str(),
                 plan.dir.c_str());
    return "";
}

}  // namespace edubpt
