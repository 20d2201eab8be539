#pragma once
/// The independent plan validator: replays a plan at fine resolution on exact geometry and
/// checks the validity conditions of Sec. 3, with every robot at the same instants, and the
/// joint velocity and acceleration limits and the plan clock. It shares only the problem model, forward
/// kinematics and FCL geometry with the planner, none of its planning code.
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

struct Violation {
  int step = -1;      ///< 1-based time step, 0 for the end state
  double time = 0.0;  ///< s into the step
  std::string kind;   ///< short tag: "collision", "grasp", "moved-twice", "goal", "format", ...
  std::vector<std::string> robots;
  std::vector<std::string> objects;
  std::string message;
  /// "step 2 t=0.350s collision [robots R1 R2] [objects M3]: ..."
  std::string to_string() const;
};

struct ValidationReport {
  bool valid = false;
  std::vector<Violation> violations;  ///< the first one is the earliest found
  int steps = 0;
  int objects_moved = 0;
  int samples_checked = 0;
  bool timed = false;       ///< every trajectory gives velocities (acceleration limits checked)
  double duration_s = 0.0;  ///< execution time on the plan clock
};

struct ValidatorOptions {
  /// Largest change of any coordinate between replayed samples (rad or m).
  double resolution = 0.0025;
  double position_tolerance = 2e-3;  ///< m, for grasp and placement poses
  double rotation_tolerance = 2e-2;  ///< rad
  /// Relative slack on joint velocity and acceleration limits (URDF velocity, problem acceleration).
  double limit_tolerance = 1e-4;
  bool stop_at_first = true;
};

ValidationReport validate_plan(const Scene& scene, const proto::Plan& plan, const ValidatorOptions& options = {});

}  // namespace gtamp
