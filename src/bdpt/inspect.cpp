// One BDPT sample taken apart (src/bdpt/inspect.h): the lesson traces it, with
// BdptSettings::inspect recording every connection that added something; the
// connections it skipped (blocked, impossible, zero) are listed beside them
// with their path's pdfs, so that every strategy of the sample is shown.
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

const char* connection_status_name(ConnectionStatus s) {
    switch (s) {
    case ConnectionStatus::Contributes: return "contributes";
    case ConnectionStatus::Blocked: return "blocked";
    case ConnectionStatus::Specular: return "specular";
    case ConnectionStatus::NotOnSensor: return "not_on_sensor";
    case ConnectionStatus::Zero: return "zero";
    }
    return "?";
}

double InspectedConnection::weight(Heuristic h) const {
    for (int i = 0; i < kInspectHeuristics; ++i)
        if (kBdptHeuristics[i] == h) return weights[i][s];
    throw std::invalid_argument("inspection: weights are listed for power, balance and uniform only");
}

const InspectedVertex& SampleInspection::vertex(const InspectedConnection::Ref& r) const {
    switch (r.side) {
    case InspectedConnection::Side::Light: return light.at(r.index);
    case InspectedConnection::Side::Eye: return eye.at(r.index);
    case InspectedConnection::Side::Crossing: break;
    }
    return crossings.at(r.index).vertex;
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

using Side = InspectedConnection::Side;
using Ref = InspectedConnection::Ref;

InspectedVertex inspected(const Scene& scene, const Camera& camera, const Vec3& x0, const LessonVertex& v) {
    InspectedVertex out;
    out.point = v.point;
    out.throughput = v.throughput;
    out.kind = v.point.role == VertexRole::Lens    ? VertexKind::Lens
               : v.point.role == VertexRole::Light ? VertexKind::Light
               : scene.spheres[v.point.sphere].is_specular() ? VertexKind::Specular
                                                              : VertexKind::Surface;
    if (out.kind != VertexKind::Lens) out.image = image_point(camera, x0, v.point.p);
    return out;
}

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

std::vector<PathPoint> points(const SampleInspection& in, const std::vector<Ref>& path) {
    std::vector<PathPoint> z;
    for (const Ref& r : path) z.push_back(in.vertex(r).point);
    z[0].role = VertexRole::Light;  // where light leaves, also for s = 0
    return z;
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
// What the lesson's BDPT did with the sample: its two subpaths, what it returned
// for its own pixel and what it splatted.
struct Replay {
    LessonSubpaths subpaths;
    Vec3 own;
    SplatBuffer splats;
};

// The sample again: the render loop's stream for this pixel and pass
// (render_passes), given once to lesson_subpaths for the two subpaths and once
// to bdpt_lesson_pixel for what the sample adds.
Replay replay(const BdptContext& bc, const InspectRequest& request) {
    const std::uint64_t pixel = std::uint64_t(request.py) * bc.camera.width() + request.px;
    const Rng rng = Rng::for_pixel(bc.scene.render.sampler, bc.scene.render.seed, std::uint64_t(request.sample), pixel);
    SampleCounters counters;
    Replay out;
    {
        SplatBuffer unused;
        SampleContext ctx{rng, counters, unused, 0};
        out.subpaths = lesson_subpaths(bc, request.px, request.py, ctx);
    }
    SampleContext ctx{rng, counters, out.splats, 0};
    out.own = bdpt_lesson_pixel(bc, request.px, request.py, ctx);
    return out;
}
// ANCHOR_END: inspect_replay

// The sample's scene, camera, subpaths (every vertex seen through the lens point
// x0 of the eye subpath) and what it added; no connections yet.
SampleInspection inspection_of(const Scene& scene, const Camera& camera, const InspectRequest& request,
                               const Replay& replayed) {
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
    const LessonSubpaths& subpaths = replayed.subpaths;
    const Vec3 x0 = subpaths.eye.front().point.p;
    for (const LessonVertex& v : subpaths.eye) in.eye.push_back(inspected(scene, camera, x0, v));
    for (const LessonVertex& v : subpaths.light) in.light.push_back(inspected(scene, camera, x0, v));
    for (const LessonLensCrossing& c : subpaths.crossings) {
        const LessonVertex lens{{c.x0, camera.axis(), -1, VertexRole::Lens}, Vec3(0), false};
        in.crossings.push_back({inspected(scene, camera, x0, lens), c.from});
    }
    return in;
}

// Every strategy (s, t) the sample's two subpaths allow, added to in.connections:
// those the lesson recorded (they contributed) with what they added, the others
// with why they did not and their path's pdfs.
class ConnectionList {
public:
    ConnectionList(const BdptContext& bc, const std::vector<ConnectionRecord>& records, SampleInspection& in)
        : bc_(bc), records_(records), in_(in) {}

    // s = 0: the eye subpath reached a light by itself.
    void add_eye_paths_to_lights() {
        for (int t = 2; t <= int(in_.eye.size()); ++t) {
            if (!bc_.scene.spheres[in_.eye[t - 1].point.sphere].is_emitter()) continue;
            InspectedConnection c;
            c.t = t;
            for (int j = t - 1; j >= 0; --j) c.path.push_back({Side::Eye, j});
            add(std::move(c), std::nullopt);
        }
    }

    // t = 0: a light subpath segment crossed the lens.
    void add_lens_crossings() {
        for (int i = 0; i < int(in_.crossings.size()); ++i) {
            const int from = in_.crossings[i].from, s = from + 2;
            if (longer_than_allowed(bc_.scene, s, 0)) continue;
            InspectedConnection c;
            c.s = s;
            c.crossing = i;
            for (int j = 0; j <= from; ++j) c.path.push_back({Side::Light, j});
            c.path.push_back({Side::Crossing, i});
            c.from = Ref{Side::Light, from};
            c.to = Ref{Side::Crossing, i};
            const auto lands = bc_.camera.project(in_.crossings[i].vertex.point.p, in_.light[from].point.p);
            if (!lands) c.status = ConnectionStatus::NotOnSensor;
            add(std::move(c), lands);
        }
    }

    // s, t >= 1: one connecting segment.
    void add_connecting_segments() {
        for (int t = 1; t <= int(in_.eye.size()); ++t)
            for (int s = 1; s <= int(in_.light.size()) && !longer_than_allowed(bc_.scene, s, t); ++s)
                add_segment(s, t);
    }

private:
    void add_segment(int s, int t) {
        InspectedConnection c;
        c.s = s;
        c.t = t;
        for (int j = 0; j < s; ++j) c.path.push_back({Side::Light, j});
        for (int j = t - 1; j >= 0; --j) c.path.push_back({Side::Eye, j});
        c.from = Ref{Side::Light, s - 1};
        c.to = Ref{Side::Eye, t - 1};
        const InspectedVertex &y = in_.light[s - 1], &x = in_.eye[t - 1];
        std::optional<Camera::Projection> lands;
        if (t == 1) lands = bc_.camera.project(x.point.p, y.point.p);
        if (y.kind == VertexKind::Specular || x.kind == VertexKind::Specular)
            c.status = ConnectionStatus::Specular;
        else if (t == 1 && !lands)
            c.status = ConnectionStatus::NotOnSensor;
        else if (!bc_.scene.visible(y.point.p, y.point.sphere, x.point.p, x.point.sphere))
            c.status = ConnectionStatus::Blocked;
        add(std::move(c), lands);
    }

    const ConnectionRecord* record_of(int s, int t) const {
        for (const ConnectionRecord& r : records_)
            if (r.s == s && r.t == t) return &r;
        return nullptr;
    }

    // The connection's pdfs and weights, the pixel it lands on (`lands`, for
    // t <= 1) and, when the lesson recorded it, what it added.
    void add(InspectedConnection c, std::optional<Camera::Projection> lands) {
        const ConnectionRecord* r = record_of(c.s, c.t);
        c.pdfs = r ? r->pdfs : path_pdfs(bc_.scene, bc_.camera, bc_.lights, points(in_, c.path));
        fill_strategies(c);
        c.splat = c.t <= 1;
        if (!c.splat) {
            c.pixel_x = in_.request.px;
            c.pixel_y = in_.request.py;
        } else if (lands) {
            c.pixel_x = lands->px;
            c.pixel_y = lands->py;
        }
        if (r) {
            c.status = ConnectionStatus::Contributes;
            c.contribution = r->contribution;
            c.weight_used = r->weight;
            const Vec3 added = r->contribution * r->weight * (c.splat ? 1.0 / bc_.camera.pixel_count() : 1.0);
            // What ContributionSink::add keeps: nothing non-finite or negative.
            if (is_finite(added) && added.x >= 0 && added.y >= 0 && added.z >= 0) c.added = added;
        }
        in_.connections.push_back(std::move(c));
    }

    const BdptContext& bc_;
    const std::vector<ConnectionRecord>& records_;
    SampleInspection& in_;
};

}  // namespace

SampleInspection inspect_sample(const Scene& scene, const InspectRequest& request) {
    const Camera camera(scene.camera);
    check_request(camera, request);
    BdptSettings settings;
    settings.heuristic = request.heuristic;
    std::vector<ConnectionRecord> records;
    settings.inspect = [&records](const ConnectionRecord& r) { records.push_back(r); };
    const BdptContext bc(scene, camera, settings);
    SampleInspection in = inspection_of(scene, camera, request, replay(bc, request));
    ConnectionList connections(bc, records, in);
    connections.add_eye_paths_to_lights();
    connections.add_lens_crossings();
    connections.add_connecting_segments();
    return in;
}

// ---------------------------------------------------------------------------
// Output

namespace {

using Json = nlohmann::ordered_json;

Json vec(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json vertex_json(const InspectedVertex& v) {
    Json j;
    j["kind"] = vertex_kind_name(v.kind);
    j["position"] = vec(v.point.p);
    j["normal"] = vec(v.point.n);
    j["sphere"] = v.point.sphere;
    j["throughput"] = vec(v.throughput);
    if (v.kind != VertexKind::Lens)
        j["image"] = {{"x", v.image.fx}, {"y", v.image.fy}, {"in_image", v.image.in_image}, {"behind", v.image.behind}};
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

Json vertices_json(const std::vector<InspectedVertex>& vertices) {
    Json out = Json::array();
    for (const auto& v : vertices) out.push_back(vertex_json(v));
    return out;
}

Json crossings_json(const std::vector<SampleInspection::Crossing>& crossings) {
    Json out = Json::array();
    for (const auto& c : crossings) {
        Json x = vertex_json(c.vertex);
        x["from"] = c.from;
        out.push_back(x);
    }
    return out;
}

Json connection_json(const InspectedConnection& c) {
    Json x;
    x["s"] = c.s;
    x["t"] = c.t;
    x["length"] = c.s + c.t - 1;
    x["status"] = connection_status_name(c.status);
    x["blocked"] = c.status == ConnectionStatus::Blocked;
    Json path = Json::array();
    for (const Ref& r : c.path) path.push_back(ref_json(r));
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
        weights[heuristic_name(kBdptHeuristics[h])] = c.weights[h][c.s];
        all[heuristic_name(kBdptHeuristics[h])] = c.weights[h];
    }
    x["weight"] = weights;
    x["weights_of_path"] = all;
    x["weight_used"] = c.weight_used;
    x["splat"] = c.splat;
    x["added_to"] = c.pixel_x >= 0 ? Json::array({c.pixel_x, c.pixel_y}) : Json(nullptr);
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
    j["eye_subpath"] = vertices_json(in.eye);
    j["light_subpath"] = vertices_json(in.light);
    j["lens_crossings"] = crossings_json(in.crossings);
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
    auto list = [&](const char* name, char letter, const std::vector<InspectedVertex>& vs) {
        o << name << " subpath:\n";
        for (std::size_t i = 0; i < vs.size(); ++i) {
            const InspectedVertex& v = vs[i];
            std::snprintf(b, sizeof b, "  %c%zu %-8s sphere %2d  at (%8.3f, %8.3f, %8.3f)", letter, i,
                          vertex_kind_name(v.kind), v.point.sphere, v.point.p.x, v.point.p.y, v.point.p.z);
            o << b;
            if (v.kind != VertexKind::Lens) {
                std::snprintf(b, sizeof b, "  image (%.1f, %.1f)%s", v.image.fx, v.image.fy,
                              v.image.in_image ? "" : v.image.behind ? " behind the lens" : " outside");
                o << b;
            }
            o << "\n";
        }
    };
    list("eye", 'x', in.eye);
    list("light", 'y', in.light);
    for (std::size_t i = 0; i < in.crossings.size(); ++i) {
        const auto& c = in.crossings[i];
        std::snprintf(b, sizeof b, "lens crossing %zu: segment from y%d at (%.3f, %.3f, %.3f)\n", i, c.from,
                      c.vertex.point.p.x, c.vertex.point.p.y, c.vertex.point.p.z);
        o << b;
    }
    o << "connections:\n   s  t  k  status          w_power w_balance w_uniform  contribution (unweighted RGB)    "
         "added to    added (RGB)\n";
    for (const InspectedConnection& c : in.connections) {
        const double wp = c.weight(Heuristic::Power), wb = c.weight(Heuristic::Balance),
                     wu = c.weight(Heuristic::Uniform);
        std::snprintf(b, sizeof b, "  %2d %2d %2d  %-13s  %8.4g  %8.4g  %8.4g  %9.4g %9.4g %9.4g  ", c.s, c.t,
                      c.s + c.t - 1, connection_status_name(c.status), wp, wb, wu, c.contribution.x, c.contribution.y,
                      c.contribution.z);
        o << b;
        if (c.pixel_x >= 0)
            std::snprintf(b, sizeof b, "(%3d, %3d)  %9.4g %9.4g %9.4g\n", c.pixel_x, c.pixel_y, c.added.x, c.added.y,
                          c.added.z);
        else
            std::snprintf(b, sizeof b, "-\n");
        o << b;
        o << "           p_i:";
        for (std::size_t i = 0; i < c.p.size(); ++i) {
            std::snprintf(b, sizeof b, " %s%.3g", int(i) == c.s ? "*" : "", c.p[i]);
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
