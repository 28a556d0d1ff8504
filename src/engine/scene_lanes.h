// The scene as the engine reads it (chapter "Making it fast"): the spheres'
// centres and r^2 as structure of arrays, so that one ray is tested against four
// spheres at once (one AVX register of doubles), and the scene's tests for four
// rays, four points, four segments with a shared end, or kSegmentLanes segments
// at once (TestLanes, engine/lanes.h: eight with AVX-512, four without). Built
// from a scene once it is prepared (Scene::prepare); each function computes
// exactly what the one-ray, one-point or one-segment function of src/core/scene.h
// computes, with the same operations in the same order (tests/test_geometry.cpp
// compares them bit for bit).
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/scene.h"
#include "engine/lanes.h"

namespace edubpt {

class SceneLanes {
public:
    // `scene` must outlive it and keep its spheres.
    explicit SceneLanes(const Scene& scene);
    const Scene& scene() const { return scene_; }

    // Scene::intersect(), four spheres per step and without branches.
    std::optional<Hit> intersect(const Vec3& origin, const Vec3& dir, int from_sphere,
                                 double t_max = INFINITY) const;

    // Four rays at once (the path tracer's four paths in flight): hits[k] is exactly
    // what Scene::intersect(rays[k]->origin, rays[k]->dir, rays[k]->from_sphere)
    // returns, with hits[k].sphere = -1 for no hit.
    static constexpr int kRayLanes = 4;
    void intersect_rays(const Ray* const* rays, Hit* hits) const;
    // The same for rays given lane by lane: each lane's nearest t and its sphere
    // (-1: no hit), as Scene::intersect() finds them; the hit itself is make_hit()'s.
    void nearest_hits(const LaneVec3& origin, const LaneVec3& dir, Lanes from_sphere, Lanes& t,
                      Lanes& sphere) const;

    // The spheres that hold point p (bit i: sphere i, the first 64), counting the
    // sphere p lies on (`on`, -1 for none): no segment from p can be blocked by them.
    std::uint64_t enclosing_spheres(const Vec3& p, int on) const;
    LaneBits enclosing_spheres(const LaneVec3& p, Lanes on) const;  // four points, the same bits
    // enclosing_spheres(p, on) for every p within `radius` of `center`, when that is
    // one mask: each sphere holds all of the ball or none of it, with a margin far
    // wider than rounding. nullopt if a sphere's surface passes near the ball. For
    // points that are sampled anew for every path: the lens, a light.
    std::optional<std::uint64_t> enclosing_ball(const Vec3& center, double radius, int on) const;

    // Scene::visible() for n segments, kSegmentLanes at a time (TestLanes):
    // result[i] is exactly visible(segments[i].p, .a, .q, .b). For connections that
    // are all known before any of them is tested (the light tracers').
    // The sphere indices are stored as doubles (exact: any int is), so that each end
    // is a row of four doubles (x, y, z, sphere) that visible_segments() turns into
    // lanes with transposes; int indices would need four more loads and
    // conversions per end and group.
    struct Segment {
        Vec3 p;
        double a;  // the sphere p lies on (-1: none)
        Vec3 q;
        double b;  // the sphere q lies on (-1: none)
        std::uint64_t enclosing = 0;  // spheres that hold both ends: enclosing_spheres(p, a) & (q, b)
        Segment() = default;
        Segment(const Vec3& p_, int a_, const Vec3& q_, int b_, std::uint64_t enclosing_ = 0)
            : p(p_), a(a_), q(q_), b(b_), enclosing(enclosing_) {}
    };
    static constexpr int kSegmentLanes = kTestLanes;
    void visible_segments(const Segment* segments, int n, bool* result) const;
    // The same for four segments that share their second end, q on sphere b: lane k
    // is exactly visible(p[k], a[k], q, b), given spheres `enclosing` that hold every
    // end. For connections tested as they are made (the BDPT's: four light vertices
    // and one eye vertex).
    LaneMask visible_from(const LaneVec3& p, Lanes a, const Vec3& q, double b, std::uint64_t enclosing) const;

private:
    // The test of both, in the lanes of V (TestLanes or Lanes).
    template <class V>
    auto blocked_segments(V px, V py, V pz, V a, V qx, V qy, V qz, V b, std::uint64_t enclosing) const;
    static constexpr int kLanes = 4;
    static constexpr int kMaxLaneHits = 32;  // scenes up to this size keep every lane's hit
    const Scene& scene_;
    // Padded to a multiple of kLanes with spheres that nothing hits (r^2 = -1).
    std::vector<double> cx_, cy_, cz_, r2_;
    std::vector<double> inv_r_;  // 1 / radius, for the normal at a hit
    // kSpheresPerStep spheres in TestLanes, four lanes each (nearest_hits,
    // enclosing_spheres): centre, r^2, index, and the index's bit in an enclosing mask.
    static constexpr int kSpheresPerStep = kTestLanes / 4;
    struct SphereGroup {
        double cx[kTestLanes], cy[kTestLanes], cz[kTestLanes], r2[kTestLanes], index[kTestLanes];
        std::uint64_t bit[kTestLanes];
    };
    std::vector<SphereGroup> sphere_groups_;
    int count_ = 0;              // the spheres without the padding
};
static_assert(offsetof(SceneLanes::Segment, a) == offsetof(SceneLanes::Segment, p) + 3 * sizeof(double) &&
              offsetof(SceneLanes::Segment, b) == offsetof(SceneLanes::Segment, q) + 3 * sizeof(double));

}  // namespace edubpt
