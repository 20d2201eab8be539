// Vendor robot descriptions: meshes through package:// URIs, trees with a chosen chain,
// mounted tools, mimic joints, SRDFs, and the errors bad descriptions give.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/kinematics/resources.hpp"
#include "gtamp/kinematics/robot_model.hpp"
#include "urdf_snippets.hpp"

namespace gtamp {
namespace {
namespace fs = std::filesystem;
using test::fixed;
using test::revolute;
using test::vec;

const std::string kRepo = GTAMP_SOURCE_DIR;
const std::string kVendor = kRepo + "/robots/vendor";
const std::string kAbb = kVendor + "/abb_irb1600_support";

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

UrdfSource vendor_urdf(const std::string& variant, std::vector<std::string> package_path = {kVendor}) {
  const std::string path = kAbb + "/urdf/irb1600_" + variant + ".urdf";
  return {read(path), path, file_reader(kAbb + "/urdf", std::move(package_path))};
}

RobotSpec vendor_with_gripper() {
  RobotSpec spec;
  spec.urdf = vendor_urdf("8_145");
  const std::string tool = kRepo + "/robots/tools/bolt_gripper.urdf";
  spec.tool = ToolMount{{read(tool), tool, file_reader(kRepo + "/robots/tools", {})}, "tool0", Pose3::Identity()};
  spec.tip_link = "tcp";
  return spec;
}

int link_of(const RobotModel& m, const std::string& name) {
  for (std::size_t i = 0; i < m.link_names().size(); ++i)
    if (m.link_names()[i] == name) return static_cast<int>(i);
  return -1;
}

std::string build_error(const RobotSpec& spec) {
  try {
    RobotModel::build(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_near(const Pose3& a, const Pose3& b, double tol) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tol);
  EXPECT_LT((a.linear() - b.linear()).cwiseAbs().maxCoeff(), tol);
}

TEST(VendorRobot, IrbMeshesLoadThroughThePackagePath) {
  RobotSpec spec;
  spec.urdf = vendor_urdf("8_145");
  const auto m = RobotModel::build(spec);
  EXPECT_EQ(m->dof(), 6);
  EXPECT_EQ(m->base_link_name(), "base_link");
  int meshes = 0;
  for (const auto& s : m->shapes()) meshes += s.shape.kind == Shape::Kind::kMesh;
  EXPECT_EQ(meshes, 7);  // base_link and link_1..link_6, one collision mesh each
  // The vendor's tool0 is the flange frame of the project's primitive model.
  const auto primitive = RobotModel::load(kRepo + "/robots/abb_irb1600.urdf", "flange");
  Rng rng(3);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-1.5, 1.5);
    expect_near(m->tool_pose(q), primitive->tool_pose(q), 1e-9);
  }
}

TEST(VendorRobot, KukaKr5FromDartHasItsMeshesAndTheClosedForm) {
  // Mesh paths relative to the URDF, a Y-up world root above base_link, no tool0.
  const auto m = RobotModel::load(kVendor + "/kuka_kr5/kr5_sixx_r650.urdf", "palm");
  EXPECT_EQ(m->dof(), 6);
  int meshes = 0;
  for (const auto& s : m->shapes()) meshes += s.shape.kind == Shape::Kind::kMesh;
  EXPECT_EQ(meshes, 7);
  ASSERT_TRUE(m->has_analytic_ik());
  Rng rng(5);
  Eigen::VectorXd lo, hi;
  m->finite_bounds(lo, hi, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  for (int i = 0; i < 100; ++i) {
    Eigen::VectorXd q(6);
    for (int k = 0; k < 6; ++k) q[k] = rng.uniform(lo[k], hi[k]);
    const Pose3 target = m->tool_pose(q);
    IkOptions options;
    options.restarts = 0;  // the closed form alone
    const auto solutions = m->inverse_kinematics(target, options, rng);
    ASSERT_FALSE(solutions.empty()) << "pose " << i;
    for (const auto& s : solutions) ASSERT_LT((m->tool_pose(s).translation() - target.translation()).norm(), 1e-6);
  }
}

TEST(VendorRobot, UnresolvedPackageNamesLinkUriAndFolders) {
  RobotSpec spec;
  spec.urdf = vendor_urdf("8_145", {"/nonexistent/a", "/nonexistent/b"});
  const std::string what = build_error(spec);
  EXPECT_NE(what.find("link 'base_link'"), std::string::npos) << what;
  EXPECT_NE(what.find("package://abb_irb1600_support/meshes/irb1600/collision/base_link.stl"), std::string::npos)
      << what;
  EXPECT_NE(what.find("/nonexistent/a, /nonexistent/b"), std::string::npos) << what;
  spec.urdf = vendor_urdf("8_145", {});
  EXPECT_NE(build_error(spec).find("GTAMP_PACKAGE_PATH"), std::string::npos);
}

TEST(VendorRobot, UrisResolveLikeRos) {
  // package:// by a folder of that name, by the search folder itself, or by package.xml below.
  EXPECT_EQ(resolve_resource("package://abb_irb1600_support/package.xml", "/", {kVendor}), kAbb + "/package.xml");
  EXPECT_EQ(resolve_resource("package://abb_irb1600_support/package.xml", "/", {kAbb}), kAbb + "/package.xml");
  EXPECT_EQ(resolve_resource("package://abb_irb1600_support/package.xml", "/", {kRepo + "/robots"}),
            kAbb + "/package.xml");
  EXPECT_EQ(resolve_resource("file://" + kAbb + "/package.xml", "/", {}), kAbb + "/package.xml");
  EXPECT_EQ(resolve_resource("../package.xml", kAbb + "/urdf", {}), kAbb + "/urdf/../package.xml");
  try {
    resolve_resource("package://abb_irb1600_support/meshes/none.stl", "/", {kVendor});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no file 'meshes/none.stl'"), std::string::npos) << e.what();
  }
}

TEST(VendorRobot, MountedToolMovesWithTheFlangeAndItsMimicFingersStayOpen) {
  const auto m = RobotModel::build(vendor_with_gripper());
  EXPECT_EQ(m->dof(), 6);  // the finger joints are off the chain
  // tcp is where the primitive model's tool0 is (same gripper geometry).
  const auto primitive = RobotModel::load(kRepo + "/robots/abb_irb1600.urdf", "tool0");
  Rng rng(5);
  std::vector<Pose3> poses;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = rng.uniform(-1.5, 1.5);
    expect_near(m->tool_pose(q), primitive->tool_pose(q), 1e-9);
    m->link_poses(q, poses);
    // Open fingers: finger_a at its joint's 0, finger_b mirrored by the mimic (-1 x 0).
    const Pose3 a = poses[link_of(*m, "gripper_base")].inverse() * poses[link_of(*m, "finger_a")];
    const Pose3 b = poses[link_of(*m, "gripper_base")].inverse() * poses[link_of(*m, "finger_b")];
    EXPECT_NEAR(a.translation().x(), -0.0375, 1e-12);
    EXPECT_NEAR(b.translation().x(), 0.0375, 1e-12);
  }
  // The tool is rigid with link_6: adjacent, so its shapes are not tested against link_6.
  bool found = false;
  for (const auto& [a, b] : m->adjacent_links())
    found |= (m->link_names()[a] == "link_6" && m->link_names()[b] == "gripper_base") ||
             (m->link_names()[b] == "link_6" && m->link_names()[a] == "gripper_base");
  EXPECT_TRUE(found);
}

TEST(VendorRobot, ToolErrorsNameTheProblem) {
  RobotSpec spec = vendor_with_gripper();
  spec.tool->mount_link = "flange_x";
  EXPECT_NE(build_error(spec).find("no link named 'flange_x' to mount the tool on"), std::string::npos);
  spec = vendor_with_gripper();
  spec.tool->urdf.xml = "<robot name='t'><link name='link_6'/></robot>";  // clashes with the arm
  EXPECT_NE(build_error(spec).find("link 'link_6'"), std::string::npos) << build_error(spec);
  spec = vendor_with_gripper();
  spec.tip_link = "nope";
  EXPECT_NE(build_error(spec).find("no link named 'nope'"), std::string::npos);
}

TEST(VendorRobot, SrdfDisablesItsPairsAndUnknownLinksAreErrors) {
  RobotSpec spec;
  spec.urdf = vendor_urdf("6_12");
  spec.srdf_xml = read(kAbb + "/moveit_config/abb_irb1600_6_12.srdf");
  spec.srdf_name = "abb_irb1600_6_12.srdf";
  const auto m = RobotModel::build(spec);
  ASSERT_TRUE(m->srdf_disabled_pairs().has_value());
  EXPECT_EQ(m->srdf_disabled_pairs()->size(), 12u);
  spec.srdf_xml = "<robot name='x'><disable_collisions link1='base_link' link2='link_9'/></robot>";
  const std::string what = build_error(spec);
  EXPECT_NE(what.find("abb_irb1600_6_12.srdf"), std::string::npos) << what;
  EXPECT_NE(what.find("link_9"), std::string::npos) << what;
  spec.srdf_xml = "<robot";
  EXPECT_NE(build_error(spec).find("SRDF does not parse"), std::string::npos);
}

TEST(VendorRobot, ContentHashFollowsTheInputs) {
  RobotSpec spec;
  spec.urdf = vendor_urdf("8_145");
  const auto a = RobotModel::build(spec), b = RobotModel::build(spec);
  EXPECT_EQ(a->content_hash(), b->content_hash());
  spec.urdf = vendor_urdf("6_12");
  EXPECT_NE(RobotModel::build(spec)->content_hash(), a->content_hash());
  EXPECT_NE(RobotModel::build(vendor_with_gripper())->content_hash(), a->content_hash());
}

// ---- trees, chains and mimic joints on small URDFs ----------------------------------------

TEST(RobotTree, BaseLinkBelowTheRootIsTheModelFrame) {
  const std::string xml =
      "<robot name='w'><link name='world'/><link name='base_link'/><link name='l1'/><link name='tool0'/>" +
      fixed("mount", "world", "base_link", "1 2 3", "0 0 1.5707963267948966") +
      revolute("j1", "base_link", "l1", "0 0 0.5") + fixed("t", "l1", "tool0", "1 0 0") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "w.urdf", "tool0");
  EXPECT_EQ(m->base_link_name(), "base_link");  // the default when the URDF has it
  std::vector<Pose3> poses;
  m->link_poses(vec({0.0}), poses);
  expect_near(poses[link_of(*m, "base_link")], Pose3::Identity(), 1e-12);
  expect_near(m->tool_pose(vec({0.0})), make_pose({1, 0, 0.5}, {0, 0, 0}), 1e-12);
  // IK works in the base frame.
  Rng rng(1);
  IkOptions options;
  const auto solutions = m->inverse_kinematics(m->tool_pose(vec({0.8})), options, rng);
  ASSERT_FALSE(solutions.empty());
  EXPECT_NEAR(solutions[0][0], 0.8, 1e-4);
}

TEST(RobotTree, TipNotBelowTheBaseIsAnError) {
  const std::string xml = "<robot name='w'><link name='base_link'/><link name='a'/><link name='b'/>" +
                          revolute("ja", "base_link", "a", "0 0 0") + revolute("jb", "base_link", "b", "0 0 0") +
                          "</robot>";
  RobotSpec spec;
  spec.urdf = {xml, "w.urdf", nullptr};
  spec.base_link = "a";
  spec.tip_link = "b";
  const std::string what = build_error(spec);
  EXPECT_NE(what.find("tip link 'b' is not below base link 'a'"), std::string::npos) << what;
  spec.base_link = "nope";
  EXPECT_NE(build_error(spec).find("no link named 'nope'"), std::string::npos);
}

TEST(RobotTree, ChainWithoutMovableJointHasTheEmptyIkSolution) {
  // Found by fuzzing: IK compared solutions of size zero with maxCoeff (undefined).
  const std::string xml =
      "<robot name='w'><link name='base_link'/><link name='tool0'/>"
      "<joint name='j' type='fixed'><parent link='base_link'/><child link='tool0'/></joint>"
      "</robot>";
  const auto m = RobotModel::from_xml(xml, "w.urdf", "tool0");
  ASSERT_EQ(m->dof(), 0);
  Rng rng(1);
  IkOptions options;
  options.restarts = 3;
  const auto solutions = m->inverse_kinematics(m->tool_pose(Eigen::VectorXd()), options, rng);
  ASSERT_EQ(solutions.size(), 1u);
  EXPECT_EQ(solutions[0].size(), 0);
  EXPECT_TRUE(m->inverse_kinematics(make_pose({0, 0, 2}, {0, 0, 0}), options, rng).empty());
}

TEST(RobotTree, LengthsBeyondAKilometreOrNotFiniteAreErrorsAndEmptyShapesAreLeftOut) {
  // Found by fuzzing: a cylinder 4e102 m long made the self-collision check loop in libccd.
  auto robot = [](const std::string& geometry, const std::string& joint_origin) {
    return "<robot name='w'><link name='base_link'/><link name='tool0'><collision><geometry>" + geometry +
           "</geometry></collision><collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link>"
           "<joint name='j' type='revolute'><parent link='base_link'/><child link='tool0'/><origin xyz='" +
           joint_origin + "'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  };
  auto error_of = [](const std::string& xml) {
    RobotSpec spec;
    spec.urdf = {xml, "w.urdf", nullptr};
    return build_error(spec);
  };
  std::string e = error_of(robot("<cylinder radius='0.1' length='4e102'/>", "0 0 0"));
  EXPECT_NE(e.find("link 'tool0' collision 0"), std::string::npos) << e;
  EXPECT_NE(e.find("cylinder radius and length must be lengths from 0 to 1000 m"), std::string::npos) << e;
  e = error_of(robot("<box size='0.1 -1 0.1'/>", "0 0 0"));
  EXPECT_NE(e.find("box sizes must be lengths from 0 to 1000 m"), std::string::npos) << e;
  e = error_of(robot("<sphere radius='0.1'/>", "0 0 1e9"));
  EXPECT_NE(e.find("joint 'j'"), std::string::npos) << e;
  EXPECT_NE(e.find("origin xyz values must be finite numbers from -1000 to 1000 m"), std::string::npos) << e;
  RobotSpec spec;
  spec.urdf = {robot("<box size='0 0.1 0.1'/>", "0 0 0"), "w.urdf", nullptr};
  const auto m = RobotModel::build(spec);
  EXPECT_EQ(m->shapes().size(), 1u);  // the empty box is left out, the 0.1 m cube stays
}

TEST(RobotTree, MimicJointOnTheChainFollowsItsLeader) {
  // j2 turns twice as far as j1 plus 0.1: one coordinate drives both.
  const std::string xml =
      "<robot name='m'><link name='base_link'/><link name='l1'/><link name='l2'/><link name='tool0'/>" +
      revolute("j1", "base_link", "l1", "0 0 0") +
      "<joint name='j2' type='revolute'><parent link='l1'/><child link='l2'/><origin xyz='1 0 0'/>"
      "<axis xyz='0 0 1'/><limit lower='-3' upper='3' effort='1' velocity='1'/>"
      "<mimic joint='j1' multiplier='2' offset='0.1'/></joint>" +
      fixed("t", "l2", "tool0", "1 0 0") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "mimic.urdf", "tool0");
  ASSERT_EQ(m->dof(), 1);
  const double q = 0.3;
  const Pose3 expected =
      make_pose({std::cos(q) + std::cos(3 * q + 0.1), std::sin(q) + std::sin(3 * q + 0.1), 0}, {0, 0, 3 * q + 0.1});
  expect_near(m->tool_pose(vec({q})), expected, 1e-12);
  // The IK Jacobian counts the mimic joint: position-only targets of this 1-DOF arm solve.
  Rng rng(2);
  IkOptions options;
  const auto solutions = m->inverse_kinematics(expected, options, rng);
  ASSERT_FALSE(solutions.empty());
  EXPECT_NEAR(solutions[0][0], q, 1e-4);
}

TEST(RobotTree, MimicOfNothingIsAnErrorNamingTheJoint) {
  const std::string xml =
      "<robot name='m'><link name='base_link'/><link name='l1'/><link name='tool0'/>"
      "<joint name='j1' type='revolute'><parent link='base_link'/><child link='l1'/>"
      "<axis xyz='0 0 1'/><limit lower='-3' upper='3' effort='1' velocity='1'/>"
      "<mimic joint='ghost'/></joint>" +
      fixed("t", "l1", "tool0", "1 0 0") + "</robot>";
  try {
    RobotModel::from_xml(xml, "ghost.urdf", "tool0");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ghost.urdf: joint 'j1'"), std::string::npos) << what;
    EXPECT_NE(what.find("'ghost'"), std::string::npos) << what;
  }
}

TEST(RobotTree, ContinuousJointsWrapAndSolve) {
  const std::string xml =
      "<robot name='c'><link name='base_link'/><link name='l1'/><link name='tool0'/>"
      "<joint name='j' type='continuous'><parent link='base_link'/><child link='l1'/><axis xyz='0 0 1'/></joint>" +
      fixed("t", "l1", "tool0", "1 0 0") + "</robot>";
  const auto m = RobotModel::from_xml(xml, "c.urdf", "tool0");
  ASSERT_EQ(m->dof(), 1);
  EXPECT_EQ(m->joints()[0].kind, Joint::Kind::kContinuous);
  expect_near(m->tool_pose(vec({7.0})), m->tool_pose(vec({7.0 - 2 * M_PI})), 1e-12);
  Rng rng(4);
  const auto solutions = m->inverse_kinematics(m->tool_pose(vec({3.0})), IkOptions{}, rng);
  ASSERT_FALSE(solutions.empty());
  EXPECT_NEAR(solutions[0][0], 3.0, 1e-4);
}

TEST(VendorRobot, BadMeshFilesNameRobotLinkAndFile) {
  const fs::path dir = fs::temp_directory_path() / "gtamp_bad_meshes";
  fs::create_directories(dir);
  std::ofstream(dir / "empty.stl").close();
  std::ofstream(dir / "junk.stl") << "not a mesh";
  {
    std::ofstream big(dir / "big.stl", std::ios::binary);
    big.seekp(200ll << 20);  // a sparse 200 MB file: refused before it is read
    big.put('\0');
  }
  auto urdf_with = [](const std::string& file) {
    return "<robot name='r'><link name='base_link'><collision><geometry><mesh filename='" + file +
           "'/></geometry></collision></link><link name='tool0'/>" + fixed("t", "base_link", "tool0", "0 0 1") +
           "</robot>";
  };
  for (const auto& [file, expect] : std::vector<std::pair<std::string, std::string>>{
           {"empty.stl", "empty"}, {"junk.stl", "junk.stl"}, {"big.stl", "MB"}, {"missing.stl", "missing.stl"}}) {
    RobotSpec spec;
    spec.urdf = {urdf_with(file), (dir / "r.urdf").string(), file_reader(dir.string(), {})};
    const std::string what = build_error(spec);
    EXPECT_NE(what.find("link 'base_link'"), std::string::npos) << what;
    EXPECT_NE(what.find(expect), std::string::npos) << what;
  }
  // Without file access (URDF text alone) a mesh is an error, not a crash.
  RobotSpec spec;
  spec.urdf = {urdf_with("a.stl"), "r.urdf", nullptr};
  EXPECT_NE(build_error(spec).find("a.stl"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gtamp
