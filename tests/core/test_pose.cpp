#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "gtamp/core/pose.hpp"

namespace gtamp {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d rot(double roll, double pitch, double yaw) {
  // Fixed-axis X, then Y, then Z: R = Rz(yaw) * Ry(pitch) * Rx(roll), written out by hand.
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw),
               sy = std::sin(yaw);
  Eigen::Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

TEST(Pose, MakePoseMatchesHandWrittenRpyMatrix) {
  const Pose3 p = make_pose({1.0, -2.0, 0.5}, {0.3, -0.7, 2.1});
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(1.0, -2.0, 0.5), 1e-15));
  EXPECT_LT((p.linear() - rot(0.3, -0.7, 2.1)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pose, MakePoseYawOnlyRotatesXIntoY) {
  const Pose3 p = make_pose(Eigen::Vector3d::Zero(), {0.0, 0.0, kPi / 2});
  EXPECT_LT((p.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Pose, RpyRoundTripOverRandomAngles) {
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d rpy(angle(gen), pitch(gen), angle(gen));
    const Eigen::Matrix3d r = make_pose(Eigen::Vector3d::Zero(), rpy).linear();
    const Eigen::Vector3d back = rpy_of(r);
    // Away from gimbal lock the angles themselves are unique.
    EXPECT_LT((back - rpy).cwiseAbs().maxCoeff(), 1e-9) << "rpy " << rpy.transpose() << " got " << back.transpose();
    EXPECT_LT((make_pose(Eigen::Vector3d::Zero(), back).linear() - r).cwiseAbs().maxCoeff(), 1e-12);
  }
}

void check_round_trip_at_pitch(double pitch, double tolerance, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d rpy(angle(gen), pitch, angle(gen));
    const Eigen::Matrix3d r = make_pose(Eigen::Vector3d::Zero(), rpy).linear();
    const Eigen::Vector3d back = rpy_of(r);
    // Roll and yaw are (nearly) not unique here; the rotation itself must be reproduced.
    ASSERT_TRUE(back.allFinite());
    EXPECT_LT((make_pose(Eigen::Vector3d::Zero(), back).linear() - r).cwiseAbs().maxCoeff(), tolerance)
        << "pitch " << pitch << " rpy " << rpy.transpose() << " got " << back.transpose();
    EXPECT_NEAR(back.y(), pitch, 1e-6);
  }
}

TEST(Pose, RpyRoundTripNearGimbalLock) {
  // cos(pitch) between 2e-9 and 1e-4: roll and yaw must stay consistent with each other, so
  // the rotation is reproduced to rounding error (a roll taken from the tiny entries r(2,1),
  // r(2,2) is off by ~1e-16 / cos(pitch), up to 1e-7 here).
  std::uint64_t seed = 1;
  for (double eps : {2e-9, 1e-8, 1e-7, 1e-6, 1e-4}) {
    check_round_trip_at_pitch(kPi / 2 - eps, 1e-12, seed++);
    check_round_trip_at_pitch(-kPi / 2 + eps, 1e-12, seed++);
  }
}

TEST(Pose, RpyRoundTripAtGimbalLock) {
  // Exactly at (and within 1e-9 of) the lock everything goes into yaw; what is dropped is of
  // the order of cos(pitch).
  std::uint64_t seed = 100;
  for (double pitch : {kPi / 2, -kPi / 2, kPi / 2 - 1e-12, -kPi / 2 + 1e-12, kPi / 2 - 5e-10})
    check_round_trip_at_pitch(pitch, 5e-9, seed++);
  const Eigen::Vector3d locked = rpy_of(make_pose(Eigen::Vector3d::Zero(), {0.3, kPi / 2, 0.5}).linear());
  EXPECT_NEAR(locked.x(), 0.0, 1e-12);
  EXPECT_NEAR(locked.z(), 0.5 - 0.3, 1e-9);  // at +pi/2 only yaw - roll is defined
  const Eigen::Vector3d locked_down = rpy_of(make_pose(Eigen::Vector3d::Zero(), {0.3, -kPi / 2, 0.5}).linear());
  EXPECT_NEAR(locked_down.z(), 0.5 + 0.3, 1e-9);  // at -pi/2 only yaw + roll is defined
}

TEST(Pose, TranslationAndRotationError) {
  const Pose3 a = make_pose({0, 0, 0}, {0, 0, 0});
  const Pose3 b = make_pose({3, 4, 0}, {0, 0, 0.25});
  EXPECT_NEAR(translation_error(a, b), 5.0, 1e-12);
  EXPECT_NEAR(rotation_error(a, b), 0.25, 1e-12);
  EXPECT_NEAR(rotation_error(b, a), 0.25, 1e-12);
  const Pose3 c = make_pose({0, 0, 0}, {0.4, 0, 0});
  EXPECT_NEAR(rotation_error(a, c), 0.4, 1e-12);
  EXPECT_NEAR(rotation_error(c, c), 0.0, 1e-12);
}

}  // namespace
}  // namespace gtamp
