// `gtamp export`: a validated plan as CSV samples, ROS-style JSON trajectories or ABB RAPID.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/execution/export.hpp"
#include "gtamp/execution/plan_clock.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

struct ExportArgs {
  std::string problem, plan, format, output;
  gtamp::execution::ExportOptions options;
};

std::string format_list() {
  std::string s;
  for (const auto& f : gtamp::execution::format_names()) s += (s.empty() ? "" : ", ") + f;
  return s;
}

/// The validator's first violation as an input error: format violations (unknown robots,
/// objects, joints) mean the plan is for another problem.
void require_valid(const gtamp::Scene& scene, const gtamp::proto::Plan& plan, const std::string& plan_path) {
  const auto report = gtamp::validate_plan(scene, plan);
  if (report.valid) return;
  const auto& v = report.violations.front();
  const std::string what = v.kind == "format" ? "the plan does not belong to this problem: " : "the plan is invalid: ";
  throw gtamp::InputError(plan_path, "plan", what + v.to_string());
}

/// What the exported samples show of each robot: its fastest joint and its hardest
/// acceleration against their limits, and how long robots move at the same time.
void print_motion_summary(const gtamp::Scene& scene, const gtamp::execution::PlanClock& clock, double rate) {
  const int n = clock.robot_count();
  const double dt = 1.0 / rate;
  std::vector<double> moving_s(static_cast<std::size_t>(n), 0.0);
  double together_s = 0.0;
  for (int r = 0; r < n; ++r) {
    const auto& robot = scene.robots()[static_cast<std::size_t>(r)];
    double v_ratio = 0, a_ratio = 0;
    int v_joint = 0, a_joint = 0;
    Eigen::VectorXd previous = clock.velocity(r, 0.0);
    for (double t = dt; t <= clock.duration() + 1e-9; t += dt) {
      const Eigen::VectorXd v = clock.velocity(r, t);
      for (int j = 0; j < v.size(); ++j) {
        const double vr = std::abs(v[j]) / robot.max_velocity[j],
                     ar = std::abs(v[j] - previous[j]) / dt / robot.max_acceleration[j];
        if (vr > v_ratio) v_ratio = vr, v_joint = j;
        if (ar > a_ratio) a_ratio = ar, a_joint = j;
      }
      if (v.cwiseAbs().maxCoeff() > 1e-9) moving_s[static_cast<std::size_t>(r)] += dt;
      previous = v;
    }
    const auto& joints = robot.model->joints();
    std::printf(
        "  %s: fastest joint %s at %.0f%% of its velocity limit, hardest acceleration %s at %.0f%% of its "
        "limit, moving %.2f s\n",
        robot.name.c_str(), joints[static_cast<std::size_t>(v_joint)].name.c_str(), 100 * v_ratio,
        joints[static_cast<std::size_t>(a_joint)].name.c_str(), 100 * a_ratio, moving_s[static_cast<std::size_t>(r)]);
  }
  for (double t = dt; t <= clock.duration() + 1e-9; t += dt) {
    int moving = 0;
    for (int r = 0; r < n; ++r) moving += clock.velocity(r, t).cwiseAbs().maxCoeff() > 1e-9;
    if (moving >= 2) together_s += dt;
  }
  std::printf("  two or more robots moving at once: %.2f s of %.2f s\n", together_s, clock.duration());
}

int run_export(const ExportArgs& a) {
  const auto format = gtamp::execution::parse_format(a.format);
  if (!format)
    throw gtamp::InputError("command line", "--format", "unknown format '" + a.format + "'; formats: " + format_list());
  if (!(a.options.rate_hz > 0.0)) throw gtamp::InputError("command line", "--rate", "must be a positive number of Hz");
  const gtamp::Scene scene = gtamp::Scene::load(a.problem);
  gtamp::proto::Plan plan;
  gtamp::read_json_file(a.plan, plan);
  require_valid(scene, plan, a.plan);
  const gtamp::execution::PlanClock clock(scene, plan);
  const auto files = gtamp::execution::export_plan(scene, clock, *format, a.output, a.options);
  std::printf("%s: %zu files in %s (plan of %zu steps, %.3f s)\n", a.format.c_str(), files.size(), a.output.c_str(),
              clock.steps().size(), clock.duration());
  print_motion_summary(scene, clock, a.options.rate_hz);
  return gtamp::cli::kOk;
}

}  // namespace

void gtamp::cli::add_export_commands(CLI::App& app, gtamp::cli::CommandTable& commands) {
  auto args = std::make_shared<ExportArgs>();
  auto* sub = app.add_subcommand(
      "export", "Write a validated plan for execution: csv, trajectory-json or rapid (docs/exports.md)");
  sub->add_option("problem", args->problem, "problem JSON")->required();
  sub->add_option("plan", args->plan, "plan JSON")->required();
  sub->add_option("--format", args->format, "csv, trajectory-json or rapid")->required();
  sub->add_option("-o,--output", args->output, "output folder (created when missing)")->required();
  sub->add_option("--rate", args->options.rate_hz, "csv: samples per second (default 100)");
  sub->add_option("--rapid-robots", args->options.rapid_robots, "rapid: robots to export (default: ABB arms)")
      ->delimiter(',');
  sub->add_option("--rapid-tasks", args->options.rapid_tasks,
                  "rapid: controller task of each (default T_ROB1, T_ROB2, ...)")
      ->delimiter(',');
  commands.add(sub, [args] { return run_export(*args); });
}
