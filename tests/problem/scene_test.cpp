// Problem files: loading, defaults, and a clear error naming file, field and value for
// every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gtamp/core/error.hpp"
#include "gtamp/problem/scene.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kArmUrdf = R"(<?xml version="1.0"?>
<robot name="arm2">
  <link name="base_link"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l1"><collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l2"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.05 0.05"/></geometry></collision></link>
  <joint name="jt" type="fixed"><parent link="l2"/><child link="tool0"/><origin xyz="0.3 0 0"/></joint>
  <link name="tool0"/>
</robot>)";

constexpr const char* kProblem = R"({
  "name": "tiny",
  "robots": [{"name": "R1", "urdf": "arm.urdf", "base_pose": {"xyz": [0, 0, 0]},
              "home": {"j1": 0.5},
              "grasp_sets": [{"object_class": "cube", "grasps": [{"name": "top", "tool_in_object": {"rpy": [3.14159265, 0, 0]}}],
                              "symmetric_about_z": 4}]}],
  "fixed_objects": [{"name": "table", "shape": {"box": {"size": [2, 2, 0.1]}}, "pose": {"xyz": [0, 0, -0.2]}}],
  "movable_objects": [{"name": "M1", "object_class": "cube", "shape": {"box": {"size": [0.05, 0.05, 0.05]}}, "pose": {"xyz": [0.6, 0, 0]}}],
  "regions": [{"name": "Re1", "pose": {"xyz": [0.6, 0.3, 0]}, "size": [0.3, 0.3, 0.3]}],
  "goal": [{"object": "M1", "region": "Re1"}]
})";

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gtamp_scene_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    write("arm.urdf", kArmUrdf);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // The problem text with `from` replaced by `to` (must occur).
  std::string variant(const std::string& from, const std::string& to) {
    std::string text = kProblem;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return write("problem.json", text);
  }
  std::string error_of(const std::string& path) {
    try {
      gtamp::Scene::load(path);
    } catch (const gtamp::InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(SceneFiles, LoadsAndFillsDefaults) {
  const auto scene = gtamp::Scene::load(write("problem.json", kProblem));
  ASSERT_EQ(scene.robots().size(), 1u);
  EXPECT_EQ(scene.robots()[0].model->dof(), 2);
  EXPECT_DOUBLE_EQ(scene.robots()[0].home[0], 0.5);
  EXPECT_DOUBLE_EQ(scene.robots()[0].home[1], 0.0);
  EXPECT_EQ(scene.objects().size(), 2u);
  EXPECT_FALSE(scene.objects()[0].movable);
  EXPECT_TRUE(scene.objects()[1].movable);
  EXPECT_EQ(scene.movable_objects(), std::vector<int>{1});
  ASSERT_EQ(scene.goal().size(), 1u);
  EXPECT_EQ(scene.goal_region(1), 0);
  EXPECT_EQ(scene.initial_region(1), -1);    // M1 is not inside Re1 at the start
  EXPECT_EQ(scene.grasps(0, 1).size(), 4u);  // one grasp, four-fold symmetric
  EXPECT_NE(scene.find_grasp(0, 1, "top@3"), nullptr);
  EXPECT_EQ(scene.settings().max_time_steps, 1);  // unset: one movable object, so one step at most
  EXPECT_EQ(scene.settings().motion_mode, gtamp::MotionMode::kTrajectories);
  auto world = scene.make_world(0.0);
  EXPECT_EQ(world.object_count(), 2);
  EXPECT_EQ(world.robot_count(), 1);
}

TEST_F(SceneFiles, SymmetricGraspsAreRotationsAboutObjectZ) {
  const auto scene = gtamp::Scene::load(write("problem.json", kProblem));
  const auto& g = scene.grasps(0, 1);
  const Eigen::Vector3d x0 = g[0].tool_in_object.linear().col(0), x1 = g[1].tool_in_object.linear().col(0);
  EXPECT_NEAR(x0.dot(x1), 0.0, 1e-6);                                // 90 degrees apart
  EXPECT_NEAR(g[1].tool_in_object.linear().col(2).z(), -1.0, 1e-6);  // still approaching from above
}

TEST_F(SceneFiles, MalformedJsonNamesTheFile) {
  const std::string path = write("problem.json", "{ \"name\": \"x\", ");
  const std::string e = error_of(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("not a valid"), std::string::npos) << e;
}

TEST_F(SceneFiles, UnknownFieldIsNamed) {
  const std::string e = error_of(variant("\"name\": \"tiny\"", "\"name\": \"tiny\", \"robtos\": []"));
  EXPECT_NE(e.find("robtos"), std::string::npos) << e;
}

TEST_F(SceneFiles, ARobotWithoutMovableJointIsAnInputError) {
  const std::string e =
      error_of(variant("\"urdf\": \"arm.urdf\"", "\"urdf\": \"arm.urdf\", \"tool_link\": \"base_link\""));
  EXPECT_NE(e.find("robots[0].tool_link"), std::string::npos) << e;
  EXPECT_NE(e.find("robot 'R1': the chain from base link 'base_link' to its tip link has no movable joint"),
            std::string::npos)
      << e;
}

TEST_F(SceneFiles, MissingUrdfNamesFieldAndPath) {
  const std::string e = error_of(variant("arm.urdf", "missing.urdf"));
  EXPECT_NE(e.find("robots[0].urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.urdf"), std::string::npos) << e;
}

TEST_F(SceneFiles, UnparsableUrdfNamesTheUrdf) {
  write("broken.urdf", "<robot name=\"x\"><link name=\"a\"></robot>");
  const std::string e = error_of(variant("arm.urdf", "broken.urdf"));
  EXPECT_NE(e.find("robots[0].urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("broken.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("does not parse"), std::string::npos) << e;
}

TEST_F(SceneFiles, GoalRegionThatDoesNotExist) {
  const std::string e = error_of(variant("\"region\": \"Re1\"", "\"region\": \"Re9\""));
  EXPECT_NE(e.find("goal[0].region"), std::string::npos) << e;
  EXPECT_NE(e.find("Re9"), std::string::npos) << e;
}

TEST_F(SceneFiles, GoalObjectThatDoesNotExist) {
  const std::string e = error_of(variant("\"object\": \"M1\"", "\"object\": \"M7\""));
  EXPECT_NE(e.find("goal[0].object"), std::string::npos) << e;
  EXPECT_NE(e.find("M7"), std::string::npos) << e;
}

TEST_F(SceneFiles, GoalOnAFixedObject) {
  const std::string e = error_of(variant("\"object\": \"M1\"", "\"object\": \"table\""));
  EXPECT_NE(e.find("fixed object"), std::string::npos) << e;
}

TEST_F(SceneFiles, UnknownJointInHome) {
  const std::string e = error_of(variant("\"j1\": 0.5", "\"elbow\": 0.5"));
  EXPECT_NE(e.find("robots[0].home"), std::string::npos) << e;
  EXPECT_NE(e.find("elbow"), std::string::npos) << e;
}

TEST_F(SceneFiles, HomeOutsideLimits) {
  const std::string e = error_of(variant("\"j1\": 0.5", "\"j1\": 4.0"));
  EXPECT_NE(e.find("robots[0].home.j1"), std::string::npos) << e;
}

TEST_F(SceneFiles, AHomeOnAFixedObjectIsAnInputErrorNamingIt) {
  // The base box's bottom is at z = -0.05. A table top flush with it is within the planner's
  // padding: the robot could never move, so the file is refused, naming the table.
  const std::string e = error_of(variant("\"pose\": {\"xyz\": [0, 0, -0.2]}", "\"pose\": {\"xyz\": [0, 0, -0.1]}"));
  EXPECT_NE(e.find("robots[0].home"), std::string::npos) << e;
  EXPECT_NE(e.find("'table'"), std::string::npos) << e;
  EXPECT_NE(e.find("collision_margin"), std::string::npos) << e;
  // 1 cm below the base clears the 5 mm padding.
  EXPECT_EQ(error_of(variant("\"pose\": {\"xyz\": [0, 0, -0.2]}", "\"pose\": {\"xyz\": [0, 0, -0.11]}")), "");
}

TEST_F(SceneFiles, UnknownToolLink) {
  const std::string e =
      error_of(variant("\"urdf\": \"arm.urdf\"", "\"urdf\": \"arm.urdf\", \"tool_link\": \"flange\""));
  EXPECT_NE(e.find("flange"), std::string::npos) << e;
}

TEST_F(SceneFiles, BadVectorLength) {
  const std::string e = error_of(variant("\"xyz\": [0.6, 0, 0]", "\"xyz\": [0.6, 0]"));
  EXPECT_NE(e.find("movable_objects[0].pose.xyz"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 3 numbers, got 2"), std::string::npos) << e;
}

TEST_F(SceneFiles, NonPositiveShape) {
  const std::string e = error_of(variant("\"size\": [0.05, 0.05, 0.05]", "\"size\": [0.05, -0.05, 0.05]"));
  EXPECT_NE(e.find("movable_objects[0].shape.box.size"), std::string::npos) << e;
}

// Regression (found by mutating problems): a coordinate of 1e308 is finite but overflows to
// inf in the transforms, and FCL's tree crashed the predicate worker on it.
TEST_F(SceneFiles, HugeCoordinatesAndSizesAreInputErrors) {
  std::string e = error_of(variant("\"xyz\": [0.6, 0, 0]", "\"xyz\": [0.6, 0, 1e308]"));
  EXPECT_NE(e.find("movable_objects[0].pose.xyz"), std::string::npos) << e;
  EXPECT_NE(e.find("within"), std::string::npos) << e;
  e = error_of(variant("\"size\": [2, 2, 0.1]", "\"size\": [2, 2e300, 0.1]"));
  EXPECT_NE(e.find("fixed_objects[0].shape.box.size"), std::string::npos) << e;
}

TEST_F(SceneFiles, DuplicateObjectName) {
  const std::string e = error_of(variant("\"name\": \"table\"", "\"name\": \"M1\""));
  EXPECT_NE(e.find("duplicate name 'M1'"), std::string::npos) << e;
}

TEST_F(SceneFiles, MissingShape) {
  const std::string e = error_of(variant("\"shape\": {\"box\": {\"size\": [2, 2, 0.1]}}, ", ""));
  EXPECT_NE(e.find("fixed_objects[0].shape"), std::string::npos) << e;
}

TEST_F(SceneFiles, EmptyGoal) {
  const std::string e = error_of(variant("\"goal\": [{\"object\": \"M1\", \"region\": \"Re1\"}]", "\"goal\": []"));
  EXPECT_NE(e.find("goal"), std::string::npos) << e;
}

TEST_F(SceneFiles, NegativeSetting) {
  const std::string e =
      error_of(variant("\"name\": \"tiny\"", "\"name\": \"tiny\", \"settings\": {\"time_budget_s\": -1}"));
  EXPECT_NE(e.find("settings.time_budget_s"), std::string::npos) << e;
}

TEST_F(SceneFiles, SettingsOutOfRangeAreNamed) {
  // NaN cannot be written in JSON; a received submission can carry it (SettingsFromTheWire).
  for (const std::string setting : {"\"time_budget_s\": -5", "\"time_budget_s\": 1e300", "\"motion_timeout_s\": 1e9",
                                    "\"max_time_steps\": 1000", "\"ik_seeds\": 100000000", "\"collision_margin\": 5"}) {
    const std::string field = setting.substr(1, setting.find('"', 1) - 1);
    const std::string e =
        error_of(variant("\"name\": \"tiny\"", "\"name\": \"tiny\", \"settings\": {" + setting + "}"));
    EXPECT_NE(e.find("settings." + field), std::string::npos) << setting << ": " << e;
  }
}

TEST_F(SceneFiles, SettingsFromTheWire) {
  gtamp::proto::Problem problem;
  gtamp::parse_json(kProblem, problem, "tiny");
  gtamp::inline_files(problem, dir_.string());
  for (double bad : {std::nan(""), -5.0, 1e300}) {
    gtamp::proto::Problem p = problem;
    p.mutable_settings()->set_time_budget_s(bad);
    try {
      gtamp::Scene::from_received(p, "submission");
      ADD_FAILURE() << "time budget " << bad << " accepted";
    } catch (const gtamp::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("settings.time_budget_s"), std::string::npos) << e.what();
    }
  }
  gtamp::proto::Problem p = problem;
  p.mutable_settings()->set_motion_mode(static_cast<gtamp::proto::MotionMode>(77));
  EXPECT_THROW(gtamp::Scene::from_received(p, "submission"), gtamp::InputError);
  p.mutable_settings()->set_motion_mode(gtamp::proto::CONFIGURATIONS);
  EXPECT_EQ(gtamp::Scene::from_received(p, "submission").settings().motion_mode, gtamp::MotionMode::kConfigurations);
}

// A daemon resolves a received problem from what came with it only: a file path alone is an
// error naming the field, never a read of the daemon's own disk.
TEST_F(SceneFiles, ReceivedProblemsReadNoFiles) {
  gtamp::proto::Problem problem;
  gtamp::parse_json(kProblem, problem, "tiny");
  std::string e;
  try {
    gtamp::Scene::from_received(problem, "submission");
  } catch (const gtamp::InputError& ex) {
    e = ex.what();
  }
  EXPECT_NE(e.find("robots[0].urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("arm.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("did not come with the problem"), std::string::npos) << e;

  gtamp::inline_files(problem, dir_.string());
  const gtamp::Scene scene = gtamp::Scene::from_received(problem, "submission");
  EXPECT_EQ(scene.robots().size(), 1u);
  EXPECT_EQ(scene.name(), "tiny");

  gtamp::proto::Problem with_srdf = problem;
  with_srdf.mutable_robots(0)->set_srdf((dir_ / "arm.srdf").string());
  write("arm.srdf", "<robot name=\"arm2\"/>");
  EXPECT_THROW(gtamp::Scene::from_received(with_srdf, "submission"), gtamp::InputError);

  gtamp::proto::Problem with_mesh = problem;
  with_mesh.mutable_fixed_objects(0)->mutable_shape()->mutable_mesh()->set_path((dir_ / "table.stl").string());
  write("table.stl", "solid t\nendsolid t\n");
  try {
    gtamp::Scene::from_received(with_mesh, "submission");
    ADD_FAILURE() << "an object mesh path was read";
  } catch (const gtamp::InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("fixed_objects[0].shape.mesh.path"), std::string::npos) << ex.what();
  }
}

TEST(Region, ContainsChecksEveryHullPoint) {
  gtamp::RegionInfo r{"Re", gtamp::make_pose({0, 0, 0}, {0, 0, 0}), {1.0, 1.0, 1.0}};
  const auto cube = gtamp::Shape::box({0.2, 0.2, 0.2});
  EXPECT_TRUE(r.contains(cube, gtamp::make_pose({0.3, 0.3, 0}, {0, 0, 0})));
  EXPECT_FALSE(r.contains(cube, gtamp::make_pose({0.45, 0, 0}, {0, 0, 0})));      // pokes out by 5 cm
  EXPECT_FALSE(r.contains(cube, gtamp::make_pose({0.38, 0, 0}, {0, 0, 0.785})));  // rotated corner pokes out
}

}  // namespace
