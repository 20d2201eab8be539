// The benchmark harness: child processes per trial, statistics, JSON/Markdown/SVG reports.
#include "gtamp/bench/harness.hpp"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "gtamp/baselines/baselines.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/validator/validator.hpp"

extern char** environ;

namespace gtamp::bench {
namespace {

using Clock = std::chrono::steady_clock;
using google::protobuf::Struct;
using google::protobuf::Value;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string dir_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void put(Struct& s, const std::string& key, double v) { (*s.mutable_fields())[key].set_number_value(v); }
void put(Struct& s, const std::string& key, const std::string& v) { (*s.mutable_fields())[key].set_string_value(v); }
void put_bool(Struct& s, const std::string& key, bool v) { (*s.mutable_fields())[key].set_bool_value(v); }

std::string to_json_text(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  o.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(m, &out, o).ok())
    throw std::runtime_error("bench: JSON output failed");
  return out;
}

Struct trial_struct(const TrialResult& r) {
  Struct s;
  put(s, "instance", r.spec.instance);
  put(s, "problem", r.spec.problem);
  put(s, "planner", r.spec.planner);
  put(s, "trial", r.spec.trial);
  put(s, "seed", static_cast<double>(r.spec.seed));
  put_bool(s, "success", r.success);
  put_bool(s, "exhausted", r.exhausted);
  put_bool(s, "timed_out", r.timed_out);
  put_bool(s, "crashed", r.crashed);
  put(s, "planning_s", r.planning_s);
  put(s, "predicate_s", r.predicate_s);
  put(s, "mip_s", r.mip_s);
  put(s, "grounding_s", r.grounding_s);
  put(s, "validation_s", r.validation_s);
  put(s, "makespan", r.makespan);
  put(s, "motion_cost", r.motion_cost);
  put(s, "root_steps", r.root_steps);
  put(s, "root_moved", r.root_moved);
  put(s, "message", r.message);
  return s;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}
// Standard error of the mean (sample standard deviation / sqrt(n)); 0 below two samples.
double std_error(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / (v.size() - 1)) / std::sqrt(static_cast<double>(v.size()));
}
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
std::string fmt2(const char* f, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"ours", "ap1", "ap2"};
  return names;
}

TrialResult run_trial(const TrialSpec& spec, double timeout_s, bool anytime) {
  TrialResult r;
  r.spec = spec;
  using Planner = SearchResult (*)(const Scene&, const proto::PredicateTable&, const SearchOptions&);
  Planner planner = nullptr;
  if (spec.planner == "ours")
    planner = &search_plan;
  else if (spec.planner == "ap1")
    planner = &plan_ap1;
  else if (spec.planner == "ap2")
    planner = &plan_ap2;
  else
    throw InputError("bench", "--planner", "unknown planner '" + spec.planner + "' (known: ours, ap1, ap2)");
  proto::Problem problem;
  read_json_file(spec.problem, problem);
  problem.mutable_settings()->set_seed(spec.seed);
  const Scene scene = Scene::from_proto(problem, spec.problem, dir_of(spec.problem));

  // The clock starts before the predicates: planning time includes them, as in the paper.
  const auto start = Clock::now();
  const Deadline deadline = Deadline::in(timeout_s);
  const auto table = compute_predicates(scene, deadline);
  r.predicate_s = since(start);
  SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = !anytime;
  options.started = start;  // the result's plan times count the predicates
  const SearchResult result = planner(scene, table, options);
  const double search_s = since(start) - r.predicate_s;
  r.mip_s = result.stats.mip_seconds;
  r.grounding_s = result.stats.grounding_seconds;
  r.validation_s = result.stats.validation_seconds;
  r.exhausted = result.exhausted;
  r.root_steps = result.root_skeleton_steps, r.root_moved = result.root_skeleton_moved;
  if (result.found) {
    // With stop_at_first the search returns at its first plan; anytime runs report the time
    // at which the best plan was found.
    r.planning_s = anytime && result.seconds_to_best > 0 ? result.seconds_to_best : r.predicate_s + search_s;
    // Only plans the independent validator accepts count, whatever the planner says.
    const auto report = validate_plan(scene, result.plan);
    if (!report.valid) {
      r.message = "plan rejected by the validator: " + report.violations.front().to_string();
    } else if (r.planning_s > timeout_s) {
      r.timed_out = true;
      r.message = "plan found after the timeout";
    } else {
      r.success = true;
      r.makespan = result.time_steps;
      r.motion_cost = result.moved_objects;
    }
  } else {
    r.planning_s = r.predicate_s + search_s;
    // A search cut by the deadline is a timeout even when it calls itself exhausted (the MIP
    // returns no skeleton when its time runs out).
    r.timed_out = deadline.expired();
    r.exhausted = result.exhausted && !r.timed_out;
    r.message = result.message.empty() ? "no plan" : result.message;
  }
  return r;
}

std::string trial_to_json(const TrialResult& result) { return to_json_text(trial_struct(result)); }

TrialResult trial_from_json(const std::string& json, const std::string& source) {
  Struct s;
  if (!google::protobuf::util::JsonStringToMessage(json, &s).ok())
    throw InputError(source, "", "not a trial result JSON");
  const auto& f = s.fields();
  auto num = [&](const char* k) {
    const auto it = f.find(k);
    if (it == f.end() || it->second.kind_case() != Value::kNumberValue)
      throw InputError(source, k, "missing or not a number");
    return it->second.number_value();
  };
  auto str = [&](const char* k) {
    const auto it = f.find(k);
    return it == f.end() ? std::string() : it->second.string_value();
  };
  auto flag = [&](const char* k) {
    const auto it = f.find(k);
    return it != f.end() && it->second.bool_value();
  };
  TrialResult r;
  r.spec.instance = str("instance");
  r.spec.problem = str("problem");
  r.spec.planner = str("planner");
  r.spec.trial = static_cast<int>(num("trial"));
  r.spec.seed = static_cast<std::uint64_t>(num("seed"));
  r.success = flag("success"), r.exhausted = flag("exhausted"), r.timed_out = flag("timed_out"),
  r.crashed = flag("crashed");
  r.planning_s = num("planning_s"), r.predicate_s = num("predicate_s"), r.mip_s = num("mip_s");
  r.grounding_s = num("grounding_s"), r.validation_s = num("validation_s");
  r.makespan = static_cast<int>(num("makespan")), r.motion_cost = static_cast<int>(num("motion_cost"));
  r.root_steps = static_cast<int>(num("root_steps")), r.root_moved = static_cast<int>(num("root_moved"));
  r.message = str("message");
  return r;
}

std::vector<TrialResult> run_trials(const std::vector<TrialSpec>& trials, const RunOptions& options) {
  namespace fs = std::filesystem;
  fs::create_directories(options.work_dir);
  struct Running {
    pid_t pid;
    std::size_t index;
    Clock::time_point start;
    bool killed = false;
  };
  std::vector<TrialResult> results(trials.size());
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  auto result_file = [&](std::size_t i) {
    const auto& t = trials[i];
    return (fs::path(options.work_dir) / (t.instance + "_" + t.planner + "_" + std::to_string(t.trial) + ".json"))
        .string();
  };
  auto finish = [&](const Running& run, int status) {
    const auto& spec = trials[run.index];
    TrialResult r;
    const std::string file = result_file(run.index);
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    if (!run.killed && WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1) && in) {
      r = trial_from_json(text.str(), file);
    } else {
      r.spec = spec;
      r.planning_s = since(run.start);
      if (run.killed) {
        r.timed_out = true;
        r.message = "killed after timeout + grace";
      } else {
        r.crashed = true;
        r.message = WIFSIGNALED(status) ? "worker died of signal " + std::to_string(WTERMSIG(status))
                                        : "worker exit code " + std::to_string(WEXITSTATUS(status));
      }
    }
    results[run.index] = r;
    ++done;
    if (options.verbose)
      std::fprintf(
          stderr, "[%zu/%zu] %s %s trial %d seed %llu: %s %.2f s%s%s\n", done, trials.size(), spec.instance.c_str(),
          spec.planner.c_str(), spec.trial, static_cast<unsigned long long>(spec.seed), r.success ? "ok" : "FAILED",
          r.planning_s,
          r.success
              ? (", " + std::to_string(r.makespan) + " steps, " + std::to_string(r.motion_cost) + " moved").c_str()
              : "",
          r.success ? "" : (" (" + r.message.substr(0, 120) + ")").c_str());
  };
  const int jobs = std::max(1, options.jobs);
  while (done < trials.size()) {
    while (next < trials.size() && static_cast<int>(running.size()) < jobs) {
      const auto& t = trials[next];
      const std::string file = result_file(next);
      fs::remove(file);
      std::vector<std::string> args = {options.worker_exe, "bench-trial",
                                       "--problem",        t.problem,
                                       "--instance",       t.instance,
                                       "--planner",        t.planner,
                                       "--trial",          std::to_string(t.trial),
                                       "--seed",           std::to_string(t.seed),
                                       "--timeout",        fmt("%.3f", options.timeout_s),
                                       "--result",         file};
      if (options.anytime) args.push_back("--anytime");
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, options.worker_exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw std::runtime_error("bench: cannot start " + options.worker_exe);
      running.push_back({pid, next, Clock::now()});
      ++next;
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t got = waitpid(it->pid, &status, WNOHANG);
      if (got == it->pid) {
        finish(*it, status);
        it = running.erase(it);
        reaped = true;
        continue;
      }
      if (!it->killed && since(it->start) > options.timeout_s + options.grace_s) {
        kill(it->pid, SIGKILL);  // the child overran its own deadline: it counts as a timeout
        it->killed = true;
      }
      ++it;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return results;
}

std::vector<Summary> summarize(const std::vector<TrialResult>& results) {
  std::vector<Summary> rows;
  std::map<std::pair<std::string, std::string>, std::vector<const TrialResult*>> groups;
  for (const auto& r : results) {
    const auto key = std::make_pair(r.spec.instance, r.spec.planner);
    if (!groups.count(key)) rows.push_back({r.spec.instance, r.spec.planner});
    groups[key].push_back(&r);
  }
  for (auto& row : rows) {
    const auto& g = groups[{row.instance, row.planner}];
    std::vector<double> times, spans, costs, root_spans, root_costs;
    double pred = 0, mip = 0, ground = 0;
    for (const auto* r : g) {
      ++row.trials;
      if (r->success) {
        ++row.successes;
        times.push_back(r->planning_s), spans.push_back(r->makespan), costs.push_back(r->motion_cost);
        if (r->root_steps > 0) {
          root_spans.push_back(r->root_steps), root_costs.push_back(r->root_moved);
          row.at_root = std::max(row.at_root, 0) + (r->makespan == r->root_steps && r->motion_cost == r->root_moved);
        }
      } else if (r->timed_out) {
        ++row.timeouts;
      } else if (r->exhausted) {
        ++row.exhausted;
      } else {
        ++row.other_failures;  // crashed, gave up early, or the validator rejected the plan
      }
      pred += r->predicate_s, mip += r->mip_s, ground += r->grounding_s;
    }
    row.success_rate = row.trials ? 100.0 * row.successes / row.trials : 0.0;
    row.time_mean = mean(times), row.time_se = std_error(times), row.time_median = median(times);
    row.makespan_mean = mean(spans), row.makespan_se = std_error(spans);
    row.cost_mean = mean(costs), row.cost_se = std_error(costs);
    row.root_steps_mean = mean(root_spans), row.root_moved_mean = mean(root_costs);
    if (row.trials)
      row.predicate_mean = pred / row.trials, row.mip_mean = mip / row.trials, row.grounding_mean = ground / row.trials;
  }
  return rows;
}

std::string report_json(const std::vector<Summary>& rows, const std::vector<TrialResult>& results,
                        const std::string& command, const RunOptions& options) {
  Struct root;
  Struct meta;
  put(meta, "command", command);
  put(meta, "timeout_s", options.timeout_s);
  put(meta, "jobs", options.jobs);
  put_bool(meta, "anytime", options.anytime);
  put(meta, "hardware_threads", static_cast<double>(std::thread::hardware_concurrency()));
  *(*root.mutable_fields())["meta"].mutable_struct_value() = meta;
  auto* summary = (*root.mutable_fields())["summary"].mutable_list_value();
  for (const auto& r : rows) {
    Struct s;
    put(s, "instance", r.instance);
    put(s, "planner", r.planner);
    put(s, "trials", r.trials);
    put(s, "successes", r.successes);
    put(s, "success_rate", r.success_rate);
    put(s, "timeouts", r.timeouts);
    put(s, "exhausted", r.exhausted);
    put(s, "other_failures", r.other_failures);
    put(s, "planning_time_mean_s", r.time_mean);
    put(s, "planning_time_se_s", r.time_se);
    put(s, "planning_time_median_s", r.time_median);
    put(s, "makespan_mean", r.makespan_mean);
    put(s, "makespan_se", r.makespan_se);
    put(s, "motion_cost_mean", r.cost_mean);
    put(s, "motion_cost_se", r.cost_se);
    if (r.at_root >= 0) {
      put(s, "root_skeleton_steps_mean", r.root_steps_mean);
      put(s, "root_skeleton_moved_mean", r.root_moved_mean);
      put(s, "plans_at_root_skeleton", r.at_root);
    }
    put(s, "predicate_mean_s", r.predicate_mean);
    put(s, "mip_mean_s", r.mip_mean);
    put(s, "grounding_mean_s", r.grounding_mean);
    *summary->add_values()->mutable_struct_value() = s;
  }
  auto* trials = (*root.mutable_fields())["trials"].mutable_list_value();
  for (const auto& r : results) *trials->add_values()->mutable_struct_value() = trial_struct(r);
  return to_json_text(root);
}

std::string report_markdown(const std::vector<Summary>& rows, const std::string& command, const RunOptions& options) {
  std::ostringstream md;
  md << "`" << command << "`\n\n";
  md << "Timeout " << fmt("%g", options.timeout_s) << " s per trial, " << options.jobs
     << " trials at once. Planning time: predicates + search to the "
     << (options.anytime ? "best plan within the timeout" : "first validated plan")
     << "; mean (± standard error) and median over the successful trials. Makespan: time steps; motion cost: "
        "objects moved. The time split is the mean over all trials. Root skeleton (ours): the root's shortest "
        "skeleton, time steps / objects moved, the least the predicates' task graph allows, and how many "
        "plans match it.\n\n";
  md << "| instance | planner | success % | planning time s | median s | makespan | motion cost | failures "
        "(timeout/exhausted/other) | predicates s | MIP s | grounding s | root skeleton (plans at it) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    md << "| " << r.instance << " | " << r.planner << " | " << fmt("%.1f", r.success_rate) << " (" << r.successes << "/"
       << r.trials << ") | ";
    if (r.successes > 0) {
      md << fmt2("%.2f (±%.2f)", r.time_mean, r.time_se) << " | " << fmt("%.2f", r.time_median) << " | "
         << fmt2("%.1f (±%.1f)", r.makespan_mean, r.makespan_se) << " | "
         << fmt2("%.1f (±%.1f)", r.cost_mean, r.cost_se);
    } else {
      md << "N/A | N/A | N/A | N/A";
    }
    md << " | " << r.timeouts << "/" << r.exhausted << "/" << r.other_failures << " | " << fmt("%.2f", r.predicate_mean)
       << " | " << fmt("%.2f", r.mip_mean) << " | " << fmt("%.2f", r.grounding_mean) << " | "
       << (r.at_root < 0 ? std::string("-")
                         : fmt2("%.1f / %.1f", r.root_steps_mean, r.root_moved_mean) + " (" +
                               std::to_string(r.at_root) + "/" + std::to_string(r.successes) + ")")
       << " |\n";
  }
  return md.str();
}

std::string report_svg(const std::vector<Summary>& rows, const std::vector<TrialResult>& results,
                       const RunOptions& options) {
  std::vector<std::string> instances, planners;
  for (const auto& r : rows) {
    if (std::find(instances.begin(), instances.end(), r.instance) == instances.end()) instances.push_back(r.instance);
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
  }
  const double left = 70, top = 40, plot_h = 300, group_w = 40.0 * std::max<std::size_t>(planners.size(), 1) + 30;
  const double width = std::max(680.0, left + group_w * std::max<std::size_t>(instances.size(), 1) + 150);
  const double height = top + plot_h + 60;
  // Log scale from 0.01 s to the timeout (rounded up to a power of ten).
  const double lo = -2, hi = std::ceil(std::log10(std::max(options.timeout_s, 1.0)));
  auto ypos = [&](double s) {
    const double l = std::clamp(std::log10(std::max(s, 1e-2)), lo, hi);
    return top + plot_h * (hi - l) / (hi - lo);
  };
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"};
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"10\" y=\"16\" font-size=\"14\">Planning time per instance and planner (s, log scale)</text>\n"
      << "<text x=\"10\" y=\"32\" font-size=\"11\">bar: mean of the successful trials; whisker: standard error; "
      << "dot: one trial; x: failed trial; dashed: timeout</text>\n";
  for (int e = static_cast<int>(lo); e <= static_cast<int>(hi); ++e) {
    const double y = ypos(std::pow(10.0, e));
    svg << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << width - 150 << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
        << fmt("%g", std::pow(10.0, e)) << "</text>\n";
  }
  const double ty = ypos(options.timeout_s);
  svg << "<line x1=\"" << left << "\" y1=\"" << ty << "\" x2=\"" << width - 150 << "\" y2=\"" << ty
      << "\" stroke=\"#d62728\" stroke-dasharray=\"4 3\"/>\n";
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const double gx = left + 15 + group_w * i;
    svg << "<text x=\"" << gx + (group_w - 30) / 2 << "\" y=\"" << top + plot_h + 20 << "\" text-anchor=\"middle\">"
        << instances[i] << "</text>\n";
    for (std::size_t p = 0; p < planners.size(); ++p) {
      const double x = gx + 40.0 * p;
      const char* color = colors[p % 5];
      for (const auto& r : rows) {
        if (r.instance != instances[i] || r.planner != planners[p] || r.successes == 0) continue;
        const double y = ypos(r.time_mean);
        svg << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"30\" height=\"" << top + plot_h - y << "\" fill=\""
            << color << "\" fill-opacity=\"0.5\"/>\n";
        svg << "<line x1=\"" << x + 15 << "\" y1=\"" << ypos(r.time_mean + r.time_se) << "\" x2=\"" << x + 15
            << "\" y2=\"" << ypos(std::max(r.time_mean - r.time_se, 1e-2)) << "\" stroke=\"black\"/>\n";
        svg << "<text x=\"" << x + 15 << "\" y=\"" << top + plot_h + 35 << "\" text-anchor=\"middle\" font-size=\"10\">"
            << fmt("%.0f%%", r.success_rate) << "</text>\n";
      }
      for (const auto& t : results) {
        if (t.spec.instance != instances[i] || t.spec.planner != planners[p]) continue;
        const double jx = x + 5 + 20.0 * ((t.spec.trial * 7) % 10) / 10.0;
        if (t.success) {
          svg << "<circle cx=\"" << jx << "\" cy=\"" << ypos(t.planning_s) << "\" r=\"2.5\" fill=\"" << color
              << "\"/>\n";
        } else {
          const double y = ty;
          svg << "<path d=\"M" << jx - 3 << " " << y - 3 << " l6 6 m0 -6 l-6 6\" stroke=\"" << color << "\"/>\n";
        }
      }
    }
  }
  for (std::size_t p = 0; p < planners.size(); ++p) {
    const double y = top + 20 + 20.0 * p;
    svg << "<rect x=\"" << width - 130 << "\" y=\"" << y - 10 << "\" width=\"12\" height=\"12\" fill=\""
        << colors[p % 5] << "\"/>\n<text x=\"" << width - 112 << "\" y=\"" << y << "\">" << planners[p] << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace gtamp::bench
