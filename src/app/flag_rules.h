// The flags' rules, one each, as CLI11 validators: `edubpt render`, `converge`,
// `bench`, `inspect` and the viewer attach the same validator to the same kind of
// flag, so a rule and its message live here only. CLI11 runs a validator on the
// flag's text when the flag is given, and a failure becomes the one-line error
// "PROGRAM: --FLAG: MESSAGE (see PROGRAM --help)", exit status 2 (cli_errors.h).
#pragma once
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>
#include <type_traits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/algorithms.h"
#include "app/cli_errors.h"
#include "core/image.h"
#include "core/memory_budget.h"
#include "core/render_rules.h"
#include "mis/mis.h"

namespace edubpt::flag_rules {

constexpr std::int64_t kMaxSpp = 1'000'000'000;
constexpr double kMaxSeconds = 1e6;  // 11.6 days
constexpr int kMaxThreads = 1024;
constexpr double kMaxExposureStops = 64;

// Per-strategy images for path lengths 1 .. this at most: 3 files per strategy, and
// 44 bytes per pixel and slot (10: 229 files, 85 slots, 1.1 GiB at 640x480).
constexpr int kMaxStrategyLength = 10;

// ---- How a rule becomes a validator

// A validator for a number of type T: `problem(value)` returns "" or the message.
// Text that is not a T fails with "expected a number, found TEXT".
// A whole number beyond T's range is refused ("out of range"), never clamped.
template <typename T, typename Problem>
CLI::Validator number_rule(const std::string& description, Problem problem) {
    return CLI::Validator(
        [problem](std::string& text) -> std::string {
            T value{};
            if constexpr (std::is_integral_v<T>) {
                const char* end = text.data() + text.size();
                const auto [ptr, ec] = std::from_chars(text.data(), end, value);
                if (ec == std::errc::result_out_of_range && ptr == end)
                    return "out of range: " + text + " is not in " + std::to_string(std::numeric_limits<T>::min()) +
                           ".." + std::to_string(std::numeric_limits<T>::max());
                if (ec != std::errc() || ptr != end) return "expected a whole number, found \"" + text + "\"";
            } else if (!CLI::detail::lexical_cast(text, value)) {
                return "expected a number, found \"" + text + "\"";
            }
            return problem(value);
        },
        description);
}

// A validator from a check that throws: `check(text)` throws InputError(flag, ...)
// as the checks of core/image.h do, or std::invalid_argument as the parsers of
// convergence.h do; the validator gives the message (without the flag).
template <typename Check>
CLI::Validator rule_from(const std::string& description, Check check) {
    return CLI::Validator(
        [check](std::string& text) -> std::string {
            try {
                check(text);
                return "";
            } catch (const InputError& e) {
                return e.message();
            } catch (const std::invalid_argument& e) {
                return e.what();
            }
        },
        description);
}

// ---- Numbers in a range

// A whole number in lo..hi, for the flags with a range of their own.
inline CLI::Validator whole_number_in(long long lo, long long hi) {
    return number_rule<long long>(std::to_string(lo) + ".." + std::to_string(hi), [lo, hi](long long n) {
        return n >= lo && n <= hi ? std::string() : "must be in " + std::to_string(lo) + ".." + std::to_string(hi);
    });
}

// A whole number of lo or more, for counts without a bound of their own (--sample).
inline CLI::Validator whole_number_at_least(long long lo) {
    return number_rule<long long>(std::to_string(lo) + "..", [lo](long long n) {
        return n >= lo ? std::string() : "must be >= " + std::to_string(lo);
    });
}

// A number in [lo, hi], for the flags of a real number with a range of their own
// (NaN is outside every range): "must be in [LO, HI], found VALUE", numbers as %g.
inline CLI::Validator number_in(double lo, double hi) {
    std::ostringstream range;
    range << "[" << lo << ", " << hi << "]";
    return number_rule<double>(range.str(), [lo, hi, text = range.str()](double v) -> std::string {
        if (v >= lo && v <= hi) return "";
        std::ostringstream found;
        found << v;
        return "must be in " + text + ", found " + found.str();
    });
}

// ---- The render's numbers

// --spp N: samples (passes) per pixel.
inline CLI::Validator samples_per_pixel() {
    return number_rule<std::int64_t>("1.." + std::to_string(kMaxSpp), [](std::int64_t n) -> std::string {
        if (n >= 1 && n <= kMaxSpp) return "";
        return "must be between 1 and " + std::to_string(kMaxSpp);
    });
}

// --spp N where 0 leaves the budget to something else (`zero_means`: "use --time").
inline CLI::Validator samples_per_pixel_or_zero(const std::string& zero_means) {
    return number_rule<std::int64_t>("0.." + std::to_string(kMaxSpp), [zero_means](std::int64_t n) -> std::string {
        if (n >= 0 && n <= kMaxSpp) return "";
        return "must be between 0 (" + zero_means + ") and " + std::to_string(kMaxSpp);
    });
}

// --time S and the like: a time to render for, at most `max_seconds` (written
// `max_text` in the message: "1e6", "3600").
inline CLI::Validator seconds(double max_seconds = kMaxSeconds, const std::string& max_text = "1e6") {
    const std::string message = "must be a number of seconds > 0 and <= " + max_text;
    return number_rule<double>("(0," + max_text + "]", [max_seconds, message](double s) -> std::string {
        return s > 0 && s <= max_seconds ? "" : message;
    });
}

// --threads N: 0 means every core.
inline CLI::Validator threads() {
    return number_rule<long long>("0.." + std::to_string(kMaxThreads), [](long long n) -> std::string {
        if (n >= 0 && n <= kMaxThreads) return "";
        return "must be between 0 (all cores) and " + std::to_string(kMaxThreads);
    });
}

// --seed N: all of the unsigned 64-bit range, written in digits.
inline CLI::Validator seed() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            try {
                parse_seed("", text);
                return "";
            } catch (const InputError& e) {
                return e.message();
            }
        },
        "0..2^64-1");
}

// --max-path-length K: the rule of render_rules.h, which scene files obey too.
inline CLI::Validator max_path_length() {
    return number_rule<long long>("0.." + std::to_string(kMaxPathLengthLimit),
                                  [](long long k) { return max_path_length_problem(k); });
}

// --strategy-max-length K: path lengths 1..K get their own images or buffers.
inline CLI::Validator strategy_max_length() { return whole_number_in(1, kMaxStrategyLength); }

// --exposure STOPS.
inline CLI::Validator exposure_stops() {
    return number_rule<double>("-64..64", [](double stops) -> std::string {
        return std::abs(stops) <= kMaxExposureStops ? "" : "must be a number of stops within +-64";
    });
}

// --memory-limit GIB: the rule of memory_budget.h.
inline CLI::Validator memory_limit() {
    return number_rule<double>("(0," + std::to_string(int(kMaxMemoryLimitGiB)) + "]",
                               [](double gib) { return memory_limit_problem(gib); });
}

// ---- Names

// "a, b or c" (`last` "or"), "a, b and c" (`last` "and").
inline std::string listed(const std::vector<std::string>& words, const std::string& last = "or") {
    std::string list;
    for (std::size_t i = 0; i < words.size(); ++i)
        list += (i == 0 ? "" : i + 1 == words.size() ? " " + last + " " : ", ") + words[i];
    return list;
}

// "{a,b,c}", as CLI11 writes its own sets in --help.
inline std::string word_set(const std::vector<std::string>& words) {
    std::string set;
    for (const auto& w : words) set += (set.empty() ? "" : ",") + w;
    return "{" + set + "}";
}

// One of a few words (--view side|top): "front: expected side or top".
inline CLI::Validator one_of(const std::vector<std::string>& words) {
    return CLI::Validator(
        [words](std::string& text) -> std::string {
            if (std::find(words.begin(), words.end(), text) != words.end()) return "";
            return text + ": expected " + listed(words);
        },
        word_set(words));
}

// --engine: the engine's code or the lesson's (core/render_loop.h).
inline CLI::Validator engine() { return one_of({code_path_name(CodePath::Engine), code_path_name(CodePath::Lesson)}); }

// --sampler: independent numbers or the stratified sobol sampler (core/rng.h).
inline CLI::Validator sampler() {
    return one_of({sampler_name(Sampler::Independent), sampler_name(Sampler::Sobol)});
}
// The flags' help text for --sampler.
inline const char* kSamplerHelp =
    "random numbers: independent (the lecture's) or sobol (stratified over each pixel's passes: "
    "a scrambled (0,2)-sequence per pair of dimensions) [default: the scene's render.sampler, else independent]";

// The names of the registry's algorithms (app/algorithms.h).
inline std::vector<std::string> algorithm_names() {
    std::vector<std::string> names;
    for (const auto& a : algorithms()) names.push_back(a.name);
    return names;
}

// "" if `name` is an algorithm of the registry, else the message.
inline std::string algorithm_problem(const std::string& name) {
    if (find_algorithm(name)) return "";
    return "unknown algorithm \"" + name + "\": expected " + listed(algorithm_names());
}

// --algo NAME: an algorithm of the registry.
inline CLI::Validator algorithm() {
    return CLI::Validator([](std::string& name) { return algorithm_problem(name); }, word_set(algorithm_names()));
}

// --algos A,B: algorithms of the registry, separated by commas. No description in
// --help: the flag's default lists them all.
inline CLI::Validator algorithm_list() {
    return CLI::Validator(
        [](std::string& list) -> std::string {
            std::stringstream names(list);
            for (std::string name; std::getline(names, name, ',');)
                if (std::string problem = algorithm_problem(name); !problem.empty()) return problem;
            return "";
        },
        "");
}

// "" if `text` names a heuristic of mis/mis.h that the BDPT's ratio recurrence
// supports (all but the maximum), else the message.
inline std::string bdpt_heuristic_problem(const std::string& text) {
    std::vector<std::string> names;
    for (Heuristic h : kBdptHeuristics) names.push_back(heuristic_name(h));
    try {
        if (parse_heuristic(text) != Heuristic::Maximum) return "";
        return text + ": the BDPT's ratio recurrence supports " + listed(names, "and");
    } catch (const std::invalid_argument&) {
        return "unknown heuristic \"" + text + "\": expected " + listed(names);
    }
}

// --heuristic NAME for the BDPT.
inline CLI::Validator bdpt_heuristic() {
    std::vector<std::string> names;
    for (Heuristic h : kBdptHeuristics) names.push_back(heuristic_name(h));
    return CLI::Validator([](std::string& text) { return bdpt_heuristic_problem(text); }, word_set(names));
}

// --lens-radius R: the rule of render_rules.h, which scene files obey too.
inline CLI::Validator lens_radius() {
    return number_rule<double>("0 or [1e-06, 1e+09]", [](double r) { return lens_radius_problem(r); });
}

// ---- Pairs of numbers

// "800x600" (sep 'x') or "1,2" (sep ','): two whole numbers of at most 9 digits,
// with nothing before, between or after them; nullopt for anything else.
inline std::optional<std::pair<int, int>> parse_whole_pair(const std::string& text, char sep) {
    const auto at = text.find(sep);
    auto digits = [](const std::string& d) {
        return !d.empty() && d.size() <= 9 && d.find_first_not_of("0123456789") == std::string::npos;
    };
    if (at == std::string::npos || !digits(text.substr(0, at)) || !digits(text.substr(at + 1))) return std::nullopt;
    return std::make_pair(std::stoi(text.substr(0, at)), std::stoi(text.substr(at + 1)));
}

// "" if `text` is WIDTHxHEIGHT with each side in lo..hi, else the message.
inline std::string image_size_problem(const std::string& text, int lo, int hi, const std::string& example) {
    const auto size = parse_whole_pair(text, 'x');
    if (size && size->first >= lo && size->first <= hi && size->second >= lo && size->second <= hi) return "";
    return text + ": expected WIDTHxHEIGHT, each " + std::to_string(lo) + ".." + std::to_string(hi) + ", e.g. " +
           example;
}

// WIDTHxHEIGHT, each side in lo..hi (--side-size, --resolution).
inline CLI::Validator image_size(int lo, int hi, const std::string& example = "800x600") {
    return CLI::Validator(
        [lo, hi, example](std::string& text) { return image_size_problem(text, lo, hi, example); }, "WxH");
}

// S,T: a BDPT connection, s light vertices and t eye vertices (--select).
inline CLI::Validator connection() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            return parse_whole_pair(text, ',') ? "" : text + ": expected S,T, e.g. 1,2";
        },
        "S,T");
}

// ---- Files

// An image to write: .png, .pfm or .exr, in a directory that takes a new file.
inline CLI::Validator output_image() {
    return rule_from("IMAGE", [](const std::string& path) { check_output_file("", path); });
}

// A PNG to write: `what` names it in the message ("a drawing", "a screenshot").
inline CLI::Validator output_png(const std::string& what = "a drawing") {
    return rule_from("PNG", [what](const std::string& path) {
        std::string ext = std::filesystem::path(path).extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        if (ext != ".png")
            throw InputError("", path + ": " + what + " is a PNG (.png)");
        check_writable_file("", path);
    });
}

// Any file to write (CSV, JSON), whatever its extension.
inline CLI::Validator output_file() {
    return rule_from("FILE", [](const std::string& path) { check_writable_file("", path); });
}

// A directory to write into: it exists and takes new files, or can be made.
inline CLI::Validator output_directory() {
    return rule_from("DIR", [](const std::string& dir) { check_creatable_directory("", dir); });
}

// A linear image to read (a reference, a background): an .exr or .pfm file that exists.
inline CLI::Validator linear_image_input() {
    return rule_from("EXR|PFM", [](const std::string& path) {
        const auto ext = std::filesystem::path(path).extension();
        if (ext != ".exr" && ext != ".pfm") throw InputError("", path + ": must be .exr or .pfm");
        if (const std::string problem = input_file_problem(path); !problem.empty()) throw InputError("", problem);
    });
}

}  // namespace edubpt::flag_rules
