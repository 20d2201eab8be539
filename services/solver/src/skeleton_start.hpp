#pragma once
// A greedy skeleton for one horizon T, given to CBC as its first incumbent. With many robots
// CBC spends nearly all of a solve finding a first integer solution (strong branching from
// an LP bound far below the optimum); with one to start from, it only has to prove it.
#include <cstdint>
#include <vector>

#include "gtamp/solver/cmtg.hpp"

namespace gtamp::detail {

/// For each action of `graph`, the 1-based time step that executes it (0: not selected), for
/// a skeleton of exactly `horizon` steps; empty when this attempt found none. Attempt 0 is
/// the plain greedy; others break ties at random from `seed`. The result is only a
/// candidate: the caller checks it against the MIP's rows.
std::vector<int> greedy_skeleton_steps(const Cmtg& graph, int horizon, std::uint64_t seed, int attempt);

}  // namespace gtamp::detail
