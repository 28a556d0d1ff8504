// The program behind chapter 11's figures (build/chapters/engine, src/engine/demo.cpp):
// every line it prints is one tools/excerpts.py can read, every time and ratio is
// positive, its facts say that both forms of each technique give the same numbers,
// and bad flags get one line and exit status 2.
#include <doctest/doctest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "support/process.h"

namespace fs = std::filesystem;

namespace {

const fs::path kEngine = fs::path(EDUBPT_BINARY_DIR) / "chapters" / "engine";

struct Run {
    int status;
    std::vector<std::string> out, err;
};

// build/chapters/engine with `args` (words separated by spaces), run from the top of
// the repository (its default scene is scenes/cornell.toml).
Run run_engine(const std::string& args) {
    edubpt::testing::ProcessOptions from_top;
    from_top.cwd = EDUBPT_SOURCE_DIR;
    const auto r = edubpt::testing::run_process(kEngine.string(), edubpt::testing::words(args), from_top);
    return {r.status, edubpt::testing::lines_of(r.out), edubpt::testing::lines_of(r.err)};
}

double number(const std::string& text) {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    REQUIRE(used == text.size());
    return v;
}

}  // namespace

TEST_CASE("build/chapters/engine prints kernels, ratios and facts that parse" * doctest::test_suite("slow")) {
    REQUIRE_MESSAGE(fs::exists(kEngine), kEngine.string() << " is not built: cmake --build build --target chapter_engine");
    const Run r = run_engine("--seconds 0.001 --rounds 1");
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    const std::regex machine(R"(^machine: .+, one thread$)");
    const std::regex settings(R"(^settings: 1 round, 0\.001 s per form and round, scene \S+ at \d+x\d+$)");
    // The format tools/excerpts.py (kernel_table, kernel_sentence, engine_text) reads.
    const std::regex kernel(R"(^kernel: (\w+) \| ([^|]+) \| ([^|]+) \| ns per ([^|]+) \| before (\S+) \| )"
                            R"(after (\S+) \| speedup (\S+) \((\S+)-(\S+)\)$)");
    const std::regex fact(R"(^fact: (\w+) = (\S+) \| .+$)");
    int machines = 0, settings_lines = 0;
    std::set<std::string> kernels, facts;
    for (const std::string& line : r.out) {
        CAPTURE(line);
        std::smatch m;
        if (std::regex_match(line, machine)) {
            ++machines;
        } else if (std::regex_match(line, settings)) {
            ++settings_lines;
        } else if (std::regex_match(line, m, kernel)) {
            CHECK(kernels.insert(m[1]).second);
            const double before = number(m[5]), after = number(m[6]);
            const double speedup = number(m[7]), low = number(m[8]), high = number(m[9]);
            CHECK(before > 0);
            CHECK(after > 0);
            CHECK(speedup > 0);
            CHECK(low > 0);
            CHECK(low <= speedup);
            CHECK(speedup <= high);
            // One round: the median ratio is that round's before / after (printed to 4 digits).
            CHECK(speedup == doctest::Approx(before / after).epsilon(2e-3));
        } else if (std::regex_match(line, m, fact)) {
            CHECK(facts.insert(m[1]).second);
            const double value = number(m[2]);
            CHECK(value >= 0);
            // Both forms of each technique give the same numbers.
            if (std::string(m[1]).ends_with("_differ")) CHECK(value == 0);
        } else {
            FAIL_CHECK("a line that is neither machine, settings, kernel nor fact");
        }
    }
    CHECK(machines == 1);
    CHECK(settings_lines == 1);
    // Every kernel the chapter quotes.
    for (const char* name : {"pt_four_paths", "bdpt_engine_sample", "bdpt_four_samples", "mis_pdfs_cached",
                             "mis_recurrence", "shadow_rays", "rays_four", "nearest_hits", "cos_sin", "cos_sin_lanes",
                             "splats_banded", "fp_contract"}) {
        CAPTURE(name);
        CHECK(kernels.count(name) == 1);
    }
    for (const char* name : {"pt_row_pixels_differ", "bdpt_row_values_differ", "shadow_rays_differ", "rays_differ",
                             "cos_sin_lanes_differ", "splats_pixels_differ", "cos_sin_largest_error",
                             "fp_contract_changes", "fp_contract_fusings_disagree"}) {
        CAPTURE(name);
        CHECK(facts.count(name) == 1);
    }
}

TEST_CASE("build/chapters/engine: bad flags get one line and exit status 2") {
    REQUIRE(fs::exists(kEngine));
    for (const char* args : {"--bogus", "--rounds", "--rounds 0", "--rounds x", "--seconds -1", "--seconds 1e9",
                             "--seconds abc", "--scene /nonexistent.toml"}) {
        CAPTURE(args);
        const Run r = run_engine(args);
        CHECK(r.status == 2);
        CHECK(r.out.empty());
        CHECK(r.err.size() == 1);
    }
    const Run help = run_engine("--help");
    CHECK(help.status == 0);
    CHECK(help.out.size() > 3);
}
