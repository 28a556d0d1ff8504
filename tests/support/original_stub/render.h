// A stand-in for the lecture's original render.h (https://github.com/githole/edubpt),
// with the same names and signatures that tools/original/driver.cpp calls, for the
// test of tools/bench-original (test_cli.cpp). Its renderers only count, and save a
// grey image of the camera's size, as the original saves its own.
#pragma once
#include <cmath>
#include <vector>

#include "ppm.h"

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
    int image_width_px, image_height_px, samples_per_pixel;
    Camera(int width, int height, const Vec&, const Vec&, const Vec&, double, double, double, double, double, int spp)
        : image_width_px(width), image_height_px(height), samples_per_pixel(spp) {}
};

// Some work per sample (100 dependent additions, a few M samples/s), so that the
// rates are finite and of the order of edubpt's; then the image.
inline void count_samples(const Camera& camera, const char* file) {
    volatile double sum = 0;
    const long pixels = long(camera.image_width_px) * camera.image_height_px;
    for (long i = 0; i < 100L * pixels * camera.samples_per_pixel; ++i) sum = sum + 1.0;
    const std::vector<Color> image(pixels, Color{0.5, 0.5, 0.5});
    save_ppm_file(file, image.data(), camera.image_width_px, camera.image_height_px);
}
inline void render_by_bidirectional_pathtracing(const Camera& camera, int) { count_samples(camera, "image_bpt.ppm"); }
inline int render_by_pathtracing(const Camera& camera, int) {
    count_samples(camera, "image_pt.ppm");
    return 0;
}
inline void render_by_lighttracing(const Camera& camera, int) { count_samples(camera, "image_lt.ppm"); }

}  // namespace edubpt
