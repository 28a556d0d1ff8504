// `edubpt bench`: speed of each algorithm on a scene, and of bare ray casting.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "core/memory_budget.h"

namespace edubpt {

struct BenchArgs {
    std::string scene = "scenes/cornell.toml";
    double seconds = 3;
    int threads = 0;
    std::string algos = "pt,lt,lt-connect,bdpt";
    std::string engines = "fast,lesson";  // each algorithm's engine and the lesson's code
    int strategy_max_length = 5;  // for the bdpt run with per-strategy buffers
    std::string sampler;          // empty: the scene's render.sampler
    double memory_limit_gib = kDefaultMemoryLimitGiB;
};

void add_bench_options(CLI::App& app, BenchArgs& args);
// Bad input (the scene, the memory its images need) throws before any measurement.
int run_bench(const BenchArgs& args);

}  // namespace edubpt
