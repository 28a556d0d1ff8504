#include "camera/camera.h"

#include "probability/pdf_conversion.h"

namespace edubpt {

Camera::Camera(const CameraSettings& s)
    : width_(s.width), height_(s.height), axis_(normalize(s.direction)),
      sensor_center_(s.sensor_center), sensor_height_(s.sensor_height), B_(s.sensor_to_lens),
      A_(s.lens_to_object_plane), lens_radius_(s.lens_radius), sensitivity_(s.sensitivity) {
    right_ = normalize(cross(axis_, s.up));
    up_ = cross(right_, axis_);
    sensor_width_ = sensor_height_ * width_ / height_;
    lens_center_ = sensor_center_ + axis_ * B_;
    pixel_width_ = sensor_width_ / width_;
    pixel_height_ = sensor_height_ / height_;
    pixel_area_ = pixel_width_ * pixel_height_;
    inv_pixel_width_ = 1.0 / pixel_width_;
    inv_pixel_height_ = 1.0 / pixel_height_;
    half_sensor_width_ = 0.5 * sensor_width_;
    half_sensor_height_ = 0.5 * sensor_height_;
    W_ = sensitivity_ / pixel_area_;
    A_over_B_ = A_ / B_;
    B_over_A_ = B_ / A_;
    lens_pdf_a_ = is_pinhole() ? 1.0 : uniform_disk_pdf_a(lens_radius_);
}

// ANCHOR: sensor_point
template <class T>  // double, or Lanes: four points at once (chapter "path tracing")
Vec3Of<T> Camera::sensor_point_of(T fx, T fy) const {
    return sensor_center_ + right_ * (half_sensor_width_ - fx * pixel_width_) +
           up_ * (fy * pixel_height_ - half_sensor_height_);
}
// ANCHOR_END: sensor_point

// ANCHOR: sample_lens
template <class R>  // Rng, or LaneRng: four lens points at once
auto Camera::sample_lens_of(R& rng) const -> Vec3Of<decltype(rng.uniform())> {
    using T = decltype(rng.uniform());
    if (is_pinhole()) return broadcast<T>(lens_center_);  // no lens sampling for a pinhole
    const T u1 = rng.uniform(), u2 = rng.uniform();
    const Vec3Of<T> d = sample_uniform_disk(u1, u2) * lens_radius_;
    return lens_center_ + right_ * d.x + up_ * d.y;
}
// ANCHOR_END: sample_lens

// ANCHOR: focus_point
template <class V>
V Camera::focus_point_of(const V& x_sensor) const {
    // Through the lens centre, scaled by A/B: the thin-lens conjugate point.
    return lens_center_ + (lens_center_ - x_sensor) * A_over_B_;
}
// ANCHOR_END: focus_point

Vec3 Camera::sensor_point(double fx, double fy) const { return sensor_point_of(fx, fy); }
LaneVec3 Camera::sensor_point(Lanes fx, Lanes fy) const { return sensor_point_of(fx, fy); }
Vec3 Camera::sample_lens(Rng& rng) const { return sample_lens_of(rng); }
LaneVec3 Camera::sample_lens(LaneRng& rng) const { return sample_lens_of(rng); }
Vec3 Camera::focus_point(const Vec3& x_sensor) const { return focus_point_of(x_sensor); }
LaneVec3 Camera::focus_point(const LaneVec3& x_sensor) const { return focus_point_of(x_sensor); }

// ANCHOR: project
template <class V>  // Vec3, or LaneVec3: four scene points seen from one lens point
auto Camera::project_of(const Vec3& x0, const V& x1) const -> ProjectionOf<decltype(x1.x)> {
    using T = decltype(x1.x);
    const V d = x1 - x0;
    ProjectionOf<T> p;
    p.axial = dot(d, axis_);  // |d| cos theta_1; behind the lens if not > 0
    const V x_focus = x0 + d * (A_ / p.axial);  // on the object plane, A / cos theta_1 from x0
    const V sensor_point = lens_center_ + (lens_center_ - x_focus) * B_over_A_;
    // sensor_point_of() backwards: the pixel coordinates of x_I.
    const V local = sensor_point - sensor_center_;
    p.fx = (half_sensor_width_ - dot(local, right_)) * inv_pixel_width_;
    p.fy = (dot(local, up_) + half_sensor_height_) * inv_pixel_height_;
    p.on_sensor = (p.axial > 0) & (p.fx >= 0) & (p.fx < double(width_)) & (p.fy >= 0) & (p.fy < double(height_));
    p.sensor_point = sensor_point;
    p.dist2 = dot(d, d);
    p.sensor_dist2 = length_squared(x0 - sensor_point);  // |x0 - x_I| = B / cos theta_I
    return p;
}

std::optional<Camera::Projection> Camera::project(const Vec3& x0, const Vec3& x1) const {
    if (!(dot(x1 - x0, axis_) > 0)) return std::nullopt;  // behind the lens: nothing to compute
    const ProjectionOf<double> p = project_of(x0, x1);
    if (!p.on_sensor) return std::nullopt;
    return Projection{p.sensor_point, std::min(static_cast<int>(p.fx), width_ - 1),
                      std::min(static_cast<int>(p.fy), height_ - 1), p.axial, p.dist2, p.sensor_dist2};
}
// ANCHOR_END: project

Camera::LaneProjection Camera::project(const Vec3& x0, const LaneVec3& x1) const {
    const ProjectionOf<Lanes> p = project_of(x0, x1);
    // Pixel indices as project() truncates them, 0 where off the sensor.
    const LaneMask px = __builtin_convertvector(select(p.on_sensor, p.fx, splat(0.0)), LaneMask);
    const LaneMask py = __builtin_convertvector(select(p.on_sensor, p.fy, splat(0.0)), LaneMask);
    const LaneMask last_x = LaneMask{} + (width_ - 1), last_y = LaneMask{} + (height_ - 1);
    return {p.on_sensor, px < last_x ? px : last_x, py < last_y ? py : last_y, p.axial, p.dist2, p.sensor_dist2};
}

// ANCHOR: importance
template <class P>  // Projection, or LaneProjection: four at once
auto Camera::importance_of(const P& p) const {
    // cos^2 theta_I / cos^2 theta_1 = (B^2 / |x0 - x_I|^2) / (axial^2 / |x1 - x0|^2)
    const auto ratio = (B_ * B_ * p.dist2) / (p.sensor_dist2 * (p.axial * p.axial));
    return sensitivity() * ratio * ratio;
}

double Camera::direction_pdf_w(const Projection& p, double pdf_sensor_a) const {
    const double cos_scene = p.cos_scene();
    return pdf_sensor_a * B_ * B_ / (cos_scene * cos_scene * cos_scene);
}

template <class P, class T>
T Camera::area_pdf_of(const P& p, double pdf_sensor_a, T cos_x1_dist) const {
    // direction_pdf_w = pdf B^2 |d|^3 / axial^3 moved to the area at x1: passed as
    // p_w / |d|^3 and |d| cos_x1, so that |d|^2 / |d|^2 = 1 is left over.
    return area_pdf_from_solid_angle(pdf_sensor_a * B_ * B_ / (p.axial * p.axial * p.axial), cos_x1_dist, 1.0);
}
// ANCHOR_END: importance

double Camera::importance(const Projection& p) const { return importance_of(p); }
Lanes Camera::importance(const LaneProjection& p) const { return importance_of(p); }
double Camera::area_pdf(const Projection& p, double pdf_sensor_a, double cos_x1_dist) const {
    return area_pdf_of(p, pdf_sensor_a, cos_x1_dist);
}
Lanes Camera::area_pdf(const LaneProjection& p, double pdf_sensor_a, Lanes cos_x1_dist) const {
    return area_pdf_of(p, pdf_sensor_a, cos_x1_dist);
}

std::optional<Vec3> Camera::intersect_lens(const Vec3& origin, const Vec3& dir,
                                           double t_max) const {
    if (is_pinhole()) return std::nullopt;
    const double facing = dot(dir, axis_);
    if (!(facing < 0)) return std::nullopt;  // only light arriving from the front
    const double t = dot(lens_center_ - origin, axis_) / facing;
    if (!(t > 0 && t < t_max)) return std::nullopt;
    const Vec3 x0 = origin + dir * t;
    if (length_squared(x0 - lens_center_) > lens_radius_ * lens_radius_) return std::nullopt;
    return x0;
}

LaneMask Camera::crosses_lens(const LaneVec3& origin, const LaneVec3& dir, Lanes t_max) const {
    // intersect_lens()'s arithmetic in each lane, without its early exits.
    if (is_pinhole()) return LaneMask{};
    const Lanes facing = dot(dir, axis_);
    const Lanes t = dot(lens_center_ - origin, axis_) / facing;
    const LaneVec3 x0 = origin + dir * t;
    return (facing < 0) & (t > 0) & (t < t_max) &
           ~(length_squared(x0 - lens_center_) > lens_radius_ * lens_radius_);
}

}  // namespace edubpt
