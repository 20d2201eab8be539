#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gtamp/core/shape.hpp"

namespace gtamp {
namespace {

TEST(Shape, FactoriesSetKindAndDimensions) {
  const Shape b = Shape::box({0.1, 0.2, 0.3});
  EXPECT_EQ(b.kind, Shape::Kind::kBox);
  EXPECT_EQ(b.size, Eigen::Vector3d(0.1, 0.2, 0.3));
  const Shape c = Shape::cylinder(0.05, 0.4);
  EXPECT_EQ(c.kind, Shape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(c.radius, 0.05);
  EXPECT_DOUBLE_EQ(c.length, 0.4);
  const Shape s = Shape::sphere(0.25);
  EXPECT_EQ(s.kind, Shape::Kind::kSphere);
  EXPECT_DOUBLE_EQ(s.radius, 0.25);
}

TEST(Shape, InflatedBoxGrowsEveryEdgeByTwiceTheMargin) {
  const Shape b = Shape::box({0.1, 0.2, 0.3}).inflated(0.01);
  EXPECT_EQ(b.kind, Shape::Kind::kBox);
  EXPECT_NEAR(b.size.x(), 0.12, 1e-12);
  EXPECT_NEAR(b.size.y(), 0.22, 1e-12);
  EXPECT_NEAR(b.size.z(), 0.32, 1e-12);
}

TEST(Shape, InflatedCylinderGrowsRadiusAndBothEnds) {
  const Shape c = Shape::cylinder(0.05, 0.4).inflated(0.02);
  EXPECT_EQ(c.kind, Shape::Kind::kCylinder);
  EXPECT_NEAR(c.radius, 0.07, 1e-12);
  EXPECT_NEAR(c.length, 0.44, 1e-12);
  EXPECT_NEAR(c.half_height(), 0.22, 1e-12);
}

TEST(Shape, InflatedSphereGrowsRadius) {
  const Shape s = Shape::sphere(0.25).inflated(0.05);
  EXPECT_EQ(s.kind, Shape::Kind::kSphere);
  EXPECT_NEAR(s.radius, 0.30, 1e-12);
  EXPECT_NEAR(s.half_height(), 0.30, 1e-12);
}

TEST(Shape, InflatedByZeroIsUnchanged) {
  const Shape b = Shape::box({0.1, 0.2, 0.3}).inflated(0.0);
  EXPECT_EQ(b.size, Eigen::Vector3d(0.1, 0.2, 0.3));
  const Shape c = Shape::cylinder(0.05, 0.4).inflated(0.0);
  EXPECT_EQ(c.radius, 0.05);
  EXPECT_EQ(c.length, 0.4);
}

TEST(Shape, HalfHeight) {
  EXPECT_DOUBLE_EQ(Shape::box({1.0, 2.0, 0.3}).half_height(), 0.15);
  EXPECT_DOUBLE_EQ(Shape::cylinder(0.5, 0.8).half_height(), 0.4);
  EXPECT_DOUBLE_EQ(Shape::sphere(0.7).half_height(), 0.7);
}

TEST(Shape, BoxHullPointsAreTheEightDistinctCorners) {
  const Eigen::Vector3d size(0.2, 0.4, 0.6);
  const auto points = Shape::box(size).hull_points();
  ASSERT_EQ(points.size(), 8u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(std::abs(points[i].x()), 0.1, 1e-12);
    EXPECT_NEAR(std::abs(points[i].y()), 0.2, 1e-12);
    EXPECT_NEAR(std::abs(points[i].z()), 0.3, 1e-12);
    for (std::size_t j = i + 1; j < points.size(); ++j) EXPECT_GT((points[i] - points[j]).norm(), 0.1);
  }
}

// The hull of the points must contain the shape: every surface point of the shape lies
// inside the convex hull (checked through the hull's supporting half-spaces in many
// directions), and the hull is tight (no more than 1% larger for the cylinder).
double support(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& dir) {
  double best = -1e9;
  for (const auto& p : points) best = std::max(best, p.dot(dir));
  return best;
}

TEST(Shape, CylinderHullContainsTheCylinderTightly) {
  const double r = 0.05, l = 0.4;
  const auto points = Shape::cylinder(r, l).hull_points();
  ASSERT_EQ(points.size(), 48u);
  for (int k = 0; k < 360; ++k) {
    const double a = k * std::numbers::pi / 180.0;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    const double s = support(points, dir);
    EXPECT_GE(s, r - 1e-12) << "direction " << k << " deg cuts the rim";
    EXPECT_LE(s, r * 1.01) << "hull is loose at " << k << " deg";
  }
  EXPECT_NEAR(support(points, Eigen::Vector3d::UnitZ()), 0.5 * l, 1e-12);
  EXPECT_NEAR(support(points, -Eigen::Vector3d::UnitZ()), 0.5 * l, 1e-12);
}

TEST(Shape, SphereHullContainsTheSphereInEveryDirection) {
  const double r = 0.3;
  const auto points = Shape::sphere(r).hull_points();
  ASSERT_FALSE(points.empty());
  for (int i = 0; i < 200; ++i) {
    const double theta = std::acos(1.0 - 2.0 * (i + 0.5) / 200.0), phi = i * 2.399963;
    const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    EXPECT_GE(support(points, dir), r - 1e-12);
  }
  EXPECT_NEAR(support(points, Eigen::Vector3d::UnitX()), r, 1e-12);  // tight along the axes
}

}  // namespace
}  // namespace gtamp
