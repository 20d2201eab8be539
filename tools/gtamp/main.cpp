// gtamp: the one command-line entry point.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "gtamp/collision/collision_world.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

using gtamp::cli::kBadInput;
using gtamp::cli::kOk;
using gtamp::cli::kRejected;

int run_check(const std::string& problem_path) {
  const gtamp::Scene scene = gtamp::Scene::load(problem_path);
  std::printf("%s: problem '%s' is well formed: %zu robots, %zu objects (%zu movable), %zu regions, %zu goal terms\n",
              problem_path.c_str(), scene.name().c_str(), scene.robots().size(), scene.objects().size(),
              scene.movable_objects().size(), scene.regions().size(), scene.goal().size());
  for (const auto& r : scene.robots()) {
    const auto& m = *r.model;
    int meshes = 0;
    for (const auto& s : m.shapes()) meshes += s.shape.kind == gtamp::Shape::Kind::kMesh;
    std::string coordinates;
    for (const auto& j : m.joints()) coordinates += (coordinates.empty() ? "" : " ") + j.name;
    std::printf("  robot %s: %s, %d coordinates (%s), chain %s -> %s\n", r.name.c_str(), m.source().c_str(), m.dof(),
                coordinates.c_str(), m.base_link_name().c_str(), m.link_names()[m.tool_link()].c_str());
    std::printf(
        "    %zu links, %zu collision shapes (%d meshes), %zu link pairs checked for self-collision (%s), %s IK\n",
        m.link_names().size(), m.shapes().size(), meshes, gtamp::self_collision_link_pairs(m)->size(),
        m.srdf_disabled_pairs() ? "SRDF" : "computed", m.has_analytic_ik() ? "closed-form (OPW)" : "numeric");
  }
  return kOk;
}

int run_predicates(const std::string& problem_path, const std::string& json_out, int threads) {
  const gtamp::Scene scene = gtamp::Scene::load(problem_path);
  const auto start = std::chrono::steady_clock::now();
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(scene.settings().time_budget_s), threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("# predicate table of '%s' (%zu robots, seed %llu)\n", scene.name().c_str(), scene.robots().size(),
              static_cast<unsigned long long>(scene.settings().seed));
  std::fputs(gtamp::format_predicates(table).c_str(), stdout);
  for (const auto& [robot, s] : table.robot_seconds()) std::printf("# robot %s: %.3f s\n", robot.c_str(), s);
  std::printf("# wall time %.3f s\n", seconds);
  if (!json_out.empty()) gtamp::write_json_file(json_out, table);
  return kOk;
}

int run_validate(const std::string& problem_path, const std::string& plan_path, bool all) {
  const gtamp::Scene scene = gtamp::Scene::load(problem_path);
  gtamp::proto::Plan plan;
  gtamp::read_json_file(plan_path, plan);
  gtamp::ValidatorOptions options;
  options.stop_at_first = !all;
  const auto report = gtamp::validate_plan(scene, plan, options);
  if (report.valid) {
    std::printf("VALID: %d time steps, %.2f s to execute%s, %d objects moved, %d instants checked\n", report.steps,
                report.duration_s, report.timed ? "" : " (untimed: no velocities, acceleration limits not checked)",
                report.objects_moved, report.samples_checked);
    return kOk;
  }
  std::printf("INVALID: %s\n", report.violations.front().to_string().c_str());
  for (std::size_t i = 1; i < report.violations.size(); ++i)
    std::printf("         %s\n", report.violations[i].to_string().c_str());
  return kRejected;
}

int run_cmtg(const std::string& problem_path, const std::vector<std::string>& objects) {
  const gtamp::Scene scene = gtamp::Scene::load(problem_path);
  std::vector<int> targets;
  for (const auto& name : objects) {
    const int o = scene.find_object(name);
    if (o < 0) throw gtamp::InputError(problem_path, "--objects", "no object named '" + name + "'");
    targets.push_back(o);
  }
  if (targets.empty()) targets = gtamp::open_goal_objects(scene);  // the search's root: goals not yet in place
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(scene.settings().time_budget_s));
  std::fputs(gtamp::build_cmtg(scene, table, targets).to_dot(scene).c_str(), stdout);
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gtamp: multi-robot task-and-motion planning"};
  app.require_subcommand(1);
  spdlog::set_level(spdlog::level::warn);
  if (const char* level = std::getenv("GTAMP_LOG")) spdlog::set_level(spdlog::level::from_str(level));

  std::string problem, plan, json_out;
  int threads = 0;
  bool all = false;

  auto* check = app.add_subcommand("check", "Read a problem file and report what it holds");
  check->add_option("problem", problem, "problem JSON")->required();

  auto* predicates = app.add_subcommand("predicates", "Compute and print the predicate table (Sec. 4.1)");
  predicates->add_option("problem", problem, "problem JSON")->required();
  predicates->add_option("--json", json_out, "also write the table as JSON");
  predicates->add_option("--threads", threads, "robots computed at once (default: one thread per robot)");

  auto* validate = app.add_subcommand("validate", "Check a plan against its problem; exit 1 when invalid");
  validate->add_option("problem", problem, "problem JSON")->required();
  validate->add_option("plan", plan, "plan JSON")->required();
  validate->add_flag("--all", all, "report every violation, not only the first");

  auto* cmtg = app.add_subcommand("cmtg", "Print the collaborative manipulation task graph (Alg. 1) as Graphviz DOT");
  cmtg->add_option("problem", problem, "problem JSON")->required();
  std::vector<std::string> cmtg_objects;
  cmtg->add_option("--objects", cmtg_objects, "objects to move (default: the goal objects)")->delimiter(',');

  // Further command groups register here (one line each).
  gtamp::cli::CommandTable commands;
  gtamp::cli::add_service_commands(app, commands);
  gtamp::cli::add_navigation_commands(app, commands);
  gtamp::cli::add_generate_commands(app, commands);
  gtamp::cli::add_bench_commands(app, commands);
  gtamp::cli::add_export_commands(app, commands);
  gtamp::cli::add_view_commands(app, commands);

  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& [sub, run] : commands.entries())
      if (*sub) return run();
    if (*check) return run_check(problem);
    if (*predicates) return run_predicates(problem, json_out, threads);
    if (*validate) return run_validate(problem, plan, all);
    if (*cmtg) return run_cmtg(problem, cmtg_objects);
  } catch (const gtamp::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return gtamp::cli::kInternal;
  }
  return kOk;
}
