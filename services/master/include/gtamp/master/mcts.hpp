#pragma once
/// The MR-GTAMP search (Sec. 4.2): an MCTS whose edges hold task skeletons from the MIP and
/// are evaluated by reverse-search grounding; anytime, with a deadline and cancellation.
#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "gtamp/grounding/grounding.hpp"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

struct SearchStats {
  int iterations = 0;
  int skeletons_generated = 0;
  int groundings = 0, grounding_failures = 0, grounding_partial = 0, grounding_complete = 0;
  int groundings_cut_short = 0;  ///< stopped at the end of their slice, to be tried again later
  int plans_rejected_by_validator = 0;
  double mip_seconds = 0, grounding_seconds = 0, validation_seconds = 0;
};

struct SearchResult {
  bool found = false;
  proto::Plan plan;  ///< the best validated plan (fewest time steps, then fewest moved)
  int time_steps = 0, moved_objects = 0;
  /// From `SearchOptions::started` (the start of planning, predicates included, where the
  /// caller sets it) to the first and to the best validated plan.
  double seconds_to_first = 0, seconds_to_best = 0;
  bool exhausted = false;  ///< every branch was tried (in the last round)
  int restarts = 0;        ///< rounds run again with new grounding seeds after every branch failed
  /// The root's shortest skeleton (time steps, then objects moved), 0 without one: what the
  /// task graph of the predicates allows at best, so a plan that matches it is optimal for
  /// the search (a plan assembled from partial groundings is normally longer).
  int root_skeleton_steps = 0, root_skeleton_moved = 0;
  SearchStats stats;  ///< totals over every round (they only grow while the search runs)
  /// Why nothing was found (NO_PLAN_REASON_NONE when a plan was); `message` explains it.
  proto::NoPlanReason no_plan_reason = proto::NO_PLAN_REASON_NONE;
  std::string message;  ///< a summary of what was tried when nothing was found
};

/// The reason of a search that ended without a plan: every branch tried (`exhausted`),
/// else cancelled or out of time, as `deadline` tells.
proto::NoPlanReason no_plan_reason(bool exhausted, const Deadline& deadline);

struct SearchOptions {
  Deadline deadline = Deadline::in(60);
  bool stop_at_first = false;  ///< return the first validated plan
  /// Groundings run at once by the in-process search (threads); 1 is fully deterministic.
  int grounding_threads = 1;
  /// When every branch failed and time is left, the search runs again with new grounding
  /// seeds, at most this many times (0: report "exhausted" at once).
  int max_restarts = 1000;
  /// The time one grounding may take before the search moves on and comes back to its edge
  /// later, with twice as long each time. 0: an eighth of the time left at the start, and at
  /// least 2 s.
  double grounding_slice_s = 0;
  /// When planning began (before the predicates): `seconds_to_first` and `seconds_to_best`
  /// count from it. Unset: from the call of `search_plan`.
  std::optional<std::chrono::steady_clock::time_point> started;
  /// Called for every improvement of the best plan and about once per iteration.
  std::function<void(const SearchResult& progress, bool improved)> progress;
};

class SearchBackend;

/// Runs the search for a scene whose predicate table is given, in this process.
SearchResult search_plan(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options);

/// Runs the search with skeletons and groundings from `backend`, keeping up to
/// `backend.capacity()` edges in flight (virtual loss: an edge being grounded counts as
/// visited with no reward until its result arrives). Throws what the backend throws.
SearchResult search_plan(const Scene& scene, SearchBackend& backend, const SearchOptions& options);

}  // namespace gtamp
