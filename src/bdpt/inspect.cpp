// One BDPT sample taken apart (src/bdpt/inspect.h): the lesson traces it, and
// its two hooks (BdptSettings::inspect_subpaths and ::inspect) hand over its
// subpaths and what it decided for every strategy; this adds each path's pdfs
// and every weight of its strategies.
#include "bdpt/inspect.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/material.h"

namespace edubpt {

const char* vertex_kind_name(VertexKind k) {
    switch (k) {
    case VertexKind::Lens: return "lens";
    case VertexKind::Light: return "light";
    case VertexKind::Surface: return "surface";
    case VertexKind::Specular: return "specular";
    }
    return "?";
}

double InspectedConnection::weight_under(Heuristic h) const {
    for (int i = 0; i < kInspectHeuristics; ++i)
        if (kBdptHeuristics[i] == h) return weights[i][strategy.s];
    throw std::invalid_argument("inspection: weights are listed for power, balance and uniform only");
}

namespace {
using Side = InspectedConnection::Side;
using Ref = InspectedConnection::Ref;

const Vertex& subpath_vertex(const SampleInspection& in, const Ref& r) {
    return r.side == Side::Light ? in.light.at(r.index) : in.eye.at(r.index);
}
}  // namespace

PathPoint SampleInspection::point(const Ref& r) const {
    if (r.side != Side::Crossing) return subpath_vertex(*this, r).point;
    return {crossings.at(r.index).x0, Camera(camera).axis(), -1, VertexRole::Lens};
}

VertexKind SampleInspection::kind(const Ref& r) const {
    if (r.side == Side::Crossing) return VertexKind::Lens;
    const Vertex& v = subpath_vertex(*this, r);
    switch (v.point.role) {
    case VertexRole::Lens: return VertexKind::Lens;
    case VertexRole::Light: return VertexKind::Light;
    case VertexRole::Surface: break;
    }
    return v.specular ? VertexKind::Specular : VertexKind::Surface;
}

Vec3 SampleInspection::throughput(const Ref& r) const {
    return r.side == Side::Crossing ? crossings.at(r.index).throughput : subpath_vertex(*this, r).throughput;
}

ImagePoint SampleInspection::image(const Ref& r) const {
    if (kind(r) == VertexKind::Lens) return {};
    return image_point(Camera(camera), eye.front().point.p, point(r).p);
}

// The thin lens as Camera::project has it, without the sensor's bounds: through
// x0 to the object plane, through the lens centre back to the sensor; then
// sensor_point() inverted from three of its values.
ImagePoint image_point(const Camera& camera, const Vec3& x0, const Vec3& q) {
    ImagePoint out;
    Vec3 d = q - x0;
    const double axial = glm::dot(d, camera.axis());
    out.behind = !(axial > 0);
    if (out.behind) d += camera.axis() * (1e-9 * glm::length(d) - axial);  // only the direction is kept
    const double a = camera.lens_to_object_plane(), b = camera.sensor_to_lens();
    const Vec3 focus = x0 + d * (a / glm::dot(d, camera.axis()));
    const Vec3 sensor = camera.lens_center() + (camera.lens_center() - focus) * (b / a);
    const Vec3 origin = camera.sensor_point(0, 0);
    const Vec3 ex = camera.sensor_point(1, 0) - origin, ey = camera.sensor_point(0, 1) - origin;
    out.fx = glm::dot(sensor - origin, ex) / glm::dot(ex, ex);
    out.fy = glm::dot(sensor - origin, ey) / glm::dot(ey, ey);
    out.in_image = !out.behind && out.fx >= 0 && out.fx < camera.width() && out.fy >= 0 && out.fy < camera.height();
    return out;
}

namespace {

// p_i of every strategy i of the path (lecture Part 6: prod light[j < i] prod
// eye[j >= i]), and the MIS weights of each under the three heuristics.
void fill_strategies(InspectedConnection& c) {
    const PathPdfs& pdfs = c.pdfs;
    const int k = pdfs.length();
    const std::vector<double> p = strategy_pdfs(pdfs);
    c.p.assign(k + 2, 0.0);
    c.possible.assign(k + 2, false);
    for (int i = 0; i <= k + 1; ++i) {
        c.possible[i] = p[i] > 0;  // possible, and no zero pdf (a pinhole's lens)
        if (c.possible[i]) c.p[i] = p[i];
    }
    for (int h = 0; h < kInspectHeuristics; ++h) {
        c.weights[h].assign(k + 2, 0.0);
        for (int i = 0; i <= k + 1; ++i)
            if (c.possible[i]) c.weights[h][i] = mis_weight(pdfs, i, kBdptHeuristics[h]);
    }
}

void check_request(const Camera& camera, const InspectRequest& request) {
    if (request.px < 0 || request.px >= camera.width() || request.py < 0 || request.py >= camera.height())
        throw std::invalid_argument("pixel (" + std::to_string(request.px) + ", " + std::to_string(request.py) +
                                    ") is outside the " + std::to_string(camera.width()) + "x" +
                                    std::to_string(camera.height()) + " image");
    if (request.sample < 0) throw std::invalid_argument("the sample number must be >= 0");
    if (request.heuristic == Heuristic::Maximum)
        throw std::invalid_argument("the BDPT's ratio recurrence supports power, balance and uniform");
}

// ANCHOR: inspect_replay
// The sample again, traced by the lesson's BDPT from the render loop's stream
// for this pixel and pass (render_passes); its hooks hand over the subpaths and
// every strategy's record, in the order the lesson takes them.
struct Replay {
    Subpath eye, light;
    std::vector<LensCrossing> crossings;
    std::vector<ConnectionRecord> records;
    Vec3 own;
    SplatBuffer splats;
};

Replay replay(const Scene& scene, const Camera& camera, const InspectRequest& request) {
    Replay out;
    BdptSettings settings;
    settings.heuristic = request.heuristic;
    settings.inspect_subpaths = [&out](const Subpath& eye, const Subpath& light,
                                       const std::vector<LensCrossing>& crossings) {
        out.eye = eye;
        out.light = light;
        out.crossings = crossings;
    };
    settings.inspect = [&out](const ConnectionRecord& r) { out.records.push_back(r); };
    const BdptContext bc(scene, camera, settings);
    const std::uint64_t pixel = std::uint64_t(request.py) * camera.width() + request.px;
    Rng rng = Rng::for_pixel(scene.render.sampler, scene.render.seed, std::uint64_t(request.sample), pixel);
    SampleCounters counters;
    SampleContext ctx{rng, counters, out.splats, 0};
    out.own = bdpt_lesson_pixel(bc, request.px, request.py, ctx);
    return out;
}
// ANCHOR_END: inspect_replay

// The sample's scene, camera, subpaths and what it added; no connections yet.
SampleInspection inspection_of(const Scene& scene, const Camera& camera, const InspectRequest& request,
                               Replay& replayed) {
    SampleInspection in;
    in.scene_source = scene.source;
    in.request = request;
    in.width = camera.width();
    in.height = camera.height();
    in.seed = scene.render.seed;
    in.spheres = scene.spheres;
    in.camera = scene.camera;
    in.pinhole = camera.is_pinhole();
    in.own_value = replayed.own;
    for (const auto& e : replayed.splats.entries()) in.splats.push_back({e.px, e.py, e.value});
    in.eye = std::move(replayed.eye);
    in.light = std::move(replayed.light);
    in.crossings = std::move(replayed.crossings);
    return in;
}

// One of the lesson's records as the inspection shows it: its path as indices
// (z_0 = y_0 ... y_{s-1}, then x_{t-1} ... x_0, or the lens crossing for t = 0),
// its connecting segment, its pdfs (the lesson's, or from the path's geometry
// when it stopped before them) and every strategy of the path.
InspectedConnection inspected(const BdptContext& bc, const SampleInspection& in, const ConnectionRecord& r) {
    InspectedConnection c;
    static_cast<ConnectionRecord&>(c) = r;
    const auto [s, t] = r.strategy;
    const int light_vertices = t == 0 ? s - 1 : s;
    for (int j = 0; j < light_vertices; ++j) c.vertices.push_back({Side::Light, j});
    if (t == 0) {
        for (int i = 0; i < int(in.crossings.size()); ++i)
            if (in.crossings[i].from == s - 2) c.crossing = i;  // a segment crosses the lens once at most
        c.vertices.push_back({Side::Crossing, c.crossing});
    }
    for (int j = t - 1; j >= 0; --j) c.vertices.push_back({Side::Eye, j});
    if (s >= 1) {
        c.from = t == 0 ? Ref{Side::Light, s - 2} : Ref{Side::Light, s - 1};
        c.to = t == 0 ? Ref{Side::Crossing, c.crossing} : Ref{Side::Eye, t - 1};
    }
    if (c.path.empty()) {
        for (const Ref& v : c.vertices) c.path.push_back(in.point(v));
        c.path[0].role = VertexRole::Light;  // where light leaves, also for s = 0
        c.pdfs = path_pdfs(bc.scene, bc.camera, bc.lights, c.path);
    }
    fill_strategies(c);
    return c;
}

}  // namespace

SampleInspection inspect_sample(const Scene& scene, const InspectRequest& request) {
    const Camera camera(scene.camera);
    check_request(camera, request);
    Replay replayed = replay(scene, camera, request);
    const std::vector<ConnectionRecord> records = std::move(replayed.records);
    SampleInspection in = inspection_of(scene, camera, request, replayed);
    const BdptContext bc(scene, camera, BdptSettings{});
    for (const ConnectionRecord& r : records) in.connections.push_back(inspected(bc, in, r));
    return in;
}

// ---------------------------------------------------------------------------
// Output

namespace {

using Json = nlohmann::ordered_json;

Json vec(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json vertex_json(const SampleInspection& in, const Ref& r) {
    const PathPoint p = in.point(r);
    const VertexKind kind = in.kind(r);
    Json j;
    j["kind"] = vertex_kind_name(kind);
    j["position"] = vec(p.p);
    j["normal"] = vec(p.n);
    j["sphere"] = p.sphere;
    j["throughput"] = vec(in.throughput(r));
    if (kind != VertexKind::Lens) {
        const ImagePoint image = in.image(r);
        j["image"] = {{"x", image.fx}, {"y", image.fy}, {"in_image", image.in_image}, {"behind", image.behind}};
    }
    return j;
}

Json ref_json(const Ref& r) {
    const char* side = r.side == Side::Light ? "light" : r.side == Side::Eye ? "eye" : "crossing";
    return {{"subpath", side}, {"index", r.index}};
}

Json camera_json(const SampleInspection& in) {
    const Camera camera(in.camera);
    return {{"lens_center", vec(camera.lens_center())},
            {"axis", vec(camera.axis())},
            {"up", vec(in.camera.up)},
            {"sensor_center", vec(in.camera.sensor_center)},
            {"sensor_height", in.camera.sensor_height},
            {"sensor_width", in.camera.sensor_height * in.width / in.height},
            {"sensor_to_lens", camera.sensor_to_lens()},
            {"lens_to_object_plane", camera.lens_to_object_plane()},
            {"lens_radius", camera.lens_radius()},
            {"pinhole", in.pinhole}};
}

Json spheres_json(const std::vector<Sphere>& spheres) {
    Json out = Json::array();
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        const Sphere& s = spheres[i];
        const char* material = s.material == Material::Mirror ? "mirror" : s.material == Material::Glass ? "glass" : "diffuse";
        out.push_back({{"id", i},
                       {"name", s.name},
                       {"center", vec(s.center)},
                       {"radius", s.radius},
                       {"material", material},
                       {"reflectance", vec(s.reflectance)},
                       {"emission", vec(s.emission)}});
    }
    return out;
}

Json vertices_json(const SampleInspection& in, Side side) {
    const std::size_t n = side == Side::Eye ? in.eye.size() : side == Side::Light ? in.light.size() : in.crossings.size();
    Json out = Json::array();
    for (std::size_t i = 0; i < n; ++i) {
        Json v = vertex_json(in, {side, int(i)});
        if (side == Side::Crossing) v["from"] = in.crossings[i].from;
        out.push_back(v);
    }
    return out;
}

Json connection_json(const InspectedConnection& c) {
    Json x;
    const auto [s, t] = c.strategy;
    x["s"] = s;
    x["t"] = t;
    x["length"] = c.strategy.length();
    x["status"] = connection_status_name(c.status);
    x["blocked"] = c.status == ConnectionStatus::Blocked;
    Json path = Json::array();
    for (const Ref& r : c.vertices) path.push_back(ref_json(r));
    x["path"] = path;
    x["segment"] = c.from ? Json::array({ref_json(*c.from), ref_json(*c.to)}) : Json(nullptr);
    x["contribution"] = vec(c.contribution);
    x["pdf_light"] = c.pdfs.light;
    x["pdf_eye"] = c.pdfs.eye;
    Json specular = Json::array();
    for (unsigned char b : c.pdfs.specular) specular.push_back(bool(b));
    x["specular"] = specular;
    x["p"] = c.p;
    x["possible"] = c.possible;
    Json weights, all;
    for (int h = 0; h < kInspectHeuristics; ++h) {
        weights[heuristic_name(kBdptHeuristics[h])] = c.weights[h][s];
        all[heuristic_name(kBdptHeuristics[h])] = c.weights[h];
    }
    x["weight"] = weights;
    x["weights_of_path"] = all;
    x["weight_used"] = c.weight;
    x["splat"] = c.splat();
    x["added_to"] = c.px >= 0 ? Json::array({c.px, c.py}) : Json(nullptr);
    x["added"] = vec(c.added);
    return x;
}

Json splats_json(const std::vector<SampleInspection::Splat>& splats) {
    Json out = Json::array();
    for (const auto& s : splats) out.push_back({{"pixel", {s.px, s.py}}, {"value", vec(s.value)}});
    return out;
}

}  // namespace

std::string inspection_json(const SampleInspection& in) {
    Json j;
    j["scene"] = in.scene_source;
    j["pixel"] = {in.request.px, in.request.py};
    j["sample"] = in.request.sample;
    j["seed"] = in.seed;
    j["heuristic"] = heuristic_name(in.request.heuristic);
    j["image_size"] = {in.width, in.height};
    j["camera"] = camera_json(in);
    j["spheres"] = spheres_json(in.spheres);
    j["eye_subpath"] = vertices_json(in, Side::Eye);
    j["light_subpath"] = vertices_json(in, Side::Light);
    j["lens_crossings"] = vertices_json(in, Side::Crossing);
    Json connections = Json::array();
    for (const InspectedConnection& c : in.connections) connections.push_back(connection_json(c));
    j["connections"] = connections;
    j["own_value"] = vec(in.own_value);
    j["splats"] = splats_json(in.splats);
    return j.dump(1) + "\n";
}

std::string inspection_table(const SampleInspection& in) {
    std::ostringstream o;
    char b[256];
    std::snprintf(b, sizeof b, "%s: pixel (%d, %d), sample %lld, seed %llu, %s heuristic\n", in.scene_source.c_str(),
                  in.request.px, in.request.py, static_cast<long long>(in.request.sample),
                  static_cast<unsigned long long>(in.seed), heuristic_name(in.request.heuristic));
    o << b;
    auto list = [&](const char* name, char letter, Side side, std::size_t n) {
        o << name << " subpath:\n";
        for (std::size_t i = 0; i < n; ++i) {
            const Ref r{side, int(i)};
            const PathPoint p = in.point(r);
            std::snprintf(b, sizeof b, "  %c%zu %-8s sphere %2d  at (%8.3f, %8.3f, %8.3f)", letter, i,
                          vertex_kind_name(in.kind(r)), p.sphere, p.p.x, p.p.y, p.p.z);
            o << b;
            if (in.kind(r) != VertexKind::Lens) {
                const ImagePoint image = in.image(r);
                std::snprintf(b, sizeof b, "  image (%.1f, %.1f)%s", image.fx, image.fy,
                              image.in_image ? "" : image.behind ? " behind the lens" : " outside");
                o << b;
            }
            o << "\n";
        }
    };
    list("eye", 'x', Side::Eye, in.eye.size());
    list("light", 'y', Side::Light, in.light.size());
    for (std::size_t i = 0; i < in.crossings.size(); ++i) {
        const LensCrossing& c = in.crossings[i];
        std::snprintf(b, sizeof b, "lens crossing %zu: segment from y%d at (%.3f, %.3f, %.3f)\n", i, c.from, c.x0.x,
                      c.x0.y, c.x0.z);
        o << b;
    }
    o << "connections:\n   s  t  k  status          w_power w_balance w_uniform  contribution (unweighted RGB)    "
         "added to    added (RGB)\n";
    for (const InspectedConnection& c : in.connections) {
        const double wp = c.weight_under(Heuristic::Power), wb = c.weight_under(Heuristic::Balance),
                     wu = c.weight_under(Heuristic::Uniform);
        std::snprintf(b, sizeof b, "  %2d %2d %2d  %-13s  %8.4g  %8.4g  %8.4g  %9.4g %9.4g %9.4g  ", c.strategy.s,
                      c.strategy.t, c.strategy.length(), connection_status_name(c.status), wp, wb, wu,
                      c.contribution.x, c.contribution.y, c.contribution.z);
        o << b;
        if (c.px >= 0)
            std::snprintf(b, sizeof b, "(%3d, %3d)  %9.4g %9.4g %9.4g\n", c.px, c.py, c.added.x, c.added.y,
                          c.added.z);
        else
            std::snprintf(b, sizeof b, "-\n");
        o << b;
        o << "           p_i:";
        for (std::size_t i = 0; i < c.p.size(); ++i) {
            std::snprintf(b, sizeof b, " %s%.3g", int(i) == c.strategy.s ? "*" : "", c.p[i]);
            o << b;
        }
        o << "\n";
    }
    std::snprintf(b, sizeof b, "the sample's own pixel: %.6g %.6g %.6g; %zu splats\n", in.own_value.x,
                  in.own_value.y, in.own_value.z, in.splats.size());
    o << b;
    return o.str();
}

}  // namespace edubpt
