// The image of a sphere: its silhouette is the outline of the cone it subtends (axis = the ray to its centre,
// half-angle asin(R / d)), and what a detector reports is the least-squares circle through that outline in
// the distorted image. Off the optical axis that circle's centre is not the projection of the sphere's
// centre (the outline is nearly an ellipse, stretched away from the axis, plus the lens distortion), and its
// radius is not f tan(half-angle): cone_of_outline_circle undoes both.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "msl/geometry/camera_model.hpp"

namespace msl::geometry {

/// A circle in the distorted image [px].
struct ImageCircle {
  double u = 0.0, v = 0.0, radius = 0.0;
};

/// A cone from the camera centre: unit axis in the camera optical frame and half-angle [rad].
struct ImageCone {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double half_angle_rad = 0.0;
};

/// Orthonormal e1, e2 completing unit `axis` to a right-handed frame, e1 as close to the camera x axis as
/// possible (so a virtual view on the optical axis is the image itself, u right and v down).
void tangent_basis(const Eigen::Vector3d& axis, Eigen::Vector3d* e1, Eigen::Vector3d* e2);

/// The least-squares (Kasa) circle through `points` samples of the outline of the cone with unit axis `axis`
/// (camera optical frame) and half-angle `half_angle_rad`, projected through `camera` with its distortion.
/// None if part of the outline is not in front of the camera.
std::optional<ImageCircle> cone_outline_circle(const PinholeCamera& camera, const Eigen::Vector3d& axis,
                                               double half_angle_rad, int points = 32);

/// The closed-form start of the inverse: the ray through the circle's centre, and the mean angle between it
/// and the rays through the four points a radius away (off by O(half-angle^2): up to 2.5 mrad at 1.2-3 m).
/// None if a ray cannot be undistorted or the half-angle is not in (1e-9, 1.5) rad.
std::optional<ImageCone> approximate_cone_of_circle(const PinholeCamera& camera, const ImageCircle& circle);

/// The cone whose outline circle (cone_outline_circle with `points`) is `circle`: the inverse, by fixed-point
/// iteration from the ray through the circle's centre (that ray misses the sphere's centre by up to 2.5 mrad
/// at 1.2-3 m off the axis, 0.6 mrad beyond; three iterations bring both angles within 1e-6 rad). None if a
/// ray cannot be undistorted or the outline leaves the front of the camera.
std::optional<ImageCone> cone_of_outline_circle(const PinholeCamera& camera, const ImageCircle& circle,
                                                int points = 32, int iterations = 3);

}  // namespace msl::geometry
