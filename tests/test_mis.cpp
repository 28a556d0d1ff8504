// Chapter "MIS": the lecture's worked example, the two conditions for an
// unbiased combination, and the variance of the heuristics on the
// lobe-and-light set.
#include <doctest/doctest.h>

#include <array>
#include <vector>

#include "mis/lobe_and_light.h"

using namespace edubpt;

namespace {

constexpr Heuristic kAll[] = {Heuristic::Uniform, Heuristic::Balance, Heuristic::Power, Heuristic::Maximum};

struct Moments {
    double sum = 0, sum2 = 0;
    long n = 0;
    void add(double v) { sum += v, sum2 += v * v, ++n; }
    double mean() const { return sum / n; }
    double variance() const { return (sum2 / n - mean() * mean()) * n / (n - 1); }
    double standard_error() const { return std::sqrt(variance() / n); }
};

// The exact variance of one two-sample estimate (column 0, 1: light or BSDF
// sampling alone; 2..5: one sample of each, weighted by kAll[column - 2]), by a
// midpoint rule over the support. The tolerance of the unbiasedness check comes
// from it rather than from the sample variance: where a technique meets the
// integrand only rarely (a few hits in the whole run), the sample variance says
// little about the error of the mean.
double exact_variance(const LobeAndLight& s, int column) {
    const double a = std::min(s.light_center - s.light_width / 2, -s.lobe_half_width);
    const double b = std::max(s.light_center + s.light_width / 2, s.lobe_half_width);
    const int cells = 400000;
    const double dx = (b - a) / cells;
    double second[2] = {0, 0}, first[2] = {0, 0};  // per technique: E[(w f/p)^2] and E[w f/p]
    for (int k = 0; k < cells; ++k) {
        const double x = a + (k + 0.5) * dx, fx = s.f(x);
        if (fx == 0) continue;
        const std::array<double, 2> p{s.light_pdf(x), s.lobe_pdf(x)};
        for (std::size_t i = 0; i < 2; ++i) {
            if (!(p[i] > 0)) continue;
            const double w = column < 2 ? (column == static_cast<int>(i) ? 1.0 : 0.0)
                                        : heuristic_weight(kAll[column - 2], p, i);
            second[i] += w * w * fx * fx / p[i] * dx;
            first[i] += w * fx * dx;
        }
    }
    if (column < 2) return (second[column] - first[column] * first[column]) / 2;  // mean of 2 samples
    return second[0] - first[0] * first[0] + second[1] - first[1] * first[1];
}

}  // namespace

TEST_CASE("the lecture's example: balance weights 0.25, 0.75, 2/3, 1/3") {
    const std::array<double, 2> X{0.2, 0.6}, Y{0.8, 0.4};  // p1, p2 at the points X and Y
    CHECK(heuristic_weight(Heuristic::Balance, X, 0) == doctest::Approx(0.25).epsilon(1e-15));
    CHECK(heuristic_weight(Heuristic::Balance, X, 1) == doctest::Approx(0.75).epsilon(1e-15));
    CHECK(heuristic_weight(Heuristic::Balance, Y, 0) == doctest::Approx(2.0 / 3).epsilon(1e-15));
    CHECK(heuristic_weight(Heuristic::Balance, Y, 1) == doctest::Approx(1.0 / 3).epsilon(1e-15));
    // The power heuristic (beta = 2) sharpens them: 0.04/0.40 and 0.64/0.80.
    CHECK(heuristic_weight(Heuristic::Power, X, 0) == doctest::Approx(0.1).epsilon(1e-15));
    CHECK(heuristic_weight(Heuristic::Power, Y, 0) == doctest::Approx(0.8).epsilon(1e-15));
    // The ratio form the BDPT uses gives the same weights: w_i = 1 / sum_k term(p_k / p_i).
    for (const auto& p : {X, Y})
        for (Heuristic h : {Heuristic::Uniform, Heuristic::Balance, Heuristic::Power})
            for (std::size_t i = 0; i < 2; ++i) {
                const double sum = heuristic_term(h, p[0] / p[i]) + heuristic_term(h, p[1] / p[i]);
                CHECK(1 / sum == doctest::Approx(heuristic_weight(h, p, i)).epsilon(1e-15));
            }
}

TEST_CASE("weights sum to 1 where f is not zero, and vanish where their pdf does") {
    int nonzero = 0, light_zero = 0, lobe_zero = 0;
    for (const LobeAndLight& s : lobe_and_light_set()) {
        for (int k = 0; k <= 30000; ++k) {
            const double x = -1.5 + 3.0 * k / 30000;
            const std::array<double, 2> p{s.light_pdf(x), s.lobe_pdf(x)};
            for (Heuristic h : kAll) {
                const double w0 = heuristic_weight(h, p, 0), w1 = heuristic_weight(h, p, 1);
                if (s.f(x) != 0) CHECK(w0 + w1 == doctest::Approx(1.0).epsilon(1e-14));
                if (p[0] == 0) CHECK(w0 == 0);
                if (p[1] == 0) CHECK(w1 == 0);
            }
            nonzero += s.f(x) != 0;
            light_zero += p[0] == 0 && p[1] > 0;
            lobe_zero += p[1] == 0 && p[0] > 0;
        }
    }
    // The grids meet all three cases, or the checks above test nothing.
    CHECK(nonzero > 1000);
    CHECK(light_zero > 1000);
    CHECK(lobe_zero > 1000);
}

TEST_CASE("every combination is unbiased; balance and power beat the worse technique widely") {
    const long n = 200000;
    std::uint64_t stream = 0;
    for (const LobeAndLight& s : lobe_and_light_set()) {
        const double I = s.exact();
        std::vector<Moments> m(6);  // light, BSDF, uniform, balance, power, maximum
        for (int column = 0; column < 6; ++column) {
            Rng rng(7, stream++);
            for (long k = 0; k < n; ++k)
                m[column].add(column < 2 ? single_estimate(s, column, rng)
                                         : mis_estimate(s, kAll[column - 2], rng));
        }
        const char* names[6] = {"light", "BSDF", "uniform", "balance", "power", "maximum"};
        for (int column = 0; column < 6; ++column) {
            const double standard_error = std::sqrt(exact_variance(s, column) / n);
            INFO(std::string(s.name) << ", " << std::string(names[column]) << ": " << m[column].mean() << " +- "
                                     << standard_error << " vs exact " << I);
            CHECK(std::abs(m[column].mean() - I) < 4 * standard_error);
        }
        // The quadrature agrees with the measured variance where the estimator has
        // no rare events (the MIS combinations other than uniform weights).
        for (int column = 3; column < 6; ++column) {
            INFO(std::string(s.name) << ", " << std::string(names[column]) << ": variance "
                                     << m[column].variance() << ", exact " << exact_variance(s, column));
            CHECK(m[column].variance() == doctest::Approx(exact_variance(s, column)).epsilon(0.1));
        }
        const double better = std::min(m[0].variance(), m[1].variance());
        const double worse = std::max(m[0].variance(), m[1].variance());
        for (int column : {3, 4}) {
            INFO(std::string(s.name) << ", " << std::string(names[column]) << ": variance " << m[column].variance() << ", techniques "
                        << m[0].variance() << " and " << m[1].variance());
            CHECK(m[column].variance() * 5 < worse);   // a wide margin
            CHECK(m[column].variance() < 4 * better);  // a small factor (about 2: half the good samples)
        }
    }
}

TEST_CASE("the exact integral of the set agrees with a quadrature of f") {
    // Midpoint rule on a fine grid, as an independent check of lobe_cdf.
    for (const LobeAndLight& s : lobe_and_light_set()) {
        const int cells = 2000000;
        const double a = s.light_center - s.light_width / 2, b = s.light_center + s.light_width / 2;
        double sum = 0;
        for (int k = 0; k < cells; ++k) sum += s.f(a + (b - a) * (k + 0.5) / cells);
        INFO(std::string(s.name));
        CHECK(sum * (b - a) / cells == doctest::Approx(s.exact()).epsilon(1e-6));
    }
}
