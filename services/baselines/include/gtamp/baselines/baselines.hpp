#pragma once
/// The two baselines of Sec. 5.1, built on the same predicates, grasps, actions and grounding
/// primitives as the MR-GTAMP search, with the same entry signature as `search_plan`.
#include "gtamp/master/mcts.hpp"

namespace gtamp {

/// Ap1: multi-robot ResolveSpatialConstraints; the robots as one composite robot whose actions
/// are all combinations of single-robot and collaborative actions; depth-first reverse search.
SearchResult plan_ap1(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options);

/// Ap2: Pan et al.'s multi-manipulator TAMP: task plans searched with constraints learned from
/// motion-planning failures (blockers first), forward placement search without future guidance.
SearchResult plan_ap2(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options);

}  // namespace gtamp
