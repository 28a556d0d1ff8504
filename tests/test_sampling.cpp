// Every sampling routine of the project against its pdf, with the chi-square
// harness of src/probability/chi2.h: cosine hemisphere, uniform sphere, the lens
// disk, the sensor point within a pixel, and glass's reflect/refract choice.
#include <doctest/doctest.h>

#include "camera/camera.h"
#include "core/material.h"
#include "core/sampling.h"
#include "probability/chi2.h"
#include "probability/probability.h"
#include "support/draws.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

// Chi-square tests in this program (Sidak's m): cosine, sphere, two deliberately
// wrong pdfs, lens, two pixels of the sensor, seven glass cases.
constexpr int kTests = 13;
chi2::Settings settings(std::size_t samples = 1000000) {
    return {.tests_in_program = kTests, .alpha = 0.01, .samples = samples};
}

}  // namespace

TEST_CASE("the chi-square p-value agrees with closed forms") {
    // dof 2: Q = exp(-x/2). dof 1: Q = erfc(sqrt(x/2)). dof 6: exp(-y)(1 + y + y^2/2), y = x/2.
    for (double x : {0.01, 0.5, 1.0, 3.0, 7.5, 20.0, 60.0}) {
        const double y = x / 2;
        CHECK(chi2::chi2_survival(x, 2) == doctest::Approx(std::exp(-y)).epsilon(1e-12));
        CHECK(chi2::chi2_survival(x, 1) == doctest::Approx(std::erfc(std::sqrt(y))).epsilon(1e-10));
        CHECK(chi2::chi2_survival(x, 6) == doctest::Approx(std::exp(-y) * (1 + y + y * y / 2)).epsilon(1e-10));
    }
    // Sidak: m tests at alpha' reject together with probability alpha.
    const double a = chi2::sidak_alpha(0.01, 13);
    CHECK(1 - std::pow(1 - a, 13) == doctest::Approx(0.01).epsilon(1e-12));
}

TEST_CASE("cosine-weighted hemisphere sampling follows cos(theta)/pi") {
    Rng rng(11);
    const auto r = chi2::test_continuous(
        "cosine hemisphere", chi2::unit_hemisphere(),
        [](Rng& g) { return cosine_hemisphere_direction(g); },
        [](const Vec3& w) { return cosine_hemisphere_pdf_w(w.z); }, rng, settings());
    MESSAGE(r.message);
    CHECK(r.passed);
}

TEST_CASE("uniform sphere sampling follows 1/(4 pi)") {
    Rng rng(12);
    const auto r = chi2::test_continuous(
        "uniform sphere", chi2::unit_sphere(),
        [](Rng& g) { return kUniformSphere.sample(g); },
        [](const Vec3&) { return uniform_sphere_pdf_w(); }, rng, settings());
    MESSAGE(r.message);
    CHECK(r.passed);
}

TEST_CASE("the harness rejects a sampler whose pdf is wrong") {
    // Cosine samples claimed to be uniform, and uniform samples claimed to be
    // cosine-weighted: both must be rejected, or the tests above prove nothing.
    Rng rng(13);
    const auto a = chi2::test_continuous(
        "cosine samples, uniform pdf", chi2::unit_hemisphere(),
        [](Rng& g) { return cosine_hemisphere_direction(g); },
        [](const Vec3&) { return 1 / (2 * kPi); }, rng, settings(100000));
    MESSAGE(a.message);
    CHECK(!a.passed);
    // A subtle error: a disk sampler with radius u instead of sqrt(u).
    const auto b = chi2::test_continuous(
        "disk with r = u", chi2::Disk{.radius = 1},
        [](Rng& g) {
            const double r = g.uniform(), phi = 2 * kPi * g.uniform();
            return Vec3{r * std::cos(phi), r * std::sin(phi), 0};
        },
        [](const Vec3&) { return uniform_disk_pdf_a(1); }, rng, settings(100000));
    MESSAGE(b.message);
    CHECK(!b.passed);
}

TEST_CASE("the lens sample is uniform on the lens disk, p_A = 1/(pi r^2)") {
    CameraSettings cs;  // the lecture's camera: lens radius 5
    const Camera camera(cs);
    const Frame lens_frame(camera.axis());
    Rng rng(14);
    double worst_off_plane = 0;
    const auto r = chi2::test_continuous(
        "lens", chi2::Disk{.radius = camera.lens_radius()},
        [&](Rng& g) {
            const Vec3 local = lens_frame.to_local(camera.sample_lens(g) - camera.lens_center());
            worst_off_plane = std::max(worst_off_plane, std::abs(local.z));
            return local;
        },
        [&](const Vec3&) { return camera.lens_pdf_a(); }, rng, settings());
    MESSAGE(r.message);
    CHECK(r.passed);
    CHECK(worst_off_plane < 1e-12);  // in the lens plane
    CHECK(camera.lens_pdf_a() == doctest::Approx(1 / (kPi * 25)));
}

TEST_CASE("a sensor point drawn within a pixel is uniform over that pixel") {
    // The pixel (px, py) on the sensor, from the camera's settings as camera.h
    // documents them: column fx from the image's left is at sensor coordinate
    // W (1/2 - fx/w) along `right`, row fy from the top at H (fy/h - 1/2) along `up`.
    CameraSettings cs;
    const Camera camera(cs);
    const Vec3 axis = normalize(cs.direction);
    const Vec3 right = normalize(cross(axis, cs.up)), up = cross(right, axis);
    const double H = cs.sensor_height, W = H * cs.width / cs.height;
    for (auto [px, py] : {std::pair{0, 0}, std::pair{417, 133}}) {
        const chi2::Rectangle pixel{.x0 = W * (0.5 - (px + 1.0) / cs.width), .x1 = W * (0.5 - px * 1.0 / cs.width),
                                    .y0 = H * (py * 1.0 / cs.height - 0.5), .y1 = H * ((py + 1.0) / cs.height - 0.5),
                                    .cells_u = 20, .cells_v = 20};
        CHECK((pixel.x1 - pixel.x0) * (pixel.y1 - pixel.y0) == doctest::Approx(camera.pixel_area()));
        Rng rng(15 + px);
        double worst_off_plane = 0;
        const auto r = chi2::test_continuous(
            "sensor point in pixel (" + std::to_string(px) + ", " + std::to_string(py) + ")", pixel,
            [&](Rng& g) {
                const auto [u, v] = g.uniform2();
                const Vec3 d = camera.sensor_point(px + u, py + v) - cs.sensor_center;
                worst_off_plane = std::max(worst_off_plane, std::abs(dot(d, axis)));
                return Vec3{dot(d, right), dot(d, up), 0};
            },
            [&](const Vec3&) { return 1 / camera.pixel_area(); }, rng, settings(400000));
        MESSAGE(r.message);
        CHECK(r.passed);
        CHECK(worst_off_plane < 1e-12);
    }
}

TEST_CASE("glass chooses reflection with the Fresnel probability, refraction with the rest") {
    Sphere glass;
    glass.reflectance = Vec3(1);
    glass.material = Material::Glass;
    glass.ior = 1.5;
    const Vec3 n{0, 0, 1};
    // cos of wo to the normal; negative: arriving from inside the glass. Inside,
    // sin > 1/1.5 (cos < 0.745) is total internal reflection.
    int tir_cases = 0;
    for (double c : {1.0, 0.7, 0.3, 0.05, -0.95, -0.8, -0.5}) {
        const double s = std::sqrt(1 - c * c);
        const Vec3 wo{s, 0, c};
        const GlassInterface gi = glass_interface(glass, n, wo);
        tir_cases += gi.total_internal_reflection;
        Rng rng(100 + static_cast<int>(100 * c));
        bool pdf_consistent = true;
        const auto r = chi2::test_discrete(
            "glass at cos(theta_o) = " + std::to_string(c).substr(0, c < 0 ? 5 : 4), 2,
            [&](Rng& g) {
                const auto [u1, u2] = g.uniform2();
                const double u3 = g.uniform();
                const BsdfSample bs = sample_bsdf(glass, n, wo, u1, u2, u3, SubpathKind::Eye);
                pdf_consistent &= bs.pdf_w == glass_choice_probability(glass, n, wo, bs.wi);
                const bool reflected = dot(bs.wi, n) * dot(wo, n) > 0;
                if (reflected == bs.refracted) return -1;  // inconsistent: counts as outside
                return bs.refracted ? 1 : 0;
            },
            [&](int i) { return i == 0 ? gi.fresnel : 1 - gi.fresnel; }, rng, settings(200000));
        MESSAGE(r.message);
        CHECK(r.passed);
        CHECK(pdf_consistent);
    }
    CHECK(tir_cases == 1);  // cos -0.5 from inside (and no other) reflects totally
}
