// CBTAMP benchmark: per map, success over N seeds (validated plans only), median runtime and
// its split, makespan and sum of costs. Not a timed test: run it by hand.
//   navigation_bench [--seeds N] [--budget S] [--nodes N] [--lanes N] [--roadmaps N] [--regions-per-iteration N]
//   [--per-seed] MAP.yaml|problem.json ...
// --per-seed also prints one line per run (seed, time, makespan or the failure); max/med is the
// largest makespan over the seeds divided by the median.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "gtamp/core/error.hpp"
#include "gtamp/navigation/planner.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/validator.hpp"

namespace {
// Behaviour the paper predicts per scenario: tasks done by a robot slower at them than the
// fastest robot offering the service (unskilled), and passes of robots across x = 0 (the
// wall between the rooms in the scenario maps).
void behaviour(const gtamp::proto::NavigationProblem& p, const gtamp::proto::NavigationPlan& plan, int* unskilled,
               int* crossings) {
  *unskilled = 0;
  *crossings = 0;
  for (const auto& t : plan.tasks()) {
    double best = 1e300, mine = 0;
    for (const auto& r : p.robots()) {
      const double c = gtamp::nav::service_cost(r, t.service());
      if (c >= 0) best = std::min(best, c);
      if (r.name() == t.robots(0)) mine = c;
    }
    *unskilled += mine > best + 1e-9;
  }
  for (const auto& tr : plan.trajectories()) {
    int side = 0;
    for (const auto& q : tr.points()) {
      const int s = q.x() > 0.01 ? 1 : (q.x() < -0.01 ? -1 : 0);
      if (s != 0 && side != 0 && s != side) ++*crossings;
      if (s != 0) side = s;
    }
  }
}

constexpr const char* kUsage =
    "usage: navigation_bench [--seeds N] [--budget S] [--nodes N] [--lanes N] [--roadmaps N] [--regions-per-iteration "
    "N] [--region-branching N] [--per-seed] MAP.yaml|problem.json ...\n"
    "Plans every map for seeds 1 to N, validates each plan and prints one line per map.\n"
    "  --seeds N     seeds per map (default 10)\n"
    "  --budget S    time budget per run in s (default none)\n"
    "  --nodes N     task search decisions per call (default 20000)\n"
    "  --lanes N     lanes per wide collision region (default 2; 0: one token per region)\n"
    "  --roadmaps N  roadmaps drawn per run, the best plan wins (default 12)\n"
    "  --regions-per-iteration N  conflicts made regions per iteration (default 0: robots / 2)\n"
    "  --region-branching N  alternatives per set of collision regions, searched best first (default 1: the\n"
    "                paper's loop)\n"
    "  --per-seed    also one line per run\n"
    "  -h, --help    this text\n";

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

int main(int argc, char** argv) {
  int seeds = 10;
  double budget = 0;
  long nodes = 0;
  int lanes = -1;
  int roadmaps = 0;
  int branching = 0;
  int per_iteration = -1;
  bool per_seed = false;
  std::vector<std::string> maps;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--nodes") && i + 1 < argc)
      nodes = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--lanes") && i + 1 < argc)
      lanes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--regions-per-iteration") && i + 1 < argc)
      per_iteration = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--roadmaps") && i + 1 < argc)
      roadmaps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--region-branching") && i + 1 < argc)
      branching = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--per-seed"))
      per_seed = true;
    else if (!std::strcmp(argv[i], "--budget") && i + 1 < argc)
      budget = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "navigation_bench: unknown option '%s' (or its value is missing)\n%s", argv[i], kUsage);
      return 2;
    } else
      maps.emplace_back(argv[i]);
  }
  if (maps.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::printf("%-28s %7s %8s %8s %8s %8s %8s %9s %7s %9s %6s %5s %8s %7s\n", "map", "success", "median_s", "roadmap",
              "task", "motion", "collis.", "makespan", "max/med", "soc", "iters", "regs", "unskill", "cross");
  for (const auto& path : maps) {
    std::vector<double> total, roadmap, task, motion, collision, makespan, soc, iters, regions, unskilled, crossings;
    int ok = 0;
    std::string last_error;
    for (int s = 1; s <= seeds; ++s) {
      try {
        gtamp::nav::MapReport report;
        const auto problem = gtamp::nav::load_navigation_problem(path, static_cast<std::uint64_t>(s), &report);
        if (s == 1)
          for (const auto& w : report.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        gtamp::nav::NavigationOptions o;
        o.seed = static_cast<std::uint64_t>(s);
        if (nodes > 0) o.task_node_limit = nodes;
        if (lanes >= 0) o.max_lanes = lanes;
        if (roadmaps > 0) o.min_roadmaps = roadmaps;
        if (branching > 0) o.region_branching = branching;
        if (per_iteration >= 0) o.regions_per_iteration = per_iteration;
        if (budget > 0) o.deadline = gtamp::Deadline::in(budget);
        const auto r = gtamp::nav::plan_navigation(problem, o);
        total.push_back(r.timings.total);
        roadmap.push_back(r.timings.roadmap);
        task.push_back(r.timings.task_planning);
        motion.push_back(r.timings.motion);
        collision.push_back(r.timings.collision);
        if (per_seed)
          std::printf("  %s seed %d: %.3f s, %s\n", path.substr(path.find_last_of('/') + 1).c_str(), s, r.timings.total,
                      r.found ? ("makespan " + std::to_string(r.plan.makespan()) + " soc " +
                                 std::to_string(r.plan.sum_of_costs()) + " iters " + std::to_string(r.iterations))
                                    .c_str()
                              : r.message.c_str());
        if (!r.found) {
          last_error = r.message;
          continue;
        }
        const auto v = gtamp::nav::validate_navigation_plan(problem, r.plan);
        if (!v.valid) {
          last_error = "invalid: " + v.violations[0];
          continue;
        }
        ++ok;
        makespan.push_back(r.plan.makespan());
        soc.push_back(r.plan.sum_of_costs());
        iters.push_back(r.iterations);
        regions.push_back(r.plan.regions_size());
        int u = 0, c = 0;
        behaviour(problem, r.plan, &u, &c);
        unskilled.push_back(u);
        crossings.push_back(c);
      } catch (const std::exception& e) {
        last_error = e.what();
      }
    }
    std::string name = path.substr(path.find_last_of('/') + 1);
    const double spread = makespan.empty() ? 0 : *std::max_element(makespan.begin(), makespan.end()) / median(makespan);
    std::printf("%-28s %3d/%-3d %8.3f %8.3f %8.3f %8.3f %8.3f %9.3f %7.3f %9.3f %6.1f %5.1f %8.1f %7.1f\n",
                name.c_str(), ok, seeds, median(total), median(roadmap), median(task), median(motion),
                median(collision), median(makespan), spread, median(soc), median(iters), median(regions),
                median(unskilled), median(crossings));
    if (ok < seeds) std::printf("  last failure: %s\n", last_error.c_str());
    std::fflush(stdout);
  }
  return 0;
}
