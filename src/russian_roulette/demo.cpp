// build/chapters/russian_roulette: the furnace estimated with Russian roulette
// for several continuation probabilities q, and with a fixed maximum depth.
#include <cstdio>

#include "russian_roulette/russian_roulette.h"

using namespace edubpt;

int main() {
    const long n = 1000000;
    const double qs[] = {0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3};
    const Furnace furnaces[] = {{.albedo = 0.5, .emitting_fraction = 1.0, .emission = 1.0},
                                {.albedo = 0.5, .emitting_fraction = 0.1, .emission = 1.0}};
    std::printf("Russian roulette in a furnace: %ld estimates per row, seed 1\n", n);
    int stream = 0;
    for (const Furnace& f : furnaces) {
        std::printf("\nalbedo rho = %.2f, emitting fraction f = %.2f, Le = %.1f: exact L = f Le/(1-rho) = %.6f\n",
                    f.albedo, f.emitting_fraction, f.emission, f.exact());
        std::printf("|    q | mean     | std. error | variance | predicted | terms  | 1/(1-q) | efficiency |\n");
        std::printf("|-----:|---------:|-----------:|---------:|----------:|-------:|--------:|-----------:|\n");
        for (double q : qs) {
            Rng rng(1, stream++);
            const RouletteStatistics s = run_furnace(f, q, 0, n, rng);
            std::printf("| %.2f | %.6f | %10.6f | %8.5f | %9.5f | %6.3f | %7.3f | %10.3f |\n", q, s.mean,
                        s.standard_error, s.variance, f.variance(q), s.terms, Furnace::expected_terms(q),
                        s.efficiency());
        }
    }
    const Furnace& f = furnaces[1];
    std::printf("\nFixed maximum depth instead (q = 1, stop after D terms), f = %.2f: exact L = %.6f\n",
                f.emitting_fraction, f.exact());
    std::printf("|  D | mean     | std. error | truncated sum | predicted bias | measured bias |\n");
    std::printf("|---:|---------:|-----------:|--------------:|---------------:|--------------:|\n");
    for (int depth : {1, 2, 3, 5, 10}) {
        Rng rng(1, stream++);
        const RouletteStatistics s = run_furnace(f, 1.0, depth, n, rng);
        std::printf("| %2d | %.6f | %10.6f | %13.6f | %14.6f | %13.6f |\n", depth, s.mean, s.standard_error,
                    f.truncated(depth), f.truncated(depth) - f.exact(), s.mean - f.exact());
    }
    return 0;
}
