// Times the lecture's original code (https://github.com/githole/edubpt, not part of
// this project) on the scene and camera of scenes/cornell.toml, for tools/bench-original.
// Compiled against a checkout of it: its Camera and render functions, called unchanged.
//   driver bdpt|pt|lt SAMPLES_PER_PIXEL THREADS [WIDTH HEIGHT [IMAGE.pfm]]
// prints one line, "bdpt 0.27 M samples/s (...)", "pt 2.5 M paths/s (...)" or
// "lt 2.1 M light paths/s (...)", and with IMAGE.pfm writes the image the original
// saved (its own file is an 8-bit PPM) as linear floats, for the equal-time error.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

// The original's image writer first, so that its include guard keeps render.h from
// defining it again: render.h's calls to save_ppm_file() then reach save_image() below.
#include "ppm.h"

namespace edubpt {
void save_image(const std::string& original_file, const Color* image, int width, int height);
}
#define save_ppm_file save_image
#include "render.h"
#undef save_ppm_file

namespace {
const char* g_image_path = nullptr;  // IMAGE.pfm, or none
}

namespace edubpt {
// The image the original saves (row 0 at the top, turned the right way round by
// render.h), in PFM: little endian floats, the bottom row first.
void save_image(const std::string&, const Color* image, int width, int height) {
    if (!g_image_path) return;
    FILE* f = std::fopen(g_image_path, "wb");
    if (!f) {
        std::fprintf(stderr, "%s: cannot write\n", g_image_path);
        std::exit(1);
    }
    std::fprintf(f, "PF\n%d %d\n-1.0\n", width, height);
    for (int y = height - 1; y >= 0; --y)
        for (int x = 0; x < width; ++x) {
            const Color& c = image[y * width + x];
            const float rgb[3] = {float(c.x), float(c.y), float(c.z)};
            std::fwrite(rgb, sizeof(float), 3, f);
        }
    if (std::fclose(f) != 0) {
        std::fprintf(stderr, "%s: cannot write\n", g_image_path);
        std::exit(1);
    }
}
}  // namespace edubpt

int main(int argc, char** argv) {
    const bool known = argc >= 2 && (std::strcmp(argv[1], "bdpt") == 0 || std::strcmp(argv[1], "pt") == 0 ||
                                     std::strcmp(argv[1], "lt") == 0);
    if (!known || (argc != 4 && argc != 6 && argc != 7)) {
        std::fprintf(stderr, "usage: %s bdpt|pt|lt SAMPLES_PER_PIXEL THREADS [WIDTH HEIGHT [IMAGE.pfm]]\n", argv[0]);
        return 2;
    }
    const std::string algo = argv[1];
    const int spp = std::atoi(argv[2]), threads = std::atoi(argv[3]);
    const int width = argc >= 6 ? std::atoi(argv[4]) : 640, height = argc >= 6 ? std::atoi(argv[5]) : 480;
    if (argc == 7) g_image_path = argv[6];
    // scenes/cornell.toml's camera: sensor centre, axis, up, sensor height, sensor to
    // lens (B), lens to the plane in focus (A), lens radius, sensitivity.
    const edubpt::Camera camera(width, height, edubpt::Vec(50.0, 40.8, 220.0),
                                normalize(edubpt::Vec(0.0, 0.0, -1.0)), edubpt::Vec(0.0, 1.0, 0.0), 30.0,
                                30.0, 140.0, 5.0, 28.0, spp);
    const auto start = std::chrono::steady_clock::now();
    if (algo == "bdpt")
        edubpt::render_by_bidirectional_pathtracing(camera, threads);  // spp / threads passes per thread
    else if (algo == "pt")
        edubpt::render_by_pathtracing(camera, threads);
    else
        edubpt::render_by_lighttracing(camera, threads);  // spp * pixels / threads light paths per thread
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Its BDPT runs spp / threads passes on each thread, its light tracer
    // spp * pixels / threads paths: the samples it really took.
    const double pixels = double(width) * height;
    const double samples = algo == "bdpt" ? pixels * (spp / threads) * threads
                           : algo == "pt" ? pixels * spp
                                          : double((long long)(spp * pixels) / threads * threads);
    const char* unit = algo == "bdpt" ? "samples" : algo == "pt" ? "paths" : "light paths";
    std::printf("%s %.4f M %s/s (%.0f samples per pixel in %.2f s, %d threads)\n", algo.c_str(),
                samples / seconds * 1e-6, unit, samples / pixels, seconds, threads);
    return 0;
}
