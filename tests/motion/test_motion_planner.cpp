#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "gtamp/motion/motion_planner.hpp"
#include "urdf_snippets.hpp"

namespace gtamp {
namespace {

constexpr double kPi = std::numbers::pi;
using Status = MotionResult::Status;

using test::at;
using test::vec;

/// Planners check states `resolution` apart, so they plan with padded links (as the
/// services do); paths are then checked densely without padding (as the validator does).
/// 1 cm of padding covers what any robot point here can move in half a 1 cm step.
constexpr double kPadding = 0.01;

/// The two-link arm (1.0 m + 0.5 m) with a box where link2 sweeps at q1 = 0: going from
/// q1 = -0.8 to q1 = 0.8 with the arm stretched hits it, folding the elbow avoids it.
struct ArmScene {
  CollisionWorld world{kPadding};  ///< for planning
  CollisionWorld exact;            ///< for checking
  int robot = -1;
  int box = -1;
  ArmScene() {
    for (CollisionWorld* w : {&world, &exact}) {
      robot =
          w->add_robot("arm", RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool"), Pose3::Identity());
      box = w->add_object("box", Shape::box({0.2, 0.2, 0.2}), at(1.3, 0, 0), false);
    }
  }
  MotionRequest request(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const {
    MotionRequest r;
    r.robot = robot;
    r.start = start;
    r.goals = {goal};
    r.obstacles = world.all_objects();
    r.lower = vec({-3.1, -3.1});
    r.upper = vec({3.1, 3.1});
    r.resolution = 0.01;
    r.deadline = Deadline::in(10.0);
    r.seed = 7;
    return r;
  }
};

void expect_path_valid(CollisionWorld& world, const MotionRequest& request, const JointPath& path) {
  ASSERT_GE(path.size(), 2u);
  const JointPath dense = densify(path, 0.005);
  for (std::size_t i = 0; i < dense.size(); ++i) {
    ASSERT_FALSE(world.robot_collides(request.robot, dense[i], request.obstacles, request.carried))
        << "configuration " << i << " of " << dense.size() << ": " << dense[i].transpose();
  }
  for (const auto& q : path)
    for (int i = 0; i < q.size(); ++i) {
      if (world.robot_model(request.robot).has_planar_base() && i == 2) continue;  // yaw is unbounded
      EXPECT_GE(q[i], request.lower[i] - 1e-9);
      EXPECT_LE(q[i], request.upper[i] + 1e-9);
    }
}

TEST(MotionPlanner, ArmAroundABox) {
  ArmScene scene;
  const MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({0.8, 0.0}));
  // The straight joint-space segment is blocked in the middle.
  ASSERT_TRUE(scene.world.robot_collides(scene.robot, vec({0.0, 0.0}), request.obstacles));
  const MotionResult result = plan_motion(scene.world, request);
  ASSERT_EQ(result.status, Status::kSolved);
  EXPECT_TRUE(result.solved());
  EXPECT_EQ(result.goal_index, 0);
  EXPECT_EQ(result.path.front(), request.start);
  EXPECT_EQ(result.path.back(), request.goals[0]);
  EXPECT_GE(result.path.size(), 3u);  // not the straight segment
  expect_path_valid(scene.exact, request, result.path);
  EXPECT_TRUE(configuration_valid(scene.world, request, result.path[1]));
}

TEST(MotionPlanner, OpenSpaceIsTheStraightSegment) {
  ArmScene scene;
  const MotionRequest request = scene.request(vec({1.0, 0.5}), vec({2.0, -0.5}));
  const MotionResult result = plan_motion(scene.world, request);
  ASSERT_EQ(result.status, Status::kSolved);
  ASSERT_EQ(result.path.size(), 2u);
  EXPECT_EQ(result.path[0], request.start);
  EXPECT_EQ(result.path[1], request.goals[0]);
}

TEST(MotionPlanner, PicksAReachableGoalAmongSeveral) {
  ArmScene scene;
  MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({0.0, 0.0}));  // goal 0 is in collision
  request.goals.push_back(vec({0.8, 0.0}));
  const MotionResult result = plan_motion(scene.world, request);
  ASSERT_EQ(result.status, Status::kSolved);
  EXPECT_EQ(result.goal_index, 1);
  EXPECT_EQ(result.path.back(), request.goals[1]);
  expect_path_valid(scene.exact, request, result.path);
}

TEST(MotionPlanner, StartInCollision) {
  ArmScene scene;
  const MotionRequest request = scene.request(vec({0.0, 0.0}), vec({0.8, 0.0}));
  const MotionResult result = plan_motion(scene.world, request);
  EXPECT_EQ(result.status, Status::kStartInCollision);
  EXPECT_FALSE(result.solved());
  EXPECT_TRUE(result.path.empty());
}

TEST(MotionPlanner, AllGoalsInCollision) {
  ArmScene scene;
  MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({0.0, 0.0}));
  request.goals.push_back(vec({0.05, -0.1}));
  request.goals.push_back(vec({-0.05, 0.2}));
  for (const auto& g : request.goals) ASSERT_FALSE(configuration_valid(scene.world, request, g));
  const MotionResult result = plan_motion(scene.world, request);
  EXPECT_EQ(result.status, Status::kNoValidGoal);
  EXPECT_TRUE(result.path.empty());
  request.goals.clear();
  EXPECT_EQ(plan_motion(scene.world, request).status, Status::kNoValidGoal);
}

TEST(MotionPlanner, ObstacleSetIsHonoured) {
  ArmScene scene;
  MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({0.8, 0.0}));
  request.obstacles = scene.world.no_objects();  // the box does not count: straight through
  const MotionResult result = plan_motion(scene.world, request);
  ASSERT_EQ(result.status, Status::kSolved);
  EXPECT_EQ(result.path.size(), 2u);
}

TEST(MotionPlanner, UnreachableGoalEndsWithNoPathBeforeTheDeadline) {
  // A wall along +x from 0.15 m: link1 can never pass q1 = 0, and the bounds stop it going
  // round through +-pi, so q1 = 0.5 and q1 = -0.5 are in different components.
  CollisionWorld world;
  const int robot =
      world.add_robot("arm", RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool"), Pose3::Identity());
  world.add_object("wall", Shape::box({1.6, 0.04, 0.3}), at(0.95, 0, 0), false);
  MotionRequest request;
  request.robot = robot;
  request.start = vec({0.5, 0.0});
  request.goals = {vec({-0.5, 0.0})};
  request.obstacles = world.all_objects();
  request.lower = vec({-3.1, -3.1});
  request.upper = vec({3.1, 3.1});
  ASSERT_TRUE(configuration_valid(world, request, request.start));
  ASSERT_TRUE(configuration_valid(world, request, request.goals[0]));
  for (double q2 : {-3.0, -1.5, 0.0, 1.5, 3.0}) ASSERT_FALSE(configuration_valid(world, request, vec({0.0, q2})));
  const auto t0 = std::chrono::steady_clock::now();
  request.deadline = Deadline::in(0.5);
  const MotionResult result = plan_motion(world, request);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(result.status, Status::kNoPath);
  EXPECT_TRUE(result.path.empty());
  EXPECT_LT(elapsed, 1.5);
  EXPECT_GT(elapsed, 0.3);  // it did search until (about) the deadline
}

TEST(MotionPlanner, CancelledDeadlineStopsTheSearch) {
  CollisionWorld world;
  const int robot =
      world.add_robot("arm", RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool"), Pose3::Identity());
  world.add_object("wall", Shape::box({1.6, 0.04, 0.3}), at(0.95, 0, 0), false);
  MotionRequest request;
  request.robot = robot;
  request.start = vec({0.5, 0.0});
  request.goals = {vec({-0.5, 0.0})};
  request.obstacles = world.all_objects();
  request.lower = vec({-3.1, -3.1});
  request.upper = vec({3.1, 3.1});
  CancelToken token;
  token.cancel();
  request.deadline = Deadline::in(30.0, token);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(plan_motion(world, request).status, Status::kNoPath);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(MotionPlanner, SameSeedGivesTheSamePath) {
  ArmScene scene;
  const MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({0.8, 0.0}));
  const MotionResult a = plan_motion(scene.world, request);
  CollisionWorld copy = scene.world;
  const MotionResult b = plan_motion(copy, request);
  const MotionResult c = plan_motion(scene.world, request);
  ASSERT_TRUE(a.solved());
  ASSERT_TRUE(b.solved());
  ASSERT_TRUE(c.solved());
  ASSERT_EQ(a.path.size(), b.path.size());
  ASSERT_EQ(a.path.size(), c.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i], b.path[i]) << "waypoint " << i;
    EXPECT_EQ(a.path[i], c.path[i]) << "waypoint " << i;
  }
  // Without simplification too.
  MotionRequest raw = request;
  raw.simplify = false;
  const MotionResult d = plan_motion(scene.world, raw), e = plan_motion(scene.world, raw);
  ASSERT_TRUE(d.solved());
  ASSERT_EQ(d.path.size(), e.path.size());
  for (std::size_t i = 0; i < d.path.size(); ++i) EXPECT_EQ(d.path[i], e.path[i]);
  expect_path_valid(scene.exact, raw, d.path);
}

TEST(MotionPlanner, StaticRobotsAreObstacles) {
  ArmScene scene;
  // A second arm whose stretched links lie where the first arm's goal is.
  const int other = scene.world.add_robot("other", RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool"),
                                          at(0.0, 2.0, 0.0, -kPi / 2));
  MotionRequest request = scene.request(vec({-0.8, 0.0}), vec({kPi / 2, 0.0}));
  request.obstacles = scene.world.no_objects();
  EXPECT_EQ(plan_motion(scene.world, request).status, Status::kSolved);
  request.static_robots = {{other, vec({0.0, 0.0})}};
  EXPECT_FALSE(configuration_valid(scene.world, request, request.goals[0]));
  EXPECT_EQ(plan_motion(scene.world, request).status, Status::kNoValidGoal);
  request.static_robots = {{other, vec({kPi / 2, 0.0})}};  // swung away
  EXPECT_EQ(plan_motion(scene.world, request).status, Status::kSolved);
}

// ---- planar base ------------------------------------------------------------------------

/// A 0.4 x 0.3 m box robot on a planar joint.
std::string cart_xml() {
  return "<robot name='cart'><link name='odom'/>" + test::box_link("body", "0.4 0.3 0.2", "0 0 0.1") +
         "<link name='tool'/><joint name='drive' type='planar'><parent link='odom'/><child link='body'/>"
         "<axis xyz='0 0 1'/></joint>" +
         test::fixed("tf", "body", "tool", "0.2 0 0.2") + "</robot>";
}

/// A query of the cart in a 5 x 5 m square around the origin.
MotionRequest planar_request(const CollisionWorld& world, int robot, const Eigen::VectorXd& start,
                             const Eigen::VectorXd& goal) {
  MotionRequest r;
  r.robot = robot;
  r.start = start;
  r.goals = {goal};
  r.obstacles = world.all_objects();
  r.lower = vec({-2.5, -2.5, -kPi});
  r.upper = vec({2.5, 2.5, kPi});
  r.resolution = 0.01;
  r.deadline = Deadline::in(10.0);
  r.seed = 3;
  return r;
}

/// The cart; a wall at x = 0 with a gap at y in [0.5, 1.2].
struct BaseScene {
  CollisionWorld world{kPadding};  ///< for planning
  CollisionWorld exact;            ///< for checking
  int robot = -1;
  BaseScene() {
    build(world);
    build(exact);
  }
  void build(CollisionWorld& w) {
    robot = w.add_robot("cart", RobotModel::from_xml(cart_xml(), "cart.urdf", "tool"), Pose3::Identity());
    w.add_object("wall_low", Shape::box({0.2, 3.5, 0.5}), at(0, -1.25, 0.25), false);  // y in [-3, 0.5]
    w.add_object("wall_high", Shape::box({0.2, 1.8, 0.5}), at(0, 2.1, 0.25), false);   // y in [1.2, 3]
  }
  MotionRequest request(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const {
    return planar_request(world, robot, start, goal);
  }
};

void expect_planar_path(BaseScene& scene, const MotionRequest& request, const MotionResult& result) {
  ASSERT_EQ(result.status, Status::kSolved);
  expect_path_valid(scene.exact, request, result.path);
  EXPECT_EQ(result.path.front(), request.start);
  const Eigen::VectorXd& end = result.path.back();
  EXPECT_EQ(end.head<2>(), request.goals[0].head<2>());
  EXPECT_NEAR(std::remainder(end[2] - request.goals[0][2], 2 * kPi), 0.0, 1e-9);  // yaw modulo a turn
  // Consecutive waypoints never differ by more than half a turn in yaw: the path follows SE(2).
  for (std::size_t i = 1; i < result.path.size(); ++i)
    EXPECT_LE(std::abs(result.path[i][2] - result.path[i - 1][2]), kPi + 1e-9) << "waypoint " << i;
  // It goes through the gap.
  bool through_gap = false;
  for (const auto& q : densify(result.path, 0.005))
    if (std::abs(q[0]) < 0.01) through_gap = through_gap || (q[1] > 0.5 && q[1] < 1.2);
  EXPECT_TRUE(through_gap);
}

TEST(MotionPlanner, PlanarBaseThroughAGap) {
  BaseScene scene;
  const MotionRequest request = scene.request(vec({-1.5, 0.0, 0.0}), vec({1.5, 0.0, 0.5}));
  ASSERT_TRUE(scene.world.robot_model(scene.robot).has_planar_base());
  ASSERT_TRUE(configuration_valid(scene.world, request, request.start));
  ASSERT_FALSE(configuration_valid(scene.world, request, vec({0.0, 0.0, 0.0})));
  const MotionResult result = plan_motion(scene.world, request);
  expect_planar_path(scene, request, result);
  EXPECT_GE(result.path.size(), 3u);
}

TEST(MotionPlanner, PlanarBaseYawWrapsAcrossPi) {
  BaseScene scene;
  // Start and goal both face roughly -x: the short way between the yaws crosses +-pi.
  const MotionRequest request = scene.request(vec({-1.5, 0.0, 3.0}), vec({1.5, 0.0, -3.0}));
  expect_planar_path(scene, request, plan_motion(scene.world, request));
}

TEST(MotionPlanner, PlanarBaseStartYawOutsidePlusMinusPi) {
  // A start yaw left unwrapped by a previous motion (e.g. 4.0 = -2.28 + 2 pi).
  BaseScene scene;
  const MotionRequest request = scene.request(vec({-1.5, 0.0, 4.0}), vec({1.5, 0.0, 0.5}));
  expect_planar_path(scene, request, plan_motion(scene.world, request));
}

TEST(MotionPlanner, BridgeSamplingPlansValidPathsThroughAGapAndKeepsItsSeed) {
  BaseScene scene;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    MotionRequest request = scene.request(vec({-1.5, 0.0, 0.0}), vec({1.5, 0.0, 0.5}));
    request.seed = seed;
    request.bridge_samples = true;
    const MotionResult result = plan_motion(scene.world, request);
    expect_planar_path(scene, request, result);
    EXPECT_EQ(plan_motion(scene.world, request).path, result.path) << "seed " << seed;
  }
}

// Regression: OMPL's SO(2) range is [-pi, pi); a goal yaw of exactly pi (a grasp facing -x)
// was passed through unwrapped and tripped OMPL's bounds assertion, aborting the process.
TEST(RegressionSo2YawExactlyPi, GoalAndStartAtPi) {
  BaseScene scene;
  const double pi = 3.14159265358979311600;
  const MotionRequest request = scene.request(vec({-1.5, 0.0, pi}), vec({1.5, 0.0, pi}));
  expect_planar_path(scene, request, plan_motion(scene.world, request));
}

// ---- densify ----------------------------------------------------------------------------

TEST(Densify, StepPropertyAndWaypointsKept) {
  Rng rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    JointPath path;
    const int n = 2 + static_cast<int>(rng.index(5));
    for (int i = 0; i < n; ++i) path.push_back(vec({rng.uniform(-3, 3), rng.uniform(-1, 1), rng.uniform(-0.1, 0.1)}));
    const double step = rng.uniform(0.01, 0.3);
    const JointPath dense = densify(path, step);
    ASSERT_GE(dense.size(), path.size());
    EXPECT_EQ(dense.front(), path.front());
    EXPECT_EQ(dense.back(), path.back());
    std::size_t expected_size = 1;
    for (std::size_t i = 1; i < path.size(); ++i)
      expected_size += static_cast<std::size_t>(std::ceil((path[i] - path[i - 1]).cwiseAbs().maxCoeff() / step));
    EXPECT_EQ(dense.size(), expected_size);
    for (std::size_t i = 1; i < dense.size(); ++i)
      EXPECT_LE((dense[i] - dense[i - 1]).cwiseAbs().maxCoeff(), step + 1e-12) << "trial " << trial << " i " << i;
    // Every original waypoint appears, in order.
    std::size_t k = 0;
    for (const auto& q : dense)
      if (k < path.size() && (q - path[k]).cwiseAbs().maxCoeff() < 1e-12) ++k;
    EXPECT_EQ(k, path.size());
  }
}

TEST(Densify, InterpolatesLinearly) {
  const JointPath dense = densify({vec({0.0, 0.0}), vec({1.0, -0.5})}, 0.25);
  ASSERT_EQ(dense.size(), 5u);
  for (int k = 0; k <= 4; ++k) EXPECT_LT((dense[k] - vec({0.25 * k, -0.125 * k})).norm(), 1e-12);
}

TEST(Densify, DegenerateInputs) {
  EXPECT_TRUE(densify({}, 0.1).empty());
  const JointPath single = densify({vec({1.0, 2.0})}, 0.1);
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0], vec({1.0, 2.0}));
  const JointPath repeated = densify({vec({1.0}), vec({1.0})}, 0.1);
  ASSERT_EQ(repeated.size(), 2u);
  EXPECT_EQ(repeated[1], vec({1.0}));
}

/// The cart of BaseScene before a 0.2 m wall whose door is `door` wide (y centred on 0.1),
/// with a second wall beyond, so that straight lines and most yaws miss.
struct DoorScene {
  CollisionWorld world{kPadding};
  CollisionWorld exact;
  int robot = -1;
  explicit DoorScene(double door) {
    for (CollisionWorld* w : {&world, &exact}) {
      const std::string xml =
          "<robot name='cart'><link name='odom'/>" + test::box_link("body", "0.4 0.3 0.2", "0 0 0.1") +
          "<link name='tool'/><joint name='drive' type='planar'><parent link='odom'/><child link='body'/>"
          "<axis xyz='0 0 1'/></joint>" +
          test::fixed("tf", "body", "tool", "0.2 0 0.2") + "</robot>";
      robot = w->add_robot("cart", RobotModel::from_xml(xml, "cart.urdf", "tool"), Pose3::Identity());
      const double lo = 0.1 - 0.5 * door, hi = 0.1 + 0.5 * door;
      w->add_object("wall_south", Shape::box({0.2, lo + 2.5, 0.5}), at(0, 0.5 * (lo - 2.5), 0.25), false);
      w->add_object("wall_north", Shape::box({0.2, 2.5 - hi, 0.5}), at(0, 0.5 * (hi + 2.5), 0.25), false);
      w->add_object("screen", Shape::box({0.1, 1.6, 0.5}), at(1.0, 0.1, 0.25), false);  // hides the door from the goal
    }
  }
  MotionRequest request(std::uint64_t seed) const {
    MotionRequest r = planar_request(world, robot, vec({-1.5, -1.0, 1.2}), vec({1.8, 0.3, 2.0}));
    r.deadline = Deadline::in(30.0);
    r.check_budget = 20000;
    r.seed = seed;
    return r;
  }
};

// A door 2 cm wider than the cart (1 cm a side with the planner's 1 cm padding taken off, and
// the cart must face it within about 3 degrees): uniform samples rarely line up with it; the
// floor corridor's samples do, within the same budget.
TEST(MotionPlanner, FloorCorridorTakesAPlanarBaseThroughATightDoor) {
  DoorScene scene(0.34);
  int uniform = 0, guided = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    MotionRequest request = scene.request(seed);
    request.floor_corridor = false;
    if (plan_motion(scene.world, request).solved()) ++uniform;
    request.floor_corridor = true;
    const MotionResult result = plan_motion(scene.world, request);
    if (!result.solved()) continue;
    ++guided;
    expect_path_valid(scene.exact, request, result.path);
    EXPECT_EQ(plan_motion(scene.world, request).path, result.path) << "seed " << seed;
  }
  std::printf("tight door, 20000 checks: %d of 10 seeds uniformly, %d of 10 along the corridor\n", uniform, guided);
  EXPECT_GE(guided, 9);
  EXPECT_GT(guided, uniform);
}

}  // namespace
}  // namespace gtamp
