// Multi-process tests: a master and two workers of each kind as real daemons, clients as
// `gtamp submit` processes or an in-test client, all on a DDS domain and cluster of this
// test's own (loopback only). Every test is bounded by the CTest timeout and its waits.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "gtamp/problem/scene.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/dds.hpp"
#include "gtamp/service/protocol.hpp"
#include "process_harness.hpp"

namespace gtamp::service {
namespace {

namespace fs = std::filesystem;
using test::Clock;
using test::Process;
using test::read_file;
using test::since;
using test::spawn;
using test::wait_exit;
const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";

class Cluster : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.domain = static_cast<int>(getpid() % 200) + 10;
    config_.profile = "loopback";
    config_.cluster = "ctest-" + random_id();
    dir_ = fs::temp_directory_path() / ("gtamp-" + config_.cluster);
    fs::create_directories(dir_);
    env_ = {"GTAMP_DOMAIN=" + std::to_string(config_.domain), "GTAMP_DDS_PROFILE=loopback",
            "GTAMP_CLUSTER=" + config_.cluster};
    daemons_.push_back(start_master("master"));
    for (int i = 0; i < 2; ++i) {
      daemons_.push_back(spawn({GTAMP_PREDICATES_BIN, "--id", "predicates-" + std::to_string(i)}, env_,
                               log("predicates" + std::to_string(i))));
      daemons_.push_back(
          spawn({GTAMP_SOLVER_BIN, "--id", "solver-" + std::to_string(i)}, env_, log("solver" + std::to_string(i))));
      daemons_.push_back(spawn({GTAMP_GROUNDER_BIN, "--id", "grounder-" + std::to_string(i)}, env_,
                               log("grounder" + std::to_string(i))));
    }
    for (const auto& d : daemons_) ASSERT_GT(d.pid, 0);
    participant_ = std::make_unique<Participant>(config_, "test");
    client_ = std::make_unique<Client>(*participant_);
    ASSERT_TRUE(client_->wait_for_master(20)) << read_file(daemons_[0].log);
    // Wait until all six workers are heard.
    const auto t0 = Clock::now();
    while (client_->workers(0.7).size() < 6 && since(t0) < 20) {
    }
  }

  void TearDown() override {
    client_.reset();
    participant_.reset();
    // SIGTERM stops every daemon cleanly (exit code 0), except those a test killed.
    for (auto& d : daemons_) {
      if (d.pid <= 0 || killed_.count(d.pid)) continue;
      kill(d.pid, SIGCONT);  // a test that failed while the predicate workers were frozen
      kill(d.pid, SIGTERM);
    }
    for (auto& d : daemons_) {
      if (d.pid <= 0 || killed_.count(d.pid)) continue;
      EXPECT_EQ(wait_exit(d.pid, 15), 0) << d.log << ":\n" << read_file(d.log);
    }
    if (!HasFailure()) fs::remove_all(dir_);
  }

  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  std::string store() const { return (dir_ / "jobs.db").string(); }
  /// Freezes (SIGSTOP) or thaws (SIGCONT) both predicate workers: a problem submitted while
  /// they are frozen stays in its predicates phase, however quick it would be.
  void freeze_predicates(bool freeze) {
    for (std::size_t i : {1u, 4u}) ASSERT_EQ(kill(daemons_[i].pid, freeze ? SIGSTOP : SIGCONT), 0);
  }
  Process start_master(const std::string& name) {
    return spawn({GTAMP_MASTER_BIN, "--store", store()}, env_, log(name));
  }

  /// The master's status of `id`; nothing when it is not listed within `seconds`.
  std::optional<proto::ProblemStatus> status_of(const std::string& id, double seconds = 10) {
    auto s = client_->status(id, seconds);
    if (!s) return std::nullopt;
    for (const auto& p : s->problems())
      if (p.problem_id() == id) return p;
    return std::nullopt;
  }

  /// The master's state of `id` once it is `want`, or the last state seen when `seconds` pass
  /// first (a submission is parsed and published before its predicates phase starts).
  proto::RunState wait_for_state(const std::string& id, proto::RunState want, double seconds = 30) {
    const auto t0 = Clock::now();
    proto::RunState seen = proto::RUN_STATE_UNSPECIFIED;
    while (since(t0) < seconds) {
      if (auto st = status_of(id)) seen = st->run_state();
      if (seen == want) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return seen;
  }

  /// The id printed after "submitted " on stderr by `gtamp submit --wait`, once it is there.
  std::string submitted_id(const Process& p, double seconds = 60) {
    const auto t0 = Clock::now();
    while (since(t0) < seconds) {
      const std::string out = read_file(p.log);
      if (const auto at = out.find("submitted "); at != std::string::npos && out.find('\n', at) != std::string::npos)
        return out.substr(at + 10, out.find('\n', at) - at - 10);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return "";
  }

  /// `gtamp <args>` as a separate process, with this cluster's environment.
  Process gtamp(std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), GTAMP_BIN);
    return spawn(args, env_, log(name));
  }

  int validate(const std::string& problem, const std::string& plan) {
    const Process v = gtamp({"validate", problem, plan}, "validate-" + fs::path(plan).stem().string());
    const int rc = wait_exit(v.pid, 120);
    EXPECT_EQ(rc, 0) << read_file(v.log);
    return rc;
  }

  proto::SubmitRequest submission(const std::string& file, double budget, bool first) {
    return read_submission(kExamples + file, budget, first);
  }

  DdsConfig config_;
  fs::path dir_;
  std::vector<std::string> env_;
  std::vector<Process> daemons_;
  std::set<pid_t> killed_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Client> client_;
};

TEST_F(Cluster, PackagingAndRoofBoltingPlansFromSubmitValidate) {
  const std::string pk = (dir_ / "packaging_plan.json").string(), rb = (dir_ / "roof_plan.json").string();
  Process a = gtamp({"submit", kExamples + "packaging.json", "--wait", "--first", "-o", pk}, "submit-packaging");
  Process b = gtamp({"submit", kExamples + "roof_bolting_1.json", "--wait", "--first", "-o", rb}, "submit-roof");
  EXPECT_EQ(wait_exit(a.pid, 240), 0) << read_file(a.log);
  EXPECT_EQ(wait_exit(b.pid, 240), 0) << read_file(b.log);
  validate(kExamples + "packaging.json", pk);
  validate(kExamples + "roof_bolting_1.json", rb);
  // `gtamp workers` lists the six workers; `gtamp status` lists both problems as done.
  Process w = gtamp({"workers"}, "workers");
  EXPECT_EQ(wait_exit(w.pid, 30), 0);
  const std::string workers = read_file(w.log);
  for (const char* id : {"predicates-0", "predicates-1", "solver-0", "solver-1", "grounder-0", "grounder-1"})
    EXPECT_NE(workers.find(id), std::string::npos) << workers;
  Process s = gtamp({"status"}, "status");
  EXPECT_EQ(wait_exit(s.pid, 30), 0);
  const std::string status = read_file(s.log);
  EXPECT_NE(status.find("packaging"), std::string::npos) << status;
  EXPECT_NE(status.find("roof"), std::string::npos) << status;
}

TEST_F(Cluster, ThreeClientsAtOnceEachGetTheirOwnPlan) {
  std::vector<Process> clients;
  const std::vector<std::string> files = {"packaging.json", "tiny.json", "packaging.json"};
  for (std::size_t i = 0; i < files.size(); ++i)
    clients.push_back(gtamp({"submit", kExamples + files[i], "--wait", "--first", "-o",
                             (dir_ / ("plan" + std::to_string(i) + ".json")).string()},
                            "client" + std::to_string(i)));
  std::set<std::string> ids;
  for (std::size_t i = 0; i < clients.size(); ++i) {
    ASSERT_EQ(wait_exit(clients[i].pid, 240), 0) << read_file(clients[i].log);
    const std::string out = read_file(clients[i].log);
    const auto at = out.find("submitted ");
    ASSERT_NE(at, std::string::npos) << out;
    ids.insert(out.substr(at + 10, out.find('\n', at) - at - 10));
    validate(kExamples + files[i], (dir_ / ("plan" + std::to_string(i) + ".json")).string());
  }
  EXPECT_EQ(ids.size(), 3u);
}

TEST_F(Cluster, KilledPredicateAndGroundingWorkersDoNotLoseTheProblem) {
  const std::string plan = (dir_ / "roof_plan.json").string();
  Process c = gtamp({"submit", kExamples + "roof_bolting_1.json", "--wait", "--first", "-o", plan}, "submit");
  // Kill (SIGKILL) a predicate worker, then a grounding worker, each while it holds a job.
  auto kill_busy = [&](const std::string& kind) -> bool {
    const auto t0 = Clock::now();
    while (since(t0) < 120) {
      for (const auto& w : client_->workers(0.3))
        if (w.kind() == kind && !w.current_job().empty()) {
          kill(w.pid(), SIGKILL);
          killed_.insert(w.pid());
          waitpid(w.pid(), nullptr, 0);
          return true;
        }
    }
    return false;
  };
  ASSERT_TRUE(kill_busy(kPredicates));
  ASSERT_TRUE(kill_busy(kGrounder));
  ASSERT_EQ(wait_exit(c.pid, 300), 0) << read_file(c.log);
  validate(kExamples + "roof_bolting_1.json", plan);
  const std::string master = read_file(daemons_[0].log);
  EXPECT_NE(master.find("gone"), std::string::npos) << master;  // it noticed and re-sent
}

// Regression: the master dropped a gone worker's job writer while holding its dispatch lock.
// Deleting a DDS writer waits for the receive thread, and that thread could be waiting for
// the same lock to deliver another worker's status: the master deadlocked (it dispatched
// nothing more and ignored SIGTERM). Workers now come and go by the dozen while others
// report; the master must keep serving and stop cleanly (TearDown).
TEST_F(Cluster, WorkersComingAndGoingWhileOthersReportDoNotStallTheMaster) {
  constexpr int kInstances = 16;
  std::vector<Process> crowds;
  auto start_crowd = [&](int k) {
    crowds.push_back(
        spawn({GTAMP_PREDICATES_BIN, "--instances", std::to_string(kInstances), "--id", "crowd" + std::to_string(k)},
              env_, log("crowd" + std::to_string(k))));
    ASSERT_GT(crowds.back().pid, 0);
  };
  auto heard = [&](const std::string& prefix) {
    std::size_t n = 0;
    for (const auto& w : client_->workers(0.6)) n += w.worker_id().rfind(prefix, 0) == 0;
    return n;
  };
  start_crowd(0);
  for (int k = 1; k <= 4; ++k) {
    start_crowd(k);  // the next crowd reports while the previous one is dropped
    const auto t0 = Clock::now();
    while (heard("crowd" + std::to_string(k) + "-") < kInstances && since(t0) < 30) {
    }
    Process& gone = crowds[k - 1];
    kill(gone.pid, SIGKILL);
    waitpid(gone.pid, nullptr, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(kWorkerTimeoutS * 1000) + 1500));
  }
  // The master still dispatches: a problem submitted now gets a valid plan.
  const std::string plan = (dir_ / "tiny_plan.json").string();
  Process ok = gtamp({"submit", kExamples + "tiny.json", "--wait", "--first", "-o", plan}, "after-churn");
  EXPECT_EQ(wait_exit(ok.pid, 120), 0) << read_file(ok.log) << read_file(daemons_[0].log);
  validate(kExamples + "tiny.json", plan);
  kill(crowds.back().pid, SIGTERM);
  EXPECT_EQ(wait_exit(crowds.back().pid, 15), 0) << read_file(crowds.back().log);
  EXPECT_NE(read_file(daemons_[0].log).find("crowd3-15 gone"), std::string::npos);
}

TEST_F(Cluster, BadProblemsGetNamedErrorsAndTheDaemonsServeTheNext) {
  // A malformed file fails in the client, naming the file.
  const std::string bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << "{ \"name\": \"x\", \"robots\": [ ";
  Process m = gtamp({"submit", bad, "--wait"}, "malformed");
  EXPECT_EQ(wait_exit(m.pid, 30), 2);
  EXPECT_NE(read_file(m.log).find("bad.json"), std::string::npos) << read_file(m.log);
  // A problem naming a URDF the master cannot find reaches the daemons and comes back as
  // an error naming the path.
  proto::SubmitRequest missing = submission("tiny.json", 30, true);
  missing.mutable_problem()->mutable_robots(0)->clear_urdf_xml();
  missing.mutable_problem()->mutable_robots(0)->set_urdf("/nonexistent/gone.urdf");
  const std::string id = client_->submit(missing);
  auto r = client_->wait(id, 30);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplyKind::kError);
  EXPECT_NE(r->message.find("/nonexistent/gone.urdf"), std::string::npos) << r->message;
  // A payload that is not a submission at all.
  proto::SubmitRequest garbage = submission("tiny.json", 30, true);
  garbage.mutable_problem()->mutable_robots(0)->set_urdf_xml("not xml");
  auto rg = client_->wait(client_->submit(garbage), 30);
  ASSERT_TRUE(rg);
  EXPECT_EQ(rg->kind, ReplyKind::kError);
  // A URDF naming a mesh that did not come with it, and one whose mesh is not a mesh.
  const std::string mesh_urdf =
      "<robot name='m'><link name='base_link'><collision><geometry><mesh filename='package://p/m.stl'/></geometry>"
      "</collision></link><link name='tool0'/><joint name='t' type='fixed'><parent link='base_link'/>"
      "<child link='tool0'/></joint></robot>";
  proto::SubmitRequest no_mesh = submission("tiny.json", 30, true);
  no_mesh.mutable_problem()->mutable_robots(0)->set_urdf_xml(mesh_urdf);
  no_mesh.mutable_problem()->mutable_robots(0)->clear_files();
  auto rn = client_->wait(client_->submit(no_mesh), 30);
  ASSERT_TRUE(rn);
  EXPECT_EQ(rn->kind, ReplyKind::kError);
  EXPECT_NE(rn->message.find("link 'base_link'"), std::string::npos) << rn->message;
  EXPECT_NE(rn->message.find("package://p/m.stl"), std::string::npos) << rn->message;
  proto::SubmitRequest bad_mesh = no_mesh;
  (*bad_mesh.mutable_problem()->mutable_robots(0)->mutable_files())["package://p/m.stl"] = "not a mesh";
  auto rb = client_->wait(client_->submit(bad_mesh), 30);
  ASSERT_TRUE(rb);
  EXPECT_EQ(rb->kind, ReplyKind::kError);
  EXPECT_NE(rb->message.find("m.stl"), std::string::npos) << rb->message;
  // Budgets of NaN, -5 and 1e300, and a NaN elsewhere in the problem, sent past the CLI's own
  // check: input errors naming the field.
  for (double budget : {std::nan(""), -5.0, 1e300}) {
    proto::SubmitRequest bad_budget = submission("tiny.json", 30, true);
    bad_budget.set_budget_s(budget);
    auto rb2 = client_->wait(client_->submit(bad_budget), 30);
    ASSERT_TRUE(rb2) << budget;
    EXPECT_EQ(rb2->kind, ReplyKind::kError) << budget;
    EXPECT_EQ(rb2->status, ReplyStatus::kBadInput) << budget;
    EXPECT_NE(rb2->message.find("budget_s"), std::string::npos) << rb2->message;
  }
  proto::SubmitRequest nan_home = submission("tiny.json", 30, true);
  nan_home.mutable_problem()->mutable_settings()->set_collision_margin(std::nan(""));
  auto rh = client_->wait(client_->submit(nan_home), 30);
  ASSERT_TRUE(rh);
  EXPECT_EQ(rh->status, ReplyStatus::kBadInput);
  EXPECT_NE(rh->message.find("settings.collision_margin"), std::string::npos) << rh->message;
  // The CLI refuses a bad --budget before it sends anything.
  Process nb = gtamp({"submit", kExamples + "tiny.json", "--wait", "--budget", "nan"}, "nan-budget");
  EXPECT_EQ(wait_exit(nb.pid, 30), 2) << read_file(nb.log);
  EXPECT_NE(read_file(nb.log).find("budget_s"), std::string::npos) << read_file(nb.log);
  // The daemons are all still up and serve the next problem.
  const std::string plan = (dir_ / "tiny_plan.json").string();
  Process ok = gtamp({"submit", kExamples + "tiny.json", "--wait", "--first", "-o", plan}, "next");
  EXPECT_EQ(wait_exit(ok.pid, 120), 0) << read_file(ok.log);
  validate(kExamples + "tiny.json", plan);
  for (const auto& d : daemons_) EXPECT_EQ(waitpid(d.pid, nullptr, WNOHANG), 0) << d.log;
}

// Regression: `gtamp cancel` used to write the cancel and exit at once; a sample lost on the
// loopback socket was then never re-sent (about one run in three here), and the problem ran
// on. The client now waits for the master's cancel_ack, re-sending each second.
TEST_F(Cluster, CancelStopsThatProblemsWorkWithinASecondAndOthersGoOn) {
  // Three arms among 18 objects, anytime, with planned trajectories: about 9 s of work in
  // process on an idle machine, so it is still running when the cancel comes (in
  // CONFIGURATIONS mode it now plans to its optimum within a few seconds).
  proto::SubmitRequest slow_request = submission("generated/t2_r3.json", 200, false);
  slow_request.mutable_problem()->mutable_settings()->set_motion_mode(proto::TRAJECTORIES);
  const std::string slow = client_->submit(slow_request);
  // Wait until it is being worked on.
  const auto t0 = Clock::now();
  bool busy = false;
  while (!busy && since(t0) < 60)
    for (const auto& w : client_->workers(0.3)) busy = busy || w.current_problem() == slow;
  ASSERT_TRUE(busy);
  const std::string plan = (dir_ / "tiny_plan.json").string();
  Process other = gtamp({"submit", kExamples + "tiny.json", "--wait", "--first", "-o", plan}, "other");
  Process cancel = gtamp({"cancel", slow}, "cancel");
  const auto tc = Clock::now();
  ASSERT_EQ(wait_exit(cancel.pid, 30), 0) << read_file(cancel.log);
  EXPECT_NE(read_file(cancel.log).find("cancel acknowledged"), std::string::npos) << read_file(cancel.log);
  // The one-second bound is asserted in process (EmbeddedService); across processes on a
  // loaded 2-core machine the reply is given more time.
  auto r = client_->wait(slow, 60);
  ASSERT_TRUE(r) << read_file(daemons_[0].log);
  EXPECT_EQ(r->kind, ReplyKind::kCancelled);
  // Within a second of the cancel no worker is doing anything for that problem.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  bool still = false;
  for (const auto& w : client_->workers(0.6)) still = still || w.current_problem() == slow;
  EXPECT_FALSE(still);
  EXPECT_LT(since(tc), 30.0);
  EXPECT_EQ(wait_exit(other.pid, 120), 0) << read_file(other.log);
  validate(kExamples + "tiny.json", plan);
  Process st = gtamp({"status", slow}, "status");
  EXPECT_EQ(wait_exit(st.pid, 30), 0);
  EXPECT_NE(read_file(st.log).find("cancelled"), std::string::npos) << read_file(st.log);
}

// SIGKILL of the master with three problems in flight; a new master on the same store resumes
// them, the clients still waiting get their plans (valid), and workers drop the old master's
// jobs. The predicate workers are frozen (SIGSTOP) while the problems are submitted, so that
// all three are surely in flight (holding or waiting for predicate jobs) when the master dies,
// and thawed when the new master starts. Prints the time from the restart to the last plan
// (deploy/README.md quotes it).
TEST_F(Cluster, MasterKilledWithProblemsInFlightResumesThemOnRestart) {
  freeze_predicates(true);
  const std::vector<std::string> files = {"packaging.json", "packaging.json", "tiny.json"};
  std::vector<Process> clients;
  std::vector<std::string> ids, plans;
  for (std::size_t i = 0; i < files.size(); ++i) {
    plans.push_back((dir_ / ("plan" + std::to_string(i) + ".json")).string());
    clients.push_back(
        gtamp({"submit", kExamples + files[i], "--wait", "--first", "-o", plans.back()}, "client" + std::to_string(i)));
  }
  for (const auto& c : clients) {
    ids.push_back(submitted_id(c));
    ASSERT_FALSE(ids.back().empty()) << read_file(c.log);
  }
  // Every problem is accepted and none has finished: kill the master now. Under load the
  // master may still be parsing one when its id is printed (regression: the state was read
  // once, found QUEUED, and the test failed).
  for (const auto& id : ids)
    ASSERT_EQ(wait_for_state(id, proto::RUN_STATE_PREDICATES), proto::RUN_STATE_PREDICATES) << id;
  kill(daemons_[0].pid, SIGKILL);
  killed_.insert(daemons_[0].pid);
  waitpid(daemons_[0].pid, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  for (const auto& c : clients) EXPECT_EQ(waitpid(c.pid, nullptr, WNOHANG), 0) << "a client gave up: " << c.log;
  const auto restart = Clock::now();
  daemons_.push_back(start_master("master2"));
  freeze_predicates(false);
  ASSERT_GT(daemons_.back().pid, 0);
  double last = 0;
  for (std::size_t i = 0; i < clients.size(); ++i) {
    EXPECT_EQ(wait_exit(clients[i].pid, 240), 0) << read_file(clients[i].log) << read_file(daemons_.back().log);
    last = std::max(last, since(restart));
    validate(kExamples + files[i], plans[i]);
  }
  std::printf("restart to the last resumed problem's plan: %.1f s\n", last);
  const std::string master2 = read_file(daemons_.back().log);
  EXPECT_NE(master2.find("resuming 3 unfinished problem(s)"), std::string::npos) << master2;
  // The workers that had jobs of the first master heard of the second and dropped those jobs.
  bool dropped = false;
  for (const auto& d : daemons_) dropped = dropped || read_file(d.log).find("the master is now") != std::string::npos;
  EXPECT_TRUE(dropped);
  // The new master lists them as done, from the store.
  for (const auto& id : ids) {
    auto st = status_of(id);
    ASSERT_TRUE(st) << id;
    EXPECT_EQ(st->run_state(), proto::RUN_STATE_DONE) << id;
  }
}

// `gtamp submit` without --wait prints the id and returns; the problem runs on; `gtamp result`
// fetches its plan from the store, and `gtamp status` lists it with its age. A waiting client
// killed without --detach has its problem cancelled once its lease runs out.
TEST_F(Cluster, DetachedSubmissionResultLaterAndLeaseOfADeadClient) {
  Process s = gtamp({"submit", kExamples + "tiny.json", "--first"}, "submit-detached");
  ASSERT_EQ(wait_exit(s.pid, 60), 0) << read_file(s.log);
  std::string id = read_file(s.log);
  id = id.substr(0, id.find('\n'));
  id = id.substr(id.rfind('\n') == std::string::npos ? 0 : id.rfind('\n') + 1);
  ASSERT_FALSE(id.empty());
  const std::string plan = (dir_ / "detached_plan.json").string();
  Process r = gtamp({"result", id, "--wait", "-o", plan}, "result");
  ASSERT_EQ(wait_exit(r.pid, 120), 0) << read_file(r.log);
  EXPECT_NE(read_file(r.log).find("plan for " + id), std::string::npos) << read_file(r.log);
  validate(kExamples + "tiny.json", plan);
  // Again, checked against the caller's own problem file; and an unknown id.
  Process r2 = gtamp({"result", id, "--problem", kExamples + "tiny.json"}, "result2");
  EXPECT_EQ(wait_exit(r2.pid, 60), 0) << read_file(r2.log);
  Process r3 = gtamp({"result", "no-such-problem"}, "result3");
  EXPECT_EQ(wait_exit(r3.pid, 60), 1) << read_file(r3.log);
  EXPECT_NE(read_file(r3.log).find("no problem with id 'no-such-problem'"), std::string::npos) << read_file(r3.log);
  Process st = gtamp({"status"}, "status");
  EXPECT_EQ(wait_exit(st.pid, 30), 0);
  EXPECT_NE(read_file(st.log).find(id), std::string::npos) << read_file(st.log);
  EXPECT_NE(read_file(st.log).find(" age "), std::string::npos) << read_file(st.log);

  // A client that waits (no --detach) and dies: its problem is cancelled after the lease.
  // One with --detach too, killed at the same time, runs on.
  freeze_predicates(true);
  Process w = gtamp({"submit", kExamples + "tiny.json", "--wait"}, "leased");
  Process wd = gtamp({"submit", kExamples + "tiny.json", "--wait", "--detach", "--first", "--budget", "120"},
                     "detached-waiting");
  const std::string leased = submitted_id(w), kept = submitted_id(wd);
  ASSERT_FALSE(leased.empty()) << read_file(w.log);
  ASSERT_FALSE(kept.empty()) << read_file(wd.log);
  for (pid_t pid : {w.pid, wd.pid}) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  const auto t0 = Clock::now();
  std::optional<proto::ProblemStatus> ls;
  while (since(t0) < 40) {
    ls = status_of(leased);
    if (ls && ls->run_state() == proto::RUN_STATE_CANCELLED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  ASSERT_TRUE(ls);
  EXPECT_EQ(ls->run_state(), proto::RUN_STATE_CANCELLED) << ls->message();
  EXPECT_NE(ls->message().find("renewed nothing"), std::string::npos) << ls->message();
  EXPECT_GE(since(t0), kLeaseS - 3);  // not before its lease ran out
  auto ks = status_of(kept);
  ASSERT_TRUE(ks);
  EXPECT_EQ(ks->run_state(), proto::RUN_STATE_PREDICATES) << ks->message();

  // SIGTERM leaves the kept problem unfinished in the store; a master restarted with
  // --keep-finished 0 deletes the two finished problems and resumes the kept one. (A new
  // master also discovers the thawed workers afresh: the old one may not hear them again
  // within a minute, its DDS participant having dropped them while they were frozen.)
  Process before = gtamp({"result", id}, "result-before-restart");
  EXPECT_EQ(wait_exit(before.pid, 60), 0) << read_file(before.log);
  kill(daemons_[0].pid, SIGTERM);
  EXPECT_EQ(wait_exit(daemons_[0].pid, 15), 0) << read_file(daemons_[0].log);
  killed_.insert(daemons_[0].pid);
  freeze_predicates(false);  // only now: the old master must not finish the kept problem
  daemons_.push_back(spawn({GTAMP_MASTER_BIN, "--store", store(), "--keep-finished", "0"}, env_, log("master2")));
  ASSERT_TRUE(client_->wait_for_master(20));
  const std::string kept_plan = (dir_ / "kept_plan.json").string();
  Process rk = gtamp({"result", kept, "--wait", "-o", kept_plan}, "result-kept");
  ASSERT_EQ(wait_exit(rk.pid, 120), 0) << read_file(rk.log) << read_file(daemons_.back().log);
  validate(kExamples + "tiny.json", kept_plan);
  Process gone = gtamp({"result", id}, "result-after-retention");
  EXPECT_EQ(wait_exit(gone.pid, 60), 1) << read_file(gone.log);
  EXPECT_NE(read_file(gone.log).find("no problem with id '" + id + "'"), std::string::npos) << read_file(gone.log);
  const std::string master2 = read_file(daemons_.back().log);
  EXPECT_NE(master2.find("deleted 2 problem(s)"), std::string::npos) << master2;
  EXPECT_NE(master2.find("resuming 1 unfinished problem(s)"), std::string::npos) << master2;
}

// A participant that writes a plan reply with an invalid plan for a waiting client's problem:
// the client validates it against its own problem, rejects it (exit 1, message). A reply
// addressed to it about a problem it never submitted is ignored.
TEST_F(Cluster, AForgedPlanReplyIsRejectedByTheWaitingClient) {
  freeze_predicates(true);  // the problem waits for its predicates while the forger writes
  Process w = gtamp({"submit", kExamples + "tiny.json", "--wait"}, "victim");
  const std::string id = submitted_id(w);
  ASSERT_FALSE(id.empty()) << read_file(w.log);
  auto st = status_of(id);
  ASSERT_TRUE(st);
  const std::string victim = st->client();
  Writer<Envelope> forger(*participant_, topic::kReplies, kStream);
  const auto t0 = Clock::now();
  while (forger.matched() < 2 && since(t0) < 20) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  Envelope other;
  other.problem_id("someone-elses-problem");
  other.kind(to_string(ReplyKind::kError));
  other.status(to_string(ReplyStatus::kFailed));
  other.sender("master");
  other.target(victim);
  other.message("forged");
  ASSERT_TRUE(forger.write(other));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(waitpid(w.pid, nullptr, WNOHANG), 0) << read_file(w.log);  // still waiting
  proto::SearchReport report;
  report.set_found(true);
  report.set_time_steps(1);
  report.mutable_plan()->set_problem(st->name());  // a plan with no steps: no goal is reached
  Envelope forged;
  forged.problem_id(id);
  forged.kind(to_string(ReplyKind::kPlan));
  forged.status(to_string(ReplyStatus::kOk));
  forged.sender("master");
  forged.target(victim);
  set_payload(forged, report.SerializeAsString());
  ASSERT_TRUE(forger.write(forged));
  EXPECT_EQ(wait_exit(w.pid, 30), 1) << read_file(w.log);
  const std::string out = read_file(w.log);
  EXPECT_NE(out.find("fails validation against the problem, rejected"), std::string::npos) << out;
  EXPECT_NE(out.find("ignored"), std::string::npos) << out;  // the other problem's reply
  client_->cancel(id, 10);
  freeze_predicates(false);
}

// A store path the master cannot use stops it at startup: exit 2, a message naming the path
// and the cause (a corrupt file; a path under a regular file, which cannot be created).
TEST(MasterStore, AnUnusableStoreStopsTheMasterAtStartupWithAClearError) {
  const fs::path dir = fs::temp_directory_path() / ("gtamp-store-" + random_id());
  fs::create_directories(dir);
  const std::string corrupt = (dir / "corrupt.db").string();
  std::ofstream(corrupt) << std::string(8192, 'x');
  const std::vector<std::string> env = {"GTAMP_DOMAIN=" + std::to_string(getpid() % 200 + 10),
                                        "GTAMP_DDS_PROFILE=loopback", "GTAMP_CLUSTER=ctest-store-" + random_id()};
  const std::vector<std::pair<std::string, std::string>> cases = {{corrupt, "not a job store"},
                                                                  {corrupt + "/jobs.db", "cannot open or create"}};
  for (const auto& [path, cause] : cases) {
    const std::string log = (dir / "master.log").string();
    const Process m = spawn({GTAMP_MASTER_BIN, "--store", path}, env, log);
    ASSERT_GT(m.pid, 0);
    EXPECT_EQ(wait_exit(m.pid, 30), 2) << read_file(log);
    const std::string out = read_file(log);
    EXPECT_NE(out.find("job store '" + path + "'"), std::string::npos) << out;
    EXPECT_NE(out.find(cause), std::string::npos) << out;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gtamp::service
