// Plans a navigation problem with the installed gtamp::navigation: exit 0 only for a valid plan.
#include <cstdio>

#include "gtamp/navigation/planner.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/validator.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: nav_consumer MAP.yaml|PROBLEM.json\n");
    return 2;
  }
  const auto problem = gtamp::nav::load_navigation_problem(argv[1], 1);
  gtamp::nav::NavigationOptions options;
  options.deadline = gtamp::Deadline::in(120);
  const auto result = gtamp::nav::plan_navigation(problem, options);
  if (!result.found) {
    std::printf("no navigation plan: %s\n", result.message.c_str());
    return 1;
  }
  const auto report = gtamp::nav::validate_navigation_plan(problem, result.plan);
  std::printf("navigation plan: makespan %.2f s, %s\n", report.makespan, report.valid ? "valid" : "INVALID");
  return report.valid ? 0 : 1;
}
