// gtamp plan --in-process / --planner ap1|ap2: the planning library called directly, no DDS.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "commands.hpp"
#include "gtamp/baselines/baselines.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/service/protocol.hpp"

namespace gtamp::cli {

int run_plan_in_process(const std::string& problem_path, const std::string& plan_out, double budget, bool first,
                        bool quiet, const std::string& planner, int grounding_threads) {
  const gtamp::Scene scene = gtamp::Scene::load(problem_path);
  const double total = budget > 0 ? budget : scene.settings().time_budget_s;
  const gtamp::Deadline deadline = gtamp::Deadline::in(total);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const auto table = gtamp::compute_predicates(scene, deadline);
  const double predicate_s = elapsed();
  if (!quiet)
    std::fprintf(stderr, "[%7.2fs] predicates computed (%d true instances)\n", predicate_s,
                 table.reachable_pick_size() + table.reachable_place_size() + table.occludes_pick_size() +
                     table.occludes_goal_place_size() + table.enable_goal_handover_size());
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = first;
  options.grounding_threads = std::max(1, grounding_threads);
  options.started = start;  // "first plan after" counts the predicates too
  int last_report = -1;
  options.progress = [&](const gtamp::SearchResult& r, bool improved) {
    if (quiet) return;
    if (improved)
      std::fprintf(stderr, "[%7.2fs] plan: %d time steps, %d objects moved (validated)\n", elapsed(), r.time_steps,
                   r.moved_objects);
    else if (r.stats.iterations / 10 != last_report) {
      last_report = r.stats.iterations / 10;
      std::fprintf(stderr, "[%7.2fs] %d iterations, %d skeletons, %d groundings (%d failed, %d partial, %d complete)\n",
                   elapsed(), r.stats.iterations, r.stats.skeletons_generated, r.stats.groundings,
                   r.stats.grounding_failures, r.stats.grounding_partial, r.stats.grounding_complete);
    }
  };
  const auto result = planner == "ap1"   ? gtamp::plan_ap1(scene, table, options)
                      : planner == "ap2" ? gtamp::plan_ap2(scene, table, options)
                                         : gtamp::search_plan(scene, table, options);
  const double seconds = elapsed();
  if (!result.found) {
    std::printf("no plan found for '%s' in %.2f s (%s): %s\n", scene.problem().name().c_str(), seconds,
                gtamp::service::to_string(result.no_plan_reason).c_str(), result.message.c_str());
    return kRejected;
  }
  if (!plan_out.empty()) gtamp::write_json_file(plan_out, result.plan);
  const auto& st = result.stats;
  std::printf(
      "plan for '%s': %d time steps, %.2f s to execute, %d objects moved; first plan after %.2f s, best after "
      "%.2f s, total %.2f s\n",
      scene.problem().name().c_str(), result.time_steps, result.plan.duration_s(), result.moved_objects,
      result.seconds_to_first, result.seconds_to_best, seconds);
  std::printf(
      "time: predicates %.2f s, MIP %.2f s, grounding %.2f s, validation %.2f s; %d iterations, %d skeletons, "
      "%d groundings\n",
      predicate_s, st.mip_seconds, st.grounding_seconds, st.validation_seconds, st.iterations, st.skeletons_generated,
      st.groundings);
  for (int i = 0; i < result.plan.steps_size(); ++i) {
    std::printf("  step %d [%.2f-%.2f s]:", i + 1, result.plan.steps(i).start_time(), result.plan.steps(i).end_time());
    for (const auto& a : result.plan.steps(i).actions())
      std::printf(" %s %s->%s (%s)", a.object().c_str(), a.pick_robot().c_str(), a.place_robot().c_str(),
                  a.region().c_str());
    std::printf("\n");
  }
  return kOk;
}

}  // namespace gtamp::cli
