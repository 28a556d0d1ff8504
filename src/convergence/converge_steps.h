// The steps of `edubpt converge`, in the order run_converge takes them:
//   plan       the studies, the runs and their budgets, from the flags and the scene;
//              every check that needs no image, before any work
//   references a given reference read and checked, or one made per camera
//   runs       each run rendered with its checkpoints, its image written
//   measures   each run of each study with its verdict
//   files      convergence.csv, summary.csv, crops.json, meta.json
//   plots      tools/plot_convergence.py: the plots and report.md
// Each step takes what the ones before it made, so that each can be tested alone.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "convergence/converge_command.h"
#include "convergence/convergence.h"
#include "core/scene.h"

namespace edubpt {

struct ConvergePlan {
    std::string scene_path;        // as given
    Scene base;                    // at the report's resolution and seed, prepared
    int width = 0, height = 0;
    std::vector<Study> studies;
    std::vector<RunSpec> runs;     // every run once, in the order the studies name them
    std::string dir;               // the output directory
    std::string given_reference;   // --reference, "" when the command makes the references
    std::string reference_algorithm;
    ConvergenceOptions run_options, reference_options;  // budgets, seeds, threads, clock
    double exposure = 0;           // PNGs only
    bool quiet = false, plot = true;
    // The files that could not be written (a full disk), each said when it failed;
    // the work and the other files go on, and the command exits with status 1.
    mutable std::vector<std::string> failed_writes;
};

// The references of the runs, by reference_key ("" for the scene's own camera).
using ReferenceSet = std::map<std::string, Reference>;
// Each distinct run's render, by label.
using RunResults = std::map<std::string, ConvergenceResult>;

// Reads the scene and checks every flag and run against it; writes nothing.
// Throws InputError (flags), SceneError (the scene) or std::invalid_argument (a run).
ConvergePlan plan_converge(const ConvergeArgs& args);
// --reference, read and checked against the plan (size, pixels, side files); none without it.
std::optional<Reference> load_given_reference(const ConvergePlan& plan);
// Makes the output directory, installs the stop handlers and says what will be done.
void start_converge(const ConvergePlan& plan);
// One reference per camera the runs use: the given one for the scene's camera, else
// rendered and written (reference*.exr, its variance, its side-car and a PNG).
ReferenceSet make_references(const ConvergePlan& plan, const std::optional<Reference>& given);
// Renders each run against its reference and writes its images (images/RUN.exr, .png).
RunResults render_runs(const ConvergePlan& plan, const ReferenceSet& references);
// Each run of each study, in the studies' order, with its verdict.
// A reference without its variance image (given so) leaves a bias undecided.
std::vector<ConvergeReport::Run> measure_runs(const ConvergePlan& plan, const ReferenceSet& references,
                                              const RunResults& results);
// Writes the CSV and JSON files; returns the report with its paths and runs.
ConvergeReport write_report_files(const ConvergePlan& plan, const ReferenceSet& references,
                                  std::vector<ConvergeReport::Run> runs);
// Runs tools/plot_convergence.py on the plan's directory; returns report.md's path, or
// "" when there is no plot (--no-plot, no .venv, or the script failed: said on stderr).
std::string plot_report(const ConvergePlan& plan);

// --resolution WIDTHxHEIGHT: digits, x, digits, each side 2..kMaxImageSide.
// Throws InputError("--resolution", ...).
std::pair<int, int> parse_resolution(const std::string& text);

// What the files name: the reference of a key ("reference.exr", "reference-pinhole.exr")
// and a run's image in the directory ("images/bdpt_heuristic-balance.exr").
std::string reference_file_name(const std::string& key);
std::string run_image_path(const std::string& label);

}  // namespace edubpt
