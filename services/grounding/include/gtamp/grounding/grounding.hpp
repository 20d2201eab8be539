#pragma once
/// Task-skeleton grounding by reverse search (Alg. 2): placements and trajectories for the
/// partially grounded actions of a skeleton, from its last time step to its first, using
/// the already grounded future as constraints.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "gtamp/manipulation/manipulator.hpp"
#include "gtamp/solver/skeleton_mip.hpp"

namespace gtamp {

/// <M, Re, R_pick, R_place, g_pick, g_place, P_place> with its event times in the step.
struct GroundedAction {
  int object = -1, region = -1, pick_robot = -1, place_robot = -1;
  std::string pick_grasp, place_grasp;
  int handover_point = -1;
  Pose3 place_pose = Pose3::Identity();
  double t_pick = 0, t_handover = 0, t_place = 0;
};

/// One robot's motion in a step: configurations at times (s from the step start).
struct TimedPath {
  std::vector<double> times;
  JointPath configs;
};

/// A grounded joint action: every robot starts and ends at home.
struct GroundedStep {
  std::vector<GroundedAction> actions;
  std::vector<TimedPath> motions;  ///< per robot; empty = waits at home
  SweptVolume volume;              ///< robots, carried objects and the placed objects
  std::vector<int> moved() const;
  double duration() const;
};

/// The robots' timed paths of one step, built phase after phase: one robot moves while
/// every other robot holds still, so robots never move at the same time. Both the reverse
/// grounding and Ap2's forward grounding build their steps with it.
class Timeline {
 public:
  explicit Timeline(const Scene& scene);
  /// Appends `robot`'s path from where it stands; each segment takes as long as its slowest
  /// joint needs at full velocity.
  void append(int robot, const JointPath& path);
  double now() const { return now_; }
  const Eigen::VectorXd& at(int robot) const { return current_.at(static_cast<std::size_t>(robot)); }
  /// Every other robot and where it stands now.
  std::vector<std::pair<int, Eigen::VectorXd>> others(int robot) const;
  std::vector<TimedPath> take() { return std::move(paths_); }

 private:
  const Scene* scene_;
  std::vector<Eigen::VectorXd> current_;
  std::vector<TimedPath> paths_;
  double now_ = 0.0;
};

/// S: grounded joint actions in time order.
using GroundedSequence = std::vector<GroundedStep>;

struct GroundingResult {
  enum class Outcome { kFailure, kPartial, kComplete };
  Outcome outcome = Outcome::kFailure;
  GroundedSequence sequence;      ///< S* (complete) or S' (partial); both include the future
  std::vector<int> to_relocate;   ///< M* for a partial result
  std::string reason;             ///< why it failed or stopped, for reports
  int steps_grounded = 0;
  int passes = 1;                 ///< reverse passes made over the skeleton
};

/// Reverse passes over a skeleton that `ground_skeleton` makes at most.
inline constexpr int kGroundingPasses = 16;

/// Grounds `skeleton` (actions of `graph`) in front of `future` (S_fut, grounded before).
/// When a pass has to relax a step for want of room (an action found no placement, or the
/// step's own placements stood in a later action's way), the skeleton is grounded again with
/// further samples: at most `max_passes` passes in all, and no more after three more passes
/// that all failed outright. The best result is returned: complete, else the partial leaving
/// the fewest objects to relocate. `max_passes` = 1 is Alg. 2 run once.
/// Deterministic for a seed and independent of machine load except through `deadline`.
GroundingResult ground_skeleton(const Scene& scene, const Cmtg& graph, const Skeleton& skeleton,
                                const GroundedSequence& future, std::uint64_t seed, const Deadline& deadline,
                                int max_passes = kGroundingPasses);

/// Objects moved anywhere in a sequence.
std::vector<int> objects_moved(const GroundedSequence& sequence);

/// The plan file of a grounded sequence.
proto::Plan to_plan(const Scene& scene, const GroundedSequence& sequence);

}  // namespace gtamp
