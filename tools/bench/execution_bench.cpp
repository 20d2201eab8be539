// Execution benchmark: for each problem, N planner seeds planned in process to the first
// validated plan twice, the robots of a step timed one after another (SEQUENTIAL) and at the
// same time (CONCURRENT), the two in turn seed by seed so that both meet the same machine
// load. Prints the plans' execution time in seconds, the planning time, and how much of the
// execution has two or more robots moving at once. Only plans the validator accepts count.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/validator/validator.hpp"

namespace {
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Seconds of the plan during which at least two robots move (a robot moves between two
/// of its waypoints whose positions differ).
double overlap_seconds(const gtamp::proto::Plan& plan) {
  double total = 0.0;
  for (const auto& step : plan.steps()) {
    std::vector<std::pair<double, int>> edges;  // +1 a robot starts moving, -1 it stops
    for (const auto& m : step.motions()) {
      const auto& w = m.trajectory().waypoints();
      for (int k = 1; k < w.size(); ++k) {
        bool moves = false;
        for (int j = 0; j < w[k].positions_size(); ++j) moves = moves || w[k].positions(j) != w[k - 1].positions(j);
        if (!moves || w[k].time() <= w[k - 1].time()) continue;
        edges.push_back({w[k - 1].time(), +1});
        edges.push_back({w[k].time(), -1});
      }
    }
    std::sort(edges.begin(), edges.end());
    int moving = 0;
    double since = 0.0;
    for (const auto& [t, d] : edges) {
      if (moving >= 2) total += t - since;
      moving += d;
      since = t;
    }
  }
  return total;
}

struct Trial {
  bool valid = false;
  double planning_s = 0, execution_s = 0, overlap_s = 0;
  int steps = 0;
};

Trial run(gtamp::proto::Problem problem, const std::string& file, std::uint64_t seed, gtamp::proto::Execution execution,
          double timeout) {
  problem.mutable_settings()->set_seed(seed);
  problem.mutable_settings()->set_execution(execution);
  const std::string dir = file.substr(0, file.find_last_of('/') + 1);
  const auto scene = gtamp::Scene::from_proto(problem, file, dir.empty() ? "." : dir);
  const auto t0 = Clock::now();
  const auto deadline = gtamp::Deadline::in(timeout);
  const auto table = gtamp::compute_predicates(scene, deadline);
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = true;
  const auto result = gtamp::search_plan(scene, table, options);
  Trial t;
  t.planning_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const char* mode = execution == gtamp::proto::SEQUENTIAL ? "sequential" : "concurrent";
  if (!result.found) {
    std::fprintf(stderr, "%s seed %llu %s: no plan: %s\n", file.c_str(), static_cast<unsigned long long>(seed), mode,
                 result.message.c_str());
    return t;
  }
  const auto report = gtamp::validate_plan(scene, result.plan);
  t.valid = report.valid && report.timed;
  if (!t.valid)
    std::fprintf(stderr, "%s seed %llu %s: %s\n", file.c_str(), static_cast<unsigned long long>(seed), mode,
                 report.valid ? "untimed plan" : report.violations.front().to_string().c_str());
  t.execution_s = result.plan.duration_s();
  t.overlap_s = overlap_seconds(result.plan);
  t.steps = result.plan.steps_size();
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  double timeout = 120.0;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--seeds" && a + 1 < argc)
      seeds = std::atoi(argv[++a]);
    else if (arg == "--timeout" && a + 1 < argc)
      timeout = std::atof(argv[++a]);
    else if (arg == "--help" || arg == "-h") {
      std::printf("usage: execution_bench [--seeds N] [--timeout S] PROBLEM.json...\n");
      return 0;
    } else
      files.push_back(arg);
  }
  std::printf(
      "| problem | valid seq / conc | execution s seq | execution s conc | seq / conc | moving together (conc) | "
      "planning s seq | planning s conc | conc / seq |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& file : files) {
    gtamp::proto::Problem problem;
    gtamp::read_json_file(file, problem);
    std::map<int, std::vector<Trial>> trials;  // by execution mode
    std::vector<double> exec_ratio, plan_ratio;
    for (int s = 0; s < seeds; ++s) {
      const Trial seq = run(problem, file, 1000 + s, gtamp::proto::SEQUENTIAL, timeout);
      const Trial conc = run(problem, file, 1000 + s, gtamp::proto::CONCURRENT, timeout);
      trials[0].push_back(seq);
      trials[1].push_back(conc);
      if (seq.valid && conc.valid && conc.execution_s > 0) exec_ratio.push_back(seq.execution_s / conc.execution_s);
      if (seq.valid && conc.valid) plan_ratio.push_back(conc.planning_s / seq.planning_s);
    }
    auto column = [&](int mode, double Trial::*field) {
      std::vector<double> v;
      for (const auto& t : trials[mode])
        if (t.valid) v.push_back(t.*field);
      return median(v);
    };
    auto valid = [&](int mode) {
      return static_cast<int>(
          std::count_if(trials[mode].begin(), trials[mode].end(), [](const Trial& t) { return t.valid; }));
    };
    std::vector<double> share;
    for (const auto& t : trials[1])
      if (t.valid && t.execution_s > 0) share.push_back(t.overlap_s / t.execution_s);
    std::printf("| %s | %d / %d of %d | %.2f | %.2f | %.2fx | %.0f%% | %.2f | %.2f | %.2fx |\n", file.c_str(), valid(0),
                valid(1), seeds, column(0, &Trial::execution_s), column(1, &Trial::execution_s), median(exec_ratio),
                100.0 * median(share), column(0, &Trial::planning_s), column(1, &Trial::planning_s),
                median(plan_ratio));
    std::fflush(stdout);
  }
  return 0;
}
