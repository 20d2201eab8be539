#include "gtamp/core/pose.hpp"

#include <cmath>

namespace gtamp {

Pose3 make_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose3 pose = Pose3::Identity();
  pose.translation() = xyz;
  pose.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return pose;
}

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::abs(std::cos(pitch)) < 1e-9) {  // gimbal lock: put everything in yaw
    return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
  }
  // Roll from the order-one entries of Rz(yaw)^T * R rather than from r(2,1), r(2,2), which
  // shrink with cos(pitch): near gimbal lock their rounding would make roll and yaw disagree.
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  return {std::atan2(sy * r(0, 2) - cy * r(1, 2), cy * r(1, 1) - sy * r(0, 1)), pitch, yaw};
}

double translation_error(const Pose3& a, const Pose3& b) { return (a.translation() - b.translation()).norm(); }

double rotation_error(const Pose3& a, const Pose3& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace gtamp
