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

TEST(Shape, CylinderHullPointsLieOnBothRimsEvery15Degrees) {
  const double r = 0.05, l = 0.4;
  const auto points = Shape::cylinder(r, l).hull_points();
  ASSERT_EQ(points.size(), 48u);
  int top = 0, bottom = 0;
  for (const auto& p : points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), r, 1e-12);
    EXPECT_NEAR(std::abs(p.z()), 0.5 * l, 1e-12);
    (p.z() > 0 ? top : bottom)++;
  }
  EXPECT_EQ(top, 24);
  EXPECT_EQ(bottom, 24);
  // Every multiple of 15 degrees occurs on each rim.
  for (int k = 0; k < 24; ++k) {
    const double a = k * std::numbers::pi / 12.0;
    for (double z : {-0.5 * l, 0.5 * l}) {
      const Eigen::Vector3d expected(r * std::cos(a), r * std::sin(a), z);
      bool found = false;
      for (const auto& p : points) found = found || (p - expected).norm() < 1e-12;
      EXPECT_TRUE(found) << "angle " << k * 15 << " z " << z;
    }
  }
}

TEST(Shape, SphereHullPointsLieOnTheSphereAndReachPolesAndEquator) {
  const double r = 0.3;
  const auto points = Shape::sphere(r).hull_points();
  ASSERT_FALSE(points.empty());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& p : points) {
    EXPECT_NEAR(p.norm(), r, 1e-12);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Poles (+-z) and the equator extremes (+-x, +-y) are all present.
  EXPECT_NEAR(lo.x(), -r, 1e-12);
  EXPECT_NEAR(hi.x(), r, 1e-12);
  EXPECT_NEAR(lo.y(), -r, 1e-12);
  EXPECT_NEAR(hi.y(), r, 1e-12);
  EXPECT_NEAR(lo.z(), -r, 1e-12);
  EXPECT_NEAR(hi.z(), r, 1e-12);
}

}  // namespace
}  // namespace gtamp
