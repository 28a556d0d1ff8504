// Ray-sphere intersection on the lecture's radius-1e5 walls (chapter "hard cases").
#include <bit>
#include <doctest/doctest.h>

#include "camera/camera.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "core/scene_file.h"
#include "engine/scene_lanes.h"
#include "engine/surface_lanes.h"
#include "probability/probability.h"

#include <optional>

using namespace edubpt;

TEST_CASE("hit points lie on the sphere and rays leaving a wall never re-hit it at t ~ 0") {
    const Scene scene = load_scene("scenes/cornell.toml");
    Rng rng(7);
    int hits = 0;
    double worst_relative = 0;
    for (int i = 0; i < 200000; ++i) {
        // Random rays from random points inside the box.
        const Vec3 o{1.5 + 97 * rng.uniform(), 0.5 + 80 * rng.uniform(), 0.5 + 240 * rng.uniform()};
        const Vec3 d = kUniformSphere.sample(rng);
        const auto hit = scene.intersect(o, d, -1);
        if (!hit) continue;
        const Sphere& s = scene.spheres[hit->sphere];
        worst_relative = std::max(worst_relative, std::abs(length(hit->position - s.center) - s.radius) / s.radius);
        // Leave the surface in a random direction.
        const Vec3 d2 = kUniformSphere.sample(rng);
        const auto next = scene.intersect(hit->position, d2, hit->sphere);
        if (next) {
            ++hits;
            CHECK(next->t > 1e-6);
        }
    }
    CHECK(hits > 100000);
    CHECK(worst_relative < 4e-15);  // about 18 ulps of the radius
}

// The reference: Scene::intersect as the lecture writes it, one sphere at a time.
static std::optional<Hit> intersect_reference(const Scene& scene, const Vec3& o, const Vec3& d, int from,
                                              double t_max = INFINITY) {
    int nearest = -1;
    double t_nearest = t_max;
    for (int i = 0; i < static_cast<int>(scene.spheres.size()); ++i) {
        const double t = i == from ? sphere_chord(scene.spheres[i], o, d) : intersect_sphere(scene.spheres[i], o, d);
        if (t < t_nearest) {
            t_nearest = t;
            nearest = i;
        }
    }
    if (nearest < 0) return std::nullopt;
    const Sphere& s = scene.spheres[nearest];
    Hit hit;
    hit.t = t_nearest;
    hit.sphere = nearest;
    hit.normal = normalize(o + d * t_nearest - s.center);
    hit.position = s.center + hit.normal * s.radius;
    return hit;
}

TEST_CASE("the four-spheres-at-once and four-rays-at-once intersections find the same hits as the one-sphere loop") {
    Scene scene = load_scene("scenes/cornell.toml");
    // 11 spheres (not a multiple of the 4 lanes), one of them outside the box.
    Sphere far;
    far.radius = 3;
    far.center = {300, 40, 80};
    scene.spheres.push_back(far);
    scene.prepare();
    const SceneLanes scene_lanes(scene);
    Rng rng(11);
    int compared = 0, hits = 0;
    double worst_t = 0, worst_normal = 0, worst_position = 0;
    auto compare = [&](const Vec3& o, const Vec3& d, int from, double t_max) {
        const auto fast = scene_lanes.intersect(o, d, from, t_max);
        const auto ref = intersect_reference(scene, o, d, from, t_max);
        // The lesson's one-sphere loop: the same hit, bit for bit.
        const auto loop = scene.intersect(o, d, from, t_max);
        REQUIRE(loop.has_value() == fast.has_value());
        if (loop) {
            REQUIRE(loop->sphere == fast->sphere);
            REQUIRE(loop->t == fast->t);
            REQUIRE(loop->position == fast->position);
            REQUIRE(loop->normal == fast->normal);
        }
        if (t_max == INFINITY) {
            // Four rays at once: this ray in lane `compared % 4`, others beside it.
            const Ray ray{o, d, from}, other{{50, 40, 80}, normalize(Vec3{1, 2, 3}), -1};
            const Ray* rays[4] = {&other, &other, &other, &other};
            rays[compared % 4] = &ray;
            Hit lanes[4];
            scene_lanes.intersect_rays(rays, lanes);
            const Hit& lane = lanes[compared % 4];
            REQUIRE((lane.sphere >= 0) == fast.has_value());
            if (fast) {
                REQUIRE(lane.sphere == fast->sphere);
                REQUIRE(lane.t == fast->t);
                REQUIRE(lane.position == fast->position);
                REQUIRE(lane.normal == fast->normal);
            }
        }
        ++compared;
        REQUIRE(fast.has_value() == ref.has_value());
        if (!ref) return;
        ++hits;
        REQUIRE(fast->sphere == ref->sphere);
        worst_t = std::max(worst_t, std::abs(fast->t - ref->t) / ref->t);
        // In units of the coordinates' size: both round the point to a few of their ulps,
        // so the normal of a sphere of radius r is known to about ulps * size / r.
        const double r = scene.spheres[ref->sphere].radius;
        const double size = length(ref->position) + r;
        worst_normal = std::max(worst_normal, length(fast->normal - ref->normal) * r / size);
        worst_position = std::max(worst_position, length(fast->position - ref->position) / size);
    };
    for (int i = 0; i < 200000; ++i) {
        // From anywhere in and around the box, and from the surface a ray last hit.
        const Vec3 o{-50 + 200 * rng.uniform(), -20 + 120 * rng.uniform(), -20 + 300 * rng.uniform()};
        const Vec3 d = kUniformSphere.sample(rng);
        const double t_max = rng.uniform() < 0.2 ? 200 * rng.uniform() : INFINITY;
        compare(o, d, -1, t_max);
        if (const auto hit = intersect_reference(scene, o, d, -1))
            compare(hit->position, kUniformSphere.sample(rng), hit->sphere, INFINITY);
    }
    // Axis-aligned rays from the box's centre: b = 0 and ties between lanes.
    for (const Vec3& d : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}})
        compare({50, 40.8, 81.6}, d, -1, INFINITY);
    // From a sphere's exact centre, f = 0 and b = -0: the hit is at t = r, inside out.
    for (int i = 0; i < 200; ++i) {
        const int sphere = 7 + i % 3;  // the green, mirror and glass balls
        const Vec3 d = kUniformSphere.sample(rng);
        compare(scene.spheres[sphere].center, d, -1, INFINITY);
        const auto hit = scene.intersect(scene.spheres[sphere].center, d, -1);
        REQUIRE(hit);
        CHECK(hit->sphere == sphere);
        CHECK(hit->t == doctest::Approx(scene.spheres[sphere].radius).epsilon(1e-15));
    }
    CHECK(hits > 150000);
    CHECK(worst_t == 0);  // the same formula lane by lane: the same t, bit for bit
    CHECK(worst_normal < 1e-15);  // a few ulps: v and 1/|v| are computed differently
    CHECK(worst_position < 1e-15);
    MESSAGE(compared << " rays; worst normal difference " << worst_normal << ", position " << worst_position);
}

// The segment p -> q is free if no sphere has a root strictly between them: for
// the sphere p lies on, its chord from p; for q's, the chord from q backwards;
// for any other, intersect_sphere()'s nearest root. (visible() before it was
// written with signs only, sphere_blocks_segment in src/core/scene.cpp.)
bool visible_by_roots(const Scene& scene, const Vec3& p, int a, const Vec3& q, int b) {
    const Vec3 d = q - p;
    const double dist = length(d);
    const Vec3 dir = d / dist;
    const double t_end = dist * (1.0 - 1e-9);
    for (int i = 0; i < static_cast<int>(scene.spheres.size()); ++i) {
        double t;
        if (i == a && i == b) continue;  // a chord: never blocked by its own sphere
        if (i == a) {
            t = sphere_chord(scene.spheres[i], p, dir);
        } else if (i == b) {
            const double back = sphere_chord(scene.spheres[i], q, -dir);
            t = back < t_end ? dist - back : INFINITY;
        } else {
            t = intersect_sphere(scene.spheres[i], p, dir);
        }
        if (t < t_end) return false;
    }
    return true;
}

TEST_CASE("visibility is symmetric, also between two points of one huge wall, and in lanes the same") {
    const Scene scene = load_scene("scenes/cornell.toml");
    const SceneLanes scene_lanes(scene);
    Rng rng(21);
    int pairs = 0, blocked = 0, skipped = 0, from_shared_end_blocked = 0;
    std::vector<SceneLanes::Segment> segments, with_enclosing;
    for (int i = 0; i < 100000; ++i) {
        const int a = static_cast<int>(rng.uniform() * scene.spheres.size());
        const int b = rng.uniform() < 0.5 ? a : static_cast<int>(rng.uniform() * scene.spheres.size());
        const Sphere& sa = scene.spheres[a];
        const Sphere& sb = scene.spheres[b];
        // Points near the box: on a wall, close to the room; elsewhere anywhere.
        auto point_on = [&](const Sphere& s) {
            if (s.radius < 1000) return s.center + kUniformSphere.sample(rng) * s.radius;
            const Vec3 towards_room = normalize(Vec3{50, 40, 80} - s.center);
            const Vec3 jitter = kUniformSphere.sample(rng) * 3e-4;
            return s.center + normalize(towards_room + jitter) * s.radius;
        };
        const Vec3 p = point_on(sa), q = point_on(sb);
        CHECK(scene.visible(p, a, q, b) == scene.visible(q, b, p, a));
        // visible() decides by signs only; the definition finds the roots.
        CHECK(scene.visible(p, a, q, b) == visible_by_roots(scene, p, a, q, b));
        ++pairs;
        // Eight at a time: the same answer, whichever lane the segment is in, also
        // when the spheres that hold both ends are skipped.
        segments.push_back({p, a, q, b});
        const std::uint64_t enclosing = scene_lanes.enclosing_spheres(p, a) & scene_lanes.enclosing_spheres(q, b);
        with_enclosing.push_back({p, a, q, b, enclosing});
        skipped += std::popcount(enclosing);
        constexpr int kGroup = SceneLanes::kSegmentLanes + 5;  // a whole group of lanes and part of one
        if (segments.size() == kGroup) {
            bool lanes[kGroup], lanes_skipping[kGroup];
            scene_lanes.visible_segments(segments.data(), kGroup, lanes);
            scene_lanes.visible_segments(with_enclosing.data(), kGroup, lanes_skipping);
            for (int k = 0; k < kGroup; ++k) {
                const bool one = scene.visible(segments[k].p, segments[k].a, segments[k].q, segments[k].b);
                CHECK(lanes[k] == one);
                CHECK(lanes_skipping[k] == one);
                blocked += !one;
            }
            // Four segments from the first ends of segments k .. k + 3 to the second
            // end of segment k (visible_from), skipping what holds all their ends.
            for (int k = 0; k + 4 <= kGroup; ++k) {
                const SceneLanes::Segment& to = segments[k];
                LaneVec3 starts;
                Lanes start_spheres;
                std::uint64_t holds_all = scene_lanes.enclosing_spheres(to.q, int(to.b));
                for (int j = 0; j < 4; ++j) {
                    const SceneLanes::Segment& from = segments[k + j];
                    starts.x[j] = from.p.x, starts.y[j] = from.p.y, starts.z[j] = from.p.z, start_spheres[j] = from.a;
                    holds_all &= scene_lanes.enclosing_spheres(from.p, int(from.a));
                }
                const LaneMask four = scene_lanes.visible_from(starts, start_spheres, to.q, to.b, holds_all);
                const LaneMask four_testing_all = scene_lanes.visible_from(starts, start_spheres, to.q, to.b, 0);
                for (int j = 0; j < 4; ++j) {
                    const SceneLanes::Segment& from = segments[k + j];
                    const bool one = scene.visible(from.p, int(from.a), to.q, int(to.b));
                    CHECK((four[j] != 0) == one);
                    CHECK((four_testing_all[j] != 0) == one);
                    from_shared_end_blocked += !one;
                }
            }
            segments.clear();
            with_enclosing.clear();
        }
    }
    CHECK(pairs == 100000);
    CHECK(blocked > 1000);  // both answers occur
    CHECK(blocked < 99000);
    CHECK(skipped > 100000 * 3);  // the walls hold most ends: the skipping is exercised
    CHECK(from_shared_end_blocked > 1000);
}

TEST_CASE("the spheres that hold a point: the room lies inside all six walls, four points at once the same") {
    const Scene scene = load_scene("scenes/cornell.toml");
    const SceneLanes scene_lanes(scene);
    // Spheres 1..6 are the walls; 0 the light, 7..9 the balls (scenes/cornell.toml).
    const std::uint64_t walls = 0b1111110;
    CHECK(scene_lanes.enclosing_spheres({50, 40, 100}, -1) == walls);
    CHECK(scene_lanes.enclosing_spheres({50, 20, 50}, -1) == (walls | 1u << 7));   // the green ball's centre
    CHECK(scene_lanes.enclosing_spheres({50, 40, 300}, -1) == (walls & ~(1u << 4)));  // behind the front wall
    CHECK(scene_lanes.enclosing_spheres({50, 40, 300}, 4) == walls);  // a point said to be on it counts
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        LaneVec3 p;
        Lanes on;
        for (int k = 0; k < 4; ++k) {
            set_lane(p, k, Vec3{rng.uniform() * 120 - 10, rng.uniform() * 100 - 10, rng.uniform() * 280 - 10});
            on[k] = std::floor(rng.uniform() * 11) - 1;  // -1 .. 9
        }
        const LaneBits four = scene_lanes.enclosing_spheres(p, on);
        for (int k = 0; k < 4; ++k)
            CHECK(four[k] == scene_lanes.enclosing_spheres(lane(p, k), static_cast<int>(on[k])));
    }
}

TEST_CASE("one mask for a whole ball: the light sphere and the lens, and none where a surface passes near") {
    Scene scene = load_scene("scenes/cornell.toml");
    scene.prepare();
    const SceneLanes scene_lanes(scene);
    const std::uint64_t walls = 0b1111110;
    const Camera camera(scene.camera);
    const auto lens = scene_lanes.enclosing_ball(camera.lens_center(), camera.lens_radius(), -1);
    const auto light = scene_lanes.enclosing_ball(scene.spheres[0].center, scene.spheres[0].radius, 0);
    REQUIRE(lens);
    REQUIRE(light);
    CHECK(*lens == walls);
    CHECK(*light == (walls | 1u));
    // The mask is what enclosing_spheres() finds at every point of them.
    Rng rng(8);
    int differ = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 on_lens = camera.sample_lens(rng);
        const Vec3 on_light =
            scene.spheres[0].center + kUniformSphere.sample(rng) * scene.spheres[0].radius;
        differ += scene_lanes.enclosing_spheres(on_lens, -1) != *lens;
        differ += scene_lanes.enclosing_spheres(on_light, 0) != *light;
    }
    CHECK(differ == 0);
    // A ball across the floor (its surface at y = 0), or just touching it: no single mask.
    CHECK_FALSE(scene_lanes.enclosing_ball({50, 0.5, 80}, 1.0, -1));
    CHECK_FALSE(scene_lanes.enclosing_ball({50, 1.0, 80}, 1.0, -1));
    // Inside the green ball, and wholly outside the room behind the front wall.
    CHECK(scene_lanes.enclosing_ball({50, 20, 50}, 1.0, -1) == (walls | 1u << 7));
    CHECK(scene_lanes.enclosing_ball({50, 40, 300}, 10.0, -1) == (walls & ~(1u << 4)));
}
