// A fuzz test of `edubpt render` as a whole: scenes/cornell.toml at a few pixels,
// its values swapped for extreme ones, and random flags. Whatever comes in, the
// program must end by itself (no signal, no hang) with exit 0 or 2; on 2 it wrote
// nothing, on 0 its image exists and every pixel is finite. A few hundred cases
// run quickly; the slow suite runs more, the lesson's code among them.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/image.h"
#include "core/rng.h"
#include "support/process.h"
#include "support/test_scenes.h"

namespace fs = std::filesystem;
using edubpt::testing::ProcessResult;
using edubpt::testing::SceneText;

namespace {

// Values a line "key = value" of the scene may get instead of its own.
const std::vector<std::string> kValues = {
    "0", "-1", "1", "0.5", "1e-300", "5e-324", "1e300", "1e40", "-1e40", "1e12", "1e-12", "nan", "inf", "20000",
    "100000", "2147483648", "9223372036854775807", "[0, 0, 0]", "[1, 1, 1]", "[1e300, 0, 0]", "[5e-324, 1, 1]",
    "[1e12, 1e12, 1e12]", "[nan, 1, 1]", "[1, 1]", "[16384, 16384]", "[1, 1, 1, 1]", "true", "\"glass\"",
    "\"mirror\"", "\"diffuse\"", "\"x\""};

// Flags and the values each may get.
struct Flag {
    std::string name;
    std::vector<std::string> values;  // empty: a flag without a value
};
std::vector<Flag> flags(bool slow) {
    std::vector<Flag> f = {
        {"--algo", {"pt", "lt", "lt-connect", "bdpt", "x"}},
        {"--spp", {"0", "1", "2", "-1", "1000000001", "x"}},
        {"--time", {"0", "-1", "nan", "inf", "1e7", "0.01"}},
        {"--threads", {"0", "1", "2", "-1", "1025"}},
        {"--seed", {"0", "7", "-1", "18446744073709551615", "18446744073709551616", "x"}},
        {"--max-path-length", {"0", "1", "2", "5", "-1", "20001", "100000"}},
        {"--no-russian-roulette", {}},
        {"--exposure", {"nan", "inf", "100", "-3"}},
        {"--heuristic", {"power", "balance", "uniform", "maximum", "x"}},
        {"--engine", {"fast", "x"}},
        {"--strategy-max-length", {"0", "1", "3", "11"}},
        {"--strategies", {"STRATEGIES"}},
        {"--memory-limit", {"0", "-1", "nan", "1e-9", "2000"}},
    };
    if (slow) {
        f[9].values.push_back("lesson");
        f[5].values.push_back("20000");
    }
    return f;
}

// The scene with 1 to 3 of its values replaced.
std::string mutate_scene(const std::string& text, edubpt::Rng& rng) {
    std::vector<std::string> lines;
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::vector<std::size_t> values;
    for (std::size_t i = 0; i < lines.size(); ++i)
        if (lines[i].find(" = ") != std::string::npos && lines[i][0] != '#') values.push_back(i);
    const int n = 1 + int(rng.uniform() * 3);
    for (int k = 0; k < n; ++k) {
        std::string& l = lines[values[std::size_t(rng.uniform() * values.size())]];
        l = l.substr(0, l.find(" = ")) + " = " + kValues[std::size_t(rng.uniform() * kValues.size())];
    }
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

// One case: a scene (mutated or not) and flags (random or not), run and checked in
// `dir` (empty). Returns the exit status.
int fuzz_case(const std::string& base_scene, edubpt::Rng& rng, const fs::path& dir, bool slow, int index) {
    const std::string scene = rng.uniform() < 0.7 ? mutate_scene(base_scene, rng) : base_scene;
    SceneText(scene).write(dir / "scene.toml");
    const fs::path out = dir / "out.pfm";
    std::vector<std::string> args = {"render", (dir / "scene.toml").string(), "-q", "-o", out.string()};
    const auto pool = flags(slow);
    const int n = int(rng.uniform() * 4);
    bool spp_or_time = false;
    for (int k = 0; k < n; ++k) {
        const Flag& f = pool[std::size_t(rng.uniform() * pool.size())];
        args.push_back(f.name);
        spp_or_time = spp_or_time || f.name == "--spp" || f.name == "--time";
        if (!f.values.empty()) {
            std::string v = f.values[std::size_t(rng.uniform() * f.values.size())];
            if (v == "STRATEGIES") v = (dir / "strategies").string();
            args.push_back(v);
        }
    }
    if (!spp_or_time) args.insert(args.end(), {"--spp", "1"});
    std::string command;
    for (const auto& a : args) command += a + " ";
    CAPTURE(index);
    CAPTURE(command);
    CAPTURE(scene);
    edubpt::testing::ProcessOptions deadline;
    deadline.timeout_seconds = slow ? 120 : 20;
    const ProcessResult r = edubpt::testing::run_edubpt(args, deadline);
    CAPTURE(r.err);
    REQUIRE(r.started);
    CHECK_FALSE(r.timed_out);
    const int status = r.status;
    CHECK(r.signal == 0);
    CHECK((r.status == 0 || r.status == 2));
    if (r.status == 2) {
        CHECK(r.err_lines() == 1);
        std::vector<std::string> written;
        for (const auto& e : fs::recursive_directory_iterator(dir))
            if (e.path().filename() != "scene.toml") written.push_back(e.path().string());
        CHECK_MESSAGE(written.empty(), (written.empty() ? "" : written.front()));
    } else if (r.status == 0) {
        REQUIRE(fs::exists(out));
        const edubpt::Image im = edubpt::read_image(out.string());
        std::size_t bad = 0;
        for (const auto& v : im.pixels) bad += !(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
        CHECK(bad == 0);
    }
    return status;
}

void fuzz(int cases, bool slow, std::uint64_t seed) {
    const std::string base = SceneText::file("scenes/cornell.toml").resolution(4, 3).text();
    edubpt::Rng rng(seed);
    fs::path dir;
    int rendered = 0, refused = 0;
    for (int i = 0; i < cases; ++i) {
        dir = edubpt::testing::scratch_dir("fuzz", "render");  // fresh for each case
        const int status = fuzz_case(base, rng, dir, slow, i);
        rendered += status == 0;
        refused += status == 2;
    }
    MESSAGE(cases << " cases: " << rendered << " rendered, " << refused << " refused with exit 2");
    fs::remove_all(dir);
}

}  // namespace

TEST_CASE("fuzz: mutated scenes and flags end with exit 0 (finite pixels) or 2 (nothing written)") {
    fuzz(200, false, 20261217);
}

TEST_CASE("fuzz, more cases and the lesson's code" * doctest::test_suite("slow")) {
    fuzz(2000, true, 4242);
}
