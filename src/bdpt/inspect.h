// Chapter "reading the strategy grid": one BDPT sample
// taken apart. The lesson's BDPT (src/bdpt/lesson.cpp) traces the sample of one
// pixel and one pass with the random numbers the renderer gives it; this lists
// its eye subpath, its light subpath and every connection (s, t) the two allow:
// whether it was blocked or impossible, its unweighted contribution, every p_i of
// the path it makes, its MIS weight under power, balance and uniform, and what it
// added to which pixel. The viewer and `edubpt inspect` show it; the JSON schema
// of to_json() is in src/bdpt/inspect.md.
#pragma once
#include <array>
#include <iterator>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bdpt/bdpt.h"
#include "mis/mis.h"

namespace edubpt {

// Which sample: pixel (px, py) in pass `sample` (0, 1, ...), with the scene's
// seed; `heuristic` decides what the sample adds to the image.
struct InspectRequest {
    int px = 0, py = 0;
    std::int64_t sample = 0;
    Heuristic heuristic = Heuristic::Power;
};

// Where a point appears in the image, seen through the sample's lens point x0
// (the eye subpath's first vertex): continuous pixel coordinates (column, row).
// Outside the image (or behind the lens) it is drawn at the border with a mark.
struct ImagePoint {
    double fx = 0, fy = 0;
    bool in_image = false;  // 0 <= fx < width and 0 <= fy < height, in front of the lens
    bool behind = false;    // behind the lens plane: fx, fy give only a direction
};

// What a vertex is, for showing it: the lens, a light's y0, a surface, or a
// mirror or glass surface.
enum class VertexKind : std::uint8_t { Lens, Light, Surface, Specular };
const char* vertex_kind_name(VertexKind k);

// The weights are given for each heuristic of kBdptHeuristics (mis/mis.h), in its order.
constexpr int kInspectHeuristics = int(std::size(kBdptHeuristics));

// One strategy (s, t) of the sample: what the lesson decided (ConnectionRecord,
// bdpt.h: its status, the pixel it lands on and, when it contributes, its
// contribution, weight and what it added), and what the inspection adds: the
// path as indices into the sample's subpaths, both area pdfs of every vertex
// (from the geometry when the lesson did not get as far as computing them), and
// every strategy of that path with its weights under each heuristic.
struct InspectedConnection : ConnectionRecord {
    int crossing = -1;  // t = 0: index into SampleInspection::crossings
    // The complete path z_0 (on a light) ... z_k (on the lens), as indices: light
    // vertex y_i is {Light subpath, i}, eye vertex x_j is {Eye, j}, a lens crossing
    // {Crossing, index}.
    enum class Side : std::uint8_t { Light, Eye, Crossing };
    struct Ref { Side side; int index; };
    std::vector<Ref> vertices;
    // The connecting segment: from y_{s-1} to x_{t-1} (s, t >= 1), to the lens
    // crossing (t = 0); none for s = 0.
    std::optional<Ref> from, to;
    std::vector<double> p;        // p_i, i = 0 .. k + 1 (0 where strategy i is impossible)
    std::vector<bool> possible;   // strategy_possible(pdfs, i) and p_i > 0
    // MIS weights of every strategy i of the path, per heuristic (kBdptHeuristics);
    // weights[h][s] is this connection's.
    std::array<std::vector<double>, kInspectHeuristics> weights;
    bool splat() const { return strategy.t <= 1; }  // onto the pixel its path images
    double weight_under(Heuristic h) const;
};

struct SampleInspection {
    std::string scene_source;
    InspectRequest request;
    int width = 0, height = 0;
    std::uint64_t seed = 0;
    Subpath eye, light;                   // the lesson's subpaths of the sample
    std::vector<LensCrossing> crossings;  // and its light subpath's lens crossings
    std::vector<InspectedConnection> connections;
    Vec3 own_value;  // what the sample returned for its own pixel (t >= 2)
    struct Splat { int px, py; Vec3 value; };
    std::vector<Splat> splats;  // what it splatted onto other pixels (t <= 1), as the render loop gets it
    // For drawing: the scene and the camera.
    std::vector<Sphere> spheres;
    CameraSettings camera;
    bool pinhole = false;

    using Ref = InspectedConnection::Ref;
    // A vertex of the sample (a lens crossing is a lens vertex), what it is, the
    // throughput it carries, and where it appears in the image seen through the
    // eye subpath's lens point x0.
    PathPoint point(const Ref& r) const;
    VertexKind kind(const Ref& r) const;
    Vec3 throughput(const Ref& r) const;
    ImagePoint image(const Ref& r) const;
};

// Inspect one sample. `scene` must be prepared (Scene::prepare). Throws
// std::invalid_argument when the pixel is outside the image or the sample < 0.
SampleInspection inspect_sample(const Scene& scene, const InspectRequest& request);

// Where the camera images point q seen through lens point x0 (ImagePoint above).
ImagePoint image_point(const Camera& camera, const Vec3& x0, const Vec3& q);

// The inspection as JSON text (schema: src/bdpt/inspect.md), and as a table.
std::string inspection_json(const SampleInspection& inspection);
std::string inspection_table(const SampleInspection& inspection);

}  // namespace edubpt
