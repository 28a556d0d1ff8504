#include "viewer/session.h"

#include <algorithm>
#include <chrono>

#include "app/algorithms.h"
#include "convergence/convergence.h"
#include "viewer/backend.h"

namespace edubpt::viewer {

namespace {

// A snapshot before the first pass of a restart shows the images of `before`.
void keep_images(Snapshot& s, const Snapshot& before) {
    s.mean = before.mean;
    s.tiles = before.tiles;
    s.enlarged = before.enlarged;
    s.enlarged_image = before.enlarged_image;
    s.probe = before.probe;
}

}  // namespace

const char* tile_kind_name(TileKind k) {
    switch (k) {
    case TileKind::Weighted: return "weighted";
    case TileKind::Unweighted: return "unweighted";
    case TileKind::Weight: return "weight";
    }
    return "?";
}

Session::Session(Scene scene) : base_scene_(std::move(scene)) {
    snapshot_ = std::make_shared<Snapshot>();
}

Session::~Session() {
    {
        std::lock_guard lock(mutex_);
        requests_.quit = true;
        ++requests_.version;
    }
    cancel_ = true;
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

ViewerSettings Session::defaults_for(const Scene& scene) {
    ViewerSettings s;
    s.algorithm = "bdpt";
    s.max_path_length = scene.render.max_path_length;
    s.focus_distance = scene.camera.lens_to_object_plane;
    s.lens_radius = scene.camera.lens_radius;
    s.seed = scene.render.seed;
    s.sampler = scene.render.sampler;
    return s;
}

std::vector<std::string> Session::available_algorithms() {
    std::vector<std::string> names;
    for (const auto& a : algorithms()) names.push_back(a.name);
    if (std::find(names.begin(), names.end(), "bdpt") == names.end()) names.push_back("bdpt");
    return names;
}

void Session::start(const ViewerSettings& settings) {
    {
        std::lock_guard lock(mutex_);
        requests_.settings = settings;
        requests_.restart = true;
        ++requests_.version;
    }
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    wake_.notify_all();
}

void Session::restart(const ViewerSettings& settings) {
    {
        std::lock_guard lock(mutex_);
        requests_.settings = settings;
        requests_.restart = true;
        ++requests_.version;
    }
    cancel_ = true;  // stop the pass in flight: restarting is quick
    wake_.notify_all();
}

void Session::reset() {
    ViewerSettings s;
    {
        std::lock_guard lock(mutex_);
        s = requests_.settings;
    }
    restart(s);
}

void Session::set_paused(bool paused) {
    {
        std::lock_guard lock(mutex_);
        requests_.paused = paused;
        ++requests_.version;
    }
    wake_.notify_all();
}

void Session::request_probe(int x, int y) {
    {
        std::lock_guard lock(mutex_);
        if (requests_.probe_x == x && requests_.probe_y == y) return;
        requests_.probe_x = x;
        requests_.probe_y = y;
        ++requests_.version;
    }
    wake_.notify_all();
}

void Session::request_tiles(TileKind kind, std::optional<Strategy> enlarged, int tile_width) {
    {
        std::lock_guard lock(mutex_);
        if (requests_.kind == kind && requests_.enlarged == enlarged && requests_.tile_width == tile_width) return;
        requests_.kind = kind;
        requests_.enlarged = enlarged;
        requests_.tile_width = std::max(8, tile_width);
        ++requests_.version;
    }
    wake_.notify_all();
}

void Session::set_reference(const std::string& path) {
    Image image = read_image(path);
    if (const std::string bad = first_bad_pixel(image); !bad.empty())
        throw std::runtime_error(path + ": " + bad + ": a reference must be finite and not negative");
    set_reference(std::move(image), path);
}

void Session::set_reference(Image image, const std::string& name) {
    {
        std::lock_guard lock(mutex_);
        requests_.reference = std::make_shared<const Image>(std::move(image));
        requests_.reference_path = name;
        ++requests_.version;
    }
    wake_.notify_all();
}

// ANCHOR: snapshot
// The interface's side: a pointer copy under a mutex that the render thread
// holds only as long as it takes to swap in a new snapshot (publish, below).
std::shared_ptr<const Snapshot> Session::snapshot() const {
    std::lock_guard lock(snapshot_mutex_);
    return snapshot_;
}
// ANCHOR_END: snapshot

bool Session::wait_until_done(double seconds) const {
    std::unique_lock lock(snapshot_mutex_);
    return snapshot_cv_.wait_for(lock, std::chrono::duration<double>(seconds),
                                 [&] { return snapshot_->done || !snapshot_->error.empty(); });
}

void Session::run() {
    for (;;) {
        const Requests req = next_requests();
        if (req.quit) return;
        if (req.restart) restart_backend(req);
        else if (rendering(req)) render_step(req);
        else publish(req, target_reached(req.settings));  // paused, done or failed: answer the requests
    }
}

Session::Requests Session::next_requests() {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] {
        return requests_.quit || requests_.restart || requests_.version != published_version_ ||
               rendering(requests_);
    });
    Requests req = requests_;
    requests_.restart = false;
    if (req.restart) cancel_ = false;
    return req;
}

bool Session::target_reached(const ViewerSettings& settings) const {
    return backend_ && settings.target_passes > 0 && backend_->passes() >= settings.target_passes;
}

bool Session::rendering(const Requests& req) const {
    return backend_ && !req.paused && !target_reached(req.settings) && error_.empty();
}

void Session::restart_backend(const Requests& req) {
    ++generation_;
    seconds_ = 0;
    history_.clear();
    error_.clear();
    backend_.reset();
    try {
        backend_ = make_backend(apply_settings(base_scene_, req.settings), req.settings);
    } catch (const std::exception& e) {
        error_ = e.what();
    }
    publish(req, false);
}

// ANCHOR: render_step
void Session::render_step(const Requests& req) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const bool ok = backend_->render_pass(cancel_);
    seconds_ += std::chrono::duration<double>(clock::now() - t0).count();
    if (!ok) return;  // cancelled: a restart is waiting
    const bool done = target_reached(req.settings);
    // Snapshots at most every 1/15 s while running, and at most a fifth of
    // the time (they copy the per-strategy buffers); always at the end.
    const auto gap = std::max<clock::duration>(std::chrono::milliseconds(66), 4 * last_publish_cost_);
    if (done || req.version != published_version_ || clock::now() - last_publish_ > gap) publish(req, done);
}
// ANCHOR_END: render_step

void Session::publish(const Requests& req, bool done) {
    const auto t0 = std::chrono::steady_clock::now();
    auto s = std::make_shared<Snapshot>();
    s->generation = generation_;
    s->serial = ++serial_;
    s->settings = req.settings;
    s->paused = req.paused;
    s->done = done;
    s->error = error_;
    s->seconds = seconds_;
    s->probe_x = req.probe_x;
    s->probe_y = req.probe_y;
    s->tile_kind = req.kind;
    if (backend_) {
        if (const AlgorithmInfo* a = find_algorithm(req.settings.algorithm)) s->algorithm_unit = a->unit;
        s->passes = backend_->passes();
        s->counters = backend_->counters();
        s->samples_per_second = seconds_ > 0 ? double(s->counters.samples) / seconds_ : 0;
        s->mean = backend_->mean();
        s->has_strategies = backend_->has_strategies();
        if (s->has_strategies) add_strategies(*s, req);
        if (req.reference) add_error(*s, req);
    }
    if (!s->error.empty()) last_with_images_.reset();
    else if (s->passes > 0) last_with_images_ = s;
    else if (last_with_images_) keep_images(*s, *last_with_images_);
    last_publish_cost_ = std::chrono::steady_clock::now() - t0;
    s->snapshot_ms = std::chrono::duration<double, std::milli>(last_publish_cost_).count();
    {
        std::lock_guard lock(snapshot_mutex_);
        snapshot_ = std::move(s);
    }
    snapshot_cv_.notify_all();
    published_version_ = req.version;
    last_publish_ = std::chrono::steady_clock::now();
}

// The tiles of the kind asked for, the enlarged tile and the probed pixel's strategies.
void Session::add_strategies(Snapshot& s, const Requests& req) const {
    s.max_length_shown = backend_->max_length_shown();
    const auto strategies = backend_->strategies();
    std::vector<Image> tiles = backend_->strategy_tiles(req.kind, req.tile_width);
    for (int i = 0; i < int(strategies.size()) && i < int(tiles.size()); ++i) {
        if (strategies[i] == req.enlarged) {
            s.enlarged = i;
            s.enlarged_image = backend_->strategy_image(i, req.kind);
        }
        s.tiles.push_back({strategies[i], std::move(tiles[i])});
    }
    if (req.probe_x >= 0 && req.probe_y >= 0 && req.probe_x < s.mean.width && req.probe_y < s.mean.height) {
        s.probe = backend_->pixel_strategies(req.probe_x, req.probe_y);
        s.probe_longer = backend_->longer_paths_at(req.probe_x, req.probe_y);
    }
}

// The error against the reference: a point of the history at every new pass, the map.
void Session::add_error(Snapshot& s, const Requests& req) {
    s.has_reference = true;
    const Image& ref = *req.reference;
    if (ref.width == s.mean.width && ref.height == s.mean.height) {
        if (s.passes > 0 && (history_.empty() || history_.back().passes != s.passes)) {
            const ErrorMetrics e = measure_error(s.mean, {}, ref, {});
            history_.push_back({seconds_, s.passes, e.rel_mse, e.rmse});
        }
        s.error_map = relative_error_map(s.mean, ref);
    } else if (s.error.empty()) {
        s.error = "reference " + req.reference_path + " is " + std::to_string(ref.width) + "x" +
                  std::to_string(ref.height) + ", the image " + std::to_string(s.mean.width) + "x" +
                  std::to_string(s.mean.height);
    }
    s.error_history = history_;
}

}  // namespace edubpt::viewer
