// PlanClock on hand-built plans: Hermite and linear interpolation, rests, step times, events.
#include <gtest/gtest.h>

#include "gtamp/core/error.hpp"
#include "gtamp/execution/plan_clock.hpp"
#include "test_util.hpp"

namespace gx = gtamp::execution;
using gtamp::test::add_motion;
using gtamp::test::add_waypoint;

namespace {

const gtamp::Scene& tiny() {
  static const gtamp::Scene scene = gtamp::Scene::load(gtamp::test::example("tiny.json"));
  return scene;
}

// x accelerates at a = 0.4 from rest for 1 s, then brakes at -a for 1 s; lift stays 0.33.
// With velocities at the waypoints, the cubic Hermite spline is that motion exactly.
gtamp::proto::Plan accelerating_plan(bool velocities, double start, double end) {
  gtamp::proto::Plan plan;
  auto* step = plan.add_steps();
  step->set_start_time(start);
  step->set_end_time(end);
  auto& t = add_motion(*step, tiny(), "R1");
  const auto v = [&](double x) { return velocities ? std::vector<double>{x, 0, 0, 0} : std::vector<double>{}; };
  add_waypoint(t, 0, {0, 0, 0, 0.33}, v(0));
  add_waypoint(t, 1, {0.2, 0, 0, 0.33}, v(0.4));
  add_waypoint(t, 2, {0.4, 0, 0, 0.33}, v(0));
  return plan;
}

double exact_x(double s) { return s <= 1 ? 0.2 * s * s : 0.4 - 0.2 * (2 - s) * (2 - s); }
double exact_v(double s) { return s <= 1 ? 0.4 * s : 0.4 * (2 - s); }

}  // namespace

TEST(PlanClock, HermiteIsExactOnConstantAcceleration) {
  const gx::PlanClock clock(tiny(), accelerating_plan(true, 2.0, 5.0));
  for (double s : {0.0, 0.1, 0.37, 0.5, 1.0, 1.25, 1.8, 2.0}) {
    Eigen::VectorXd q, v;
    clock.state(0, 2.0 + s, q, v);
    EXPECT_NEAR(q[0], exact_x(s), 1e-12) << s;
    EXPECT_NEAR(v[0], exact_v(s), 1e-12) << s;
    EXPECT_NEAR(q[3], 0.33, 1e-12);
  }
  EXPECT_DOUBLE_EQ(clock.duration(), 5.0);
  ASSERT_EQ(clock.steps().size(), 1u);
  EXPECT_DOUBLE_EQ(clock.steps()[0].start, 2.0);
}

TEST(PlanClock, RestsAtHomeBeforeAndAtTheEndAfter) {
  const gx::PlanClock clock(tiny(), accelerating_plan(true, 2.0, 5.0));
  EXPECT_TRUE(clock.position(0, 1.0).isApprox(tiny().robots()[0].home));
  EXPECT_NEAR(clock.position(0, 4.5)[0], 0.4, 1e-12);
  EXPECT_NEAR(clock.position(0, 100.0)[0], 0.4, 1e-12);
  EXPECT_EQ(clock.velocity(0, 4.5).norm(), 0.0);
}

TEST(PlanClock, LinearWhenAWaypointLacksVelocities) {
  auto plan = accelerating_plan(true, 0, 0);
  plan.mutable_steps(0)->mutable_motions(0)->mutable_trajectory()->mutable_waypoints(1)->clear_velocities();
  const gx::PlanClock clock(tiny(), plan);
  ASSERT_FALSE(clock.segments(0)[0].hermite);
  EXPECT_NEAR(clock.position(0, 0.5)[0], 0.1, 1e-12);
  EXPECT_NEAR(clock.velocity(0, 0.5)[0], 0.2, 1e-12);
  EXPECT_NEAR(clock.position(0, 1.75)[0], 0.35, 1e-12);
  // No step times: the step lasts its last waypoint time.
  EXPECT_DOUBLE_EQ(clock.duration(), 2.0);
}

TEST(PlanClock, OldPlansRunStepsBackToBackAndRestBetween) {
  gtamp::proto::Plan plan;
  auto& a = add_motion(*plan.add_steps(), tiny(), "R1");
  add_waypoint(a, 0, {0, 0, 0, 0.33});
  add_waypoint(a, 3, {0.3, 0, 0, 0.33});
  plan.add_steps();  // R1 waits: no motion, no actions
  plan.mutable_steps(1)->add_motions()->set_robot("R1");
  auto& b = add_motion(*plan.add_steps(), tiny(), "R1");
  add_waypoint(b, 0, {0.3, 0, 0, 0.33});
  add_waypoint(b, 1, {0.3, 0, 0, 0.33});  // holds a second first
  add_waypoint(b, 2, {0.3, 0.5, 0, 0.33});
  const gx::PlanClock clock(tiny(), plan);
  ASSERT_EQ(clock.steps().size(), 3u);
  EXPECT_DOUBLE_EQ(clock.steps()[1].start, 3.0);
  EXPECT_DOUBLE_EQ(clock.steps()[1].end, 3.0);
  EXPECT_DOUBLE_EQ(clock.steps()[2].start, 3.0);
  EXPECT_DOUBLE_EQ(clock.steps()[2].end, 5.0);
  EXPECT_NEAR(clock.position(0, 3.5)[1], 0.0, 1e-12);
  EXPECT_NEAR(clock.position(0, 4.5)[1], 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(clock.duration(), 5.0);
  plan.set_duration_s(7.5);
  EXPECT_DOUBLE_EQ(gx::PlanClock(tiny(), plan).duration(), 7.5);
}

TEST(PlanClock, RestBetweenTimedSteps) {
  gtamp::proto::Plan plan;
  auto* s1 = plan.add_steps();
  s1->set_start_time(0);
  s1->set_end_time(10);
  auto& a = add_motion(*s1, tiny(), "R1");
  add_waypoint(a, 0, {0, 0, 0, 0.33});
  add_waypoint(a, 3, {0.3, 0, 0.2, 0.33});
  auto* s2 = plan.add_steps();
  s2->set_start_time(10);
  s2->set_end_time(15);
  auto& b = add_motion(*s2, tiny(), "R1");
  add_waypoint(b, 1, {0.3, 0, 0.2, 0.33});
  add_waypoint(b, 2, {0.3, 0, 7.0, 0.33});  // yaw beyond 2 pi is kept as given
  const gx::PlanClock clock(tiny(), plan);
  EXPECT_NEAR(clock.position(0, 6.0)[2], 0.2, 1e-12);
  EXPECT_NEAR(clock.position(0, 10.9)[2], 0.2, 1e-12);
  EXPECT_NEAR(clock.position(0, 12.0)[2], 7.0, 1e-12);
  EXPECT_NEAR(clock.position(0, 11.5)[2], 3.6, 1e-12);
  EXPECT_DOUBLE_EQ(clock.duration(), 15.0);
}

TEST(PlanClock, JointNamesInAnyOrder) {
  gtamp::proto::Plan plan;
  auto* m = plan.add_steps()->add_motions();
  m->set_robot("R1");
  auto& t = *m->mutable_trajectory();
  for (const char* j : {"lift", "base_planar/x", "base_planar/y", "base_planar/yaw"}) t.add_joint_names(j);
  add_waypoint(t, 0, {0.33, 0, 0, 0});
  add_waypoint(t, 1, {0.2, 1, 0, 0});
  const gx::PlanClock clock(tiny(), plan);
  EXPECT_NEAR(clock.position(0, 1)[0], 1.0, 1e-12);
  EXPECT_NEAR(clock.position(0, 1)[3], 0.2, 1e-12);
  t.set_joint_names(0, "nope");
  EXPECT_THROW(gx::PlanClock(tiny(), plan), gtamp::InputError);
}

TEST(PlanClock, EventsOnThePlanClockInTimeOrder) {
  const gtamp::Scene scene = gtamp::Scene::load(gtamp::test::example("roof_bolting_1.json"));
  gtamp::proto::Plan plan;
  auto* s1 = plan.add_steps();
  auto* relocate = s1->add_actions();
  relocate->set_object("M3");
  relocate->set_pick_robot("R1");
  relocate->set_place_robot("R1");
  relocate->set_pick_time(1);
  relocate->set_place_time(4);
  auto& t = add_motion(*s1, scene, "R1");
  add_waypoint(t, 0, {0, 0, 0, 0, 1.5708, 1.5708});
  add_waypoint(t, 6, {0, 0, 0, 0, 1.5708, 1.5708});
  auto* s2 = plan.add_steps();
  s2->set_start_time(6);
  s2->set_end_time(20);
  auto* handover = s2->add_actions();
  handover->set_object("M1");
  handover->set_pick_robot("R1");
  handover->set_place_robot("R2");
  handover->set_pick_time(3);
  handover->set_handover_time(5);
  handover->set_place_time(9);
  const gx::PlanClock clock(scene, plan);
  const auto& e = clock.events();
  ASSERT_EQ(e.size(), 6u);
  const std::vector<std::tuple<double, int, gx::EventKind, std::string>> expected{
      {1, 0, gx::EventKind::kPick, "M3"},          {4, 0, gx::EventKind::kPlace, "M3"},
      {9, 0, gx::EventKind::kPick, "M1"},          {11, 0, gx::EventKind::kHandoverGive, "M1"},
      {11, 1, gx::EventKind::kHandoverTake, "M1"}, {15, 1, gx::EventKind::kPlace, "M1"}};
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_DOUBLE_EQ(e[i].time, std::get<0>(expected[i])) << i;
    EXPECT_EQ(e[i].robot, std::get<1>(expected[i])) << i;
    EXPECT_EQ(e[i].kind, std::get<2>(expected[i])) << i;
    EXPECT_EQ(e[i].object, std::get<3>(expected[i])) << i;
  }
  EXPECT_EQ(clock.events_of(1).size(), 2u);
  EXPECT_STREQ(gx::event_name(gx::EventKind::kHandoverTake), "handover_take");
}

TEST(PlanClock, UnknownRobotIsAnInputError) {
  gtamp::proto::Plan plan;
  plan.add_steps()->add_motions()->set_robot("R9");
  EXPECT_THROW(gx::PlanClock(tiny(), plan), gtamp::InputError);
}
