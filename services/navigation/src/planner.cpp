// The CBTAMP loop (Alg. 3): roadmap, waypoint abstraction, temporal task planning with
// region semaphores, Dijkstra motion, collision detection (Alg. 2), repeat.
#include "gtamp/navigation/planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "detail.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav {

namespace detail {

std::shared_ptr<spdlog::logger> logger() {
  static auto log = [] {
    auto l = spdlog::get("navigation");
    return l ? l : spdlog::default_logger()->clone("navigation");
  }();
  return log;
}

}  // namespace detail

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

// ---------------------------------------------------------------- Alg. 3 ----------------

NavigationResult plan_navigation(const proto::NavigationProblem& problem, const NavigationOptions& options) {
  using namespace detail;
  const auto t_start = Clock::now();
  check_problem(problem, problem.name());
  NavigationResult result;
  std::vector<std::string> notes;
  double best_makespan = kInf, best_soc = kInf;
  // When both variants stall (the same conflict comes back with no new region), the loop is
  // restarted on a fresh roadmap (another draw of Alg. 1), at most `restarts` times.
  for (int attempt = 0; attempt <= options.restarts && !result.found; ++attempt) {
  if (options.deadline.expired()) {
    notes.push_back(attempt == 0 ? std::string("deadline or cancelled") : "deadline before restart " + std::to_string(attempt));
    break;
  }
  NavigationOptions attempt_options = options;
  attempt_options.seed = attempt == 0 ? options.seed : mix_seed(options.seed, 0x7265 + static_cast<std::uint64_t>(attempt));
  Setup setup = make_setup(problem, attempt_options);
  {
    const auto t0 = Clock::now();
    const bool ok = build_roadmap(setup, attempt_options);
    result.timings.roadmap += since(t0);
    result.roadmap_nodes = static_cast<int>(setup.roadmap.nodes.size());
    if (!ok) {
      result.message = options.deadline.expired()
                           ? "the time budget ran out (or the problem was cancelled) while building the roadmap of " +
                                 std::to_string(problem.environment().num_samples()) + " samples"
                           : "the roadmap does not connect every start and goal (resampled up to 6 times)";
      result.timings.total = since(t_start);
      return result;
    }
  }
  Rng region_rng(mix_seed(attempt_options.seed, 0x636f6c));
  for (const bool late : {false, true}) {
    if ((late && !options.late_release) || (!late && !options.early_release)) continue;
    // One run of Alg. 3 for this variant; `made` (if not null) tells whether lanes were built.
    auto run = [&](Rng& rng, int max_lanes, bool* made) {
      const std::string variant = std::string(late ? "late" : "early") + (attempt > 0 ? " (roadmap " + std::to_string(attempt + 1) + ")" : "") +
                                (max_lanes < 2 && options.max_lanes >= 2 ? ", without lanes" : "");
      // Lanes add roadmap nodes: each variant starts from the roadmap of Alg. 1.
      Setup vs = setup;
      std::vector<RegionNodes> regions;
      std::vector<Decision> previous;
      bool done = false;
      for (int it = 0; it < options.max_iterations && !done; ++it) {
        if (options.deadline.expired()) {
          notes.push_back(variant + ": deadline");
          break;
        }
        auto t0 = Clock::now();
        const Abstraction abs = finish_abstraction(vs, build_abstraction(vs, regions));
        const Simulator sim{vs, abs, late};
        const TaskPlan tp = solve_tasks(sim, options.task_node_limit, options.deadline, &previous);
        previous = tp.decisions;
        result.timings.task_planning += since(t0);
        ++result.iterations;
        if (!tp.found) {
          notes.push_back(variant + ": no task plan in iteration " + std::to_string(it + 1));
          break;
        }
        t0 = Clock::now();
        Motion motion = build_motion(sim, tp);
        result.timings.motion += since(t0);
        t0 = Clock::now();
        const auto conflicts = detect_conflicts(problem, motion.plan, options.safety_margin);
        if (options.progress) options.progress(variant, it + 1, motion.plan.makespan(), static_cast<int>(conflicts.size()));
        if (logger()->should_log(spdlog::level::debug)) {
          std::string sizes;
          for (const auto& reg : regions)
            sizes += " " + std::to_string(reg.nodes.size()) + (reg.narrow ? "n" : "w") +
                     (reg.lanes.empty() ? "" : "/" + std::to_string(reg.lanes.size()) + " lanes");
          logger()->debug("{} iteration {}: makespan {:.3f}, {} conflicts, {} regions (samples:{}), {} B&B nodes{}", variant,
                          it + 1, motion.plan.makespan(), conflicts.size(), regions.size(), sizes, tp.nodes,
                          tp.optimal ? " (exact)" : "");
        }
        for (const auto& c : conflicts) {
          const Vec2 pa = position_at(motion.plan.trajectories(c.a), c.t_min), pb = position_at(motion.plan.trajectories(c.b), c.t_min);
          logger()->debug("  conflict {}-{} over [{:.2f}, {:.2f}], closest {:.3f} m at t={:.2f} ({:.2f},{:.2f}) / ({:.2f},{:.2f})",
                          c.a, c.b, c.t0, c.t1, c.distance, c.t_min, pa.x, pa.y, pb.x, pb.y);
        }
        if (logger()->should_log(spdlog::level::trace)) logger()->trace("plan:\n{}", listing(motion.plan));
        if (conflicts.empty()) {
          done = true;
          const double soc = motion.plan.sum_of_costs();
          if (motion.plan.makespan() < best_makespan - 1e-9 ||
              (motion.plan.makespan() < best_makespan + 1e-9 && soc < best_soc - 1e-9)) {
            best_makespan = motion.plan.makespan();
            best_soc = soc;
            fill_plan_extras(vs, abs, regions, motion.plan);
            motion.plan.set_domain_variant(late ? "late" : "early");
            motion.plan.set_iterations(it + 1);
            motion.plan.set_listing(listing(motion.plan));
            result.plan = std::move(motion.plan);
            result.found = true;
          }
        } else {
          // Alg. 2: classify, pick one (narrow first, at random), unify with earlier regions.
          std::vector<RegionNodes> cands;
          for (const auto& c : conflicts) cands.push_back(conflict_region(vs, motion.plan, c));
          std::vector<int> narrow, wide;
          for (int k = 0; k < static_cast<int>(cands.size()); ++k) (cands[k].narrow ? narrow : wide).push_back(k);
          // Narrow ones first, in random order, then the others; the paper takes one per
          // iteration, with many robots several (options.regions_per_iteration) save iterations.
          std::shuffle(narrow.begin(), narrow.end(), rng.engine());
          std::shuffle(wide.begin(), wide.end(), rng.engine());
          std::vector<int> order = narrow;
          order.insert(order.end(), wide.begin(), wide.end());
          const int per_iteration = options.regions_per_iteration > 0 ? options.regions_per_iteration
                                                                      : std::max(1, problem.robots_size() / 2);
          const auto before = regions.size();
          // Progress: more regions, more samples, or lanes given up (a laned region made one token).
          auto size = [&] {
            return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                                   [](std::size_t acc, const RegionNodes& r) { return acc + r.nodes.size(); });
          };
          auto lanes = [&] {
            return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                                   [](std::size_t acc, const RegionNodes& r) { return acc + r.lanes.size(); });
          };
          const std::size_t nodes_before = size(), lanes_before = lanes();
          for (int k = 0; k < per_iteration && k < static_cast<int>(order.size()); ++k) {
            RegionNodes cand = cands[order[k]];
            auto overlaps = [&](const RegionNodes& reg) {
              for (int v : reg.nodes)
                if (std::binary_search(cand.nodes.begin(), cand.nodes.end(), v)) return true;
              return false;
            };
            // A conflict on a laned region: the lanes did not keep the robots apart. The region
            // falls back to one token over its samples before the lanes (today's region), the
            // lane nodes leave the roadmap, no lanes are tried there again, and the conflict
            // (on the lanes' paths, which are gone) is dropped.
            bool on_lanes = false;
            for (auto& reg : regions) {
              if (reg.lanes.size() < 2 || !overlaps(reg)) continue;
              on_lanes = true;
              logger()->debug("  lanes of region {} failed (conflict {}-{} at t={:.2f}); back to one token", &reg - regions.data(),
                              conflicts[order[k]].a, conflicts[order[k]].b, conflicts[order[k]].t_min);
              std::vector<int> lane_nodes;
              for (const auto& lane : reg.lanes) lane_nodes.insert(lane_nodes.end(), lane.begin(), lane.end());
              for (int v : reg.nodes) vs.lane_failed[v] = 1;
              retire_nodes(vs, lane_nodes);
              reg.nodes = std::move(reg.base);
              reg.lanes.clear();
              reg.base.clear();
            }
            if (on_lanes) continue;
            // A wide region that overlaps no earlier one may get lanes.
            bool alone = true;
            for (const auto& reg : regions) alone = alone && !overlaps(reg);
            if (alone && max_lanes >= 2 && !cand.narrow &&
                add_lanes(vs, regions, motion.plan, conflicts[order[k]], max_lanes, cand)) {
              if (made) *made = true;
              logger()->debug("  {} lanes for the conflict {}-{} at t={:.2f}", cand.lanes.size(), conflicts[order[k]].a,
                              conflicts[order[k]].b, conflicts[order[k]].t_min);
            }
            unify(regions, std::move(cand));
          }
          if (regions.size() == before && size() == nodes_before && lanes() == lanes_before) {
            notes.push_back(variant + ": stalled (no new collision region) in iteration " + std::to_string(it + 1));
            result.timings.collision += since(t0);
            break;
          }
        }
        result.timings.collision += since(t0);
      }
      if (!done && (notes.empty() || notes.back().rfind(variant + ":", 0) != 0))
        notes.push_back(variant + ": iteration limit (" + std::to_string(options.max_iterations) +
                        ") reached with conflicts left");
    };
    // With lanes first; when it built any, the run without lanes (today's capacity-1 regions,
    // from the same random state) too, and the better plan wins: lanes never make a plan worse.
    // A run that built no lanes is the run without them, which is then skipped.
    Rng with_lanes = region_rng;
    bool made = false;
    run(with_lanes, options.max_lanes, &made);
    if (made)
      run(region_rng, 0, nullptr);
    else
      region_rng = with_lanes;
  }
  }
  if (!result.found) {
    result.message = "no conflict-free plan";
    for (const auto& n : notes) result.message += "; " + n;
  }
  result.timings.total = since(t_start);
  return result;
}

}  // namespace gtamp::nav
