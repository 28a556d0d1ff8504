// What a test needs beyond the build: tests/support/needs.py checks each thing and,
// for what is missing, names the command that installs it; the test then fails
// with that line.
#pragma once
#include <doctest/doctest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "support/process.h"

namespace edubpt::testing {

// `things` as needs.py names them: "python3", "venv", "chromium", "module:cogapp", ...
inline void require_tools(const std::vector<std::string>& things) {
    std::vector<std::string> args = {std::string(EDUBPT_SOURCE_DIR) + "/tests/support/needs.py"};
    args.insert(args.end(), things.begin(), things.end());
    const ProcessResult r = run_process("python3", args);
    if (!r.started) FAIL("missing: python3; install it with: sudo apt-get install python3");
    if (r.status != 0) FAIL(r.err.substr(0, r.err.find_last_not_of('\n') + 1));
}

// For a test whose part is not built (the viewer, configured off): one line that
// tests/cmake/discover_tests.py tells CTest to report as skipped, not passed. The
// test returns after it.
inline void skip_test(const std::string& why) {
    std::printf("SKIPPED: %s\n", why.c_str());
    std::fflush(stdout);
}

}  // namespace edubpt::testing
