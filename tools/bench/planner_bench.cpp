// Planner benchmark: for each problem given, N seeds (default 10) planned in process to the
// first validated plan; prints success rate, median and max planning time, makespan (time
// steps), motion cost (objects moved) and the share of time in predicates, MIP and
// grounding. Only plans that pass the independent validator count.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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
}  // namespace

int main(int argc, char** argv) {
  int seeds = 10;
  double timeout = 120.0;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--seeds" && a + 1 < argc)
      seeds = std::atoi(argv[++a]);
    else if (arg == "--timeout" && a + 1 < argc)
      timeout = std::atof(argv[++a]);
    else
      files.push_back(arg);
  }
  std::printf(
      "| problem | success | median s | max s | makespan (median) | motion cost (median) | predicates | MIP | "
      "grounding |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& file : files) {
    gtamp::proto::Problem problem;
    gtamp::read_json_file(file, problem);
    std::vector<double> times, makespans, costs;
    double t_pred = 0, t_mip = 0, t_ground = 0, t_total = 0;
    int ok = 0;
    for (int s = 0; s < seeds; ++s) {
      problem.mutable_settings()->set_seed(1000 + s);
      const std::string dir = file.substr(0, file.find_last_of('/') + 1);
      const auto scene = gtamp::Scene::from_proto(problem, file, dir.empty() ? "." : dir);
      const auto t0 = Clock::now();
      const auto deadline = gtamp::Deadline::in(timeout);
      const auto table = gtamp::compute_predicates(scene, deadline);
      const double pred = std::chrono::duration<double>(Clock::now() - t0).count();
      gtamp::SearchOptions options;
      options.deadline = deadline;
      options.stop_at_first = true;
      options.started = t0;  // seconds_to_first counts the predicates
      const auto result = gtamp::search_plan(scene, table, options);
      const double total = std::chrono::duration<double>(Clock::now() - t0).count();
      t_pred += pred, t_mip += result.stats.mip_seconds, t_ground += result.stats.grounding_seconds, t_total += total;
      // Count only plans the validator accepts (search_plan validated them already; check again).
      if (result.found && gtamp::validate_plan(scene, result.plan).valid) {
        ++ok;
        times.push_back(result.seconds_to_first);
        makespans.push_back(result.time_steps);
        costs.push_back(result.moved_objects);
      }
      std::fprintf(stderr, "%s seed %d: %s in %.2f s\n", file.c_str(), 1000 + s,
                   result.found ? "plan" : result.message.c_str(), total);
    }
    const double max_t = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
    std::printf("| %s | %d/%d | %.2f | %.2f | %.1f | %.1f | %.0f%% | %.0f%% | %.0f%% |\n", file.c_str(), ok, seeds,
                median(times), max_t, median(makespans), median(costs), 100 * t_pred / t_total, 100 * t_mip / t_total,
                100 * t_ground / t_total);
    std::fflush(stdout);
  }
  return 0;
}
