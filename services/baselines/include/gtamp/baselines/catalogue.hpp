#pragma once
/// What the two baselines share (Sec. 5.1: "We provide both baseline planners with information
/// about the reachable regions of each robot"): the pick-and-place and handover actions that the
/// reachability predicates allow, without the occlusion predicates that build our CMTGs.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "gtamp/master/mcts.hpp"
#include "gtamp/solver/cmtg.hpp"

namespace gtamp {

/// Every partially grounded action <M, Re, R_pick, R_place, g_pick, g_place> of every movable
/// object that REACHABLEPICK, REACHABLEPLACE and ENABLEGOALHANDOVER allow: goal objects to
/// their goal region (handovers included), other objects within the region that holds them at
/// the start. Held as a CMTG with no block edges (OCCLUDES* are not given to the baselines).
struct ActionCatalogue {
  Cmtg graph;
  std::vector<std::vector<int>> by_object;  ///< scene object index -> its action indices
  const CmtgAction& action(int a) const { return graph.actions.at(static_cast<std::size_t>(a)); }
  const std::vector<int>& actions_of(int object) const { return by_object.at(static_cast<std::size_t>(object)); }
};

/// Builds the catalogue from a predicate table (its OCCLUDES* rows are ignored).
ActionCatalogue reachability_catalogue(const Scene& scene, const proto::PredicateTable& predicates);

/// Joint actions over `objects`: every non-empty set of catalogue actions on distinct objects of
/// `objects` in which every robot takes part in at most one action (a handover occupies both of
/// its robots). Each joint action lists action indices in the order of `objects`. Stops after
/// `limit` joint actions and sets `*truncated` (when given).
std::vector<std::vector<int>> joint_actions(const ActionCatalogue& catalogue, const std::vector<int>& objects,
                                            std::size_t limit, bool* truncated = nullptr);

/// Keeps the best validated plan of a baseline search and fills SearchResult the way the
/// MR-GTAMP search does (validated with validate_plan; fewest time steps, then fewest moved).
class ResultKeeper {
 public:
  ResultKeeper(const Scene& scene, const SearchOptions& options);
  /// Validates a complete sequence; true when valid (kept if it beats the best one).
  bool accept(const GroundedSequence& sequence);
  /// Reports progress (not an improvement).
  void tick();
  SearchResult& result() { return result_; }
  const SearchResult& result() const { return result_; }
  double elapsed() const;
  /// Finishes: when nothing was found, `tried` says what was tried, in the message, and the
  /// reason, unless one was set, comes from `exhausted` and the deadline.
  SearchResult finish(const std::string& planner, const std::string& tried);

 private:
  const Scene& scene_;
  const SearchOptions& options_;
  std::chrono::steady_clock::time_point start_;
  std::string last_rejection_;
  SearchResult result_;
};

}  // namespace gtamp
