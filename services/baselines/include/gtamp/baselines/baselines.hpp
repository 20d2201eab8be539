#pragma once
/// The two baselines of Sec. 5.1, built on the same predicates, grasps, actions and grounding
/// primitives as the MR-GTAMP search, with the same entry signature as `search_plan`.
#include "gtamp/master/mcts.hpp"

namespace gtamp {

/// Ap1: multi-robot ResolveSpatialConstraints; the robots as one composite robot whose actions
/// are all combinations of single-robot and collaborative actions; depth-first reverse search.
/// Uses only the reachability predicates (no OCCLUDES*: it finds blockers by planning through
/// them). Anytime: without stop_at_first it goes on depth-first, skipping branches that cannot
/// end shorter than the best plan, until the tree is spent (`exhausted`) or the deadline.
SearchResult plan_ap1(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options);

/// Ap2: Pan et al.'s multi-manipulator TAMP: task plans searched with constraints learned from
/// motion-planning failures (blockers first), forward placement search without future guidance.
/// Uses only the reachability predicates. Its task plans come in order of time steps, then moved
/// objects, so it returns at its first validated plan whether or not stop_at_first is set;
/// `exhausted` when no task plan of at most one step per movable object is left.
SearchResult plan_ap2(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options);

}  // namespace gtamp
