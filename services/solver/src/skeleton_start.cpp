#include "skeleton_start.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "gtamp/core/rng.hpp"

namespace gtamp::detail {

namespace {

/// An action that must run before another: at an earlier step (`strict`, a pick blocker's
/// move) or at the same step at the latest (a place blocker's move).
struct Before {
  int action;
  bool strict;
};

}  // namespace

std::vector<int> earliest_steps(const Cmtg& graph) {
  std::map<int, int> object_step;
  std::vector<int> at(graph.actions.size(), kNeverStep);
  const auto step_of = [&](int object) {
    const auto it = object_step.find(object);
    return it == object_step.end() ? kNeverStep : it->second;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < graph.actions.size(); ++i) {
      const auto& a = graph.actions[i];
      int step = 1;
      for (int b : a.pick_blockers) step = std::max(step, std::min(kNeverStep, step_of(b) + 1));
      for (int b : a.place_blockers) step = std::max(step, step_of(b));
      at[i] = step;
      if (step < step_of(a.object)) {
        object_step[a.object] = step;
        changed = true;
      }
    }
  }
  return at;
}

std::vector<int> greedy_skeleton_steps(const Cmtg& graph, const std::vector<int>& earliest, int horizon,
                                       std::uint64_t seed, int attempt) {
  const auto n = graph.actions.size();
  Rng rng(mix_seed(seed, static_cast<std::uint64_t>(attempt)));
  // Attempt 0 is the plain greedy; later ones add more and more noise to its choices.
  const double noise = attempt == 0 ? 0.0 : 0.5 * (1 + attempt % 4);
  const auto jitter = [&] { return noise > 0 ? rng.uniform(0.0, noise) : 0.0; };

  std::map<int, std::vector<int>> actions_of;
  for (std::size_t i = 0; i < n; ++i) actions_of[graph.actions[i].object].push_back(static_cast<int>(i));

  // Selection: one action per object that must move, targets first, then the blockers of
  // what was chosen. An action is scored by the objects it adds and by how loaded its robots
  // already are (each robot does at most one action per step).
  std::map<int, int> chosen;  // object -> action
  std::map<int, int> load;    // robot -> chosen actions
  std::set<int> needed(graph.targets.begin(), graph.targets.end());
  std::vector<int> work(graph.targets.rbegin(), graph.targets.rend());
  // True when `object` must already move before `blocker`, through the actions chosen so far:
  // choosing an action that `blocker` blocks would close a cycle.
  const auto waits_for = [&](int blocker, int object) {
    std::vector<int> stack{blocker};
    std::set<int> seen{blocker};
    while (!stack.empty()) {
      const int m = stack.back();
      stack.pop_back();
      if (m == object) return true;
      const auto it = chosen.find(m);
      if (it == chosen.end()) continue;
      const auto& a = graph.actions[static_cast<std::size_t>(it->second)];
      for (const auto* blockers : {&a.pick_blockers, &a.place_blockers})
        for (int b : *blockers)
          if (seen.insert(b).second) stack.push_back(b);
    }
    return false;
  };
  while (!work.empty()) {
    const int object = work.back();
    work.pop_back();
    if (chosen.count(object)) continue;
    int best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    for (int i : actions_of[object]) {
      const auto& a = graph.actions[static_cast<std::size_t>(i)];
      if (earliest[static_cast<std::size_t>(i)] > horizon) continue;
      const auto closes_cycle = [&](int b) { return b == object || waits_for(b, object); };
      if (std::any_of(a.pick_blockers.begin(), a.pick_blockers.end(), closes_cycle) ||
          std::any_of(a.place_blockers.begin(), a.place_blockers.end(), closes_cycle))
        continue;
      int added = 0;
      for (int b : a.pick_blockers) added += needed.count(b) ? 0 : 1;
      for (int b : a.place_blockers) added += needed.count(b) ? 0 : 1;
      const int busy = load[a.pick_robot] + (a.handover() ? load[a.place_robot] : 0);
      const double score = added + 0.5 * busy / horizon + jitter();
      if (score < best_score) best_score = score, best = i;
    }
    if (best < 0) return {};
    const auto& a = graph.actions[static_cast<std::size_t>(best)];
    chosen[object] = best;
    ++load[a.pick_robot];
    if (a.handover()) ++load[a.place_robot];
    for (const auto* blockers : {&a.pick_blockers, &a.place_blockers})
      for (int b : *blockers)
        if (needed.insert(b).second) work.push_back(b);
  }
  for (const auto& [robot, count] : load)
    if (count > horizon) return {};

  // Precedence among the chosen actions, and how many steps each needs after it (its tail).
  std::vector<int> selected;
  for (const auto& [object, action] : chosen) selected.push_back(action);
  std::map<int, std::vector<Before>> before;  // action -> what must run before it
  std::map<int, std::vector<Before>> after;   // action -> what must run after it
  for (int i : selected) {
    const auto& a = graph.actions[static_cast<std::size_t>(i)];
    for (int b : a.pick_blockers) before[i].push_back({chosen.at(b), true});
    for (int b : a.place_blockers) before[i].push_back({chosen.at(b), false});
    for (const auto& p : before[i]) after[p.action].push_back({i, p.strict});
  }
  std::map<int, int> tail;
  std::map<int, int> state;  // 1: on the path, 2: done
  bool cyclic = false;
  const auto tail_of = [&](auto&& self, int i) -> int {
    if (state[i] == 2) return tail[i];
    if (state[i] == 1) {
      cyclic = true;
      return 0;
    }
    state[i] = 1;
    int t = 0;
    for (const auto& s : after[i]) t = std::max(t, self(self, s.action) + (s.strict ? 1 : 0));
    state[i] = 2;
    return tail[i] = t;
  };
  for (int i : selected) tail_of(tail_of, i);
  if (cyclic) return {};

  // List scheduling, as early as possible, the action with the least slack first.
  std::map<int, int> step;  // action -> 1-based step
  std::vector<std::vector<int>> steps;
  for (int t = 1; t <= horizon && step.size() < selected.size(); ++t) {
    std::set<int> busy;
    std::vector<int> here;
    for (bool placed = true; placed;) {
      placed = false;
      int best = -1;
      double best_key = std::numeric_limits<double>::infinity();
      for (int i : selected) {
        if (step.count(i)) continue;
        const auto& a = graph.actions[static_cast<std::size_t>(i)];
        if (busy.count(a.pick_robot) || busy.count(a.place_robot)) continue;
        bool ready = true;
        for (const auto& p : before[i]) {
          const auto it = step.find(p.action);
          ready = ready && it != step.end() && (p.strict ? it->second < t : it->second <= t);
        }
        if (!ready) continue;
        const double key = (horizon - tail[i]) + jitter();
        if (key < best_key) best_key = key, best = i;
      }
      if (best < 0) break;
      const auto& a = graph.actions[static_cast<std::size_t>(best)];
      step[best] = t;
      here.push_back(best);
      busy.insert(a.pick_robot);
      busy.insert(a.place_robot);
      placed = true;
    }
    if (here.empty()) return {};
    steps.push_back(here);
  }
  if (step.size() < selected.size()) return {};

  // Fewer steps than the horizon: split a step, moving one action that nothing in its step
  // waits for into a step of its own right after it (later steps move one on).
  while (static_cast<int>(steps.size()) < horizon) {
    bool split = false;
    for (std::size_t k = steps.size(); k-- > 0 && !split;) {
      if (steps[k].size() < 2) continue;
      for (std::size_t j = 0; j < steps[k].size() && !split; ++j) {
        const int i = steps[k][j];
        const bool waited_for = std::any_of(after[i].begin(), after[i].end(), [&](const Before& s) {
          return std::find(steps[k].begin(), steps[k].end(), s.action) != steps[k].end();
        });
        if (waited_for) continue;
        steps[k].erase(steps[k].begin() + static_cast<std::ptrdiff_t>(j));
        steps.insert(steps.begin() + static_cast<std::ptrdiff_t>(k) + 1, std::vector<int>{i});
        split = true;
      }
    }
    if (!split) return {};
  }

  std::vector<int> out(n, 0);
  for (std::size_t k = 0; k < steps.size(); ++k)
    for (int i : steps[k]) out[static_cast<std::size_t>(i)] = static_cast<int>(k) + 1;
  return out;
}

}  // namespace gtamp::detail
