// build/chapters/probability: one distribution in two measures, the density of
// hit points over area (chi-square), and the solid angle of a sphere two ways.
#include <cstdio>

#include "probability/probability.h"
#include "probability/chi2.h"

using namespace edubpt;

namespace {

constexpr long n = 1000000;  // samples per distribution, and per test

// Section 1: one integral over directions, estimated in the right measure and in the wrong one.
void measures_table() {
    std::printf("1. One integral, I = integral of (1 + w_z) |cos theta| dsigma over S^2 = 2 pi = %.6f\n", kSkyIntegral);
    std::printf("   %ld directions per distribution, seed 1\n\n", n);
    std::printf("| distribution     | estimator                        | mean      | std. error | it estimates |\n");
    std::printf("|------------------|----------------------------------|----------:|-----------:|-------------:|\n");
    std::uint64_t stream = 0;
    for (const DirectionDistribution* d : {&kUniformSphere, &kTwoSidedCosine}) {
        Rng rng(1, stream++);
        double s[4] = {}, s2[4] = {};
        for (long i = 0; i < n; ++i) {
            const MeasureEstimates e = estimate_measures(*d, d->sample(rng));
            const double v[4] = {e.solid_angle, e.projected, e.mixed_a, e.mixed_b};
            for (int k = 0; k < 4; ++k) s[k] += v[k], s2[k] += v[k] * v[k];
        }
        const char* label[4] = {"L |cos| / p_sigma      (right)", "L / p_sigma_perp       (right)",
                                "L / p_sigma            (mixed)", "L |cos| / p_sigma_perp (mixed)"};
        const double target[4] = {kSkyIntegral, kSkyIntegral, kSkyIntegralNoCosine, kSkyIntegralCosSquared};
        for (int k = 0; k < 4; ++k) {
            const double mean = s[k] / n, se = std::sqrt((s2[k] / n - mean * mean) / (n - 1));
            std::printf("| %-16s | %s | %9.6f | %10.6f | %12.6f |\n", d->name, label[k], mean, se, target[k]);
        }
    }
}

// Section 2: the density of hit points over area, tested against histograms.
void area_density_tests() {

    std::printf("\n2. Hit points of cosine-weighted directions, histogrammed over area against\n");
    std::printf("   p_A = p_sigma |cos theta_y| / r^2 (chi-square, %ld samples, alpha = 0.01 for the 4 tests)\n\n", n);
    const chi2::Settings settings{.tests_in_program = 4, .alpha = 0.01, .samples = static_cast<std::size_t>(n)};
    const DirectionsToSurface plane = plane_setup(), toward_sphere = sphere_setup();
    const Sphere ball = sphere_target();
    const Vec3 up{0, 0, 1};
    const chi2::Rectangle square{.x0 = -3, .x1 = 3, .y0 = -3, .y1 = 3, .cells_u = 60, .cells_v = 60};
    const double d = length(ball.center - toward_sphere.x);
    const chi2::SphereZone cap{.center = ball.center, .radius = ball.radius,
                               .axis = (toward_sphere.x - ball.center) / d, .z_min = ball.radius / d,
                               .z_max = 1, .cells_u = 40, .cells_v = 80};
    auto plane_hits = [&](Rng& g) { return trace_to_plane(plane.x, plane.sample_direction(g)); };
    auto sphere_hits = [&](Rng& g) { return trace_to_sphere(ball, toward_sphere.x, toward_sphere.sample_direction(g)); };
    auto ball_normal = [&](const Vec3& y) { return (y - ball.center) / ball.radius; };
    std::printf("| target | density tested                 |   chi2   |  dof | p-value  | verdict  |\n");
    std::printf("|--------|--------------------------------|---------:|-----:|---------:|----------|\n");
    auto row = [](const char* target, const char* density, const chi2::Result& r) {
        std::printf("| %-6s | %-30s | %8.1f | %4d | %8.3g | %-8s |\n", target, density, r.statistic, r.dof,
                    r.p_value, r.passed ? "accepted" : "rejected");
    };
    Rng rng(1, 2);  // after section 1's streams 0 and 1
    row("plane", "p_sigma |cos theta_y| / r^2",
        chi2::test_continuous("plane", square, plane_hits, [&](const Vec3& y) { return plane.pdf_a(y, up); }, rng, settings));
    row("plane", "p_sigma / r^2 (no cosine)",
        chi2::test_continuous("plane", square, plane_hits,
                              [&](const Vec3& y) { return plane.pdf_w(normalize(y - plane.x)) / length_squared(y - plane.x); },
                              rng, settings));
    row("sphere", "p_sigma |cos theta_y| / r^2",
        chi2::test_continuous("sphere", cap, sphere_hits, [&](const Vec3& y) { return toward_sphere.pdf_a(y, ball_normal(y)); },
                              rng, settings));
    row("sphere", "p_sigma / r^2 (no cosine)",
        chi2::test_continuous("sphere", cap, sphere_hits,
                              [&](const Vec3& y) {
                                  return toward_sphere.pdf_w(normalize(y - toward_sphere.x)) / length_squared(y - toward_sphere.x);
                              },
                              rng, settings));
}

// Section 3: the solid angle of a sphere, by an area integral and exactly.
void solid_angle_table() {
    std::printf("\n3. Solid angle of a sphere of radius 1 seen from distance d (area integral: 2000 x 100 cells)\n\n");
    std::printf("|     d | integral of |cos|/r^2 dA | 2 pi (1 - cos alpha) | difference |\n");
    std::printf("|------:|-------------------------:|---------------------:|-----------:|\n");
    for (double dist : {1.05, 1.5, 2.0, 5.0, 20.0}) {
        const Vec3 x{0, 0, 0}, c{0, 0, dist};
        const double by_area = sphere_solid_angle_by_area(x, c, 1.0, 2000, 100), exact = sphere_solid_angle(x, c, 1.0);
        std::printf("| %5.2f | %24.8f | %20.8f | %10.2e |\n", dist, by_area, exact, by_area - exact);
    }
}

}  // namespace

int main() {
    measures_table();
    area_density_tests();
    solid_angle_table();
    return 0;
}
