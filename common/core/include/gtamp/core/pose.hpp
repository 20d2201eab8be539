#pragma once
/// Pose helpers: roll-pitch-yaw about fixed X, Y, Z axes (the URDF convention).
#include <Eigen/Geometry>

namespace gtamp {

using Pose3 = Eigen::Isometry3d;

Pose3 make_pose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
/// Roll, pitch, yaw of a rotation, inverse of make_pose's rotation part.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& rotation);
/// Translation distance (m) and rotation angle (rad) between two poses.
double translation_error(const Pose3& a, const Pose3& b);
double rotation_error(const Pose3& a, const Pose3& b);

}  // namespace gtamp
