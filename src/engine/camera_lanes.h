// The camera's functions for four points or rays at once, one per lane
// (src/engine/lanes.h), for the engine's path tracer and BDPT: each lane
// computes what the one-point function of src/camera/camera.h computes, with
// the same operations in the same order (tests/test_camera.cpp compares them
// bit for bit).
#pragma once
#include "camera/camera.h"
#include "engine/lane_sampling.h"
#include "engine/lanes.h"

namespace edubpt {

struct CameraLanes {
    static LaneVec3 sensor_point(const Camera& c, Lanes fx, Lanes fy);
    static LaneVec3 sample_lens(const Camera& c, LaneRng& rng);
    static LaneVec3 focus_point(const Camera& c, const LaneVec3& x_sensor);

    // project() of four scene points from one lens point: lane k is what
    // project(x0, lane k of x1) gives where on_sensor, and unused elsewhere.
    struct Projection {
        LaneMask on_sensor;
        LaneMask px, py;
        Lanes axial, dist2, sensor_dist2;
    };
    static Projection project(const Camera& c, const Vec3& x0, const LaneVec3& x1);
    // The same from four lens points, lane k from lane k of x0 (the light tracer's t = 1).
    static Projection project(const Camera& c, const LaneVec3& x0, const LaneVec3& x1);
    static Lanes importance(const Camera& c, const Projection& p);
    // direction_pdf_w() moved to the area at x1 (to_area_pdf), given cos_x1_dist =
    // |x1 - x0| cos at x1: pdf_sensor_a B^2 cos_x1_dist / axial^3, without a square
    // root; for one point (the form the lanes are held to) and for four.
    static double area_pdf(const Camera& c, const Camera::Projection& p, double pdf_sensor_a, double cos_x1_dist);
    static Lanes area_pdf(const Camera& c, const Projection& p, double pdf_sensor_a, Lanes cos_x1_dist);
    // The lanes where intersect_lens() finds a lens point.
    static LaneMask crosses_lens(const Camera& c, const LaneVec3& origin, const LaneVec3& dir, Lanes t_max);

private:
    // project() in each lane, from one lens point or from four (X0: Vec3 or LaneVec3).
    template <class X0>
    static Projection project_lanes(const Camera& c, const X0& x0, const LaneVec3& x1);
};

}  // namespace edubpt
