// Clusters that meet through a Discovery Server (ROS_DISCOVERY_SERVER, profile loopback), the
// multi-host setup of deploy/README.md on one host: daemons and clients find each other only
// through the server; and a server killed and restarted under a running cluster, as
// systemd/gtamp-discovery.service does after a crash (4 s later, deploy/profiles/discovery-server.xml)
// or on `systemctl restart` (SIGINT, at once), lets a new client reach the master and the cluster
// plan within 5 s of the restart.
#include <gtest/gtest.h>

#include <filesystem>

#include "gtamp/service/protocol.hpp"
#include "process_harness.hpp"

namespace gtamp::service {
namespace {

namespace fs = std::filesystem;
using test::Clock;
using test::Process;
using test::read_file;
using test::run;
using test::since;
using test::spawn;
using test::wait_exit;
const std::string kSource = GTAMP_SOURCE_DIR;
const char* const kServerBin = "/usr/bin/fast-discovery-server";

/// A master and one worker of each kind on a cluster, domain and server port of this test's own.
class DiscoveryCluster {
 public:
  explicit DiscoveryCluster(const std::string& name)
      : port_(20000 + static_cast<int>(getpid() % 20000)),
        dir_(fs::temp_directory_path() / ("gtamp-ctest-" + name + "-" + random_id())) {
    fs::create_directories(dir_);
    env = {"GTAMP_DOMAIN=" + std::to_string(getpid() % 200 + 10), "GTAMP_DDS_PROFILE=loopback",
           "GTAMP_CLUSTER=" + dir_.filename().string(), "ROS_DISCOVERY_SERVER=127.0.0.1:" + std::to_string(port_)};
  }
  ~DiscoveryCluster() {
    for (const auto& d : daemons)
      if (d.pid > 0) kill(d.pid, SIGTERM);
    for (const auto& d : daemons) {
      if (d.pid <= 0) continue;
      EXPECT_EQ(wait_exit(d.pid, 15), 0) << read_file(d.log);
    }
    if (server.pid > 0) {
      kill(server.pid, SIGINT);
      wait_exit(server.pid, 10);
    }
    if (!::testing::Test::HasFailure()) fs::remove_all(dir_);
  }

  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  void start_daemons() {
    daemons = {spawn({GTAMP_MASTER_BIN, "--store", path("jobs.db")}, env, log("master")),
               spawn({GTAMP_PREDICATES_BIN, "--id", "p0"}, env, log("p0")),
               spawn({GTAMP_SOLVER_BIN, "--id", "s0"}, env, log("s0")),
               spawn({GTAMP_GROUNDER_BIN, "--id", "g0"}, env, log("g0"))};
  }
  /// The server, with the project's server profile when `with_profile`.
  void start_server(const std::string& name, bool with_profile) {
    std::vector<std::string> args = {kServerBin};
    if (with_profile) args.insert(args.end(), {"-x", kSource + "/deploy/profiles/discovery-server.xml"});
    args.insert(args.end(), {"-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port_)});
    server = spawn(args, {}, log(name));
  }
  /// Plans `example` through the cluster and validates the plan.
  void plan_and_validate(const std::string& example, double connect_timeout_s) {
    const std::string problem = kSource + "/examples/" + example;
    EXPECT_EQ(run({GTAMP_BIN, "submit", problem, "--wait", "--first", "-o", path("plan.json"), "--connect-timeout",
                   std::to_string(connect_timeout_s)},
                  env, log("submit"), 150),
              0)
        << read_file(log("submit"));
    EXPECT_EQ(run({GTAMP_BIN, "validate", problem, path("plan.json")}, {}, log("validate"), 60), 0)
        << read_file(log("validate"));
  }

  std::vector<std::string> env;
  std::vector<Process> daemons;
  Process server;

 private:
  int port_;
  fs::path dir_;
};

TEST(DiscoveryServer, TheClusterMeetsOnlyThroughTheServer) {
  ASSERT_EQ(access(kServerBin, X_OK), 0) << "fastdds-tools is not installed";
  DiscoveryCluster c("ds");
  c.start_daemons();
  for (const auto& d : c.daemons) ASSERT_GT(d.pid, 0);
  // No server yet: nobody is heard.
  EXPECT_EQ(run({GTAMP_BIN, "workers", "--listen", "2"}, c.env, c.log("workers-alone"), 30), 4)
      << read_file(c.log("workers-alone"));
  c.start_server("server", false);
  ASSERT_GT(c.server.pid, 0);
  c.plan_and_validate("packaging.json", 30);
}

class DiscoveryServerRestart : public ::testing::TestWithParam<const char*> {};

TEST_P(DiscoveryServerRestart, ANewClientReachesTheMasterWithinFiveSeconds) {
  ASSERT_EQ(access(kServerBin, X_OK), 0) << "fastdds-tools is not installed";
  const bool crash = std::string(GetParam()) == "crash";
  DiscoveryCluster c("dsr");
  c.start_server("server1", true);
  ASSERT_GT(c.server.pid, 0);
  c.start_daemons();
  for (const auto& d : c.daemons) ASSERT_GT(d.pid, 0);
  ASSERT_EQ(run({GTAMP_BIN, "status", "--connect-timeout", "30"}, c.env, c.log("status-before"), 60), 0)
      << read_file(c.log("status-before"));

  if (crash) {
    kill(c.server.pid, SIGKILL);
    wait_exit(c.server.pid, 10);
    std::this_thread::sleep_for(std::chrono::seconds(4));  // RestartSec of gtamp-discovery.service
  } else {
    kill(c.server.pid, SIGINT);
    EXPECT_EQ(wait_exit(c.server.pid, 10), 0) << read_file(c.server.log);
  }
  c.start_server("server2", true);
  ASSERT_GT(c.server.pid, 0);
  const auto t0 = Clock::now();
  EXPECT_EQ(run({GTAMP_BIN, "status", "--connect-timeout", "30"}, c.env, c.log("status-after"), 60), 0)
      << read_file(c.log("status-after"));
  const double reconnect_s = since(t0);
  std::printf("a new client reached the master %.2f s after the server's restart (%s)\n", reconnect_s, GetParam());
  RecordProperty("reconnect_s", std::to_string(reconnect_s));
  EXPECT_LT(reconnect_s, 5.0);
  // And the cluster plans: submission, jobs to the three workers, the plan back.
  c.plan_and_validate("tiny.json", 10);
}

INSTANTIATE_TEST_SUITE_P(CrashOrRestart, DiscoveryServerRestart, ::testing::Values("crash", "restart"),
                         [](const auto& p) { return std::string(p.param); });

}  // namespace
}  // namespace gtamp::service
