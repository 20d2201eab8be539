#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <thread>

#include "gtamp/core/error.hpp"
#include "gtamp/kinematics/robot_model.hpp"
#include "urdf_snippets.hpp"

namespace gtamp {
namespace {

using test::box_link;
using test::fixed;
using test::revolute;
constexpr double kPi = std::numbers::pi;

using test::vec;

int link_of(const RobotModel& m, const std::string& name) {
  const auto& names = m.link_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

bool adjacent(const RobotModel& m, const std::string& a, const std::string& b) {
  const int la = link_of(m, a), lb = link_of(m, b);
  EXPECT_GE(la, 0) << a;
  EXPECT_GE(lb, 0) << b;
  for (const auto& [x, y] : m.adjacent_links())
    if ((x == la && y == lb) || (x == lb && y == la)) return true;
  return false;
}

void expect_pose_near(const Pose3& actual, const Pose3& expected, double tol, const std::string& what = "") {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), tol)
      << what << " got " << actual.translation().transpose() << " want " << expected.translation().transpose();
  EXPECT_LT((actual.linear() - expected.linear()).cwiseAbs().maxCoeff(), tol) << what;
}

/// Throws-InputError helper: returns what() ("" when nothing or something else was thrown).
std::string input_error_of(const std::string& xml, const std::string& source, const std::string& tool) {
  try {
    RobotModel::from_xml(xml, source, tool);
  } catch (const InputError& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "";
}

// ---- two-link planar arm --------------------------------------------------------------

TEST(RobotModel, TwoLinkArmStructure) {
  const auto m = RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool");
  EXPECT_EQ(m->name(), "two_link");
  EXPECT_EQ(m->source(), "two_link.urdf");
  ASSERT_EQ(m->dof(), 2);
  EXPECT_EQ(m->joints()[0].name, "j1");
  EXPECT_EQ(m->joints()[1].name, "j2");
  EXPECT_EQ(m->joints()[0].kind, Joint::Kind::kRevolute);
  EXPECT_NEAR(m->joints()[0].lower, -3.14159, 1e-9);
  EXPECT_NEAR(m->joints()[0].upper, 3.14159, 1e-9);
  EXPECT_DOUBLE_EQ(m->joints()[0].max_velocity, 2.0);
  EXPECT_EQ(m->joint_index("j2"), 1);
  EXPECT_EQ(m->joint_index("nope"), -1);
  EXPECT_FALSE(m->has_planar_base());
  EXPECT_EQ(m->link_names().size(), 4u);
  EXPECT_EQ(m->link_names()[0], "base");
  EXPECT_EQ(m->tool_link(), link_of(*m, "tool"));
  ASSERT_EQ(m->shapes().size(), 3u);
  // link1's box sits 0.5 along its link frame's x.
  for (const auto& s : m->shapes())
    if (s.link == link_of(*m, "link1")) {
      EXPECT_EQ(s.shape.kind, Shape::Kind::kBox);
      EXPECT_NEAR(s.shape.size.x(), 1.0, 1e-12);
      EXPECT_NEAR(s.origin.translation().x(), 0.5, 1e-12);
    }
}

TEST(RobotModel, TwoLinkArmForwardKinematicsMatchesHandComputation) {
  const auto m = RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool");
  const std::vector<std::pair<double, double>> angles = {
      {0.0, 0.0}, {kPi / 2, 0.0}, {0.0, kPi / 2}, {kPi / 2, -kPi / 2}, {-0.7, 2.1}, {3.0, -3.0}, {1.234, 0.321}};
  std::vector<Pose3> links;
  for (const auto& [a, b] : angles) {
    const Eigen::VectorXd q = vec({a, b});
    const Pose3 tool = m->tool_pose(q);
    Pose3 expected =
        make_pose({std::cos(a) + 0.5 * std::cos(a + b), std::sin(a) + 0.5 * std::sin(a + b), 0.0}, {0.0, 0.0, a + b});
    expect_pose_near(tool, expected, 1e-12, "tool at " + std::to_string(a) + "," + std::to_string(b));
    m->link_poses(q, links);
    ASSERT_EQ(links.size(), 4u);
    expect_pose_near(links[link_of(*m, "base")], Pose3::Identity(), 1e-15, "base");
    expect_pose_near(links[link_of(*m, "link1")], make_pose({0, 0, 0}, {0, 0, a}), 1e-12, "link1");
    expect_pose_near(links[link_of(*m, "link2")], make_pose({std::cos(a), std::sin(a), 0}, {0, 0, a + b}), 1e-12,
                     "link2");
  }
  // A few fully hand-evaluated values.
  expect_pose_near(m->tool_pose(vec({0, 0})), make_pose({1.5, 0, 0}, {0, 0, 0}), 1e-12);
  expect_pose_near(m->tool_pose(vec({kPi / 2, 0})), make_pose({0, 1.5, 0}, {0, 0, kPi / 2}), 1e-12);
  expect_pose_near(m->tool_pose(vec({0, kPi / 2})), make_pose({1.0, 0.5, 0}, {0, 0, kPi / 2}), 1e-12);
  expect_pose_near(m->tool_pose(vec({kPi / 2, -kPi / 2})), make_pose({0.5, 1.0, 0}, {0, 0, 0}), 1e-12);
}

TEST(RobotModel, JointOriginRotationAndAxisAreApplied) {
  // A joint whose origin is rotated 90 deg about x and whose axis is y in the joint frame:
  // the motion axis in the parent frame is z.
  const std::string xml = "<robot name='r'><link name='a'/><link name='b'/><link name='t'/>" +
                          revolute("j", "a", "b", "0.1 0.2 0.3", "0 1 0", -3, 3, "1.5707963267948966 0 0") +
                          fixed("f", "b", "t", "1 0 0") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "r.urdf", "t");
  for (double q : {0.0, 0.5, -1.2}) {
    const Pose3 expected =
        make_pose({0.1, 0.2, 0.3}, {kPi / 2, 0, 0}) * make_pose({0, 0, 0}, {0, q, 0}) * make_pose({1, 0, 0}, {0, 0, 0});
    expect_pose_near(m->tool_pose(vec({q})), expected, 1e-12);
    // Equivalently: a rotation about parent z by -q applied after the origin (Rx(90) maps y to z).
    EXPECT_NEAR(m->tool_pose(vec({q})).translation().z(), 0.3, 1e-12);
  }
}

TEST(RobotModel, PrismaticJoint) {
  const std::string xml =
      "<robot name='slider'>" + box_link("base") + box_link("carriage") + "<link name='tool'/>" +
      "<joint name='slide' type='prismatic'><parent link='base'/><child link='carriage'/>"
      "<origin xyz='0 0 0.2' rpy='0 0 1.5707963267948966'/><axis xyz='2 0 0'/>"  // not unit: normalised
      "<limit lower='-0.1' upper='0.5' effort='1' velocity='0.25'/></joint>" +
      fixed("tf", "carriage", "tool", "0 0 0.1") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "slider.urdf", "tool");
  ASSERT_EQ(m->dof(), 1);
  const Joint& j = m->joints()[0];
  EXPECT_EQ(j.kind, Joint::Kind::kPrismatic);
  EXPECT_FALSE(j.is_angular());
  EXPECT_TRUE(j.is_bounded());
  EXPECT_DOUBLE_EQ(j.lower, -0.1);
  EXPECT_DOUBLE_EQ(j.upper, 0.5);
  EXPECT_DOUBLE_EQ(j.max_velocity, 0.25);
  for (double s : {-0.1, 0.0, 0.3, 0.5}) {
    // The joint frame is yawed 90 deg, so its x axis is the parent's y.
    const Pose3 expected = make_pose({0.0, s, 0.3}, {0, 0, kPi / 2});
    expect_pose_near(m->tool_pose(vec({s})), expected, 1e-12, "slide " + std::to_string(s));
  }
}

TEST(RobotModel, PlanarBaseWithFixedToolOffset) {
  const std::string xml = "<robot name='mobile'><link name='odom'/>" + box_link("body", "0.6 0.4 0.3", "0 0 0.15") +
                          "<link name='tool'/>"
                          "<joint name='J' type='planar'><parent link='odom'/><child link='body'/>"
                          "<origin xyz='0.1 -0.2 0.05' rpy='0 0 0.3'/><axis xyz='0 0 1'/></joint>" +
                          fixed("tool_mount", "body", "tool", "0.3 0.1 0.5", "0 0 1.5707963267948966") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "mobile.urdf", "tool");
  ASSERT_EQ(m->dof(), 3);
  EXPECT_TRUE(m->has_planar_base());
  EXPECT_EQ(m->joints()[0].name, "J/x");
  EXPECT_EQ(m->joints()[1].name, "J/y");
  EXPECT_EQ(m->joints()[2].name, "J/yaw");
  EXPECT_EQ(m->joints()[0].kind, Joint::Kind::kPlanarX);
  EXPECT_EQ(m->joints()[1].kind, Joint::Kind::kPlanarY);
  EXPECT_EQ(m->joints()[2].kind, Joint::Kind::kPlanarYaw);
  EXPECT_FALSE(m->joints()[0].is_angular());
  EXPECT_TRUE(m->joints()[2].is_angular());
  EXPECT_FALSE(m->joints()[2].is_bounded());
  EXPECT_TRUE(std::isinf(m->joints()[0].lower) && m->joints()[0].lower < 0);
  EXPECT_TRUE(std::isinf(m->joints()[2].upper) && m->joints()[2].upper > 0);
  EXPECT_EQ(m->joint_index("J/yaw"), 2);

  for (const auto& xyyaw : {vec({0, 0, 0}), vec({1.0, 2.0, 0.0}), vec({-0.5, 0.7, 1.0}), vec({2.0, -1.0, -2.5})}) {
    const double x = xyyaw[0], y = xyyaw[1], yaw = xyyaw[2];
    // Hand-computed: the joint frame is at (0.1, -0.2, 0.05) yawed 0.3; x, y are along that
    // frame's axes; the body then yaws by `yaw`; the tool sits at (0.3, 0.1, 0.5) in the body.
    const double c0 = std::cos(0.3), s0 = std::sin(0.3);
    const double bx = 0.1 + c0 * x - s0 * y, by = -0.2 + s0 * x + c0 * y;
    const double heading = 0.3 + yaw;
    const double tx = bx + std::cos(heading) * 0.3 - std::sin(heading) * 0.1;
    const double ty = by + std::sin(heading) * 0.3 + std::cos(heading) * 0.1;
    const Pose3 expected = make_pose({tx, ty, 0.55}, {0, 0, heading + kPi / 2});
    expect_pose_near(m->tool_pose(xyyaw), expected, 1e-12);
    std::vector<Pose3> links;
    m->link_poses(xyyaw, links);
    expect_pose_near(links[link_of(*m, "body")], make_pose({bx, by, 0.05}, {0, 0, heading}), 1e-12, "body");
  }

  Eigen::VectorXd lo, hi;
  m->finite_bounds(lo, hi, {-3, -4}, {5, 6});
  EXPECT_EQ(lo, vec({-3, -4, -kPi}));
  EXPECT_EQ(hi, vec({5, 6, kPi}));
  const Eigen::VectorXd n = m->normalized(vec({12.0, -7.0, 3 * kPi / 2}));
  EXPECT_DOUBLE_EQ(n[0], 12.0);  // planar x, y are unbounded and left alone
  EXPECT_DOUBLE_EQ(n[1], -7.0);
  EXPECT_NEAR(n[2], -kPi / 2, 1e-12);
}

TEST(RobotModel, NormalizedClampsBoundedAndWrapsContinuous) {
  const std::string xml = "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>" +
                          revolute("j1", "a", "b", "0 0 0", "0 0 1", -1.0, 1.0) +
                          "<joint name='j2' type='continuous'><parent link='b'/><child link='c'/>"
                          "<origin xyz='1 0 0'/><axis xyz='0 0 1'/></joint></robot>";
  const auto m = RobotModel::from_xml(xml, "r.urdf", "c");
  ASSERT_EQ(m->dof(), 2);
  EXPECT_EQ(m->joints()[1].kind, Joint::Kind::kContinuous);
  EXPECT_FALSE(m->joints()[1].is_bounded());
  const Eigen::VectorXd n = m->normalized(vec({2.5, 7.0}));
  EXPECT_DOUBLE_EQ(n[0], 1.0);
  EXPECT_NEAR(n[1], 7.0 - 2 * kPi, 1e-12);
  EXPECT_DOUBLE_EQ(m->normalized(vec({-3.0, 0.5}))[0], -1.0);
  Eigen::VectorXd lo, hi;
  m->finite_bounds(lo, hi, {0, 0}, {0, 0});
  EXPECT_EQ(lo, vec({-1.0, -kPi}));
  EXPECT_EQ(hi, vec({1.0, kPi}));
}

// ---- inverse kinematics ---------------------------------------------------------------

TEST(RobotModel, IkRoundTripNonRedundantArmFindsTheOriginalConfiguration) {
  const auto m = RobotModel::from_xml(test::two_link_arm(-2.5, 2.5), "two_link.urdf", "tool");
  Rng rng(11);
  for (int trial = 0; trial < 25; ++trial) {
    const Eigen::VectorXd q = vec({rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5)});
    if (std::abs(q[1]) < 0.05) continue;  // skip the singular stretched-out arm
    const Pose3 target = m->tool_pose(q);
    Rng ik_rng(trial);
    const auto solutions = m->inverse_kinematics(target, IkOptions{}, ik_rng);
    ASSERT_FALSE(solutions.empty()) << "q " << q.transpose();
    bool near_q = false;
    for (const auto& s : solutions) {
      ASSERT_EQ(s.size(), 2);
      EXPECT_LT(translation_error(m->tool_pose(s), target), 1e-4);
      EXPECT_LT(rotation_error(m->tool_pose(s), target), 1e-3);
      near_q = near_q || (s - q).cwiseAbs().maxCoeff() < 1e-3;
    }
    // Position and yaw fix both angles: the only solution is q itself.
    EXPECT_TRUE(near_q) << "q " << q.transpose() << " first solution " << solutions[0].transpose();
    EXPECT_EQ(solutions.size(), 1u) << "q " << q.transpose();
  }
}

std::string three_link_arm(double j2_lower, double j2_upper) {
  return "<robot name='three_link'>" + box_link("base") + box_link("l1", "1.0 0.1 0.1", "0.5 0 0") +
         box_link("l2", "0.8 0.1 0.1", "0.4 0 0") + box_link("l3", "0.3 0.1 0.1", "0.15 0 0") + "<link name='tool'/>" +
         revolute("j1", "base", "l1", "0 0 0") + revolute("j2", "l1", "l2", "1 0 0", "0 0 1", j2_lower, j2_upper) +
         revolute("j3", "l2", "l3", "0.8 0 0") + fixed("tf", "l3", "tool", "0.3 0 0") + "</robot>";
}

/// Both analytic solutions (elbow up, elbow down) of the planar 3R arm for (x, y, phi).
std::vector<Eigen::VectorXd> analytic_3r(double x, double y, double phi) {
  const double wx = x - 0.3 * std::cos(phi), wy = y - 0.3 * std::sin(phi);
  const double c2 = (wx * wx + wy * wy - 1.0 - 0.64) / (2 * 1.0 * 0.8);
  std::vector<Eigen::VectorXd> out;
  for (double sign : {1.0, -1.0}) {
    const double q2 = sign * std::acos(std::clamp(c2, -1.0, 1.0));
    const double q1 = std::atan2(wy, wx) - std::atan2(0.8 * std::sin(q2), 1.0 + 0.8 * std::cos(q2));
    const double q3 = phi - q1 - q2;
    out.push_back(vec({std::remainder(q1, 2 * kPi), q2, std::remainder(q3, 2 * kPi)}));
  }
  return out;
}

TEST(RobotModel, IkFindsBothDistinctElbowSolutions) {
  const auto m = RobotModel::from_xml(three_link_arm(-3.14159, 3.14159), "three_link.urdf", "tool");
  Rng rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = vec({rng.uniform(-2.5, 2.5), rng.uniform(0.4, 2.4), rng.uniform(-2.5, 2.5)});
    const Pose3 target = m->tool_pose(q);
    Rng ik_rng(100 + trial);
    IkOptions options;
    const auto solutions = m->inverse_kinematics(target, options, ik_rng);
    ASSERT_GE(solutions.size(), 2u) << "q " << q.transpose();
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      EXPECT_LT(translation_error(m->tool_pose(solutions[i]), target), 1e-4);
      EXPECT_LT(rotation_error(m->tool_pose(solutions[i]), target), 1e-3);
      for (std::size_t k = 0; k < solutions.size(); ++k)
        if (k != i) {
          EXPECT_GE((solutions[i] - solutions[k]).cwiseAbs().maxCoeff(), options.distinct_tolerance);
        }
    }
    // Both analytic solutions are among them.
    const Eigen::Vector3d p = target.translation();
    const double phi = std::atan2(target.linear()(1, 0), target.linear()(0, 0));
    for (const auto& expected : analytic_3r(p.x(), p.y(), phi)) {
      bool found = false;
      for (const auto& s : solutions) found = found || (s - expected).cwiseAbs().maxCoeff() < 1e-3;
      EXPECT_TRUE(found) << "missing " << expected.transpose() << " for q " << q.transpose();
    }
  }
}

TEST(RobotModel, IkRespectsJointLimits) {
  // The elbow may only bend one way: of the two solutions just one is allowed.
  const auto m = RobotModel::from_xml(three_link_arm(0.0, 2.8), "three_link.urdf", "tool");
  Rng rng(8);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = vec({rng.uniform(-2.5, 2.5), rng.uniform(0.4, 2.4), rng.uniform(-2.5, 2.5)});
    const Pose3 target = m->tool_pose(q);
    Rng ik_rng(trial);
    const auto solutions = m->inverse_kinematics(target, IkOptions{}, ik_rng);
    ASSERT_FALSE(solutions.empty());
    for (const auto& s : solutions) {
      for (int i = 0; i < m->dof(); ++i) {
        EXPECT_GE(s[i], m->joints()[i].lower) << "joint " << i;
        EXPECT_LE(s[i], m->joints()[i].upper) << "joint " << i;
      }
      EXPECT_LT(translation_error(m->tool_pose(s), target), 1e-4);
    }
    EXPECT_EQ(solutions.size(), 1u);
    EXPECT_LT((solutions[0] - q).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(RobotModel, IkRespectsCallerBounds) {
  const auto m = RobotModel::from_xml(three_link_arm(-3.14159, 3.14159), "three_link.urdf", "tool");
  const Eigen::VectorXd q = vec({0.3, -1.2, 0.4});  // the elbow-negative solution
  const Pose3 target = m->tool_pose(q);
  IkOptions options;
  options.lower = vec({-3.1, 0.0, -3.1});  // forbid it: only the elbow-positive one remains
  options.upper = vec({3.1, 3.1, 3.1});
  Rng rng(3);
  const auto solutions = m->inverse_kinematics(target, options, rng);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_GE(solutions[0][1], 0.0);
  EXPECT_GT((solutions[0] - q).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_LT(translation_error(m->tool_pose(solutions[0]), target), 1e-4);
}

TEST(RobotModel, IkSeedsAreTriedFirstAndMaxSolutionsHonoured) {
  const auto m = RobotModel::from_xml(three_link_arm(-3.14159, 3.14159), "three_link.urdf", "tool");
  const Eigen::VectorXd q = vec({0.3, 1.2, 0.4});
  IkOptions options;
  options.seeds = {q + vec({0.01, -0.01, 0.01})};
  options.restarts = 0;
  options.max_solutions = 1;
  Rng rng(1);
  const auto solutions = m->inverse_kinematics(m->tool_pose(q), options, rng);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_LT((solutions[0] - q).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(RobotModel, IkIsDeterministicForAGivenRng) {
  const auto m = RobotModel::from_xml(three_link_arm(-3.14159, 3.14159), "three_link.urdf", "tool");
  const Pose3 target = m->tool_pose(vec({0.2, 0.9, -0.4}));
  Rng a(77), b(77);
  const auto sa = m->inverse_kinematics(target, IkOptions{}, a);
  const auto sb = m->inverse_kinematics(target, IkOptions{}, b);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i], sb[i]);
}

TEST(RobotModel, IkOfUnreachablePoseIsEmpty) {
  const auto m = RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool");
  Rng rng(2);
  // Too far: the arm reaches 1.5 m.
  EXPECT_TRUE(m->inverse_kinematics(make_pose({3.0, 0.0, 0.0}, {0, 0, 0}), IkOptions{}, rng).empty());
  // Out of the arm's plane.
  EXPECT_TRUE(m->inverse_kinematics(make_pose({1.0, 0.5, 0.3}, {0, 0, 0.5}), IkOptions{}, rng).empty());
  // Reachable position but an orientation the planar arm cannot take (rolled).
  EXPECT_TRUE(m->inverse_kinematics(make_pose({1.0, 0.5, 0.0}, {0.5, 0, kPi / 2}), IkOptions{}, rng).empty());
  // Reachable position, but the yaw needs the elbow at 3 rad, beyond the joint limits.
  const auto limited = RobotModel::from_xml(test::two_link_arm(-2.0, 2.0), "two_link.urdf", "tool");
  const Pose3 folded = m->tool_pose(vec({0.0, 3.0}));
  EXPECT_TRUE(limited->inverse_kinematics(folded, IkOptions{}, rng).empty());
  EXPECT_FALSE(m->inverse_kinematics(folded, IkOptions{}, rng).empty());
}

TEST(RobotModel, IkWithPlanarBase) {
  // A mobile base carrying a one-joint arm: redundant in the plane.
  const std::string xml = "<robot name='mm'><link name='odom'/>" + box_link("body", "0.5 0.5 0.2") +
                          box_link("arm", "0.6 0.05 0.05", "0.3 0 0") + "<link name='tool'/>" +
                          "<joint name='base' type='planar'><parent link='odom'/><child link='body'/>"
                          "<axis xyz='0 0 1'/></joint>" +
                          revolute("shoulder", "body", "arm", "0.2 0 0.3") + fixed("tf", "arm", "tool", "0.6 0 0") +
                          "</robot>";
  const auto m = RobotModel::from_xml(xml, "mm.urdf", "tool");
  ASSERT_EQ(m->dof(), 4);
  EXPECT_TRUE(m->has_planar_base());
  const Pose3 target = make_pose({1.5, -0.7, 0.3}, {0, 0, 0.8});
  Rng rng(4);
  const auto solutions = m->inverse_kinematics(target, IkOptions{}, rng);
  ASSERT_GE(solutions.size(), 2u);
  for (const auto& s : solutions) {
    EXPECT_LT(translation_error(m->tool_pose(s), target), 1e-4);
    EXPECT_LT(rotation_error(m->tool_pose(s), target), 1e-3);
    EXPECT_LE(std::abs(s[0]), 10.0);  // default planar bounds
    EXPECT_LE(std::abs(s[2]), kPi + 1e-9);
  }
}

// ---- adjacency --------------------------------------------------------------------------

TEST(RobotModel, AdjacencyFollowsJointsAndRigidGroups) {
  const std::string xml =
      "<robot name='adj'>" + box_link("base") + box_link("link1") + box_link("sensor") + box_link("link2") +
      box_link("tool") + box_link("link3") + revolute("j1", "base", "link1", "0 0 0.1") +
      fixed("fs", "link1", "sensor", "0.1 0 0") + revolute("j2", "link1", "link2", "0 0 0.5", "0 1 0") +
      revolute("j3", "link2", "link3", "0 0 0.5", "0 1 0") + fixed("ft", "link3", "tool", "0 0 0.2") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "adj.urdf", "tool");
  ASSERT_EQ(m->dof(), 3);
  EXPECT_EQ(m->link_names().size(), 6u);
  // Joined by one joint.
  EXPECT_TRUE(adjacent(*m, "base", "link1"));
  EXPECT_TRUE(adjacent(*m, "link1", "link2"));
  EXPECT_TRUE(adjacent(*m, "link2", "link3"));
  // Joined by fixed joints (one rigid body).
  EXPECT_TRUE(adjacent(*m, "link1", "sensor"));
  EXPECT_TRUE(adjacent(*m, "link3", "tool"));
  // Rigidly attached to a link that is one joint away.
  EXPECT_TRUE(adjacent(*m, "base", "sensor"));
  EXPECT_TRUE(adjacent(*m, "sensor", "link2"));
  EXPECT_TRUE(adjacent(*m, "link2", "tool"));
  // Two or more movable joints apart.
  EXPECT_FALSE(adjacent(*m, "base", "link2"));
  EXPECT_FALSE(adjacent(*m, "base", "link3"));
  EXPECT_FALSE(adjacent(*m, "base", "tool"));
  EXPECT_FALSE(adjacent(*m, "link1", "link3"));
  EXPECT_FALSE(adjacent(*m, "link1", "tool"));
  EXPECT_FALSE(adjacent(*m, "sensor", "link3"));
  EXPECT_FALSE(adjacent(*m, "sensor", "tool"));
  // No duplicates, no self pairs.
  auto pairs = m->adjacent_links();
  for (auto& [a, b] : pairs) {
    EXPECT_NE(a, b);
    if (a > b) std::swap(a, b);
  }
  std::sort(pairs.begin(), pairs.end());
  EXPECT_EQ(std::adjacent_find(pairs.begin(), pairs.end()), pairs.end());
  EXPECT_EQ(pairs.size(), 8u);
}

// ---- errors -------------------------------------------------------------------------------

TEST(RobotModelErrors, MalformedXmlNamesTheSource) {
  const std::string what = input_error_of("<robot name='x'><link name='a'></robot", "broken_arm.urdf", "a");
  EXPECT_NE(what.find("broken_arm.urdf"), std::string::npos) << what;
  try {
    RobotModel::from_xml("not xml at all <<<", "garbage.urdf", "a");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "garbage.urdf");
    EXPECT_NE(std::string(e.what()).find("garbage.urdf"), std::string::npos);
  }
}

TEST(RobotModelErrors, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/robot_xyz.urdf";
  try {
    RobotModel::load(path, "tool");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RobotModelErrors, MeshGeometryNamesTheLink) {
  const std::string xml =
      "<robot name='m'><link name='base'/><link name='forearm_mesh'><collision><geometry>"
      "<mesh filename='package://x/forearm.stl'/></geometry></collision></link>" +
      revolute("j", "base", "forearm_mesh", "0 0 0") + "</robot>";
  const std::string what = input_error_of(xml, "mesh.urdf", "forearm_mesh");
  EXPECT_NE(what.find("forearm_mesh"), std::string::npos) << what;
  EXPECT_NE(what.find("mesh.urdf"), std::string::npos) << what;
}

TEST(RobotModel, MovableJointOffTheToolChainIsFrozen) {
  // finger_joint branches off the chain base -> tool: it stays at 0 (clamped into its
  // limits) and the finger moves rigidly with l1.
  const std::string xml =
      "<robot name='m'><link name='base'/><link name='l1'/><link name='tool'/><link name='finger'/>" +
      revolute("j1", "base", "l1", "0 0 0") + fixed("tf", "l1", "tool", "1 0 0") +
      revolute("finger_joint", "l1", "finger", "0 0.1 0", "0 0 1", 0.2, 0.5) + "</robot>";
  const auto m = RobotModel::from_xml(xml, "branch.urdf", "tool");
  ASSERT_EQ(m->dof(), 1);
  EXPECT_EQ(m->joints()[0].name, "j1");
  std::vector<Pose3> poses;
  m->link_poses(test::vec({0.7}), poses);
  const int finger =
      static_cast<int>(std::find(m->link_names().begin(), m->link_names().end(), "finger") - m->link_names().begin());
  const int l1 =
      static_cast<int>(std::find(m->link_names().begin(), m->link_names().end(), "l1") - m->link_names().begin());
  // Frozen at 0.2 (its lower limit), relative to l1 whatever j1 does.
  expect_pose_near(poses[l1].inverse() * poses[finger], make_pose({0, 0.1, 0}, {0, 0, 0.2}), 1e-12, "finger in l1");
  EXPECT_TRUE(adjacent(*m, "l1", "finger"));  // rigidly joined
  // The same tree with the finger as tool: j1 and finger_joint are the chain.
  const auto f = RobotModel::from_xml(xml, "branch.urdf", "finger");
  EXPECT_EQ(f->dof(), 2);
}

TEST(RobotModelErrors, MissingToolLinkIsNamed) {
  const std::string what = input_error_of(test::two_link_arm(), "two_link.urdf", "gripper_tip");
  EXPECT_NE(what.find("gripper_tip"), std::string::npos) << what;
  EXPECT_NE(what.find("two_link.urdf"), std::string::npos) << what;
}

std::string planar_with_axis(const std::string& axis) {
  return "<robot name='p'><link name='odom'/><link name='body'/><joint name='drive' type='planar'>"
         "<parent link='odom'/><child link='body'/><axis xyz='" +
         axis + "'/></joint></robot>";
}

TEST(RobotModelErrors, PlanarJointAxisMustBeZ) {
  for (const std::string axis : {"1 0 0", "0 1 0", "0.7071 0 0.7071", "1 0 1"}) {
    const std::string what = input_error_of(planar_with_axis(axis), "planar.urdf", "body");
    EXPECT_NE(what.find("drive"), std::string::npos) << "axis " << axis << ": " << what;
  }
  EXPECT_NO_THROW(RobotModel::from_xml(planar_with_axis("0 0 1"), "planar.urdf", "body"));
  EXPECT_NO_THROW(RobotModel::from_xml(planar_with_axis("0 0 2"), "planar.urdf", "body"));  // not unit, still z
}

TEST(RobotModelErrors, RevoluteWithoutLimitsOrInvertedLimits) {
  const std::string no_limit =
      "<robot name='r'><link name='a'/><link name='b'/><joint name='jj' type='revolute'><parent link='a'/>"
      "<child link='b'/><axis xyz='0 0 1'/></joint></robot>";
  // urdfdom itself rejects a revolute joint without <limit>; either way it is an InputError.
  EXPECT_NE(input_error_of(no_limit, "nolimit.urdf", "b").find("nolimit.urdf"), std::string::npos);
  const std::string inverted = "<robot name='r'><link name='a'/><link name='b'/>" +
                               revolute("jinv", "a", "b", "0 0 0", "0 0 1", 1.0, -1.0) + "</robot>";
  EXPECT_NE(input_error_of(inverted, "inv.urdf", "b").find("jinv"), std::string::npos);
}

TEST(RobotModelErrors, UnsupportedJointType) {
  const std::string xml =
      "<robot name='r'><link name='a'/><link name='b'/><joint name='ball' type='floating'><parent link='a'/>"
      "<child link='b'/></joint></robot>";
  EXPECT_NE(input_error_of(xml, "float.urdf", "b").find("ball"), std::string::npos);
}

}  // namespace
// urdfdom links a child into its parent before it checks the tree: these graphs are refused
// first, by name, and leave nothing behind (the sanitizer build checks for leaks).
TEST(RobotModel, JointGraphsThatAreNotTreesAreRefusedByName) {
  auto arm = [](const std::string& second_joint) {
    return "<robot name='x'><link name='base_link'/><link name='a'/><link name='tool0'/>"
           "<joint name='j1' type='fixed'><parent link='base_link'/><child link='a'/></joint>"
           "<joint name='j2' type='fixed'><parent link='a'/><child link='tool0'/></joint>" +
           second_joint + "</robot>";
  };
  std::string what =
      input_error_of(arm("<joint name='j3' type='fixed'><parent link='base_link'/><child link='tool0'/></joint>"),
                     "two_parents.urdf", "tool0");
  EXPECT_NE(what.find("link 'tool0' is the child of two joints ('j2' and 'j3')"), std::string::npos) << what;
  what = input_error_of(arm("<joint name='j3' type='fixed'><parent link='a'/><child link='a'/></joint>"), "self.urdf",
                        "tool0");
  EXPECT_NE(what.find("joint 'j3' has link 'a' as its parent and its child"), std::string::npos) << what;
  what = input_error_of(
      "<robot name='x'><link name='a'/><link name='b'/>"
      "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>"
      "<joint name='j2' type='fixed'><parent link='b'/><child link='a'/></joint></robot>",
      "cycle.urdf", "b");
  EXPECT_NE(what.find("cycle"), std::string::npos) << what;
}

// URDFs that once leaked inside urdfdom (tests/fuzz/regressions/fuzz_urdf) are input errors.
TEST(RobotModel, FuzzRegressionsAreInputErrors) {
  int seen = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(GTAMP_SOURCE_DIR) + "/tests/fuzz/regressions/fuzz_urdf")) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++seen;
    // A model, not an error: RobotTree.ChainWithoutMovableJointHasTheEmptyIkSolution tests it.
    if (e.path().filename() == "chain-without-movable-joint.urdf") continue;
    EXPECT_NE(input_error_of(xml, e.path().filename().string(), "tool0"), "") << e.path();
  }
  EXPECT_GE(seen, 2);
  EXPECT_NE(input_error_of("<robot name='x'><link name='a'/></robot><junk", "junk.urdf", "a").find("well-formed"),
            std::string::npos);
}

}  // namespace gtamp

// Regression: KDL::Joint::pose() caches its last result in mutable members, so two robots
// sharing one model raced in forward kinematics and gave wrong poses under threads.
TEST(RegressionKdlJointCacheRace, ConcurrentForwardKinematicsMatchesSerial) {
  const auto model = gtamp::RobotModel::load(std::string(GTAMP_SOURCE_DIR) + "/robots/abb_irb1600.urdf", "tool0");
  gtamp::Rng rng(3);
  Eigen::VectorXd lo, hi;
  model->finite_bounds(lo, hi, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXd q(model->dof());
    for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(lo[j], hi[j]);
    qs.push_back(q);
  }
  std::vector<gtamp::Pose3> serial;
  for (const auto& q : qs) serial.push_back(model->tool_pose(q));
  std::vector<gtamp::Pose3> a(qs.size()), b(qs.size());
  std::thread ta([&] {
    for (std::size_t i = 0; i < qs.size(); ++i) a[i] = model->tool_pose(qs[i]);
  });
  std::thread tb([&] {
    for (std::size_t i = qs.size(); i-- > 0;) b[i] = model->tool_pose(qs[i]);
  });
  ta.join();
  tb.join();
  for (std::size_t i = 0; i < qs.size(); ++i) {
    ASSERT_LT((a[i].matrix() - serial[i].matrix()).norm(), 1e-12) << i;
    ASSERT_LT((b[i].matrix() - serial[i].matrix()).norm(), 1e-12) << i;
  }
}
