// Chapter "hard cases", bad input at the edges of the format: a mutation test
// that runs in CI with no extra package. Every scene file in scenes/ is mutated
// with a fixed seed (byte flips, deletions, duplications, truncation, numeric
// edge values, wrong types, empty arrays); the parser must answer each with a
// SceneError "file:line: field: message" or a valid scene, never anything else.
// A subset goes through the command line, which must exit 2 with that one line
// and write no output (or, for a valid scene, render it), within a deadline.
// Mutated command lines must give exit 0 or 2: never a crash, a hang or exit 1.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/scene_file.h"
#include "support/process.h"
#include "support/test_scenes.h"

namespace fs = std::filesystem;
using namespace edubpt;

namespace {

using edubpt::testing::ProcessResult;
using testing::kEdubpt;
using testing::read_text;
using testing::run_with_deadline;

std::vector<fs::path> scene_files() {
    std::vector<fs::path> files;
    for (const char* dir : {"scenes", "scenes/stability"})
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

// Values at the edges: zeros, huge and tiny numbers, non-numbers, wrong types.
const std::vector<std::string> kEdgeValues = {
    "0", "-0", "-0.0", "1e308", "-1e308", "1e-308", "4.9e-324", "nan", "inf", "-inf", "+nan",
    "9223372036854775807", "-9223372036854775808", "99999999999999999999", "-1", "2147483648",
    "0x7fffffff", "1e400", "[]", "[[]]", "[1, 2]", "[0, 0, 0]", "[1e308, 1e308, 1e308]",
    "[nan, 0, 0]", "true", "\"x\"", "\"\"", "{}", "1979-05-27", "[\"a\", \"b\", \"c\"]", "",
};

std::string mutate(const std::string& text, Rng& rng) {
    std::string t = text;
    auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.uniform() * n); };
    const int kind = static_cast<int>(rng.uniform() * 8);
    switch (kind) {
    case 0: {  // flip bytes
        const int n = 1 + static_cast<int>(rng.uniform() * 4);
        for (int i = 0; i < n && !t.empty(); ++i) t[pick(t.size())] = static_cast<char>(pick(256));
        break;
    }
    case 1: {  // delete a span
        const std::size_t at = pick(t.size()), len = 1 + pick(40);
        t.erase(at, len);
        break;
    }
    case 2: {  // duplicate a span (a key, a table, half a line)
        const std::size_t at = pick(t.size()), len = 1 + pick(200);
        t.insert(pick(t.size()), t.substr(at, len));
        break;
    }
    case 3:  // truncate
        t.resize(pick(t.size()));
        break;
    case 4:
    case 5:
    case 6: {  // replace a value (after "= ") with an edge value, or a number inside an array
        std::vector<std::size_t> spots;
        for (std::size_t i = 0; i + 2 < t.size(); ++i)
            if (t[i] == '=' && t[i + 1] == ' ') spots.push_back(i + 2);
            else if ((t[i] == '[' || t[i] == ',') && i + 1 < t.size() && (t[i + 1] == ' ' || std::isdigit(t[i + 1])) &&
                     kind == 6)
                spots.push_back(i + 1);
        if (spots.empty()) break;
        std::size_t at = spots[pick(spots.size())];
        while (at < t.size() && t[at] == ' ') ++at;
        std::size_t end = at;
        if (kind == 6) {  // one number
            while (end < t.size() && (std::isalnum(t[end]) || t[end] == '.' || t[end] == '-' || t[end] == '+')) ++end;
        } else {  // the whole value to the end of the line or comment
            while (end < t.size() && t[end] != '\n' && t[end] != '#') ++end;
        }
        t.replace(at, end - at, kEdgeValues[pick(kEdgeValues.size())]);
        break;
    }
    case 7: {  // drop a whole line
        std::vector<std::size_t> starts{0};
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i] == '\n') starts.push_back(i + 1);
        const std::size_t s = starts[pick(starts.size())];
        const std::size_t e = t.find('\n', s);
        t.erase(s, e == std::string::npos ? std::string::npos : e - s + 1);
        break;
    }
    }
    return t;
}

}  // namespace

TEST_CASE("mutated scene files: a SceneError file:line: field: message, or a valid scene") {
    const auto files = scene_files();
    REQUIRE(files.size() >= 20);
    const fs::path dir = testing::scratch_dir("fuzz", "scenes");
    Rng rng(20261212);
    constexpr int kMutants = 600;
    constexpr int kEveryCli = 12;  // every 12th goes through the command line too
    int rejected = 0, accepted = 0, cli_runs = 0, cli_rendered = 0;
    for (int i = 0; i < kMutants; ++i) {
        const fs::path& source = files[i % files.size()];
        const std::string text = mutate(read_text(source), rng);
        const std::string name = (dir / ("m" + std::to_string(i) + ".toml")).string();
        CAPTURE(source.string());
        CAPTURE(i);
        bool valid = false;
        std::string message;
        Scene scene;
        try {
            scene = parse_scene(text, name);
            valid = true;
            ++accepted;
        } catch (const SceneError& e) {
            ++rejected;
            message = e.what();
            CHECK_MESSAGE(message.rfind(name + ":" + std::to_string(e.line()) + ": " + e.field() + ": ", 0) == 0,
                          message);
            CHECK_MESSAGE(message.find('\n') == std::string::npos, message);
            CHECK(e.line() >= 0);
        } catch (const std::exception& e) {
            FAIL("not a SceneError: " << e.what() << "\n--- input ---\n" << text);
        }
        if (valid) {  // what the parser let through is within the format's ranges
            CHECK(scene.camera.width >= 1);
            CHECK(scene.camera.height <= 16384);
            CHECK(!scene.emitters.empty());
            for (const Sphere& s : scene.spheres) {
                CHECK(s.radius > 0);
                CHECK(std::isfinite(s.radius));
                CHECK(is_finite(s.center));
                CHECK(is_finite(s.emission));
            }
        }
        if (i % kEveryCli != 0) continue;
        // Through the command line: rendering a valid scene must be quick to judge,
        // so only small ones whose paths end soon.
        if (valid && (std::int64_t(scene.camera.width) * scene.camera.height > 64 * 64 ||
                      (!scene.render.russian_roulette && scene.render.max_path_length > 256) ||
                      scene.render.max_path_length > 256))
            continue;
        testing::SceneText(text, name).write(name);
        const fs::path out = dir / ("out" + std::to_string(i) + ".pfm");
        const ProcessResult r =
            run_with_deadline(kEdubpt, {"render", name, "--spp", "1", "-q", "-o", out.string()}, 60);
        ++cli_runs;
        CAPTURE(r.err);
        CHECK_FALSE(r.timed_out);
        CHECK(r.signal == 0);
        if (valid) {
            CHECK(r.status == 0);
            CHECK(fs::exists(out));
            cli_rendered += fs::exists(out);
        } else {
            CHECK(r.status == 2);
            CHECK(r.err_lines() == 1);
            CHECK(r.err == message + "\n");  // the same one line as the parser's
            CHECK_FALSE(fs::exists(out));
        }
        fs::remove(out);
        fs::remove(name);
    }
    MESSAGE(kMutants << " mutants: " << rejected << " rejected with a SceneError, " << accepted << " valid; "
                     << cli_runs << " through the command line (" << cli_rendered << " rendered)");
    CHECK(rejected > kMutants / 2);
    CHECK(accepted > 0);
    for (const auto& e : fs::directory_iterator(dir))  // no output and no temporary file left behind
        CHECK_MESSAGE(e.path().filename() == "err.txt", e.path().string());
    fs::remove_all(dir);
}

TEST_CASE("mutated command lines: exit 0 with an image or exit 2 and no output, never a crash or a hang" * doctest::test_suite("slow")) {
    const fs::path dir = testing::scratch_dir("fuzz", "flags");
    Rng rng(7);
    // Options and values at the edges; none asks for a long render by itself.
    const std::vector<std::string> options = {"--spp", "--time", "--threads", "--seed", "--max-path-length",
                                              "--algo", "--exposure", "--heuristic", "-o", "--frobnicate"};
    const std::vector<std::string> values = {"0", "-0", "-1", "1", "2", "0.5", "nan", "-inf", "abc", "",
                                             "1e308", "99999999999999999999", "-9223372036854775808",
                                             "pt", "bdpt", "lt", "lt-connect", "power", "x.jpg", "--spp"};
    const std::vector<std::string> flags = {"--no-russian-roulette", "-q", "--help"};
    int ok = 0, bad = 0;
    for (int i = 0; i < 120; ++i) {
        const std::string out = (dir / "out.pfm").string();
        std::vector<std::string> args = {"render", "scenes/stability/all-black.toml", "-q", "-o", out};
        const int n = 1 + static_cast<int>(rng.uniform() * 3);
        for (int k = 0; k < n; ++k) {
            if (rng.uniform() < 0.15) {
                args.push_back(flags[static_cast<std::size_t>(rng.uniform() * flags.size())]);
                continue;
            }
            const std::string o = options[static_cast<std::size_t>(rng.uniform() * options.size())];
            std::string v = values[static_cast<std::size_t>(rng.uniform() * values.size())];
            if (o == "-o") v = (dir / ("o." + v)).string();
            // Huge counts and times are the next test's business (they would run for ever).
            if ((o == "--spp" || o == "--time" || o == "--threads") &&
                (v == "1e308" || v == "99999999999999999999" || v == "-9223372036854775808"))
                v = "1";
            args.push_back(o);
            args.push_back(v);
        }
        std::string line;
        for (const auto& a : args) line += a + " ";
        CAPTURE(line);
        fs::remove(out);
        const ProcessResult r = run_with_deadline(kEdubpt, args, 60);
        CAPTURE(r.err);
        CHECK_FALSE(r.timed_out);
        CHECK(r.signal == 0);
        CHECK((r.status == 0 || r.status == 2));
        if (r.status == 2) {  // the contract of test_fuzz.cpp and of every command: one line, nothing written
            ++bad;
            CHECK(r.err_lines() == 1);
            CHECK_FALSE(fs::exists(out));
        } else if (r.status == 0) {
            ++ok;
        }
    }
    MESSAGE("120 command lines: " << ok << " ran, " << bad << " rejected with exit 2");
    // Its reach: both ends exercised, the refusals most (seed 7: 11 ran, 109 refused when written).
    CHECK(ok >= 5);
    CHECK(bad >= 80);
    fs::remove_all(dir);
}

TEST_CASE("numbers a command line must refuse: a clear error, exit 2, no output") {
    // Each of these was accepted (or crashed) when this test was written; the
    // render options must check their range (src/app/flag_rules.h).
    const fs::path dir = testing::scratch_dir("fuzz", "refuse");
    const std::string out = (dir / "out.pfm").string();
    for (const std::vector<std::string>& flags : std::vector<std::vector<std::string>>{
             {"--threads", "100000"},         // crashed (SIGSEGV): one OpenMP thread each
             {"--threads", "2147483647"},     // "edubpt: error: std::bad_alloc", exit 1
             {"--time", "inf"},               // never ends
             {"--time", "nan"},               // silently ignored
             {"--exposure", "nan"},           // a PNG of NaN
             {"--spp", "0"},                  // silently 16
             {"--spp", "99999999999999999999"},  // taken as 9.2e18 passes
             {"--time", "1e308"},             // never ends
             {"--seed", "-5"},                // silently the scene's seed
             {"--max-path-length", "-5"}}) {  // silently the scene's
        std::vector<std::string> args = {"render", "scenes/stability/all-black.toml", "-q", "-o", out};
        args.insert(args.end(), flags.begin(), flags.end());
        CAPTURE(flags[0] + " " + flags[1]);
        fs::remove(out);
        const ProcessResult r = run_with_deadline(kEdubpt, args, 5);
        CAPTURE(r.err);
        CHECK_FALSE(r.timed_out);
        CHECK(r.signal == 0);
        CHECK(r.status == 2);
        CHECK(r.err_lines() == 1);
        CHECK_FALSE(fs::exists(out));
    }
    fs::remove_all(dir);
}
