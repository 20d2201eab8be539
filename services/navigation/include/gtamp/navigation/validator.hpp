#pragma once
/// Independent check of a navigation plan against its problem: it uses only the problem's
/// geometry and the plan's trajectories and tasks, none of the planner's data structures.
#include <string>
#include <vector>

#include "navigation.pb.h"

namespace gtamp::nav {

struct NavValidation {
  bool valid = false;
  std::vector<std::string> violations;
  double makespan = 0;        ///< s, recomputed from the tasks and trajectories
  double min_separation = 0;  ///< m, smallest (distance - sum of radii) over all pairs and times
};

/// Checks: every robot has a trajectory starting at its start with nondecreasing times and
/// speed <= its speed; no robot overlaps an obstacle or leaves the bounds; no two robots are
/// closer than the sum of their radii at any time (exact on the piecewise-linear paths);
/// every required service of every goal is done exactly once by robots that offer it, with
/// their costed duration (the mean of both for a double task), standing still inside the goal
/// region; one task per goal at a time; `order` respected. `tolerance` in m and s.
NavValidation validate_navigation_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& plan,
                                       double tolerance = 1e-6);

}  // namespace gtamp::nav
