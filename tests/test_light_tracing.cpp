// Chapter "light tracing": the light tracers (t = 0 and t = 1) against the path
// tracer, against the furnace's closed form, and the glass's non-symmetric
// scattering from both sides.
#include <doctest/doctest.h>

#include "app/algorithms.h"
#include "core/material.h"
#include "core/scene_file.h"
#include "light_tracing/light_tracer.h"
#include "support/camera_quadrature.h"
#include "support/image_compare.h"
#include "support/test_scenes.h"

using namespace edubpt;
using namespace edubpt::testing;

namespace {

Batches batches_of(const char* algo, const Scene& scene, int batches, int passes, std::uint64_t seed) {
    const Camera camera(scene.camera);
    std::uint64_t rejected = 0;
    Batches b = render_batches(camera.width(), camera.height(), make_estimator(algo, scene, camera), batches,
                               passes, seed, &rejected);
    CHECK(rejected == 0);  // nothing dropped, nothing non-finite
    return b;
}

// The furnace of tests/test_path_tracing.cpp: the camera inside a closed sphere
// that emits Le and reflects rho (the furnace of scenes/camera-in-glass-furnace.toml
// without its glass).
Scene furnace(double rho, double le, double lens_radius) {
    Scene s = load_scene("scenes/cornell.toml");
    s.camera.width = 32;
    s.camera.height = 24;  // 768 light subpaths per pass
    s.camera.lens_radius = lens_radius;
    Sphere room;
    room.name = "furnace";
    room.radius = 80;  // small, so that light subpaths find the lens often enough
    room.center = s.camera.sensor_center + Vec3{3, -2, -40};
    room.emission = Vec3(le);
    room.reflectance = Vec3(rho);
    s.spheres = {room};
    s.prepare();
    return s;
}

// The whole image's mean against `radiance` times the camera's response.
void check_uniform(const char* algo, const Scene& scene, double radiance, int batches, int passes) {
    const Camera camera(scene.camera);
    double expected = 0;
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) expected += uniform_radiance_response(camera, x, y) * radiance;
    expected /= camera.pixel_count();
    const Batches b = batches_of(algo, scene, batches, passes, 11);
    for (int c = 0; c < 3; ++c) {
        const RegionEstimate e = region_estimate(b, 0, 0, camera.width(), camera.height(), c);
        const double z = (e.mean - expected) / std::sqrt(e.variance);
        CAPTURE(algo);
        CAPTURE(c);
        CAPTURE(e.mean);
        CAPTURE(expected);
        CAPTURE(std::sqrt(e.variance));
        CHECK(std::abs(z) < 4.5);
        CHECK(std::sqrt(e.variance) < 0.05 * expected);  // sharp enough to see a 25 % error
    }
}

// 24 batches of `algo` (`passes` each) against 24 of the path tracer (32 passes
// each), in blocks of 8 x 8 pixels, with both images' variances.
void check_agrees_with_path_tracing(const char* algo, const Scene& scene, int passes, std::uint64_t seed,
                                    std::uint64_t pt_seed) {
    const Comparison c = compare_images(batches_of(algo, scene, 24, passes, seed),
                                        batches_of("pt", scene, 24, 32, pt_seed), 8, 8);
    INFO(describe(c));
    CHECK(agree(c));
}

}  // namespace

TEST_CASE("light tracing (t = 0) agrees with path tracing on the Cornell box") {
    check_agrees_with_path_tracing("lt", small_scene("scenes/cornell.toml", 32, 24), 96, 100, 200);
}

TEST_CASE("light tracing with connections (t = 1) agrees with path tracing where it can sample") {
    // With the specular balls, t = 1 misses every path whose last vertex before
    // the lens is specular; made diffuse, it can make every path.
    check_agrees_with_path_tracing("lt-connect", diffuse_cornell(64, 48), 8, 300, 400);
}

TEST_CASE("white furnace: the light tracers see Le / (1 - rho)" * doctest::test_suite("slow")) {
    for (double lens : {5.0, 0.0}) {
        const Scene s = furnace(0.5, 0.5, lens);
        CAPTURE(lens);
        check_uniform("lt-connect", s, 1.0, 16, 4);
        if (lens > 0) check_uniform("lt", s, 1.0, 16, 128);  // a pinhole cannot be hit
    }
}

TEST_CASE("glass scatters radiance and importance differently, from either side" * doctest::test_suite("slow")) {
    // Sample the glass BSDF directly: refraction scales the eye subpath's
    // throughput by (eta_o / eta_t)^2 and leaves the light subpath's alone, when
    // entering (1 -> 1.5) and when leaving (1.5 -> 1).
    Sphere g;
    g.material = Material::Glass;
    g.reflectance = Vec3(1.0);
    g.ior = 1.5;
    const Vec3 n{0, 0, 1};
    for (const Vec3& wo : {normalize(Vec3{0.3, 0, 1}), normalize(Vec3{0.3, 0, -1})}) {
        const bool entering = wo.z > 0;
        const double eta_o = entering ? 1.0 : 1.5, eta_t = entering ? 1.5 : 1.0;
        // u3 = 0.999: past the Fresnel term, so refraction is chosen.
        const BsdfSample eye = sample_bsdf(g, n, wo, 0.5, 0.5, 0.999, SubpathKind::Eye);
        const BsdfSample light = sample_bsdf(g, n, wo, 0.5, 0.5, 0.999, SubpathKind::Light);
        CAPTURE(entering);
        REQUIRE(eye.refracted);
        REQUIRE(light.refracted);
        CHECK(eye.wi.z * wo.z < 0);
        CHECK(eye.weight.x == doctest::Approx(eta_o * eta_o / (eta_t * eta_t)).epsilon(1e-12));
        CHECK(light.weight.x == doctest::Approx(1.0).epsilon(1e-12));
        // The choice probability is the same both ways (the BDPT's reverse pdf).
        CHECK(glass_choice_probability(g, n, wo, eye.wi) ==
              doctest::Approx(glass_choice_probability(g, n, eye.wi, wo)).epsilon(1e-12));
    }
    // And in a furnace: a camera inside a lossless glass ball sees the outside
    // radiance L times eta^2 (radiance grows by eta^2 in the denser medium). The
    // path tracer gets it through the eye-side scaling; the light tracer, whose
    // light subpaths cross into the glass unscaled, must get the same.
    // (The same scene is chapter 6's figure, build/chapters/light_tracing.)
    const Scene s = load_scene("scenes/camera-in-glass-furnace.toml");
    check_uniform("pt", s, 2.25, 16, 4);
    check_uniform("lt", s, 2.25, 16, 96);
}
