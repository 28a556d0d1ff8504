// build/chapters/mis: the lecture's worked example of balance weights, the
// variance of every combination of two techniques on the lobe-and-light set,
// and uniform weights as 1/M against 1 over the techniques that can make x.
#include <array>
#include <cmath>
#include <cstdio>

#include "mis/lobe_and_light.h"

using namespace edubpt;

namespace {

// The rough lobe with the small light, under a sky of radiance `sky` as well:
// f = lobe (light + sky). Light sampling makes only the points of the light, so
// off it only the lobe's samples see the sky. Uniform weights 1/M (M = 2) give
// those samples half their share; 1 over the techniques that can make x
// (heuristic_weight) gives them all of it.
void uniform_weights_under_a_sky() {
    const LobeAndLight s = lobe_and_light_set()[4];
    const double sky = 0.1, exact = s.exact() + sky;  // the lobe integrates to 1
    const long n = 400000;
    std::printf("\n3. Uniform weights: %s under a sky of radiance %g as well, f = lobe (light + sky);\n",
                s.name, sky);
    std::printf("   light sampling cannot make the points off the light. One sample of each technique,\n");
    std::printf("   %ld estimates per row, seed 1; ", n);
    // With 1/M the lobe's samples off the light keep half their share of the sky:
    // the expectation is I - sky (1 - P_lobe(light)) / 2.
    const double lobe_on_light = s.lobe_cdf(s.light_center + s.light_width / 2) -
                                 s.lobe_cdf(s.light_center - s.light_width / 2);
    const double expectations[] = {exact, exact - sky * (1 - lobe_on_light) / 2};
    std::printf("exact I = %.5f\n\n", exact);
    std::printf("| uniform weights | mean | std. error | expectation | z against it | z against I |\n");
    std::printf("|---|--:|--:|--:|--:|--:|\n");
    const char* names[] = {"1 / (techniques that can make x)", "1 / M, M = 2"};
    for (int row = 0; row < 2; ++row) {
        Rng rng(1, 100 + row);
        double sum = 0, sum2 = 0;
        for (long k = 0; k < n; ++k) {
            double F = 0;
            for (std::size_t i = 0; i < 2; ++i) {
                const double x = s.sample(static_cast<int>(i), rng);
                const std::array<double, 2> pdfs{s.light_pdf(x), s.lobe_pdf(x)};
                const double fx = s.lobe_pdf(x) * (s.light_pdf(x) + sky);
                const double w = row == 0 ? heuristic_weight(Heuristic::Uniform, pdfs, i) : 0.5;
                if (fx != 0) F += w * fx / pdfs[i];
            }
            sum += F, sum2 += F * F;
        }
        const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
        std::printf("| %s | %.5f | %.5f | %.5f | %.2f | %.2f |\n", names[row], mean, se, expectations[row],
                    (mean - expectations[row]) / se, (mean - exact) / se);
    }
}

}  // namespace

int main() {
    std::printf("1. The lecture's example: two techniques, two points (n_1 = n_2 = 1)\n\n");
    std::printf("| point | p1  | p2  | balance w1 | balance w2 | power w1 | power w2 | maximum w1 | maximum w2 |\n");
    std::printf("|-------|----:|----:|-----------:|-----------:|---------:|---------:|-----------:|-----------:|\n");
    const struct { const char* name; std::array<double, 2> p; } points[] = {{"X", {0.2, 0.6}}, {"Y", {0.8, 0.4}}};
    for (const auto& pt : points) {
        std::printf("| %-5s | %.1f | %.1f |", pt.name, pt.p[0], pt.p[1]);
        for (Heuristic h : {Heuristic::Balance, Heuristic::Power, Heuristic::Maximum})
            std::printf(" %10.6f | %10.6f |", heuristic_weight(h, pt.p, 0), heuristic_weight(h, pt.p, 1));
        std::printf("\n");
    }

    const long n = 400000;
    std::printf("\n2. Lobe times light: relative variance (variance / I^2) of one estimate from 2 samples,\n");
    std::printf("   %ld estimates each, seed 1. Single techniques take both samples, MIS one of each.\n\n", n);
    std::printf("| integrand                 | I          | light only | BSDF only | uniform  | balance  | power    | maximum  |\n");
    std::printf("|---------------------------|-----------:|-----------:|----------:|---------:|---------:|---------:|---------:|\n");
    std::uint64_t stream = 0;
    for (const LobeAndLight& s : lobe_and_light_set()) {
        const double I = s.exact();
        std::printf("| %-25s | %10.4g |", s.name, I);
        for (int column = 0; column < 6; ++column) {
            Rng rng(1, stream++);
            double sum = 0, sum2 = 0;
            for (long k = 0; k < n; ++k) {
                const double F = column < 2 ? single_estimate(s, column, rng)
                                            : mis_estimate(s, static_cast<Heuristic>(column - 2), rng);
                sum += F, sum2 += F * F;
            }
            const double mean = sum / n, variance = (sum2 / n - mean * mean) * n / (n - 1);
            std::printf(column < 2 ? " %9.4g |" : " %8.4g |", variance / (I * I));
        }
        std::printf("\n");
    }
    uniform_weights_under_a_sky();
    return 0;
}
