#pragma once
/// Closed-form inverse kinematics of ortho-parallel 6R arms with a spherical wrist (OPW:
/// Brandstoetter, Angerer, Hofbaur 2014): most industrial six-axis arms (ABB, KUKA, Fanuc,
/// Staeubli ...), not those with an offset wrist (UR and the like).
///
/// The OPW reference arm, in its base frame: axis 1 is z; axis 2 is parallel to y through
/// (a1, 0, c1) (after the axis-1 rotation; the wrist centre lies at y = b there); the upper
/// arm rises c2 along z to axis 3 (parallel to axis 2); from axis 3 the wrist centre is a2
/// along x and c3 along z; axis 4 is z through the wrist centre, axis 5 y, axis 6 z; the
/// flange is c4 beyond the wrist centre along axis 6, with the base frame's orientation.
/// Positive OPW angles turn about these +x/+y/+z directions.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "gtamp/core/pose.hpp"

namespace gtamp {

/// A revolute joint axis at the all-zero configuration, in the chain's root frame.
struct JointAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit; positive q turns about it (right hand)
};

/// The seven OPW lengths (m) and the map from joint angles to OPW angles, the convention of
/// the opw_kinematics tables: theta_i = signs[i] * q_i - offsets[i], i.e.
/// q_i = signs[i] * (theta_i + offsets[i]).
struct OpwParameters {
  double a1 = 0.0;                  ///< axis 1 to axis 2, along x
  double a2 = 0.0;                  ///< elbow offset: axis 3 to the wrist centre across the forearm (x at theta = 0)
  double b = 0.0;                   ///< lateral offset of the arm plane, along axis 2
  double c1 = 0.0;                  ///< base origin to axis 2, along axis 1
  double c2 = 0.0;                  ///< axis 2 to axis 3 (upper arm), > 0
  double c3 = 0.0;                  ///< axis 3 to the wrist centre along the forearm (axis 4)
  double c4 = 0.0;                  ///< wrist centre to the flange along axis 6
  std::array<double, 6> offsets{};  ///< rad
  std::array<int, 6> signs{1, 1, 1, 1, 1, 1};  ///< +1 or -1
};

class OpwSolver {
 public:
  /// A solver for the reference arm `parameters` whose base frame sits at `base` in the root
  /// frame and whose tool sits at `flange_to_tool` in the OPW flange frame. Requires c2 > 0
  /// and hypot(a2, c3) > 0 (throws std::invalid_argument otherwise).
  explicit OpwSolver(const OpwParameters& parameters, const Pose3& base = Pose3::Identity(),
                     const Pose3& flange_to_tool = Pose3::Identity());

  /// A solver when the six revolute axes (chain order, at q = 0) and the tool pose at q = 0
  /// form an ortho-parallel arm with a spherical wrist (within `tolerance`, m and rad);
  /// std::nullopt otherwise (any other 6R arm, e.g. an offset wrist).
  ///
  /// The base frame's z is +-axis 1 (the one closer to the root's +z), its origin the root
  /// origin's foot on axis 1, its x chosen so that offsets[0] = 0 and a1 >= 0. Signs and the
  /// remaining offsets make c3 >= 0 and |offsets[3]|, |offsets[4]| <= pi/2; offsets[5] = 0 and c4
  /// is the wrist centre to the tool origin's foot on axis 6 (the rest of the tool offset is in
  /// flange_to_tool()). Axes 2 and 3 (or the wrist centre and axis 3) must not coincide.
  static std::optional<OpwSolver> detect(const std::array<JointAxis, 6>& axes, const Pose3& tool_at_zero,
                                         double tolerance = 1e-6);

  /// Every solution (up to 8) with angles in [-pi, pi]; joint limits are the caller's business.
  /// Each solution reproduces `tool` (root frame) under the forward kinematics of the axes.
  /// Of the continua at singular poses one member each: at a wrist singularity (theta_5 = 0
  /// or pi) the OPW angle theta_4 is 0 (and pi) and axis 6 takes the rest; at a shoulder
  /// singularity (wrist centre on axis 1, b = 0) theta_1 is the direction the rounding gives
  /// the wrist centre (0 when exactly on the axis). Empty when out of reach or not finite.
  std::vector<std::array<double, 6>> solve(const Pose3& tool) const;

  /// Tool pose in the root frame at joint angles `q`.
  Pose3 forward(const std::array<double, 6>& q) const;

  const OpwParameters& parameters() const { return parameters_; }
  /// The OPW base frame in the root frame.
  const Pose3& base() const { return base_; }
  /// The tool frame in the OPW flange frame.
  const Pose3& flange_to_tool() const { return flange_to_tool_; }

 private:
  OpwParameters parameters_;
  Pose3 base_ = Pose3::Identity();
  Pose3 flange_to_tool_ = Pose3::Identity();
  Pose3 base_inverse_ = Pose3::Identity();
  Pose3 tool_inverse_ = Pose3::Identity();
};

}  // namespace gtamp
