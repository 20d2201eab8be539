// Ap2 (Sec. 5.1): the multi-manipulator TAMP framework of Pan et al. (IROS 2021) as the paper
// uses it: a task planner that returns task plans of fewest time steps (simultaneous actions
// of several robots), a scheduler layer that tries other robot (and grasp) assignments for a
// step before the task planner is called again, and forward motion planning whose failures
// become constraints for the task planner: when an action fails and succeeds once the objects
// that can still be moved are left out, those objects must be moved before it ("blocking
// objects must be moved first"); any failure cuts the failed task-plan prefix. Placements are
// sampled forward, free of what stands there at that moment, with no guidance from later
// actions.
//
// Choices where the paper is silent:
// - A task plan whose refinement fails without teaching a new precedence is refined once more
//   with fresh samples before its prefix is cut.
// - The task planner orders plans by time steps, then by moved objects, so the first
//   validated plan is the best this search can return: the search stops there.
#include <algorithm>
#include <set>

#include "gtamp/baselines/ap2.hpp"
#include "gtamp/baselines/baselines.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/solver/cmtg.hpp"

namespace gtamp {
namespace {

/// Refinements of one task plan when nothing new was learned.
constexpr int kRefineAttempts = 2;
/// Robot/grasp assignments of one step the scheduler grounds at most (the plan's own first).
constexpr std::size_t kSchedulerAlternatives = 8;

class Ap2 {
 public:
  Ap2(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options)
      : scene_(scene),
        options_(options),
        catalogue_(reachability_catalogue(scene, predicates)),
        keeper_(scene, options) {}

  SearchResult run() {
    const std::vector<int> goals = open_goal_objects(scene_);  // goal objects not yet in place
    if (goals.empty()) {                                       // the goal holds at the start: the empty plan
      keeper_.accept(GroundedSequence{});
      return keeper_.finish("ap2", "the goal holds at the start, but the empty plan fails validation");
    }
    int movable = 0;
    for (int o : scene_.movable_objects()) movable += catalogue_.actions_of(o).empty() ? 0 : 1;
    Ap2TaskPlanner planner(catalogue_, goals, movable);
    auto& st = keeper_.result().stats;
    while (!options_.deadline.expired()) {
      const auto t0 = std::chrono::steady_clock::now();
      auto plan = planner.next(options_.deadline);
      st.mip_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!plan) {
        keeper_.result().exhausted = planner.exhausted();
        break;
      }
      ++st.iterations;
      ++st.skeletons_generated;
      refine(planner, *plan);
      keeper_.tick();
      if (keeper_.result().found) break;
    }
    return keeper_.finish(
        "ap2", std::to_string(st.skeletons_generated) + " task plans (up to " + std::to_string(planner.horizon()) +
                   " time steps), " + std::to_string(planner.precedences().size()) + " precedences learned from " +
                   "motion-planning failures, " + std::to_string(planner.nogoods()) + " failed prefixes cut");
  }

 private:
  /// The step's robot/grasp assignments the scheduler tries: the task plan's own, then the
  /// others over the same objects that break no learned precedence.
  std::vector<std::vector<int>> alternatives(const Ap2TaskPlanner& planner, const std::vector<int>& own,
                                             const std::vector<char>& moved, bool& all) const {
    std::vector<int> objects;
    for (int a : own) objects.push_back(catalogue_.action(a).object);
    std::vector<std::vector<int>> out{own};
    all = true;
    for (auto& joint : joint_actions(catalogue_, objects, 100000)) {
      if (joint.size() != objects.size() || joint == own) continue;
      bool allowed = true;
      for (const auto& p : planner.precedences())
        if (std::find(joint.begin(), joint.end(), p.action) != joint.end() &&
            !moved[static_cast<std::size_t>(p.blocker)])
          allowed = false;
      if (!allowed) continue;
      if (out.size() >= kSchedulerAlternatives) {
        all = false;
        break;
      }
      out.push_back(std::move(joint));
    }
    return out;
  }

  void refine(Ap2TaskPlanner& planner, const Skeleton& plan) {
    auto& st = keeper_.result().stats;
    for (int attempt = 0; attempt < kRefineAttempts; ++attempt) {
      const auto t0 = std::chrono::steady_clock::now();
      Manipulator m(scene_, mix_seed(scene_.settings().seed, 0xA2000000ULL + counter_++));
      std::vector<char> moved(scene_.objects().size(), 0);
      GroundedSequence sequence;
      std::vector<std::vector<int>> executed;
      bool learned = false, all_tried = true;
      int failed_step = -1;
      for (int t = 0; t < plan.time_steps(); ++t) {
        const auto alts = alternatives(planner, plan.steps[static_cast<std::size_t>(t)], moved, all_tried);
        bool ok = false;
        for (const auto& joint : alts) {
          if (options_.deadline.expired()) break;
          ++st.groundings;
          int failed = -1;
          auto step = ground_forward(scene_, m, catalogue_, joint, options_.deadline, &failed);
          if (step) {
            for (int o : step->moved()) moved[static_cast<std::size_t>(o)] = 1;
            sequence.push_back(std::move(*step));
            executed.push_back(joint);
            ok = true;
            break;
          }
          ++st.grounding_failures;
          if (failed < 0 || options_.deadline.expired()) continue;
          const int action = joint[static_cast<std::size_t>(failed)];
          for (int b : learn_blockers(scene_, m, catalogue_, action, moved, options_.deadline))
            learned = planner.add_precedence({action, b}) || learned;
        }
        if (!ok) {
          failed_step = t;
          break;
        }
      }
      st.grounding_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (options_.deadline.expired()) return;  // failures past the deadline teach nothing
      if (failed_step < 0) {
        ++st.grounding_complete;
        if (keeper_.accept(sequence)) return;
        planner.add_nogood({plan.steps, std::vector<char>(plan.steps.size(), 0)});  // rejected: never again
        return;
      }
      ++st.grounding_partial;
      if (!learned && attempt + 1 < kRefineAttempts) continue;
      // Cut the task plan's own prefix up to the failed step, and what was executed up to it
      // with the failed step's objects (any assignment of them, when every one was tried).
      const auto k = static_cast<std::size_t>(failed_step) + 1;
      planner.add_nogood({{plan.steps.begin(), plan.steps.begin() + static_cast<long>(k)}, std::vector<char>(k, 0)});
      if (all_tried) {
        PrefixNogood ng;
        ng.steps = executed;
        ng.object_level.assign(executed.size(), 0);
        std::vector<int> objects;
        for (int a : plan.steps[static_cast<std::size_t>(failed_step)]) objects.push_back(catalogue_.action(a).object);
        ng.steps.push_back(objects);
        ng.object_level.push_back(1);
        planner.add_nogood(std::move(ng));
      }
      return;
    }
  }

  const Scene& scene_;
  const SearchOptions& options_;
  ActionCatalogue catalogue_;
  ResultKeeper keeper_;
  std::uint64_t counter_ = 0;
};

}  // namespace

SearchResult plan_ap2(const Scene& scene, const proto::PredicateTable& predicates, const SearchOptions& options) {
  return Ap2(scene, predicates, options).run();
}

}  // namespace gtamp
