#include "gtamp/service/daemon.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include "gtamp/core/error.hpp"
#include "gtamp/service/dds.hpp"
#include "gtamp/service/job_store.hpp"
#include "gtamp/service/master.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/service/worker.hpp"

namespace gtamp::service {

namespace {

/// The job store's default file: under systemd's state directory ($STATE_DIRECTORY, from
/// StateDirectory=gtamp), else $XDG_STATE_HOME/gtamp (default ~/.local/state/gtamp), one file
/// per domain and cluster so that clusters on one host keep apart.
std::string default_store(const DdsConfig& config) {
  namespace fs = std::filesystem;
  fs::path dir;
  if (const char* state = std::getenv("STATE_DIRECTORY"); state && *state)
    dir = std::string(state).substr(0, std::string(state).find(':'));
  else if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg && *xdg)
    dir = fs::path(xdg) / "gtamp";
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = fs::path(home) / ".local" / "state" / "gtamp";
  else
    dir = fs::current_path();
  std::string cluster = config.cluster;
  for (char& c : cluster)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return (dir / ("jobs-" + std::to_string(config.domain) + "-" + cluster + ".db")).string();
}

}  // namespace

int run_daemon(const std::string& role, int argc, char** argv) {
  // Block the stop signals before any thread starts, so that only sigwait sees them.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);

  CLI::App app{"gtamp-" + role + ": a daemon of the gtamp planning service"};
  DdsConfig config;
  try {
    config = config_from_environment();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  int instances = 1;
  MasterOptions master_options;
  std::string id, level = "info", store;
  app.add_option("--domain", config.domain, "DDS domain id (default: $GTAMP_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--profile", config.profile,
                 "DDS participant profile: loopback, lan, secure or secure-loopback (default: $GTAMP_DDS_PROFILE or "
                 "loopback)")
      ->check(CLI::IsMember(kProfiles));
  app.add_option("--security", config.security_dir,
                 "DDS-Security directory of this process for the secure profiles: ca.pem, cert.pem, key.pem, "
                 "governance.p7s, permissions.p7s (default: $GTAMP_SECURITY_DIR)");
  app.add_option("--cluster", config.cluster, "cluster name, a topic prefix (default: $GTAMP_CLUSTER or default)");
  if (role == "master") {
    app.add_option("--max-running", master_options.max_running,
                   "problems served at the same time; later ones wait in the order they came")
        ->capture_default_str()
        ->check(CLI::Range(1, 1024));
    app.add_option("--store", store,
                   "job store file (SQLite; created if missing; default: $STATE_DIRECTORY, $XDG_STATE_HOME/gtamp or "
                   "~/.local/state/gtamp, file jobs-<domain>-<cluster>.db)");
    app.add_option("--keep-finished", master_options.keep_finished_s,
                   "seconds a finished problem and its plan stay in the store")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 10.0 * 365 * 24 * 3600));
  }
  if (role != "master") {
    app.add_option("--instances", instances, "workers in this process (each takes one job at a time)")
        ->check(CLI::PositiveNumber);
    app.add_option("--id", id, "worker id prefix (default: <kind>-<host>-<pid>)");
  }
  app.add_option("--log", level, "log level: trace, debug, info, warn, error");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [gtamp-" + role + "] [%l] %v");

  try {
    Participant participant(config, role);
    std::unique_ptr<Master> master;
    std::vector<std::unique_ptr<Worker>> workers;
    if (role == "master") {
      if (store.empty()) {
        store = default_store(config);
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(store).parent_path(), ec);
      }
      master_options.store = store;
      master = std::make_unique<Master>(participant, master_options);
    } else {
      if (id.empty()) {
        char host[128] = {};
        gethostname(host, sizeof(host) - 1);
        id = role + "-" + host + "-" + std::to_string(getpid());
      }
      for (int i = 0; i < instances; ++i)
        workers.push_back(
            std::make_unique<Worker>(participant, role, instances == 1 ? id : id + "-" + std::to_string(i)));
    }
    spdlog::info("gtamp-{} serving (domain {}, profile {}, cluster {}); SIGINT or SIGTERM stops", role, config.domain,
                 config.profile, config.cluster);
    int sig = 0;
    sigwait(&stop, &sig);
    spdlog::info("gtamp-{}: signal {}, stopping", role, sig);
    // The stop is bounded: should a job ignore its cancel or a DDS call never return, the
    // process still exits, with an error and a non-zero code.
    std::thread([role] {
      std::this_thread::sleep_for(std::chrono::duration<double>(kStopTimeoutS));
      spdlog::error("gtamp-{}: not stopped {:.0f} s after the signal; exiting without clean-up", role, kStopTimeoutS);
      std::_Exit(1);
    }).detach();
    for (auto& w : workers) w->stop();
    workers.clear();
    master.reset();
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const StoreError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 3;
  }
  return 0;
}

}  // namespace gtamp::service
