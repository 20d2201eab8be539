#pragma once
/// Why the predicates leave a goal object no way to be moved, read from its collaborative
/// manipulation task graph before any MIP runs.
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

struct GoalDiagnosis {
  /// NO_PLAN_REASON_NONE when every goal object has a way to be moved; else
  /// NO_PLAN_GOAL_OUT_OF_REACH, NO_PLAN_NO_HANDOVER or NO_PLAN_BLOCKED_BY_IMMOVABLE.
  proto::NoPlanReason reason = proto::NO_PLAN_REASON_NONE;
  int object = -1;      ///< the first goal object (in `goals` order) that cannot be moved
  std::string message;  ///< names the object, the robots, the handover points, the blockers
};

/// For each object of `goals`, in order: builds its CMTG (Alg. 1) and asks whether some action
/// of it has blockers that can all be moved in turn (a relaxation of the MIP that ignores time
/// steps and robots, so a goal object it rejects has no task skeleton at all). The first goal
/// object rejected gets the cause: no robot reaches it at its pose or in its goal region; the
/// robots that pick it and those that place it share no handover point that works; or every
/// action is blocked by an object that no robot can move (no grasps for its class, out of reach,
/// no region to move it within, or blocked itself).
GoalDiagnosis diagnose_goals(const Scene& scene, const proto::PredicateTable& predicates,
                             const std::vector<int>& goals);

}  // namespace gtamp
