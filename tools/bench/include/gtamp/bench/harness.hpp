#pragma once
/// The benchmark harness behind `gtamp bench`: trials of (instance, planner, seed) run as child
/// processes with a hard timeout, summarised in the columns of Tables 1 and 2 of the paper
/// (success rate, planning time, makespan, motion cost) and written as JSON, Markdown and SVG.
#include <cstdint>
#include <string>
#include <vector>

namespace gtamp::bench {

/// Planner names `run_trial` accepts: "ours" (MR-GTAMP), "ap1", "ap2" (Sec. 5.1 baselines).
const std::vector<std::string>& planner_names();

struct TrialSpec {
  std::string instance;    ///< short name used in tables (e.g. "pa5")
  std::string problem;     ///< problem JSON path
  std::string planner;     ///< one of planner_names()
  int trial = 0;           ///< 0-based index within (instance, planner)
  std::uint64_t seed = 0;  ///< planner seed, written into settings.seed
};

struct TrialResult {
  TrialSpec spec;
  bool success = false;    ///< a plan that passed validate_plan, found within the timeout
  bool exhausted = false;  ///< the planner tried every task plan
  bool timed_out = false;  ///< no plan within the timeout (or the child was killed)
  bool crashed = false;    ///< the child process failed (exit code, signal, no result file)
  double planning_s = 0;   ///< predicates + search up to the plan reported (s); wall time when failed
  double predicate_s = 0, mip_s = 0, grounding_s = 0, validation_s = 0;
  int makespan = 0;     ///< time steps of the plan
  int motion_cost = 0;  ///< objects moved by the plan
  /// Ours only: the root's shortest skeleton (time steps, objects moved), 0 when unknown.
  int root_steps = 0, root_moved = 0;
  std::string message;  ///< why it failed, or empty
};

/// Runs one trial in this process: Scene from the file with settings.seed = spec.seed,
/// compute_predicates and the planner under one deadline of `timeout_s`, then validate_plan
/// again. `anytime`: run to the deadline and report the best plan (time to best) instead of
/// stopping at the first. Throws InputError for an unknown planner or a bad problem file.
TrialResult run_trial(const TrialSpec& spec, double timeout_s, bool anytime);

/// Trial results as JSON (one object) and back; `from_json` throws InputError naming `source`.
std::string trial_to_json(const TrialResult& result);
TrialResult trial_from_json(const std::string& json, const std::string& source);

struct RunOptions {
  std::string worker_exe;  ///< an executable that understands `bench-trial` (usually /proc/self/exe)
  std::string work_dir;    ///< where the children write their result files
  double timeout_s = 120;
  double grace_s = 10;  ///< a child still running at timeout + grace is killed (SIGKILL)
  int jobs = 1;         ///< children at once
  bool anytime = false;
  bool verbose = true;  ///< one line per finished trial on stderr
};

/// Runs every trial as a child `worker_exe bench-trial ...`, at most `jobs` at once.
/// Results come back in the order of `trials`.
std::vector<TrialResult> run_trials(const std::vector<TrialSpec>& trials, const RunOptions& options);

struct Summary {
  std::string instance, planner;
  int trials = 0, successes = 0;
  /// Failures: no plan by the deadline; every task plan tried; anything else (the child
  /// crashed, the planner gave up early, or the validator rejected its plan).
  int timeouts = 0, exhausted = 0, other_failures = 0;
  double success_rate = 0;                             ///< percent
  double time_mean = 0, time_se = 0, time_median = 0;  ///< over successful trials (s)
  double makespan_mean = 0, makespan_se = 0;
  double cost_mean = 0, cost_se = 0;
  /// Over the successful trials that know their root skeleton: its mean (time steps, objects
  /// moved), and how many plans match it in both (-1: no trial knows it).
  double root_steps_mean = 0, root_moved_mean = 0;
  int at_root = -1;
  double predicate_mean = 0, mip_mean = 0, grounding_mean = 0;  ///< over all trials (s)
};

/// One row per (instance, planner), in the order they first appear in `results`.
std::vector<Summary> summarize(const std::vector<TrialResult>& results);

/// The whole run as JSON: `meta` (command, timeout, trials ...), `summary` rows and `trials`.
std::string report_json(const std::vector<Summary>& rows, const std::vector<TrialResult>& results,
                        const std::string& command, const RunOptions& options);
/// A Markdown table with the paper's columns plus median time and the time split.
std::string report_markdown(const std::vector<Summary>& rows, const std::string& command, const RunOptions& options);
/// An SVG chart: planning time per instance and planner (log scale), mean with standard error,
/// one dot per successful trial, failed trials as crosses at the timeout.
std::string report_svg(const std::vector<Summary>& rows, const std::vector<TrialResult>& results,
                       const RunOptions& options);

}  // namespace gtamp::bench
