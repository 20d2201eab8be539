#pragma once
// Child processes for the multi-process tests: spawn with extra environment and a log file,
// wait for the exit code with a bound, read a log back.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace gtamp::test {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A child process with stdout and stderr in a log file.
struct Process {
  pid_t pid = -1;
  std::string log;
};

/// Starts `args` (args[0] a path) with this process's environment plus `env` (NAME=VALUE;
/// later entries win), stdout and stderr to `log`. pid -1 when it could not start.
inline Process spawn(const std::vector<std::string>& args, const std::vector<std::string>& env,
                     const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const auto& e : env) env_strings.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  Process p;
  p.log = log;
  if (posix_spawn(&p.pid, argv[0], &actions, nullptr, argv.data(), envp.data()) != 0) p.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return p;
}

/// The exit code (128 + signal when killed), or -1 after `seconds` (the process is then killed).
inline int wait_exit(pid_t pid, double seconds) {
  const auto t0 = Clock::now();
  int status = 0;
  while (since(t0) < seconds) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

/// Runs `args` to its end (bounded by `seconds`); the exit code as wait_exit.
inline int run(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& log,
               double seconds) {
  const Process p = spawn(args, env, log);
  return p.pid > 0 ? wait_exit(p.pid, seconds) : -1;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gtamp::test
