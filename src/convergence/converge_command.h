// `edubpt converge`: convergence and equal-time reports (chapter "results").
// Renders each run progressively, scores it against a reference at log-spaced
// moments, and writes a CSV, equal-time images, crop regions and (through
// tools/plot_convergence.py) the plots and a Markdown page.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "convergence/convergence.h"

namespace edubpt {

struct ConvergeArgs {
    std::string scene;
    std::string algos;                // runs, e.g. "pt,lt,bdpt,bdpt:heuristic=balance"
    std::vector<std::string> studies; // algorithms, heuristics, path-length, lens, all
    double seconds = 10;              // per run
    std::int64_t spp = 0;             // instead of --time: passes per run (checkpoints by passes)
    std::string reference;            // given reference (.exr/.pfm); otherwise made by the command
    std::string reference_algo;       // default: bdpt if registered, else pt
    double reference_seconds = 0;     // default: 8 x --time
    std::int64_t reference_spp = 0;
    std::string resolution;           // WxH, default: the scene's
    int threads = 0;
    std::string seed;                 // default: the scene's; digits, all of the unsigned 64-bit range
    std::string out;                  // default out/converge/SCENE
    std::string clock = "wall";       // wall, or cpu: CPU time / threads (fair on a shared machine)
    double exposure = 0;              // PNGs only: multiply by 2^EXPOSURE
    double memory_limit_gib = 4;      // refuse to start above this (core/memory_budget.h)
    bool no_plot = false;
    bool quiet = false;
};

// Everything the command wrote and measured, for the tests.
struct ConvergeReport {
    std::string dir, csv, summary_csv, report;  // report: the Markdown page ("" without the plot step)
    struct Run {
        std::string study, label, algorithm, reference, image;
        bool biased_by_settings = false;
        ConvergenceResult result;
        Verdict verdict;
    };
    std::vector<Run> runs;
    std::vector<std::string> failed_writes;  // each file that could not be written: its message
};

// Adds the subcommand; `args` must outlive the parse.
CLI::App* add_converge_command(CLI::App& app, ConvergeArgs& args);
// Runs it: the steps of converge_steps.h. Throws std::invalid_argument for bad input
// (InputError for a flag or a file's field; the caller prints it, exit 2).
ConvergeReport run_converge(const ConvergeArgs& args);
// For main.cpp: run_converge with the report on stdout; returns the exit status.
int run_converge_command(const ConvergeArgs& args);

}  // namespace edubpt
