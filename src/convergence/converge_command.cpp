#include "convergence/converge_command.h"

#include <cstdio>
#include <stdexcept>

#include "app/algorithms.h"
#include "app/flag_rules.h"
#include "convergence/converge_steps.h"
#include "core/input_error.h"
#include "core/scene_file.h"
#include "core/stop_signals.h"

namespace edubpt {

namespace {

std::vector<std::string> study_choices() {
    std::vector<std::string> names = study_names();
    names.push_back("all");
    return names;
}

// "0.123 s", or "-" for a quality never reached.
std::string seconds_or_dash(const std::optional<double>& v) {
    if (!v) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g s", *v);
    return buf;
}

void print_report(const ConvergeReport& r) {
    std::printf("%-12s %-30s %8s %7s %11s %11s %10s %10s  %s\n", "study", "run", "seconds", "spp", "relMSE", "RMSE",
                "t(1e-2)", "t(1e-3)", "verdict");
    for (const auto& run : r.runs) {
        const auto& last = run.result.checkpoints.back();
        std::printf("%-12s %-30s %8.2f %7lld %11.3e %11.3e %10s %10s  %s\n", run.study.c_str(), run.label.c_str(),
                    last.seconds, static_cast<long long>(last.spp), last.error.rel_mse, last.error.rmse,
                    seconds_or_dash(run.verdict.seconds_to_1e2).c_str(),
                    seconds_or_dash(run.verdict.seconds_to_1e3).c_str(), run.verdict.text.c_str());
    }
    std::printf("CSV: %s\nsummary: %s\n", r.csv.c_str(), r.summary_csv.c_str());
    if (!r.report.empty()) std::printf("report: %s\n", r.report.c_str());
}

}  // namespace

CLI::App* add_converge_command(CLI::App& app, ConvergeArgs& a) {
    namespace rules = flag_rules;
    CLI::App* c = app.add_subcommand(
        "converge", "convergence report: error against a reference as time goes on, equal-time images");
    c->add_option("scene", a.scene, "scene file (TOML)")->required();
    c->add_option("--algos", a.algos,
                  "comma-separated runs: ALGO[:KEY=VALUE...], keys heuristic=power|balance|uniform (bdpt), "
                  "max_path_length=K, rr=on|off, lens=pinhole|RADIUS, sampler=independent|sobol [default pt,lt,bdpt]")
        // Each run parses: its keys, values and max_path_length's range. What depends on
        // the scene (rr=off without a maximum length) is the plan's to refuse.
        ->check(rules::rule_from("RUNS", parse_run_list));
    c->add_option("--study", a.studies, "preset runs: algorithms, heuristics, path-length, lens, sampler, or all; repeatable")
        ->delimiter(',')
        ->check(CLI::IsMember(study_choices()));
    c->add_option("--time", a.seconds, "render time per run, seconds")->check(rules::seconds())->capture_default_str();
    c->add_option("--spp", a.spp, "instead of --time: passes per run (checkpoints by passes, deterministic)")
        ->check(rules::samples_per_pixel_or_zero("use --time"));
    c->add_option("--reference", a.reference,
                  "reference image (.exr/.pfm; FILE-variance.exr beside it is its variance of the mean); "
                  "default: made by a long run, recorded in OUT/reference.json")
        ->check(rules::linear_image_input());
    c->add_option("--reference-algo", a.reference_algo, "algorithm of the reference run [default bdpt, else pt]")
        ->check(rules::algorithm());
    c->add_option("--reference-time", a.reference_seconds, "reference run time, seconds [default 8 x --time]")
        ->check(rules::seconds());
    c->add_option("--reference-spp", a.reference_spp, "reference passes instead of --reference-time")
        ->check(rules::samples_per_pixel_or_zero("use --reference-time"));
    c->add_option("--resolution", a.resolution, "WIDTHxHEIGHT instead of the scene's (same sensor, fewer pixels)")
        ->check(rules::image_size(2, kMaxImageSide, "320x240"));
    c->add_option("--threads", a.threads, "threads (0: all cores)")->check(rules::threads())->capture_default_str();
    c->add_option("--seed", a.seed, "random seed of the runs (default: the scene's); the reference uses another")
        ->check(rules::seed());
    c->add_option("-o,--out", a.out, "output directory [default out/converge/SCENE]");
    c->add_option("--clock", a.clock,
                  "how time is measured: wall, or cpu (the process's CPU time / threads: what the run "
                  "would take on cores of its own, for a shared machine)")
        ->check(CLI::IsMember({"wall", "cpu"}))
        ->capture_default_str();
    c->add_option("--exposure", a.exposure, "PNG images only: multiply by 2^EXPOSURE before sRGB")
        ->check(rules::exposure_stops())
        ->capture_default_str();
    c->add_option("--memory-limit", a.memory_limit_gib,
                  "refuse to start when the images would take more than this many GiB")
        ->check(rules::memory_limit())
        ->capture_default_str();
    c->add_flag("--no-plot", a.no_plot, "write the CSV and images only, do not run tools/plot_convergence.py");
    c->add_flag("-q,--quiet", a.quiet, "no progress lines");
    return c;
}

ConvergeReport run_converge(const ConvergeArgs& args) {
    const ConvergePlan plan = plan_converge(args);  // every check that needs no image; nothing written
    const std::optional<Reference> given = load_given_reference(plan);
    start_converge(plan);
    const ReferenceSet references = make_references(plan, given);
    const RunResults results = render_runs(plan, references);
    ConvergeReport report = write_report_files(plan, references, measure_runs(plan, references, results));
    report.report = plot_report(plan);
    report.failed_writes = plan.failed_writes;
    return report;
}

int run_converge_command(const ConvergeArgs& args) {
    try {
        const ConvergeReport report = run_converge(args);
        print_report(report);
        return report.failed_writes.empty() ? 0 : 1;
    } catch (const SceneError& e) {  // "file:line: field: message"
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
    } catch (const std::runtime_error& e) {
        if (stop_signal() == 0) throw;
        std::fprintf(stderr, "edubpt converge: %s; the files written before are complete\n", e.what());
        return exit_status_for(stop_signal());
    } catch (const std::invalid_argument& e) {  // InputError: "--flag: message", "file: field: message"
        std::fprintf(stderr, "edubpt: %s\n", e.what());
        return kExitBadInput;
    }
}

}  // namespace edubpt
