#pragma once
/// CBTAMP (Lee and Long): conflict-based multi-robot multi-goal navigation planning.
/// Alg. 1 roadmap, a built-in optimising temporal task planner with semaphores on collision
/// regions (early- and late-release variants), Dijkstra motion on the roadmap, Alg. 2
/// collision detection and the Alg. 3 loop. No DDS: a daemon calls plan_navigation().
#include <cstdint>
#include <functional>
#include <string>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "navigation.pb.h"

namespace gtamp::nav {

struct NavigationOptions {
  std::uint64_t seed = 1;   ///< roadmap sampling and region picks; same seed, same plan
  int max_iterations = 15;  ///< Alg. 3 iteration limit per domain variant (paper: 15)
  /// Stops the run (anytime: the best conflict-free plan so far is returned); its token
  /// cancels from another thread.
  Deadline deadline = Deadline::never();
  bool early_release = true;  ///< run the early-release domain variant
  bool late_release = true;   ///< run the late-release domain variant
  /// Branch-and-bound nodes per task-planning call (the search is exact below this).
  long task_node_limit = 20000;
  int neighbours = 10;                    ///< k of the PRM
  double sampling_distance_factor = 0.5;  ///< sd = factor * robot radius
  double casting_distance_factor = 6.0;   ///< cd = factor * robot radius
  double bridge_fraction = 0.5;           ///< share of bridge-test samples in the roadmap
  /// Fresh roadmaps tried when no variant ends conflict-free (stalled: a conflict that adds no
  /// new collision region, or the iteration limit).
  int restarts = 2;
  /// Roadmaps drawn (each an Alg. 1 draw of its own with both variants on it) even when the
  /// first already gives a conflict-free plan; the plan with the smallest makespan wins. One
  /// draw can leave a region or a detour that pushes the skilled robot off its work; the best of
  /// several evens out the makespan over seeds (docs/navigation.md, Measured): with 12, the
  /// largest makespan over 10 seeds is within 1.15x the median on 16 of 17 maps (3: 15).
  int min_roadmaps = 12;
  /// Roadmaps planned at once, each on a thread of its own; 0: the core count. The plan does
  /// not depend on it: the attempts are merged in the order of their seeds.
  int threads = 0;
  /// Conflicts turned into regions per iteration; 0: max(1, robots / 2). The paper takes one.
  int regions_per_iteration = 0;
  /// Alternatives per set of collision regions: 1 is the paper's loop (one conflict picked at
  /// random after another); more searches the region sets best first, each set expanded into
  /// this many children that take different conflicts first (planner.cpp, Attempt::run).
  int region_branching = 1;
  /// Once a set of regions gives a conflict-free plan, leave its regions out one at a time and
  /// keep a set without one whose plan is still conflict-free and shorter (regions without
  /// lanes only). On the same roadmaps the plan is never longer than the loop's own.
  bool leave_out_regions = true;
  /// Then plan once more on legs with their corners cut (straight on wherever the obstacles and
  /// the regions' samples allow, instead of zigzagging through the roadmap), and keep that plan
  /// when it is still conflict-free and shorter.
  bool cut_corners = true;
  /// Then once more with each region's gates where its crossing is shortest and the holding
  /// waypoints near their entries (on cut legs with `cut_corners`), kept on the same terms.
  bool short_crossings = true;
  double safety_margin = 0.02;  ///< m added to the sum of radii in conflict detection
  /// Lanes per wide collision region (its capacity): a head-on or following conflict in a
  /// region that is not narrow gets up to this many parallel lanes, one token each, 2 r + 0.1 m
  /// apart. 0 or 1: every region is one token (a mutex).
  int max_lanes = 2;
  /// Called after every task-planning iteration (variant, iteration, makespan, conflicts).
  std::function<void(const std::string&, int, double, int)> progress;
};

/// Wall time of each stage, s (summed over iterations and variants).
struct NavigationTimings {
  double roadmap = 0, task_planning = 0, motion = 0, collision = 0, total = 0;
};

struct NavigationResult {
  bool found = false;                                       ///< a conflict-free plan exists in `plan`
  proto::NoPlanReason reason = proto::NO_PLAN_REASON_NONE;  ///< why not, when !found
  std::string message;                                      ///< the explanation, when !found
  proto::NavigationPlan plan;                               ///< best (smallest makespan) conflict-free plan
  NavigationTimings timings;
  int iterations = 0;  ///< task-planning calls made
  int roadmap_nodes = 0;
  /// The task search of the iteration that gave the plan: whether it finished (then its task
  /// plan is the best of its space: decisions in nondecreasing start time, on that
  /// iteration's abstraction), its makespan, and a lower bound on that space's best makespan.
  bool task_search_exact = false;
  double task_makespan = 0, task_bound = 0;
};

/// Plans `problem` (checked with check_problem; throws InputError when bad). Expected failures
/// (disconnected map, iteration limit, deadline) come back as found == false with a message.
NavigationResult plan_navigation(const proto::NavigationProblem& problem, const NavigationOptions& options);

}  // namespace gtamp::nav
