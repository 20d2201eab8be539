#pragma once
/// Task-skeleton grounding by reverse search (Alg. 2): placements and trajectories for the
/// partially grounded actions of a skeleton, from its last time step to its first, using
/// the already grounded future as constraints.
#include <cstdint>
#include <optional>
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

/// One robot's motion in a step: configurations at times (s from the step start), and the
/// velocities there when the motion is timed under acceleration limits (then the robot
/// follows the cubic Hermite spline through them).
struct TimedPath {
  std::vector<double> times;
  JointPath configs;
  JointPath velocities;  ///< empty, or one per configuration
};

/// A grounded joint action: every robot starts and ends at home.
struct GroundedStep {
  std::vector<GroundedAction> actions;
  std::vector<TimedPath> motions;  ///< per robot; empty = waits at home
  SweptVolume volume;              ///< robots, carried objects and the placed objects
  std::vector<int> moved() const;
  double duration() const;
};

/// A pick-and-place as the timeline sees it: its events end phases (the pick the pick
/// robot's approach, the handover the place robot's approach, the place the placing
/// robot's last carrying phase).
struct TimelineAction {
  int object = -1, pick_robot = -1, place_robot = -1;
  Carried by_pick, by_place;
  Pose3 start_pose = Pose3::Identity(), place_pose = Pose3::Identity();
  int pick_phase = -1, handover_phase = -1, place_phase = -1;  ///< handover_phase -1: none
};

/// The timed motions of one step, and the event times of its actions in the order added.
struct StepTiming {
  std::vector<TimedPath> motions;  ///< per robot
  struct Events {
    double pick = 0, handover = 0, place = 0;
  };
  std::vector<Events> events;
};

/// The robots' motions of one step, recorded phase after phase as the grounding plans them:
/// one robot moves while every other stands where the earlier phases left it. schedule()
/// then times them under each robot's velocity and acceleration limits: one after another
/// (Execution SEQUENTIAL), or each phase as early as its robot, its handover partner and
/// the other robots' timed motions allow (CONCURRENT), checked in time. Both the reverse
/// grounding and Ap2's forward grounding build their steps with it.
class Timeline {
 public:
  struct Phase {
    int robot = -1;
    JointPath path;
    std::optional<Carried> carried;
    std::vector<int> after;         ///< phases that must have ended before this one starts
    std::vector<int> finish_after;  ///< phases that must have ended before this one ends
  };

  explicit Timeline(const Scene& scene);
  /// Records `robot`'s motion along `path` from where it stands, holding `carried`; returns
  /// the phase's index (-1 for an empty path).
  int append(int robot, const JointPath& path, const std::optional<Carried>& carried = std::nullopt,
             std::vector<int> after = {}, std::vector<int> finish_after = {});
  void add_action(const TimelineAction& action) { actions_.push_back(action); }
  const Eigen::VectorXd& at(int robot) const { return current_.at(static_cast<std::size_t>(robot)); }
  /// Every other robot and where it stands now.
  std::vector<std::pair<int, Eigen::VectorXd>> others(int robot) const;
  const std::vector<Phase>& phases() const { return phases_; }

  /// Times the phases. `world` is the planner's (padded) world with every object where it
  /// stands before the step, `obstacles` the objects that count during the step; object
  /// poses are restored before returning.
  StepTiming schedule(CollisionWorld& world, const ObstacleSet& obstacles) const;
  /// schedule(), written into the step: its motions and its actions' event times (the
  /// actions in the order added).
  void time_step(GroundedStep& step, CollisionWorld& world, const ObstacleSet& obstacles) const;

 private:
  const Scene* scene_;
  std::vector<Eigen::VectorXd> current_;
  std::vector<Phase> phases_;
  std::vector<TimelineAction> actions_;
};

/// S: grounded joint actions in time order.
using GroundedSequence = std::vector<GroundedStep>;

struct GroundingResult {
  enum class Outcome { kFailure, kPartial, kComplete };
  Outcome outcome = Outcome::kFailure;
  GroundedSequence sequence;     ///< S* (complete) or S' (partial); both include the future
  std::vector<int> to_relocate;  ///< M* for a partial result
  std::string reason;            ///< why it failed or stopped, for reports
  int steps_grounded = 0;
  int passes = 1;  ///< reverse passes made over the skeleton
  /// It failed because its deadline came first: with more time it may still succeed.
  bool cut_short = false;
};

/// Reverse passes over a skeleton that `ground_skeleton` makes at most.
inline constexpr int kGroundingPasses = 16;

/// Whether an action none of whose `drawn` placement candidates worked was short of room
/// (then another pass, with other samples of the later steps, may leave it some): it drew
/// none, or fewer than half of them failed because a motion query ran out of its budget
/// (`no_path`); those paths do not change with the later steps' samples.
bool short_of_room(int drawn, int no_path);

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
