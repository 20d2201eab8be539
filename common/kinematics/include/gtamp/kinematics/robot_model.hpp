#pragma once
/// Robot models from URDF: joint space, forward kinematics of every link and inverse
/// kinematics of the tool frame (damped Newton in Eigen; the KDL chain is built from the
/// urdfdom model).
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gtamp/core/pose.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/core/shape.hpp"

namespace KDL {
class Chain;
}

namespace gtamp {

/// One coordinate of the configuration vector. A URDF `planar` joint J (axis z) becomes the
/// three coordinates J/x, J/y (m, in the joint frame) and J/yaw (rad).
struct Joint {
  enum class Kind { kRevolute, kContinuous, kPrismatic, kPlanarX, kPlanarY, kPlanarYaw };
  std::string name;
  Kind kind = Kind::kRevolute;
  double lower = 0.0;  ///< -inf for continuous joints and planar coordinates
  double upper = 0.0;  ///< +inf likewise
  double max_velocity = 1.0;  ///< rad/s or m/s (URDF limit velocity; 1.0 when absent)

  bool is_angular() const { return kind != Kind::kPrismatic && kind != Kind::kPlanarX && kind != Kind::kPlanarY; }
  bool is_bounded() const { return kind == Kind::kRevolute || kind == Kind::kPrismatic; }
};

/// A collision primitive rigidly attached to a link.
struct LinkShape {
  int link = 0;            ///< index into RobotModel::link_names()
  Pose3 origin;            ///< shape pose in the link frame
  Shape shape;
};

/// Options of an inverse-kinematics query.
struct IkOptions {
  int restarts = 24;                      ///< random seeds tried after the given seeds
  std::vector<Eigen::VectorXd> seeds;     ///< tried first, in order (e.g. the home pose)
  Eigen::VectorXd lower, upper;           ///< per-coordinate bounds; empty = the model's own
  double position_tolerance = 1e-4;       ///< m
  double rotation_tolerance = 1e-3;       ///< rad
  double distinct_tolerance = 1e-2;       ///< solutions closer than this (max-norm) are one
  int max_solutions = 8;                  ///< stop once this many distinct ones are found
};

class RobotModel {
 public:
  /// Parses a URDF file. Throws InputError naming the file and the offending element when
  /// it does not parse, has a joint type or geometry gtamp does not support, has movable
  /// joints off the chain root -> `tool_link`, or has no link `tool_link`.
  static std::shared_ptr<const RobotModel> load(const std::string& urdf_path, const std::string& tool_link);
  /// The same from URDF text; `source` names it in errors.
  static std::shared_ptr<const RobotModel> from_xml(const std::string& xml, const std::string& source,
                                                    const std::string& tool_link);

  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Index of a coordinate by name, or -1.
  int joint_index(const std::string& name) const;
  /// True when coordinates 0, 1, 2 are the x, y, yaw of a planar base joint.
  bool has_planar_base() const { return planar_base_; }

  /// Radius (m) of a sphere around the first movable joint that the tool never leaves
  /// (infinite for a planar base).
  double reach_radius() const { return reach_radius_; }
  const std::vector<std::string>& link_names() const { return link_names_; }
  int tool_link() const { return tool_link_; }
  const std::vector<LinkShape>& shapes() const { return shapes_; }
  /// Pairs of link indices joined by one joint, or by a chain of fixed joints; their
  /// shapes are never tested against each other.
  const std::vector<std::pair<int, int>>& adjacent_links() const { return adjacent_; }

  /// Poses of every link in the robot's root frame, indexed like link_names().
  void link_poses(const Eigen::VectorXd& q, std::vector<Pose3>& out) const;
  /// Pose of the tool link in the root frame.
  Pose3 tool_pose(const Eigen::VectorXd& q) const;

  /// All distinct configurations found whose tool pose (root frame) matches `tool_in_root`
  /// within the tolerances and that lie inside the bounds. Deterministic for a given rng.
  std::vector<Eigen::VectorXd> inverse_kinematics(const Pose3& tool_in_root, const IkOptions& options, Rng& rng) const;

  /// Model bounds with infinite ones replaced: angles by [-pi, pi], planar x/y by `xy_min`
  /// and `xy_max` (world minus base offsets are the caller's business).
  void finite_bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper, const Eigen::Vector2d& xy_min,
                     const Eigen::Vector2d& xy_max) const;
  /// Clamps bounded coordinates into their limits and wraps unbounded angles into [-pi, pi].
  Eigen::VectorXd normalized(const Eigen::VectorXd& q) const;

 private:
  RobotModel() = default;
  struct Step;  // one KDL segment with its coordinate index (-1 if fixed)

  std::string name_;
  std::string source_;
  std::vector<Joint> joints_;
  bool planar_base_ = false;
  std::vector<std::string> link_names_;
  std::vector<int> link_parent_;             ///< -1 for the root
  std::vector<std::vector<Step>> link_steps_;  ///< from the parent link to this link
  std::vector<LinkShape> shapes_;
  std::vector<std::pair<int, int>> adjacent_;
  int tool_link_ = -1;
  std::unique_ptr<KDL::Chain> chain_;  ///< root -> tool link, coordinates in order
  std::vector<Step> chain_steps_;      ///< its movable steps with the fixed ones folded in, for IK
  Pose3 chain_prefix_ = Pose3::Identity();  ///< fixed steps before the first movable one
  Eigen::Vector3d reach_center_ = Eigen::Vector3d::Zero();
  double reach_radius_ = std::numeric_limits<double>::infinity();
};

}  // namespace gtamp
