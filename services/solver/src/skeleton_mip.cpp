// Task skeletons by the MIP of Sec. 4.2.1 (constraints (1)-(12)), solved with CBC.
//
// Variables, for t = 1..T (1-based as in the paper):
//   X^t_{M,a}  one per action edge (M, a) = one per CMTG action a (a moves a.object);
//   X^t_{a,M'} one per block edge, pick blockers (E_B^pick) and place blockers (E_B^place)
//              kept as separate edges even when the same object blocks both.
// Read as times (notes, "The MIP variables, read as times"): X^t_{M,a} = [t <= tau_a], so
// sum_t X^t_{M,a} = tau_a, the 1-based step that executes a (0 when a is not selected).
//
// Design decisions:
// - (2) is encoded literally as equality rows X^t_{M,a} - X^t_{a,M'} = 0 (CBC's presolve
//   would merge them; keeping the variables keeps the model the paper's).
// - (11)/(12) by big-M with M = T + 1, moved to one row each:
//     sum_t X^t_{a,M'} - sum_{a'} sum_t X^t_{M',a'} - (T+1) X^1_{a,M'} >= d - (T+1)
//   with d = 1 for a pick blocker and d = 0 for a place blocker (X^1_{a,M'} appears in
//   both sums; coefficients are merged).
// - The object set M is graph.objects plus any object that has an action but no node (a
//   malformed hand-built graph), so that (3) and (10) hold for every moved object.
// - No-good cut after each solution, over the X^t_{M,a} only (they fix every execution
//   time, the X^t_{a,M'} are copies): sum_{x=1} (1 - x) + sum_{x=0} x >= 1.
// - CBC gets a cutoff increment of 1 (the objective counts objects) and, from 300 columns
//   on, its standard cut generators (probing, Gomory, knapsack, clique, MIR) and the
//   rounding heuristic. They
//   change how the same model is solved, not the model: on 6 arms the root solve went from
//   3-9 s to about 0.6 s.
// - Each solve starts from the best of 48 greedy skeletons that satisfies every row
//   (skeleton_start.cpp), as CBC's first incumbent: with 4 arms and 20+ objects CBC took
//   6-9 s to find a first integer solution by strong branching, and well under 1 s to prove
//   a given one optimal. After a proven optimum, the next solve at the same T gets
//   sum X^1 >= that optimum (the no-good cuts can only raise it).
// - Each solve builds a fresh CBC model from the rows (problems are tiny); CBC runs single
//   threaded with its default (fixed) seed, and the greedy starts are seeded, so results
//   are deterministic.
#include "gtamp/solver/skeleton_mip.hpp"

#include "gtamp/core/rng.hpp"
#include "gtamp/solver/cbc_deadline.hpp"
#include "skeleton_start.hpp"

#include <CbcHeuristic.hpp>
#include <CbcModel.hpp>
#include <CglClique.hpp>
#include <CglGomory.hpp>
#include <CglKnapsackCover.hpp>
#include <CglMixedIntegerRounding2.hpp>
#include <CglProbing.hpp>
#include <CoinMessageHandler.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include <spdlog/spdlog.h>

namespace gtamp {

int Skeleton::moved_objects() const {
  int n = 0;
  for (const auto& step : steps) n += static_cast<int>(step.size());
  return n;
}

namespace {

struct Row {
  std::vector<int> index;
  std::vector<double> value;
  double lower = -COIN_DBL_MAX, upper = COIN_DBL_MAX;
};

/// Accumulates a linear expression, merging repeated variables.
class Expr {
 public:
  Expr& add(int var, double coef) {
    terms_[var] += coef;
    return *this;
  }
  Row row(double lower, double upper) const {
    Row r;
    for (const auto& [var, coef] : terms_) {
      if (coef == 0.0) continue;
      r.index.push_back(var);
      r.value.push_back(coef);
    }
    r.lower = lower;
    r.upper = upper;
    return r;
  }

 private:
  std::map<int, double> terms_;  // ordered: deterministic rows
};

struct BlockEdge {
  int action;
  int object;
  bool pick;  ///< E_B^pick, else E_B^place
};

/// The graph's incidence, shared by every T.
struct GraphIndex {
  std::vector<int> objects;                       ///< M: graph.objects, then objects with actions but no node
  std::set<int> targets;                          ///< M*
  std::map<int, std::vector<int>> actions_of;     ///< object -> its action edges
  std::vector<BlockEdge> edges;                   ///< E_B
  std::map<int, std::vector<int>> blocked_by;     ///< object M -> block edges (a, M) into it
  std::map<int, std::vector<int>> robot_actions;  ///< robot -> actions it takes part in

  explicit GraphIndex(const Cmtg& graph) {
    std::set<int> seen;
    for (int m : graph.objects)
      if (seen.insert(m).second) objects.push_back(m);
    for (const auto& a : graph.actions)
      if (seen.insert(a.object).second) objects.push_back(a.object);
    targets.insert(graph.targets.begin(), graph.targets.end());
    for (int i = 0; i < static_cast<int>(graph.actions.size()); ++i) {
      const auto& a = graph.actions[static_cast<std::size_t>(i)];
      actions_of[a.object].push_back(i);
      for (int m : a.pick_blockers) edges.push_back({i, m, true});
      for (int m : a.place_blockers) edges.push_back({i, m, false});
      robot_actions[a.pick_robot].push_back(i);
      if (a.place_robot != a.pick_robot) robot_actions[a.place_robot].push_back(i);
    }
    for (int e = 0; e < static_cast<int>(edges.size()); ++e)
      blocked_by[edges[static_cast<std::size_t>(e)].object].push_back(e);
  }
  const std::vector<int>& actions(int object) const {
    static const std::vector<int> kNone;
    const auto it = actions_of.find(object);
    return it == actions_of.end() ? kNone : it->second;
  }
};

/// Columns from which CBC's cut generators pay for themselves (measured on Tables 1 and 2).
constexpr int kCutGeneratorColumns = 300;

/// The MIP for one horizon T: rows (1)-(12) plus the no-good cuts added so far.
class Mip {
 public:
  Mip(const GraphIndex& g, int action_count, int horizon) : g_(g), na_(action_count), T_(horizon) { build(); }

  int x(int a, int t) const { return a * T_ + (t - 1); }
  int y(int e, int t) const { return na_ * T_ + e * T_ + (t - 1); }
  int columns() const { return na_ * T_ + static_cast<int>(g_.edges.size()) * T_; }
  int horizon() const { return T_; }

  void add_no_good(const std::vector<double>& solution) {
    Expr cut;
    double ones = 0;
    for (int a = 0; a < na_; ++a)
      for (int t = 1; t <= T_; ++t) {
        if (solution[static_cast<std::size_t>(x(a, t))] > 0.5) {
          cut.add(x(a, t), -1.0);
          ones += 1;
        } else {
          cut.add(x(a, t), 1.0);
        }
      }
    rows_.push_back(cut.row(1.0 - ones, COIN_DBL_MAX));
  }

  /// sum_a X^1_{M,a} >= moved: once a solve at this T is proven optimal, the no-good cuts
  /// can only raise the optimum, so later solves may start from that bound.
  void set_objective_floor(double moved) {
    Expr e;
    for (int a = 0; a < na_; ++a) e.add(x(a, 1), 1.0);
    if (floor_row_ < 0) {
      floor_row_ = static_cast<int>(rows_.size());
      rows_.push_back(e.row(moved, COIN_DBL_MAX));
    } else {
      rows_[static_cast<std::size_t>(floor_row_)].lower = moved;
    }
  }

  enum class Result { kSolved, kInfeasible, kStopped };

  /// The columns of a skeleton given as the 1-based step of each action (0: not selected).
  std::vector<double> encode(const std::vector<int>& steps) const {
    std::vector<double> c(static_cast<std::size_t>(columns()), 0.0);
    for (int a = 0; a < na_; ++a)
      for (int t = 1; t <= steps[static_cast<std::size_t>(a)]; ++t) c[static_cast<std::size_t>(x(a, t))] = 1.0;
    for (int e = 0; e < static_cast<int>(g_.edges.size()); ++e)
      for (int t = 1; t <= T_; ++t)
        c[static_cast<std::size_t>(y(e, t))] =
            c[static_cast<std::size_t>(x(g_.edges[static_cast<std::size_t>(e)].action, t))];
    return c;
  }

  /// True when `c` satisfies every row, the no-good cuts included.
  bool satisfies(const std::vector<double>& c) const {
    for (const auto& r : rows_) {
      double sum = 0;
      for (std::size_t k = 0; k < r.index.size(); ++k) sum += r.value[k] * c[static_cast<std::size_t>(r.index[k])];
      if (sum < r.lower - 1e-9 || sum > r.upper + 1e-9) return false;
    }
    return true;
  }

  /// The best of a few greedy skeletons that satisfies every row, as columns; empty if none.
  std::vector<double> greedy_start(const Cmtg& graph, const std::vector<int>& earliest, std::uint64_t seed) const {
    constexpr int kAttempts = 48;
    std::vector<double> best;
    int best_moved = std::numeric_limits<int>::max();
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const auto steps = detail::greedy_skeleton_steps(graph, earliest, T_, seed, attempt);
      if (steps.empty()) continue;
      const auto moved = static_cast<int>(std::count_if(steps.begin(), steps.end(), [](int s) { return s > 0; }));
      if (moved >= best_moved) continue;
      auto c = encode(steps);
      if (!satisfies(c)) continue;
      best = std::move(c);
      best_moved = moved;
    }
    return best;
  }

  /// Solves with CBC, from `start` as the first incumbent when it is not empty; on kSolved
  /// (or kStopped with an incumbent) fills `solution`.
  Result solve(const Deadline& deadline, const std::vector<double>& start, std::vector<double>& solution) const {
    const int n = columns();
    CoinPackedMatrix matrix(false, 0, 0);
    matrix.setDimensions(0, n);
    std::vector<double> row_lower, row_upper;
    for (const auto& r : rows_) {
      matrix.appendRow(static_cast<int>(r.index.size()), r.index.data(), r.value.data());
      row_lower.push_back(r.lower);
      row_upper.push_back(r.upper);
    }
    std::vector<double> col_lower(static_cast<std::size_t>(n), 0.0), col_upper(static_cast<std::size_t>(n), 1.0);
    std::vector<double> objective(static_cast<std::size_t>(n), 0.0);
    for (int a = 0; a < na_; ++a) objective[static_cast<std::size_t>(x(a, 1))] = 1.0;  // sum X^1_{M,a}

    OsiClpSolverInterface lp;
    lp.messageHandler()->setLogLevel(0);
    lp.setHintParam(OsiDoReducePrint, true, OsiHintTry);
    lp.loadProblem(matrix, col_lower.data(), col_upper.data(), objective.data(), row_lower.data(), row_upper.data());
    lp.setObjSense(1.0);
    for (int i = 0; i < n; ++i) lp.setInteger(i);

    CbcModel model(lp);
    model.setLogLevel(0);
    model.messageHandler()->setLogLevel(0);
    model.solver()->messageHandler()->setLogLevel(0);
    model.setNumberThreads(0);
    model.setUseElapsedTime(true);
    const double remaining = deadline.remaining();
    if (remaining < 1e7) model.setMaximumSeconds(std::max(remaining, 1e-3));
    // The objective (moved objects) is integral, so a node must beat the incumbent by 1.
    model.setCutoffIncrement(1.0 - 1e-6);
    // CBC's standard cut generators and rounding heuristic (what its stand-alone solver adds
    // by default) on large models: bare branch and bound took seconds per solve on 4-6 arms,
    // with them tenths. On small models (Table 1: up to about 200 columns) their overhead is
    // larger than the search they save, so those are solved bare.
    CglProbing probing;
    CglGomory gomory;
    CglKnapsackCover knapsack;
    CglClique clique;
    CglMixedIntegerRounding2 mir;
    if (n >= kCutGeneratorColumns) {
      probing.setUsingObjective(1);
      probing.setMaxPass(1);
      probing.setMaxPassRoot(5);
      probing.setMaxProbe(10);
      probing.setMaxProbeRoot(50);
      probing.setMaxLook(10);
      probing.setMaxLookRoot(50);
      probing.setRowCuts(3);
      gomory.setLimit(300);
      clique.setStarCliqueReport(false);
      clique.setRowCliqueReport(false);
      model.addCutGenerator(&probing, -1, "Probing");
      model.addCutGenerator(&gomory, -1, "Gomory");
      model.addCutGenerator(&knapsack, -1, "Knapsack");
      model.addCutGenerator(&clique, -1, "Clique");
      model.addCutGenerator(&mir, -1, "MIR");
      CbcRounding rounding(model);
      model.addHeuristic(&rounding);
    }
    const CbcDeadlineHandler handler(deadline);
    model.passInEventHandler(&handler);
    if (!start.empty()) {
      double moved = 0;
      for (int a = 0; a < na_; ++a) moved += start[static_cast<std::size_t>(x(a, 1))];
      model.setBestSolution(start.data(), n, moved, true);
    }
    model.branchAndBound();

    if (model.isProvenInfeasible()) return Result::kInfeasible;
    const double* best = model.bestSolution();
    const bool optimal = model.isProvenOptimal();
    if (best != nullptr) solution.assign(best, best + n);
    if (optimal && best != nullptr) return Result::kSolved;
    if (optimal) return Result::kInfeasible;  // finished without an incumbent
    if (!model.isSecondsLimitReached() && !deadline.expired() && model.status() == 0)
      return Result::kInfeasible;  // search completed without an incumbent
    return Result::kStopped;
  }

  /// The skeleton of a solution: action a at step tau_a = sum_t X^t_{M,a}.
  Skeleton decode(const std::vector<double>& solution) const {
    Skeleton s;
    s.steps.assign(static_cast<std::size_t>(T_), {});
    for (int a = 0; a < na_; ++a) {
      int tau = 0;
      for (int t = 1; t <= T_; ++t) tau += solution[static_cast<std::size_t>(x(a, t))] > 0.5 ? 1 : 0;
      if (tau > 0) s.steps[static_cast<std::size_t>(tau - 1)].push_back(a);
    }
    return s;
  }

 private:
  void build() {
    const int T = T_;
    const auto ne = static_cast<int>(g_.edges.size());
    auto lower = [&](const Expr& e, double lo) { rows_.push_back(e.row(lo, COIN_DBL_MAX)); };
    auto upper = [&](const Expr& e, double hi) { rows_.push_back(e.row(-COIN_DBL_MAX, hi)); };
    auto equal = [&](const Expr& e, double v) { rows_.push_back(e.row(v, v)); };

    // (1) X^t_{M,a} >= X^{t+1}_{M,a}.
    for (int a = 0; a < na_; ++a)
      for (int t = 1; t < T; ++t) lower(Expr().add(x(a, t), 1).add(x(a, t + 1), -1), 0);
    // (2) X^t_{M,a} = X^t_{a,M'} for every block edge (a, M').
    for (int e = 0; e < ne; ++e)
      for (int t = 1; t <= T; ++t)
        equal(Expr().add(x(g_.edges[static_cast<std::size_t>(e)].action, t), 1).add(y(e, t), -1), 0);
    // (3) X^t_{M,a'} <= sum_{(a,M) in E_B} X^t_{a,M} for M in M \ M*.
    for (int m : g_.objects) {
      if (g_.targets.count(m)) continue;
      const auto it = g_.blocked_by.find(m);
      for (int a : g_.actions(m))
        for (int t = 1; t <= T; ++t) {
          Expr e;
          e.add(x(a, t), 1);
          if (it != g_.blocked_by.end())
            for (int b : it->second) e.add(y(b, t), -1);
          upper(e, 0);
        }
    }
    // (4) sum_{a : R in a} X^T_{M,a} <= 1 per robot.
    for (const auto& [robot, acts] : g_.robot_actions) {
      Expr e;
      for (int a : acts) e.add(x(a, T), 1);
      upper(e, 1);
    }
    // (5) sum_a X^T_{M,a} >= 1.
    {
      Expr e;
      for (int a = 0; a < na_; ++a) e.add(x(a, T), 1);
      lower(e, 1);
    }
    // (6) sum_{a : R in a} X^t - sum_{a : R in a} X^{t+1} <= 1 per robot, t < T.
    for (const auto& [robot, acts] : g_.robot_actions)
      for (int t = 1; t < T; ++t) {
        Expr e;
        for (int a : acts) e.add(x(a, t), 1).add(x(a, t + 1), -1);
        upper(e, 1);
      }
    // (7) sum_a X^t - sum_a X^{t+1} >= 1, t < T.
    for (int t = 1; t < T; ++t) {
      Expr e;
      for (int a = 0; a < na_; ++a) e.add(x(a, t), 1).add(x(a, t + 1), -1);
      lower(e, 1);
    }
    // (8) sum_{(M,a)} X^1_{M,a} = 1 for M in M*.
    for (int m : g_.targets) {
      Expr e;
      for (int a : g_.actions(m)) e.add(x(a, 1), 1);
      equal(e, 1);
    }
    // (9) sum_{(M,a')} X^1_{M,a'} >= X^1_{a,M} for every block edge (a, M).
    for (int b = 0; b < ne; ++b) {
      Expr e;
      for (int a : g_.actions(g_.edges[static_cast<std::size_t>(b)].object)) e.add(x(a, 1), 1);
      e.add(y(b, 1), -1);
      lower(e, 0);
    }
    // (10) sum_{(M,a)} X^1_{M,a} <= 1 for every object.
    for (int m : g_.objects) {
      Expr e;
      for (int a : g_.actions(m)) e.add(x(a, 1), 1);
      if (!g_.actions(m).empty()) upper(e, 1);
    }
    // (11), (12) by big-M, M = T + 1.
    const double big = T + 1;
    for (int b = 0; b < ne; ++b) {
      const auto& edge = g_.edges[static_cast<std::size_t>(b)];
      Expr e;
      for (int t = 1; t <= T; ++t) e.add(y(b, t), 1);
      for (int a : g_.actions(edge.object))
        for (int t = 1; t <= T; ++t) e.add(x(a, t), -1);
      e.add(y(b, 1), -big);
      lower(e, (edge.pick ? 1.0 : 0.0) - big);
    }
    // Valid inequalities, the time-indexed form of (11)/(12) (with (9), equivalent to them;
    // they cut off none of their integer solutions but most of the big-M rows' fractional
    // ones, which is what made CBC take minutes with 3+ arms). With X^t_{M'} the sum of
    // X^t_{M',a'} over the actions of M' and X^{T+1} = 0, for a selected a:
    //   pick blocker:  X^t_{M'} <= X^{t+1}_{a,M'}  (M' moved before step tau_a), t = 1..T;
    //   place blocker: X^t_{M'} <= X^t_{a,M'}      (M' moved by step tau_a),     t = 2..T;
    // relaxed by 1 - X^1_{a,M'} when a is not selected.
    for (int b = 0; b < ne; ++b) {
      const auto& edge = g_.edges[static_cast<std::size_t>(b)];
      for (int t = edge.pick ? 1 : 2; t <= T; ++t) {
        Expr e;
        for (int a : g_.actions(edge.object)) e.add(x(a, t), 1);
        const int later = edge.pick ? t + 1 : t;
        if (later <= T) e.add(y(b, later), -1);
        e.add(y(b, 1), 1);
        upper(e, 1);
      }
    }
  }

  const GraphIndex& g_;
  int na_;
  int T_;
  std::vector<Row> rows_;
  int floor_row_ = -1;  ///< index of the objective floor in rows_, once set
};

/// A lower bound on the time steps any skeleton needs: the latest earliest step of a target
/// (detail::earliest_steps). Horizons below it are infeasible, and CBC can take minutes to
/// prove so (many robots).
int horizon_lower_bound(const GraphIndex& index, const std::vector<int>& earliest) {
  int bound = 1;
  for (int m : index.targets) {
    int step = detail::kNeverStep;
    for (int a : index.actions(m)) step = std::min(step, earliest[static_cast<std::size_t>(a)]);
    bound = std::max(bound, step);
  }
  return bound;
}

}  // namespace

namespace {

/// Actions that differ only in their grasps (same object, region, robots, handover point and
/// blockers) are interchangeable in (1)-(12): any skeleton stays valid when one replaces the
/// other. The MIP is solved over the first action of each class (symmetry breaking: with
/// the copies, CBC branches on every permutation of equivalent grasps); the copies come
/// back as variants of each skeleton found.
struct ActionClasses {
  Cmtg reduced;                           ///< the graph with one action per class
  std::vector<std::vector<int>> members;  ///< per reduced action: graph actions, first = itself

  explicit ActionClasses(const Cmtg& graph) : reduced(graph) {
    reduced.actions.clear();
    std::map<std::tuple<int, int, int, int, int, std::vector<int>, std::vector<int>>, int> class_of;
    for (int i = 0; i < static_cast<int>(graph.actions.size()); ++i) {
      const auto& a = graph.actions[static_cast<std::size_t>(i)];
      const auto key = std::make_tuple(a.object, a.region, a.pick_robot, a.place_robot, a.handover_point,
                                       a.pick_blockers, a.place_blockers);
      const auto [it, added] = class_of.emplace(key, static_cast<int>(members.size()));
      if (added) {
        reduced.actions.push_back(a);
        members.emplace_back();
      }
      members[static_cast<std::size_t>(it->second)].push_back(i);
    }
  }

  /// Up to `limit` skeletons of `graph` from one of `reduced`, the all-first one first.
  std::vector<Skeleton> variants(const Skeleton& s, int limit) const {
    std::vector<std::pair<int, int>> slots;  // (step, reduced action)
    for (std::size_t k = 0; k < s.steps.size(); ++k)
      for (int a : s.steps[k]) slots.emplace_back(static_cast<int>(k), a);
    std::vector<std::size_t> pick(slots.size(), 0);  // odometer over the members
    std::vector<Skeleton> out;
    for (;;) {
      Skeleton v;
      v.steps.assign(s.steps.size(), {});
      for (std::size_t i = 0; i < slots.size(); ++i)
        v.steps[static_cast<std::size_t>(slots[i].first)].push_back(
            members[static_cast<std::size_t>(slots[i].second)][pick[i]]);
      for (auto& step : v.steps) std::sort(step.begin(), step.end());
      out.push_back(std::move(v));
      if (static_cast<int>(out.size()) >= limit) return out;
      std::size_t i = 0;
      for (; i < slots.size(); ++i) {
        if (++pick[i] < members[static_cast<std::size_t>(slots[i].second)].size()) break;
        pick[i] = 0;
      }
      if (i == slots.size()) return out;
    }
  }
};

}  // namespace

std::vector<Skeleton> solve_skeletons(const Cmtg& graph, const SkeletonOptions& options) {
  std::vector<Skeleton> out;
  if (graph.actions.empty() || options.max_skeletons <= 0) return out;
  const ActionClasses classes(graph);
  const Cmtg& reduced = classes.reduced;
  const GraphIndex index(reduced);
  for (int m : index.targets)
    if (index.actions(m).empty()) return out;  // (8) cannot hold

  // Every step moves at least one object and every object moves at most once.
  int movable = 0;
  for (const auto& [object, acts] : index.actions_of) movable += acts.empty() ? 0 : 1;
  const int max_t = std::min(options.max_time_steps, movable);

  std::vector<Skeleton> found;  // of the reduced graph, in order of (time steps, moved objects)
  std::set<std::vector<std::vector<int>>> seen;
  const auto n_actions = static_cast<int>(reduced.actions.size());
  const std::vector<int> earliest = detail::earliest_steps(reduced);
  for (int T = horizon_lower_bound(index, earliest); T <= max_t; ++T) {
    if (options.deadline.expired()) break;
    Mip mip(index, n_actions, T);
    bool stop = false;
    bool unproven = false;  // a solve at this T was cut short holding a skeleton
    while (static_cast<int>(found.size()) < options.max_skeletons) {
      if (options.deadline.expired()) {
        stop = true;
        break;
      }
      std::vector<double> solution;
      // One solve may take a fifth of what is left, or a twentieth when it starts from a
      // greedy skeleton: with many robots CBC can spend the whole budget proving one skeleton
      // optimal. Cut short, it gives its incumbent (a valid, maybe not minimal, skeleton for
      // this T) or, with none, leaves this T for a longer one. Once a solve at this T has been
      // cut short, proofs here are out of reach, and the next solves get a hundredth.
      const auto t0 = std::chrono::steady_clock::now();
      const auto start = mip.greedy_start(reduced, earliest, mix_seed(static_cast<std::uint64_t>(T), found.size()));
      const double share = start.empty() ? 0.2 : unproven ? 0.01 : 0.05;
      const Deadline solve_deadline =
          options.deadline.capped(std::max(unproven ? 0.5 : 1.0, share * options.deadline.remaining()));
      const auto result = mip.solve(solve_deadline, start, solution);
      spdlog::debug("skeleton MIP: {} actions, {} columns, T = {}, solve {} (greedy start: {}): {} in {:.3f} s",
                    n_actions, mip.columns(), T, found.size() + 1, start.empty() ? "none" : "yes",
                    result == Mip::Result::kSolved       ? "solved"
                    : result == Mip::Result::kInfeasible ? "infeasible"
                                                         : "stopped",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (result == Mip::Result::kInfeasible) break;
      if (result == Mip::Result::kStopped) {
        if (options.deadline.expired()) stop = true;
        if (solution.empty()) break;
        unproven = true;
      }
      Skeleton s = mip.decode(solution);
      if (result == Mip::Result::kSolved) mip.set_objective_floor(s.moved_objects());
      // Defensive: a numerically odd incumbent must not reach the grounding.
      if (check_skeleton(reduced, s).empty() && seen.insert(s.steps).second) found.push_back(std::move(s));
      if (stop) break;
      mip.add_no_good(solution);
    }
    if (stop || static_cast<int>(found.size()) >= options.max_skeletons) break;
  }
  // Each skeleton with its variants; among equals, every class's first variant comes first.
  std::vector<std::pair<int, Skeleton>> ranked;  // (variant number, skeleton)
  for (const auto& s : found) {
    int k = 0;
    for (auto& v : classes.variants(s, options.max_skeletons)) ranked.emplace_back(k++, std::move(v));
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.second.time_steps(), a.second.moved_objects(), a.first) <
           std::make_tuple(b.second.time_steps(), b.second.moved_objects(), b.first);
  });
  for (auto& [k, s] : ranked) {
    if (static_cast<int>(out.size()) >= options.max_skeletons) break;
    if (check_skeleton(graph, s).empty()) out.push_back(std::move(s));
  }
  return out;
}

std::string check_skeleton(const Cmtg& graph, const Skeleton& skeleton) {
  std::ostringstream why;
  const auto n = static_cast<int>(graph.actions.size());
  if (skeleton.steps.empty()) return "the skeleton has no time steps";
  std::vector<int> tau(static_cast<std::size_t>(n), 0);  // 1-based step of each action, 0 = not selected
  std::map<int, int> moved_at;                           // object -> 1-based step
  for (std::size_t k = 0; k < skeleton.steps.size(); ++k) {
    const int step = static_cast<int>(k) + 1;
    if (skeleton.steps[k].empty()) {
      why << "time step " << step << " is empty";
      return why.str();
    }
    std::set<int> robots;
    for (int a : skeleton.steps[k]) {
      if (a < 0 || a >= n) {
        why << "invalid action index " << a << " at step " << step;
        return why.str();
      }
      if (tau[static_cast<std::size_t>(a)] != 0) {
        why << "action " << a << " appears twice";
        return why.str();
      }
      tau[static_cast<std::size_t>(a)] = step;
      const auto& act = graph.actions[static_cast<std::size_t>(a)];
      if (!moved_at.emplace(act.object, step).second) {
        why << "object " << act.object << " is moved twice";
        return why.str();
      }
      std::set<int> used{act.pick_robot, act.place_robot};
      for (int r : used) {
        if (r < 0) {
          why << "action " << a << " has no robot";
          return why.str();
        }
        if (!robots.insert(r).second) {
          why << "robot " << r << " takes part in two actions at step " << step;
          return why.str();
        }
      }
    }
  }
  for (int m : graph.targets)
    if (!moved_at.count(m)) {
      why << "target " << m << " is not moved";
      return why.str();
    }
  for (int a = 0; a < n; ++a) {
    const int ta = tau[static_cast<std::size_t>(a)];
    if (ta == 0) continue;
    const auto& act = graph.actions[static_cast<std::size_t>(a)];
    for (int b : act.pick_blockers) {
      const auto it = moved_at.find(b);
      if (it == moved_at.end() || it->second >= ta) {
        why << "pick blocker " << b << " of action " << a << " (step " << ta << ") is not moved before it";
        return why.str();
      }
    }
    for (int b : act.place_blockers) {
      const auto it = moved_at.find(b);
      if (it == moved_at.end() || it->second > ta) {
        why << "place blocker " << b << " of action " << a << " (step " << ta << ") is not moved by then";
        return why.str();
      }
    }
  }
  const std::set<int> targets(graph.targets.begin(), graph.targets.end());
  for (const auto& [m, step] : moved_at) {
    if (targets.count(m)) continue;
    bool justified = false;
    for (int a = 0; a < n && !justified; ++a) {
      const int ta = tau[static_cast<std::size_t>(a)];
      if (ta == 0 || ta < step) continue;
      const auto& act = graph.actions[static_cast<std::size_t>(a)];
      justified = std::find(act.pick_blockers.begin(), act.pick_blockers.end(), m) != act.pick_blockers.end() ||
                  std::find(act.place_blockers.begin(), act.place_blockers.end(), m) != act.place_blockers.end();
    }
    if (!justified) {
      why << "non-target object " << m << " (step " << step
          << ") blocks no selected action executed at the same step or later";
      return why.str();
    }
  }
  return "";
}

}  // namespace gtamp
