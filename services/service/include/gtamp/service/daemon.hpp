#pragma once
#include <string>

namespace gtamp::service {

/// The `main` of a daemon: "master", or a worker kind ("predicates", "solver", "grounder").
/// Runs headless until SIGINT or SIGTERM, then stops cleanly. Returns the exit code.
int run_daemon(const std::string& role, int argc, char** argv);

}  // namespace gtamp::service
