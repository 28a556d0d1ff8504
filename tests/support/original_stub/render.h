// A stand-in for the lecture's original render.h (https://github.com/githole/edubpt),
// with the same names and signatures that tools/original/driver.cpp calls, for the
// test of tools/bench-original (test_cli.cpp). Its renderers only count.
#pragma once
#include <cmath>

namespace edubpt {

struct Vec {
    double x, y, z;
    Vec(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
};
inline Vec normalize(const Vec& v) {
    const double l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return {v.x / l, v.y / l, v.z / l};
}

struct Camera {
    int samples_per_pixel;
    Camera(int, int, const Vec&, const Vec&, const Vec&, double, double, double, double, double, int spp)
        : samples_per_pixel(spp) {}
};

// Some work per sample (100 dependent additions, a few M samples/s), so that the
// rates are finite and of the order of edubpt's.
inline void count_samples(const Camera& camera) {
    volatile double sum = 0;
    for (long i = 0; i < 100L * 640 * 480 * camera.samples_per_pixel; ++i) sum = sum + 1.0;
}
inline void render_by_bidirectional_pathtracing(const Camera& camera, int) { count_samples(camera); }
inline int render_by_pathtracing(const Camera& camera, int) { count_samples(camera); return 0; }

}  // namespace edubpt
