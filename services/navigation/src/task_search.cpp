// Task search: depth-first branch and bound over (task, robot) decisions on the simulator.
#include <algorithm>
#include <numeric>

#include "detail.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

namespace {

struct Child {
  double end = 0, start = 0;
  Decision d;
  State st;
};

struct Search {
  const Simulator& sim;
  long node_limit;
  const Deadline& deadline;
  long nodes = 0;
  double best = kInf, best_soc = kInf;
  std::vector<Decision> best_plan, current;
  bool exhausted = true;
  double open_bound = kInf;              // least lower bound of the subtrees left unexplored
  std::vector<std::vector<Child>> pool;  // per depth

  double soc(const State& st) const { return std::accumulate(st.robot_end.begin(), st.robot_end.end(), 0.0); }

  void dfs(const State& st) {
    const int T = static_cast<int>(sim.setup.tasks.size());
    if (st.done == T) {
      const double s = soc(st);
      if (st.makespan < best - 1e-9 || (st.makespan < best + 1e-9 && s < best_soc - 1e-9))
        best = st.makespan, best_soc = s, best_plan = current;
      return;
    }
    if (nodes >= node_limit || ((nodes & 255) == 0 && deadline.expired())) {
      exhausted = false;
      open_bound = std::min(open_bound, sim.lower_bound(st));
      return;
    }
    // Children of this depth in a per-depth pool: assigning into a pooled State reuses its
    // buffers, so node evaluation does not allocate.
    auto& children = pool[current.size()];
    std::size_t n = 0;
    const int R = sim.setup.problem.robots_size();
    for (int t = 0; t < T; ++t) {
      if (st.task_end[t] >= 0) continue;
      const Task& task = sim.setup.tasks[t];
      bool ready = true;
      for (int p : task.preds) ready = ready && st.task_end[p] >= 0;
      if (!ready) continue;
      for (int r1 = 0; r1 < R; ++r1) {
        if (task.cost[r1] < 0) continue;
        for (int r2 = task.dbl ? 0 : -1; r2 < (task.dbl ? R : 0); ++r2) {
          if (task.dbl && (r2 == r1 || task.cost[r2] < 0)) continue;
          if (n == children.size()) children.emplace_back();
          Child& c = children[n];
          c.d = Decision{t, r1, r2};
          c.st = st;
          double start = 0;
          ++nodes;
          if (!sim.apply(c.st, c.d, nullptr, &start)) continue;
          // Forward-chaining order: tasks are added in nondecreasing start time.
          if (start < st.last_start - 1e-9) continue;
          c.end = c.st.makespan;
          c.start = start;
          ++n;
        }
      }
    }
    std::sort(children.begin(), children.begin() + static_cast<long>(n),
              [](const Child& a, const Child& b) { return a.end != b.end ? a.end < b.end : a.start < b.start; });
    for (std::size_t k = 0; k < n; ++k) {
      const Child& c = children[k];
      if (sim.lower_bound(c.st) >= best - 1e-9) continue;
      current.push_back(c.d);
      dfs(c.st);
      current.pop_back();
    }
  }
};

}  // namespace

TaskPlan solve_tasks(const Simulator& sim, long node_limit, const Deadline& deadline,
                     const std::vector<Decision>* warm_start) {
  Search search{sim, node_limit, deadline, 0, kInf, kInf, {}, {}, true, kInf, {}};
  search.pool.resize(sim.setup.tasks.size() + 1);
  if (warm_start && !warm_start->empty()) {
    // The previous iteration's decisions, replayed on the new regions, as the first incumbent.
    State st = sim.initial();
    bool ok = true;
    for (const auto& d : *warm_start) ok = ok && sim.apply(st, d, nullptr, nullptr);
    if (ok && st.done == static_cast<int>(sim.setup.tasks.size()))
      search.best = st.makespan, search.best_soc = search.soc(st), search.best_plan = *warm_start;
  }
  search.dfs(sim.initial());
  TaskPlan plan;
  plan.found = search.best < kInf;
  plan.optimal = search.exhausted;
  plan.makespan = search.best;
  plan.bound = search.exhausted ? search.best : std::min(search.best, search.open_bound);
  plan.decisions = search.best_plan;
  plan.nodes = search.nodes;
  return plan;
}

}  // namespace gtamp::nav::detail
