#pragma once
/// A workspace guide for planar bases in narrow passages: the floor path of an upright
/// cylinder inscribed in the robot's footprint, kept to the middle of the free space.
#include <Eigen/Core>
#include <vector>

#include "gtamp/motion/motion_planner.hpp"

namespace gtamp::detail {

struct Corridor {
  std::vector<Eigen::Vector2d> points;  ///< planar x, y (the base joint's coordinates)
  std::vector<double> heading;          ///< direction of travel at each point, rad
  double cell = 0;                      ///< grid step the path was found on, m
  double radius = 0;                    ///< of the cylinder that was kept clear, m
  bool empty() const { return points.size() < 2; }
};

/// Grid A* in the base joint's x-y bounds from the start's to the goal's x-y. A cell is open
/// when an upright cylinder of 0.8 times the smallest reach of the robot's footprint from its
/// base origin, over the robot's height, collides with no obstacle of the request; cells with
/// room for a wider cylinder cost less, so the path keeps to the middle of a passage. Cells
/// within that radius of the start or goal are open (a robot may stand close to things).
/// In a narrow stretch (no room for the wider cylinders) the points are moved across the path
/// to the middle and, unless the stretch bends, laid on one line that also gives the heading
/// there and for a footprint's length before and after it. Empty when no such path exists.
/// `checks` counts the cylinder tests.
Corridor plan_corridor(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& goal, long& checks);

}  // namespace gtamp::detail
