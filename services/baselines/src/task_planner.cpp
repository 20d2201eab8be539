// Ap2's task planner as a 0-1 program on CBC (see ap2.hpp for the rows). Each call builds a
// fresh model for the current horizon T from the rows and cuts kept so far; CBC runs single
// threaded with its fixed default seed, so the plans come out the same for the same inputs.
#include <CbcModel.hpp>
#include <CoinMessageHandler.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <map>
#include <set>

#include "gtamp/baselines/ap2.hpp"
#include "gtamp/solver/cbc_deadline.hpp"

namespace gtamp {
namespace {

struct Row {
  std::map<int, double> terms;
  double lower = -COIN_DBL_MAX, upper = COIN_DBL_MAX;
};

}  // namespace

Ap2TaskPlanner::Ap2TaskPlanner(const ActionCatalogue& catalogue, std::vector<int> goal_objects, int max_time_steps)
    : catalogue_(catalogue), goals_(std::move(goal_objects)), max_t_(std::max(1, max_time_steps)) {}

bool Ap2TaskPlanner::add_precedence(const LearnedPrecedence& p) {
  if (std::find(precedences_.begin(), precedences_.end(), p) != precedences_.end()) return false;
  precedences_.push_back(p);
  return true;
}

void Ap2TaskPlanner::add_nogood(PrefixNogood nogood) {
  nogood.object_level.resize(nogood.steps.size(), 0);
  nogoods_.push_back(std::move(nogood));
}

std::optional<Skeleton> Ap2TaskPlanner::next(const Deadline& deadline) {
  const int na = static_cast<int>(catalogue_.graph.actions.size());
  for (int g : goals_)
    if (catalogue_.actions_of(g).empty()) {
      exhausted_ = true;
      return std::nullopt;
    }
  while (horizon_ <= max_t_) {
    if (deadline.expired()) return std::nullopt;
    const int T = horizon_;
    auto y = [&](int a, int t) { return a * T + t; };  // t 0-based
    std::vector<Row> rows;
    auto add = [&](Row r) { rows.push_back(std::move(r)); };
    // Each object at most once; goal objects exactly once.
    std::set<int> goal_set(goals_.begin(), goals_.end());
    std::set<int> objects;
    for (const auto& a : catalogue_.graph.actions) objects.insert(a.object);
    for (int o : objects) {
      Row r;
      for (int a : catalogue_.actions_of(o))
        for (int t = 0; t < T; ++t) r.terms[y(a, t)] += 1;
      r.upper = 1;
      if (goal_set.count(o)) r.lower = 1;
      add(std::move(r));
    }
    // Each robot in at most one action per step.
    std::map<int, std::vector<int>> by_robot;
    for (int a = 0; a < na; ++a) {
      const auto& act = catalogue_.action(a);
      by_robot[act.pick_robot].push_back(a);
      if (act.place_robot != act.pick_robot) by_robot[act.place_robot].push_back(a);
    }
    for (const auto& [robot, acts] : by_robot)
      for (int t = 0; t < T; ++t) {
        Row r;
        for (int a : acts) r.terms[y(a, t)] += 1;
        r.upper = 1;
        add(std::move(r));
      }
    // No idle step.
    for (int t = 0; t < T; ++t) {
      Row r;
      for (int a = 0; a < na; ++a) r.terms[y(a, t)] += 1;
      r.lower = 1;
      add(std::move(r));
    }
    // Learned precedences: y[a][t] <= sum_{a' of blocker, t' < t} y[a'][t'].
    for (const auto& p : precedences_)
      for (int t = 0; t < T; ++t) {
        Row r;
        r.terms[y(p.action, t)] += 1;
        for (int b : catalogue_.actions_of(p.blocker))
          for (int u = 0; u < t; ++u) r.terms[y(b, u)] -= 1;
        r.upper = 0;
        add(std::move(r));
      }
    // Failed prefixes: not (every listed item present and nothing else at those steps).
    for (const auto& ng : nogoods_) {
      if (static_cast<int>(ng.steps.size()) > T) continue;
      Row r;
      double listed = 0;
      for (std::size_t k = 0; k < ng.steps.size(); ++k) {
        const int t = static_cast<int>(k);
        const std::set<int> items(ng.steps[k].begin(), ng.steps[k].end());
        listed += static_cast<double>(items.size());
        for (int a = 0; a < na; ++a) {
          const bool in = ng.object_level[k] ? items.count(catalogue_.action(a).object) > 0 : items.count(a) > 0;
          r.terms[y(a, t)] += in ? 1.0 : -1.0;
        }
      }
      r.upper = listed - 1;
      add(std::move(r));
    }

    const int n = na * T;
    CoinPackedMatrix matrix(false, 0, 0);
    matrix.setDimensions(0, n);
    std::vector<double> row_lower, row_upper;
    for (const auto& r : rows) {
      std::vector<int> index;
      std::vector<double> value;
      for (const auto& [var, coef] : r.terms)
        if (coef != 0.0) index.push_back(var), value.push_back(coef);
      matrix.appendRow(static_cast<int>(index.size()), index.data(), value.data());
      row_lower.push_back(r.lower);
      row_upper.push_back(r.upper);
    }
    std::vector<double> col_lower(static_cast<std::size_t>(n), 0.0), col_upper(static_cast<std::size_t>(n), 1.0);
    std::vector<double> objective(static_cast<std::size_t>(n), 1.0);  // moved objects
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
    const CbcDeadlineHandler handler(deadline);
    model.passInEventHandler(&handler);
    model.branchAndBound();

    const double* best = model.bestSolution();
    if (best != nullptr && !model.isProvenInfeasible()) {
      Skeleton s;
      s.steps.assign(static_cast<std::size_t>(T), {});
      for (int a = 0; a < na; ++a)
        for (int t = 0; t < T; ++t)
          if (best[y(a, t)] > 0.5) s.steps[static_cast<std::size_t>(t)].push_back(a);
      return s;
    }
    if (deadline.expired()) return std::nullopt;
    ++horizon_;  // no plan of T steps is left
  }
  exhausted_ = true;
  return std::nullopt;
}

}  // namespace gtamp
