#include "core/scene.h"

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

// ANCHOR: intersect_sphere
double intersect_sphere(const Sphere& s, const Vec3& origin, const Vec3& dir) {
    const Vec3 f = origin - s.center;
    const double b = -dot(f, dir);  // distance along the ray to the closest point
    const Vec3 closest = f + dir * b;
    const double r2 = s.radius * s.radius;
    const double disc = r2 - dot(closest, closest);  // no b^2 - c cancellation
    if (disc < 0) return INFINITY;
    const double c = dot(f, f) - r2;
    const double q = b + std::copysign(std::sqrt(disc), b);
    const double t0 = c / q, t1 = q;  // the two roots, each without cancellation
    const double t_near = std::min(t0, t1), t_far = std::max(t0, t1);
    if (t_near > 0) return t_near;
    if (t_far > 0) return t_far;
    return INFINITY;
}

double sphere_chord(const Sphere& s, const Vec3& origin, const Vec3& dir) {
    // |origin + t dir - c|^2 = r^2 with |origin - c| = r has roots 0 and 2 (c - origin).dir
    const double t = 2.0 * dot(s.center - origin, dir);
    return t > 0 ? t : INFINITY;
}
// ANCHOR_END: intersect_sphere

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
    const Sphere& s = spheres[nearest];
    Hit hit;
    hit.t = t_nearest;
    hit.sphere = nearest;
    hit.normal = normalize(origin + dir * t_nearest - s.center);
    // Put the point back on the sphere: its error is then a few ulps of the radius.
    hit.position = s.center + hit.normal * s.radius;
    return hit;
}

bool Scene::visible(const Vec3& p, int a, const Vec3& q, int b) const {
    const Vec3 d = q - p;
    const double dist = length(d);
    if (!(dist > 0)) return false;
    const Vec3 dir = d / dist;
    // q itself is not an occluder; 1e-9 covers the rounding of a chord of radius 1e5.
    const double t_end = dist * (1.0 - 1e-9);
    for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
        double t;
        if (i == a) {
            t = sphere_chord(spheres[i], p, dir);
        } else if (i == b) {
            // Seen from q: does the chord from q backwards end before p?
            const double back = sphere_chord(spheres[i], q, -dir);
            t = back < t_end ? dist - back : INFINITY;
        } else {
            t = intersect_sphere(spheres[i], p, dir);
        }
        if (t < t_end) return false;
    }
    return true;
}

}  // namespace edubpt
