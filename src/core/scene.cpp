#include "core/scene.h"

#include <numbers>

namespace edubpt {

void Scene::prepare() {
    emitters.clear();
    has_specular = false;
    // The lens centre, as in src/camera/camera.cpp.
    const Vec3 lens_center =
        camera.sensor_center + normalize(camera.direction) * camera.sensor_to_lens;
    for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
        Sphere& s = spheres[i];
        if (s.is_emitter()) emitters.push_back(i);
        if (s.is_specular()) has_specular = true;
        s.emits_inward = length_squared(lens_center - s.center) < s.radius * s.radius;
    }
}

Scene with_overrides(Scene scene, const SceneOverrides& o) {
    CameraSettings& c = scene.camera;
    if (o.width) c.width = *o.width;
    if (o.height) c.height = *o.height;
    if (o.lens_radius && *o.lens_radius != c.lens_radius) {
        if (o.keep_brightness) {
            auto area = [](double r) { return r > 0 ? std::numbers::pi * r * r : 1.0; };
            c.sensitivity *= area(c.lens_radius) / area(*o.lens_radius);
        }
        c.lens_radius = *o.lens_radius;
    }
    if (o.focus_distance) c.lens_to_object_plane = *o.focus_distance;
    RenderSettings& r = scene.render;
    if (o.seed) r.seed = *o.seed;
    if (o.sampler) r.sampler = *o.sampler;
    if (o.max_path_length) r.max_path_length = *o.max_path_length;
    if (o.russian_roulette) r.russian_roulette = *o.russian_roulette;
    scene.prepare();
    return scene;
}

// ANCHOR: intersect_sphere
double intersect_sphere(const Sphere& s, const Vec3& origin, const Vec3& dir) {
    const Vec3 f = origin - s.center;
    const double b = -dot(f, dir);  // distance along the ray to the closest point
    const Vec3 closest = f + dir * b;
    const double disc = s.radius * s.radius - dot(closest, closest);  // no b^2 - c cancellation
    const double c = b * b - disc;  // |f|^2 - r^2, as |f|^2 = b^2 + |closest|^2
    // The roots q and c / q (Vieta: t0 t1 = c), each without cancellation. A miss
    // (disc < 0) makes them NaN, which the test t > 0 below rejects.
    const double q = b + std::copysign(std::sqrt(disc), b);
    // Outside (c > 0) both roots have q's sign and c / q is the nearer; inside, one
    // root is positive: q if q > 0, else c / q. (Not "if b >= 0": from the centre,
    // b = -0, which is >= 0, while q = -r.)
    const double t = c <= 0 && q > 0 ? q : c / q;
    return t > 0 ? t : INFINITY;
}

double sphere_chord(const Sphere& s, const Vec3& origin, const Vec3& dir) {
    // |origin + t dir - c|^2 = r^2 with |origin - c| = r has roots 0 and 2 (c - origin).dir
    const double t = 2.0 * dot(s.center - origin, dir);
    return t > 0 ? t : INFINITY;
}
// ANCHOR_END: intersect_sphere

namespace {

// ANCHOR: sphere_blocks_segment
// Whether sphere i blocks the segment from p to q: origin p at f = p - centre,
// d = q - p (not normalised), len2 = |d|^2, end = len2 (1 - 1e-9). c_p and c_q
// are the ends' sphere offsets |v - centre|^2 - r^2 (< 0 inside). on_a / on_b:
// p / q lies on this sphere. Along the line the sphere's roots t (in units of
// |d|) sum to 2 b / |d|, b = (centre - p).d; every length below is multiplied
// by |d|, so that no sqrt and no division is needed:
//  - p on it: the other root is 2 b (the chord), q on it: 2 b - len2;
//  - otherwise the segment crosses the surface if one end is inside and the
//    other outside, or, both outside, if its closest point to the centre lies
//    between p and q and inside (b^2 / len2 > c_p).
// Only signs are needed.
bool sphere_blocks_segment(const Vec3& f, const Vec3& d, double c_p, double c_q, double len2, double end,
                           bool on_a, bool on_b) {
    const double b = -(f.x * d.x + f.y * d.y + f.z * d.z);
    const double margin = len2 - end;  // q itself, and p itself, are no occluders
    const double chord_from_p = b + b, chord_to_q = chord_from_p - len2;
    const bool from_a = chord_from_p > margin && chord_from_p < end;
    const bool to_b = chord_to_q > margin && chord_to_q < end;
    const bool crosses = c_p * c_q < 0;
    const bool passes = c_p > 0 && c_q > 0 && b > 0 && b < end && b * b > c_p * len2;
    // A segment between two points of one sphere is a chord: never blocked by it.
    const bool blocks = on_a ? from_a && !on_b : (on_b ? to_b : crosses || passes);
    // A ball is convex: if it holds both ends, it holds the segment.
    return blocks && !((c_p <= 0 || on_a) && (c_q <= 0 || on_b));
}
// ANCHOR_END: sphere_blocks_segment

// A point's sphere offset |v - centre|^2 - r^2 from f = v - centre, for
// sphere_blocks_segment.
double sphere_offset(const Vec3& f, double r2) { return (f.x * f.x + f.y * f.y + f.z * f.z) - r2; }

}  // namespace

// The hit at distance t on sphere s, from v, the hit point relative to the centre,
// and e2 = (|v|/r)^2 - 1 = 2e + e^2 where |v| = r (1 + e).
Hit make_hit_from(const Sphere& s, int index, double t, const Vec3& v, double inv_r, double e2) {
    Hit hit;
    hit.t = t;
    hit.sphere = index;
    // hit.normal = normalize(v) without a sqrt and a division: e ~ 1e-15, so one
    // Newton step for 1/|v| from 1/r is exact to O(e^2).
    hit.normal = std::abs(e2) < 1e-6 ? v * (inv_r * (1.0 - 0.5 * e2)) : normalize(v);
    // Put the point back on the sphere: its error is then a few ulps of the radius.
    hit.position = s.center + hit.normal * s.radius;
    return hit;
}

Hit make_hit(const Sphere& s, int index, const Vec3& origin, const Vec3& dir, double t) {
    const Vec3 v = (origin - s.center) + dir * t;
    const double inv_r = 1.0 / s.radius;
    return make_hit_from(s, index, t, v, inv_r, dot(v, v) * (inv_r * inv_r) - 1.0);
}

std::optional<Hit> Scene::intersect(const Vec3& origin, const Vec3& dir, int from_sphere,
                                    double t_max) const {
    int nearest = -1;
    double t_nearest = t_max;
    for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
        const double t = i == from_sphere ? sphere_chord(spheres[i], origin, dir)
                                          : intersect_sphere(spheres[i], origin, dir);
        if (t < t_nearest) {
            t_nearest = t;
            nearest = i;
        }
    }
    if (nearest < 0) return std::nullopt;
    return make_hit(spheres[nearest], nearest, origin, dir, t_nearest);
}

bool Scene::visible(const Vec3& p, int a, const Vec3& q, int b) const {
    const Vec3 d = q - p;
    const double len2 = dot(d, d);
    if (!(len2 > 0)) return false;
    // q itself is not an occluder; 1e-9 covers the rounding of a chord of radius 1e5.
    const double end = len2 * (1.0 - 1e-9);
    for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
        const double r2 = spheres[i].radius * spheres[i].radius;
        const Vec3 f = p - spheres[i].center, g = q - spheres[i].center;
        if (sphere_blocks_segment(f, d, sphere_offset(f, r2), sphere_offset(g, r2), len2, end, i == a, i == b))
            return false;
    }
    return true;
}

}  // namespace edubpt
