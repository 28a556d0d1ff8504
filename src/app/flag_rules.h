// The flags' rules, one each, as CLI11 validators: `edubpt render`, `converge`,
// `bench`, `inspect` and the viewer attach the same validator to the same kind of
// flag, so a rule and its message live here only. CLI11 runs a validator on the
// flag's text when the flag is given, and a failure becomes the one-line error
// "PROGRAM: --FLAG: MESSAGE (see PROGRAM --help)", exit status 2 (cli_errors.h).
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "app/cli_errors.h"
#include "core/memory_budget.h"
#include "core/render_rules.h"

namespace edubpt::flag_rules {

constexpr std::int64_t kMaxSpp = 1'000'000'000;
constexpr double kMaxSeconds = 1e6;  // 11.6 days
constexpr int kMaxThreads = 1024;
constexpr double kMaxExposureStops = 64;

// A validator for a number of type T: `problem(value)` returns "" or the message.
// Text that is not a T fails with "expected a number, found TEXT".
template <typename T, typename Problem>
CLI::Validator number_rule(const std::string& description, Problem problem) {
    return CLI::Validator(
        [problem](std::string& text) -> std::string {
            T value{};
            if (!CLI::detail::lexical_cast(text, value)) return "expected a number, found \"" + text + "\"";
            return problem(value);
        },
        description);
}

// --spp N: samples (passes) per pixel.
inline CLI::Validator samples_per_pixel() {
    return number_rule<std::int64_t>("1.." + std::to_string(kMaxSpp), [](std::int64_t n) -> std::string {
        if (n >= 1 && n <= kMaxSpp) return "";
        return "must be between 1 and " + std::to_string(kMaxSpp);
    });
}

// --time S and the like: a time to render for, at most `max_seconds` (written
// `max_text` in the message: "1e6", "3600").
inline CLI::Validator seconds(double max_seconds = kMaxSeconds, const std::string& max_text = "1e6") {
    const std::string message = "must be a number of seconds > 0 and <= " + max_text;
    return number_rule<double>("SECONDS", [max_seconds, message](double s) -> std::string {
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
        "SEED");
}

// --max-path-length K: the rule of render_rules.h, which scene files obey too.
inline CLI::Validator max_path_length() {
    return number_rule<long long>("0.." + std::to_string(kMaxPathLengthLimit),
                                  [](long long k) { return max_path_length_problem(k); });
}

// --exposure STOPS.
inline CLI::Validator exposure_stops() {
    return number_rule<double>("STOPS", [](double stops) -> std::string {
        return std::abs(stops) <= kMaxExposureStops ? "" : "must be a number of stops within +-64";
    });
}

// --memory-limit GIB: the rule of memory_budget.h.
inline CLI::Validator memory_limit() {
    return number_rule<double>("GIB", [](double gib) -> std::string {
        try {
            check_memory_limit_flag(gib);
            return "";
        } catch (const InputError& e) {
            return e.message();
        }
    });
}

// A whole number in lo..hi, for the flags with a range of their own.
inline CLI::Validator whole_number_in(long long lo, long long hi) {
    return number_rule<long long>(std::to_string(lo) + ".." + std::to_string(hi), [lo, hi](long long n) {
        return n >= lo && n <= hi ? std::string() : "must be in " + std::to_string(lo) + ".." + std::to_string(hi);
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

}  // namespace edubpt::flag_rules
