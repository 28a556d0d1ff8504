// `edubpt inspect`: one BDPT sample taken apart (src/bdpt/inspect.h), for
// scripts and slides: its vertices and connections as a table or JSON (schema:
// src/bdpt/inspect.md), and the two drawings as PNG.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "core/memory_budget.h"

namespace edubpt {

struct InspectArgs {
    std::string scene;
    std::vector<int> pixel;   // X Y
    std::int64_t sample = 0;  // the pass
    std::string seed;         // "": the scene's
    std::string sampler;      // "": the scene's
    std::string heuristic = "power";
    bool json = false;
    std::string png_image, png_side;
    std::string view = "side";        // side or top
    std::string side_size = "800x600";
    std::string background;           // EXR or PFM under the image view
    std::int64_t background_spp = 4;  // else a render of this many passes (0: black)
    double exposure = 0;
    std::string select;               // "S,T": the connection drawn highlighted
    double memory_limit_gib = kDefaultMemoryLimitGiB;
    // Which of the drawings' flags were given: each needs the drawing it acts on.
    bool view_given = false, side_size_given = false, background_spp_given = false, exposure_given = false;
};

// Adds the subcommand; `args` must outlive the parse. CLI11 checks each flag alone
// (app/flag_rules.h).
CLI::App* add_inspect_command(CLI::App& app, InspectArgs& args);
// Runs it. Bad input the flags alone cannot show (a pixel outside the image, a
// background of the wrong size, a flag without the drawing it acts on, drawings
// above --memory-limit) throws InputError before anything is traced or written.
// The exit status is 0, 1 when a drawing could not be written, or 128 + the signal
// that stopped it.
int run_inspect_command(const InspectArgs& args);

}  // namespace edubpt
