#pragma once
/// Manipulation primitives shared by the predicate and grounding services: grasp
/// configurations by IK, placement sampling in regions, motion segments and their swept
/// volumes, all under the problem's motion mode.
#include <cstdint>
#include <optional>
#include <vector>

#include "gtamp/core/deadline.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/motion/motion_planner.hpp"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

/// Largest coordinate step (rad or m) between configurations checked by the planner, at
/// most; Manipulator::resolution() makes it smaller for long robots.
inline constexpr double kPlannerResolution = 0.01;
/// Clearance (m) between a placed object's bottom and its region's floor.
inline constexpr double kPlacementClearance = 0.002;

/// One thread's view of a scene: owns a collision world (robot links padded by the
/// scene's collision margin). Not thread-safe; make one per thread.
class Manipulator {
 public:
  Manipulator(const Scene& scene, std::uint64_t seed);

  const Scene& scene() const { return *scene_; }
  CollisionWorld& world() { return world_; }

  /// The object pose in the tool frame for a grasp (the inverse of tool_in_object).
  static Carried carried(int object, const GraspInfo& grasp);

  /// Configurations of `robot` whose tool realises `grasp` on `object` at `object_pose`
  /// and that are free of `obstacles` with the object in hand (the object itself never
  /// counts as an obstacle). `other_robots` at given configurations count as obstacles.
  /// `near` (when given) seeds the IK after home: a configuration whose tool is close to the
  /// target, such as the one holding the object before it is placed nearby.
  std::vector<Eigen::VectorXd> grasp_configurations(
      int robot, int object, const Pose3& object_pose, const GraspInfo& grasp, const ObstacleSet& obstacles,
      const std::vector<std::pair<int, Eigen::VectorXd>>& other_robots = {}, const Eigen::VectorXd* near = nullptr);

  /// A motion from `start` to one of `goals`. In CONFIGURATIONS mode no path is planned:
  /// the result is the two-point path to the first valid goal. `grasp_target` is the object
  /// being approached for a pick (or left after a place): only the gripper may touch it.
  MotionResult move(int robot, const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
                    const ObstacleSet& obstacles, const std::optional<Carried>& carried, const Deadline& deadline,
                    const std::vector<std::pair<int, Eigen::VectorXd>>& other_robots = {}, int grasp_target = -1);

  /// Up to `count` object poses inside `region` (random position and yaw, the object's
  /// initial roll and pitch, resting kPlacementClearance above the region floor) free of
  /// `obstacles` and outside `avoid` (may be null).
  std::vector<Pose3> sample_placements(int object, int region, const ObstacleSet& obstacles, int count,
                                       const SweptVolume* avoid, int attempts);

  /// Volume swept along `path` (densified at the planner resolution). In CONFIGURATIONS
  /// mode only the last configuration is swept, as only it is checked.
  SweptVolume sweep(int robot, const JointPath& path, const std::optional<Carried>& carried);

  /// The coordinate step for `robot`: small enough that no point of the robot or of a
  /// carried object (up to 0.6 m long) moves more than 1.5 collision margins between
  /// checked states, so the padding covers what lies between them.
  double resolution(int robot) const;

  Rng& rng() { return rng_; }

 private:
  /// Every robot at its home configuration: each step starts and ends there, so nothing may
  /// be placed where a robot stands at home.
  const SweptVolume& home_volume();

  const Scene* scene_;
  CollisionWorld world_;
  Rng rng_;
  std::optional<SweptVolume> home_volume_;
};

}  // namespace gtamp
