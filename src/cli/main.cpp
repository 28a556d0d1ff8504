// edubpt: the command line. `edubpt --help` lists the commands.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "cli/bench.h"
#include "app/cli_errors.h"
#include "app/flag_rules.h"
#include "cli/inspect_command.h"
#include "cli/render_command.h"
#include "convergence/converge_command.h"
#include "core/input_error.h"
#include "core/scene_file.h"

using namespace edubpt;

namespace {

// --help: flag, type and range in this many columns, most flags' help on the same line.
constexpr std::size_t kHelpColumn = 36;

// Runs the command given. Bad input, found before any work, is one line and exit
// status 2: a scene file's "file:line: field: message", a flag's "edubpt: --flag: message".
template <typename Run>
int run_reporting_errors(Run run) {
    try {
        return run();
    } catch (const SceneError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return kExitBadInput;
    } catch (const std::invalid_argument& e) {  // InputError: "--flag: message"
        std::fprintf(stderr, "edubpt: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "edubpt: error: %s\n", e.what());
        return 1;
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"edubpt: a small bidirectional path tracer that follows a lecture, chapter by chapter.\n"
                 "Scenes are TOML files (see scenes/cornell.toml)."};
    app.require_subcommand(1);
    app.footer("Run `edubpt COMMAND --help` for a command's options.");
    app.get_formatter()->column_width(kHelpColumn);  // the commands' formatter too: before they are added

    RenderArgs ra;
    CLI::App* render = add_render_command(app, ra);
    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "measure the speed of every algorithm and of bare ray casting");
    add_bench_options(*bench, ba);
    ConvergeArgs ca;
    CLI::App* converge = add_converge_command(app, ca);
    InspectArgs ia;
    CLI::App* inspect = add_inspect_command(app, ia);

    // The first word names the command: one that is none is said so, not "a subcommand is required".
    const auto commands = app.get_subcommands({});
    if (argc > 1 && argv[1][0] != '-' && std::none_of(commands.begin(), commands.end(), [&](const CLI::App* c) {
            return c->get_name() == argv[1];
        })) {
        std::vector<std::string> names;
        for (const CLI::App* c : commands) names.push_back(c->get_name());
        std::fprintf(stderr, "edubpt: unknown command \"%s\": expected %s (see edubpt --help)\n", argv[1],
                     flag_rules::listed(names).c_str());
        return kExitBadInput;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return report_parse_error(app, e, "edubpt");
    }
    return run_reporting_errors([&] {
        if (*render) return run_render_command(ra);
        if (*bench) return run_bench(ba);
        if (*converge) return run_converge_command(ca);
        if (*inspect) return run_inspect_command(ia);
        return 0;
    });
}
