#pragma once
/// Motion planning with OMPL RRTConnect (a bidirectional RRT) and path simplification, in
/// joint space for arms and SE(2) (x R^n) for robots on a planar base.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "gtamp/collision/collision_world.hpp"
#include "gtamp/core/deadline.hpp"

namespace gtamp {

using JointPath = std::vector<Eigen::VectorXd>;

struct MotionRequest {
  int robot = 0;
  Eigen::VectorXd start;
  std::vector<Eigen::VectorXd> goals;  ///< reaching any one is a solution
  ObstacleSet obstacles;
  std::optional<Carried> carried;
  int grasp_target = -1;  ///< object only the gripper may touch (see CollisionWorld::robot_collides)
  /// Other robots standing still at the given configurations (obstacles too).
  std::vector<std::pair<int, Eigen::VectorXd>> static_robots;
  Eigen::VectorXd lower, upper;  ///< search bounds per coordinate (finite)
  double resolution = 0.01;      ///< largest coordinate step between checked states
  Deadline deadline = Deadline::in(1.0);
  /// Collision checks the search may spend (0 = no limit). Unlike the deadline, this bound
  /// makes the outcome independent of machine load: same seed, same answer.
  long check_budget = 0;
  std::uint64_t seed = 1;
  bool simplify = true;
  /// Half of the samples by the bridge test (narrow passages), else uniform samples only.
  bool bridge_samples = false;
  /// For a planar base: when a quarter of the budget has not solved the query, the rest goes
  /// into following a floor corridor of the robot's footprint to the goal (narrow doors).
  bool floor_corridor = true;
};

struct MotionResult {
  enum class Status { kSolved, kStartInCollision, kNoValidGoal, kNoPath };
  Status status = Status::kNoPath;
  JointPath path;       ///< start .. goal, sparse waypoints; angles unwrapped along the path
  int goal_index = -1;  ///< which goal was reached
  long checks = 0;      ///< collision checks the search spent against the budget
  bool solved() const { return status == Status::kSolved; }
};

/// Plans a collision-free path; never throws for an unsolvable query.
MotionResult plan_motion(CollisionWorld& world, const MotionRequest& request);

/// True when the request's validity (obstacles, carried object, static robots, self
/// collision) holds at q.
bool configuration_valid(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& q);

/// The path with intermediate configurations inserted so that no coordinate changes by
/// more than `step` between neighbours (linear interpolation per coordinate).
JointPath densify(const JointPath& path, double step);

}  // namespace gtamp
