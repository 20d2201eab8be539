// OPW closed-form inverse kinematics: detection of the ortho-parallel structure from joint
// axes, round trips against a product-of-exponentials model of the same axes (written here,
// independent of the solver) and against the URDF model of the IRB 1600.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "gtamp/kinematics/opw.hpp"
#include "gtamp/kinematics/robot_model.hpp"

namespace gtamp {
namespace {

using Eigen::Vector3d;
using Q = std::array<double, 6>;
constexpr double kPi = std::numbers::pi;

struct Arm {
  std::array<JointAxis, 6> axes;
  Pose3 tool_at_zero = Pose3::Identity();
};

JointAxis axis(double x, double y, double z, const Vector3d& direction) {
  return {Vector3d(x, y, z), direction.normalized()};
}

/// T(q) = exp(xi_1 q1) ... exp(xi_6 q6) * tool_at_zero, xi_i the unit twist of axis i.
Pose3 poe(const Arm& arm, const Q& q, int joints = 6, bool with_tool = true) {
  Pose3 t = Pose3::Identity();
  for (int i = 0; i < joints; ++i) {
    Pose3 e = Pose3::Identity();
    e.linear() = Eigen::AngleAxisd(q[i], arm.axes[i].direction).toRotationMatrix();
    e.translation() = arm.axes[i].point - e.linear() * arm.axes[i].point;
    t = t * e;
  }
  return with_tool ? Pose3(t * arm.tool_at_zero) : t;
}

/// The same arm seen from a root frame in which the old root sits at `x`.
Arm moved(const Arm& arm, const Pose3& x) {
  Arm out;
  for (int i = 0; i < 6; ++i) out.axes[i] = {x * arm.axes[i].point, x.linear() * arm.axes[i].direction};
  out.tool_at_zero = x * arm.tool_at_zero;
  return out;
}

/// ABB IRB 1600 (ROS-Industrial frames: axes z, y, y, x, y, x; tool0 along +x at q = 0).
Arm irb1600(double upper_arm) {
  const double z3 = 0.4865 + upper_arm;
  Arm arm;
  arm.axes = {axis(0, 0, 0, Vector3d::UnitZ()),     axis(0.15, 0, 0.4865, Vector3d::UnitY()),
              axis(0.15, 0, z3, Vector3d::UnitY()), axis(0.45, 0, z3, Vector3d::UnitX()),
              axis(0.75, 0, z3, Vector3d::UnitY()), axis(0.815, 0, z3, Vector3d::UnitX())};
  arm.tool_at_zero = make_pose({0.815, 0, z3}, {0, kPi / 2, 0});
  return arm;
}

/// KUKA KR 6 R700 sixx geometry (axis 1 pointing down, axes 4 and 6 along -x, upper arm
/// horizontal at q = 0, elbow offset 0.035 m), a tool 0.12 m beyond the flange with a tilt,
/// and the whole seen from a root turned 0.7 rad about z and shifted.
Arm kuka_like() {
  Arm arm;
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  arm.axes = {axis(0, 0, 0, -z),       axis(0.025, 0, 0.4, y),   axis(0.34, 0, 0.4, y),
              axis(0.5, 0, 0.435, -x), axis(0.705, 0, 0.435, y), axis(0.785, 0, 0.435, -x)};
  arm.tool_at_zero = make_pose({0.785, 0, 0.435}, {0, kPi / 2, 0}) * make_pose({0.01, -0.02, 0.12}, {0.1, 0.2, 0.3});
  return moved(arm, make_pose({0.3, -1.2, 0.5}, {0, 0, 0.7}));
}

/// Fanuc M-10iA geometry (ROS-Industrial frames: axes 3 to 6 turn about -y/-x, the forearm
/// is 0.2 m above axis 3 and horizontal at q = 0), flange frame rpy (pi, -pi/2, 0).
Arm fanuc_like() {
  Arm arm;
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  arm.axes = {axis(0, 0, 0.45, z),     axis(0.15, 0, 0.45, y),  axis(0.15, 0, 1.05, -y),
              axis(0.15, 0, 1.25, -x), axis(0.79, 0, 1.25, -y), axis(0.89, 0, 1.25, -x)};
  arm.tool_at_zero = make_pose({0.89, 0, 1.25}, {kPi, -kPi / 2, 0});
  return arm;
}

/// The IRB 1600 with its wrist moved 0.1 m along axis 2 (lateral offset b, as on Staeubli arms).
Arm lateral_offset_arm() {
  Arm arm = irb1600(0.700);
  for (int i = 3; i < 6; ++i) arm.axes[i].point.y() += 0.1;
  arm.tool_at_zero.translation().y() += 0.1;
  return arm;
}

double angle_gap(const Q& a, const Q& b) {
  double gap = 0.0;
  for (int i = 0; i < 6; ++i) gap = std::max(gap, std::abs(std::remainder(a[i] - b[i], 2 * kPi)));
  return gap;
}

std::string str(const Q& q) {
  std::string s;
  for (double v : q) s += std::to_string(v) + " ";
  return s;
}

Q random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Q q;
  for (double& v : q) v = u(rng);
  return q;
}

/// Every solution is finite, in [-pi, pi] and reproduces `pose` under `fk`; returns how many failed.
template <typename Fk>
int count_bad(const std::vector<Q>& solutions, const Pose3& pose, const Fk& fk, const std::string& what) {
  int bad = 0;
  for (const Q& s : solutions) {
    bool ok = true;
    for (double v : s) ok = ok && std::isfinite(v) && v >= -kPi && v <= kPi;
    if (ok) {
      const Pose3 got = fk(s);
      ok = translation_error(got, pose) < 1e-7 && rotation_error(got, pose) < 1e-7;
    }
    if (!ok && ++bad <= 3) ADD_FAILURE() << what << ": solution " << str(s) << " does not reproduce the pose";
  }
  return bad;
}

/// solve(FK(q)) contains q and only solutions of FK(q), on `count` random q.
void expect_round_trips(const OpwSolver& solver, const Arm& arm, int count, std::uint64_t seed,
                        const std::string& what) {
  std::mt19937_64 rng(seed);
  int missing = 0, bad = 0;
  std::size_t total = 0;
  for (int n = 0; n < count; ++n) {
    const Q q = random_q(rng);
    const Pose3 pose = poe(arm, q);
    const auto solutions = solver.solve(pose);
    total += solutions.size();
    EXPECT_LE(solutions.size(), 8u);
    const bool found =
        std::any_of(solutions.begin(), solutions.end(), [&](const Q& s) { return angle_gap(s, q) < 1e-6; });
    if (!found && ++missing <= 3) ADD_FAILURE() << what << ": q = " << str(q) << " not among " << solutions.size();
    bad += count_bad(
        solutions, pose, [&](const Q& s) { return poe(arm, s); }, what);
  }
  EXPECT_EQ(missing, 0) << what;
  EXPECT_EQ(bad, 0) << what;
  // Both shoulder branches are within reach for most random poses of these arms (7.1 to 7.6
  // solutions on average).
  EXPECT_GT(total, 6u * count) << what;
}

void expect_parameters(const OpwParameters& p, const OpwParameters& want, const std::string& what) {
  const double tol = 1e-9;
  EXPECT_NEAR(p.a1, want.a1, tol) << what;
  EXPECT_NEAR(p.a2, want.a2, tol) << what;
  EXPECT_NEAR(p.b, want.b, tol) << what;
  EXPECT_NEAR(p.c1, want.c1, tol) << what;
  EXPECT_NEAR(p.c2, want.c2, tol) << what;
  EXPECT_NEAR(p.c3, want.c3, tol) << what;
  EXPECT_NEAR(p.c4, want.c4, tol) << what;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::remainder(p.offsets[i] - want.offsets[i], 2 * kPi), 0.0, tol) << what << " offset " << i;
    EXPECT_EQ(p.signs[i], want.signs[i]) << what << " sign " << i;
  }
}

OpwParameters irb1600_parameters(double upper_arm, double c4) {
  OpwParameters p;
  p.a1 = 0.15;
  p.c1 = 0.4865;
  p.c2 = upper_arm;
  p.c3 = 0.6;
  p.c4 = c4;
  p.offsets = {0, 0, -kPi / 2, 0, 0, 0};
  return p;
}

// ---- 1. IRB 1600, 1.45 m and 1.2 m --------------------------------------------------------

TEST(Opw, Irb1600Parameters) {
  for (const double upper_arm : {0.700, 0.475}) {
    const std::string what = "upper arm " + std::to_string(upper_arm);
    const Arm arm = irb1600(upper_arm);
    const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
    ASSERT_TRUE(solver.has_value()) << what;
    expect_parameters(solver->parameters(), irb1600_parameters(upper_arm, 0.065), what);
    EXPECT_TRUE(solver->base().isApprox(Pose3::Identity(), 1e-12)) << what;
    std::mt19937_64 rng(7);
    for (int n = 0; n < 100; ++n) {
      const Q q = random_q(rng);
      EXPECT_LT(translation_error(solver->forward(q), poe(arm, q)), 1e-12) << what;
      EXPECT_LT(rotation_error(solver->forward(q), poe(arm, q)), 1e-12) << what;
    }
  }
}

TEST(Opw, Irb1600RoundTrips) {
  for (const double upper_arm : {0.700, 0.475}) {
    const Arm arm = irb1600(upper_arm);
    const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
    ASSERT_TRUE(solver.has_value());
    expect_round_trips(*solver, arm, 2000, 11, "IRB 1600 upper arm " + std::to_string(upper_arm));
  }
}

TEST(Opw, LateralOffsetRoundTrips) {
  const Arm arm = lateral_offset_arm();
  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value());
  OpwParameters want = irb1600_parameters(0.700, 0.065);
  want.b = 0.1;
  expect_parameters(solver->parameters(), want, "lateral offset");
  expect_round_trips(*solver, arm, 1000, 13, "lateral offset");
}

// ---- 2. the project's URDF ------------------------------------------------------------------

TEST(Opw, MatchesUrdfModel) {
  const auto model = RobotModel::load(std::string(GTAMP_SOURCE_DIR) + "/robots/abb_irb1600.urdf", "tool0");
  ASSERT_EQ(model->dof(), 6);
  // Joint origins of robots/abb_irb1600.urdf (all rpy 0, so they add up along the chain);
  // tool0 is the flange (rpy 0 pi/2 0 on link_6) plus 0.15 m along the flange's z.
  Arm arm = irb1600(0.700);
  arm.tool_at_zero = make_pose({0.815, 0, 1.1865}, {0, kPi / 2, 0}) * make_pose({0, 0, 0.15}, {0, 0, 0});
  const auto as_vector = [](const Q& q) { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q.data(), 6)); };
  const auto urdf_fk = [&](const Q& q) { return model->tool_pose(as_vector(q)); };

  std::mt19937_64 rng(3);
  for (int n = 0; n < 200; ++n) {
    const Q q = random_q(rng);
    const Pose3 want = urdf_fk(q), got = poe(arm, q);
    ASSERT_LT(translation_error(got, want), 1e-9) << str(q);
    ASSERT_LT(rotation_error(got, want), 1e-9) << str(q);
  }

  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value());
  expect_parameters(solver->parameters(), irb1600_parameters(0.700, 0.215), "URDF");
  int missing = 0, bad = 0;
  for (int n = 0; n < 500; ++n) {
    const Q q = random_q(rng);
    const Pose3 pose = urdf_fk(q);
    const auto solutions = solver->solve(pose);
    if (std::none_of(solutions.begin(), solutions.end(), [&](const Q& s) { return angle_gap(s, q) < 1e-6; })) ++missing;
    bad += count_bad(solutions, pose, urdf_fk, "URDF");
  }
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(bad, 0);
}

// ---- 3. KUKA-like arm, axis 1 down, flipped axes, moved root ---------------------------------

TEST(Opw, KukaLikeArm) {
  const Arm arm = kuka_like();
  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value());
  // The opw_kinematics table of the KR 6 R700 sixx, with c1 from the root 0.5 m below the
  // base and c4 to the tool 0.12 m beyond the flange.
  OpwParameters want;
  want.a1 = 0.025;
  want.a2 = -0.035;
  want.c1 = 0.9;
  want.c2 = 0.315;
  want.c3 = 0.365;
  want.c4 = 0.2;
  want.offsets = {0, -kPi / 2, 0, 0, 0, 0};
  want.signs = {-1, 1, 1, -1, 1, -1};
  expect_parameters(solver->parameters(), want, "KUKA-like");
  EXPECT_TRUE(solver->base().translation().isApprox(Vector3d(0.3, -1.2, 0.0), 1e-12));
  EXPECT_NEAR(solver->base().linear().col(2).z(), 1.0, 1e-12);
  expect_round_trips(*solver, arm, 2000, 5, "KUKA-like");

  // Turned upside down and sideways the arm is still the same OPW arm.
  const Arm tilted = moved(arm, make_pose({-0.4, 2.0, 1.0}, {2.5, -0.6, 1.2}));
  const auto tilted_solver = OpwSolver::detect(tilted.axes, tilted.tool_at_zero);
  ASSERT_TRUE(tilted_solver.has_value());
  EXPECT_NEAR(tilted_solver->parameters().c2, 0.315, 1e-9);
  EXPECT_NEAR(std::abs(tilted_solver->parameters().a2), 0.035, 1e-9);
  expect_round_trips(*tilted_solver, tilted, 500, 6, "KUKA-like tilted");
}

TEST(Opw, FanucLikeArm) {
  const Arm arm = fanuc_like();
  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value());
  OpwParameters want;
  want.a1 = 0.15;
  want.a2 = -0.2;
  want.c1 = 0.45;
  want.c2 = 0.6;
  want.c3 = 0.64;
  want.c4 = 0.1;
  want.offsets = {0, 0, -kPi / 2, 0, 0, 0};
  want.signs = {1, 1, -1, -1, -1, -1};
  expect_parameters(solver->parameters(), want, "Fanuc-like");
  expect_round_trips(*solver, arm, 1000, 17, "Fanuc-like");
}

TEST(Opw, ExplicitParameters) {
  // A solver from a parameter table: its forward kinematics is the detected arm's.
  const Arm arm = irb1600(0.700);
  const auto detected = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(detected.has_value());
  const OpwSolver table(irb1600_parameters(0.700, 0.065), Pose3::Identity(), detected->flange_to_tool());
  std::mt19937_64 rng(19);
  for (int n = 0; n < 100; ++n) {
    const Q q = random_q(rng);
    EXPECT_LT(translation_error(table.forward(q), poe(arm, q)), 1e-12);
    EXPECT_LT(rotation_error(table.forward(q), poe(arm, q)), 1e-12);
  }
  OpwParameters degenerate = irb1600_parameters(0.700, 0.065);
  degenerate.c2 = 0.0;
  EXPECT_THROW(OpwSolver{degenerate}, std::invalid_argument);
  degenerate = irb1600_parameters(0.700, 0.065);
  degenerate.signs[2] = 0;
  EXPECT_THROW(OpwSolver{degenerate}, std::invalid_argument);
}

// ---- 4. non-OPW arms --------------------------------------------------------------------------

TEST(Opw, RejectsOtherArms) {
  const Vector3d y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  // UR5-like: axes 2, 3, 4 parallel, wrist offsets d5, d6.
  Arm ur5;
  ur5.axes = {axis(0, 0, 0.0892, z),           axis(0, 0.1359, 0.0892, y),      axis(0.425, 0.0162, 0.0892, y),
              axis(0.8173, 0.0162, 0.0892, y), axis(0.8173, 0.1092, 0.0892, z), axis(0.8173, 0.1092, -0.0054, y)};
  ur5.tool_at_zero = make_pose({0.8173, 0.1915, -0.0054}, {-kPi / 2, 0, 0});
  EXPECT_FALSE(OpwSolver::detect(ur5.axes, ur5.tool_at_zero).has_value());

  const Arm good = irb1600(0.700);
  ASSERT_TRUE(OpwSolver::detect(good.axes, good.tool_at_zero).has_value());
  const auto detects = [](const Arm& arm) { return OpwSolver::detect(arm.axes, arm.tool_at_zero).has_value(); };
  const auto shifted = [&](int joint, const Vector3d& shift) {
    Arm arm = good;
    arm.axes[joint].point += shift;
    return arm;
  };
  const auto turned = [&](std::initializer_list<int> joints, const Vector3d& direction) {
    Arm arm = good;
    for (int j : joints) arm.axes[j].direction = direction.normalized();
    return arm;
  };
  // Offset wrist: axis 5 (or 6) misses axis 4 by 0.02 m, and by 1e-5 m (above the tolerance).
  EXPECT_FALSE(detects(shifted(4, Vector3d(0, 0, 0.02))));
  EXPECT_FALSE(detects(shifted(4, Vector3d(0, 0, 1e-5))));
  EXPECT_FALSE(detects(shifted(5, Vector3d(0, 0.03, 0))));
  EXPECT_FALSE(detects(shifted(3, Vector3d(0, 0, 0.01))));
  // Within the tolerance it is still an OPW arm.
  EXPECT_TRUE(detects(shifted(4, Vector3d(0, 0, 1e-8))));
  // Axes 2 and 3 not parallel.
  EXPECT_FALSE(detects(turned({2}, Vector3d(0, 1, 0.01))));
  EXPECT_FALSE(detects(turned({2}, Vector3d(0.01, 1, 0))));
  // Axis 2 (and 3 with it) not perpendicular to axis 1.
  EXPECT_FALSE(detects(turned({1, 2}, Vector3d(0, 1, 0.01))));
  // Axis 4 leaving the arm plane; axis 6 not perpendicular to axis 5; axis 5 not perpendicular to axis 4.
  EXPECT_FALSE(detects(turned({3}, Vector3d(1, 0.01, 0))));
  EXPECT_FALSE(detects(turned({5}, Vector3d(1, 0.01, 0))));
  EXPECT_FALSE(detects(turned({4}, Vector3d(0.01, 1, 0))));
  // Axes 2 and 3 coinciding.
  EXPECT_FALSE(detects(shifted(2, Vector3d(0, 0, -0.7))));
  // Not an axis.
  EXPECT_FALSE(detects(turned({0}, Vector3d::Zero())));
}

// ---- 5. singular poses --------------------------------------------------------------------------

/// solve(FK(q)) is not empty, reproduces the pose and contains a solution with q's arm joints
/// from `first` to 3 (axis 1 is free at a shoulder singularity, axes 4 and 6 at a wrist one).
void expect_singular_round_trip(const Arm& arm, const Q& q, const std::string& what, int first = 0) {
  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value()) << what;
  const Pose3 pose = poe(arm, q);
  const auto solutions = solver->solve(pose);
  EXPECT_FALSE(solutions.empty()) << what;
  EXPECT_EQ(count_bad(
                solutions, pose, [&](const Q& s) { return poe(arm, s); }, what),
            0)
      << what;
  const bool arm_found = std::any_of(solutions.begin(), solutions.end(), [&](const Q& s) {
    Q a{}, b{};
    for (int i = first; i < 3; ++i) a[i] = s[i], b[i] = q[i];
    return angle_gap(a, b) < 1e-6;
  });
  EXPECT_TRUE(arm_found) << what;
}

TEST(Opw, WristSingularity) {
  for (const double q5 : {0.0, 1e-9, -1e-7, kPi}) {
    expect_singular_round_trip(irb1600(0.700), {0.3, 0.2, -0.4, 0.5, q5, -0.7}, "IRB q5 " + std::to_string(q5));
    expect_singular_round_trip(kuka_like(), {-1.2, -0.9, 0.6, -2.1, q5, 1.3}, "KUKA q5 " + std::to_string(q5));
  }
}

TEST(Opw, ShoulderSingularity) {
  for (const double upper_arm : {0.700, 0.475}) {
    const Arm arm = irb1600(upper_arm);
    // Upper arm vertical, forearm tilted back until the wrist centre is above axis 1:
    // 0.15 + 0.6 cos(q3) = 0.
    for (const double q5 : {0.8, 0.0}) {
      const Q q{0.4, 0.0, -std::acos(-0.25), 1.1, q5, -0.3};
      const Vector3d wrist = poe(arm, q, 4, false) * arm.axes[4].point;
      ASSERT_LT(std::hypot(wrist.x(), wrist.y()), 1e-12);
      const std::string what = "shoulder, upper arm " + std::to_string(upper_arm) + " q5 " + std::to_string(q5);
      expect_singular_round_trip(arm, q, what, 1);
    }
  }
}

TEST(Opw, ElbowStretched) {
  // q3 = -pi/2: forearm in line with the upper arm, the edge of the workspace.
  expect_singular_round_trip(irb1600(0.700), {0.7, 0.3, -kPi / 2, 0.2, 1.0, 0.1}, "stretched");
  expect_singular_round_trip(irb1600(0.475), {-0.2, -1.0, -kPi / 2, 0.0, 0.0, 0.0}, "stretched, wrist singular");
}

// ---- 6. unreachable poses -----------------------------------------------------------------------

TEST(Opw, UnreachablePoses) {
  const Arm arm = irb1600(0.700);
  const auto solver = OpwSolver::detect(arm.axes, arm.tool_at_zero);
  ASSERT_TRUE(solver.has_value());
  EXPECT_TRUE(solver->solve(make_pose({5.0, 0.0, 1.0}, {0, 0, 0})).empty());
  EXPECT_TRUE(solver->solve(make_pose({-0.3, 2.0, -1.5}, {0.4, 1.0, -2.0})).empty());
  // An arm with a lateral offset b never has its wrist centre on axis 1.
  const Arm offset = lateral_offset_arm();
  const auto offset_solver = OpwSolver::detect(offset.axes, offset.tool_at_zero);
  ASSERT_TRUE(offset_solver.has_value());
  EXPECT_TRUE(offset_solver->solve(make_pose({0.0, 0.0, 1.2 + 0.065}, {0, 0, 0})).empty());
  EXPECT_TRUE(offset_solver->solve(make_pose({0.05, -0.02, 0.5}, {0, 0, 0})).empty());
  // Not a pose at all.
  Pose3 nan_pose = Pose3::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_TRUE(solver->solve(nan_pose).empty());
}

}  // namespace
}  // namespace gtamp
