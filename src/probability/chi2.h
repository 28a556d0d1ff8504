// The one chi-square harness of the project: does a sampling routine draw
// from the density its pdf function claims? Used for every sampling routine
// (tests/test_sampling.cpp) and for the solid-angle-to-area conversion
// (tests/test_probability.cpp, chapter "probability").
//
// A test names a sampler, a pdf and a domain. The domain is cut into cells; the
// expected probability of each cell is the pdf integrated over it (numerically,
// Gauss-Legendre), the observed count is how many of n samples fall in it.
// Samples outside the domain (or a sampler that returns no sample) land in one
// extra "outside" cell, which expects whatever mass the pdf leaves outside the
// domain. Cells expecting fewer than 5 samples are pooled. The statistic
// sum (O - E)^2 / E is compared with the chi-square distribution; the test
// passes when its p-value is at least alpha', where alpha = 0.01 is shared by
// all chi-square tests of one program through Sidak's correction
// alpha' = 1 - (1 - alpha)^(1/m) (m: the number of tests in the program).
// The design follows the idea of Mitsuba 3's chi2 test (own code).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "core/vec3.h"

namespace edubpt::chi2 {

// ---------------------------------------------------------------- p-values
// Regularized upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a),
// by the method of Numerical Recipes (Press et al., 3rd ed., section 6.2): the
// series for P(a, x) when x < a + 1, otherwise the continued fraction for
// Q(a, x) evaluated with the modified Lentz algorithm.
inline double regularized_gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
    constexpr double eps = 1e-15;
    if (x < a + 1) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::abs(term) < std::abs(sum) * eps) break;
        }
        return std::max(0.0, 1.0 - sum * std::exp(log_prefactor));
    }
    constexpr double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < eps) break;
    }
    return std::exp(log_prefactor) * h;
}

// P(X >= statistic) for X chi-square distributed with `dof` degrees of freedom.
inline double chi2_survival(double statistic, double dof) {
    return regularized_gamma_q(0.5 * dof, 0.5 * statistic);
}

// ANCHOR: sidak_alpha
// Per-test significance so that m independent tests together reject a correct
// sampler with probability alpha (Sidak).
inline double sidak_alpha(double alpha, int tests) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / tests);
}
// ANCHOR_END: sidak_alpha

// ---------------------------------------------------------------- domains
// Every continuous domain is the image of the unit square (u, v) under an
// equal-area map, with `measure` the total area (or solid angle): a cell of the
// (u, v) grid has measure `measure / (cells_u * cells_v)`.

// Points (x, y, ignored z) of the rectangle [x0, x1] x [y0, y1].
struct Rectangle {
    double x0, x1, y0, y1;
    int cells_u = 40, cells_v = 40;
    std::string describe() const { return "rectangle"; }
    double measure() const { return (x1 - x0) * (y1 - y0); }
    Vec3 point(double u, double v) const { return {x0 + u * (x1 - x0), y0 + v * (y1 - y0), 0}; }
    std::optional<std::pair<double, double>> unit(const Vec3& p) const {
        const double u = (p.x - x0) / (x1 - x0), v = (p.y - y0) / (y1 - y0);
        if (!(u >= 0 && u < 1 && v >= 0 && v < 1)) return std::nullopt;
        return std::pair{u, v};
    }
};

// Points (x, y, ignored z) of the disk of `radius` around the origin; the cells
// are equal-area rings (u = r^2 / R^2) times sectors (v = phi / 2 pi).
struct Disk {
    double radius = 1;
    int cells_u = 20, cells_v = 40;
    std::string describe() const { return "disk"; }
    double measure() const { return kPi * radius * radius; }
    Vec3 point(double u, double v) const {
        const double r = radius * std::sqrt(u), phi = 2 * kPi * v;
        return {r * std::cos(phi), r * std::sin(phi), 0};
    }
    std::optional<std::pair<double, double>> unit(const Vec3& p) const {
        const double u = (p.x * p.x + p.y * p.y) / (radius * radius);
        if (!(u < 1)) return std::nullopt;
        double v = std::atan2(p.y, p.x) / (2 * kPi);
        if (v < 0) v += 1;
        return std::pair{u, std::min(v, std::nextafter(1.0, 0.0))};
    }
};

// A zone of a sphere (centre, radius) between heights z_min and z_max along
// `axis` (in units of the radius): the whole sphere is [-1, 1], the hemisphere
// of directions around +z is {origin, 1, +z, 0, 1}, a visible cap [cos a, 1].
// Cells: equal-area bands in height (Archimedes) times sectors in azimuth.
struct SphereZone {
    Vec3 center{0, 0, 0};
    double radius = 1;
    Vec3 axis{0, 0, 1};
    double z_min = -1, z_max = 1;
    int cells_u = 40, cells_v = 80;
    std::string describe() const { return "sphere zone"; }
    double measure() const { return 2 * kPi * radius * radius * (z_max - z_min); }
    Vec3 point(double u, double v) const {
        const double z = z_max - u * (z_max - z_min);
        const double s = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * v;
        return center + Frame(axis).to_world(Vec3{s * std::cos(phi), s * std::sin(phi), z}) * radius;
    }
    std::optional<std::pair<double, double>> unit(const Vec3& p) const {
        const Vec3 l = Frame(axis).to_local(p - center) / radius;
        const double u = (z_max - l.z) / (z_max - z_min);
        if (!(u >= 0 && u < 1)) return std::nullopt;
        double v = std::atan2(l.y, l.x) / (2 * kPi);
        if (v < 0) v += 1;
        return std::pair{u, std::min(v, std::nextafter(1.0, 0.0))};
    }
};
inline SphereZone unit_sphere() { return {}; }
inline SphereZone unit_hemisphere() { return {.z_min = 0, .cells_u = 20}; }

// ---------------------------------------------------------------- the test
struct Result {
    double statistic = 0;
    int dof = 0;
    double p_value = 1;
    double alpha = 0;  // the per-test significance after the Sidak correction
    bool passed = false;
    std::string message;
};

struct Settings {
    int tests_in_program = 1;  // m of the Sidak correction
    double alpha = 0.01;       // significance of the whole program
    std::size_t samples = 1000000;
};

// The statistic from observed counts and expected probabilities (the last cell
// is the "outside" cell). Cells are sorted by expected count; those expecting
// fewer than 5 are pooled together until the pool expects 5 (a remainder joins
// the last pooled cell). A sample in a cell that expects nothing fails at once.
inline Result evaluate(const std::string& name, const std::vector<double>& observed,
                       const std::vector<double>& probability, const Settings& settings) {
    Result r;
    r.alpha = sidak_alpha(settings.alpha, settings.tests_in_program);
    const double n = std::accumulate(observed.begin(), observed.end(), 0.0);
    std::vector<std::size_t> order(observed.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return probability[a] < probability[b]; });
    char buf[400];
    int cells = 0;
    double pool_o = 0, pool_e = 0, last_o = 0, last_e = 0;
    bool have_last = false;
    for (std::size_t idx : order) {
        const double e = n * probability[idx], o = observed[idx];
        if (e <= 1e-9 * n / observed.size()) {
            if (o > 0) {
                std::snprintf(buf, sizeof buf,
                              "%s: %.0f samples in cell %zu, where the pdf expects none", name.c_str(), o, idx);
                r.message = buf;
                r.statistic = INFINITY;
                r.p_value = 0;
                return r;
            }
            continue;
        }
        if (e < 5 || pool_e > 0) {
            pool_o += o;
            pool_e += e;
            if (pool_e < 5) continue;
            r.statistic += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
            last_o = pool_o, last_e = pool_e, have_last = true;
            ++cells;
            pool_o = pool_e = 0;
            continue;
        }
        r.statistic += (o - e) * (o - e) / e;
        last_o = o, last_e = e, have_last = true;
        ++cells;
    }
    if (pool_e > 0) {  // a remainder expecting < 5: merge it into the last cell
        if (have_last) {
            r.statistic -= (last_o - last_e) * (last_o - last_e) / last_e;
            last_o += pool_o, last_e += pool_e;
            r.statistic += (last_o - last_e) * (last_o - last_e) / last_e;
        } else {
            ++cells;  // a single cell: nothing to test
        }
    }
    r.dof = std::max(0, cells - 1);
    r.p_value = r.dof > 0 ? chi2_survival(r.statistic, r.dof) : 1.0;
    r.passed = r.p_value >= r.alpha;
    std::snprintf(buf, sizeof buf, "%s: chi2 = %.2f, dof = %d, p = %.4g %s alpha' = %.2g (%s)",
                  name.c_str(), r.statistic, r.dof, r.p_value, r.passed ? ">=" : "<", r.alpha,
                  r.passed ? "consistent with the pdf" : "REJECTED: samples do not follow the pdf");
    r.message = buf;
    return r;
}

// Expected probability of every cell of a continuous domain, the pdf integrated
// with a 5-point Gauss-Legendre rule in u and v on each cell; plus the outside cell.
template <class Domain, class Pdf>
std::vector<double> cell_probabilities(const Domain& domain, Pdf&& pdf) {
    static constexpr double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
    static constexpr double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                         0.4786286704993665, 0.2369268850561891};
    const int nu = domain.cells_u, nv = domain.cells_v;
    const double cell_measure = domain.measure() / (nu * nv);
    std::vector<double> p(nu * nv + 1, 0.0);
    double inside = 0;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            double sum = 0;
            for (int a = 0; a < 5; ++a)
                for (int b = 0; b < 5; ++b) {
                    const double u = (i + 0.5 + 0.5 * node[a]) / nu, v = (j + 0.5 + 0.5 * node[b]) / nv;
                    sum += weight[a] * weight[b] * pdf(domain.point(u, v));
                }
            p[i * nv + j] = 0.25 * sum * cell_measure;  // the weights sum to 2 per axis
            inside += p[i * nv + j];
        }
    p.back() = std::max(0.0, 1.0 - inside);
    return p;
}

// A continuous sampler: `sample(rng)` returns a point of the domain (Vec3 or
// std::optional<Vec3>, nullopt for "no sample"); `pdf(point)` its density with
// respect to the domain's measure (area, or solid angle for directions).
template <class Domain, class Sampler, class Pdf>
Result test_continuous(const std::string& name, const Domain& domain, Sampler&& sample, Pdf&& pdf,
                       Rng& rng, const Settings& settings) {
    const int nu = domain.cells_u, nv = domain.cells_v;
    std::vector<double> observed(nu * nv + 1, 0.0);
    for (std::size_t k = 0; k < settings.samples; ++k) {
        const std::optional<Vec3> x = sample(rng);
        const auto uv = x ? domain.unit(*x) : std::nullopt;
        if (!uv) {
            observed.back() += 1;
            continue;
        }
        const int i = std::min(nu - 1, static_cast<int>(uv->first * nu));
        const int j = std::min(nv - 1, static_cast<int>(uv->second * nv));
        observed[i * nv + j] += 1;
    }
    return evaluate(name + " (" + domain.describe() + ")", observed, cell_probabilities(domain, pdf),
                    settings);
}

// A discrete sampler: `sample(rng)` returns an outcome 0 .. outcomes-1 (anything
// else counts as outside), `probability(i)` the claimed probability of outcome i.
template <class Sampler, class Probability>
Result test_discrete(const std::string& name, int outcomes, Sampler&& sample, Probability&& probability,
                     Rng& rng, const Settings& settings) {
    std::vector<double> observed(outcomes + 1, 0.0), expected(outcomes + 1, 0.0);
    double total = 0;
    for (int i = 0; i < outcomes; ++i) total += expected[i] = probability(i);
    expected.back() = std::max(0.0, 1.0 - total);
    for (std::size_t k = 0; k < settings.samples; ++k) {
        const int i = sample(rng);
        observed[(i >= 0 && i < outcomes) ? i : outcomes] += 1;
    }
    return evaluate(name + " (discrete)", observed, expected, settings);
}

}  // namespace edubpt::chi2
