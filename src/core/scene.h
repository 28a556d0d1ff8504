// The scene: spheres (the lecture's only shape), the camera's settings and the
// render settings, as read from a scene file (src/core/scene_file.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/vec3.h"

namespace edubpt {

enum class Material { Diffuse, Mirror, Glass };

struct Sphere {
    std::string name;
    double radius = 1;
    Vec3 center;
    Vec3 emission;     // radiance Le of a diffuse emitter (same in all directions)
    Vec3 reflectance;  // rho: albedo of diffuse, tint of mirror and glass
    Material material = Material::Diffuse;
    double ior = 1.5;  // index of refraction (glass only)
    // Emission leaves the side of the sphere the camera is on (an opaque sphere's
    // other side is never reached by any path); set by Scene::prepare().
    bool emits_inward = false;

    bool is_emitter() const { return !is_black(emission); }
    bool is_specular() const { return material != Material::Diffuse; }
};

// The thin-lens camera of chapter "camera" (Part 2 of the lecture), as numbers.
struct CameraSettings {
    int width = 640, height = 480;
    Vec3 sensor_center{50, 40.8, 220};
    Vec3 direction{0, 0, -1};  // optical axis, from the sensor towards the scene
    Vec3 up{0, 1, 0};
    double sensor_height = 30;       // sensor width follows from the aspect ratio
    double sensor_to_lens = 30;      // B
    double lens_to_object_plane = 140;  // A: the plane in focus
    double lens_radius = 5;          // 0: a pinhole
    double sensitivity = 28;         // W = sensitivity / pixel area
};

struct RenderSettings {
    std::uint64_t seed = 1;
    bool russian_roulette = true;
    // Largest number of segments a path may have (0: no limit). A path with k
    // segments has k+1 vertices, the lens vertex and the light vertex included.
    int max_path_length = 0;
    Sampler sampler = Sampler::Independent;  // what makes each pixel's numbers (core/rng.h)
};

// A ray: origin + t dir for t > 0, dir unit length; `from_sphere` is the sphere the
// origin lies on (-1 for none), tested by its exact chord (see intersect()).
struct Ray {
    Vec3 origin, dir;
    int from_sphere = -1;
};

struct Hit {
    double t = 0;
    int sphere = -1;
    Vec3 position;
    Vec3 normal;  // geometric normal, pointing out of the sphere
};

struct Scene {
    std::string source;  // file it was read from (for messages)
    // Values that are legal but make the image black or absurd, one line each,
    // "file:line: field: warning: ...": the commands print them before rendering.
    std::vector<std::string> warnings;
    std::vector<Sphere> spheres;
    CameraSettings camera;
    RenderSettings render;

    // Derived data: which spheres emit, whether any surface is specular.
    std::vector<int> emitters;
    bool has_specular = false;

    // Fill the derived data. Called once after loading or editing.
    void prepare();

    // Nearest hit along origin + t dir, 0 < t < t_max; dir must be unit length.
    // `from_sphere` is the sphere the origin lies on (-1 for none): that sphere
    // is tested by its exact chord instead, so a ray never re-hits its own
    // starting point at t ~ 0, however large the sphere (chapter "hard cases").
    std::optional<Hit> intersect(const Vec3& origin, const Vec3& dir, int from_sphere,
                                 double t_max = INFINITY) const;

    // Whether the segment between a point on sphere `a` and a point on sphere `b`
    // is free of other surfaces (V in the geometry factor, lecture 1.4).
    bool visible(const Vec3& p, int a, const Vec3& q, int b) const;
};

// What a command's flags, a study's run or the viewer's controls change in a
// scene file's settings; what is not set stays as the file has it.
struct SceneOverrides {
    std::optional<int> width, height;
    std::optional<std::uint64_t> seed;
    std::optional<Sampler> sampler;
    std::optional<int> max_path_length;
    std::optional<bool> russian_roulette;
    std::optional<double> lens_radius;
    std::optional<double> focus_distance;  // A, lens to the plane in focus
    // With a new lens radius, scale the sensitivity with the aperture's area so
    // that the image keeps its brightness (a pinhole's aperture counts as 1).
    bool keep_brightness = false;
};

// `base` with the overrides applied, and prepared (Scene::prepare): the one way
// every command, study and the viewer makes the scene they render.
Scene with_overrides(Scene base, const SceneOverrides& o);

// The hit at distance t along the ray on sphere `index`: its normal and its point,
// put back on the sphere.
Hit make_hit(const Sphere& s, int index, const Vec3& origin, const Vec3& dir, double t);
// The same from v, the hit point relative to the centre, and e2 = (|v|/r)^2 - 1
// (the engine's intersection has both before it knows which sphere is nearest).
Hit make_hit_from(const Sphere& s, int index, double t, const Vec3& v, double inv_r, double e2);

// Distance to the nearest intersection of a ray with one sphere, for a ray whose
// origin is not on that sphere; INFINITY for a miss. Numerically robust form
// (Haines et al., Ray Tracing Gems, ch. 7): no cancellation for huge radii.
double intersect_sphere(const Sphere& s, const Vec3& origin, const Vec3& dir);

// For a ray starting on the surface of `s`: the other end of its chord, or
// INFINITY if the ray leaves the sphere. Exact, since t = 0 is the known root.
double sphere_chord(const Sphere& s, const Vec3& origin, const Vec3& dir);

}  // namespace edubpt
