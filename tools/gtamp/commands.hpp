#pragma once
/// How a group of `gtamp` subcommands plugs into the one entry point: each group adds its
/// subcommands to the app and registers the function that runs one when it was chosen.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace gtamp::cli {

/// Exit codes a script can rely on.
enum Exit { kOk = 0, kRejected = 1, kBadInput = 2, kInternal = 3 };

class CommandTable {
 public:
  /// `run` is called after parsing when `sub` was given; its return value is the exit code.
  void add(CLI::App* sub, std::function<int()> run) { entries_.emplace_back(sub, std::move(run)); }
  const std::vector<std::pair<CLI::App*, std::function<int()>>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<CLI::App*, std::function<int()>>> entries_;
};

/// `gtamp plan` without DDS: the planning library (planner "ours", "ap1" or "ap2") in this
/// process, groundings on `grounding_threads` threads (ours only). Returns the exit code.
int run_plan_in_process(const std::string& problem_path, const std::string& plan_out, double budget, bool first,
                        bool quiet, const std::string& planner, int grounding_threads);

/// CBTAMP: nav plan|validate|convert|pddl|import-plan, render.
void add_navigation_commands(CLI::App& app, CommandTable& commands);

/// Benchmark instances (`generate`) and the benchmark harness (`bench`, `bench-trial`).
void add_generate_commands(CLI::App& app, CommandTable& commands);
void add_bench_commands(CLI::App& app, CommandTable& commands);

/// `export`: a validated plan as CSV samples, JSON joint trajectories or ABB RAPID modules.
void add_export_commands(CLI::App& app, CommandTable& commands);
/// `view`: a self-contained HTML page of a problem or navigation map and its plan.
void add_view_commands(CLI::App& app, CommandTable& commands);

/// The planning service's commands: plan (embedded cluster), submit, status, cancel, workers.
void add_service_commands(CLI::App& app, CommandTable& commands);

}  // namespace gtamp::cli
