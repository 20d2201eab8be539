// Ap1 (Sec. 5.1): ResolveSpatialConstraints (Stilman et al. 2007) extended to several robots by
// treating them as one composite robot.
//
// The search is RSC's depth-first reverse search. A node holds the grounded future S (time
// order) and the set P of objects that must still be moved before it: goal objects not moved
// yet and every unmoved object that S runs through or is placed on. Its children are all joint
// actions of the composite robot over P (every combination of single-robot actions and
// handovers on distinct objects, each robot in at most one), in a seeded random order. A child
// is grounded as a one-step skeleton in front of S by the shared reverse-search grounding
// (placements avoid everything S occupies; if no motion avoids the unmoved objects, one may run
// through them and those objects join P, as RSC plans through an obstacle and then clears it).
// The first child that grounds is descended into; a child whose subtree fails is backtracked.
//
// Differences from our planner that the paper names: no occlusion predicates and no MIP, so no
// pruning of infeasible task plans and no preference for short plans or few moved objects.
// Choices where the paper is silent:
// - Forward check: before descending, each object of P is grounded alone (its actions in the
//   node's order, until one works). An object that no action moves alone cannot be moved in any
//   descendant either (constraints only tighten going back in time), so the node is a dead end.
//   These groundings are cached and reused as children.
// - A joint action is grounded up to kGroundingAttempts times with fresh samples before it
//   counts as failed. A grounded child whose node fails the forward check (its placements or
//   paths leave a pending object no way to move) is grounded again, up to as many times.
// - After the first plan (unless stop_at_first), the depth-first search goes on and skips
//   nodes that cannot end shorter than the best plan (branch and bound).
#include <algorithm>
#include <map>
#include <set>

#include "gtamp/baselines/baselines.hpp"
#include "gtamp/baselines/catalogue.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/solver/cmtg.hpp"

namespace gtamp {
namespace {

/// Joint actions enumerated per node at most (the composite action space grows as the product
/// of the per-robot choices).
constexpr std::size_t kMaxJointActions = 20000;
/// Groundings of one joint action, each with fresh samples, before it counts as failed (RSC
/// draws new placements and paths for an action before it backtracks).
constexpr int kGroundingAttempts = 3;

class Ap1 {
 public:
  Ap1(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options)
      : scene_(scene),
        options_(options),
        catalogue_(reachability_catalogue(scene, predicates)),
        keeper_(scene, options),
        world_(scene.make_world(scene.settings().collision_margin)),
        rng_(mix_seed(scene.settings().seed, 0xA1)) {}

  SearchResult run() {
    // Goal objects already in their goal region are no targets.
    const std::vector<int> goals = open_goal_objects(scene_);
    if (goals.empty()) {  // the goal holds at the start: the empty plan
      keeper_.accept(GroundedSequence{});
      return keeper_.finish("ap1", "the goal holds at the start, but the empty plan fails validation");
    }
    for (int g : goals)
      if (catalogue_.actions_of(g).empty()) {
        keeper_.result().exhausted = true;
        keeper_.result().no_plan_reason = proto::NO_PLAN_NO_SKELETON;
        return keeper_.finish("ap1",
                              "goal object " + scene_.objects()[g].name +
                                  " has no action: the reachability predicates show no way to pick and place it");
      }
    const bool complete = search(GroundedSequence{}, goals) != Outcome::kStopped;
    keeper_.result().exhausted = complete && !truncated_;
    return keeper_.finish(
        "ap1", std::to_string(keeper_.result().stats.iterations) + " nodes expanded, " +
                   std::to_string(keeper_.result().stats.skeletons_generated) + " joint actions enumerated" +
                   (truncated_ ? " (some nodes' joint actions cut at " + std::to_string(kMaxJointActions) + ")" : ""));
  }

 private:
  bool stop() const {
    const auto& r = keeper_.result();
    return options_.deadline.expired() || (r.found && options_.stop_at_first);
  }

  /// Objects that must move before `s`: unmoved goal objects and the unmoved movable objects
  /// that any step of `s` (robots, carried and placed objects) overlaps.
  std::vector<int> pending_before(const GroundedSequence& s) {
    std::set<int> moved;
    for (int o : objects_moved(s)) moved.insert(o);
    std::set<int> out;
    for (int o : open_goal_objects(scene_))
      if (!moved.count(o)) out.insert(o);
    ObstacleSet unmoved = world_.no_objects();
    bool any = false;
    for (int o : scene_.movable_objects())
      if (!moved.count(o)) unmoved.add(o), any = true;
    if (any) {
      SweptVolume v;
      for (const auto& step : s) v.append(step.volume);
      for (int o : v.objects_overlapping(world_, unmoved)) out.insert(o);
    }
    return {out.begin(), out.end()};
  }

  /// Grounds one joint action in front of `future`; nullopt when every attempt fails.
  std::optional<GroundedSequence> ground(const std::vector<int>& joint, const GroundedSequence& future) {
    for (int attempt = 0; attempt < kGroundingAttempts && !options_.deadline.expired(); ++attempt)
      if (auto g = ground_once(joint, future)) return g;
    return std::nullopt;
  }

  std::optional<GroundedSequence> ground_once(const std::vector<int>& joint, const GroundedSequence& future) {
    Skeleton sk;
    sk.steps.push_back(joint);
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t seed = mix_seed(scene_.settings().seed, 0xA1000000ULL + counter_++);
    // One reverse pass, as before the repeated passes of ours: Ap1 redraws a failed joint
    // action itself (kGroundingAttempts, and again at a dead end).
    GroundingResult g = ground_skeleton(scene_, catalogue_.graph, sk, future, seed, options_.deadline, 1);
    auto& st = keeper_.result().stats;
    st.grounding_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++st.groundings;
    keeper_.tick();
    if (g.outcome == GroundingResult::Outcome::kFailure || g.steps_grounded < 1) {
      ++st.grounding_failures;
      return std::nullopt;
    }
    if (g.outcome == GroundingResult::Outcome::kComplete)
      ++st.grounding_complete;
    else
      ++st.grounding_partial;
    return std::move(g.sequence);
  }

  enum class Outcome { kStopped, kDone, kDeadEnd };

  /// Depth-first search below (S, P): kStopped when it stopped early (deadline, first plan),
  /// kDeadEnd when the forward check found a pending object that cannot move at all.
  Outcome search(const GroundedSequence& s, const std::vector<int>& pending) {
    if (stop()) return Outcome::kStopped;
    auto& st = keeper_.result().stats;
    ++st.iterations;
    bool cut = false;
    auto children = joint_actions(catalogue_, pending, kMaxJointActions, &cut);
    truncated_ = truncated_ || cut;
    st.skeletons_generated += static_cast<int>(children.size());
    std::shuffle(children.begin(), children.end(), rng_.engine());

    std::map<std::vector<int>, std::optional<GroundedSequence>> cache;
    // Forward check: every pending object must be movable alone at this point.
    for (int o : pending) {
      bool movable = false;
      for (const auto& child : children) {
        if (child.size() != 1 || catalogue_.action(child[0]).object != o) continue;
        if (stop()) return Outcome::kStopped;
        auto g = ground(child, s);
        movable = g.has_value();
        cache.emplace(child, std::move(g));
        if (movable) break;
      }
      if (!movable) return Outcome::kDeadEnd;  // this subtree holds no plan
    }
    for (const auto& child : children) {
      auto it = cache.find(child);
      // A grounding whose placements or paths leave a pending object no way to move is drawn
      // again with fresh samples, up to kGroundingAttempts times (as RSC redraws an action).
      for (int draw = 0; draw < kGroundingAttempts; ++draw) {
        if (stop()) return Outcome::kStopped;
        std::optional<GroundedSequence> g = draw == 0 && it != cache.end() ? std::move(it->second) : ground(child, s);
        if (!g) break;
        const std::vector<int> next = pending_before(*g);
        const auto& r = keeper_.result();
        if (next.empty()) {
          keeper_.accept(*g);
          break;
        }
        // Branch and bound: a plan below needs at least one more step.
        if (r.found && static_cast<int>(g->size()) + 1 > r.time_steps) break;
        const Outcome below = search(*g, next);
        if (below == Outcome::kStopped) return Outcome::kStopped;
        if (below == Outcome::kDone) break;
      }
    }
    return Outcome::kDone;
  }

  const Scene& scene_;
  const SearchOptions& options_;
  ActionCatalogue catalogue_;
  ResultKeeper keeper_;
  CollisionWorld world_;
  Rng rng_;
  std::uint64_t counter_ = 0;
  bool truncated_ = false;
};

}  // namespace

SearchResult plan_ap1(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options) {
  return Ap1(scene, predicates, options).run();
}

}  // namespace gtamp
