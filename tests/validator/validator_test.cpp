// The plan validator accepts a hand-written valid plan and rejects each kind of invalid
// one with the first violation named.
#include <gtest/gtest.h>

#include <cmath>

#include "gtamp/core/error.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

const std::string kData = std::string(GTAMP_SOURCE_DIR) + "/tests/validator/data/";

class CarryPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    gtamp::read_json_file(kData + "carry_problem.json", problem_);
    gtamp::read_json_file(kData + "carry_valid.json", plan_);
  }
  gtamp::Scene scene() const { return gtamp::Scene::from_proto(problem_, "carry_problem.json", kData); }
  gtamp::proto::Trajectory& r1_trajectory(int step = 0) {
    return *plan_.mutable_steps(step)->mutable_motions(0)->mutable_trajectory();
  }
  gtamp::ValidationReport validate() const { return gtamp::validate_plan(scene(), plan_); }
  static std::string first(const gtamp::ValidationReport& r) {
    return r.violations.empty() ? "" : r.violations.front().to_string();
  }

  gtamp::proto::Problem problem_;
  gtamp::proto::Plan plan_;
};

TEST_F(CarryPlan, HandWrittenPlanIsValid) {
  const auto report = validate();
  EXPECT_TRUE(report.valid) << first(report);
  EXPECT_EQ(report.objects_moved, 1);
  EXPECT_GT(report.samples_checked, 100);  // replayed finely, not only at waypoints
}

TEST_F(CarryPlan, RejectsRobotHittingAnObstacle) {
  // M2 stands on the transport route: the body of R1 drives into it.
  auto* m2 = problem_.mutable_movable_objects(1)->mutable_pose();
  m2->set_xyz(0, 0.485), m2->set_xyz(1, 0.75);
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  const auto& v = report.violations.front();
  EXPECT_EQ(v.kind, "collision");
  EXPECT_EQ(v.step, 1);
  EXPECT_EQ(v.robots, std::vector<std::string>{"R1"});
  EXPECT_NE(std::find(v.objects.begin(), v.objects.end(), "M2"), v.objects.end()) << v.to_string();
  EXPECT_GT(v.time, 44.0);  // during the transport, after the lift went up
  EXPECT_LT(v.time, 52.0);
}

TEST_F(CarryPlan, RejectsObjectMovedTwice) {
  auto* second = plan_.add_steps();
  *second = plan_.steps(0);
  // Step 2 starts where step 1 ended.
  auto* t = second->mutable_motions(0)->mutable_trajectory();
  for (auto& wp : *t->mutable_waypoints()) wp.set_positions(1, 1.5);
  t->mutable_waypoints(0)->set_positions(0, 0.0);
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "moved-twice") << first(report);
  EXPECT_EQ(report.violations.front().step, 2);
  EXPECT_EQ(report.violations.front().objects, std::vector<std::string>{"M1"});
}

TEST_F(CarryPlan, RejectsPlanThatMissesTheGoal) {
  // Carry M1 1 m further along x instead of to the goal region.
  auto* t = &r1_trajectory();
  for (int w = 4; w < t->waypoints_size(); ++w) {
    t->mutable_waypoints(w)->set_positions(1, 0.0);
    t->mutable_waypoints(w)->set_positions(0, w == t->waypoints_size() - 1 ? 1.0 : 1.485);
  }
  auto* a = plan_.mutable_steps(0)->mutable_actions(0);
  a->set_region("start");
  a->mutable_place_pose()->set_xyz(0, 2.0), a->mutable_place_pose()->set_xyz(1, 0.0);
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "goal") << first(report);
  EXPECT_EQ(report.violations.front().objects, std::vector<std::string>{"M1"});
}

TEST_F(CarryPlan, RejectsPickWhereTheGripperIsNot) {
  plan_.mutable_steps(0)->mutable_actions(0)->set_pick_time(8.0);  // lift still up
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "grasp") << first(report);
  EXPECT_NEAR(report.violations.front().time, 8.0, 1e-9);
}

TEST_F(CarryPlan, RejectsPlaceOutsideTheNamedRegion) {
  plan_.mutable_steps(0)->mutable_actions(0)->set_region("other");
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "placement") << first(report);
}

TEST_F(CarryPlan, RejectsRobotsCollidingWithEachOther) {
  // R2 drives into the spot where R1 stands during the place.
  auto* m = plan_.mutable_steps(0)->add_motions();
  m->set_robot("R2");
  *m->mutable_trajectory()->mutable_joint_names() = r1_trajectory().joint_names();
  auto add = [&](double t, double x, double y) {
    auto* wp = m->mutable_trajectory()->add_waypoints();
    wp->set_time(t);
    for (double v : {x, y, 0.0, 0.33}) wp->add_positions(v);
  };
  add(0.0, -1.0, 3.0);
  add(40.0, -1.0, 1.5);
  add(60.0, 0.4, 1.5);
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  const auto& v = report.violations.front();
  EXPECT_EQ(v.kind, "collision") << v.to_string();
  EXPECT_EQ(v.robots, (std::vector<std::string>{"R1", "R2"}));
}

TEST_F(CarryPlan, RejectsARobotDrivingIntoOneThatStandsStill) {
  // R2 waits, without a motion, beside the transport route. Checks of a robot that stands still
  // are skipped while nothing around it changes; R1 driving up to it is still a collision.
  auto* home = problem_.mutable_robots(1)->mutable_home();
  (*home)["base_planar/x"] = 0.5;
  (*home)["base_planar/y"] = 0.95;
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  const auto& v = report.violations.front();
  EXPECT_EQ(v.kind, "collision") << v.to_string();
  EXPECT_EQ(v.robots, (std::vector<std::string>{"R1", "R2"}));
  EXPECT_GT(v.time, 44.0);  // on the transport, not before
  EXPECT_LT(v.time, 52.0);
}

TEST_F(CarryPlan, RejectsTrajectoryThatJumps) {
  r1_trajectory().mutable_waypoints(0)->set_positions(0, 0.3);  // R1 is at x = 0
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "continuity") << first(report);
}

TEST_F(CarryPlan, RejectsJointOutsideLimits) {
  r1_trajectory().mutable_waypoints(2)->set_positions(3, -0.05);  // lift below 0
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "joint-limit") << first(report);
}

TEST_F(CarryPlan, RejectsUnknownNames) {
  plan_.mutable_steps(0)->mutable_actions(0)->set_pick_robot("R9");
  auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "format");
  EXPECT_NE(first(report).find("R9"), std::string::npos);
  SetUp();
  r1_trajectory().set_joint_names(3, "elevator");
  report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_NE(first(report).find("joint_names"), std::string::npos) << first(report);
}

TEST_F(CarryPlan, ReportsEveryViolationWhenAsked) {
  auto* m2 = problem_.mutable_movable_objects(1)->mutable_pose();
  m2->set_xyz(0, 0.485), m2->set_xyz(1, 0.75);
  plan_.mutable_steps(0)->mutable_actions(0)->set_pick_time(8.0);
  gtamp::ValidatorOptions options;
  options.stop_at_first = false;
  const auto report = gtamp::validate_plan(scene(), plan_, options);
  ASSERT_GE(report.violations.size(), 2u);
  EXPECT_EQ(report.violations.front().kind, "grasp");  // the earliest comes first
}

// ---- limits and the plan clock -------------------------------------------------------------

/// R1 lowers its lift by `drop` m in `seconds`, at rest at both ends, as a timed trajectory
/// (one Hermite cubic: peak speed 1.5 drop / T, peak acceleration 6 drop / T^2).
gtamp::proto::Plan lift_plan(double drop, double seconds) {
  gtamp::proto::Plan plan;
  auto* step = plan.add_steps();
  auto* m = step->add_motions();
  m->set_robot("R1");
  auto* t = m->mutable_trajectory();
  for (const char* j : {"base_planar/x", "base_planar/y", "base_planar/yaw", "lift"}) t->add_joint_names(j);
  for (double time : {0.0, seconds}) {
    auto* wp = t->add_waypoints();
    wp->set_time(time);
    for (double v : {0.0, 0.0, 0.0, time == 0.0 ? 0.33 : 0.33 - drop}) wp->add_positions(v);
    for (int k = 0; k < 4; ++k) wp->add_velocities(0.0);
  }
  step->set_end_time(seconds);
  plan.set_duration_s(seconds);
  return plan;
}

/// The kinds of violation found, the unreached goal of the carry problem left out.
std::vector<std::string> kinds(const gtamp::Scene& scene, const gtamp::proto::Plan& plan) {
  gtamp::ValidatorOptions options;
  options.stop_at_first = false;
  std::vector<std::string> out;
  for (const auto& v : gtamp::validate_plan(scene, plan, options).violations)
    if (v.kind != "goal") out.push_back(v.kind);
  return out;
}

TEST_F(CarryPlan, TimedTrajectoryWithinItsLimitsPasses) {
  // Lift: 0.013 m/s (URDF), default acceleration 0.026 m/s^2. 1 cm in 2 s: 0.0075 m/s, 0.015 m/s^2.
  EXPECT_EQ(kinds(scene(), lift_plan(0.01, 2.0)), std::vector<std::string>{});
  const auto report = gtamp::validate_plan(scene(), lift_plan(0.01, 2.0));
  EXPECT_TRUE(report.timed);
  EXPECT_DOUBLE_EQ(report.duration_s, 2.0);
}

TEST_F(CarryPlan, RejectsJointFasterThanItsVelocityLimit) {
  EXPECT_EQ(kinds(scene(), lift_plan(0.01, 1.0)), std::vector<std::string>{"velocity"});  // 0.015 m/s
  // Untimed (linear) too: the hand-written plan's 0.228 m lift in 9 s instead of 18.
  r1_trajectory().mutable_waypoints(2)->set_time(17.0);
  const auto report = validate();
  ASSERT_FALSE(report.valid);
  EXPECT_EQ(report.violations.front().kind, "velocity") << first(report);
  EXPECT_NE(first(report).find("lift"), std::string::npos) << first(report);
}

TEST_F(CarryPlan, RejectsJointBeyondItsAccelerationLimit) {
  problem_.mutable_robots(0)->mutable_joint_accelerations()->insert({"lift", 0.01});
  EXPECT_EQ(kinds(scene(), lift_plan(0.01, 2.0)), std::vector<std::string>{"acceleration"});  // 0.015 m/s^2
  problem_.mutable_robots(0)->set_max_acceleration(0.001);  // the per-joint value wins
  EXPECT_EQ(kinds(scene(), lift_plan(0.01, 2.0)), std::vector<std::string>{"acceleration"});
  problem_.mutable_robots(0)->mutable_joint_accelerations()->clear();
  EXPECT_EQ(kinds(scene(), lift_plan(0.001, 2.0)), std::vector<std::string>{"acceleration"});  // 0.0015 > 0.001
}

TEST_F(CarryPlan, RejectsTimedTrajectoryThatDoesNotEndAtRest) {
  auto plan = lift_plan(0.01, 2.0);
  auto* last = plan.mutable_steps(0)->mutable_motions(0)->mutable_trajectory()->mutable_waypoints(1);
  last->set_velocities(3, -0.001);
  EXPECT_EQ(kinds(scene(), plan), std::vector<std::string>{"velocity"});
  last->mutable_velocities()->RemoveLast();  // 3 velocities for 4 coordinates
  EXPECT_EQ(kinds(scene(), plan), std::vector<std::string>{"format"});
}

TEST_F(CarryPlan, RejectsAClockThatDoesNotAddUp) {
  auto plan = lift_plan(0.01, 2.0);
  plan.mutable_steps(0)->set_end_time(1.5);  // shorter than its motion
  EXPECT_EQ(kinds(scene(), plan).front(), "timing");
  plan = lift_plan(0.01, 2.0);
  plan.set_duration_s(3.0);
  EXPECT_EQ(kinds(scene(), plan).front(), "timing");
  plan = lift_plan(0.01, 2.0);
  *plan.add_steps() = plan.steps(0);  // the second step must start at 2 s, not 0
  EXPECT_EQ(kinds(scene(), plan).front(), "timing");
}

TEST(ProblemLimits, BadAccelerationLimitsAreInputErrors) {
  gtamp::proto::Problem problem;
  gtamp::read_json_file(kData + "carry_problem.json", problem);
  auto load = [&] { return gtamp::Scene::from_proto(problem, "carry_problem.json", kData); };
  problem.mutable_robots(0)->set_max_acceleration(-1);
  EXPECT_THROW(load(), gtamp::InputError);
  problem.mutable_robots(0)->set_max_acceleration(0);
  problem.mutable_robots(0)->mutable_joint_accelerations()->insert({"wheel", 1.0});
  try {
    load();
    ADD_FAILURE() << "unknown joint accepted";
  } catch (const gtamp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wheel"), std::string::npos) << e.what();
  }
  problem.mutable_robots(0)->mutable_joint_accelerations()->clear();
  problem.mutable_robots(0)->mutable_joint_accelerations()->insert({"lift", std::nan("")});
  EXPECT_THROW(load(), gtamp::InputError);
}

}  // namespace
