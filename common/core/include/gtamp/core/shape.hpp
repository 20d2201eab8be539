#pragma once
/// Primitive rigid shapes shared by robots, objects and regions.
#include <Eigen/Geometry>
#include <vector>

namespace gtamp {

/// A box (full edge lengths), a cylinder (radius, length along local z, centred) or a
/// sphere (radius). Units: metres.
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box only
  double radius = 0.0;                             ///< cylinder and sphere
  double length = 0.0;                             ///< cylinder only

  static Shape box(const Eigen::Vector3d& full_size);
  static Shape cylinder(double radius, double length);
  static Shape sphere(double radius);

  /// The same shape grown by `margin` on every side (margin >= 0).
  Shape inflated(double margin) const;
  /// Points in the shape's own frame whose convex hull contains the shape (box corners; a
  /// circumscribed 24-gon at each cylinder end; the sphere's bounding-cube corners).
  std::vector<Eigen::Vector3d> hull_points() const;
  /// Half extent along local z (for resting a shape on a surface).
  double half_height() const;
};

}  // namespace gtamp
