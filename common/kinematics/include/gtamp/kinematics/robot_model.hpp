#pragma once
/// Robot models from URDF (urdfdom): joint space, forward kinematics of every link and
/// inverse kinematics of the tool frame (damped Newton in Eigen).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gtamp/core/pose.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/core/shape.hpp"
#include "gtamp/kinematics/opw.hpp"

namespace gtamp {

/// Reads a file that a URDF names (a mesh URI exactly as written): its bytes. Throws
/// InputError saying why it cannot (the model adds the link that named it).
using ResourceReader = std::function<std::string(const std::string& uri)>;

/// A URDF and the way to read the files it names.
struct UrdfSource {
  std::string xml;
  std::string name;     ///< names it in errors (a path, say)
  ResourceReader read;  ///< empty: a <mesh> is an error
};

/// A tool (gripper, bolter head) URDF whose root link is fixed to a link of the arm.
struct ToolMount {
  UrdfSource urdf;
  std::string mount_link;          ///< a link of the arm
  Pose3 pose = Pose3::Identity();  ///< the tool's root link in the mount link's frame
};

/// What a robot model is built from.
struct RobotSpec {
  UrdfSource urdf;
  /// The planning chain runs from `base_link` (empty: "base_link" when the URDF has it,
  /// else its root) to `tip_link`. Other movable joints stay at zero (clamped into their
  /// limits) unless they mimic a chain joint.
  std::string base_link;
  std::string tip_link = "tool0";
  std::optional<ToolMount> tool;
  /// An SRDF whose <disable_collisions> pairs replace the computed ones (empty: none).
  std::string srdf_xml;
  std::string srdf_name;
};

/// One coordinate of the configuration vector. A URDF `planar` joint J (axis z) becomes the
/// three coordinates J/x, J/y (m, in the joint frame) and J/yaw (rad).
struct Joint {
  enum class Kind { kRevolute, kContinuous, kPrismatic, kPlanarX, kPlanarY, kPlanarYaw };
  std::string name;
  Kind kind = Kind::kRevolute;
  double lower = 0.0;         ///< -inf for continuous joints and planar coordinates
  double upper = 0.0;         ///< +inf likewise
  double max_velocity = 1.0;  ///< rad/s or m/s (URDF limit velocity; 1.0 when absent)

  bool is_angular() const { return kind != Kind::kPrismatic && kind != Kind::kPlanarX && kind != Kind::kPlanarY; }
  bool is_bounded() const { return kind == Kind::kRevolute || kind == Kind::kPrismatic; }
};

/// A collision primitive rigidly attached to a link.
struct LinkShape {
  int link = 0;  ///< index into RobotModel::link_names()
  Pose3 origin;  ///< shape pose in the link frame
  Shape shape;
};

/// Options of an inverse-kinematics query.
struct IkOptions {
  int restarts = 24;                   ///< random seeds tried after the given seeds
  std::vector<Eigen::VectorXd> seeds;  ///< tried first, in order (e.g. the home pose)
  Eigen::VectorXd lower, upper;        ///< per-coordinate bounds; empty = the model's own
  double position_tolerance = 1e-4;    ///< m
  double rotation_tolerance = 1e-3;    ///< rad
  double distinct_tolerance = 1e-2;    ///< solutions closer than this (max-norm) are one
  int max_solutions = 8;               ///< stop once this many distinct ones are found
  bool analytic = true;                ///< the closed form when the arm has one (OPW), else numeric
};

class RobotModel {
 public:
  /// Builds a model. Throws InputError naming the file and the offending element when a
  /// URDF or the SRDF does not parse, a joint type is not supported, a named link does not
  /// exist, the tip is not below the base, a mimic joint names no joint, or a mesh cannot be
  /// read (naming the link and the URI).
  static std::shared_ptr<const RobotModel> build(const RobotSpec& spec);
  /// A URDF file with the chain base -> `tool_link`; meshes resolved next to it and on
  /// GTAMP_PACKAGE_PATH (see resources.hpp).
  static std::shared_ptr<const RobotModel> load(const std::string& urdf_path, const std::string& tool_link);
  /// URDF text without meshes; `source` names it in errors.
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
  /// Pairs of link indices joined by one chain joint, or by fixed (or frozen) joints; their
  /// shapes are never tested against each other.
  const std::vector<std::pair<int, int>>& adjacent_links() const { return adjacent_; }
  /// Link pairs the SRDF disables, when an SRDF was given.
  const std::optional<std::vector<std::pair<int, int>>>& srdf_disabled_pairs() const { return srdf_disabled_; }
  /// A hash of everything the model was built from (URDFs, mesh files, mount, chain, SRDF).
  std::uint64_t content_hash() const { return content_hash_; }
  /// True when inverse_kinematics() uses the OPW closed form.
  bool has_analytic_ik() const { return opw_.has_value(); }
  /// Name of the chain's base link (the model's root frame).
  const std::string& base_link_name() const { return base_link_name_; }

  /// Poses of every link in the robot's root frame, indexed like link_names().
  void link_poses(const Eigen::VectorXd& q, std::vector<Pose3>& out) const;
  /// Pose of the tool link in the root frame.
  Pose3 tool_pose(const Eigen::VectorXd& q) const;

  /// All distinct configurations found whose tool pose (root frame) matches `tool_in_root`
  /// within the tolerances and that lie inside the bounds. Deterministic for a given rng.
  /// Damped Newton from the seeds, then: for arms with an OPW structure every closed-form
  /// solution (each angle also shifted by whole turns where the limits allow), nearest the
  /// first seed first; for other arms Newton from random restarts.
  std::vector<Eigen::VectorXd> inverse_kinematics(const Pose3& tool_in_root, const IkOptions& options, Rng& rng) const;

  /// Model bounds with infinite ones replaced: angles by [-pi, pi], planar x/y by `xy_min`
  /// and `xy_max` (world minus base offsets are the caller's business).
  void finite_bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper, const Eigen::Vector2d& xy_min,
                     const Eigen::Vector2d& xy_max) const;
  /// Clamps bounded coordinates into their limits and wraps unbounded angles into [-pi, pi].
  Eigen::VectorXd normalized(const Eigen::VectorXd& q) const;

 private:
  RobotModel() = default;
  /// Appends q when it reaches the target within the tolerances and differs from the others.
  void add_if_solution(const Eigen::VectorXd& q, const Pose3& tool_in_root, const IkOptions& options,
                       std::vector<Eigen::VectorXd>& solutions) const;
  /// Appends the closed-form solutions, up to options.max_solutions in all.
  void analytic_ik(const Pose3& tool_in_root, const IkOptions& options, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, std::vector<Eigen::VectorXd>& solutions) const;
  struct Step;  // one joint's motion: fixed, or driven by a coordinate (or frozen)
  struct Builder;

  std::string name_;
  std::string source_;
  std::vector<Joint> joints_;
  bool planar_base_ = false;
  std::vector<std::string> link_names_;
  std::vector<int> link_parent_;               ///< -1 for the URDF's root
  std::vector<std::vector<Step>> link_steps_;  ///< from the parent link to this link
  Pose3 base_from_root_ = Pose3::Identity();   ///< the URDF root in the base link's frame
  std::vector<LinkShape> shapes_;
  std::vector<std::pair<int, int>> adjacent_;
  std::optional<std::vector<std::pair<int, int>>> srdf_disabled_;
  std::uint64_t content_hash_ = 0;
  std::string base_link_name_;
  int tool_link_ = -1;
  std::vector<Step> chain_steps_;           ///< base -> tool: movable steps with fixed ones folded in, for IK
  Pose3 chain_prefix_ = Pose3::Identity();  ///< fixed steps before the first movable one
  std::optional<OpwSolver> opw_;            ///< closed-form IK when the chain is an OPW arm
  Eigen::Vector3d reach_center_ = Eigen::Vector3d::Zero();
  double reach_radius_ = std::numeric_limits<double>::infinity();
};

}  // namespace gtamp
