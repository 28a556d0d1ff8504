#include "engine/camera_lanes.h"

#include "probability/pdf_conversion.h"

namespace edubpt {

LaneVec3 CameraLanes::sensor_point(const Camera& c, Lanes fx, Lanes fy) {
    return c.sensor_center_ + c.right_ * (c.half_sensor_width_ - fx * c.pixel_width_) +
           c.up_ * (fy * c.pixel_height_ - c.half_sensor_height_);
}

LaneVec3 CameraLanes::sample_lens(const Camera& c, LaneRng& rng) {
    if (c.is_pinhole()) return {splat(c.lens_center_.x), splat(c.lens_center_.y), splat(c.lens_center_.z)};
    const auto [u1, u2] = rng.uniform2();
    const LaneVec3 d = sample_uniform_disk(u1, u2) * c.lens_radius_;
    return c.lens_center_ + c.right_ * d.x + c.up_ * d.y;
}

LaneVec3 CameraLanes::focus_point(const Camera& c, const LaneVec3& x_sensor) {
    return c.lens_center_ + (c.lens_center_ - x_sensor) * c.A_over_B_;
}

template <class X0>
CameraLanes::Projection CameraLanes::project_lanes(const Camera& c, const X0& x0, const LaneVec3& x1) {
    const LaneVec3 d = x1 - x0;
    const Lanes axial = dot(d, c.axis_);
    const LaneVec3 x_focus = x0 + d * (c.A_ / axial);
    const LaneVec3 x_sensor = c.lens_center_ + (c.lens_center_ - x_focus) * c.B_over_A_;
    const LaneVec3 local = x_sensor - c.sensor_center_;
    const Lanes fx = (c.half_sensor_width_ - dot(local, c.right_)) * c.inv_pixel_width_;
    const Lanes fy = (dot(local, c.up_) + c.half_sensor_height_) * c.inv_pixel_height_;
    const LaneMask on_sensor =
        (axial > 0) & (fx >= 0) & (fx < double(c.width_)) & (fy >= 0) & (fy < double(c.height_));
    // Pixel indices as project() truncates them, 0 where off the sensor.
    const LaneMask px = __builtin_convertvector(select(on_sensor, fx, splat(0.0)), LaneMask);
    const LaneMask py = __builtin_convertvector(select(on_sensor, fy, splat(0.0)), LaneMask);
    const LaneMask last_x = LaneMask{} + (c.width_ - 1), last_y = LaneMask{} + (c.height_ - 1);
    return {on_sensor, px < last_x ? px : last_x, py < last_y ? py : last_y, axial, dot(d, d),
            length_squared(x0 - x_sensor)};
}

CameraLanes::Projection CameraLanes::project(const Camera& c, const Vec3& x0, const LaneVec3& x1) {
    return project_lanes(c, x0, x1);
}

CameraLanes::Projection CameraLanes::project(const Camera& c, const LaneVec3& x0, const LaneVec3& x1) {
    return project_lanes(c, x0, x1);
}

Lanes CameraLanes::importance(const Camera& c, const Projection& p) {
    const Lanes ratio = (c.B_ * c.B_ * p.dist2) / (p.sensor_dist2 * (p.axial * p.axial));
    return c.sensitivity() * ratio * ratio;
}

double CameraLanes::area_pdf(const Camera& c, const Camera::Projection& p, double pdf_sensor_a,
                             double cos_x1_dist) {
    // direction_pdf_w = pdf B^2 |d|^3 / axial^3 moved to the area at x1: passed as
    // p_w / |d|^3 and |d| cos_x1, so that |d|^2 / |d|^2 = 1 is left over.
    return area_pdf_from_solid_angle(pdf_sensor_a * c.B_ * c.B_ / (p.axial * p.axial * p.axial), cos_x1_dist, 1.0);
}

Lanes CameraLanes::area_pdf(const Camera& c, const Projection& p, double pdf_sensor_a, Lanes cos_x1_dist) {
    return area_pdf_from_solid_angle(pdf_sensor_a * c.B_ * c.B_ / (p.axial * p.axial * p.axial), cos_x1_dist, 1.0);
}

LaneMask CameraLanes::crosses_lens(const Camera& c, const LaneVec3& origin, const LaneVec3& dir, Lanes t_max) {
    // intersect_lens()'s arithmetic in each lane, without its early exits.
    if (c.is_pinhole()) return LaneMask{};
    const Lanes facing = dot(dir, c.axis_);
    const Lanes t = dot(c.lens_center_ - origin, c.axis_) / facing;
    const LaneVec3 x0 = origin + dir * t;
    return (facing < 0) & (t > 0) & (t < t_max) &
           ~(length_squared(x0 - c.lens_center_) > c.lens_radius_ * c.lens_radius_);
}

}  // namespace edubpt
