// Ray-sphere intersection on the lecture's radius-1e5 walls (chapter "hard cases").
#include <doctest/doctest.h>

#include "core/rng.h"
#include "core/sampling.h"
#include "core/scene_file.h"

using namespace edubpt;

TEST_CASE("hit points lie on the sphere and rays leaving a wall never re-hit it at t ~ 0") {
    const Scene scene = load_scene("scenes/cornell.toml");
    Rng rng(7);
    int hits = 0;
    double worst_relative = 0;
    for (int i = 0; i < 200000; ++i) {
        // Random rays from random points inside the box.
        const Vec3 o{1.5 + 97 * rng.uniform(), 0.5 + 80 * rng.uniform(), 0.5 + 240 * rng.uniform()};
        const Vec3 d = sample_uniform_sphere(rng.uniform(), rng.uniform());
        const auto hit = scene.intersect(o, d, -1);
        if (!hit) continue;
        const Sphere& s = scene.spheres[hit->sphere];
        worst_relative = std::max(worst_relative, std::abs(length(hit->position - s.center) - s.radius) / s.radius);
        // Leave the surface in a random direction.
        const Vec3 d2 = sample_uniform_sphere(rng.uniform(), rng.uniform());
        const auto next = scene.intersect(hit->position, d2, hit->sphere);
        if (next) {
            ++hits;
            CHECK(next->t > 1e-6);
        }
    }
    CHECK(hits > 100000);
    CHECK(worst_relative < 4e-15);  // about 18 ulps of the radius
}
