// Several hosts, simulated: three network namespaces (master, workers, client), each with one
// veth pair to a bridge in a fourth, 10.77.0.0/24, no loopback shortcut between them. The
// daemons run with the lan profile (multicast discovery), with a Discovery Server in the
// master's namespace, and with the secure profile (lan + DDS-Security), and the client plans
// examples/tiny.json. Needs root (ip netns); skipped with a message otherwise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "gtamp/service/protocol.hpp"
#include "process_harness.hpp"

namespace gtamp::service {
namespace {

namespace fs = std::filesystem;
using test::Process;
using test::read_file;
using test::run;
using test::spawn;
using test::wait_exit;
const std::string kSource = GTAMP_SOURCE_DIR;
const char* const kIp = "/usr/sbin/ip";

int sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

class ThreeHosts : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns (CI runs as root)";
    if (access(kIp, X_OK) != 0) GTEST_SKIP() << "iproute2 (ip) is not installed";
    prefix_ = "gt" + std::to_string(getpid() % 100000);
    hub_ = prefix_ + "-hub";
    if (sh(std::string(kIp) + " netns add " + hub_) != 0)
      GTEST_SKIP() << "ip netns add failed: no network namespaces here (container without CAP_SYS_ADMIN?)";
    made_ = true;
    const std::string hub = std::string(kIp) + " -n " + hub_;
    ASSERT_EQ(sh(hub + " link add br0 type bridge && " + hub + " link set br0 up"), 0);
    for (int i = 0; i < 3; ++i) {
      const std::string ns = host(i), veth = prefix_ + "-v" + std::to_string(i);
      const std::string in = std::string(kIp) + " -n " + ns;
      ASSERT_EQ(sh(std::string(kIp) + " netns add " + ns), 0);
      // The pair is made in the host's namespace; its peer moves to the hub, onto the bridge.
      ASSERT_EQ(sh(in + " link add eth0 type veth peer name " + veth + " netns " + hub_), 0) << ns;
      ASSERT_EQ(sh(hub + " link set " + veth + " master br0 && " + hub + " link set " + veth + " up"), 0);
      ASSERT_EQ(sh(in + " addr add " + address(i) + "/24 dev eth0 && " + in + " link set eth0 up && " + in +
                   " link set lo up && " + in + " route add 224.0.0.0/4 dev eth0"),
                0);
    }
    dir_ = fs::temp_directory_path() / ("gtamp-" + prefix_ + "-" + GetParam());
    fs::create_directories(dir_);
  }

  void TearDown() override {
    for (auto& d : daemons_) kill(d.pid, SIGTERM);
    for (auto& d : daemons_) EXPECT_EQ(wait_exit(d.pid, 15), 0) << read_file(d.log);
    if (server_.pid > 0) {
      kill(server_.pid, SIGINT);
      wait_exit(server_.pid, 10);
    }
    if (made_) {
      for (int i = 0; i < 3; ++i) sh(std::string(kIp) + " netns del " + host(i));
      sh(std::string(kIp) + " netns del " + hub_);
    }
    if (!HasFailure() && !IsSkipped() && !dir_.empty()) fs::remove_all(dir_);
  }

  std::string host(int i) const { return prefix_ + "-h" + std::to_string(i); }
  static std::string address(int i) { return "10.77.0." + std::to_string(i + 1); }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  /// `args` in the network namespace `ns`.
  static std::vector<std::string> on(const std::string& ns, std::vector<std::string> args) {
    args.insert(args.begin(), {kIp, "netns", "exec", ns});
    return args;
  }

  std::string prefix_, hub_;
  bool made_ = false;
  fs::path dir_;
  std::vector<Process> daemons_;
  Process server_;
};

TEST_P(ThreeHosts, MasterWorkersAndClientOnThreeHostsPlanTiny) {
  const std::string mode = GetParam();
  std::vector<std::string> env = {"GTAMP_DOMAIN=" + std::to_string(getpid() % 200 + 10), "GTAMP_CLUSTER=netns",
                                  "GTAMP_DDS_PROFILE=" + std::string(mode == "secure" ? "secure" : "lan")};
  std::string master_id, worker_id, client_id;
  if (mode == "secure") {
    const std::string certs = (dir_ / "certs").string(), tool = kSource + "/deploy/security/gtamp-certs";
    ASSERT_EQ(run({"/bin/bash", tool, "init", certs}, {}, log("certs"), 60), 0);
    for (const auto& [role, name] : std::vector<std::pair<std::string, std::string>>{
             {"master", "master"}, {"worker", "worker-h1"}, {"client", "client-h2"}})
      ASSERT_EQ(run({"/bin/bash", tool, "add", certs, "--role", role, name}, {}, log("certs-" + name), 60), 0);
    master_id = "GTAMP_SECURITY_DIR=" + certs + "/identities/master";
    worker_id = "GTAMP_SECURITY_DIR=" + certs + "/identities/worker-h1";
    client_id = "GTAMP_SECURITY_DIR=" + certs + "/identities/client-h2";
  }
  if (mode == "discovery-server") {
    server_ =
        spawn(on(host(0), {"/usr/bin/fast-discovery-server", "-x", kSource + "/deploy/profiles/discovery-server.xml",
                           "-i", "0", "-l", address(0), "-p", "11811"}),
              {}, log("server"));
    ASSERT_GT(server_.pid, 0);
    env.push_back("ROS_DISCOVERY_SERVER=" + address(0) + ":11811");
  }
  auto with = [&](const std::string& extra) {
    auto e = env;
    if (!extra.empty()) e.push_back(extra);
    return e;
  };
  daemons_.push_back(spawn(on(host(0), {GTAMP_MASTER_BIN}), with(master_id), log("master")));
  for (const char* kind : {"predicates", "solver", "grounder"})
    daemons_.push_back(spawn(on(host(1), {std::string(GTAMP_SERVICE_DIR) + "/gtamp-" + kind, "--id", kind}),
                             with(worker_id), log(kind)));
  for (const auto& d : daemons_) ASSERT_GT(d.pid, 0);
  const std::string plan = (dir_ / "tiny_plan.json").string();
  const int rc = run(on(host(2), {GTAMP_BIN, "submit", kSource + "/examples/tiny.json", "--wait", "--first", "-o", plan,
                                  "--connect-timeout", "60"}),
                     with(client_id), log("submit"), 240);
  ASSERT_EQ(rc, 0) << read_file(log("submit")) << read_file(log("master"));
  EXPECT_EQ(run({GTAMP_BIN, "validate", kSource + "/examples/tiny.json", plan}, {}, log("validate"), 60), 0)
      << read_file(log("validate"));
  // The workers are heard from the client's host.
  EXPECT_EQ(run(on(host(2), {GTAMP_BIN, "workers"}), with(client_id), log("workers"), 60), 0);
  for (const char* kind : {"predicates", "solver", "grounder"})
    EXPECT_NE(read_file(log("workers")).find(kind), std::string::npos) << read_file(log("workers"));
}

INSTANTIATE_TEST_SUITE_P(Profiles, ThreeHosts, ::testing::Values("lan", "discovery-server", "secure"),
                         [](const auto& p) {
                           return std::string(p.param) == "discovery-server" ? std::string("ds") : std::string(p.param);
                         });

}  // namespace
}  // namespace gtamp::service
