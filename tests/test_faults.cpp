// Faults and bad input (issue "no crash, no lost image, no silent nonsense,
// bounded memory"): each case a hostile user found, run through the programs as a
// user runs them. Bad input must get one line ("file:line: field: message" or
// "--flag: message"), exit status 2, nothing written, before any work; signals at
// any moment must leave every output complete or absent and no temporary file;
// the BDPT's memory for one sample must stay linear in the path length.
#include <doctest/doctest.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sys/stat.h>

#include "core/image.h"
#include "core/scene_file.h"
#include "support/process.h"
#include "support/test_scenes.h"

namespace fs = std::filesystem;
using edubpt::testing::ProcessResult;
using edubpt::testing::SceneText;

namespace {

using edubpt::testing::kEdubpt;
const std::string& kViewer = edubpt::testing::kViewerHeadless;  // a short name for the cases' table
using edubpt::testing::read_text;
using edubpt::testing::run_with_deadline;

// scenes/cornell.toml at 8x6 pixels, with `from` replaced by `to` (once each).
SceneText small_cornell(const std::vector<std::pair<std::string, std::string>>& edits = {}) {
    SceneText scene = SceneText::file("scenes/cornell.toml").resolution(8, 6);
    for (const auto& [from, to] : edits) scene.replace(from, to);
    return scene;
}

// The files in `dir` other than `keep`, recursively.
std::vector<std::string> files_in(const fs::path& dir, const std::vector<std::string>& keep = {}) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (std::find(keep.begin(), keep.end(), name) == keep.end()) found.push_back(e.path().string());
    }
    return found;
}

// A PFM file of w x h pixels, all `value`.
void write_pfm(const fs::path& path, int w, int h, float value) {
    std::ofstream out(path, std::ios::binary);
    out << "PF\n" << w << " " << h << "\n-1.0\n";
    const std::vector<float> px(std::size_t(3) * w * h, value);
    out.write(reinterpret_cast<const char*>(px.data()), std::streamsize(px.size() * sizeof(float)));
}

// One case of bad input: its program, arguments ({dir} becomes the case's directory,
// which holds scene.toml and whatever `prepare` puts there), the words its one line
// must hold.
struct BadInput {
    std::string name;
    std::string program;
    std::vector<std::string> args;
    std::string words;
    std::vector<std::pair<std::string, std::string>> scene_edits = {};
    std::function<void(const fs::path&)> prepare = {};
};

// Returns whether the case was refused as it must be (the table's reach: every case).
bool check_bad_input(const BadInput& c) {
    CAPTURE(c.name);
    const fs::path dir = edubpt::testing::scratch_dir("faults", "bad-input");
    small_cornell(c.scene_edits).write(dir / "scene.toml");
    if (c.prepare) c.prepare(dir);
    std::vector<std::string> inputs;
    for (const auto& e : fs::directory_iterator(dir)) inputs.push_back(e.path().filename().string());
    auto in_dir = [&](std::string a) {
        for (auto at = a.find("{dir}"); at != std::string::npos; at = a.find("{dir}")) a.replace(at, 5, dir.string());
        return a;
    };
    std::vector<std::string> args;
    for (const std::string& a : c.args) args.push_back(in_dir(a));
    const std::string words = in_dir(c.words);
    const ProcessResult r = run_with_deadline(c.program, args, 20);
    CAPTURE(r.err);
    REQUIRE(r.started);
    CHECK_FALSE(r.timed_out);
    CHECK(r.signal == 0);
    CHECK(r.status == 2);
    CHECK(r.err_lines() == 1);
    CHECK(r.err.find(words) != std::string::npos);
    CHECK(r.err.size() < 1000);  // a line to read, not an echo of the input
    CHECK(r.seconds < 10);  // before any work (the viewer's timeout is 300 s)
    const auto written = files_in(dir, inputs);
    CHECK_MESSAGE(written.empty(), (written.empty() ? "" : written.front()));
    return r.status == 2 && r.err_lines() == 1 && r.err.find(words) != std::string::npos && written.empty();
}

// Every case of a table refused as it must be.
void check_bad_inputs(const std::vector<BadInput>& cases) {
    int refused = 0;
    for (const auto& c : cases) refused += check_bad_input(c);
    CHECK(refused == int(cases.size()));
}

}  // namespace

TEST_CASE("bad input to render: one line, exit 2, nothing written, before any work") {
    const std::string scene = "{dir}/scene.toml", out = "{dir}/out.pfm";
    auto render = [&](std::vector<std::string> more) {
        std::vector<std::string> a = {"render", scene, "-q"};
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const std::vector<BadInput> cases = {
        // 1. the BDPT's path length
        {"max path length above the limit", kEdubpt,
         render({"--algo", "bdpt", "--no-russian-roulette", "--max-path-length", "100000", "-o", out}),
         "--max-path-length: must be in 0.." + std::to_string(edubpt::kMaxPathLengthLimit)},
        {"scene path length above the limit", kEdubpt, render({"-o", out}), "render.max_path_length: must be in 0..",
         {{"russian_roulette = true", "max_path_length = 100000"}}},
        // 2. pixels above the float range
        {"sensitivity 1e40", kEdubpt, render({"-o", out}), "camera.sensitivity: must be in [1e-12, 1e+12]",
         {{"sensitivity = 28", "sensitivity = 1e40"}}},
        {"emission 1e40", kEdubpt, render({"-o", out}), "sphere[0].emission: components must be in [0, 1e+12]",
         {{"emission = [16, 16, 16]", "emission = [1e40, 1e40, 1e40]"}}},
        // 4. outputs that cannot be written, found before the render
        {"an output that is a directory", kEdubpt, render({"-o", "{dir}/out.pfm", "-o", "{dir}/sub.png"}),
         "-o: {dir}/sub.png is a directory", {}, [](const fs::path& d) { fs::create_directories(d / "sub.png"); }},
        {"an output in /proc", kEdubpt, render({"-o", out, "-o", "/proc/edubpt-out.png"}),
         "-o: /proc/edubpt-out.png: cannot write there"},
        {"--strategies is a file", kEdubpt, render({"--algo", "bdpt", "--strategies", "{dir}/strategies", "-o", out}),
         "--strategies: {dir}/strategies exists and is not a directory", {},
         [](const fs::path& d) { std::ofstream(d / "strategies") << "x"; }},
        // 5. sizes without bound
        {"--strategy-max-length 100", kEdubpt,
         render({"--algo", "bdpt", "--strategies", "{dir}/s", "--strategy-max-length", "100", "-o", out}),
         "--strategy-max-length: must be in 1..10"},
        {"resolution 16384 x 16384", kEdubpt, render({"-o", out}), "--memory-limit: rendering 16384x16384 needs about",
         {{"[8, 6]", "[16384, 16384]"}}},
        {"/dev/zero as the scene", kEdubpt, {"render", "/dev/zero", "-q", "-o", out},
         "/dev/zero: file: is not a regular file"},
        // 6. silent nonsense
        {"sensor_to_lens 5e-324", kEdubpt, render({"-o", out}), "camera.sensor_to_lens: must be in [1e-06, 1e+09]",
         {{"sensor_to_lens = 30", "sensor_to_lens = 5e-324"}}},
        {"sensitivity 5e-324", kEdubpt, render({"-o", out}), "camera.sensitivity: must be in [1e-12, 1e+12]",
         {{"sensitivity = 28", "sensitivity = 5e-324"}}},
        {"ior 5e-324", kEdubpt, render({"-o", out}), "].ior: must be in [0.1, 10]", {{"ior = 1.5", "ior = 5e-324"}}},
        {"--seed 2^64", kEdubpt, render({"--seed", "18446744073709551616", "-o", out}),
         "--seed: expected an integer in 0..18446744073709551615"},
        {"--time and --spp", kEdubpt, render({"--time", "1", "--spp", "4", "-o", out}),
         "--time: give --time or --spp, not both"},
        {"--heuristic for pt", kEdubpt, render({"--algo", "pt", "--heuristic", "balance", "-o", out}),
         "--heuristic: only bdpt weighs strategies"},
        {"a directory as the scene", kEdubpt, {"render", "{dir}", "-q", "-o", out}, ": file: is a directory"},
        {"a missing scene: no line 0", kEdubpt, {"render", "{dir}/none.toml", "-q", "-o", out},
         "{dir}/none.toml: file: cannot be read"},
        // 7. the parser's own errors: one line too
        {"an unknown flag", kEdubpt, render({"--sppp", "4", "-o", out}), "edubpt: The following argument"},
        {"bench --seconds -1", kEdubpt, {"bench", scene, "--seconds", "-1"}, "--seconds: must be a number of seconds > 0"},
        // 8. messages in the format: each of these said something else, or more than one line
        {"an unknown command", kEdubpt, {"frobnicate", scene}, "edubpt: unknown command \"frobnicate\": expected render"},
        {"-o given twice to converge", kEdubpt, {"converge", scene, "-o", "{dir}/a", "-o", "{dir}/b"},
         "edubpt: --out: given more than once"},
        {"--algos given twice", kEdubpt, {"converge", scene, "--algos", "pt", "--algos", "lt"},
         "edubpt: --algos: given more than once"},
        {"a key with an escape sequence", kEdubpt, {"render", "{dir}/key.toml", "-q", "-o", out},
         "{dir}/key.toml:1: a\\x1b[31mb: unknown key", {},
         [](const fs::path& d) { std::ofstream(d / "key.toml") << "\"a\\u001b[31mb\" = 1\n"; }},
        {"a key with a NUL", kEdubpt, {"render", "{dir}/key.toml", "-q", "-o", out}, "{dir}/key.toml:1: a\\x00b: unknown key",
         {}, [](const fs::path& d) { std::ofstream(d / "key.toml") << "\"a\\u0000b\" = 1\n"; }},
        {"a key of 100 KB", kEdubpt, {"render", "{dir}/key.toml", "-q", "-o", out}, "kkkk...: unknown key", {},
         [](const fs::path& d) { std::ofstream(d / "key.toml") << std::string(100000, 'k') << " = 1\n"; }},
        // "libgomp: Thread creation failed", exit 1
        {"--threads 1000 under ulimit -v", "/bin/sh",
         {"-c", "ulimit -v 2000000; exec \"$0\" render {dir}/scene.toml -q --threads 1000 -o {dir}/out.pfm", kEdubpt},
         "edubpt: --threads: 1000 threads with their stacks need about"},
        // 9. flags that would do nothing
        {"--exposure with no PNG output", kEdubpt, render({"--exposure", "2", "-o", out}),
         "--exposure: acts on PNG images only"},
    };
    check_bad_inputs(cases);
}

TEST_CASE("bad input to converge: one line, exit 2, no reference or report written") {
    const std::string scene = "{dir}/scene.toml", out = "{dir}/report";
    auto converge = [&](std::vector<std::string> more) {
        std::vector<std::string> a = {"converge", scene, "-q", "--no-plot", "-o", out, "--spp", "2"};
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const std::vector<BadInput> cases = {
        {"a bad --algos entry", kEdubpt, converge({"--algos", "pt,pt:heuristic=balance"}), "heuristic= is a bdpt setting"},
        {"--time inf", kEdubpt, {"converge", scene, "-q", "--no-plot", "-o", out, "--time", "inf"},
         "--time: must be a number of seconds > 0 and <= 1e6"},
        {"--reference-time -5", kEdubpt, converge({"--reference-time", "-5"}), "--reference-time: must be"},
        {"--resolution 8x6x", kEdubpt, converge({"--resolution", "8x6x"}), "--resolution: 8x6x: expected WIDTHxHEIGHT"},
        {"a NaN reference", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}), "pixel (0, 0) is NaN", {},
         [](const fs::path& d) { write_pfm(d / "ref.pfm", 8, 6, NAN); }},
        {"a negative reference", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}), "pixel (0, 0) is negative", {},
         [](const fs::path& d) { write_pfm(d / "ref.pfm", 8, 6, -1); }},
        {"a PFM header that promises 100000 x 100000", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: 100000x100000 pixels: more than 16384 on a side", {},
         [](const fs::path& d) { std::ofstream(d / "ref.pfm") << "PF\n100000 100000\n-1.0\n0123456789abcdef"; }},
        {"a PFM header that promises more bytes than the file has", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "truncated PFM file: its header promises 8x6 pixels (576 bytes), the file has 16", {},
         [](const fs::path& d) { std::ofstream(d / "ref.pfm") << "PF\n8 6\n-1.0\n0123456789abcdef"; }},
        // A run the BDPT cannot make crashed (SIGABRT) after the reference was written.
        {"heuristic=maximum", kEdubpt, converge({"--reference-spp", "2", "--algos", "bdpt:heuristic=maximum"}),
         "--algos: run \"bdpt:heuristic=maximum\": heuristic=maximum: maximum: the BDPT's ratio recurrence supports"},
        // Values render refuses in a scene file, refused in a run too (and said with the flag).
        {"lens=inf", kEdubpt, converge({"--algos", "pt:lens=inf"}), "--algos: run \"pt:lens=inf\": lens=inf: must be 0"},
        {"lens=1e308", kEdubpt, converge({"--algos", "pt:lens=1e308"}), "lens=1e308: must be 0 (a pinhole) or a length"},
        {"lens=1e-300", kEdubpt, converge({"--algos", "pt:lens=1e-300"}), "lens=1e-300: must be 0 (a pinhole) or a"},
        {"a key given twice", kEdubpt, converge({"--algos", "pt:lens=0:lens=2"}), "--algos: run \"pt:lens=0:lens=2\": lens= given twice"},
        {"max_path_length=abc", kEdubpt, converge({"--algos", "pt:max_path_length=abc"}),
         "--algos: run \"pt:max_path_length=abc\": max_path_length=abc: expected a whole number, found \"abc\""},
        {"heuristic= for pt, with the flag", kEdubpt, converge({"--algos", "pt:heuristic=balance"}),
         "edubpt: --algos: run \"pt:heuristic=balance\": heuristic= is a bdpt setting"},
        // References that are not regular files: a pipe blocked for ever, /dev/zero was read to 4 GB.
        {"a FIFO as the reference", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: is not a regular file (a device or a pipe)", {},
         [](const fs::path& d) { REQUIRE(::mkfifo((d / "ref.pfm").c_str(), 0644) == 0); }},
        {"a link to /dev/zero as the reference", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: is not a regular file (a device or a pipe)", {},
         [](const fs::path& d) { fs::create_symlink("/dev/zero", d / "ref.pfm"); }},
        {"a directory as the reference", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: is a directory", {}, [](const fs::path& d) { fs::create_directory(d / "ref.pfm"); }},
        // A bad side-car: its error alone, not a warning about the variance before it.
        {"a reference with a bad .json beside it", kEdubpt, converge({"--reference", "{dir}/ref.pfm"}),
         "{dir}/ref.json", {},
         [](const fs::path& d) {
             write_pfm(d / "ref.pfm", 8, 6, 1);
             std::ofstream(d / "ref.json") << "{ not json";
         }},
    };
    check_bad_inputs(cases);
}

TEST_CASE("bad input to inspect: one line, exit 2, no drawing written") {
    const std::string scene = "{dir}/scene.toml", png = "{dir}/a.png";
    auto inspect = [&](std::vector<std::string> more) {
        std::vector<std::string> a = {"inspect", scene, "--pixel", "1", "1"};
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const std::vector<BadInput> cases = {
        // Accepted, one drawing kept, exit 0.
        {"one file for both drawings", kEdubpt, inspect({"--png-image", png, "--png-side", png}),
         "--png-side: {dir}/a.png: given twice"},
        // Flags that did nothing, silently.
        {"--view without --png-side", kEdubpt, inspect({"--png-image", png, "--view", "top"}), "--view: needs --png-side"},
        {"--exposure without --png-image", kEdubpt, inspect({"--exposure", "2"}), "--exposure: needs --png-image"},
        {"--background-spp with --background", kEdubpt,
         inspect({"--png-image", png, "--background", "{dir}/bg.pfm", "--background-spp", "2"}),
         "--background-spp: not with --background", {}, [](const fs::path& d) { write_pfm(d / "bg.pfm", 8, 6, 1); }},
        // Silently clamped to 2^63 - 1.
        {"--sample beyond 2^63 - 1", kEdubpt, inspect({"--sample", "99999999999999999999"}),
         "--sample: out of range: 99999999999999999999"},
        // 7.9 GB and exit 0.
        {"--png-image at 16384 x 16384", kEdubpt, inspect({"--png-image", png}),
         "--memory-limit: the drawings at 16384x16384 needs about", {{"[8, 6]", "[16384, 16384]"}}},
        // Exit 1, "edubpt: error: ..." without the flag; a directory or a FIFO was "no such file".
        {"a corrupt --background", kEdubpt, inspect({"--png-image", png, "--background", "{dir}/bg.exr"}),
         "edubpt: --background: {dir}/bg.exr: not an EXR file", {},
         [](const fs::path& d) { std::ofstream(d / "bg.exr") << "not an image"; }},
        {"a directory as --background", kEdubpt, inspect({"--png-image", png, "--background", "{dir}/bg.pfm"}),
         "--background: {dir}/bg.pfm: is a directory", {}, [](const fs::path& d) { fs::create_directory(d / "bg.pfm"); }},
        {"a FIFO as --background", kEdubpt, inspect({"--png-image", png, "--background", "{dir}/bg.pfm"}),
         "--background: {dir}/bg.pfm: is not a regular file (a device or a pipe)", {},
         [](const fs::path& d) { REQUIRE(::mkfifo((d / "bg.pfm").c_str(), 0644) == 0); }},
    };
    check_bad_inputs(cases);
}

TEST_CASE("bad input to bench: one line, exit 2, before any measurement") {
    const std::vector<BadInput> cases = {
        // std::bad_alloc, exit 1.
        {"a 16384 x 16384 scene", kEdubpt, {"bench", "{dir}/scene.toml", "--seconds", "0.01"},
         "--memory-limit: bench at 16384x16384 with per-strategy buffers needs about", {{"[8, 6]", "[16384, 16384]"}}},
        {"--memory-limit 0", kEdubpt, {"bench", "{dir}/scene.toml", "--memory-limit", "0"},
         "--memory-limit: must be a number of GiB > 0"},
        {"a FIFO as the scene", kEdubpt, {"bench", "{dir}/fifo.toml"}, "{dir}/fifo.toml: file: is not a regular file", {},
         [](const fs::path& d) { REQUIRE(::mkfifo((d / "fifo.toml").c_str(), 0644) == 0); }},
    };
    check_bad_inputs(cases);
}

// The viewer counted the BDPT's per-strategy buffers for every algorithm: the path
// tracer at 2048 x 1536 was refused as needing 7.6 GiB.
TEST_CASE("the viewer's memory estimate counts the buffers its algorithm uses") {
    if (!fs::exists(kViewer)) return;  // built without the viewer
    const fs::path dir = edubpt::testing::scratch_dir("faults", "viewer-memory");
    small_cornell({{"[8, 6]", "[2048, 1536]"}}).write(dir / "scene.toml");
    const ProcessResult r =
        run_with_deadline(kViewer, {(dir / "scene.toml").string(), "-q", "--algo", "pt", "--paused", "--frames", "1"}, 60);
    CAPTURE(r.err);
    CHECK(r.status == 0);
    CHECK(r.err.find("--memory-limit") == std::string::npos);
}

TEST_CASE("bad input to the headless viewer: one line, exit 2 at once, never a crash or a timeout") {
    if (!fs::exists(kViewer)) return;  // built without the viewer
    const std::string scene = "{dir}/scene.toml";
    auto viewer = [&](std::vector<std::string> more) {
        std::vector<std::string> a = {scene, "-q", "--screenshot", "{dir}/shot.png"};
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    auto reference_of = [](float value, int w, int h) {
        return [=](const fs::path& d) { write_pfm(d / "ref.pfm", w, h, value); };
    };
    const std::vector<BadInput> cases = {
        {"a NaN reference", kViewer, viewer({"--reference", "{dir}/ref.pfm"}), "pixel (0, 0) is NaN", {},
         reference_of(NAN, 8, 6)},
        {"an infinite reference", kViewer, viewer({"--reference", "{dir}/ref.pfm"}), "pixel (0, 0) is infinite", {},
         reference_of(INFINITY, 8, 6)},
        {"a reference of the wrong size", kViewer, viewer({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: 4x3, the image is 8x6", {}, reference_of(1, 4, 3)},
        {"a reference that promises 100000 x 100000", kViewer, viewer({"--reference", "{dir}/ref.pfm"}),
         "more than 16384 on a side", {},
         [](const fs::path& d) { std::ofstream(d / "ref.pfm") << "PF\n100000 100000\n-1.0\n0123456789abcdef"; }},
        {"--seconds nan", kViewer, viewer({"--seconds", "nan"}), "--seconds: must be in [0, 100000], found nan"},
        {"--spp -1", kViewer, viewer({"--spp", "-1"}), "--spp: must be in [0, 1e+09], found -1"},
        {"--grid-share 0", kViewer, viewer({"--grid-share", "0"}), "--grid-share: must be in [0.2, 0.8], found 0"},
        {"--focus-distance 0", kViewer, viewer({"--focus-distance", "0"}), "--focus-distance: must be in [1e-06, 1e+09]"},
        {"--lens-radius nan", kViewer, viewer({"--lens-radius", "nan"}),
         "--lens-radius: must be 0 (a pinhole) or a length in [1e-06, 1e+09], found nan"},
        {"--fps 0", kViewer, viewer({"--fps", "0"}), "--fps: must be in [0.1, 1000], found 0"},
        {"--zoom -1", kViewer, viewer({"--zoom", "-1"}), "--zoom: must be in [0, 64], found -1"},
        {"--screenshot s.pfm", kViewer, {scene, "-q", "--screenshot", "{dir}/s.pfm"},
         "--screenshot: {dir}/s.pfm: a screenshot is a PNG (.png)"},
        {"a directory as the scene", kViewer, {"{dir}", "-q"}, ": file: is a directory"},
        {"an unknown flag", kViewer, viewer({"--spp-max", "3"}), "edubpt-viewer-headless: The following argument"},
        // Refused at once: each of these ran for 20 to 42 s and exited 0 or 1.
        {"--save-strategies with pt", kViewer, viewer({"--algo", "pt", "--spp", "2", "--save-strategies", "{dir}/st"}),
         "--save-strategies: pt has no strategies"},
        {"--click-pixel outside the image", kViewer, viewer({"--spp", "1", "--click-pixel", "100000,100000"}),
         "--click-pixel: 100000,100000: outside the 8x6 image"},
        {"--select-tile outside the grid", kViewer, viewer({"--spp", "1", "--select-tile", "99,99"}),
         "--select-tile: 99,99: no such tile"},
        {"--click nan,nan", kViewer, viewer({"--spp", "1", "--click", "nan,nan"}),
         "--click: nan,nan: expected two finite numbers A,B"},
        {"--dump-inspection without --inspect", kViewer, viewer({"--spp", "1", "--dump-inspection", "{dir}/i.json"}),
         "--dump-inspection: needs --inspect"},
        {"--inspect-sample beyond 2^63 - 1", kViewer, viewer({"--inspect", "--inspect-sample", "9223372036854775808"}),
         "--inspect-sample: out of range: 9223372036854775808"},
        {"a FIFO as the reference", kViewer, viewer({"--reference", "{dir}/ref.pfm"}),
         "--reference: {dir}/ref.pfm: is not a regular file (a device or a pipe)", {},
         [](const fs::path& d) { REQUIRE(::mkfifo((d / "ref.pfm").c_str(), 0644) == 0); }},
        {"--algo x", kViewer, viewer({"--algo", "x"}), "edubpt-viewer-headless: --algo: unknown algorithm \"x\": expected"},
        {"--lens-radius 1e-300", kViewer, viewer({"--lens-radius", "1e-300"}), "--lens-radius: must be 0 (a pinhole)"},
        {"the BDPT's buffers at 2048 x 1536", kViewer, viewer({"--paused"}),
         "--memory-limit: the viewer at 2048x1536 with per-strategy buffers needs about", {{"[8, 6]", "[2048, 1536]"}}},
    };
    check_bad_inputs(cases);
}

namespace {

// The last 8 bytes of every PNG: the IEND chunk. A PNG cut short lacks them.
bool png_complete(const fs::path& p) {
    const std::string t = read_text(p);
    return t.size() > 8 && t.compare(t.size() - 8, 8, std::string("IEND\xae\x42\x60\x82", 8)) == 0;
}

// Whether `p` is a whole image of w x h (PFM, EXR) or a whole PNG.
bool image_complete(const fs::path& p, int w, int h) {
    if (p.extension() == ".png") return png_complete(p);
    try {
        const edubpt::Image im = edubpt::read_image(p.string());
        return im.width == w && im.height == h;
    } catch (const std::exception&) {
        return false;
    }
}

// Every file in `dir` that a write left behind half-done.
std::vector<std::string> temporary_files(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
    return found;
}

}  // namespace

TEST_CASE("signals during rendering and during writing: every output complete or absent, no temporary file" *
          doctest::test_suite("slow")) {
    // A render whose writing takes a good share of its time: 229 per-strategy
    // files (path lengths 1..10) besides the -o images.
    const fs::path base = edubpt::testing::scratch_dir("faults", "signals");
    SceneText::file("scenes/cornell.toml").resolution(48, 36).write(base / "scene.toml");
    auto args_for = [&](const fs::path& dir) {
        return std::vector<std::string>{"render", (base / "scene.toml").string(), "-q", "--algo", "bdpt", "--spp", "8",
                                        "--threads", "2", "--strategies", (dir / "strategies").string(),
                                        "--strategy-max-length", "10", "-o", (dir / "a.exr").string(), "-o",
                                        (dir / "b.pfm").string(), "-o", (dir / "c.png").string()};
    };
    const fs::path whole = base / "whole";
    fs::create_directories(whole);
    const ProcessResult full = run_with_deadline(kEdubpt, args_for(whole), 120);
    REQUIRE(full.status == 0);
    const double total = full.seconds;
    MESSAGE("an uninterrupted run takes " << total << " s");

    struct Moment {
        double fraction;
        int first, second;  // signals; second 0: none (sent 10 ms after the first)
    };
    const std::vector<Moment> moments = {{0.1, SIGINT, 0},  {0.25, SIGINT, 0}, {0.4, SIGTERM, 0}, {0.55, SIGINT, 0},
                                         {0.7, SIGINT, 0},  {0.85, SIGTERM, 0}, {0.3, SIGINT, SIGINT},
                                         {0.6, SIGINT, SIGINT}, {0.8, SIGTERM, SIGTERM}};
    int during_render = 0, during_writing = 0;
    for (std::size_t i = 0; i < moments.size(); ++i) {
        const Moment m = moments[i];
        CAPTURE(m.fraction);
        CAPTURE(m.second);
        const fs::path dir = base / ("run" + std::to_string(i));
        fs::create_directories(dir);
        edubpt::testing::ProcessOptions options;
        options.timeout_seconds = 120;
        options.signals = {{m.first, m.fraction * total}};
        if (m.second) options.signals.push_back({m.second, m.fraction * total + 0.01});
        const ProcessResult r = edubpt::testing::run_process(kEdubpt, args_for(dir), options);
        const bool sent_second = r.signals_sent == 2;
        CAPTURE(r.err);
        CHECK(r.exited);  // never killed by the signal itself
        if (r.status == 0) continue;  // it had finished before the signal
        CHECK(r.status == 128 + m.first);
        CHECK(temporary_files(dir).empty());
        for (const char* name : {"a.exr", "b.pfm", "c.png"}) {
            const fs::path p = dir / name;
            if (!fs::exists(p)) continue;
            CHECK_MESSAGE(image_complete(p, 48, 36), p.string());
            if (!sent_second) CHECK_MESSAGE(r.err.find(p.string()) != std::string::npos, "saved but not named: " << p);
        }
        if (fs::exists(dir / "strategies"))
            for (const auto& e : fs::directory_iterator(dir / "strategies"))
                CHECK_MESSAGE(image_complete(e.path(), e.path().extension() == ".png" ? 0 : 48, 36), e.path().string());
        if (r.err.find("interrupted while writing") != std::string::npos) ++during_writing;
        else if (r.err.find("interrupted: ") != std::string::npos) ++during_render;
    }
    MESSAGE(during_render << " signals came while rendering, " << during_writing << " while writing");
    CHECK(during_writing > 0);
}

namespace {

// One pixel inside a closed furnace of reflectance 0.99, no Russian roulette: both
// subpaths run to the length limit, and one sample makes ~L^2 / 2 connections.
SceneText furnace_one_pixel(int max_path_length) {
    return SceneText::file("scenes/stability/furnace-099.toml")
        .resolution(1, 1)
        .replace("russian_roulette = true",
                 "russian_roulette = false\nmax_path_length = " + std::to_string(max_path_length));
}

// One sample of that pixel with `engine`: its exit status, its peak memory, its time.
ProcessResult furnace_run(int max_path_length, const std::string& engine, const fs::path& dir) {
    furnace_one_pixel(max_path_length).write(dir / "furnace.toml");
    const ProcessResult r = run_with_deadline(kEdubpt,
                                              {"render", (dir / "furnace.toml").string(), "-q", "--algo", "bdpt",
                                               "--engine", engine, "--spp", "1", "--threads", "1", "-o",
                                               (dir / "furnace.pfm").string()},
                                              600);
    MESSAGE(engine << ", max path length " << max_path_length << ": " << r.seconds << " s, max RSS "
                   << r.max_rss_kib / 1024 << " MiB");
    return r;
}

}  // namespace

// The connection buffer once held every connection of a sample: n_light x n_eye
// entries of ~90 bytes, 2.3 GB at length 3000. Each connection now tested and added
// as it is made (none stored), a sample's memory is its two subpaths: ~400 bytes a vertex for each of the row's four lanes
// and the one-sample scratch, 2 x 3000 x 400 x 5 = 12 MB, on top of the program's
// own ~10 MB: 64 MiB bounds it with room.
TEST_CASE("one BDPT sample's memory is linear in the path length: furnace, length 3000") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "furnace-3000");
    const ProcessResult r = furnace_run(3000, "fast", dir);
    CAPTURE(r.err);
    CHECK(r.status == 0);
    CHECK(r.max_rss_kib < 64 * 1024);
    const edubpt::Image im = edubpt::read_image((dir / "furnace.pfm").string());
    CHECK(std::isfinite(im.pixels[0].x));
    CHECK(im.pixels[0].x > 0);
}

// At the longest path allowed (kMaxPathLengthLimit = 10 000) both subpaths have
// 10 000 vertices: 2 x 10 000 x 400 bytes x 5 = 40 MB of subpaths, on top of the
// program's ~10 MB: 96 MiB bounds it. The time: ~5e7 connections, one shadow ray
// each, about 4 s on this machine; 60 s says it ends.
TEST_CASE("one BDPT sample at the longest path allowed: bounded memory and time" * doctest::test_suite("slow")) {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "furnace-limit");
    const ProcessResult r = furnace_run(edubpt::kMaxPathLengthLimit, "fast", dir);
    CAPTURE(r.err);
    CHECK(r.status == 0);
    CHECK(r.max_rss_kib < 96 * 1024);
    CHECK(r.seconds < 60);
    const edubpt::Image im = edubpt::read_image((dir / "furnace.pfm").string());
    CHECK(std::isfinite(im.pixels[0].x));
    // The lesson's code at its own limit without roulette (time cubic in the length).
    const ProcessResult lesson = furnace_run(edubpt::kMaxLessonPathLengthWithoutRoulette, "lesson", dir);
    CHECK(lesson.status == 0);
    CHECK(lesson.max_rss_kib < 32 * 1024);
    CHECK(lesson.seconds < 60);
    // One more and it is refused, saying the limit.
    furnace_one_pixel(edubpt::kMaxLessonPathLengthWithoutRoulette + 1).write(dir / "furnace.toml");
    const ProcessResult refused = run_with_deadline(kEdubpt,
                                                    {"render", (dir / "furnace.toml").string(), "-q", "--algo", "bdpt",
                                                     "--engine", "lesson", "-o", (dir / "x.pfm").string()},
                                                    20);
    CHECK(refused.status == 2);
    CHECK(refused.err.find("at most " + std::to_string(edubpt::kMaxLessonPathLengthWithoutRoulette)) !=
          std::string::npos);
    CHECK_FALSE(fs::exists(dir / "x.pfm"));
}

namespace {

// The `biased` column of summary.csv for each run: biased, unbiased or cannot tell.
std::map<std::string, std::string> verdicts_in(const fs::path& summary_csv) {
    std::map<std::string, std::string> verdicts;
    for (const std::string& line : edubpt::testing::lines_of(read_text(summary_csv))) {
        if (line.rfind("algorithms,", 0) != 0) continue;
        const std::string run = line.substr(11, line.find(',', 11) - 11);
        for (const char* v : {",cannot tell,", ",unbiased,", ",biased,"})
            if (line.find(v) != std::string::npos) {
                verdicts[run] = std::string(v).substr(1, std::strlen(v) - 2);
                break;
            }
    }
    return verdicts;
}

ProcessResult converge_in(const fs::path& dir, std::vector<std::string> more) {
    std::vector<std::string> args = {"converge", (dir / "scene.toml").string(), "-q", "--no-plot", "-o",
                                     (dir / "report").string()};
    args.insert(args.end(), more.begin(), more.end());
    return run_with_deadline(kEdubpt, args, 60);
}

}  // namespace

// converge's verdict said "no bias seen: relMSE 33.8 matches the image's own variance 0"
// at 1 pass, and called an unbiased run biased when the reference's own noise, of
// unknown variance, was what it measured.
TEST_CASE("converge's verdict says it cannot tell when the passes are too few or the reference's noise unknown") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "verdicts");
    SceneText::file("scenes/cornell.toml").resolution(32, 24).write(dir / "scene.toml");
    // A noisy reference (32 passes of the BDPT) with its variance, made by converge itself.
    const ProcessResult made = converge_in(dir, {"--spp", "1", "--reference-spp", "32", "--algos", "pt,bdpt"});
    CAPTURE(made.err);
    REQUIRE(made.status == 0);
    const auto one_pass = verdicts_in(dir / "report" / "summary.csv");
    CHECK(one_pass.at("pt") == "cannot tell");
    CHECK(one_pass.at("bdpt") == "cannot tell");
    fs::create_directories(dir / "with-variance");
    fs::create_directories(dir / "alone");
    for (const char* name : {"reference.exr", "reference-variance.exr"})
        fs::copy_file(dir / "report" / name, dir / "with-variance" / name);
    fs::copy_file(dir / "report" / "reference.exr", dir / "alone" / "reference.exr");
    fs::remove_all(dir / "report");
    // Its noise known: taken out, and the BDPT is not biased.
    const ProcessResult known = converge_in(
        dir, {"--spp", "32", "--algos", "bdpt", "--reference", (dir / "with-variance" / "reference.exr").string()});
    CAPTURE(known.err);
    REQUIRE(known.status == 0);
    CHECK(verdicts_in(dir / "report" / "summary.csv").at("bdpt") == "unbiased");
    fs::remove_all(dir / "report");
    // Unknown: what is left over may be that noise.
    const ProcessResult unknown =
        converge_in(dir, {"--spp", "32", "--algos", "bdpt", "--reference", (dir / "alone" / "reference.exr").string()});
    CAPTURE(unknown.err);
    REQUIRE(unknown.status == 0);
    CHECK(verdicts_in(dir / "report" / "summary.csv").at("bdpt") == "cannot tell");
    CHECK(unknown.out.find("cannot tell: bias^2") != std::string::npos);
}

namespace {

// `args` of build/edubpt run with every file it writes limited to `blocks` x 512
// bytes (ulimit -f, SIGXFSZ ignored): a write past it fails as on a full disk. Its
// stderr reaches the test through a pipe (a file would be limited too): the result's
// `err` and `status` are what the program wrote and its exit status.
ProcessResult edubpt_with_file_size_limit(int blocks, const std::vector<std::string>& args) {
    std::vector<std::string> sh = {"-c",
                                   "trap '' XFSZ; ( (ulimit -f " + std::to_string(blocks) +
                                       "; exec \"$@\" 2>&1); echo \"exit status $?\" ) | cat",
                                   "sh", kEdubpt};
    sh.insert(sh.end(), args.begin(), args.end());
    edubpt::testing::ProcessOptions options;
    options.timeout_seconds = 60;
    ProcessResult r = edubpt::testing::run_process("/bin/sh", sh, options);
    const auto at = r.out.rfind("exit status ");
    REQUIRE(at != std::string::npos);
    r.status = std::stoi(r.out.substr(at + 12));
    r.err = r.out.substr(0, at);
    return r;
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

// PNG and EXR outputs were written as 0-byte files with exit 0 and "wrote ..." on a
// full disk (a good file there before replaced by an empty one); a failed PFM
// stopped the outputs after it.
TEST_CASE("a full disk: every failed write said, exit 1, the file there before kept, the next outputs still written") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "full-disk");
    small_cornell().write(dir / "scene.toml");
    const std::string scene = (dir / "scene.toml").string();
    for (const char* name : {"a.png", "b.exr", "c.pfm"}) write_file(dir / name, std::string("old ") + name);
    // Nothing fits.
    const ProcessResult none = edubpt_with_file_size_limit(
        0, {"render", scene, "-q", "--spp", "1", "-o", (dir / "a.png").string(), "-o", (dir / "b.exr").string(), "-o",
            (dir / "c.pfm").string()});
    CAPTURE(none.err);
    CHECK(none.status == 1);
    for (const char* name : {"a.png", "b.exr", "c.pfm"}) {
        CAPTURE(name);
        CHECK(read_text(dir / name) == std::string("old ") + name);
        CHECK(none.err.find((dir / name).string() + ": cannot write: File too large") != std::string::npos);
    }
    CHECK(temporary_files(dir).empty());
    // The PFM (8 x 6 x 12 bytes) does not fit in 512 bytes, the PNG does: it is written after it.
    const ProcessResult some = edubpt_with_file_size_limit(
        1, {"render", scene, "-q", "--spp", "1", "-o", (dir / "c.pfm").string(), "-o", (dir / "d.png").string()});
    CAPTURE(some.err);
    CHECK(some.status == 1);
    CHECK(read_text(dir / "c.pfm") == "old c.pfm");
    CHECK(png_complete(dir / "d.png"));
    CHECK(some.err.find("wrote " + (dir / "d.png").string()) != std::string::npos);
    CHECK(temporary_files(dir).empty());
    // converge: the EXR images (uncompressed at 8 x 6) do not fit, its CSVs and PNGs do: written after them.
    const ProcessResult report = edubpt_with_file_size_limit(
        1, {"converge", scene, "-q", "--no-plot", "--spp", "1", "--reference-spp", "2", "--algos", "pt", "-o",
            (dir / "report").string()});
    CAPTURE(report.err);
    CHECK(report.status == 1);
    CHECK(report.err.find((dir / "report" / "reference.exr").string() + ": cannot write: File too large") !=
          std::string::npos);
    CHECK(report.err.find((dir / "report" / "images" / "pt.exr").string() + ": cannot write") != std::string::npos);
    CHECK(fs::exists(dir / "report" / "summary.csv"));
    CHECK(png_complete(dir / "report" / "images" / "pt.png"));
    CHECK_FALSE(fs::exists(dir / "report" / "reference.exr"));
    CHECK(temporary_files(dir).empty());
}

// A valid name of 254 characters was refused: its temporary name was 8 longer.
TEST_CASE("an output name as long as a name may be is written, through a temporary name that fits") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "long-name");
    small_cornell().write(dir / "scene.toml");
    const fs::path out = dir / (std::string(250, 'a') + ".pfm");
    const ProcessResult r = run_with_deadline(kEdubpt, {"render", (dir / "scene.toml").string(), "-q", "--spp", "1",
                                                        "-o", out.string()}, 60);
    CAPTURE(r.err);
    CHECK(r.status == 0);
    CHECK(image_complete(out, 8, 6));
    CHECK(temporary_files(dir).empty());
}

// SIGINT before the first pass ended replaced a good image with an all-zero "0 spp" one.
TEST_CASE("a signal before the first pass ends leaves the outputs there before as they were") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "first-pass");
    // One pass of 640 x 480 BDPT samples with the lesson's code on one thread: seconds.
    SceneText::file("scenes/cornell.toml").resolution(640, 480).write(dir / "scene.toml");
    write_file(dir / "out.png", "old out.png");
    edubpt::testing::ProcessOptions options;
    options.timeout_seconds = 120;
    options.signals = {{SIGINT, 0.3}};
    const ProcessResult r = edubpt::testing::run_process(
        kEdubpt, {"render", (dir / "scene.toml").string(), "-q", "--algo", "bdpt", "--engine", "lesson", "--threads",
                  "1", "--spp", "4",
                  "-o", (dir / "out.png").string()},
        options);
    CAPTURE(r.err);
    REQUIRE(r.signals_sent == 1);
    CHECK(r.status == 130);
    CHECK(r.err.find("interrupted before the first pass ended") != std::string::npos);
    CHECK(read_text(dir / "out.png") == "old out.png");
    CHECK(temporary_files(dir).empty());
}

// The viewer and inspect installed no handler: SIGINT or SIGTERM killed them while
// writing, leaving NAME.tmp-PID and no output.
TEST_CASE("signals in the viewer and in inspect: exit 128 + N, every output complete or as it was, no temporary" *
          doctest::test_suite("slow")) {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "signals-elsewhere");
    edubpt::testing::ProcessOptions options;
    options.timeout_seconds = 60;
    SUBCASE("inspect, stopped while it renders the background") {
        // The first pass of the background at 1024 x 768 takes about a second.
        SceneText::file("scenes/cornell.toml").resolution(1024, 768).write(dir / "scene.toml");
        write_file(dir / "a.png", "old a.png");
        options.signals = {{SIGINT, 0.3}};
        const ProcessResult r = edubpt::testing::run_process(
            kEdubpt, {"inspect", (dir / "scene.toml").string(), "--pixel", "500", "400", "--png-image",
                      (dir / "a.png").string(), "--background-spp", "100000", "--png-side", (dir / "b.png").string()},
            options);
        CAPTURE(r.err);
        CHECK(r.exited);
        CHECK(r.status == 130);
        CHECK(read_text(dir / "a.png") == "old a.png");
        CHECK_FALSE(fs::exists(dir / "b.png"));
        CHECK(r.err_lines() == 1);
    }
    SUBCASE("converge, stopped during its runs: the files written before are whole") {
        SceneText::file("scenes/cornell.toml").resolution(32, 24).write(dir / "scene.toml");
        options.signals = {{SIGTERM, 1.8}};
        const ProcessResult r = edubpt::testing::run_process(
            kEdubpt, {"converge", (dir / "scene.toml").string(), "-q", "--no-plot", "-o", (dir / "report").string(),
                      "--time", "1", "--reference-time", "1", "--algos", "pt,lt,bdpt"},
            options);
        CAPTURE(r.err);
        CHECK(r.exited);
        CHECK(r.status == 143);
        CHECK(r.err_lines() == 1);
        for (const auto& e : fs::recursive_directory_iterator(dir / "report"))
            if (e.is_regular_file() && e.path().extension() != ".json")
                CHECK_MESSAGE(image_complete(e.path(), 32, 24), e.path().string());
    }
    SUBCASE("the viewer, stopped while it renders: what it shows is written") {
        if (!fs::exists(kViewer)) return;  // built without the viewer
        SceneText::file("scenes/cornell.toml").resolution(64, 48).write(dir / "scene.toml");
        options.signals = {{SIGTERM, 3}};
        const ProcessResult r = edubpt::testing::run_process(
            kViewer, {(dir / "scene.toml").string(), "-q", "--seconds", "50", "--save-image", (dir / "a.exr").string(),
                      "--save-strategies", (dir / "strategies").string(), "--dump-layout", (dir / "layout.json").string()},
            options);
        CAPTURE(r.err);
        CHECK(r.exited);
        CHECK(r.status == 143);
        CHECK(r.seconds < 30);
        CHECK(image_complete(dir / "a.exr", 64, 48));
        CHECK(fs::file_size(dir / "layout.json") > 10);
        int strategy_images = 0;
        for (const auto& e : fs::directory_iterator(dir / "strategies")) {
            CHECK_MESSAGE(image_complete(e.path(), 64, 48), e.path().string());
            ++strategy_images;
        }
        CHECK(strategy_images == 3 * 25);  // s + t - 1 = 1..5 (the default grid): 25 strategies, 3 images each
    }
    CHECK(temporary_files(dir).empty());
}

// The black-image warning looked at the doubles: an emission of 1e-300 wrote a PFM of
// zeros (1e-300 is 0 as a float) without it.
TEST_CASE("the black-image warning looks at what is written") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "black");
    small_cornell({{"emission = [16, 16, 16]", "emission = [1e-300, 1e-300, 1e-300]"}}).write(dir / "scene.toml");
    const ProcessResult r = run_with_deadline(
        kEdubpt, {"render", (dir / "scene.toml").string(), "-q", "--spp", "1", "-o", (dir / "out.pfm").string()}, 60);
    CAPTURE(r.err);
    REQUIRE(r.status == 0);
    const edubpt::Image im = edubpt::read_image((dir / "out.pfm").string());
    CHECK(std::all_of(im.pixels.begin(), im.pixels.end(), [](const edubpt::Vec3& v) { return edubpt::is_black(v); }));
    CHECK(r.err.find("warning: the image is black (every pixel written is 0) in " + (dir / "out.pfm").string()) !=
          std::string::npos);
}

// "inf % of the bare rate": a measurement too short to cast one bare ray.
TEST_CASE("bench prints no rate or share it did not measure: never inf or nan") {
    const fs::path dir = edubpt::testing::scratch_dir("faults", "bench");
    small_cornell().write(dir / "scene.toml");
    const ProcessResult r = run_with_deadline(
        kEdubpt, {"bench", (dir / "scene.toml").string(), "--seconds", "1e-300", "--engines", "fast", "--threads", "1"},
        60);
    CAPTURE(r.out);
    CAPTURE(r.err);
    CHECK(r.status == 0);
    CHECK(r.out.find("pt ") != std::string::npos);  // it measured
    for (const char* word : {"inf", "nan"}) CHECK(r.out.find(word) == std::string::npos);
    CHECK(r.out.find("not measured") != std::string::npos);
}
