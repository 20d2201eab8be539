// Plans a problem with the installed gtamp library and checks the plan: exit 0 only for a valid plan.
#include <cstdio>

#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/validator/validator.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer PROBLEM.json\n");
    return 2;
  }
  const gtamp::Scene scene = gtamp::Scene::load(argv[1]);
  const gtamp::Deadline deadline = gtamp::Deadline::in(120);
  const auto table = gtamp::compute_predicates(scene, deadline);
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = true;
  const auto result = gtamp::search_plan(scene, table, options);
  if (!result.found) {
    std::printf("no plan: %s\n", result.message.c_str());
    return 1;
  }
  const auto report = gtamp::validate_plan(scene, result.plan);
  std::printf("plan: %d time steps, %d objects moved, %s\n", result.time_steps, result.moved_objects,
              report.valid ? "valid" : "INVALID");
  return report.valid ? 0 : 1;
}
