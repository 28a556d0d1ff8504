// `edubpt render`: a scene to images (-o), and the BDPT's per-strategy images.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "core/memory_budget.h"

namespace edubpt {

struct RenderArgs {
    std::string scene;
    std::string algo = "pt";
    std::int64_t spp = 0;       // 0: not given (16, unless --time)
    double seconds = 0;         // 0: not given
    int threads = 0;
    std::string seed;           // "": the scene's; text: all of the unsigned 64-bit range
    std::string sampler;        // "": the scene's
    int max_path_length = -1;   // -1: the scene's
    bool no_russian_roulette = false;
    std::vector<std::string> outputs;
    double exposure = 0;
    bool exposure_given = false;
    bool quiet = false;
    std::string heuristic = "power";
    bool heuristic_given = false;
    std::string engine = "fast";
    std::string strategies_dir;
    int strategy_max_length = 5;
    bool strategy_max_length_given = false;
    double memory_limit_gib = kDefaultMemoryLimitGiB;
};

// Adds the subcommand; `args` must outlive the parse. CLI11 checks each flag alone
// (app/flag_rules.h).
CLI::App* add_render_command(CLI::App& app, RenderArgs& args);
// Runs it. Bad input (a rule between flags, an output, the scene, the memory it
// needs) throws InputError or SceneError before any work; the exit status is 0, or
// 128 + the signal that stopped it.
int run_render_command(const RenderArgs& args);

}  // namespace edubpt
