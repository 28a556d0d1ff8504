// CLI11's parse errors as one line in the project's format, exit status 2, for
// every command and program (edubpt, the viewers). --help is not an error.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "core/input_error.h"

namespace edubpt {

inline int report_parse_error(const CLI::App& app, const CLI::ParseError& e, const char* program) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::string what = e.what();
    for (char& c : what)
        if (c == '\n') c = ' ';
    // A flag given more often than it takes values: "--out: At Most 1 required but received 2".
    int most = 0, received = 0;
    if (const auto at = what.find(": At Most ");
        at != std::string::npos && std::sscanf(what.c_str() + at, ": At Most %d required but received %d", &most, &received) == 2)
        what = what.substr(0, at) + (most == 1 ? ": given more than once (it takes one value)"
                                               : ": takes " + std::to_string(most) + " values, given " +
                                                     std::to_string(received));
    // The help to see is the command's being parsed: "edubpt converge --help".
    std::string help = program;
    for (const CLI::App* command = &app; !command->get_subcommands().empty();) {
        command = command->get_subcommands().back();
        help += " " + command->get_name();
    }
    std::fprintf(stderr, "%s: %s (see %s --help)\n", program, what.c_str(), help.c_str());
    return kExitBadInput;
}

// "--seed 123": an unsigned 64-bit integer, all of it digits; throws InputError(flag, ...).
inline std::uint64_t parse_seed(const std::string& flag, const std::string& text) {
    std::size_t used = 0;
    unsigned long long v = 0;
    const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    try {
        if (digits) v = std::stoull(text, &used);
    } catch (const std::out_of_range&) {
        used = 0;
    }
    if (!digits || used != text.size())
        throw InputError(flag, "expected an integer in 0..18446744073709551615, found \"" + text + "\"");
    return v;
}

}  // namespace edubpt
