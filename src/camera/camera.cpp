#include "camera/camera.h"

namespace edubpt {

Camera::Camera(const CameraSettings& s)
    : width_(s.width), height_(s.height), axis_(glm::normalize(s.direction)),
      sensor_center_(s.sensor_center), sensor_height_(s.sensor_height), B_(s.sensor_to_lens),
      A_(s.lens_to_object_plane), lens_radius_(s.lens_radius), sensitivity_(s.sensitivity) {
    right_ = glm::normalize(glm::cross(axis_, s.up));
    up_ = glm::cross(right_, axis_);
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
Vec3 Camera::sensor_point(double fx, double fy) const {
    return sensor_center_ + right_ * (half_sensor_width_ - fx * pixel_width_) +
           up_ * (fy * pixel_height_ - half_sensor_height_);
}
// ANCHOR_END: sensor_point

// ANCHOR: sample_lens
Vec3 Camera::sample_lens(Rng& rng) const {
    if (is_pinhole()) return lens_center_;  // no lens sampling for a pinhole
    const auto [u1, u2] = rng.uniform2();
    const Vec3 d = sample_uniform_disk(u1, u2) * lens_radius_;
    return lens_center_ + right_ * d.x + up_ * d.y;
}
// ANCHOR_END: sample_lens

// ANCHOR: focus_point
Vec3 Camera::focus_point(const Vec3& x_sensor) const {
    // Through the lens centre, scaled by A/B: the thin-lens conjugate point.
    return lens_center_ + (lens_center_ - x_sensor) * A_over_B_;
}
// ANCHOR_END: focus_point

// ANCHOR: project
std::optional<Camera::Projection> Camera::project(const Vec3& x0, const Vec3& x1) const {
    const Vec3 d = x1 - x0;
    const double axial = glm::dot(d, axis_);  // |d| cos theta_1
    if (!(axial > 0)) return std::nullopt;    // behind the lens
    const Vec3 x_focus = x0 + d * (A_ / axial);  // on the object plane, A / cos theta_1 from x0
    const Vec3 x_sensor = lens_center_ + (lens_center_ - x_focus) * B_over_A_;
    // sensor_point() backwards: the pixel coordinates of x_I.
    const Vec3 local = x_sensor - sensor_center_;
    const double fx = (half_sensor_width_ - glm::dot(local, right_)) * inv_pixel_width_;
    const double fy = (glm::dot(local, up_) + half_sensor_height_) * inv_pixel_height_;
    if (!(fx >= 0 && fx < double(width_) && fy >= 0 && fy < double(height_))) return std::nullopt;
    Projection p;
    p.sensor_point = x_sensor;
    p.px = std::min(static_cast<int>(fx), width_ - 1);
    p.py = std::min(static_cast<int>(fy), height_ - 1);
    p.axial = axial;
    p.dist2 = glm::dot(d, d);
    p.sensor_dist2 = length_squared(x0 - x_sensor);  // |x0 - x_I| = B / cos theta_I
    return p;
}
// ANCHOR_END: project

// ANCHOR: importance
double Camera::importance(const Projection& p) const {
    // cos^2 theta_I / cos^2 theta_1 = (B^2 / |x0 - x_I|^2) / (axial^2 / |x1 - x0|^2)
    const double ratio = (B_ * B_ * p.dist2) / (p.sensor_dist2 * (p.axial * p.axial));
    return sensitivity() * ratio * ratio;
}

double Camera::direction_pdf_w(const Projection& p, double pdf_sensor_a) const {
    const double cos_scene = p.cos_scene();
    return pdf_sensor_a * B_ * B_ / (cos_scene * cos_scene * cos_scene);
}
// ANCHOR_END: importance

std::optional<Vec3> Camera::intersect_lens(const Vec3& origin, const Vec3& dir,
                                           double t_max) const {
    if (is_pinhole()) return std::nullopt;
    const double facing = glm::dot(dir, axis_);
    if (!(facing < 0)) return std::nullopt;  // only light arriving from the front
    const double t = glm::dot(lens_center_ - origin, axis_) / facing;
    if (!(t > 0 && t < t_max)) return std::nullopt;
    const Vec3 x0 = origin + dir * t;
    if (length_squared(x0 - lens_center_) > lens_radius_ * lens_radius_) return std::nullopt;
    return x0;
}

}  // namespace edubpt
