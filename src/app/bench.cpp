#include "app/bench.h"

#include <fstream>
#include <sstream>
#include <thread>

#include "app/algorithms.h"
#include "core/progress.h"
#include "core/scene_file.h"

namespace edubpt {

namespace {
std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}
}  // namespace

void add_bench_options(CLI::App& app, BenchArgs& a) {
    app.add_option("scene", a.scene, "scene file")->capture_default_str();
    app.add_option("--seconds", a.seconds, "time per measurement")->capture_default_str();
    app.add_option("--threads", a.threads, "threads (0: all cores)")->capture_default_str();
    app.add_option("--algos", a.algos, "comma-separated algorithms to measure")->capture_default_str();
}

int run_bench(const BenchArgs& a) {
    Scene scene = load_scene(a.scene);
    const Camera camera(scene.camera);
    const int threads = resolve_threads(a.threads);
    std::printf("machine: %s, %u hardware threads; using %d threads\n", cpu_model().c_str(),
                std::thread::hardware_concurrency(), threads);
    std::printf("scene: %s at %dx%d\n", a.scene.c_str(), camera.width(), camera.height());
    std::stringstream list(a.algos);
    std::string name;
    while (std::getline(list, name, ',')) {
        const AlgorithmInfo* info = find_algorithm(name);
        if (!info) throw std::invalid_argument("--algos: unknown algorithm \"" + name + "\"");
        RenderOptions options;
        options.seconds = a.seconds;
        options.threads = threads;
        const RenderResult r = render_passes(camera.width(), camera.height(), options,
                                             make_estimator(name, scene, camera));
        const double per_second = double(r.counters.samples) / r.seconds;
        std::printf("%-5s %10.3f M %s/s   %8.1f M rays/s   (%lld passes in %.2f s)\n", name.c_str(),
                    per_second / 1e6, info->unit.c_str(), double(r.counters.rays) / r.seconds / 1e6,
                    static_cast<long long>(r.film.passes()), r.seconds);
    }
    return 0;
}

}  // namespace edubpt
