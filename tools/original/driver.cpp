// Times the lecture's original code (https://github.com/githole/edubpt, not part of
// this project) on the scene and camera of scenes/cornell.toml, for tools/bench-original.
// Compiled against a checkout of it: its Camera and render functions, called unchanged.
//   driver bdpt|pt SAMPLES_PER_PIXEL THREADS
// prints one line, "bdpt 0.27 M samples/s (...)" or "pt 2.5 M paths/s (...)".
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "render.h"

int main(int argc, char** argv) {
    if (argc != 4 || (std::strcmp(argv[1], "bdpt") != 0 && std::strcmp(argv[1], "pt") != 0)) {
        std::fprintf(stderr, "usage: %s bdpt|pt SAMPLES_PER_PIXEL THREADS\n", argv[0]);
        return 2;
    }
    const bool bdpt = std::strcmp(argv[1], "bdpt") == 0;
    const int spp = std::atoi(argv[2]), threads = std::atoi(argv[3]);
    const int width = 640, height = 480;
    // scenes/cornell.toml's camera: sensor centre, axis, up, sensor height, sensor to
    // lens (B), lens to the plane in focus (A), lens radius, sensitivity.
    const edubpt::Camera camera(width, height, edubpt::Vec(50.0, 40.8, 220.0),
                                normalize(edubpt::Vec(0.0, 0.0, -1.0)), edubpt::Vec(0.0, 1.0, 0.0), 30.0,
                                30.0, 140.0, 5.0, 28.0, spp);
    const auto start = std::chrono::steady_clock::now();
    if (bdpt)
        edubpt::render_by_bidirectional_pathtracing(camera, threads);  // spp / threads passes per thread
    else
        edubpt::render_by_pathtracing(camera, threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Its BDPT runs spp / threads passes on each thread: the samples it really took.
    const long long passes = bdpt ? (long long)(spp / threads) * threads : spp;
    const double samples = double(width) * height * passes;
    std::printf("%s %.4f M %s/s (%lld samples per pixel in %.2f s, %d threads)\n", argv[1],
                samples / seconds * 1e-6, bdpt ? "samples" : "paths", passes, seconds, threads);
    return 0;
}
