#include "core/scene_file.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/image.h"
#include "core/render_rules.h"
#include "core/sampling.h"

namespace edubpt {
namespace {

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const toml::node* where, const std::string& field,
                           const std::string& message) const {
        const int line = where ? static_cast<int>(where->source().begin.line) : 0;
        throw SceneError(file_, line, field, message);
    }

    // Every key of `table` must be one of `allowed`.
    void only_keys(const toml::table& table, const std::string& prefix,
                   std::initializer_list<const char*> allowed) const {
        const std::set<std::string> names(allowed.begin(), allowed.end());
        for (auto&& [key, value] : table) {
            if (!names.count(std::string(key.str()))) {
                std::string list;
                for (const char* n : allowed) list += std::string(list.empty() ? "" : ", ") + n;
                fail(&value, prefix + std::string(key.str()), "unknown key (expected one of: " + list + ")");
            }
        }
    }

    const toml::node* required(const toml::table& table, const char* key,
                               const std::string& field) const {
        const toml::node* node = table.get(key);
        if (!node) fail(&table, field, "missing field");
        return node;
    }

    double number(const toml::node* node, const std::string& field) const {
        double v;
        if (auto i = node->as_integer()) v = static_cast<double>(i->get());
        else if (auto f = node->as_floating_point()) v = f->get();
        else fail(node, field, std::string("expected a number, found ") + type_name(*node));
        if (!std::isfinite(v)) fail(node, field, "must be finite");
        return v;
    }

    std::int64_t integer(const toml::node* node, const std::string& field) const {
        if (auto i = node->as_integer()) return i->get();
        fail(node, field, std::string("expected an integer, found ") + type_name(*node));
    }

    bool boolean(const toml::node* node, const std::string& field) const {
        if (auto b = node->as_boolean()) return b->get();
        fail(node, field, std::string("expected true or false, found ") + type_name(*node));
    }

    std::string string(const toml::node* node, const std::string& field) const {
        if (auto s = node->as_string()) return s->get();
        fail(node, field, std::string("expected a string, found ") + type_name(*node));
    }

    Vec3 vec3(const toml::node* node, const std::string& field) const {
        const toml::array* a = node->as_array();
        if (!a || a->size() != 3)
            fail(node, field, "expected an array of 3 numbers, found " + describe(*node));
        return {number(a->get(0), field + "[0]"), number(a->get(1), field + "[1]"),
                number(a->get(2), field + "[2]")};
    }

    // A number in [lo, hi]; `what` says why when it is not.
    double in_range(const toml::node* node, const std::string& field, double lo, double hi,
                    const std::string& what = "") const {
        const double v = number(node, field);
        if (!(v >= lo && v <= hi))
            fail(node, field, "must be in [" + format(lo) + ", " + format(hi) + "], found " + format(v) +
                                  (what.empty() ? "" : " (" + what + ")"));
        return v;
    }

    // A length: kMinLength .. kMaxLength.
    double length_value(const toml::node* node, const std::string& field) const {
        return in_range(node, field, kMinLength, kMaxLength, "a length");
    }

    // A point or direction: every component within +-kMaxLength.
    Vec3 bounded_vec3(const toml::node* node, const std::string& field) const {
        const Vec3 v = vec3(node, field);
        for (int i = 0; i < 3; ++i)
            if (!(std::abs(v[i]) <= kMaxLength))
                fail(node, field, "components must be within +-" + format(kMaxLength) + ", found " + format(v[i]));
        return v;
    }

    // A warning about a legal value, in the errors' format.
    std::string warning(const toml::node* where, const std::string& field, const std::string& message) const {
        const int line = where ? static_cast<int>(where->source().begin.line) : 0;
        return file_ + ":" + std::to_string(line) + ": " + field + ": warning: " + message;
    }

    Vec3 non_negative_rgb(const toml::node* node, const std::string& field, double max) const {
        const Vec3 v = vec3(node, field);
        for (int i = 0; i < 3; ++i)
            if (v[i] < 0 || v[i] > max)
                fail(node, field, "components must be in [0, " + format(max) + "], found " + format(v[i]));
        return v;
    }

    static std::string format(double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }

private:
    static const char* type_name(const toml::node& n) {
        switch (n.type()) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        default: return "a date or time";
        }
    }
    static std::string describe(const toml::node& n) {
        if (auto a = n.as_array()) return "an array of " + std::to_string(a->size());
        return type_name(n);
    }

    std::string file_;
};

void read_camera(const Reader& r, const toml::table& root, Scene& scene) {
    const toml::node* node = r.required(root, "camera", "camera");
    const toml::table* t = node->as_table();
    if (!t) r.fail(node, "camera", "expected a table [camera]");
    r.only_keys(*t, "camera.", {"resolution", "sensor_center", "direction", "up", "sensor_height",
                                "sensor_to_lens", "lens_to_object_plane", "lens_radius",
                                "sensitivity"});
    CameraSettings& c = scene.camera;
    const toml::node* res = r.required(*t, "resolution", "camera.resolution");
    const toml::array* ra = res->as_array();
    if (!ra || ra->size() != 2) r.fail(res, "camera.resolution", "expected [width, height]");
    const auto w = r.integer(ra->get(0), "camera.resolution[0]");
    const auto h = r.integer(ra->get(1), "camera.resolution[1]");
    if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
        r.fail(res, "camera.resolution", "width and height must be in 1.." + std::to_string(kMaxImageSide));
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    c.sensor_center =
        r.bounded_vec3(r.required(*t, "sensor_center", "camera.sensor_center"), "camera.sensor_center");
    const toml::node* dn = r.required(*t, "direction", "camera.direction");
    c.direction = r.bounded_vec3(dn, "camera.direction");
    if (!(length(c.direction) > 0)) r.fail(dn, "camera.direction", "the camera looks nowhere: zero direction");
    const toml::node* un = r.required(*t, "up", "camera.up");
    c.up = r.bounded_vec3(un, "camera.up");
    if (!(length(c.up) > 0)) r.fail(un, "camera.up", "zero up vector");
    if (length(cross(normalize(c.direction), normalize(c.up))) < 1e-6)
        r.fail(un, "camera.up", "parallel to camera.direction: the sensor's orientation is undefined");
    c.sensor_height =
        r.length_value(r.required(*t, "sensor_height", "camera.sensor_height"), "camera.sensor_height");
    const toml::node* sl = r.required(*t, "sensor_to_lens", "camera.sensor_to_lens");
    c.sensor_to_lens = r.length_value(sl, "camera.sensor_to_lens");
    c.lens_to_object_plane = r.length_value(r.required(*t, "lens_to_object_plane", "camera.lens_to_object_plane"),
                                            "camera.lens_to_object_plane");
    const toml::node* lr = r.required(*t, "lens_radius", "camera.lens_radius");
    c.lens_radius = r.number(lr, "camera.lens_radius");
    if (const std::string problem = lens_radius_problem(c.lens_radius); !problem.empty())
        r.fail(lr, "camera.lens_radius", problem);
    // The sensor's response to a unit radiance: within 1e-12 .. 1e12, so that a
    // scene's light (emission <= 1e12) stays far inside the 32-bit float range
    // of PFM and EXR (3.4e38).
    c.sensitivity = r.in_range(r.required(*t, "sensitivity", "camera.sensitivity"), "camera.sensitivity", 1e-12,
                               1e12, "the sensor's response to a unit radiance");
    // Legal, but the image will not be what was meant.
    if (c.sensor_to_lens < c.sensor_height / 100)
        scene.warnings.push_back(r.warning(sl, "camera.sensor_to_lens",
                                           "less than 1/100 of sensor_height: a field of view above 178 degrees, "
                                           "the image is mostly the edge of the lens's view"));
    if (c.lens_radius > c.lens_to_object_plane)
        scene.warnings.push_back(r.warning(lr, "camera.lens_radius",
                                           "larger than lens_to_object_plane: everything but the plane in focus "
                                           "is a blur wider than the image, and lens points may lie outside "
                                           "the scene (a black image)"));
}

void read_render(const Reader& r, const toml::table& root, Scene& scene) {
    const toml::node* node = root.get("render");
    if (!node) return;
    const toml::table* t = node->as_table();
    if (!t) r.fail(node, "render", "expected a table [render]");
    r.only_keys(*t, "render.", {"seed", "sampler", "russian_roulette", "max_path_length"});
    RenderSettings& s = scene.render;
    if (auto n = t->get("seed")) {
        const auto v = r.integer(n, "render.seed");
        if (v < 0) r.fail(n, "render.seed", "must be >= 0");
        s.seed = static_cast<std::uint64_t>(v);
    }
    if (auto n = t->get("sampler")) {
        const auto sampler = parse_sampler(r.string(n, "render.sampler"));
        if (!sampler) r.fail(n, "render.sampler", "expected \"independent\" or \"sobol\"");
        s.sampler = *sampler;
    }
    if (auto n = t->get("russian_roulette")) s.russian_roulette = r.boolean(n, "render.russian_roulette");
    if (auto n = t->get("max_path_length")) {
        const auto v = r.integer(n, "render.max_path_length");
        if (const std::string problem = max_path_length_problem(v); !problem.empty())
            r.fail(n, "render.max_path_length", problem);
        s.max_path_length = static_cast<int>(v);
    }
    if (!paths_end(s))
        r.fail(node, "render.max_path_length",
               "must be set (> 0) when russian_roulette = false, or paths never end");
}

void read_spheres(const Reader& r, const toml::table& root, Scene& scene) {
    const toml::node* node = root.get("sphere");
    const toml::array* spheres = node ? node->as_array() : nullptr;
    if (node && (!spheres || !spheres->is_array_of_tables()))
        r.fail(node, "sphere", "expected [[sphere]] tables");
    if (spheres) {
        for (std::size_t i = 0; i < spheres->size(); ++i) {
            const toml::table& t = *spheres->get(i)->as_table();
            const std::string p = "sphere[" + std::to_string(i) + "].";
            r.only_keys(t, p, {"name", "radius", "center", "emission", "reflectance", "material", "ior"});
            Sphere s;
            s.name = t.get("name") ? r.string(t.get("name"), p + "name") : "sphere " + std::to_string(i);
            s.radius = r.length_value(r.required(t, "radius", p + "radius"), p + "radius");
            s.center = r.bounded_vec3(r.required(t, "center", p + "center"), p + "center");
            // <= 1e12: with camera.sensitivity <= 1e12 the image stays within the float range.
            if (auto n = t.get("emission")) s.emission = r.non_negative_rgb(n, p + "emission", 1e12);
            if (auto n = t.get("reflectance")) s.reflectance = r.non_negative_rgb(n, p + "reflectance", 1.0);
            const toml::node* mn = r.required(t, "material", p + "material");
            const std::string m = r.string(mn, p + "material");
            if (m == "diffuse") s.material = Material::Diffuse;
            else if (m == "mirror") s.material = Material::Mirror;
            else if (m == "glass") s.material = Material::Glass;
            else r.fail(mn, p + "material", "unknown material \"" + m + "\" (expected diffuse, mirror or glass)");
            if (auto n = t.get("ior")) {
                if (s.material != Material::Glass) r.fail(n, p + "ior", "only glass has an index of refraction");
                s.ior = r.in_range(n, p + "ior", 0.1, 10, "the ratio of refractive indices inside / outside");
            }
            if (s.is_emitter() && s.material != Material::Diffuse)
                r.fail(t.get("emission"), p + "emission", "only diffuse spheres can emit");
            scene.spheres.push_back(s);
        }
    }
    if (scene.emitters.empty()) {
        bool any = false;
        for (const Sphere& s : scene.spheres) any = any || s.is_emitter();
        if (!any) r.fail(node ? node : &root, "sphere", "no sphere emits light (set emission on one)");
    }
}

// A light seen directly gives a pixel of about Le x sensitivity x (lens area / B^2)
// (a pinhole's aperture is one unit of area): with Le the largest emission, that
// must stay far inside the 32-bit float range of PFM and EXR (3.4e38), with room
// for the noise of single samples and for light that bounces many times.
void check_brightness(const Reader& r, const toml::table& root, const Scene& scene) {
    const CameraSettings& c = scene.camera;
    double emission = 0;
    for (const Sphere& s : scene.spheres) emission = std::max(emission, max_component(s.emission));
    const double aperture = c.lens_radius > 0 ? kPi * c.lens_radius * c.lens_radius : 1.0;
    const double pixel = emission * c.sensitivity * aperture / (c.sensor_to_lens * c.sensor_to_lens);
    constexpr double kBrightest = 1e30;
    if (pixel > kBrightest)
        r.fail(root["camera"]["sensitivity"].node(), "camera.sensitivity",
               "with the brightest emission (" + Reader::format(emission) + ") and this lens the image would be " +
                   "about " + Reader::format(pixel) + ", beyond what PFM and EXR hold (3.4e38) once noise and " +
                   "bounces add to it: lower camera.sensitivity or the emission");
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name) {
    const Reader r(name);
    toml::table root;
    try {
        root = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        throw SceneError(name, static_cast<int>(e.source().begin.line), "syntax",
                         std::string(e.description()));
    }
    r.only_keys(root, "", {"camera", "render", "sphere"});
    Scene scene;
    scene.source = name;
    read_camera(r, root, scene);
    read_render(r, root, scene);
    read_spheres(r, root, scene);
    check_brightness(r, root, scene);
    scene.prepare();
    return scene;
}

Scene load_scene(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec) throw SceneError(path, 0, "file", "cannot be read: " + ec.message());
    if (std::filesystem::is_directory(status)) throw SceneError(path, 0, "file", "is a directory, not a scene file");
    if (!std::filesystem::is_regular_file(status))
        throw SceneError(path, 0, "file", "is not a regular file (a device or a pipe), not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path, 0, "file", std::string("cannot be read: ") + std::strerror(errno));
    std::string text(kMaxSceneFileBytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad()) throw SceneError(path, 0, "file", "read error");
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSceneFileBytes)
        throw SceneError(path, 0, "file", "longer than " + std::to_string(kMaxSceneFileBytes >> 20) +
                                              " MiB: not a scene file");
    return parse_scene(text, path);
}

}  // namespace edubpt
