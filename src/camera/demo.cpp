// build/chapters/camera: the thin-lens camera of scenes/cornell.toml in numbers.
// 1. The circle of confusion of a point at distance a, from the thin-lens
//    formula and from tracing rays through the lens rim with Camera::project.
// 2. Vignetting: the pinhole response cos^4(theta) across the sensor.
#include <cstdio>

#include "camera/camera.h"
#include "core/scene_file.h"

using namespace edubpt;

int main() {
    const Camera camera(load_scene("scenes/cornell.toml").camera);
    const double A = camera.lens_to_object_plane(), B = camera.sensor_to_lens(), r = camera.lens_radius();
    const double F = 1.0 / (1.0 / A + 1.0 / B);
    std::printf("thin lens: B = %g (sensor to lens), A = %g (lens to object plane), focal length F = %.4f, radius %g\n\n",
                B, A, F, r);
    std::printf("%10s %14s %16s %16s %10s\n", "distance a", "sharp image b", "CoC (formula)", "CoC (traced)", "in pixels");
    const Vec3 right = normalize(camera.sensor_point(0, 0) - camera.sensor_point(1, 0));
    const double pixel = std::sqrt(camera.pixel_area());
    for (double a : {50.0, 100.0, 130.0, 140.0, 150.0, 200.0, 1000.0}) {
        const double b = 1.0 / (1.0 / F - 1.0 / a);
        const double formula = 2 * r * std::abs(b - B) / b;
        const Vec3 point = camera.lens_center() + camera.axis() * a;
        const auto p1 = camera.project(camera.lens_center() + right * r, point);
        const auto p2 = camera.project(camera.lens_center() - right * r, point);
        const double traced = p1 && p2 ? length(p1->sensor_point - p2->sensor_point) : -1;
        std::printf("%10.1f %14.4f %16.6f %16.6f %10.2f\n", a, b, formula, traced, traced / pixel);
    }
    std::printf("\nvignetting of a pinhole: relative response cos^4(theta) of the pixel centre\n");
    std::printf("%12s %12s %12s\n", "pixel", "theta (deg)", "cos^4");
    for (auto [x, y] : {std::pair{320, 240}, {639, 240}, {320, 479}, {639, 479}}) {
        const Vec3 c = camera.sensor_point(x + 0.5, y + 0.5);
        const double cos_theta = dot(normalize(camera.lens_center() - c), camera.axis());
        std::printf("%5d,%-6d %12.2f %12.4f\n", x, y, std::acos(cos_theta) * 180 / kPi, std::pow(cos_theta, 4));
    }
    return 0;
}
