#pragma once
/// The parts of Ap2 (Pan et al.'s multi-manipulator TAMP as used in Sec. 5.1): a task planner
/// over time-stepped joint actions that takes constraints learned from motion-planning failures,
/// and the forward grounding that learns them. plan_ap2 (baselines.hpp) runs them together.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gtamp/baselines/catalogue.hpp"
#include "gtamp/core/deadline.hpp"
#include "gtamp/grounding/grounding.hpp"
#include "gtamp/manipulation/manipulator.hpp"

namespace gtamp {

/// "`blocker` must be moved at an earlier time step than catalogue action `action`", learned
/// when the action's motion failed and succeeded only through `blocker`.
struct LearnedPrecedence {
  int action = -1;
  int blocker = -1;
  bool operator<(const LearnedPrecedence& o) const {
    return action != o.action ? action < o.action : blocker < o.blocker;
  }
  bool operator==(const LearnedPrecedence& o) const { return action == o.action && blocker == o.blocker; }
};

/// A task plan prefix that failed: for each of its first time steps, the catalogue actions of
/// the plan (`object_level` false: exactly those actions) or the objects they move
/// (`object_level` true: any actions on exactly those objects) at that step.
struct PrefixNogood {
  std::vector<std::vector<int>> steps;  ///< action indices, or object indices when object_level
  std::vector<char> object_level;       ///< per step
};

/// The task planner: bounded-horizon planning as a 0-1 program on CBC (the SMT-style encoding
/// of incremental constraint-based TAMP). Variables y[a][t]: catalogue action a at step t.
/// Rows: each object moved at most once, goal objects exactly once; each robot in at most one
/// action per step; no idle step; learned precedences; failed-prefix cuts. Task plans come in
/// order of time steps (T raised from 1), then of moved objects; every object may be moved, so
/// plans may include objects no action needs out of the way.
class Ap2TaskPlanner {
 public:
  /// `max_time_steps` bounds T (each step moves an object, so the movable count is enough).
  Ap2TaskPlanner(const ActionCatalogue& catalogue, std::vector<int> goal_objects, int max_time_steps);

  /// True when the constraint is new.
  bool add_precedence(const LearnedPrecedence& p);
  void add_nogood(PrefixNogood nogood);
  const std::vector<LearnedPrecedence>& precedences() const { return precedences_; }
  int nogoods() const { return static_cast<int>(nogoods_.size()); }

  /// The next task plan (catalogue actions per step); nullopt when no plan of at most
  /// max_time_steps satisfies the constraints (then exhausted()) or the deadline expired.
  std::optional<Skeleton> next(const Deadline& deadline);
  bool exhausted() const { return exhausted_; }
  /// The number of time steps of the task plans being returned (at most max_time_steps).
  int horizon() const { return std::min(horizon_, max_t_); }

 private:
  const ActionCatalogue& catalogue_;
  std::vector<int> goals_;
  int max_t_;
  int horizon_ = 1;
  bool exhausted_ = false;
  std::vector<LearnedPrecedence> precedences_;
  std::vector<PrefixNogood> nogoods_;
};

/// Forward grounding of one joint action in the world state held by `m` (objects moved by
/// earlier steps stand at their new poses): placements are sampled in the action's region free
/// of the current obstacles only, with no regard for later actions. On success the world holds
/// the new poses; on failure it is unchanged and `failed` (when given) is the index in `joint`
/// of the action that failed.
std::optional<GroundedStep> ground_forward(const Scene& scene, Manipulator& m, const ActionCatalogue& catalogue,
                                           const std::vector<int>& joint, const Deadline& deadline,
                                           int* failed = nullptr);

/// Learns from a failure of catalogue action `action` in the world state of `m`: plans it
/// again alone (up to 3 times, fresh samples each) with the movable objects not moved yet (`moved[o]` false) left out,
/// and returns those of them that the motion and the placed object run through, ascending. Empty when it fails even so
/// (the failure is not explained by objects that can still be moved) or when nothing unmoved is in the way. The world
/// is left unchanged.
std::vector<int> learn_blockers(const Scene& scene, Manipulator& m, const ActionCatalogue& catalogue, int action,
                                const std::vector<char>& moved, const Deadline& deadline);

}  // namespace gtamp
