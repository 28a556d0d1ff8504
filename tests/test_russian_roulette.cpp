// Chapter "Russian roulette": the roulette estimator of the furnace is unbiased
// for every q, costs less and varies more as q falls, and a fixed maximum depth
// is biased by exactly the terms it leaves out.
#include <doctest/doctest.h>

#include <vector>

#include "russian_roulette/russian_roulette.h"

using namespace edubpt;

namespace {

constexpr long kSamples = 250000;
// The variance is finite for q > rho^2, the fourth moment (which the standard
// error of a variance needs) for q > rho^(4/3).
const std::vector<double> kQs = {0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4};

const Furnace kFurnaces[] = {{.albedo = 0.5, .emitting_fraction = 1.0, .emission = 1.0},
                             {.albedo = 0.5, .emitting_fraction = 0.1, .emission = 1.0},
                             {.albedo = 0.8, .emitting_fraction = 0.3, .emission = 2.0}};

std::vector<RouletteStatistics> run_all(const Furnace& f, const std::vector<double>& qs, std::uint64_t seed) {
    std::vector<RouletteStatistics> out;
    for (std::size_t i = 0; i < qs.size(); ++i) {
        Rng rng(seed, i);
        out.push_back(run_furnace(f, qs[i], 0, kSamples, rng));
    }
    return out;
}

}  // namespace

TEST_CASE("Russian roulette is unbiased for every q, and the variance formula holds") {
    std::uint64_t seed = 1;
    for (const Furnace& f : kFurnaces) {
        // The mean needs a finite variance (q > rho^2, with a margin); the variance
        // check needs a finite fourth moment (q > rho^(4/3): 0.40 for rho = 0.5,
        // 0.74 for rho = 0.8).
        std::vector<double> qs;
        for (double q : kQs)
            if (q > f.albedo * f.albedo + 0.1) qs.push_back(q);
        const auto stats = run_all(f, qs, seed++);
        for (std::size_t i = 0; i < qs.size(); ++i) {
            const RouletteStatistics& s = stats[i];
            INFO("rho = " << f.albedo << ", f = " << f.emitting_fraction << ", q = " << qs[i] << ": mean "
                          << s.mean << " +- " << s.standard_error << ", variance " << s.variance << " +- "
                          << s.variance_error << " (formula " << f.variance(qs[i]) << ")");
            CHECK(std::abs(s.mean - f.exact()) < 4 * s.standard_error);
            if (qs[i] > std::pow(f.albedo, 4.0 / 3.0) + 0.02)
                CHECK(std::abs(s.variance - f.variance(qs[i])) < 4 * s.variance_error);
            CHECK(std::abs(s.terms - Furnace::expected_terms(qs[i])) < 4 * s.terms_error);
        }
    }
}

TEST_CASE("as q falls, the cost falls and the variance rises") {
    std::uint64_t seed = 10;
    for (const Furnace& f : {kFurnaces[0], kFurnaces[1]}) {
        // From q = 0.9 to 0.5: between 0.95 and 0.9 the variance of the second
        // furnace changes by less than 8 of its standard errors at this sample
        // count, and below 0.5 the standard error of a variance is unreliable.
        const std::vector<double> qs(kQs.begin() + 1, kQs.end() - 1);
        const auto stats = run_all(f, qs, seed++);
        for (std::size_t i = 1; i < qs.size(); ++i) {
            const RouletteStatistics &hi = stats[i - 1], &lo = stats[i];
            INFO("f = " << f.emitting_fraction << ", q = " << qs[i - 1] << " -> " << qs[i] << ": terms "
                        << hi.terms << " -> " << lo.terms << ", variance " << hi.variance << " +- "
                        << hi.variance_error << " -> " << lo.variance << " +- " << lo.variance_error);
            CHECK(hi.terms - lo.terms > 4 * std::hypot(hi.terms_error, lo.terms_error));
            CHECK(lo.variance - hi.variance > 4 * std::hypot(hi.variance_error, lo.variance_error));
        }
    }
}

TEST_CASE("a fixed maximum depth is biased by the truncated part of the series") {
    const Furnace f = kFurnaces[1];
    for (int depth : {1, 2, 3, 5}) {
        Rng rng(20, depth);
        const RouletteStatistics s = run_furnace(f, 1.0, depth, kSamples, rng);
        const double predicted_bias = f.truncated(depth) - f.exact();  // -f Le rho^D / (1 - rho)
        INFO("D = " << depth << ": mean " << s.mean << " +- " << s.standard_error << ", predicted bias "
                    << predicted_bias);
        CHECK(s.terms == depth);
        CHECK(std::abs(s.mean - f.exact() - predicted_bias) < 4 * s.standard_error);
        // Clearly biased, so the check above could not pass by accident: at D <= 3
        // the predicted bias is over 35 standard errors (at D = 5 only about 9).
        if (depth <= 3) CHECK(std::abs(s.mean - f.exact()) > 10 * s.standard_error);
    }
    // With the whole wall emitting every term is exact, and so is the truncated sum.
    Rng rng(21);
    const Furnace full = kFurnaces[0];
    const RouletteStatistics s = run_furnace(full, 1.0, 4, 1000, rng);
    CHECK(s.variance == doctest::Approx(0).epsilon(1e-12));
    CHECK(s.mean == doctest::Approx(1 + 0.5 + 0.25 + 0.125).epsilon(1e-12));
}
