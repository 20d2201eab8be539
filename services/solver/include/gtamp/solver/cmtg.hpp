#pragma once
/// Collaborative manipulation task graphs (Alg. 1): object nodes, action nodes (partially
/// grounded pick-and-place actions, handovers for goal objects), action edges and
/// block-pick / block-place edges, built from the predicate table.
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

/// A partially grounded pick-and-place action <M, Re, R_pick, R_place, g_pick, g_place>.
/// The action edge is (object -> this action); the blockers are its block edges.
struct CmtgAction {
  int object = -1;  ///< scene object index
  int region = -1;  ///< scene region index
  int pick_robot = -1, place_robot = -1;
  std::string pick_grasp, place_grasp;
  int handover_point = -1;          ///< scene handover index, for handovers
  std::vector<int> pick_blockers;   ///< block-pick edges (scene object indices)
  std::vector<int> place_blockers;  ///< block-place edges (goal objects only)
  bool handover() const { return pick_robot != place_robot; }
};

struct Cmtg {
  std::vector<int> objects;  ///< object nodes, in insertion order
  std::vector<int> targets;  ///< M*: the objects that must be moved
  std::vector<CmtgAction> actions;
  int robot_count = 0;

  /// Indices of the actions that move `object`.
  std::vector<int> actions_of(int object) const;
  /// Graphviz DOT, styled like Fig. 4 of the paper.
  std::string to_dot(const Scene& scene) const;
};

/// True when goal object `object` stands in its goal region at its initial pose, by the
/// containment rule of the validator's goal check; false for an object the goal does not name.
bool goal_met_at_start(const Scene& scene, int object);

/// The goal objects not yet in their goal region at the start, in goal order: the M* of the
/// search's root. An object already in place is no target; it is moved only as a blocker.
std::vector<int> open_goal_objects(const Scene& scene);

/// Builds the CMTG for moving `targets` (M*) by adding each with Alg. 1, recursing into
/// blockers. Objects in `excluded` (moved by the already grounded sequence S') get no node
/// and no edge: the problem is monotone. They stand in place until S' runs, so an action
/// they block (pick or place) gets no node either. A non-goal object is relocated within the region
/// that holds it at the start (no handover); an object with no such region gets no action.
/// Throws InputError when a target or excluded index is not a movable object.
Cmtg build_cmtg(const Scene& scene, const proto::PredicateTable& predicates, const std::vector<int>& targets,
                const std::vector<int>& excluded = {});

}  // namespace gtamp
