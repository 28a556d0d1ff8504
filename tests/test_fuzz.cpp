// A fuzz test of `edubpt render` as a whole (and of converge, inspect, bench and
// the viewer, below, under the same contract): scenes/cornell.toml at a few pixels,
// its values swapped for extreme ones, and random flags. Whatever comes in, the
// program must end by itself (no signal, no hang) with exit 0 or 2; on 2 it wrote
// nothing, on 0 its image exists and every pixel is finite. A few hundred cases
// run quickly; the slow suite runs more, the lesson's code among them.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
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

// Returns how many cases rendered (exit 0) and how many were refused (exit 2).
std::pair<int, int> fuzz(int cases, bool slow, std::uint64_t seed) {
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
    return {rendered, refused};
}

// ---- The other commands and the viewer, under the same contract

// Whether every pixel of the image at `path` is finite (a PFM or EXR).
bool finite_image(const fs::path& path) {
    const edubpt::Image im = edubpt::read_image(path.string());
    return std::all_of(im.pixels.begin(), im.pixels.end(), [](const edubpt::Vec3& v) { return edubpt::is_finite(v); });
}

// A whole PNG: it ends with the IEND chunk.
bool png_complete(const fs::path& p) {
    const std::string t = edubpt::testing::read_text(p);
    return t.size() > 8 && t.compare(t.size() - 8, 8, std::string("IEND\xae\x42\x60\x82", 8)) == 0;
}

// A command to fuzz: its program, the arguments every case starts with, the flags
// drawn at random ("{dir}" is the case's directory, which holds scene.toml, a good
// 4x3 reference ref.pfm and a FIFO fifo.pfm), and what exit 0 must have made.
struct Command {
    std::string name, program;
    std::vector<std::string> base;
    std::vector<Flag> flags;
    std::function<void(const fs::path& dir, const ProcessResult& r)> check_made;
};

std::vector<Command> commands() {
    using edubpt::testing::kEdubpt;
    return {
        {"converge", kEdubpt,
         {"converge", "{dir}/scene.toml", "-q", "--no-plot", "-o", "{dir}/report", "--spp", "1", "--reference-spp", "2"},
         {{"--algos", {"pt", "bdpt:heuristic=maximum", "pt:lens=inf", "pt:lens=0.5", "lt:heuristic=balance",
                       "pt:max_path_length=3", "pt:rr=off", "pt:rr=off:max_path_length=4", "bdpt:heuristic=balance",
                       "pt:lens=0:lens=1", "pt:max_path_length=abc", "x"}},
          {"--resolution", {"4x3", "2x2", "16385x2", "8x6x"}},
          {"--reference", {"{dir}/ref.pfm", "{dir}/none.exr", "/dev/zero", "{dir}/fifo.pfm", "{dir}"}},
          {"--seed", {"0", "-1", "18446744073709551616"}},
          {"--exposure", {"2", "nan"}},
          {"--threads", {"1", "1025"}},
          {"--memory-limit", {"1e-9", "4"}},
          {"--study", {"lens", "x"}},
          {"--clock", {"cpu", "x"}},
          {"-o", {"{dir}/other"}}},
         [](const fs::path& dir, const ProcessResult&) {
             REQUIRE(fs::exists(dir / "report" / "summary.csv"));
             for (const auto& e : fs::directory_iterator(dir / "report" / "images"))
                 if (e.path().extension() == ".exr") CHECK_MESSAGE(finite_image(e.path()), e.path().string());
         }},
        {"inspect", kEdubpt,
         {"inspect", "{dir}/scene.toml", "--pixel", "1", "1"},
         {{"--png-image", {"{dir}/a.png"}},
          {"--png-side", {"{dir}/b.png", "{dir}/a.png"}},
          {"--view", {"side", "top", "front"}},
          {"--side-size", {"64x64", "20x20"}},
          {"--background", {"{dir}/ref.pfm", "{dir}/fifo.pfm", "{dir}", "/dev/zero"}},
          {"--background-spp", {"0", "1", "100001"}},
          {"--exposure", {"1", "nan"}},
          {"--select", {"1,2", "a,b"}},
          {"--sample", {"0", "3", "99999999999999999999", "-1"}},
          {"--heuristic", {"balance", "maximum"}},
          {"--json", {}},
          {"--memory-limit", {"1e-9"}}},
         [](const fs::path& dir, const ProcessResult& r) {
             CHECK_FALSE(r.out.empty());
             for (const char* name : {"a.png", "b.png"})
                 if (fs::exists(dir / name)) CHECK_MESSAGE(png_complete(dir / name), name);
         }},
        {"bench", kEdubpt,
         {"bench", "{dir}/scene.toml", "--seconds", "0.001", "--engines", "fast"},
         {{"--algos", {"pt", "bdpt", "x", "pt,lt"}},
          {"--threads", {"1", "1025"}},
          {"--strategy-max-length", {"1", "11"}},
          {"--engines", {"lesson", "x"}},
          {"--memory-limit", {"1e-9", "4"}},
          {"--seconds", {"1e-300", "0", "3601"}}},
         [](const fs::path&, const ProcessResult& r) {
             CHECK(r.out.find("scene:") != std::string::npos);
             for (const char* word : {"inf", "nan"}) CHECK_MESSAGE(r.out.find(word) == std::string::npos, word);
         }},
        {"viewer", edubpt::testing::kViewerHeadless,
         {"{dir}/scene.toml", "-q", "--spp", "1", "--timeout", "30", "--save-image", "{dir}/image.pfm"},
         {{"--algo", {"pt", "lt", "x"}},
          {"--save-strategies", {"{dir}/strategies"}},
          {"--click-pixel", {"1,1", "100000,100000"}},
          {"--select-tile", {"1,1", "99,99"}},
          {"--click", {"10,10", "nan,nan"}},
          {"--dump-inspection", {"{dir}/inspection.json"}},
          {"--inspect", {}},
          {"--reference", {"{dir}/ref.pfm", "{dir}/fifo.pfm"}},
          {"--lens-radius", {"0", "1e-300", "0.5"}},
          {"--memory-limit", {"1e-9"}},
          {"--grid-length", {"1", "9"}},
          {"--inspect-sample", {"1", "9223372036854775808"}}},
         [](const fs::path& dir, const ProcessResult&) {
             REQUIRE(fs::exists(dir / "image.pfm"));
             CHECK(finite_image(dir / "image.pfm"));
         }},
    };
}

// One case of `c`: the scene (mutated in a third of the cases) and 0 to 3 random flags. Exit 0 made
// what it must; exit 2 is one line and nothing written; nothing else (a signal, a
// hang, exit 1) may happen. Returns the exit status.
int command_case(const Command& c, const std::string& base_scene, edubpt::Rng& rng, const fs::path& dir, int index) {
    const std::string scene = rng.uniform() < 0.3 ? mutate_scene(base_scene, rng) : base_scene;
    SceneText(scene).write(dir / "scene.toml");
    {
        std::ofstream ref(dir / "ref.pfm", std::ios::binary);
        ref << "PF\n4 3\n-1.0\n";
        const std::vector<float> px(3 * 4 * 3, 0.5f);
        ref.write(reinterpret_cast<const char*>(px.data()), std::streamsize(px.size() * sizeof(float)));
    }
    REQUIRE(::mkfifo((dir / "fifo.pfm").c_str(), 0644) == 0);
    auto in_dir = [&](std::string a) {
        for (auto at = a.find("{dir}"); at != std::string::npos; at = a.find("{dir}")) a.replace(at, 5, dir.string());
        return a;
    };
    std::vector<std::string> args;
    for (const auto& a : c.base) args.push_back(in_dir(a));
    const int n = int(rng.uniform() * 4);
    for (int k = 0; k < n; ++k) {
        const Flag& f = c.flags[std::size_t(rng.uniform() * c.flags.size())];
        args.push_back(f.name);
        if (!f.values.empty()) args.push_back(in_dir(f.values[std::size_t(rng.uniform() * f.values.size())]));
    }
    std::string command = c.name;
    for (const auto& a : args) command += " " + a;
    CAPTURE(index);
    CAPTURE(command);
    CAPTURE(scene);
    const ProcessResult r = edubpt::testing::run_with_deadline(c.program, args, 60);
    CAPTURE(r.err);
    REQUIRE(r.started);
    CHECK_FALSE(r.timed_out);
    CHECK(r.signal == 0);
    CHECK((r.status == 0 || r.status == 2));
    if (r.status == 2) {
        CHECK(r.err_lines() == 1);
        std::vector<std::string> written;
        for (const auto& e : fs::recursive_directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            if (name != "scene.toml" && name != "ref.pfm" && name != "fifo.pfm") written.push_back(e.path().string());
        }
        CHECK_MESSAGE(written.empty(), (written.empty() ? "" : written.front()));
    } else if (r.status == 0) {
        c.check_made(dir, r);
    }
    return r.status;
}

// `cases` cases of each command; each must reach both ends: at least `floor` cases
// run to exit 0 and `floor` refused with exit 2.
void fuzz_commands(int cases, int floor, std::uint64_t seed) {
    const std::string base = SceneText::file("scenes/cornell.toml").resolution(4, 3).text();
    edubpt::Rng rng(seed);
    for (const Command& c : commands()) {
        if (!fs::exists(c.program)) {
            MESSAGE("skipped: " << c.program << " was not built");
            continue;
        }
        int made = 0, refused = 0;
        fs::path dir;
        for (int i = 0; i < cases; ++i) {
            dir = edubpt::testing::scratch_dir("fuzz", c.name);  // fresh for each case
            const int status = command_case(c, base, rng, dir, i);
            made += status == 0;
            refused += status == 2;
        }
        fs::remove_all(dir);
        MESSAGE(c.name << ": " << cases << " cases: " << made << " ran, " << refused << " refused with exit 2");
        CHECK(made >= floor);
        CHECK(refused >= floor);
    }
}

}  // namespace

TEST_CASE("fuzz: mutated scenes and flags end with exit 0 (finite pixels) or 2 (nothing written)") {
    const auto [rendered, refused] = fuzz(200, false, 20261217);
    // Its reach (17 rendered and 183 refused when this was written): both ends exercised.
    CHECK(rendered >= 8);
    CHECK(refused >= 100);
}

TEST_CASE("fuzz, more cases and the lesson's code" * doctest::test_suite("slow")) {
    const auto [rendered, refused] = fuzz(2000, true, 4242);
    CHECK(rendered >= 80);
    CHECK(refused >= 1000);
}

TEST_CASE("fuzz: converge, inspect, bench and the viewer under the same contract") {
    fuzz_commands(12, 2, 20261223);
}

TEST_CASE("fuzz: converge, inspect, bench and the viewer, more cases" * doctest::test_suite("slow")) {
    fuzz_commands(60, 10, 77);
}
