#pragma once
/// How a group of `gtamp` subcommands plugs into the one entry point: each group adds its
/// subcommands to the app and registers the function that runs one when it was chosen.
#include <CLI/CLI.hpp>

#include <functional>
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

/// The planning service's commands: plan (embedded cluster), submit, status, cancel, workers.
void add_service_commands(CLI::App& app, CommandTable& commands);

}  // namespace gtamp::cli
