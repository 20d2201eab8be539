#include "gtamp/core/shape.hpp"

#include <cmath>
#include <numbers>

namespace gtamp {

Shape Shape::box(const Eigen::Vector3d& full_size) {
  Shape s;
  s.kind = Kind::kBox;
  s.size = full_size;
  return s;
}

Shape Shape::cylinder(double r, double l) {
  Shape s;
  s.kind = Kind::kCylinder;
  s.radius = r;
  s.length = l;
  return s;
}

Shape Shape::sphere(double r) {
  Shape s;
  s.kind = Kind::kSphere;
  s.radius = r;
  return s;
}

Shape Shape::from_mesh(std::shared_ptr<const Mesh> mesh) {
  Shape s;
  s.kind = Kind::kMesh;
  s.mesh = std::move(mesh);
  return s;
}

Shape Shape::inflated(double margin) const {
  Shape s = *this;
  if (kind == Kind::kMesh) {
    if (margin > 0.0) s.mesh = mesh->inflated(margin);
    return s;
  }
  s.size += Eigen::Vector3d::Constant(2.0 * margin);
  if (kind != Kind::kBox) s.radius += margin;
  if (kind == Kind::kCylinder) s.length += 2.0 * margin;
  return s;
}

double Shape::half_height() const {
  switch (kind) {
    case Kind::kBox: return 0.5 * size.z();
    case Kind::kCylinder: return 0.5 * length;
    case Kind::kSphere: return radius;
    case Kind::kMesh: return -mesh->min.z();
  }
  return 0.0;
}

std::vector<Eigen::Vector3d> Shape::hull_points() const {
  std::vector<Eigen::Vector3d> points;
  switch (kind) {
    case Kind::kBox: {
      const Eigen::Vector3d h = 0.5 * size;
      for (int i = 0; i < 8; ++i)
        points.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
      break;
    }
    case Kind::kCylinder: {
      // A circumscribed 24-gon, so the hull contains the rim.
      const double r = radius / std::cos(std::numbers::pi / 24.0);
      for (int k = 0; k < 24; ++k) {
        const double a = k * std::numbers::pi / 12.0;
        for (double z : {-0.5 * length, 0.5 * length}) points.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
      break;
    }
    case Kind::kSphere: {
      // The corners of the bounding cube: conservative, and rotation-proof.
      for (int i = 0; i < 8; ++i)
        points.emplace_back((i & 1 ? 1 : -1) * radius, (i & 2 ? 1 : -1) * radius, (i & 4 ? 1 : -1) * radius);
      break;
    }
    case Kind::kMesh: points = mesh->hull_vertices; break;
  }
  return points;
}

}  // namespace gtamp
