#include "core/scene_file.h"

#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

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

    double positive(const toml::node* node, const std::string& field) const {
        const double v = number(node, field);
        if (!(v > 0)) fail(node, field, "must be > 0, found " + format(v));
        return v;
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
    if (w <= 0 || h <= 0 || w > 16384 || h > 16384)
        r.fail(res, "camera.resolution", "width and height must be in 1..16384");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    c.sensor_center = r.vec3(r.required(*t, "sensor_center", "camera.sensor_center"), "camera.sensor_center");
    const toml::node* dn = r.required(*t, "direction", "camera.direction");
    c.direction = r.vec3(dn, "camera.direction");
    if (!(length(c.direction) > 0)) r.fail(dn, "camera.direction", "the camera looks nowhere: zero direction");
    const toml::node* un = r.required(*t, "up", "camera.up");
    c.up = r.vec3(un, "camera.up");
    if (!(length(c.up) > 0)) r.fail(un, "camera.up", "zero up vector");
    if (length(cross(normalize(c.direction), normalize(c.up))) < 1e-6)
        r.fail(un, "camera.up", "parallel to camera.direction: the sensor's orientation is undefined");
    c.sensor_height = r.positive(r.required(*t, "sensor_height", "camera.sensor_height"), "camera.sensor_height");
    c.sensor_to_lens = r.positive(r.required(*t, "sensor_to_lens", "camera.sensor_to_lens"), "camera.sensor_to_lens");
    c.lens_to_object_plane = r.positive(r.required(*t, "lens_to_object_plane", "camera.lens_to_object_plane"),
                                        "camera.lens_to_object_plane");
    const toml::node* lr = r.required(*t, "lens_radius", "camera.lens_radius");
    c.lens_radius = r.number(lr, "camera.lens_radius");
    if (c.lens_radius < 0) r.fail(lr, "camera.lens_radius", "must be >= 0 (0 is a pinhole)");
    c.sensitivity = r.positive(r.required(*t, "sensitivity", "camera.sensitivity"), "camera.sensitivity");
}

void read_render(const Reader& r, const toml::table& root, Scene& scene) {
    const toml::node* node = root.get("render");
    if (!node) return;
    const toml::table* t = node->as_table();
    if (!t) r.fail(node, "render", "expected a table [render]");
    r.only_keys(*t, "render.", {"seed", "russian_roulette", "max_path_length"});
    RenderSettings& s = scene.render;
    if (auto n = t->get("seed")) {
        const auto v = r.integer(n, "render.seed");
        if (v < 0) r.fail(n, "render.seed", "must be >= 0");
        s.seed = static_cast<std::uint64_t>(v);
    }
    if (auto n = t->get("russian_roulette")) s.russian_roulette = r.boolean(n, "render.russian_roulette");
    if (auto n = t->get("max_path_length")) {
        const auto v = r.integer(n, "render.max_path_length");
        if (v < 0 || v > 100000) r.fail(n, "render.max_path_length", "must be in 0..100000 (0: no limit)");
        s.max_path_length = static_cast<int>(v);
    }
    if (!s.russian_roulette && s.max_path_length == 0)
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
            s.radius = r.positive(r.required(t, "radius", p + "radius"), p + "radius");
            s.center = r.vec3(r.required(t, "center", p + "center"), p + "center");
            if (auto n = t.get("emission")) s.emission = r.non_negative_rgb(n, p + "emission", 1e300);
            if (auto n = t.get("reflectance")) s.reflectance = r.non_negative_rgb(n, p + "reflectance", 1.0);
            const toml::node* mn = r.required(t, "material", p + "material");
            const std::string m = r.string(mn, p + "material");
            if (m == "diffuse") s.material = Material::Diffuse;
            else if (m == "mirror") s.material = Material::Mirror;
            else if (m == "glass") s.material = Material::Glass;
            else r.fail(mn, p + "material", "unknown material \"" + m + "\" (expected diffuse, mirror or glass)");
            if (auto n = t.get("ior")) {
                if (s.material != Material::Glass) r.fail(n, p + "ior", "only glass has an index of refraction");
                s.ior = r.positive(n, p + "ior");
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
    scene.prepare();
    return scene;
}

Scene load_scene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path, 0, "file", std::string("cannot be read: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError(path, 0, "file", "read error");
    return parse_scene(text.str(), path);
}

}  // namespace edubpt
