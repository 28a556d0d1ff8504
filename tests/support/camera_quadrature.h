// The camera's measurement of a uniform radiance L = 1, computed by quadrature
// instead of Monte Carlo: I_j / L = W / B^2 * integral over pixel j and the lens
// of cos^4(theta) dA(x0) dA(x_I) (lecture Part 2: |x0 - x_I| = B / cos theta).
// Tests compare renders of uniformly bright scenes (furnaces, vignetting) to it.
#pragma once
#include "camera/camera.h"

namespace edubpt::testing {

inline double uniform_radiance_response(const Camera& camera, int px, int py, int n = 8) {
    const Vec3 axis = camera.axis();
    auto cos4 = [&](const Vec3& x_sensor, const Vec3& x0) {
        const double c = dot(normalize(x0 - x_sensor), axis);
        return c * c * c * c;
    };
    // The lens in polar coordinates with rings of equal area (midpoint rule in r^2).
    const Vec3 right = normalize(camera.sensor_point(0, 0) - camera.sensor_point(1, 0));
    const Vec3 up = cross(right, axis);
    const int rings = 2 * n, spokes = 4 * n;
    double sum = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const Vec3 x_sensor = camera.sensor_point(px + (i + 0.5) / n, py + (j + 0.5) / n);
            if (camera.is_pinhole()) {
                sum += cos4(x_sensor, camera.lens_center());  // one unit of aperture
                continue;
            }
            double lens = 0;
            for (int a = 0; a < rings; ++a)
                for (int b = 0; b < spokes; ++b) {
                    const double r = camera.lens_radius() * std::sqrt((a + 0.5) / rings);
                    const double phi = 2 * kPi * (b + 0.5) / spokes;
                    const Vec3 x0 = camera.lens_center() + right * (r * std::cos(phi)) + up * (r * std::sin(phi));
                    lens += cos4(x_sensor, x0);
                }
            sum += lens / (rings * spokes) * kPi * camera.lens_radius() * camera.lens_radius();
        }
    const double B = camera.sensor_to_lens();
    return camera.sensitivity() / (B * B) * (sum / (n * n)) * camera.pixel_area();
}

}  // namespace edubpt::testing
