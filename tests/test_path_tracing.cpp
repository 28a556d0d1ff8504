// Chapter "path tracing": the reference path tracer against the white furnace,
// whose answer is known in closed form, and its robustness on the Cornell box.
#include <doctest/doctest.h>

#include "app/algorithms.h"
#include "core/scene_file.h"
#include "engine/four_paths.h"
#include "path_tracing/path_tracer.h"
#include "support/camera_quadrature.h"
#include "support/estimates.h"
#include "support/test_scenes.h"

using namespace edubpt;
using edubpt::testing::region_mean;
using edubpt::testing::uniform_radiance_response;

namespace {

constexpr int W = 16, H = 12;

// The camera inside a closed diffuse sphere that emits Le and reflects rho:
// the radiance is Le (1 + rho + rho^2 + ...) = Le / (1 - rho) everywhere.
Scene furnace(double rho, double le, double lens_radius) {
    Scene s = edubpt::testing::small_scene("scenes/cornell.toml", W, H);
    s.camera.lens_radius = lens_radius;
    Sphere room;
    room.name = "furnace";
    room.radius = 500;
    room.center = s.camera.sensor_center + Vec3{3, -2, -40};  // off-centre on purpose
    room.emission = Vec3(le);
    room.reflectance = Vec3(rho);
    s.spheres = {room};
    s.prepare();
    return s;
}

// Mean over the image, against Le/(1-rho) times the camera's response to a
// uniform unit radiance (tests/support/camera_quadrature.h). With the chapter's
// code, the lesson's path_trace_pixel; the engine's path tracer gives its image bit
// for bit (the last test).
void check_furnace(const Scene& scene, double expected_radiance, std::int64_t passes) {
    const Camera camera(scene.camera);
    RenderOptions options;
    options.passes = passes;
    options.seed = 4;
    const RenderResult r =
        render_passes(W, H, options, make_estimator("pt", scene, camera, {.code = CodePath::Lesson}));
    CHECK(r.counters.rejected() == 0);
    const Image mean = r.film.mean(), var = r.film.variance_of_mean();
    double expected = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) expected += uniform_radiance_response(camera, x, y) * expected_radiance;
    expected /= W * H;
    for (int c = 0; c < 3; ++c) {
        const auto e = region_mean(mean, var, 0, 0, W, H, c);
        CAPTURE(c);
        CAPTURE(e.mean);
        CAPTURE(e.std_error);
        CAPTURE(expected);
        CHECK(std::abs(e.z(expected)) < 4);
        CHECK(e.std_error < 0.01 * expected);  // the test can tell a 4 % bias
    }
}

}  // namespace

TEST_CASE("white furnace: the camera sees Le / (1 - rho)") {
    for (double rho : {0.0, 0.5, 0.8, 0.95}) {
        for (double lens : {0.0, 5.0}) {
            CAPTURE(rho);
            CAPTURE(lens);
            check_furnace(furnace(rho, 0.5, lens), 0.5 / (1 - rho), 256);
        }
    }
}

TEST_CASE("white furnace: a mirror ball and a glass ball inside it vanish") {
    const double rho = 0.8;
    Scene s = furnace(rho, 0.5, 5.0);
    Sphere mirror;
    mirror.radius = 15;
    mirror.center = s.camera.sensor_center + Vec3{-12, 0, -120};
    mirror.material = Material::Mirror;
    mirror.reflectance = Vec3(1.0);
    Sphere glass = mirror;
    glass.material = Material::Glass;
    glass.center = s.camera.sensor_center + Vec3{14, 3, -90};
    s.spheres.push_back(mirror);
    s.spheres.push_back(glass);
    s.prepare();
    check_furnace(s, 0.5 / (1 - rho), 256);
}

TEST_CASE("white furnace: with a fixed maximum path length the truncated series comes out") {
    // Without roulette, paths of at most K segments see Le (1 + rho + ... + rho^(K-1)).
    const double rho = 0.8;
    Scene s = furnace(rho, 0.5, 0.0);
    s.render.russian_roulette = false;
    s.render.max_path_length = 3;
    check_furnace(s, 0.5 * (1 + rho + rho * rho), 64);
}

TEST_CASE("materials: the diffuse, mirror and glass samples chapter 5 derives") {
    const Vec3 n{0, 0, 1};
    Sphere s;
    s.reflectance = Vec3(0.5, 0.6, 0.7);
    s.ior = 1.5;
    const double sin_critical = 1 / s.ior;  // total internal reflection from inside beyond it
    // Diffuse: the weight (rho/pi) cos / (cos/pi) is rho, the pdf cos/pi, on wo's side.
    s.material = Material::Diffuse;
    const Vec3 wo = glm::normalize(Vec3{0.3, -0.2, -0.9});  // seen from inside the sphere
    const BsdfSample d = sample_bsdf(s, n, wo, 0.3, 0.7, 0.5, SubpathKind::Eye);
    CHECK(d.weight == s.reflectance);
    CHECK(d.wi.z < 0);
    CHECK(d.pdf_w == doctest::Approx(std::abs(d.wi.z) / kPi).epsilon(1e-12));
    CHECK_FALSE(d.specular);
    // Mirror: equal angles, in the plane of wo and n, weight rho, pdf 1, specular.
    s.material = Material::Mirror;
    const BsdfSample m = sample_bsdf(s, n, wo, 0.3, 0.7, 0.5, SubpathKind::Eye);
    CHECK(glm::dot(m.wi, n) == doctest::Approx(glm::dot(wo, n)));
    CHECK(glm::length(glm::cross(m.wi + wo, n)) < 1e-12);
    CHECK(m.weight == s.reflectance);
    CHECK(m.pdf_w == 1.0);
    CHECK(m.specular);
    // Glass: Schlick's R0 = ((1.5 - 1) / (1.5 + 1))^2 = 0.04 head on, F -> 1 at grazing.
    s.material = Material::Glass;
    CHECK(glass_interface(s, n, n).fresnel == doctest::Approx(0.04).epsilon(1e-12));
    CHECK(glass_interface(s, n, glm::normalize(Vec3{1, 0, 1e-9})).fresnel > 0.999);
    for (double sin_o : {0.0, 0.3, 0.6, 0.9, 0.99}) {
        const Vec3 outside{sin_o, 0, std::sqrt(1 - sin_o * sin_o)};
        const GlassInterface g = glass_interface(s, n, outside);
        const Vec3 t = refract(outside, g);
        CAPTURE(sin_o);
        // Snell: 1 sin(theta_o) = 1.5 sin(theta_t), on the far side, in the plane of wo and n.
        CHECK(glm::length(t) == doctest::Approx(1).epsilon(1e-12));
        CHECK(t.z < 0);
        CHECK(std::abs(t.y) < 1e-15);
        CHECK(std::sqrt(t.x * t.x + t.y * t.y) * s.ior == doctest::Approx(sin_o).epsilon(1e-12));
        // The way back, arriving from inside along -t (so wo = t), has the same F (Schlick
        // takes the outer angle from either side) and refracts out along `outside`.
        const GlassInterface back = glass_interface(s, n, t);
        CHECK_FALSE(back.total_internal_reflection);
        CHECK(back.fresnel == doctest::Approx(g.fresnel).epsilon(1e-12));
        CHECK(glm::length(refract(t, back) - outside) < 1e-12);
        // Refraction: weight rho (eta_o / eta_t)^2 from the eye, rho for a light subpath.
        const BsdfSample eye = sample_bsdf(s, n, outside, 0, 0, 0.9999, SubpathKind::Eye);
        const BsdfSample light = sample_bsdf(s, n, outside, 0, 0, 0.9999, SubpathKind::Light);
        REQUIRE(eye.refracted);
        CHECK(eye.weight.x == doctest::Approx(0.5 / (1.5 * 1.5)).epsilon(1e-12));
        CHECK(light.weight == s.reflectance);
        CHECK(eye.pdf_w == doctest::Approx(1 - g.fresnel).epsilon(1e-12));
        // Reflection is chosen with probability F: weight rho, pdf F.
        const BsdfSample r = sample_bsdf(s, n, outside, 0, 0, 0.0, SubpathKind::Eye);
        CHECK_FALSE(r.refracted);
        CHECK(r.weight == s.reflectance);
        CHECK(r.pdf_w == doctest::Approx(g.fresnel).epsilon(1e-12));
    }
    // From inside, total internal reflection begins at the critical angle asin(1/1.5) = 41.8 degrees.
    CHECK(std::asin(sin_critical) * 180 / kPi == doctest::Approx(41.81).epsilon(1e-4));
    for (double sin_o : {sin_critical - 1e-6, sin_critical + 1e-6}) {
        const Vec3 inside{sin_o, 0, -std::sqrt(1 - sin_o * sin_o)};
        const GlassInterface g = glass_interface(s, n, inside);
        CAPTURE(sin_o);
        CHECK(g.total_internal_reflection == (sin_o > sin_critical));
        if (g.total_internal_reflection) {
            CHECK(g.fresnel == 1.0);
            CHECK_FALSE(sample_bsdf(s, n, inside, 0, 0, 0.9999, SubpathKind::Eye).refracted);
        }
    }
}

TEST_CASE("the Cornell box at a low sample count is finite everywhere") {
    for (const char* file : {"scenes/cornell.toml", "scenes/cornell-pinhole.toml", "scenes/small-light-glass.toml"}) {
        CAPTURE(file);
        Scene scene = load_scene(file);
        scene.camera.width = 160;
        scene.camera.height = 120;
        const Camera camera(scene.camera);
        RenderOptions options;
        options.passes = 2;
        const RenderResult r = render_passes(160, 120, options, make_estimator("pt", scene, camera));
        CHECK(r.counters.rejected() == 0);
        int black = 0;
        for (const Vec3& v : r.film.mean().pixels) {
            CHECK(is_finite(v));
            black += is_black(v);
        }
        // Pure path tracing finds the light rarely (a few % of paths in the Cornell
        // box, far fewer for the small light), but some pixels must be lit.
        CHECK(black < 160 * 120);
    }
}

TEST_CASE("the same seed gives the same image whatever the thread count") {
    Scene scene = load_scene("scenes/cornell.toml");
    scene.camera.width = 64;
    scene.camera.height = 48;
    const Camera camera(scene.camera);
    RenderOptions options;
    options.passes = 3;
    options.threads = 1;
    const Image one = render_passes(64, 48, options, make_estimator("pt", scene, camera)).film.mean();
    options.threads = 2;
    const Image two = render_passes(64, 48, options, make_estimator("pt", scene, camera)).film.mean();
    options.threads = 7;
    const Image seven = render_passes(64, 48, options, make_estimator("pt", scene, camera)).film.mean();
    CHECK(one.pixels == two.pixels);
    CHECK(one.pixels == seven.pixels);
    // Passes rendered one at a time (as the viewer does) sum to the same film.
    Film pieces(64, 48);
    for (int p = 0; p < 3; ++p) {
        RenderOptions single = options;
        single.passes = 1;
        single.first_pass = p;
        pieces.merge(render_passes(64, 48, single, make_estimator("pt", scene, camera)).film);
    }
    CHECK(pieces.mean().pixels == one.pixels);
    options.seed = 2;
    const Image other = render_passes(64, 48, options, make_estimator("pt", scene, camera)).film.mean();
    CHECK(other.pixels != one.pixels);
}

TEST_CASE("four paths in flight give bit for bit the image of one path at a time") {
    // path_trace_row() against path_trace_pixel(): the same streams, the same
    // arithmetic, so the same image and the same number of rays, also where the
    // row's width is not a multiple of the four lanes and with glass and a mirror.
    // With either sampler (core/rng.h): the lanes draw each pixel's numbers in its order.
    for (const char* file : {"scenes/cornell.toml", "scenes/small-light-glass.toml"}) {
        for (const auto& [width, sampler] : {std::pair{61, Sampler::Independent}, std::pair{3, Sampler::Independent},
                                             std::pair{61, Sampler::Sobol}}) {
            Scene scene = load_scene(file);
            scene.camera.width = width;
            scene.camera.height = 23;
            const Camera camera(scene.camera);
            RenderOptions options;
            options.passes = 4;
            options.threads = 2;
            options.sampler = sampler;
            const PixelEstimator both = make_estimator("pt", scene, camera);
            REQUIRE(both.row());
            const PixelEstimator one_at_a_time = [&](int px, int py, SampleContext& ctx) {
                return path_trace_pixel(scene, camera, px, py, ctx);
            };
            const RenderResult rows = render_passes(width, 23, options, both);
            const RenderResult pixels = render_passes(width, 23, options, one_at_a_time);
            CAPTURE(file);
            CAPTURE(width);
            CAPTURE(sampler_name(sampler));
            CHECK(rows.film.mean().pixels == pixels.film.mean().pixels);
            CHECK(rows.counters.rays == pixels.counters.rays);
            CHECK(rows.counters.samples == pixels.counters.samples);
            CHECK(rows.counters.rays > 3 * rows.counters.samples);  // paths of several segments
        }
    }
}
