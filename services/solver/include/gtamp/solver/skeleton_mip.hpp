#pragma once
/// Task skeletons from a CMTG by the mixed-integer program of Sec. 4.2.1, constraints
/// (1)-(12), solved with CBC for a growing time-step limit T, several skeletons per call
/// through no-good cuts.
#include <vector>

#include "gtamp/core/deadline.hpp"
#include "gtamp/solver/cmtg.hpp"

namespace gtamp {

/// A task skeleton: for each time step (0-based), the CMTG actions executed in it. Every
/// robot takes part in at most one action per step (a handover occupies both robots).
struct Skeleton {
  std::vector<std::vector<int>> steps;
  int moved_objects() const;
  int time_steps() const { return static_cast<int>(steps.size()); }
};

struct SkeletonOptions {
  int max_time_steps = 6;  ///< T is raised from 1 to this
  int max_skeletons = 5;   ///< distinct skeletons to collect over all T
  Deadline deadline = Deadline::never();
};

/// Skeletons in order of (time steps, moved objects); empty when none exists within the
/// limits. Never throws for an infeasible graph.
std::vector<Skeleton> solve_skeletons(const Cmtg& graph, const SkeletonOptions& options);

/// Checks a skeleton against the meaning of constraints (1)-(12) directly (not through the
/// MIP): returns an empty string when it is valid, else what is violated.
std::string check_skeleton(const Cmtg& graph, const Skeleton& skeleton);

}  // namespace gtamp
