// The command line: clear errors with exit status 2 and no output file, the
// same image for any thread count, Ctrl-C saves what it has.
#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "app/flag_rules.h"
#include "core/image.h"
#include "support/needs.h"
#include "support/process.h"
#include "support/test_scenes.h"

namespace fs = std::filesystem;

namespace {

using edubpt::testing::kEdubpt;
using edubpt::testing::ProcessOptions;
using edubpt::testing::read_text;
using edubpt::testing::require_tools;
using edubpt::testing::run_process;
using edubpt::testing::SceneText;
using edubpt::testing::words;
using Run = edubpt::testing::ProcessResult;

// Run edubpt with `args` (words separated by spaces), capturing stdout and stderr.
Run run(const std::string& args) { return edubpt::testing::run_edubpt(words(args)); }

// Run `program`, which must succeed: what it printed, stdout and stderr together,
// line by line.
std::vector<std::string> output_lines(const std::string& program, const std::vector<std::string>& args,
                                      ProcessOptions options = {}) {
    options.merge_stderr = true;
    const Run r = run_process(program, args, options);
    REQUIRE(r.exited);
    CHECK(r.status == 0);
    return edubpt::testing::lines_of(r.out);
}

// Whether `line` is a timing script's first round, "round 1: ALGO  A 2.612 M unit/s  B
// 1.213 M unit/s  RATIO 0.46" (A, B, RATIO: the labels given); if so, checks that both
// rates are > 0 and the ratio is B / A, printed to within `tolerance`.
bool check_round_line(const std::string& line, const std::string& a, const std::string& b, const std::string& ratio,
                      double tolerance) {
    char algo[16] = {};
    double rate_a = 0, rate_b = 0, printed = 0;
    const std::string format = "round 1: %15s " + a + " %lf M %*s " + b + " %lf M %*s " + ratio + " %lf";
    if (std::sscanf(line.c_str(), format.c_str(), algo, &rate_a, &rate_b, &printed) != 4) return false;
    CAPTURE(line);
    CHECK(rate_a > 0);
    CHECK(rate_b > 0);
    CHECK(std::abs(printed - rate_b / rate_a) <= tolerance);
    return true;
}

// The commands `edubpt --help` lists under "Subcommands:".
std::set<std::string> listed_commands(const std::string& help) {
    std::set<std::string> names;
    std::istringstream in(help);
    std::string line;
    while (std::getline(in, line) && line.rfind("Subcommands:", 0) != 0) {
    }
    while (std::getline(in, line) && !line.empty()) {
        std::istringstream first(line);
        std::string name;
        if (first >> name) names.insert(name);
    }
    return names;
}

// "a b c": the names, for a readable comparison.
std::string joined(const std::set<std::string>& names) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : " ") + n;
    return all;
}

// The commands the program registers: every add_subcommand("NAME", ...) in src/.
std::set<std::string> registered_commands() {
    std::set<std::string> names;
    const std::string call = "add_subcommand(";
    for (const auto& e : fs::recursive_directory_iterator(fs::path(EDUBPT_SOURCE_DIR) / "src")) {
        if (e.path().extension() != ".cpp") continue;
        const std::string text = read_text(e.path());
        for (auto at = text.find(call); at != std::string::npos; at = text.find(call, at + 1)) {
            const auto open = text.find_first_not_of(" \n", at + call.size());
            if (text[open] != '"') continue;
            names.insert(text.substr(open + 1, text.find('"', open + 1) - open - 1));
        }
    }
    return names;
}

// Whether `word` of a command line is a flag: -o, --spp, --algos=pt (not -1 or --).
bool is_flag(const std::string& word) {
    const auto letter = word.find_first_not_of('-');
    return word[0] == '-' && letter != std::string::npos && letter <= 2 &&
           std::isalpha(static_cast<unsigned char>(word[letter]));
}

// The flags `line` quotes after the command: `--spp 4 -o x.png` -> --spp, -o.
std::set<std::string> flags_in(const std::string& line) {
    std::set<std::string> flags;
    std::istringstream in(line.substr(0, line.find(" #")));  // a shell comment is not the command's
    for (std::string word; in >> word;)
        if (is_flag(word)) flags.insert(word.substr(0, word.find_first_of("=,.;:)")));
    return flags;
}

// Every command the book quotes (chapters/, README.md, the slides: `edubpt CMD ...`
// in a code span, or build/edubpt CMD ... on a command line), with the flags it
// quotes for it.
std::map<std::string, std::set<std::string>> quoted_commands() {
    std::map<std::string, std::set<std::string>> quoted;
    std::vector<fs::path> files = {fs::path(EDUBPT_SOURCE_DIR) / "README.md",
                                   fs::path(EDUBPT_SOURCE_DIR) / "slides" / "lecture.md"};
    for (const auto& e : fs::directory_iterator(fs::path(EDUBPT_SOURCE_DIR) / "chapters"))
        if (e.path().extension() == ".md") files.push_back(e.path());
    const std::regex command(R"((`|build[\w-]*/)edubpt ([a-z][a-z-]*)([^`\n]*))");
    for (const fs::path& file : files) {
        const std::string text = std::regex_replace(read_text(file), std::regex("\\\\\n"), " ");
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);)
            for (std::sregex_iterator m(line.begin(), line.end(), command), end; m != end; ++m)
                quoted[(*m)[2]].merge(flags_in((*m)[3]));
    }
    return quoted;
}

// Whether a command's help text names `flag` (as "--spp", or "-o" in "-o,--output").
bool names_flag(const std::string& help, const std::string& flag) {
    auto part_of_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; };
    for (auto at = help.find(flag); at != std::string::npos; at = help.find(flag, at + 1)) {
        const auto after = at + flag.size();
        if ((at == 0 || !part_of_name(help[at - 1])) && (after == help.size() || !part_of_name(help[after])))
            return true;
    }
    return false;
}

}  // namespace

TEST_CASE("--help lists the commands and the render options") {
    const Run top = run("--help");
    CHECK(top.status == 0);
    const std::set<std::string> listed = listed_commands(top.out);
    CHECK(joined(listed) == joined(registered_commands()));  // each command is listed
    for (const std::string& name : listed) {
        CAPTURE(name);
        CHECK(run(name + " --help").status == 0);
    }
    // Every command the book quotes is listed, and its help names every flag the
    // book quotes for it (render: --algo, --spp, --time, -o, --engine, ...).
    const auto quoted = quoted_commands();
    CHECK(quoted.count("render"));
    for (const auto& [name, flags] : quoted) {
        CAPTURE(name);
        CHECK_MESSAGE(listed.count(name), "the book quotes `edubpt " << name << "`, which --help does not list");
        const Run help = run(name + " --help");
        for (const std::string& flag : flags)
            CHECK_MESSAGE(names_flag(help.out, flag), "the book quotes `edubpt " << name << " " << flag
                                                          << "`, which `edubpt " << name << " --help` does not name");
    }
}

TEST_CASE("a bad scene file: one line file:line: field: message, exit 2, no output") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "bad-scene");
    const fs::path scene =
        SceneText::file("scenes/cornell.toml").replace("lens_radius = 5", "lens_radius = -5").write(dir / "bad.toml");
    const fs::path out = dir / "out.png";
    const Run r = run("render " + scene.string() + " --spp 1 -q -o " + out.string());
    CHECK(r.status == 2);
    CHECK(r.err_lines() == 1);
    CHECK(r.err.rfind(scene.string() + ":12: camera.lens_radius: must be >= 0", 0) == 0);
    CHECK_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename() != "out.png");

    const Run missing = run("render " + (dir / "nothing.toml").string() + " -q -o " + out.string());
    CHECK(missing.status == 2);
    CHECK(missing.err.rfind((dir / "nothing.toml").string() + ": file: cannot be read", 0) == 0);
    CHECK_FALSE(fs::exists(out));
    fs::remove_all(dir);
}

TEST_CASE("bad flags: a clear message, exit 2, no output") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "bad-flags");
    const std::string out = (dir / "out.png").string();
    for (const char* flags : {"--spp -3", "--algo nope", "--threads -1", "--time -1", "--spp many",
                                     "--no-russian-roulette", "--frobnicate", "--engine turbo", "--sampler halton"}) {
        CAPTURE(flags);
        const Run r = run("render scenes/cornell.toml -q -o " + out + " " + flags);
        CHECK(r.status == 2);
        CHECK_FALSE(r.err.empty());
        CHECK_FALSE(fs::exists(out));
    }
    const Run ext = run("render scenes/cornell.toml -q -o " + (dir / "out.jpg").string());
    CHECK(ext.status == 2);
    CHECK(ext.err.find("unknown image format") != std::string::npos);
    const Run nodir = run("render scenes/cornell.toml -q -o " + (dir / "no/such/dir/out.png").string());
    CHECK(nodir.status == 2);
    CHECK(nodir.err.find("does not exist") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("a flag's error points at the help of the command it belongs to") {
    for (const auto& [command, flag] : std::vector<std::pair<std::string, std::string>>{
             {"render", "--spp 0"}, {"converge", "--resolution 1x1"}, {"bench", "--threads -1"},
             {"inspect", "--view front"}}) {
        CAPTURE(command);
        const Run r = run(command + " scenes/cornell.toml " + flag);
        CHECK(r.status == 2);
        CHECK(r.err.find("(see edubpt " + command + " --help)\n") != std::string::npos);
        CHECK(r.err_lines() == 1);
    }
    const Run top = run("--frobnicate");
    CHECK(top.status == 2);
    CHECK(top.err.find("(see edubpt --help)\n") != std::string::npos);
}

TEST_CASE("the same seed and sample count give the same image for any thread count") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "threads");
    // A small copy of the Cornell box keeps this fast.
    SceneText::file("scenes/cornell.toml").resolution(80, 60).write(dir / "small.toml");
    const std::string base = "render " + (dir / "small.toml").string() + " --spp 4 --seed 7 -q ";
    REQUIRE(run(base + "--threads 1 -o " + (dir / "a.pfm").string()).status == 0);
    REQUIRE(run(base + "--threads 2 -o " + (dir / "b.pfm").string()).status == 0);
    REQUIRE(run(base + "--threads 5 -o " + (dir / "c.exr").string()).status == 0);
    const auto a = edubpt::read_image((dir / "a.pfm").string());
    const auto b = edubpt::read_image((dir / "b.pfm").string());
    const auto c = edubpt::read_image((dir / "c.exr").string());
    CHECK(a.width == 80);
    CHECK(a.pixels == b.pixels);
    CHECK(a.pixels == c.pixels);  // EXR holds the same 32-bit floats as PFM
    fs::remove_all(dir);
}

TEST_CASE("--engine lesson renders every algorithm with the lesson's code: the engine's image to float precision") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "engines");
    SceneText::file("scenes/cornell.toml").resolution(32, 24).write(dir / "small.toml");
    for (const char* algo : {"pt", "lt", "lt-connect", "bdpt"}) {
        CAPTURE(algo);
        const std::string base = "render " + (dir / "small.toml").string() + " --spp 2 --seed 3 --algo " + algo + " -o ";
        const Run fast = run(base + (dir / "fast.pfm").string() + " --engine fast");
        const Run lesson = run(base + (dir / "lesson.pfm").string() + " --engine lesson");
        REQUIRE(fast.status == 0);
        REQUIRE(lesson.status == 0);
        CHECK(lesson.err.find("lesson code") != std::string::npos);
        const auto a = edubpt::read_image((dir / "fast.pfm").string());
        const auto b = edubpt::read_image((dir / "lesson.pfm").string());
        REQUIRE(a.pixels.size() == b.pixels.size());
        // The two agree to 1e-9 in double (tests/test_engine.cpp); the files hold floats.
        double worst = 0, sum = 0;
        for (std::size_t i = 0; i < a.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double x = a.pixels[i][c], y = b.pixels[i][c];
                sum += x;
                if (std::max(x, y) > 0) worst = std::max(worst, std::abs(x - y) / std::max(x, y));
            }
        CHECK(sum > 0);
        CHECK(worst < 1e-6);
    }
    fs::remove_all(dir);
}

TEST_CASE("Ctrl-C stops the render and saves the image so far, never half-written") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "sigint");
    const std::string out = (dir / "partial.pfm").string();
    bool written_early = false;  // nothing is written before the end
    ProcessOptions ctrl_c;
    ctrl_c.signals = {{SIGINT, 1.5}};
    ctrl_c.while_running = [&](double seconds) { written_early = written_early || (seconds < 1.5 && fs::exists(out)); };
    const Run r = edubpt::testing::run_edubpt({"render", "scenes/cornell.toml", "--time", "60", "-q", "-o", out}, ctrl_c);
    REQUIRE(r.started);
    CHECK_FALSE(written_early);
    CHECK(r.exited);
    CHECK(r.status == 130);
    REQUIRE(fs::exists(out));
    const auto image = edubpt::read_image(out);
    CHECK(image.width == 640);
    CHECK(image.height == 480);
    double sum = 0;
    for (const auto& v : image.pixels) sum += v.y;
    CHECK(sum > 0);
    for (const auto& e : fs::directory_iterator(dir))  // no temporary file left behind
        CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("bench prints each algorithm's rate, the lesson's beside it, the per-strategy buffers' cost, the bare ray rates and the BDPT's rays per sample" * doctest::test_suite("slow")) {
    std::map<std::string, double> rate;  // first number of each line, by its first word
    bool buffers_priced = false;
    for (const std::string& line : output_lines(kEdubpt, words("bench --seconds 0.2 --algos pt,bdpt"))) {
        std::istringstream words(line);
        std::string name, second;
        if (!(words >> name >> second)) continue;
        if (name == "bare") {  // "bare rays   37.5 M rays/s ..."
            double value = 0;
            if (words >> value) rate[name + " " + second] = value;
            continue;
        }
        // "pt lesson   1.092 M paths/s   4.5 M rays/s   (... per CPU second)   fast / lesson = 1.77"
        if (second == "lesson") {
            double value = 0;
            if (words >> value) rate[name + " lesson"] = value;
            CHECK(line.find("per CPU second") != std::string::npos);
            const std::string ratio = "fast / lesson = ";
            if (const auto at = line.find(ratio); at != std::string::npos)
                rate[name + " fast/lesson"] = std::strtod(line.c_str() + at + ratio.size(), nullptr);
            continue;
        }
        // "bdpt       rays per sample: 7.82 + 14.56 shadow rays; ... take 30 % of its time: at most 4.4 M ..."
        const std::string per_sample = "rays per sample:", take = "they take ";
        if (const auto at = line.find(per_sample); name == "bdpt" && at != std::string::npos) {
            std::istringstream budget(line.substr(at + per_sample.size()));
            std::string plus;
            budget >> rate["bdpt own rays"] >> plus >> rate["bdpt shadow rays"];
            if (const auto share = line.find(take); share != std::string::npos)
                rate["bdpt ray share"] = std::strtod(line.c_str() + share + take.size(), nullptr);
            continue;
        }
        char* end = nullptr;
        const double value = std::strtod(second.c_str(), &end);
        if (end == second.c_str()) continue;  // "pt  ray rate = ...": not a rate line
        rate[name] = value;
        if (name == "bdpt+strat") buffers_priced = line.find("MiB") != std::string::npos && line.find('%') != std::string::npos;
        else CHECK(line.find("per CPU second") != std::string::npos);
    }
    // Rates, not zeros or parse failures: both algorithms render something in 0.2 s.
    CHECK(rate["pt"] > 0);
    CHECK(rate["bdpt"] > 0);
    // The lesson's code (--engines fast,lesson by default) and how much faster the engine is.
    CHECK(rate["pt lesson"] > 0);
    CHECK(rate["bdpt lesson"] > 0);
    CHECK(rate["pt fast/lesson"] > 0);
    CHECK(rate["bdpt fast/lesson"] > 0);
    CHECK(rate["bdpt+strat"] > 0);
    CHECK(buffers_priced);
    CHECK(rate["bare rays"] > 0);
    CHECK(rate["bare rays4"] > 0);
    CHECK(rate["bare shadow"] > 0);
    // Every sample casts its camera ray, and in the Cornell box most connect: both
    // kinds of rays per sample, and the share of the time they take at the bare rates.
    CHECK(rate["bdpt own rays"] >= 1);
    CHECK(rate["bdpt shadow rays"] > 0);
    CHECK(rate["bdpt ray share"] > 0);
    const Run bad = run("bench --engines fast,slow");
    CHECK(bad.status == 2);
    CHECK(bad.err.find("slow") != std::string::npos);
}

TEST_CASE("bench measures with the scene's sampler, or the one --sampler names") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "bench-sampler");
    SceneText::file("scenes/cornell.toml").resolution(16, 12).replace("[render]\n", "[render]\nsampler = \"sobol\"\n").write(dir / "sobol.toml");
    auto sampler_of = [](const std::string& args) {
        for (const std::string& line : output_lines(kEdubpt, words("bench --seconds 0.05 --algos pt --engines fast " + args)))
            if (const auto at = line.find("; sampler: "); line.rfind("scene: ", 0) == 0 && at != std::string::npos)
                return line.substr(at + 11);
        return std::string("(no sampler line)");
    };
    CHECK(sampler_of("scenes/cornell.toml") == "independent");
    CHECK(sampler_of((dir / "sobol.toml").string()) == "sobol");
    CHECK(sampler_of((dir / "sobol.toml").string() + " --sampler independent") == "independent");
    CHECK(sampler_of("scenes/cornell.toml --sampler sobol") == "sobol");
    const Run bad = run("bench scenes/cornell.toml --sampler halton");
    CHECK(bad.status == 2);
    CHECK(bad.err_lines() == 1);
    CHECK(bad.err.find("--sampler") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("bench-original times the original code and edubpt in turns and prints every ratio" * doctest::test_suite("slow")) {
    // A stand-in for the original (tests/support/original_stub): the real one is not
    // part of the project. Run from the source directory (tests/CMakeLists.txt).
    require_tools({"python3", "g++", "original"});
    ProcessOptions this_build;
    this_build.env = {{"EDUBPT_BUILD", EDUBPT_BINARY_DIR}};
    // "round 1: bdpt-lesson original 2.612 M samples/s  edubpt 1.213 M samples/s  ratio 0.46"
    const std::regex round_line(R"(^round 1: (\S+)\s+(original|lesson)\s+([\d.]+) M [a-z ]+/s\s+edubpt ([\d.]+) M [a-z ]+/s\s+ratio ([\d.]+)$)");
    // "error: bdpt equal time  original relMSE 0.178 (8 spp in 10.2 s)  edubpt relMSE 0.021 (37 spp)  ratio 0.118
    // (the median of 3 pairs, range 0.110-0.125)"
    const std::regex error_line(R"(^error: bdpt equal (samples|time)\s+original relMSE (\S+) \(\d+ spp.*?\)\s+edubpt relMSE (\S+) \((\d+) spp\)\s+ratio ([\d.]+)(?: \(the median of (\d+) pairs, range ([\d.]+)-([\d.]+)\))?$)");
    // "round 1: bdpt rays alone  7.82 + 14.56 shadow rays per sample, at the bare ray rates 24 % of the engine's
    // time: at most 7.1 M samples/s, 22.4 times the original's rate"
    const std::regex bound_line(R"(^round 1: bdpt rays alone  [\d.]+ \+ [\d.]+ shadow rays per sample, at the bare ray rates (\d+) % of the engine's time: at most ([\d.]+) M samples/s, ([\d.]+) times the original's rate$)");
    std::map<std::string, double> rate_of, original_rate_of;  // round 1's, per line
    std::optional<double> bound, bound_ratio;
    std::set<std::string> rounds, medians, errors;
    for (const std::string& line : output_lines(
             "tools/bench-original",
             words("tests/support/original_stub --rounds 1 --seconds 0.2 --spp 2 --resolution 32x24 --reference-spp 4"),
             this_build)) {
        CAPTURE(line);
        std::smatch m;
        if (std::regex_match(line, m, round_line)) {
            rounds.insert(m[1]);
            CHECK((m[2] == "lesson") == (m[1] == "lt-connect"));  // the only one the original lacks
            const double theirs = std::stod(m[3]), ours = std::stod(m[4]);
            CHECK(theirs > 0);
            CHECK(ours > 0);
            CHECK(std::abs(std::stod(m[5]) - ours / theirs) <= 0.006);  // printed with 2 decimals
            rate_of[m[1]] = ours, original_rate_of[m[1]] = theirs;
        } else if (std::regex_match(line, m, bound_line)) {
            // The rays' share of the engine's time is a share, and the rays alone allow
            // more than the engine's BDPT, with its bookkeeping, achieves.
            CHECK(std::stoi(m[1]) < 100);
            bound = std::stod(m[2]), bound_ratio = std::stod(m[3]);
        } else if (std::regex_match(line, m, error_line)) {
            errors.insert(m[1]);
            const double theirs = std::stod(m[2]), ours = std::stod(m[3]);
            CHECK(std::isfinite(theirs));
            CHECK(std::isfinite(ours));
            CHECK(std::stoi(m[4]) >= 1);
            CHECK(std::abs(std::stod(m[5]) - ours / theirs) <= 1e-3 * std::abs(ours / theirs) + 6e-4);
            // Equal time: the median of --rounds pairs, within their range.
            CHECK(m[6].matched == (m[1] == "time"));
            if (m[6].matched) {
                CHECK(std::stoi(m[6]) == 1);
                CHECK(std::stod(m[7]) <= std::stod(m[5]));
                CHECK(std::stod(m[5]) <= std::stod(m[8]));
            }
        } else if (line.find(" / original: median") != std::string::npos ||
                   line.find(" / lesson: median") != std::string::npos) {
            medians.insert(line.substr(0, line.find(' ')));
        }
    }
    const std::set<std::string> lines{"bdpt", "bdpt-lesson", "pt", "pt-lesson", "lt", "lt-lesson", "lt-connect"};
    CHECK(rounds == lines);
    CHECK(medians == lines);
    REQUIRE(bound.has_value());
    CHECK(*bound > rate_of["bdpt"]);
    CHECK(std::abs(*bound_ratio - *bound / original_rate_of["bdpt"]) <= 0.006 + 0.01 * *bound_ratio);
    CHECK(errors == std::set<std::string>{"samples", "time"});
    // Not a checkout of the original: exit status 2, and the file it looked for.
    const Run bad = run_process("tools/bench-original", {"/nonexistent"});
    CHECK(bad.status == 2);
    CHECK(bad.err.find("/nonexistent/render.h") != std::string::npos);
    // Bad options: one line, exit status 2.
    for (const char* option : {"--resolution 0x24", "--resolution 32", "--reference-spp 3", "--rounds 0"}) {
        CAPTURE(option);
        const Run wrong = run_process("tools/bench-original", words(std::string("tests/support/original_stub ") + option));
        CHECK(wrong.status == 2);
        CHECK(wrong.err_lines() == 1);
    }
}

TEST_CASE("bench-compare times two builds in turns and prints new / old per algorithm" * doctest::test_suite("slow")) {
    // Two copies of this build: the ratios are about 1, and above all numbers.
    const fs::path dir = edubpt::testing::scratch_dir("cli", "bench-compare");
    for (const char* build : {"old", "new"}) {
        fs::create_directories(dir / build);
        fs::copy_file(kEdubpt, dir / build / "edubpt");
        fs::permissions(dir / build / "edubpt", fs::perms::owner_exec, fs::perm_options::add);
    }
    const std::string old_dir = (dir / "old").string(), new_dir = (dir / "new").string();
    int rounds = 0, medians = 0;
    require_tools({"python3"});
    for (const std::string& line :
         output_lines("tools/bench-compare", {old_dir, new_dir, "--rounds", "1", "--seconds", "0.2"})) {
        // "round 1: bdpt        old 1.213 M samples/s  new 1.220 M samples/s  new / old 1.006"
        rounds += check_round_line(line, "old", "new", "new / old", 0.0006);  // printed with 3 decimals
        // "pt          new / old: median 0.991 (range 0.976-1.006, 1 round)"
        char algo[16] = {};
        double median = 0;
        if (std::sscanf(line.c_str(), "%15s new / old: median %lf", algo, &median) == 2) {
            ++medians;
            CHECK(median > 0);
        }
    }
    CHECK(rounds == 2);  // pt and bdpt
    CHECK(medians == 2);
    // Bad arguments: one line, exit status 2.
    for (const std::string& args : {old_dir + " /nonexistent", old_dir + " " + new_dir + " --rounds 0",
                                    old_dir + " " + new_dir + " --seconds x", old_dir}) {
        CAPTURE(args);
        const Run bad = run_process("tools/bench-compare", words(args));
        CHECK(bad.status == 2);
        CHECK(bad.err_lines() == 1);
    }
    CHECK(run_process("tools/bench-compare", {old_dir, "/nonexistent"}).err.find("/nonexistent/edubpt") !=
          std::string::npos);
    CHECK(run_process("tools/bench-compare", {"--help"}).status == 0);
    fs::remove_all(dir);
}

// The flags' rules (src/app/flag_rules.h), in-process: each validator on a flag of
// a CLI::App parsed as edubpt parses its command line, and the line
// report_parse_error prints for what it refuses.
namespace {

namespace fr = edubpt::flag_rules;

// What edubpt prints and returns for `e` (report_parse_error), stderr captured.
std::pair<int, std::string> reported(const CLI::App& app, const CLI::ParseError& e) {
    int status = 0;
    const std::string text = edubpt::testing::stderr_of([&] { status = edubpt::report_parse_error(app, e, "edubpt"); });
    return {status, text};
}

// "" if `rule` accepts `value` for --flag; else the line edubpt prints (exit status 2).
std::string parse_with(const CLI::Validator& rule, const std::string& value) {
    CLI::App app{"flag rules"};
    std::string text;
    app.add_option("--flag", text)->check(rule);
    std::vector<std::string> args = {value, "--flag"};  // CLI11 takes them last first
    try {
        app.parse(args);
        return "";
    } catch (const CLI::ParseError& e) {
        const auto [status, line] = reported(app, e);
        CHECK(status == 2);
        return line;
    }
}

struct RuleCase {
    std::string name;
    CLI::Validator rule;
    std::vector<std::string> accepted;                      // the edges, inside
    std::vector<std::pair<std::string, std::string>> refused;  // just beyond them: value, message
};

void check_rule(const RuleCase& c) {
    CAPTURE(c.name);
    for (const std::string& value : c.accepted) {
        CAPTURE(value);
        CHECK(parse_with(c.rule, value) == "");
    }
    for (const auto& [value, message] : c.refused) {
        CAPTURE(value);
        CHECK(parse_with(c.rule, value) == "edubpt: --flag: " + message + " (see edubpt --help)\n");
    }
}

}  // namespace

TEST_CASE("each flag rule accepts its edges and refuses just beyond them with its one line") {
    const std::string spp = "must be between 1 and 1000000000", time = "must be a number of seconds > 0 and <= 1e6";
    const std::string threads = "must be between 0 (all cores) and 1024";
    const std::string seed = "expected an integer in 0..18446744073709551615, found ";
    const std::string length = "must be in 0.." + std::to_string(edubpt::kMaxPathLengthLimit) + " (0: no limit)";
    const std::string stops = "must be a number of stops within +-64", gib = "must be a number of GiB > 0 and <= 1024";
    const std::string algos = ": expected pt, lt, lt-connect or bdpt";
    const std::string size = ": expected WIDTHxHEIGHT, each 64..8192, e.g. 800x600";
    const std::vector<RuleCase> cases = {
        {"samples_per_pixel", fr::samples_per_pixel(), {"1", "1000000000"},
         {{"0", spp}, {"1000000001", spp}, {"many", "expected a whole number, found \"many\""}}},
        {"seconds", fr::seconds(), {"1e-300", "1e6"}, {{"0", time}, {"1000000.000001", time}, {"nan", time}, {"inf", time}}},
        {"seconds(3600)", fr::seconds(3600, "3600"), {"3600"},
         {{"3600.000001", "must be a number of seconds > 0 and <= 3600"}}},
        {"threads", fr::threads(), {"0", "1024"}, {{"-1", threads}, {"1025", threads}}},
        {"seed", fr::seed(), {"0", "18446744073709551615"},
         {{"18446744073709551616", seed + "\"18446744073709551616\""}, {"-1", seed + "\"-1\""}}},
        {"max_path_length", fr::max_path_length(), {"0", std::to_string(edubpt::kMaxPathLengthLimit)},
         {{"-1", length}, {std::to_string(edubpt::kMaxPathLengthLimit + 1), length}}},
        {"exposure_stops", fr::exposure_stops(), {"-64", "64"}, {{"64.000001", stops}, {"-64.000001", stops}, {"nan", stops}}},
        {"memory_limit", fr::memory_limit(), {"1e-9", "1024"}, {{"0", gib}, {"1024.000001", gib}}},
        {"whole_number_in", fr::whole_number_in(3, 7), {"3", "7"}, {{"2", "must be in 3..7"}, {"8", "must be in 3..7"}}},
        {"strategy_max_length", fr::strategy_max_length(), {"1", "10"},
         {{"0", "must be in 1..10"}, {"11", "must be in 1..10"}}},
        {"whole_number_at_least", fr::whole_number_at_least(0), {"0", "9223372036854775807"},
         {{"-1", "must be >= 0"},  // beyond the type: refused, not clamped to 2^63 - 1
          {"9223372036854775808", "out of range: 9223372036854775808 is not in -9223372036854775808..9223372036854775807"}}},
        {"one_of", fr::one_of({"side", "top"}), {"side", "top"},
         {{"front", "front: expected side or top"}, {"Side", "Side: expected side or top"}}},
        {"engine", fr::engine(), {"fast", "lesson"}, {{"turbo", "turbo: expected fast or lesson"}}},
        {"algorithm", fr::algorithm(), {"pt", "lt", "lt-connect", "bdpt"},
         {{"x", "unknown algorithm \"x\"" + algos}, {"PT", "unknown algorithm \"PT\"" + algos}}},
        {"algorithm_list", fr::algorithm_list(), {"pt", "pt,lt,lt-connect,bdpt"},
         {{"pt,x", "unknown algorithm \"x\"" + algos}, {"pt,,bdpt", "unknown algorithm \"\"" + algos}}},
        {"bdpt_heuristic", fr::bdpt_heuristic(), {"power", "balance", "uniform"},
         {{"maximum", "maximum: the BDPT's ratio recurrence supports power, balance and uniform"},
          {"x", "unknown heuristic \"x\": expected power, balance or uniform"}}},
        {"image_size", fr::image_size(64, 8192), {"64x64", "8192x8192", "64x8192"},
         {{"63x64", "63x64" + size}, {"64x8193", "64x8193" + size}, {"8x6x", "8x6x" + size}, {"x64", "x64" + size},
          {"+64x64", "+64x64" + size}}},
        {"connection", fr::connection(), {"0,0", "3,12"},
         {{"a,b", "a,b: expected S,T, e.g. 1,2"}, {"-1,2", "-1,2: expected S,T, e.g. 1,2"},
          {"1,2,3", "1,2,3: expected S,T, e.g. 1,2"}}},
    };
    for (const RuleCase& c : cases) check_rule(c);
}

TEST_CASE("each file rule accepts what can be written or read and refuses the rest, writing nothing") {
    const fs::path dir = edubpt::testing::scratch_dir("cli", "file-rules");
    const std::string d = dir.string();
    fs::create_directories(dir / "sub.png");
    std::ofstream(dir / "file") << "x";
    std::ofstream(dir / "ref.pfm") << "PF\n1 1\n-1.0\n";
    const std::vector<RuleCase> cases = {
        {"output_image", fr::output_image(), {d + "/a.png", d + "/a.pfm", d + "/a.exr"},
         {{d + "/a.jpg", d + "/a.jpg: unknown image format \".jpg\" (use .png, .pfm or .exr)"},
          {d + "/sub.png", d + "/sub.png is a directory"},
          {d + "/none/a.png", d + "/none/a.png: directory " + d + "/none does not exist"}}},
        {"output_png", fr::output_png(), {d + "/a.png"},
         {{d + "/a.pfm", d + "/a.pfm: a drawing is a PNG (.png)"}, {d + "/sub.png", d + "/sub.png is a directory"}}},
        {"output_file", fr::output_file(), {d + "/a.csv", d + "/file"},
         {{d + "/none/a.csv", d + "/none/a.csv: directory " + d + "/none does not exist"}}},
        {"output_directory", fr::output_directory(), {d, d + "/new/deeper"},
         {{d + "/file", d + "/file exists and is not a directory"},
          {d + "/file/x", d + "/file/x: cannot be made: " + d + "/file is not a directory"}}},
        {"linear_image_input", fr::linear_image_input(), {d + "/ref.pfm"},
         {{d + "/file", d + "/file: must be .exr or .pfm"}, {d + "/none.exr", d + "/none.exr: no such file"}}},
    };
    for (const RuleCase& c : cases) check_rule(c);
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    CHECK(left == std::vector<std::string>{"file", "ref.pfm", "sub.png"});  // nothing made, nothing left
    fs::remove_all(dir);
}
