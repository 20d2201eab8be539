#pragma once
// A greedy skeleton for one horizon T, given to CBC as its first incumbent. With many robots
// CBC spends nearly all of a solve finding a first integer solution (strong branching from
// an LP bound far below the optimum); with one to start from, it only has to prove it.
#include <cstdint>
#include <vector>

#include "gtamp/solver/cmtg.hpp"

namespace gtamp::detail {

/// A step no skeleton reaches.
constexpr int kNeverStep = 1 << 20;

/// The earliest step of every action of `graph`: the least fixpoint of
///   step(a) = max(1, step(pick blocker) + 1, step(place blocker)),
///   step(M) = min over the actions a of M of step(a),
/// (constraints (11), (12)); kNeverStep for an action whose blockers can never move.
std::vector<int> earliest_steps(const Cmtg& graph);

/// For each action of `graph`, the 1-based time step that executes it (0: not selected), for
/// a skeleton of exactly `horizon` steps; empty when this attempt found none. `earliest` is
/// earliest_steps(graph). Attempt 0 is the plain greedy; others break ties at random from
/// `seed`. The result is only a candidate: the caller checks it against the MIP's rows.
std::vector<int> greedy_skeleton_steps(const Cmtg& graph, const std::vector<int>& earliest, int horizon,
                                       std::uint64_t seed, int attempt);

}  // namespace gtamp::detail
