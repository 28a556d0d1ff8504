// Chapter "probability": one distribution in two measures, the solid-angle to
// area conversion (chi-square), the solid angle of a sphere, the geometry factor.
#include <doctest/doctest.h>

#include "core/scene_file.h"
#include "probability/probability.h"
#include "probability/chi2.h"

using namespace edubpt;

namespace {

constexpr int kChi2Tests = 4;  // plane and sphere, each right and with the cosine left out
chi2::Settings settings() { return {.tests_in_program = kChi2Tests, .alpha = 0.01, .samples = 1000000}; }

struct Moments {
    double sum = 0, sum2 = 0;
    long n = 0;
    void add(double v) { sum += v, sum2 += v * v, ++n; }
    double mean() const { return sum / n; }
    double standard_error() const { return std::sqrt((sum2 / n - mean() * mean()) / (n - 1)); }
};

}  // namespace

TEST_CASE("one distribution, two measures: each pdf in its own measure gives the integral") {
    for (const DirectionDistribution* d : {&kUniformSphere, &kTwoSidedCosine}) {
        Rng rng(1);
        Moments solid, proj, mixed_a, mixed_b;
        for (int i = 0; i < 400000; ++i) {
            const Vec3 w = d->sample(rng);
            // The same direction, the same distribution: p_sigma_perp |cos| = p_sigma.
            REQUIRE(d->pdf_proj(w) * std::abs(w.z) == doctest::Approx(d->pdf_w(w)).epsilon(1e-14));
            const MeasureEstimates e = estimate_measures(*d, w);
            solid.add(e.solid_angle), proj.add(e.projected), mixed_a.add(e.mixed_a), mixed_b.add(e.mixed_b);
        }
        INFO(d->name << ": " << solid.mean() << " +- " << solid.standard_error() << ", " << proj.mean() << " +- "
                     << proj.standard_error() << ", mixed " << mixed_a.mean() << ", " << mixed_b.mean());
        CHECK(std::abs(solid.mean() - kSkyIntegral) < 4 * solid.standard_error());
        CHECK(std::abs(proj.mean() - kSkyIntegral) < 4 * proj.standard_error());
        // Mixing the measures estimates another integral, far from I.
        CHECK(std::abs(mixed_b.mean() - kSkyIntegralCosSquared) < 4 * mixed_b.standard_error());
        CHECK(std::abs(mixed_b.mean() - kSkyIntegral) > 50 * mixed_b.standard_error());
        if (d == &kUniformSphere) {  // (with the cosine pdf, L / p_sigma has infinite variance)
            CHECK(std::abs(mixed_a.mean() - kSkyIntegralNoCosine) < 4 * mixed_a.standard_error());
        }
        CHECK(std::abs(mixed_a.mean() - kSkyIntegral) > 50 * mixed_a.standard_error());
    }
}

TEST_CASE("hit points on a plane have the area density p_sigma |cos theta_y| / r^2") {
    const DirectionsToSurface setup = plane_setup();
    const Vec3 up{0, 0, 1};
    const chi2::Rectangle square{.x0 = -3, .x1 = 3, .y0 = -3, .y1 = 3, .cells_u = 60, .cells_v = 60};
    auto hits = [&](Rng& g) { return trace_to_plane(setup.x, setup.sample_direction(g)); };
    Rng rng(2);
    const auto right = chi2::test_continuous(
        "plane", square, hits, [&](const Vec3& y) { return setup.pdf_a(y, up); }, rng, settings());
    MESSAGE(right.message);
    CHECK(right.passed);
    // Without the cosine at y the harness must object.
    const auto wrong = chi2::test_continuous(
        "plane, no cos at y", square, hits,
        [&](const Vec3& y) { return setup.pdf_w(normalize(y - setup.x)) / length_squared(y - setup.x); }, rng,
        settings());
    MESSAGE(wrong.message);
    CHECK(!wrong.passed);
}

TEST_CASE("hit points on a sphere have the area density p_sigma |cos theta_y| / r^2") {
    const DirectionsToSurface setup = sphere_setup();
    const Sphere ball = sphere_target();
    const double d = length(ball.center - setup.x);
    // The part of the sphere that x sees: a cap, the harness's domain.
    const chi2::SphereZone cap{.center = ball.center, .radius = ball.radius, .axis = (setup.x - ball.center) / d,
                               .z_min = ball.radius / d, .z_max = 1, .cells_u = 40, .cells_v = 80};
    auto hits = [&](Rng& g) { return trace_to_sphere(ball, setup.x, setup.sample_direction(g)); };
    auto normal = [&](const Vec3& y) { return (y - ball.center) / ball.radius; };
    Rng rng(3);
    const auto right = chi2::test_continuous(
        "sphere", cap, hits, [&](const Vec3& y) { return setup.pdf_a(y, normal(y)); }, rng, settings());
    MESSAGE(right.message);
    CHECK(right.passed);
    const auto wrong = chi2::test_continuous(
        "sphere, no cos at y", cap, hits,
        [&](const Vec3& y) { return setup.pdf_w(normalize(y - setup.x)) / length_squared(y - setup.x); }, rng,
        settings());
    MESSAGE(wrong.message);
    CHECK(!wrong.passed);
}

TEST_CASE("the solid angle of a sphere: area integral of |cos|/r^2 = 2 pi (1 - cos alpha)") {
    for (double dist : {1.05, 1.5, 2.0, 5.0, 20.0}) {
        // A point off the axes, so that the frames are not special.
        const Vec3 x{0.3, -0.2, 0.1}, c = x + normalize(Vec3{1, 2, -0.5}) * dist;
        const double by_area = sphere_solid_angle_by_area(x, c, 1.0, 2000, 100);
        const double exact = sphere_solid_angle(x, c, 1.0);
        INFO("d = " << dist << ": " << by_area << " vs " << exact);
        CHECK(std::abs(by_area - exact) < 1e-3);
    }
    // Far away the cone formula tends to the projected area pi R^2 / d^2.
    CHECK(sphere_solid_angle({0, 0, 0}, {0, 0, 1000}, 1.0) == doctest::Approx(kPi / 1e6).epsilon(1e-5));
}

TEST_CASE("to_area_pdf does not care which way the normal at y points") {
    const Vec3 x{0, 0, 0}, y{1, 2, 3}, n = normalize(Vec3{0.3, -1, 0.2});
    CHECK(to_area_pdf(0.7, x, y, n) == to_area_pdf(0.7, x, y, -n));
    // dsigma = |cos theta_y| dA / r^2, written out.
    const double r2 = length_squared(y - x), cos_y = std::abs(dot(n, normalize(y - x)));
    CHECK(to_area_pdf(0.7, x, y, n) == doctest::Approx(0.7 * cos_y / r2).epsilon(1e-14));
}

TEST_CASE("the geometry factor is symmetric and zero between points that cannot see each other") {
    const Scene scene = load_scene("scenes/cornell.toml");
    // Random points on the scene's surfaces: first hits of random rays from inside the box.
    Rng rng(5);
    std::vector<Hit> points;
    while (points.size() < 600) {
        const Vec3 o{2 + 96 * rng.uniform(), 1 + 79 * rng.uniform(), 1 + 160 * rng.uniform()};
        if (const auto hit = scene.intersect(o, kUniformSphere.sample(rng), -1))
            points.push_back(*hit);
    }
    int visible = 0, occluded = 0, worst = 0;
    double worst_asymmetry = 0;
    for (std::size_t i = 0; i + 1 < points.size(); i += 2)
        for (std::size_t j = 1; j < points.size(); j += 7) {
            const Hit &a = points[i], &b = points[j];
            // Pairs on one sphere are left out: the segment between them never
            // crosses another part of that sphere, and Scene::visible decides
            // them by a chord that ends at q itself, within rounding (see the
            // chapter); here only occlusion by other surfaces is tested.
            if (a.sphere == b.sphere) continue;
            const double g_ab = geometry_term(scene, a.position, a.normal, a.sphere, b.position, b.normal, b.sphere);
            const double g_ba = geometry_term(scene, b.position, b.normal, b.sphere, a.position, a.normal, a.sphere);
            if (g_ab > 0) worst_asymmetry = std::max(worst_asymmetry, std::abs(g_ab - g_ba) / g_ab);
            else CHECK(g_ba == 0);
            // Independently: does a ray from a towards b reach b's sphere at b?
            const double dist = length(b.position - a.position);
            const auto first = scene.intersect(a.position, (b.position - a.position) / dist, a.sphere);
            const bool reaches = first && first->sphere == b.sphere && std::abs(first->t - dist) < 1e-6 * dist;
            const bool blocked = first && first->t < dist * (1 - 1e-6);
            if (!reaches && !blocked) continue;  // a grazing case: neither test is meant for it
            if (reaches) ++visible; else ++occluded;
            if ((g_ab > 0) != reaches) ++worst;
            if (reaches) CHECK(g_ab == doctest::Approx(geometry_factor(a.position, a.normal, b.position, b.normal)));
        }
    INFO(visible << " visible and " << occluded << " occluded pairs");
    CHECK(worst == 0);
    CHECK(worst_asymmetry < 1e-12);
    CHECK(visible > 1000);
    CHECK(occluded > 1000);
}
