// build/chapters/mis: the lecture's worked example of balance weights, and the
// variance of every combination of two techniques on the lobe-and-light set.
#include <array>
#include <cstdio>

#include "mis/lobe_and_light.h"

using namespace edubpt;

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
    return 0;
}
