// Chapter "camera": the thin lens focuses, blurs by the thin-lens formula,
// vignettes by cos^4, converts its pdfs consistently, and a pinhole does no
// lens sampling at all.
#include <doctest/doctest.h>

#include "app/algorithms.h"
#include "camera/camera.h"
#include "core/scene_file.h"
#include "engine/camera_lanes.h"
#include "engine/surface_lanes.h"
#include "probability/pdf_conversion.h"
#include "support/camera_quadrature.h"
#include "support/estimates.h"
#include "support/test_scenes.h"

using namespace edubpt;
using edubpt::testing::region_mean;
using edubpt::testing::uniform_radiance_response;

namespace {

Vec3 random_lens_point(const Camera& camera, Rng& rng) { return camera.sample_lens(rng); }

// A scene where the camera sits inside one big sphere that emits Le = 1
// everywhere and reflects nothing: every ray sees radiance 1.
Scene inside_emitting_sphere(double lens_radius, int width, int height) {
    Scene s = edubpt::testing::small_scene("scenes/cornell.toml", width, height);
    s.camera.lens_radius = lens_radius;
    Sphere room;
    room.radius = 1000;
    room.center = s.camera.sensor_center;
    room.emission = Vec3(1.0);
    s.spheres = {room};
    s.prepare();
    return s;
}

}  // namespace

TEST_CASE("the image is read the right way round: red wall left, ceiling up") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    const Vec3 left = camera.focus_point(camera.sensor_point(0, 240));
    const Vec3 top = camera.focus_point(camera.sensor_point(320, 0));
    CHECK(left.x < 50);   // the red wall is at x = 1
    CHECK(top.y > 40.8);  // the ceiling is at y = 81.6
    CHECK(camera.focus_point(camera.sensor_point(320, 240)).z == doctest::Approx(50.0));  // object plane
}

TEST_CASE("every lens sample of a point on the object plane images to the same sensor point") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    Rng rng(11);
    for (int k = 0; k < 50; ++k) {
        const auto [u, v] = rng.uniform2();
        const Vec3 x_sensor = camera.sensor_point(640 * u, 480 * v);
        const Vec3 x_focus = camera.focus_point(x_sensor);
        for (int i = 0; i < 20; ++i) {
            const auto p = camera.project(random_lens_point(camera, rng), x_focus);
            REQUIRE(p);
            CHECK(length(p->sensor_point - x_sensor) < 1e-9);
        }
    }
}

TEST_CASE("an off-plane point's circle of confusion has the thin-lens diameter") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    const double A = camera.lens_to_object_plane(), B = camera.sensor_to_lens(), r = camera.lens_radius();
    const double F = 1.0 / (1.0 / A + 1.0 / B);  // 1/A + 1/B = 1/F
    for (double a : {60.0, 100.0, 139.0, 141.0, 200.0, 400.0}) {
        const Vec3 point = camera.lens_center() + camera.axis() * a;  // on the axis, distance a
        const double b = 1.0 / (1.0 / F - 1.0 / a);                  // where it would be sharp
        const double expected_diameter = 2 * r * std::abs(b - B) / b;
        // Lens rim points on opposite sides image to the ends of a diameter.
        const Vec3 right = normalize(camera.sensor_point(0, 0) - camera.sensor_point(1, 0));
        const auto p1 = camera.project(camera.lens_center() + right * r, point);
        const auto p2 = camera.project(camera.lens_center() - right * r, point);
        REQUIRE(p1);
        REQUIRE(p2);
        CHECK(length(p1->sensor_point - p2->sensor_point) == doctest::Approx(expected_diameter).epsilon(1e-9));
    }
}

TEST_CASE("sensor points map back to their pixel") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        const int px = int(640 * rng.uniform()), py = int(480 * rng.uniform());
        const auto [u, v] = rng.uniform2();
        const Vec3 x_sensor = camera.sensor_point(px + u, py + v);
        const Vec3 x0 = random_lens_point(camera, rng);
        const auto p = camera.project(x0, camera.focus_point(x_sensor));
        REQUIRE(p);
        CHECK(p->px == px);
        CHECK(p->py == py);
    }
}

TEST_CASE("four points projected at once give, lane by lane, the bits of project()") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    Rng rng(23);
    int on = 0, off = 0, behind = 0;
    for (int k = 0; k < 5000; ++k) {
        const Vec3 x0 = random_lens_point(camera, rng);
        LaneVec3 x1{};
        Vec3 points[4];
        for (int lane = 0; lane < 4; ++lane) {
            // Points around the room and behind the lens, many of them off the sensor.
            points[lane] = {rng.uniform() * 300 - 100, rng.uniform() * 200 - 60, rng.uniform() * 400 - 100};
            set_lane(x1, lane, points[lane]);
        }
        const CameraLanes::Projection four = CameraLanes::project(camera, x0, x1);
        const Lanes cos_x1_dist = {1, 2, 3, 4};
        const Lanes w = CameraLanes::importance(camera, four), pdf = CameraLanes::area_pdf(camera, four, 0.5, cos_x1_dist);
        for (int lane = 0; lane < 4; ++lane) {
            const auto one = camera.project(x0, points[lane]);
            REQUIRE(bool(four.on_sensor[lane]) == one.has_value());
            if (!one) {
                ++(dot(points[lane] - x0, camera.axis()) > 0 ? off : behind);
                continue;
            }
            ++on;
            CHECK(four.px[lane] == one->px);
            CHECK(four.py[lane] == one->py);
            CHECK(four.axial[lane] == one->axial);
            CHECK(four.dist2[lane] == one->dist2);
            CHECK(four.sensor_dist2[lane] == one->sensor_dist2);
            CHECK(w[lane] == camera.importance(*one));
            CHECK(pdf[lane] == CameraLanes::area_pdf(camera, *one, 0.5, cos_x1_dist[lane]));
        }
    }
    // All three cases were tried many times.
    CHECK(on > 1000);
    CHECK(off > 1000);
    CHECK(behind > 1000);
}

TEST_CASE("four rays tested against the lens at once cross it where intersect_lens() says") {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    Rng rng(29);
    int crossing = 0, missing = 0;
    for (int i = 0; i < 5000; ++i) {
        LaneVec3 origin{}, dir{};
        Lanes t_max;
        for (int k = 0; k < 4; ++k) {
            // From the room towards points around the lens (radius 5): about half cross it,
            // some stop short (t_max), some come from behind.
            const Vec3 o{rng.uniform() * 100, rng.uniform() * 80, rng.uniform() * 300 - 50};
            const Vec3 aim = camera.lens_center() + Vec3{rng.uniform() * 16 - 8, rng.uniform() * 16 - 8, 0};
            const Vec3 d = normalize(aim - o);
            t_max[k] = rng.uniform() < 0.2 ? length(aim - o) * rng.uniform() : INFINITY;
            set_lane(origin, k, o), set_lane(dir, k, d);
        }
        const LaneMask four = CameraLanes::crosses_lens(camera, origin, dir, t_max);
        for (int k = 0; k < 4; ++k) {
            const bool one = camera.intersect_lens(lane(origin, k), lane(dir, k), t_max[k]).has_value();
            REQUIRE(bool(four[k]) == one);
            ++(one ? crossing : missing);
        }
    }
    CHECK(crossing > 2000);
    CHECK(missing > 2000);
}

TEST_CASE("the area pdf at x1 is the Jacobian of the map from x1 to the sensor") {
    // Lecture Part 4: dA(x_I) = (B/A)^2 dA(x_V) and x_V -> x1 through the solid
    // angle at x0. Check p_A(x1) / p_sensor against a finite-difference Jacobian.
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    Rng rng(3);
    for (int i = 0; i < 200; ++i) {
        const Vec3 x0 = random_lens_point(camera, rng);
        // A point on a tilted plane in front of the camera.
        const Vec3 normal = normalize(Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, 1.0});
        const Vec3 x1{30 + 40 * rng.uniform(), 20 + 40 * rng.uniform(), 20 + 60 * rng.uniform()};
        const Frame frame(normal);
        const double h = 1e-4;
        const auto p = camera.project(x0, x1);
        const auto pu = camera.project(x0, x1 + frame.t * h);
        const auto pv = camera.project(x0, x1 + frame.b * h);
        if (!p || !pu || !pv) continue;
        const double jacobian =
            length(cross(pu->sensor_point - p->sensor_point, pv->sensor_point - p->sensor_point)) / (h * h);
        const double pdf_sensor_a = 1.0 / camera.pixel_area();
        const double pdf_a = to_area_pdf(camera.direction_pdf_w(*p, pdf_sensor_a), x0, x1, normal);
        CHECK(pdf_a / pdf_sensor_a == doctest::Approx(jacobian).epsilon(1e-5));
        // area_pdf, the BDPT's form without a square root, is the same density.
        const double cos_x1_dist = std::abs(dot(x1 - x0, normal));
        CHECK(CameraLanes::area_pdf(camera, *p, pdf_sensor_a, cos_x1_dist) == doctest::Approx(pdf_a).epsilon(1e-12));
        // And W' G / (p_lens p_A) equals the sensor form W cos^4 / B^2 / (p_lens p_sensor).
        const double lens_normal_g = geometry_factor(x0, camera.axis(), x1, normal);
        const double path_form = camera.importance(*p) * lens_normal_g / pdf_a;
        const double B = camera.sensor_to_lens();
        const double sensor_form = camera.sensitivity() * std::pow(B * B / p->sensor_dist2, 2) / (B * B) / pdf_sensor_a;
        CHECK(path_form == doctest::Approx(sensor_form).epsilon(1e-9));
    }
}

TEST_CASE("vignetting: inside a uniformly emitting sphere the pixels follow the cos^4 law to 1 %") {
    for (double lens_radius : {0.0, 5.0}) {
        CAPTURE(lens_radius);
        constexpr int W = 16, H = 12;
        const Scene scene = inside_emitting_sphere(lens_radius, W, H);
        const Camera camera(scene.camera);
        RenderOptions options;
        options.passes = 8192;  // standard error about 0.1 % per pixel
        options.seed = 9;
        const RenderResult r = render_passes(W, H, options, make_estimator("pt", scene, camera));
        const Image mean = r.film.mean(), var = r.film.variance_of_mean();
        double worst = 0, worst_z = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const double expected = uniform_radiance_response(camera, x, y);
                worst = std::max(worst, std::abs(mean.at(x, y).y / expected - 1));
                if (lens_radius > 0) worst_z = std::max(worst_z, std::abs(region_mean(mean, var, x, y, x + 1, y + 1).z(expected)));
            }
        CHECK(worst < 0.01);
        CHECK(worst_z < 4.5);  // 192 pixels: some |z| > 4.5 has probability 1e-3
        // The law itself: for the pinhole the response is W cos^4(theta) / B^2 at the
        // pixel's centre, cos(theta) the angle of the pixel to the axis.
        if (lens_radius == 0) {
            const double B = camera.sensor_to_lens();
            for (auto [x, y] : {std::pair{0, 0}, {W - 1, H - 1}, {W / 2, H / 2}, {0, H / 2}}) {
                const Vec3 c = camera.sensor_point(x + 0.5, y + 0.5);
                const double cos_theta = dot(normalize(camera.lens_center() - c), camera.axis());
                const double law = camera.sensitivity() * std::pow(cos_theta, 4) / (B * B) * camera.pixel_area();
                CHECK(mean.at(x, y).y == doctest::Approx(law).epsilon(0.01));
            }
            // The corners really are darker: at the sensor corner cos^4 = (30^2 / (30^2 + 25^2))^2 = 0.35.
            CHECK(mean.at(0, 0).y / mean.at(W / 2, H / 2).y < 0.6);
        }
    }
}

TEST_CASE("a pinhole camera renders, and does no lens sampling at all") {
    Scene scene = load_scene("scenes/cornell-pinhole.toml");
    scene.camera.width = 64;
    scene.camera.height = 48;
    const Camera camera(scene.camera);
    CHECK(camera.is_pinhole());
    CHECK(camera.lens_pdf_a() == 1.0);
    Rng rng(1);
    const Vec3 x0 = camera.sample_lens(rng);
    Rng untouched(1);
    CHECK(x0 == camera.lens_center());
    CHECK(rng.next_u64() == untouched.next_u64());  // no random number drawn
    RenderOptions options;
    options.passes = 4;
    const RenderResult r = render_passes(64, 48, options, make_estimator("pt", scene, camera));
    CHECK(r.counters.lens_samples == 0);
    CHECK(r.counters.samples == 64 * 48 * 4);
    CHECK(r.counters.rejected() == 0);
    double total = 0;
    for (const Vec3& v : r.film.mean().pixels) total += luminance(v);
    CHECK(total > 0);

    // The thin lens, for contrast, draws one lens point per sample.
    Scene lens = load_scene("scenes/cornell.toml");
    lens.camera.width = 64;
    lens.camera.height = 48;
    const Camera lens_camera(lens.camera);
    const RenderResult rl = render_passes(64, 48, options, make_estimator("pt", lens, lens_camera));
    CHECK(rl.counters.lens_samples == rl.counters.samples);
}
