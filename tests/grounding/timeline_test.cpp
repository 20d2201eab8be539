// The step timeline: robots move at the same time where they do not meet, wait where they
// would, follow dependencies, and keep within their limits.
#include <gtest/gtest.h>

#include <random>

#include "gtamp/grounding/grounding.hpp"
#include "gtamp/motion/trajectory_timing.hpp"

namespace gtamp {
namespace {

/// The packaging scene (two Kinova arms facing each other across a table), its motions
/// checked as trajectories, timed as `execution`.
Scene packaging(proto::Execution execution) {
  proto::Problem problem;
  read_json_file(std::string(GTAMP_SOURCE_DIR) + "/examples/packaging.json", problem);
  problem.mutable_settings()->set_motion_mode(proto::TRAJECTORIES);
  problem.mutable_settings()->set_execution(execution);
  return Scene::from_proto(problem, "packaging.json", std::string(GTAMP_SOURCE_DIR) + "/examples");
}

struct Fixture {
  explicit Fixture(proto::Execution e)
      : scene(packaging(e)), world(scene.make_world(scene.settings().collision_margin)) {}
  Scene scene;
  CollisionWorld world;
};

/// A straight motion from `from` to `to` free of the table and objects with the other robot at home.
bool free_straight(CollisionWorld& world, const Scene& scene, int robot, const Eigen::VectorXd& from,
                   const Eigen::VectorXd& to) {
  const ObstacleSet all = world.all_objects();
  for (const auto& q : densify({from, to}, 0.01)) {
    if (world.robot_collides(robot, q, all)) return false;
    for (int other = 0; other < static_cast<int>(scene.robots().size()); ++other)
      if (other != robot &&
          world.robots_collide(robot, q, std::nullopt, other, scene.robots()[other].home, std::nullopt))
        return false;
  }
  return true;
}

Eigen::VectorXd random_configuration(const RobotInstance& r, std::mt19937& rng, double spread) {
  Eigen::VectorXd q = r.home;
  std::uniform_real_distribution<double> d(-spread, spread);
  for (int j = 0; j < q.size(); ++j) q[j] = std::clamp(q[j] + d(rng), r.lower[j], r.upper[j]);
  return q;
}

/// Whether the two robots' timed motions ever touch (checked at 1 ms on the exact geometry).
bool robots_meet(const Scene& scene, const StepTiming& timing) {
  CollisionWorld exact = scene.make_world(0.0);
  double end = 0;
  for (const auto& m : timing.motions)
    if (!m.times.empty()) end = std::max(end, m.times.back());
  auto at = [&](int r, double t) {
    const TimedPath& p = timing.motions[r];
    if (p.times.empty()) return scene.robots()[r].home;
    TimedTrajectory tr{p.times, p.configs, p.velocities};
    Eigen::VectorXd q;
    sample_trajectory(tr, t, q);
    return q;
  };
  for (double t = 0; t <= end; t += 0.001)
    if (exact.robots_collide(0, at(0, t), std::nullopt, 1, at(1, t), std::nullopt)) return true;
  return false;
}

double step_end(const StepTiming& timing) {
  double end = 0;
  for (const auto& m : timing.motions)
    if (!m.times.empty()) end = std::max(end, m.times.back());
  return end;
}

TEST(Timeline, ArmsThatDoNotMeetMoveAtTheSameTime) {
  for (auto execution : {proto::CONCURRENT, proto::SEQUENTIAL}) {
    Fixture f(execution);
    const auto& r1 = f.scene.robots()[0];
    const auto& r2 = f.scene.robots()[1];
    // Each arm turns at its base a little and back: far from the other.
    Eigen::VectorXd q1 = r1.home, q2 = r2.home;
    q1[0] += 0.3;
    q2[0] -= 0.3;
    ASSERT_TRUE(free_straight(f.world, f.scene, 0, r1.home, q1));
    ASSERT_TRUE(free_straight(f.world, f.scene, 1, r2.home, q2));
    Timeline tl(f.scene);
    tl.append(0, {r1.home, q1});
    tl.append(0, {q1, r1.home});
    tl.append(1, {r2.home, q2});
    tl.append(1, {q2, r2.home});
    const StepTiming timing = tl.schedule(f.world, f.world.all_objects());
    const double r1_end = timing.motions[0].times.back(), r2_start = timing.motions[1].times.front();
    if (execution == proto::CONCURRENT)
      EXPECT_EQ(r2_start, 0.0);
    else
      EXPECT_GE(r2_start, r1_end);
    EXPECT_FALSE(robots_meet(f.scene, timing));
    // Every motion starts and ends at rest, velocities given for every waypoint.
    for (const auto& m : timing.motions) {
      ASSERT_EQ(m.velocities.size(), m.configs.size());
      EXPECT_TRUE(m.velocities.front().isZero());
      EXPECT_TRUE(m.velocities.back().isZero());
    }
  }
}

TEST(Timeline, ArmsThatWouldMeetWaitForEachOther) {
  Fixture f(proto::CONCURRENT);
  const auto& r1 = f.scene.robots()[0];
  const auto& r2 = f.scene.robots()[1];
  // Two reaches, each free on its own, that hit each other when both are out.
  std::mt19937 rng(3);
  Eigen::VectorXd q1, q2;
  bool found = false;
  for (int k = 0; k < 20000 && !found; ++k) {
    q1 = random_configuration(r1, rng, 1.5);
    q2 = random_configuration(r2, rng, 1.5);
    found = f.world.robots_collide(0, q1, std::nullopt, 1, q2, std::nullopt) &&
            free_straight(f.world, f.scene, 0, r1.home, q1) && free_straight(f.world, f.scene, 1, r2.home, q2);
  }
  ASSERT_TRUE(found) << "no pair of conflicting reaches in the packaging scene";
  Timeline tl(f.scene);
  tl.append(0, {r1.home, q1});
  tl.append(0, {q1, r1.home});
  tl.append(1, {r2.home, q2});
  tl.append(1, {q2, r2.home});
  const StepTiming timing = tl.schedule(f.world, f.world.all_objects());
  EXPECT_FALSE(robots_meet(f.scene, timing));
  EXPECT_GT(timing.motions[1].times.front(), 0.0);  // R2 had to wait
}

TEST(Timeline, APhaseStartsAfterThePhasesItWaitsFor) {
  Fixture f(proto::CONCURRENT);
  const auto& r1 = f.scene.robots()[0];
  const auto& r2 = f.scene.robots()[1];
  Eigen::VectorXd q1 = r1.home, q2 = r2.home;
  q1[0] += 0.3;
  q2[0] -= 0.3;
  Timeline tl(f.scene);
  const int first = tl.append(0, {r1.home, q1});
  tl.append(1, {r2.home, q2}, std::nullopt, {first});
  const StepTiming timing = tl.schedule(f.world, f.world.all_objects());
  EXPECT_GE(timing.motions[1].times.front(), timing.motions[0].times.back() - 1e-12);
}

TEST(Timeline, ConcurrentStepIsNoLongerThanSequential) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<std::pair<int, JointPath>> phases;
    {
      Fixture f(proto::CONCURRENT);
      for (int r = 0; r < 2; ++r) {
        const auto& robot = f.scene.robots()[r];
        Eigen::VectorXd q;
        do q = random_configuration(robot, rng, 0.8);
        while (!free_straight(f.world, f.scene, r, robot.home, q));
        phases.push_back({r, {robot.home, q}});
        phases.push_back({r, {q, robot.home}});
      }
    }
    double durations[2];
    int k = 0;
    for (auto execution : {proto::CONCURRENT, proto::SEQUENTIAL}) {
      Fixture f(execution);
      Timeline tl(f.scene);
      for (const auto& [r, path] : phases) tl.append(r, path);
      const StepTiming timing = tl.schedule(f.world, f.world.all_objects());
      EXPECT_FALSE(robots_meet(f.scene, timing)) << "trial " << trial;
      durations[k++] = step_end(timing);
    }
    EXPECT_LE(durations[0], durations[1] + 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace gtamp

// Regression: the motion-budget rule first read `2 * no_path < drawn`, false for an action that
// drew no free placement at all, the plainest want of room, so no further pass was made.
TEST(ShortOfRoom, NoFreePlacementIsShortOfRoomAndMostlyMotionFailuresAreNot) {
  EXPECT_TRUE(gtamp::short_of_room(0, 0));
  EXPECT_TRUE(gtamp::short_of_room(16, 0));
  EXPECT_TRUE(gtamp::short_of_room(18, 8));
  EXPECT_FALSE(gtamp::short_of_room(18, 9));
  EXPECT_FALSE(gtamp::short_of_room(18, 16));
}
