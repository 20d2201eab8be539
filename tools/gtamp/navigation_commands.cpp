// `gtamp nav ...` (CBTAMP navigation) and `gtamp render` (SVG of a navigation map / plan).
#include <google/protobuf/util/json_util.h>

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/navigation/pddl.hpp"
#include "gtamp/navigation/planner.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/render.hpp"
#include "gtamp/navigation/validator.hpp"

extern char** environ;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw gtamp::InputError(path, "file", "cannot open");
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

void write_text(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::fputs(text.c_str(), stdout);
    return;
  }
  std::ofstream out(path);
  if (!out) throw gtamp::InputError(path, "file", "cannot write");
  out << text;
}

std::string to_json(const google::protobuf::Message& m) {
  std::string s;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  o.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &s, o);
  return s;
}

// SVG -> PNG through rsvg-convert (Debian's librsvg2-bin), run as a child process.
void write_png(const std::string& path, const std::string& svg) {
  const std::string tmp = path + ".tmp.svg";
  write_text(tmp, svg);
  std::vector<std::string> argv_s = {"rsvg-convert", "--format=png", "--output=" + path, tmp};
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  const int spawned = posix_spawnp(&pid, "rsvg-convert", nullptr, nullptr, argv.data(), environ);
  if (spawned == 0) waitpid(pid, &status, 0);
  std::remove(tmp.c_str());
  if (spawned != 0)
    throw std::runtime_error("cannot run rsvg-convert (install librsvg2-bin): " + std::string(std::strerror(spawned)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("rsvg-convert failed writing " + path);
}

gtamp::proto::NavigationPlan read_plan(const std::string& path) {
  gtamp::proto::NavigationPlan plan;
  const auto status = google::protobuf::util::JsonStringToMessage(read_text(path), &plan);
  if (!status.ok()) throw gtamp::InputError(path, "json", std::string(status.message()));
  return plan;
}

/// The problem of `path`; the loader's warnings (and, with `say_drawn`, what a random: block
/// drew) go to stderr.
gtamp::proto::NavigationProblem load_problem(const std::string& path, std::uint64_t seed, bool say_drawn = false) {
  gtamp::nav::MapReport report;
  auto problem = gtamp::nav::load_navigation_problem(path, seed, &report);
  for (const auto& w : report.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (say_drawn && !report.drawn.empty()) std::fprintf(stderr, "%s: %s\n", path.c_str(), report.drawn.c_str());
  return problem;
}

struct NavArgs {
  std::string problem, plan, output, optic, reference;
  std::uint64_t seed = 1;
  double budget = 0;
  int iterations = 15;
  int lanes = 2;
  int roadmaps = 12;
  int region_branching = 1;
  bool quiet = false, late = false, no_roadmap = false;
  std::string variant = "both";
};

}  // namespace

void gtamp::cli::add_navigation_commands(CLI::App& app, gtamp::cli::CommandTable& commands) {
  auto args = std::make_shared<NavArgs>();
  auto* nav = app.add_subcommand("nav", "CBTAMP (Lee and Long): conflict-based multi-robot multi-goal navigation");
  nav->require_subcommand(1);

  auto* plan_cmd =
      nav->add_subcommand("plan", "Plan a map (authors' YAML) or NavigationProblem JSON; writes a validated plan");
  plan_cmd->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  plan_cmd->add_option("-o,--output", args->output, "plan JSON");
  plan_cmd->add_option("--seed", args->seed, "seed (roadmap, random maps, region picks)");
  plan_cmd->add_option("--budget", args->budget, "time budget in s (default none)");
  plan_cmd->add_option("--iterations", args->iterations, "Alg. 3 iteration limit per domain variant");
  plan_cmd->add_option("--variant", args->variant, "early, late or both")
      ->check(CLI::IsMember({"early", "late", "both"}));
  plan_cmd
      ->add_option("--lanes", args->lanes,
                   "lanes per wide collision region (its capacity); 0 or 1: one token per region")
      ->check(CLI::NonNegativeNumber);
  plan_cmd
      ->add_option("--roadmaps", args->roadmaps,
                   "roadmaps drawn (on as many threads as there are cores), the best plan wins (default 12)")
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--region-branching", args->region_branching,
                   "alternatives per set of collision regions, searched best first (default 1: the paper's loop)")
      ->check(CLI::PositiveNumber);
  plan_cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  commands.add(plan_cmd, [args] {
    const auto problem = load_problem(args->problem, args->seed);
    gtamp::nav::NavigationOptions o;
    o.seed = args->seed;
    o.max_iterations = args->iterations;
    o.max_lanes = args->lanes;
    o.min_roadmaps = args->roadmaps;
    o.region_branching = args->region_branching;
    o.early_release = args->variant != "late";
    o.late_release = args->variant != "early";
    if (args->budget > 0) o.deadline = gtamp::Deadline::in(args->budget);
    if (!args->quiet)
      o.progress = [](const std::string& v, int it, double makespan, int conflicts) {
        std::fprintf(stderr, "[%s] iteration %d: makespan %.3f s, %d conflicts\n", v.c_str(), it, makespan, conflicts);
      };
    const auto r = gtamp::nav::plan_navigation(problem, o);
    const auto& t = r.timings;
    if (!r.found) {
      std::printf("no plan for '%s': %s (%.3f s)\n", problem.name().c_str(), r.message.c_str(), t.total);
      return static_cast<int>(gtamp::cli::kRejected);
    }
    const auto v = gtamp::nav::validate_navigation_plan(problem, r.plan);
    if (!v.valid) {
      std::printf("INTERNAL: the plan for '%s' fails validation: %s\n", problem.name().c_str(),
                  v.violations[0].c_str());
      return static_cast<int>(gtamp::cli::kInternal);
    }
    std::fputs(r.plan.listing().c_str(), stdout);
    std::printf(
        "plan for '%s': makespan %.3f s, sum of costs %.3f s, %s release, %d iterations, %zu regions; validated\n",
        problem.name().c_str(), r.plan.makespan(), r.plan.sum_of_costs(), r.plan.domain_variant().c_str(), r.iterations,
        static_cast<std::size_t>(r.plan.regions_size()));
    std::printf("time %.3f s: roadmap %.3f (%d nodes), task planning %.3f, motion %.3f, collision detection %.3f\n",
                t.total, t.roadmap, r.roadmap_nodes, t.task_planning, t.motion, t.collision);
    if (r.task_search_exact)
      std::printf("task search: exact (the task plan's makespan %.3f s is the least on its abstraction)\n",
                  r.task_makespan);
    else
      std::printf(
          "task search: stopped at its node limit; task plan makespan %.3f s, lower bound %.3f s (gap %.1f%%)\n",
          r.task_makespan, r.task_bound,
          r.task_makespan > 0 ? 100.0 * (r.task_makespan - r.task_bound) / r.task_makespan : 0.0);
    if (!args->output.empty()) write_text(args->output, to_json(r.plan));
    return static_cast<int>(gtamp::cli::kOk);
  });

  auto* convert =
      nav->add_subcommand("convert", "Write a map (YAML, random: block drawn with --seed) as NavigationProblem JSON");
  convert->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  convert->add_option("-o,--output", args->output, "problem JSON (default stdout)");
  convert->add_option("--seed", args->seed, "seed of a random: map");
  commands.add(convert, [args] {
    write_text(args->output, to_json(load_problem(args->problem, args->seed, true)));
    return static_cast<int>(gtamp::cli::kOk);
  });

  auto* validate = nav->add_subcommand("validate", "Check a navigation plan against its map; exit 1 when invalid");
  validate->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  validate->add_option("plan", args->plan, "plan JSON")->required();
  validate->add_option("--seed", args->seed, "seed of a random: map");
  commands.add(validate, [args] {
    const auto problem = load_problem(args->problem, args->seed);
    const auto v = gtamp::nav::validate_navigation_plan(problem, read_plan(args->plan));
    if (v.valid) {
      std::printf("VALID: makespan %.3f s, smallest clearance between robots %.3f m\n", v.makespan, v.min_separation);
      return static_cast<int>(gtamp::cli::kOk);
    }
    for (const auto& m : v.violations) std::printf("INVALID: %s\n", m.c_str());
    return static_cast<int>(gtamp::cli::kRejected);
  });

  auto* pddl = nav->add_subcommand("pddl", "Write the PDDL domain and problem of a planned map (for OPTIC)");
  pddl->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  pddl->add_option("plan", args->plan, "plan JSON written by 'gtamp nav plan' (its regions and waypoints)")->required();
  pddl->add_option("-o,--output", args->output, "prefix: writes PREFIX-domain.pddl and PREFIX-problem.pddl")
      ->required();
  pddl->add_option("--seed", args->seed, "seed of a random: map");
  pddl->add_flag("--late", args->late, "the late-release domain (default early)");
  commands.add(pddl, [args] {
    const auto problem = load_problem(args->problem, args->seed);
    const auto plan = read_plan(args->plan);
    write_text(args->output + "-domain.pddl", gtamp::nav::pddl_domain(args->late));
    write_text(args->output + "-problem.pddl", gtamp::nav::pddl_problem(problem, plan.abstraction()));
    std::printf("wrote %s-domain.pddl and %s-problem.pddl (%d waypoints, %d regions)\n", args->output.c_str(),
                args->output.c_str(), plan.abstraction().waypoints_size(), plan.abstraction().num_regions());
    return static_cast<int>(gtamp::cli::kOk);
  });

  auto* import =
      nav->add_subcommand("import-plan", "Turn an OPTIC plan (Listing 2 syntax) into a plan JSON and validate it");
  import->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  import->add_option("reference", args->reference, "plan JSON the PDDL problem was written from")->required();
  import->add_option("optic", args->optic, "OPTIC plan text")->required();
  import->add_option("-o,--output", args->output, "plan JSON");
  import->add_option("--seed", args->seed, "seed of a random: map");
  commands.add(import, [args] {
    const auto problem = load_problem(args->problem, args->seed);
    const auto plan =
        gtamp::nav::import_optic_plan(problem, read_plan(args->reference), read_text(args->optic), args->optic);
    const auto v = gtamp::nav::validate_navigation_plan(problem, plan, 5e-3);  // plan times have 3 decimals
    if (!args->output.empty()) write_text(args->output, to_json(plan));
    if (v.valid) {
      std::printf("imported %d actions; VALID: makespan %.3f s\n", plan.actions_size(), v.makespan);
      return static_cast<int>(gtamp::cli::kOk);
    }
    for (const auto& m : v.violations) std::printf("INVALID: %s\n", m.c_str());
    return static_cast<int>(gtamp::cli::kRejected);
  });

  auto* render =
      app.add_subcommand("render", "Top-down SVG (or PNG: -o X.png) of a navigation map and optionally its plan");
  render->add_option("problem", args->problem, "map YAML or problem JSON")->required();
  render->add_option("plan", args->plan, "plan JSON (roadmap, regions, trajectories)");
  render->add_option("-o,--output", args->output, "SVG file, or PNG when it ends in .png (default: SVG on stdout)");
  render->add_option("--seed", args->seed, "seed of a random: map");
  render->add_flag("--no-roadmap", args->no_roadmap, "leave the roadmap out");
  commands.add(render, [args] {
    const auto problem = load_problem(args->problem, args->seed);
    gtamp::proto::NavigationPlan plan;
    if (!args->plan.empty()) plan = read_plan(args->plan);
    gtamp::nav::RenderOptions options;
    options.roadmap = !args->no_roadmap;
    const std::string svg = gtamp::nav::render_svg(problem, args->plan.empty() ? nullptr : &plan, options);
    const auto& out = args->output;
    if (out.size() > 4 && out.compare(out.size() - 4, 4, ".png") == 0) {
      write_png(out, svg);
      return static_cast<int>(gtamp::cli::kOk);
    }
    write_text(out, svg);
    return static_cast<int>(gtamp::cli::kOk);
  });
}
