// The viewer's render session: renders progressively in a background thread,
// one pass at a time, and publishes immutable snapshots that the interface
// picks up without ever waiting on rendering (chapter "reading the strategy grid").
// Nothing here knows about ImGui or OpenGL: the tests drive it directly.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/algorithms.h"
#include "bdpt/strategies.h"
#include "core/film.h"
#include "core/image.h"
#include "core/render_loop.h"
#include "core/scene.h"
#include "mis/mis.h"

namespace edubpt::viewer {

// What restarts the accumulation when it changes.
struct ViewerSettings {
    std::string algorithm = "bdpt";
    Heuristic heuristic = Heuristic::Power;
    CodePath code = CodePath::Engine;  // the lesson's code or the engine's: the same image to 1e-9
    int max_path_length = 0;       // 0: no limit (Russian roulette only)
    double focus_distance = 140;   // A, lens to the plane in focus
    double lens_radius = 5;        // 0: pinhole
    bool keep_brightness = true;   // scale the sensitivity with the aperture area
    std::uint64_t seed = 1;
    Sampler sampler = Sampler::Independent;
    int threads = 0;               // 0: all cores
    std::int64_t target_passes = 0;  // stop after this many passes (0: run until paused)
    int grid_length = 5;           // per-strategy images for path lengths 1 .. grid_length

    bool operator==(const ViewerSettings&) const = default;
};

// Which image of a strategy the grid shows.
enum class TileKind { Weighted, Unweighted, Weight };
const char* tile_kind_name(TileKind k);

struct StrategyTile {
    Strategy strategy;
    Image image;  // downsampled, of the requested TileKind
};

// relMSE and RMSE as `edubpt converge` measures them (measure_error, src/convergence/convergence.h),
// against a reference without its variance.
struct ErrorPoint {
    double seconds;
    std::int64_t passes;
    double relmse, rmse;
};

// Everything the interface shows, as of one moment. Immutable once published.
// After a restart, until its first pass, a snapshot keeps the images of the last
// one that had a pass (the image, the tiles, the enlarged tile, the probe): the
// screen shows the old images, not black ones, while the new render starts.
struct Snapshot {
    std::uint64_t generation = 0;  // increases at every restart
    std::uint64_t serial = 0;      // increases at every snapshot
    ViewerSettings settings;
    std::string algorithm_unit = "samples";  // what one pixel sample is: AlgorithmInfo::unit
    std::int64_t passes = 0;
    double seconds = 0;            // rendering time, pauses excluded
    double samples_per_second = 0;
    SampleCounters counters;
    bool paused = false, done = false;
    std::string error;             // why rendering could not start, if it could not
    double snapshot_ms = 0;        // what making this snapshot cost the render thread

    Image mean;                    // the running image, full resolution
    bool has_strategies = false;   // false for algorithms without per-strategy images
    int max_length_shown = 0;      // rows of the grid: path lengths 1..max_length_shown
    TileKind tile_kind = TileKind::Weighted;
    std::vector<StrategyTile> tiles;
    int enlarged = -1;             // index into tiles, or -1
    Image enlarged_image;          // full resolution

    int probe_x = -1, probe_y = -1;  // the inspected pixel
    std::vector<StrategyPixel> probe;
    Vec3 probe_longer;             // weighted, paths longer than the grid

    bool has_reference = false;
    std::vector<ErrorPoint> error_history;
    Image error_map;               // per-pixel relative squared error
};

// The per-strategy view of a renderer, when it has one.
class Backend;

class Session {
public:
    // `scene` as loaded; its camera and render settings give the defaults.
    explicit Session(Scene scene);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    static ViewerSettings defaults_for(const Scene& scene);
    static std::vector<std::string> available_algorithms();
    static bool algorithm_has_strategies(const std::string& name);

    void start(const ViewerSettings& settings);
    void restart(const ViewerSettings& settings);  // no-op if unchanged, unless forced
    void reset();                                  // restart with the same settings
    void set_paused(bool paused);
    void request_probe(int x, int y);
    void request_tiles(TileKind kind, std::optional<Strategy> enlarged, int tile_width);
    // Load a reference image (PFM or EXR); throws std::runtime_error.
    void set_reference(const std::string& path);
    void set_reference(Image image, const std::string& name);

    // The latest snapshot: a pointer swap under a mutex, never waits on a pass.
    std::shared_ptr<const Snapshot> snapshot() const;
    // Block until the render has reached its target (or `seconds` elapsed).
    bool wait_until_done(double seconds) const;

    const Scene& scene() const { return base_scene_; }

private:
    struct Requests {
        ViewerSettings settings;
        bool restart = false;
        bool paused = false;
        bool quit = false;
        int probe_x = -1, probe_y = -1;
        TileKind kind = TileKind::Weighted;
        std::optional<Strategy> enlarged;
        int tile_width = 128;
        std::shared_ptr<const Image> reference;
        std::string reference_path;
        std::uint64_t version = 0;  // bumps at every request: a snapshot is due
    };
    // The render thread: it waits for a request or a pass to render, restarts,
    // renders one pass, or publishes a snapshot that answers the requests.
    void run();
    Requests next_requests();
    bool target_reached(const ViewerSettings& settings) const;
    bool rendering(const Requests& req) const;
    void restart_backend(const Requests& req);
    void render_step(const Requests& req);
    void publish(const Requests& req, bool done);
    void add_strategies(Snapshot& s, const Requests& req) const;
    void add_error(Snapshot& s, const Requests& req);

    Scene base_scene_;
    mutable std::mutex mutex_;
    mutable std::condition_variable wake_;
    Requests requests_;
    std::atomic<bool> cancel_{false};
    std::shared_ptr<const Snapshot> snapshot_;
    mutable std::mutex snapshot_mutex_;
    mutable std::condition_variable snapshot_cv_;
    std::thread thread_;

    // Owned by the render thread.
    std::unique_ptr<Backend> backend_;
    std::string error_;  // why the backend could not be made
    std::uint64_t generation_ = 0, serial_ = 0;
    std::uint64_t published_version_ = ~0ull;  // of the requests the last snapshot answers
    double seconds_ = 0;
    std::vector<ErrorPoint> history_;
    std::chrono::steady_clock::time_point last_publish_{};
    std::chrono::steady_clock::duration last_publish_cost_{};
    std::shared_ptr<const Snapshot> last_with_images_;  // the last snapshot with a pass
};

}  // namespace edubpt::viewer
