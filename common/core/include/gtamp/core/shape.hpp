#pragma once
/// Rigid shapes shared by robots, objects and regions: primitives and triangle meshes.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "gtamp/core/mesh.hpp"

namespace gtamp {

/// A box (full edge lengths), a cylinder (radius, length along local z, centred), a sphere
/// (radius) or a triangle mesh (in its own frame). Units: metres.
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box only
  double radius = 0.0;                             ///< cylinder and sphere
  double length = 0.0;                             ///< cylinder only
  std::shared_ptr<const Mesh> mesh;                ///< mesh only

  static Shape box(const Eigen::Vector3d& full_size);
  static Shape cylinder(double radius, double length);
  static Shape sphere(double radius);
  static Shape from_mesh(std::shared_ptr<const Mesh> mesh);

  /// The same shape grown by `margin` on every side (margin >= 0); a mesh becomes
  /// Mesh::inflated(margin).
  Shape inflated(double margin) const;
  /// Points in the shape's own frame whose convex hull contains the shape (box corners; a
  /// circumscribed 24-gon at each cylinder end; the sphere's bounding-cube corners; a mesh's
  /// hull vertices).
  std::vector<Eigen::Vector3d> hull_points() const;
  /// Extent below the shape's frame origin along local z (for resting a shape on a surface).
  double half_height() const;
};

}  // namespace gtamp
