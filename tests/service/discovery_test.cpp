// A cluster that meets through a Discovery Server (ROS_DISCOVERY_SERVER, profile loopback)
// gets its server killed and restarted, as systemd/gtamp-discovery.service does after a crash
// (4 s later, deploy/profiles/discovery-server.xml) or on `systemctl restart` (SIGINT, at
// once): a new client reaches the master and the cluster plans within 5 s of the restart.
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

class DiscoveryServerRestart : public ::testing::TestWithParam<const char*> {};

TEST_P(DiscoveryServerRestart, ANewClientReachesTheMasterWithinFiveSeconds) {
  ASSERT_EQ(access(kServerBin, X_OK), 0) << "fastdds-tools is not installed";
  const bool crash = std::string(GetParam()) == "crash";
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  const std::string cluster = "ctest-dsr-" + random_id();
  const fs::path dir = fs::temp_directory_path() / ("gtamp-" + cluster);
  fs::create_directories(dir);
  auto log = [&](const std::string& name) { return (dir / (name + ".log")).string(); };
  const std::vector<std::string> env = {"GTAMP_DOMAIN=" + std::to_string(getpid() % 200 + 10),
                                        "GTAMP_DDS_PROFILE=loopback", "GTAMP_CLUSTER=" + cluster,
                                        "ROS_DISCOVERY_SERVER=127.0.0.1:" + std::to_string(port)};
  auto server = [&](const std::string& name) {
    return spawn({kServerBin, "-x", kSource + "/deploy/profiles/discovery-server.xml", "-i", "0", "-l", "127.0.0.1",
                  "-p", std::to_string(port)},
                 {}, log(name));
  };
  Process s = server("server1");
  ASSERT_GT(s.pid, 0);
  std::vector<Process> daemons = {spawn({GTAMP_MASTER_BIN}, env, log("master")),
                                  spawn({GTAMP_PREDICATES_BIN, "--id", "p0"}, env, log("p0")),
                                  spawn({GTAMP_SOLVER_BIN, "--id", "s0"}, env, log("s0")),
                                  spawn({GTAMP_GROUNDER_BIN, "--id", "g0"}, env, log("g0"))};
  for (const auto& d : daemons) ASSERT_GT(d.pid, 0);
  ASSERT_EQ(run({GTAMP_BIN, "status", "--connect-timeout", "30"}, env, log("status-before"), 60), 0)
      << read_file(log("status-before"));

  if (crash) {
    kill(s.pid, SIGKILL);
    wait_exit(s.pid, 10);
    std::this_thread::sleep_for(std::chrono::seconds(4));  // RestartSec of gtamp-discovery.service
  } else {
    kill(s.pid, SIGINT);
    EXPECT_EQ(wait_exit(s.pid, 10), 0) << read_file(s.log);
  }
  s = server("server2");
  ASSERT_GT(s.pid, 0);
  const auto t0 = Clock::now();
  EXPECT_EQ(run({GTAMP_BIN, "status", "--connect-timeout", "30"}, env, log("status-after"), 60), 0)
      << read_file(log("status-after"));
  const double reconnect_s = since(t0);
  std::printf("a new client reached the master %.2f s after the server's restart (%s)\n", reconnect_s, GetParam());
  RecordProperty("reconnect_s", std::to_string(reconnect_s));
  EXPECT_LT(reconnect_s, 5.0);
  // And the cluster plans: submission, jobs to the three workers, the plan back.
  const std::string plan = (dir / "plan.json").string();
  EXPECT_EQ(run({GTAMP_BIN, "submit", kSource + "/examples/tiny.json", "--wait", "--first", "-o", plan,
                 "--connect-timeout", "10"},
                env, log("submit"), 120),
            0)
      << read_file(log("submit"));
  EXPECT_EQ(run({GTAMP_BIN, "validate", kSource + "/examples/tiny.json", plan}, {}, log("validate"), 60), 0)
      << read_file(log("validate"));
  for (const auto& d : daemons) kill(d.pid, SIGTERM);
  for (const auto& d : daemons) EXPECT_EQ(wait_exit(d.pid, 15), 0) << read_file(d.log);
  kill(s.pid, SIGINT);
  wait_exit(s.pid, 10);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(CrashOrRestart, DiscoveryServerRestart, ::testing::Values("crash", "restart"),
                         [](const auto& p) { return std::string(p.param); });

}  // namespace
}  // namespace gtamp::service
