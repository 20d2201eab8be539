// The CBTAMP loop (Alg. 3): roadmap, waypoint abstraction, temporal task planning with
// region semaphores, Dijkstra motion, collision detection (Alg. 2), repeat.
#include "gtamp/navigation/planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <numeric>
#include <set>
#include <thread>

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

using namespace detail;

std::size_t total_samples(const std::vector<RegionNodes>& regions) {
  return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                         [](std::size_t acc, const RegionNodes& r) { return acc + r.nodes.size(); });
}

std::size_t total_lanes(const std::vector<RegionNodes>& regions) {
  return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                         [](std::size_t acc, const RegionNodes& r) { return acc + r.lanes.size(); });
}

bool overlaps(const RegionNodes& reg, const RegionNodes& cand) {
  for (int v : reg.nodes)
    if (std::binary_search(cand.nodes.begin(), cand.nodes.end(), v)) return true;
  return false;
}

void log_iteration(const std::string& variant, int it, const proto::NavigationPlan& plan,
                   const std::vector<Conflict>& conflicts, const std::vector<RegionNodes>& regions,
                   const TaskPlan& tp) {
  if (logger()->should_log(spdlog::level::debug)) {
    std::string sizes;
    for (const auto& reg : regions)
      sizes += " " + std::to_string(reg.nodes.size()) + (reg.narrow ? "n" : "w") +
               (reg.lanes.empty() ? "" : "/" + std::to_string(reg.lanes.size()) + " lanes");
    logger()->debug("{} iteration {}: makespan {:.3f}, {} conflicts, {} regions (samples:{}), {} B&B nodes{}", variant,
                    it + 1, plan.makespan(), conflicts.size(), regions.size(), sizes, tp.nodes,
                    tp.optimal ? " (exact)" : "");
  }
  for (const auto& c : conflicts) {
    const Vec2 pa = position_at(plan.trajectories(c.a), c.t_min), pb = position_at(plan.trajectories(c.b), c.t_min);
    logger()->debug(
        "  conflict {}-{} over [{:.2f}, {:.2f}], closest {:.3f} m at t={:.2f} ({:.2f},{:.2f}) / ({:.2f},{:.2f})", c.a,
        c.b, c.t0, c.t1, c.distance, c.t_min, pa.x, pa.y, pb.x, pb.y);
  }
  if (logger()->should_log(spdlog::level::trace)) logger()->trace("plan:\n{}", listing(plan));
}

// Narrow ones first, in random order, then the others.
std::vector<int> conflict_order(const std::vector<RegionNodes>& cands, Rng& rng) {
  std::vector<int> narrow, wide;
  for (int k = 0; k < static_cast<int>(cands.size()); ++k) (cands[k].narrow ? narrow : wide).push_back(k);
  std::shuffle(narrow.begin(), narrow.end(), rng.engine());
  std::shuffle(wide.begin(), wide.end(), rng.engine());
  std::vector<int> order = narrow;
  order.insert(order.end(), wide.begin(), wide.end());
  return order;
}

// A conflict on a laned region: the lanes did not keep the robots apart. The region falls
// back to one token over its samples before the lanes, the lane nodes leave the roadmap, and
// no lanes are tried there again. True when `cand` touched a laned region.
bool drop_failed_lanes(Setup& vs, std::vector<RegionNodes>& regions, const RegionNodes& cand, const Conflict& c) {
  bool on_lanes = false;
  for (auto& reg : regions) {
    if (reg.lanes.size() < 2 || !overlaps(reg, cand)) continue;
    on_lanes = true;
    logger()->debug("  lanes of region {} failed (conflict {}-{} at t={:.2f}); back to one token",
                    &reg - regions.data(), c.a, c.b, c.t_min);
    std::vector<int> lane_nodes;
    for (const auto& lane : reg.lanes) lane_nodes.insert(lane_nodes.end(), lane.begin(), lane.end());
    for (int v : reg.nodes) vs.lane_failed[v] = 1;
    retire_nodes(vs, lane_nodes);
    reg.nodes = std::move(reg.base);
    reg.lanes.clear();
    reg.base.clear();
  }
  return on_lanes;
}

// One run of Alg. 3 for a domain variant, on its own copy of the roadmap (lanes add nodes).
struct Run {
  Run(std::string name, bool release_late, const Setup& setup, Rng region_rng, int lanes, bool* lanes_made)
      : variant(std::move(name)), late(release_late), vs(setup), rng(region_rng), max_lanes(lanes), made(lanes_made) {}
  std::string variant;
  bool late;
  Setup vs;
  Rng rng;
  int max_lanes;
  bool* made;  // set when lanes were built (may be null)
  std::vector<RegionNodes> regions;
  std::vector<Decision> previous;  // the last task plan, the next search's first incumbent
  AbstractionStyle style;          // the loop's, or a finishing one (build_abstraction)
};

// One iteration's outcome: the task plan's motion and its conflicts (found == false: no task plan).
struct Evaluation {
  bool found = false;
  proto::NavigationPlan plan;
  std::vector<Conflict> conflicts;
  bool task_exact = false;  // the task search's verdict on its plan
  double task_makespan = 0, task_bound = 0;
};

/// A set of regions by their samples, whatever their order.
using RegionSet = std::set<std::vector<int>>;
RegionSet region_set(const std::vector<RegionNodes>& regions) {
  RegionSet out;
  for (const auto& r : regions) out.insert(r.nodes);
  return out;
}

/// One roadmap (an Alg. 1 draw with its own seed) and both domain variants on it: the unit
/// that plan_navigation runs several of, side by side.
class Attempt {
 public:
  Attempt(const proto::NavigationProblem& problem, const NavigationOptions& options, int index)
      : problem_(problem), options_(options), index_(index) {}

  /// Runs the attempt; false when its roadmap fails (result().message says why).
  bool run() {
    if (options_.deadline.expired()) {
      notes_.push_back(index_ == 0 ? std::string("deadline or cancelled")
                                   : "deadline before roadmap " + std::to_string(index_ + 1));
      return true;
    }
    roadmap_ok_ = run_attempt(index_);
    return roadmap_ok_;
  }
  bool roadmap_failed() const { return !roadmap_ok_; }
  const NavigationResult& result() const { return result_; }
  NavigationResult& result() { return result_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  // One roadmap and both variants on it; false when the roadmap fails (result_.message says why).
  bool run_attempt(int attempt) {
    NavigationOptions attempt_options = options_;
    attempt_options.seed =
        attempt == 0 ? options_.seed : mix_seed(options_.seed, 0x7265 + static_cast<std::uint64_t>(attempt));
    Setup setup = make_setup(problem_, attempt_options);
    if (!roadmap(setup, attempt_options)) return false;
    Rng region_rng(mix_seed(attempt_options.seed, 0x636f6c));
    for (const bool late : {false, true}) {
      if ((late && !options_.late_release) || (!late && !options_.early_release)) continue;
      // With lanes first; when it built any, the run without lanes (today's capacity-1 regions,
      // from the same random state) too, and the better plan wins: lanes never make a plan worse.
      // A run that built no lanes is the run without them, which is then skipped.
      Rng with_lanes = region_rng;
      bool made = false;
      run(setup, late, attempt, with_lanes, options_.max_lanes, &made);
      if (made)
        run(setup, late, attempt, region_rng, 0, nullptr);
      else
        region_rng = with_lanes;
    }
    return true;
  }

  proto::NoPlanReason out_of_time() const {
    return options_.deadline.cancelled() ? proto::NO_PLAN_CANCELLED : proto::NO_PLAN_TIME_BUDGET;
  }

  bool roadmap(Setup& setup, const NavigationOptions& attempt_options) {
    const auto t0 = Clock::now();
    const bool ok = build_roadmap(setup, attempt_options);
    result_.timings.roadmap += since(t0);
    result_.roadmap_nodes = static_cast<int>(setup.roadmap.nodes.size());
    if (!ok && !result_.found) {
      result_.reason = options_.deadline.expired() ? out_of_time() : proto::NO_PLAN_ROADMAP_DISCONNECTED;
      result_.message = options_.deadline.expired()
                            ? "the time budget ran out (or the problem was cancelled) while building the roadmap of " +
                                  std::to_string(problem_.environment().num_samples()) + " samples"
                            : "the roadmap leaves " + setup.roadmap_gap +
                                  " apart (resampled up to 6 times with more samples): the free space between them is "
                                  "narrower than a robot or the samples miss it";
    }
    return ok;
  }

  // Alg. 3 for one variant. First the paper's loop: conflicts become regions, one random pick
  // after another, until a plan is conflict-free (at most max_iterations). With
  // region_branching = B > 1, every set of regions on the way also has B - 1 alternatives that
  // take another conflict first; while the iterations last (max_iterations x B in all), the
  // alternative whose parent has the smallest makespan is tried next and dived into as the loop
  // does. A set whose plan is no shorter than the best conflict-free one is left: adding regions
  // rarely shortens a plan (a heuristic cut, not a proof). The first dive is the paper's loop,
  // so the result is never worse than with B = 1.
  void run(const Setup& setup, bool late, int attempt, Rng& rng, int max_lanes, bool* made) {
    const std::string variant = std::string(late ? "late" : "early") +
                                (attempt > 0 ? " (roadmap " + std::to_string(attempt + 1) + ")" : "") +
                                (max_lanes < 2 && options_.max_lanes >= 2 ? ", without lanes" : "");
    const int branching = std::max(1, options_.region_branching);
    const int limit = options_.max_iterations * branching;
    // A set of regions with conflicts left, and the order in which its children pick them.
    struct Parent {
      std::unique_ptr<Run> run;
      Evaluation eval;
      std::vector<RegionNodes> cands;
      std::vector<int> order;
    };
    struct Alternative {
      double makespan;
      int id;
      std::shared_ptr<Parent> parent;
      int child;
    };
    const auto later = [](const Alternative& x, const Alternative& y) {
      return x.makespan > y.makespan + 1e-9 || (x.makespan > y.makespan - 1e-9 && x.id > y.id);
    };
    std::vector<Alternative> open;  // a heap, the smallest parent makespan on top
    std::set<RegionSet> evaluated;  // the region sets planned on so far
    int evaluations = 0;
    double solved = kInf;
    bool stalled = false, limited = false;
    // The child of `p` that takes conflict order[b] first; null when it adds no region.
    auto child_of = [&](Parent& p, int b) -> std::unique_ptr<Run> {
      auto child = std::make_unique<Run>(*p.run);
      if (b > 0) child->rng = Rng(mix_seed(p.run->rng.fork(), static_cast<std::uint64_t>(b)));
      std::vector<int> picks = p.order;
      std::rotate(picks.begin(), picks.begin() + b, picks.begin() + b + 1);
      if (add_regions(*child, p.eval.plan, p.eval.conflicts, p.cands, picks)) return child;
      stalled = true;
      return nullptr;
    };
    // Evaluates v, then keeps taking its first child until a plan is conflict-free, no region
    // is added, the plan is no shorter than the best one, or `depth` iterations are used.
    Rng* loop_rng = nullptr;
    auto dive = [&](std::unique_ptr<Run> v, int depth) {
      for (int d = 0; v && d < depth && evaluations < limit; ++d) {
        int id = evaluations++;
        evaluated.insert(region_set(v->regions));
        Evaluation e = evaluate(*v, id);
        if (!e.found) return;
        if (e.conflicts.empty()) {
          if (options_.leave_out_regions) leave_out_regions(*v, id, e, evaluated, evaluations, limit);
          try_finishing_styles(*v, id, e, evaluations, limit);
          solved = std::min(solved, e.plan.makespan());
          keep_if_better(*v, id, e);
          return;
        }
        if (e.plan.makespan() >= solved - 1e-9) return;
        auto p = std::make_shared<Parent>();
        for (const auto& c : e.conflicts) p->cands.push_back(conflict_region(v->vs, e.plan, c));
        p->order = conflict_order(p->cands, v->rng);
        if (loop_rng) *loop_rng = v->rng;
        p->eval = std::move(e);
        p->run = std::move(v);
        const int children = std::min(branching, static_cast<int>(p->order.size()));
        for (int b = 1; b < children; ++b) {
          open.push_back({p->eval.plan.makespan(), id, p, b});
          std::push_heap(open.begin(), open.end(), later);
        }
        v = child_of(*p, 0);
      }
      if (v) limited = true;  // stopped by `depth` or the limit with conflicts left
    };
    loop_rng = &rng;  // the paper's loop leaves the caller's random state where it stopped
    dive(std::make_unique<Run>(variant, late, setup, rng, max_lanes, made), options_.max_iterations);
    loop_rng = nullptr;
    while (!open.empty() && evaluations < limit && !options_.deadline.expired()) {
      std::pop_heap(open.begin(), open.end(), later);
      Alternative alt = std::move(open.back());
      open.pop_back();
      if (alt.makespan >= solved - 1e-9) break;
      // Lanes built here do not ask for a run without lanes (that run follows the paper's loop).
      auto v = child_of(*alt.parent, alt.child);
      if (v) v->made = nullptr;
      dive(std::move(v), options_.max_iterations);
    }
    if (solved < kInf) return;
    if (options_.deadline.expired())
      notes_.push_back(variant + ": deadline");
    else if (limited || evaluations >= limit)
      notes_.push_back(variant + ": iteration limit (" + std::to_string(options_.max_iterations) +
                       ") reached with conflicts left");
    else if (stalled)
      notes_.push_back(variant + ": stalled (no new collision region) after " + std::to_string(evaluations) +
                       " iterations");
  }

  // The regions of v's conflict-free plan `best`, left out one at a time: a region made early
  // in the loop can be needless once later ones keep the robots apart, and every region makes
  // robots wait for its token or go round it. A plan without one that is still conflict-free
  // and has a smaller makespan replaces `best` (v loses the region), and the rest are tried
  // again. Laned regions stay (their lanes are part of the roadmap), and a set planned on
  // before in this run (`evaluated`) is not planned on again. Counts its iterations in
  // `evaluations`.
  void leave_out_regions(Run& v, int& id, Evaluation& best, std::set<RegionSet>& evaluated, int& evaluations,
                         int limit) {
    for (bool improved = true; improved;) {
      improved = false;
      for (std::size_t r = 0; r < v.regions.size() && evaluations < limit && !options_.deadline.expired(); ++r) {
        if (v.regions[r].lanes.size() >= 2) continue;
        const auto at = v.regions.begin() + static_cast<std::ptrdiff_t>(r);
        RegionNodes left_out = std::move(*at);
        v.regions.erase(at);
        // A set planned on before (e.g. the one before the last region) is not planned again.
        if (evaluated.insert(region_set(v.regions)).second && replaces_best(v, id, best, evaluations)) {
          improved = true;
          break;
        }
        v.regions.insert(v.regions.begin() + static_cast<std::ptrdiff_t>(r), std::move(left_out));
      }
    }
  }

  // The finishing styles that are on, all together first; each alone only when that plan was
  // not kept (most often it is, and on the 4-6 robot maps every plan costs a task search).
  void try_finishing_styles(Run& v, int& id, Evaluation& best, int& evaluations, int limit) {
    const AbstractionStyle all{options_.cut_corners, options_.short_crossings};
    if (!all.cut_corners && !all.short_crossings) return;
    if (restyle(v, all, id, best, evaluations, limit) || !all.cut_corners || !all.short_crossings) return;
    restyle(v, {true, false}, id, best, evaluations, limit);
    restyle(v, {false, true}, id, best, evaluations, limit);
  }

  // v's conflict-free plan `best` planned again on the abstraction of `style`, kept when it is
  // still conflict-free and shorter. Only here, not in the loop: cut paths can meet where no
  // roadmap sample lies, and such a conflict adds no region (the loop stalls).
  bool restyle(Run& v, AbstractionStyle style, int& id, Evaluation& best, int& evaluations, int limit) {
    if (evaluations >= limit || options_.deadline.expired()) return false;
    const AbstractionStyle before = v.style;
    v.style = style;
    if (replaces_best(v, id, best, evaluations)) return true;
    v.style = before;
    return false;
  }

  // Plans on v as it stands; a conflict-free plan shorter than `best` replaces it (and `id`),
  // otherwise v's last task plan is put back. Counts the iteration in `evaluations`.
  bool replaces_best(Run& v, int& id, Evaluation& best, int& evaluations) {
    const std::vector<Decision> previous = v.previous;
    const int trial_id = evaluations++;
    Evaluation e = evaluate(v, trial_id);
    if (e.found && e.conflicts.empty() && e.plan.makespan() < best.plan.makespan() - 1e-9) {
      best = std::move(e);
      id = trial_id;
      return true;
    }
    v.previous = previous;
    return false;
  }

  // Abstraction, task plan, motion and collision detection on v's regions.
  Evaluation evaluate(Run& v, int it) {
    Evaluation e;
    auto t0 = Clock::now();
    const Abstraction abs = finish_abstraction(v.vs, build_abstraction(v.vs, v.regions, v.style));
    const Simulator sim{v.vs, abs, v.late};
    const TaskPlan tp = solve_tasks(sim, options_.task_node_limit, options_.deadline, &v.previous);
    v.previous = tp.decisions;
    result_.timings.task_planning += since(t0);
    ++result_.iterations;
    if (!tp.found) {
      notes_.push_back(v.variant + ": no task plan in iteration " + std::to_string(it + 1));
      return e;
    }
    t0 = Clock::now();
    Motion motion = build_motion(sim, tp);
    result_.timings.motion += since(t0);
    t0 = Clock::now();
    e.conflicts = detect_conflicts(problem_, motion.plan, options_.safety_margin);
    if (options_.progress)
      options_.progress(v.variant, it + 1, motion.plan.makespan(), static_cast<int>(e.conflicts.size()));
    log_iteration(v.variant, it, motion.plan, e.conflicts, v.regions, tp);
    result_.timings.collision += since(t0);
    if (e.conflicts.empty()) fill_plan_extras(v.vs, abs, v.regions, motion.plan);
    e.task_exact = tp.optimal;
    e.task_makespan = tp.makespan;
    e.task_bound = tp.bound;
    e.plan = std::move(motion.plan);
    e.found = true;
    return e;
  }

  void keep_if_better(const Run& v, int it, Evaluation& e) {
    proto::NavigationPlan& plan = e.plan;
    const double soc = plan.sum_of_costs();
    if (plan.makespan() < best_makespan_ - 1e-9 ||
        (plan.makespan() < best_makespan_ + 1e-9 && soc < best_soc_ - 1e-9)) {
      best_makespan_ = plan.makespan();
      best_soc_ = soc;
      plan.set_domain_variant(v.late ? "late" : "early");
      plan.set_iterations(it + 1);
      use_pddl_symbols(problem_, plan);
      plan.set_listing(listing(plan));
      result_.plan = std::move(plan);
      result_.found = true;
      result_.task_search_exact = e.task_exact;
      result_.task_makespan = e.task_makespan;
      result_.task_bound = e.task_bound;
    }
  }

  // Alg. 2: classify, pick (narrow first, at random), unify with earlier regions. The paper
  // takes one conflict per iteration; with many robots several (regions_per_iteration) save
  // iterations. False when nothing changed: no more regions, samples, or lanes given up.
  bool add_regions(Run& v, const proto::NavigationPlan& plan, const std::vector<Conflict>& conflicts,
                   const std::vector<RegionNodes>& cands, const std::vector<int>& order) {
    const int per_iteration =
        options_.regions_per_iteration > 0 ? options_.regions_per_iteration : std::max(1, problem_.robots_size() / 2);
    const auto before = v.regions.size();
    const std::size_t nodes_before = total_samples(v.regions), lanes_before = total_lanes(v.regions);
    for (int k = 0; k < per_iteration && k < static_cast<int>(order.size()); ++k)
      add_region(v, plan, conflicts[order[k]], cands[order[k]]);
    return !(v.regions.size() == before && total_samples(v.regions) == nodes_before &&
             total_lanes(v.regions) == lanes_before);
  }

  void add_region(Run& v, const proto::NavigationPlan& plan, const Conflict& c, RegionNodes cand) {
    // The conflict on lanes that are gone (their paths with them) is dropped.
    if (drop_failed_lanes(v.vs, v.regions, cand, c)) return;
    // A wide region that overlaps no earlier one may get lanes.
    bool alone = true;
    for (const auto& reg : v.regions) alone = alone && !overlaps(reg, cand);
    if (alone && v.max_lanes >= 2 && !cand.narrow && add_lanes(v.vs, v.regions, plan, c, v.max_lanes, cand)) {
      if (v.made) *v.made = true;
      logger()->debug("  {} lanes for the conflict {}-{} at t={:.2f}", cand.lanes.size(), c.a, c.b, c.t_min);
    }
    unify(v.regions, std::move(cand));
  }

  const proto::NavigationProblem& problem_;
  const NavigationOptions& options_;
  int index_;
  bool roadmap_ok_ = true;
  NavigationResult result_;
  std::vector<std::string> notes_;
  double best_makespan_ = kInf, best_soc_ = kInf;
};

/// True when plan `a` beats plan `b`: a smaller makespan, or the same and a smaller sum of costs.
bool better(const proto::NavigationPlan& a, const proto::NavigationPlan& b) {
  return a.makespan() < b.makespan() - 1e-9 ||
         (a.makespan() < b.makespan() + 1e-9 && a.sum_of_costs() < b.sum_of_costs() - 1e-9);
}

}  // namespace

NavigationResult plan_navigation(const proto::NavigationProblem& problem, const NavigationOptions& options) {
  const auto t_start = Clock::now();
  check_problem(problem, problem.name());
  NavigationResult result;
  result.message = unreachable_tasks(make_setup(problem, options));
  if (!result.message.empty()) {
    result.reason = proto::NO_PLAN_GOAL_CUT_OFF;
    result.timings.total = since(t_start);
    return result;
  }
  // The attempts share the options; progress reports from several threads take turns.
  std::mutex progress_mutex;
  NavigationOptions shared = options;
  if (options.progress)
    shared.progress = [&](const std::string& variant, int it, double makespan, int conflicts) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(variant, it, makespan, conflicts);
    };
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::unique_ptr<Attempt>> attempts;
  // Runs attempts [from, to), up to `threads` at once. An exception in one (bad input found
  // late, memory) is thrown here, after every thread has stopped, the first in attempt order.
  auto run_attempts = [&](int from, int to) {
    for (int i = from; i < to; ++i) attempts.push_back(std::make_unique<Attempt>(problem, shared, i));
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(to - from));
    std::atomic<int> next{from};
    auto work = [&] {
      for (int i = next++; i < to; i = next++) {
        try {
          attempts[static_cast<std::size_t>(i)]->run();
        } catch (...) {
          errors[static_cast<std::size_t>(i - from)] = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min(threads, to - from); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  };
  const auto found = [&] {
    return std::any_of(attempts.begin(), attempts.end(), [](const auto& a) { return a->result().found; });
  };
  // At least `min_roadmaps` roadmaps, the best plan wins; while none of them gave a plan (both
  // variants stalled, or the iteration limit), further fresh ones, up to `restarts` after the first.
  const int first = std::max(1, options.min_roadmaps);
  run_attempts(0, first);
  for (int next = first; !found() && next < options.restarts + 1 && !options.deadline.expired(); ++next)
    run_attempts(next, next + 1);

  // Merged in attempt order, so the plan does not depend on which thread finished first.
  std::vector<std::string> notes;
  const Attempt* failed_roadmap = nullptr;
  for (const auto& a : attempts) {
    NavigationResult& r = a->result();
    result.timings.roadmap += r.timings.roadmap;
    result.timings.task_planning += r.timings.task_planning;
    result.timings.motion += r.timings.motion;
    result.timings.collision += r.timings.collision;
    result.iterations += r.iterations;
    if (r.roadmap_nodes > 0 && !result.found) result.roadmap_nodes = r.roadmap_nodes;
    notes.insert(notes.end(), a->notes().begin(), a->notes().end());
    if (a->roadmap_failed() && !failed_roadmap) failed_roadmap = a.get();
    if (r.found && (!result.found || better(r.plan, result.plan))) {
      result.plan = std::move(r.plan);
      result.found = true;
      result.roadmap_nodes = r.roadmap_nodes;
      result.task_search_exact = r.task_search_exact;
      result.task_makespan = r.task_makespan;
      result.task_bound = r.task_bound;
    }
  }
  if (!result.found) {
    if (failed_roadmap) {
      result.reason = failed_roadmap->result().reason;
      result.message = failed_roadmap->result().message;
    } else {
      result.reason = options.deadline.expired()
                          ? (options.deadline.cancelled() ? proto::NO_PLAN_CANCELLED : proto::NO_PLAN_TIME_BUDGET)
                          : proto::NO_PLAN_NO_CONFLICT_FREE_PLAN;
      result.message = "no conflict-free plan";
      for (const auto& n : notes) result.message += "; " + n;
    }
  }
  result.timings.total = since(t_start);
  return result;
}

}  // namespace gtamp::nav
