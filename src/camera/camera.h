// Chapter "camera" (カメラモデル): a physical sensor behind a thin lens.
//
// The sensor lies at distance B behind the lens, the plane in focus (object
// plane) at distance A in front of it. A sensor point x_I and a lens point x0
// define a ray: it leaves x0 towards x_V, the point of the object plane
// conjugate to x_I. Depth of field, bokeh and vignetting follow from this model.
#pragma once
#include <optional>

#include "core/rng.h"
#include "core/sampling.h"
#include "core/scene.h"

namespace edubpt {

class Camera {
public:
    explicit Camera(const CameraSettings& settings);

    int width() const { return width_; }
    int height() const { return height_; }
    int pixel_count() const { return width_ * height_; }
    bool is_pinhole() const { return lens_radius_ == 0; }
    const Vec3& axis() const { return axis_; }  // lens normal, towards the scene
    const Vec3& lens_center() const { return lens_center_; }
    double sensor_to_lens() const { return B_; }
    double lens_to_object_plane() const { return A_; }
    double lens_radius() const { return lens_radius_; }
    double pixel_area() const { return pixel_area_; }
    double sensor_area() const { return pixel_area_ * width_ * height_; }

    // Sensitivity W = scale / pixel area, the same for R, G and B (lecture Part 2).
    double sensitivity() const { return W_; }

    // Sensor point at continuous pixel coordinates (fx, fy): column fx from the
    // left and row fy from the top of the output image. The lens forms an
    // inverted image, so the image is read off the sensor turned by 180 degrees.
    Vec3 sensor_point(double fx, double fy) const;

    // Uniform point on the lens: p_A = 1 / (pi r^2). A pinhole returns its centre
    // without drawing any random number.
    Vec3 sample_lens(Rng& rng) const;
    // Area pdf of sample_lens. A pinhole's aperture counts as one unit of area:
    // its sensitivity is per unit aperture (chapter "camera").
    double lens_pdf_a() const { return lens_pdf_a_; }

    // x_V: the point of the object plane conjugate to the sensor point x_I.
    Vec3 focus_point(const Vec3& sensor_point) const;

    // Where a path that leaves the lens point x0 towards x1 images on the sensor.
    // The angles as lengths, so that no square root is taken where only squares of
    // the cosines are needed: cos theta_1 = axial / |x1 - x0| (the angle of x1 - x0
    // to the axis) and cos theta_I = B / |x0 - x_I| (the angle of x0 - x_I).
    struct Projection {
        Vec3 sensor_point;   // x_I
        int px = 0, py = 0;  // its pixel
        double axial = 1;         // (x1 - x0) . axis = |x1 - x0| cos theta_1
        double dist2 = 1;         // |x1 - x0|^2
        double sensor_dist2 = 1;  // |x0 - x_I|^2
        double cos_scene() const { return axial / std::sqrt(dist2); }
    };
    std::optional<Projection> project(const Vec3& x0, const Vec3& x1) const;

    // W'(x0 -> x1) = W cos^4(theta_I) / cos^4(theta_1): the sensitivity moved from
    // the sensor to the scene vertex x1 (lecture Part 4). Use with G(x0 <-> x1).
    double importance(const Projection& p) const;

    // Solid-angle pdf at x0 of the direction towards x1, for sensor points drawn
    // with area density pdf_sensor_a: pdf_sensor_a * B^2 / cos^3(theta_1).
    double direction_pdf_w(const Projection& p, double pdf_sensor_a) const;

    // A ray from the scene that crosses the lens from the front before t_max:
    // the lens point x0 (for light tracing, strategy t = 0). Never for a pinhole.
    std::optional<Vec3> intersect_lens(const Vec3& origin, const Vec3& dir, double t_max) const;

private:
    // The engine's four-lane forms of these functions (src/engine/camera_lanes.h)
    // read the same members.
    friend struct CameraLanes;

    int width_, height_;
    Vec3 axis_, right_, up_;
    Vec3 sensor_center_, lens_center_;
    double sensor_width_, sensor_height_;
    double B_, A_, lens_radius_, sensitivity_;
    double pixel_width_, pixel_height_, pixel_area_, lens_pdf_a_;
    double inv_pixel_width_, inv_pixel_height_;  // for project()
    double half_sensor_width_, half_sensor_height_;
    double W_, A_over_B_, B_over_A_;  // sensitivity_ / pixel_area_, A / B, B / A
};

}  // namespace edubpt
