// `edubpt inspect`: one BDPT sample taken apart (src/bdpt/inspect.h), for
// scripts and slides: its vertices and connections as a table or JSON (schema:
// src/bdpt/inspect.md), and the two drawings as PNG.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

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
};

// Adds the subcommand; `args` must outlive the parse. CLI11 checks each flag alone
// (app/flag_rules.h).
CLI::App* add_inspect_command(CLI::App& app, InspectArgs& args);
// Runs it. Bad input the flags alone cannot show (a pixel outside the image, a
// background of the wrong size) throws InputError before anything is traced or
// written.
int run_inspect_command(const InspectArgs& args);

}  // namespace edubpt
