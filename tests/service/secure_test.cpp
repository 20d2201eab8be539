// The secure profile (DDS-Security) with real daemons: a master and one worker of each kind
// on profile secure-loopback, identities made by deploy/security/gtamp-certs into a temp
// directory; an unauthenticated participant, one with a certificate of another CA, and a
// client identity posing as a worker or master get nothing and do nothing. Each test on a
// DDS domain and cluster of its own, bounded in time.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <set>

#include "gtamp/core/error.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/codec.hpp"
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
const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";
const std::string kCerts = std::string(GTAMP_SOURCE_DIR) + "/deploy/security/gtamp-certs";

bool have_openssl() { return std::system("openssl version >/dev/null 2>&1") == 0; }

/// Samples heard on the cluster's topics by a participant that should hear none (those its own
/// side wrote, senders in `own`, aside). A reader its own permissions refuse (a forged identity's
/// own grant) is left out; `listening` counts the others.
struct Eavesdropper {
  Eavesdropper(Participant& p, const std::vector<std::string>& worker_ids, std::set<std::string> own)
      : own_senders(std::move(own)) {
    try {
      status = std::make_unique<Reader<WorkerStatus>>(p, topic::kWorkers, kState, [this](WorkerStatus&&) { ++heard; });
      ++listening;
    } catch (const std::runtime_error&) {
    }
    std::vector<std::string> topics = {topic::kReplies, topic::kProblems, topic::kCancel,
                                       topic::kSubmit,  topic::kControl,  topic::kResults};
    for (const auto& id : worker_ids) topics.push_back(topic::jobs(id));
    for (const auto& t : topics) {
      try {
        readers.push_back(
            std::make_unique<Reader<Envelope>>(p, t, t == topic::kProblems ? kState : kStream, [this](Envelope&& e) {
              if (!own_senders.count(e.sender())) ++heard;
            }));
        ++listening;
      } catch (const std::runtime_error&) {
      }
    }
  }
  std::set<std::string> own_senders;
  std::atomic<int> heard{0};
  int listening = 0;
  std::unique_ptr<Reader<WorkerStatus>> status;
  std::vector<std::unique_ptr<Reader<Envelope>>> readers;
};

class Secure : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_openssl()) GTEST_SKIP() << "openssl is not installed (tools/install-deps.sh installs it)";
    domain_ = static_cast<int>(getpid() % 200) + 10;
    cluster_ = "ctest-sec-" + random_id();
    dir_ = fs::temp_directory_path() / ("gtamp-" + cluster_);
    fs::create_directories(dir_);
    certs_ = dir_ / "certs";
    other_ = dir_ / "other-ca";
    ASSERT_EQ(certs("init", certs_), 0);
    for (const auto& [role, name] : std::vector<std::pair<std::string, std::string>>{
             {"master", "master"}, {"worker", "worker"}, {"client", "alice"}})
      ASSERT_EQ(certs("add", certs_, role, name), 0);
    // Another CA that issues identities with the very subjects of the real ones.
    ASSERT_EQ(certs("init", other_), 0);
    for (const auto& [role, name] : std::vector<std::pair<std::string, std::string>>{
             {"master", "master"}, {"worker", "worker"}, {"client", "alice"}})
      ASSERT_EQ(certs("add", other_, role, name), 0);
    daemons_.push_back(spawn({GTAMP_MASTER_BIN}, env("master"), log("master")));
    for (const char* kind : {"predicates", "solver", "grounder"}) {
      const std::string bin = std::string(GTAMP_SERVICE_DIR) + "/gtamp-" + kind;
      daemons_.push_back(spawn({bin, "--id", std::string(kind) + "-0"}, env("worker"), log(kind)));
    }
    for (const auto& d : daemons_) ASSERT_GT(d.pid, 0);
    participant_ = std::make_unique<Participant>(config(identity("alice")), "test");
    client_ = std::make_unique<Client>(*participant_);
    ASSERT_TRUE(client_->wait_for_master(60)) << read_file(daemons_[0].log);
    const auto t0 = Clock::now();
    while (client_->workers(0.7).size() < 3 && since(t0) < 60) {
    }
    ASSERT_EQ(client_->workers(1.0).size(), 3u) << read_file(daemons_[1].log);
  }

  void TearDown() override {
    client_.reset();
    participant_.reset();
    for (auto& d : daemons_) kill(d.pid, SIGTERM);
    for (auto& d : daemons_) EXPECT_EQ(wait_exit(d.pid, 15), 0) << d.log << ":\n" << read_file(d.log);
    if (!HasFailure() && !IsSkipped()) fs::remove_all(dir_);
  }

  int certs(const std::string& cmd, const fs::path& dir, const std::string& role = "", const std::string& name = "") {
    std::vector<std::string> args = {"/bin/bash", kCerts, cmd, dir.string()};
    if (!role.empty()) args.insert(args.end(), {"--role", role, name});
    const std::string l = log("certs-" + cmd + "-" + dir.filename().string() + "-" + name);
    const int rc = run(args, {}, l, 60);
    EXPECT_EQ(rc, 0) << read_file(l);
    return rc;
  }
  std::string identity(const std::string& name, const fs::path& dir = {}) const {
    return ((dir.empty() ? certs_ : dir) / "identities" / name).string();
  }
  DdsConfig config(const std::string& security_dir, const std::string& profile = "secure-loopback") const {
    DdsConfig c;
    c.domain = domain_;
    c.cluster = cluster_;
    c.profile = profile;
    c.security_dir = security_dir;
    return c;
  }
  /// The environment of a process with identity `name` ("" for the plain loopback profile).
  std::vector<std::string> env(const std::string& name, const fs::path& dir = {}) const {
    return {"GTAMP_DOMAIN=" + std::to_string(domain_), "GTAMP_CLUSTER=" + cluster_,
            "GTAMP_DDS_PROFILE=" + std::string(name.empty() ? "loopback" : "secure-loopback"),
            "GTAMP_SECURITY_DIR=" + (name.empty() ? std::string() : identity(name, dir))};
  }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }

  int domain_ = 0;
  std::string cluster_;
  fs::path dir_, certs_, other_;
  std::vector<Process> daemons_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Client> client_;
};

TEST_F(Secure, TinyPlansThroughTheSecureClusterAndValidates) {
  const std::string plan = (dir_ / "tiny_plan.json").string();
  std::vector<std::string> args = {GTAMP_BIN, "submit", kExamples + "tiny.json", "--wait", "--first", "-o", plan};
  const int rc = run(args, env("alice"), log("submit"), 240);
  ASSERT_EQ(rc, 0) << read_file(log("submit")) << read_file(daemons_[0].log);
  EXPECT_EQ(run({GTAMP_BIN, "validate", kExamples + "tiny.json", plan}, {}, log("validate"), 120), 0)
      << read_file(log("validate"));
}

// A participant without security (plain loopback) and one whose certificate another CA signed
// (same subject as a real client) hear nothing of a problem being planned, find no master,
// and their submissions and cancels have no effect.
TEST_F(Secure, StrangersHearNothingAndCannotSubmitOrCancel) {
  const std::vector<std::string> workers = {"predicates-0", "solver-0", "grounder-0"};
  Participant plain(config("", "loopback"), "stranger");
  std::vector<std::unique_ptr<Participant>> forged;
  for (const char* name : {"alice", "worker", "master"})
    forged.push_back(std::make_unique<Participant>(config(identity(name, other_)), std::string("forged ") + name));
  Client plain_client(plain), forged_client(*forged[0]);
  const std::set<std::string> own = {plain_client.id(), forged_client.id()};
  std::vector<std::unique_ptr<Eavesdropper>> ears;
  ears.push_back(std::make_unique<Eavesdropper>(plain, workers, own));
  EXPECT_EQ(ears.back()->listening, 10);
  int forged_listening = 0;
  for (auto& f : forged) {
    ears.push_back(std::make_unique<Eavesdropper>(*f, workers, own));
    forged_listening += ears.back()->listening;
  }
  EXPECT_EQ(forged_listening, 11);  // every topic, the workers' status twice (client and master grants)

  // A problem with minutes of work: it is still running when the strangers try to cancel it.
  const std::string slow = client_->submit(read_submission(kExamples + "generated/t2_r4.json", 300, false));
  const auto t0 = Clock::now();
  bool busy = false;
  while (!busy && since(t0) < 60)
    for (const auto& w : client_->workers(0.3)) busy = busy || w.current_problem() == slow;
  ASSERT_TRUE(busy) << read_file(daemons_[0].log);

  for (Client* c : {&plain_client, &forged_client}) {
    EXPECT_FALSE(c->wait_for_master(3));
    EXPECT_TRUE(c->workers(1.0).empty());
    EXPECT_FALSE(c->cancel(slow, 4));
    EXPECT_FALSE(c->status("", 2));
  }
  // Their submissions never reach the master.
  for (const auto& [who, name, dir] :
       std::vector<std::tuple<std::string, std::string, fs::path>>{{"plain", "", {}}, {"forged", "alice", other_}}) {
    std::vector<std::string> args = {GTAMP_BIN, "submit", kExamples + "tiny.json", "--connect-timeout", "5"};
    EXPECT_EQ(run(args, env(name, dir), log("submit-" + who), 60), 4) << read_file(log("submit-" + who));
  }
  // The problem runs on: only the real client's request cancels it, and the master saw one problem.
  auto st = client_->status("", 10);
  ASSERT_TRUE(st);
  ASSERT_EQ(st->problems_size(), 1) << st->DebugString();
  EXPECT_EQ(st->problems(0).problem_id(), slow);
  EXPECT_NE(st->problems(0).run_state(), proto::RUN_STATE_CANCELLED) << st->DebugString();
  if (st->problems(0).run_state() == proto::RUN_STATE_SEARCH) {  // still running: the real client's cancel works
    auto ack = client_->cancel(slow, 20);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->status, ReplyStatus::kOk);
    auto r = client_->wait(slow, 60);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->kind, ReplyKind::kCancelled);
  }
  for (const auto& e : ears) EXPECT_EQ(e->heard, 0);
}

// A client identity may publish submissions and controls and read replies and worker status,
// nothing else: not a worker's topics, not the master's.
TEST_F(Secure, AClientIdentityCannotActAsWorkerOrMaster) {
  Participant p(config(identity("alice")), "impostor");
  EXPECT_THROW(Writer<Envelope>(p, topic::kReplies, kStream), std::runtime_error);
  EXPECT_THROW(Writer<Envelope>(p, topic::kProblems, kState), std::runtime_error);
  EXPECT_THROW(Writer<Envelope>(p, topic::jobs("grounder-0"), kStream), std::runtime_error);
  EXPECT_THROW(Writer<Envelope>(p, topic::kResults, kStream), std::runtime_error);
  EXPECT_THROW(Writer<WorkerStatus>(p, topic::kWorkers, kState), std::runtime_error);
  EXPECT_THROW(Reader<Envelope>(p, topic::kSubmit, kStream, [](Envelope&&) {}), std::runtime_error);
  EXPECT_THROW(Reader<Envelope>(p, topic::kProblems, kState, [](Envelope&&) {}), std::runtime_error);
  EXPECT_THROW(Reader<Envelope>(p, topic::jobs("grounder-0"), kStream, [](Envelope&&) {}), std::runtime_error);
  // A worker identity cannot answer clients either.
  Participant w(config(identity("worker")), "worker-impostor");
  EXPECT_THROW(Writer<Envelope>(w, topic::kReplies, kStream), std::runtime_error);
  EXPECT_THROW(Reader<Envelope>(w, topic::kSubmit, kStream, [](Envelope&&) {}), std::runtime_error);

  // A grounding daemon started with the client's identity stops with an error naming the
  // permissions, and the master never lists it.
  const Process g =
      spawn({std::string(GTAMP_SERVICE_DIR) + "/gtamp-grounder", "--id", "impostor-0"}, env("alice"), log("impostor"));
  ASSERT_GT(g.pid, 0);
  EXPECT_EQ(wait_exit(g.pid, 60), 3) << read_file(g.log);
  EXPECT_NE(read_file(g.log).find("permissions do not allow"), std::string::npos) << read_file(g.log);
  for (const auto& s : client_->workers(1.5)) EXPECT_NE(s.worker_id(), "impostor-0");
  // The cluster still plans with its real workers.
  auto id = client_->submit(read_submission(kExamples + "tiny.json", 60, true));
  auto r = client_->wait(id, 180);
  ASSERT_TRUE(r) << read_file(daemons_[0].log);
  EXPECT_EQ(r->kind, ReplyKind::kPlan) << r->message;
}

// No fixture: a missing file, no directory, a subject without a grant and a Discovery Server
// each get an error that names the problem, not a crash (the daemon exits 2 for bad input).
TEST(SecureProfile, BadSetupsAreRefusedWithNamedErrorsNotCrashes) {
  if (!have_openssl()) GTEST_SKIP() << "openssl is not installed (tools/install-deps.sh installs it)";
  const fs::path dir = fs::temp_directory_path() / ("gtamp-ctest-secfiles-" + random_id());
  ASSERT_EQ(run({"/bin/bash", kCerts, "init", dir.string()}, {}, "/dev/null", 60), 0);
  ASSERT_EQ(run({"/bin/bash", kCerts, "add", dir.string(), "--role", "master", "m"}, {}, "/dev/null", 60), 0);
  const fs::path id = dir / "identities" / "m";
  fs::remove(id / "key.pem");
  DdsConfig c;
  c.domain = static_cast<int>(getpid() % 200) + 10;
  c.profile = "secure";
  c.security_dir = id.string();
  try {
    Participant p(c, "test");
    ADD_FAILURE() << "a participant without key.pem";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key.pem"), std::string::npos) << e.what();
  }
  c.security_dir.clear();
  try {
    Participant p(c, "test");
    ADD_FAILURE() << "a secure participant without a security directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GTAMP_SECURITY_DIR"), std::string::npos) << e.what();
  }
  const std::string l = (dir / "master.log").string();
  EXPECT_EQ(run({GTAMP_MASTER_BIN, "--profile", "secure", "--security", id.string()}, {}, l, 30), 2) << read_file(l);
  EXPECT_NE(read_file(l).find("key.pem"), std::string::npos) << read_file(l);
  // A certificate of the CA whose subject has no grant in the permissions (a document made
  // before that identity was added) is refused at start, and the error lists the checks.
  const fs::path before = dir / "permissions-before.p7s";
  fs::copy_file(dir / "permissions.p7s", before);
  ASSERT_EQ(run({"/bin/bash", kCerts, "add", dir.string(), "--role", "client", "late"}, {}, "/dev/null", 60), 0);
  fs::copy_file(before, dir / "identities" / "late" / "permissions.p7s", fs::copy_options::overwrite_existing);
  c.security_dir = (dir / "identities" / "late").string();
  try {
    Participant p(c, "test");
    ADD_FAILURE() << "a participant without a grant";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("subject_name"), std::string::npos) << e.what();
  }
  // A Discovery Server is refused (Fast DDS 2.9 aborts with security as its client), not a crash.
  const std::string ds = (dir / "master-ds.log").string();
  EXPECT_EQ(run({GTAMP_MASTER_BIN, "--profile", "secure"}, {"ROS_DISCOVERY_SERVER=127.0.0.1:11811"}, ds, 30), 2)
      << read_file(ds);
  EXPECT_NE(read_file(ds).find("ROS_DISCOVERY_SERVER"), std::string::npos) << read_file(ds);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gtamp::service
