// The master's job store on temporary files (no DDS), and the number checks of submissions.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "gtamp.pb.h"
#include "gtamp/core/error.hpp"
#include "gtamp/service/job_store.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/service/submission_check.hpp"

namespace gtamp::service {
namespace {

namespace fs = std::filesystem;

class Store : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gtamp-store-" + random_id());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name = "jobs.db") const { return (dir_ / name).string(); }

  static StoredProblem problem(const std::string& id, double submitted_at) {
    StoredProblem p;
    p.id = id;
    p.name = "name-" + id;
    p.client = "client-1";
    p.kind = "submit";
    p.submission = std::string(
        "\x08\x00\x12\x03"
        "abc",
        7);  // bytes with a NUL in them
    p.state = proto::RUN_STATE_QUEUED;
    p.submitted_at = submitted_at;
    return p;
  }

  fs::path dir_;
};

TEST_F(Store, ReopeningKeepsProblemsStatesBestPlansAndResults) {
  const double t = JobStore::now();
  {
    JobStore s(path());
    s.put(problem("a", t - 2));
    s.put(problem("b", t - 1));
    s.update_state("a", proto::RUN_STATE_SEARCH, "", 0);
    s.put_best("a", "best-bytes", 7);
    s.finish("b", proto::RUN_STATE_DONE, "no skeleton", proto::NO_PLAN_NO_SKELETON, "no_plan", "no_plan", "none found",
             std::string("\x01\x00\x02", 3));
    s.put(problem("a", t));  // a re-sent submission: the first one stays
  }
  JobStore s(path());
  const auto all = s.list();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, "a");  // oldest first
  EXPECT_EQ(all[0].name, "name-a");
  EXPECT_EQ(all[0].state, proto::RUN_STATE_SEARCH);
  EXPECT_EQ(all[0].best_steps, 7);
  EXPECT_FALSE(all[0].finished());
  EXPECT_TRUE(all[0].submission.empty());  // list() leaves the bytes out
  const auto a = s.get("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->submission, problem("a", 0).submission);
  EXPECT_EQ(a->best, "best-bytes");
  EXPECT_NEAR(a->submitted_at, t - 2, 1e-3);
  const auto b = s.get("b");
  ASSERT_TRUE(b);
  EXPECT_TRUE(b->finished());
  EXPECT_EQ(b->final_kind, "no_plan");
  EXPECT_EQ(b->final_message, "none found");
  EXPECT_EQ(b->final_payload, std::string("\x01\x00\x02", 3));
  EXPECT_EQ(b->no_plan_reason, proto::NO_PLAN_NO_SKELETON);
  EXPECT_EQ(b->message, "no skeleton");
  const auto open = s.unfinished();
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0].id, "a");
  EXPECT_EQ(open[0].submission, problem("a", 0).submission);
  EXPECT_FALSE(s.get("c"));
}

TEST_F(Store, RetentionDeletesOnlyProblemsFinishedBeforeTheCutoff) {
  JobStore s(path());
  const double t = JobStore::now();
  s.put(problem("old", t - 100));
  s.put(problem("running", t - 100));
  s.put(problem("new", t - 100));
  s.finish("old", proto::RUN_STATE_DONE, "", 0, "plan", "ok", "", "p");
  EXPECT_EQ(s.delete_finished_before(t - 10), 0);  // finished just now: kept
  s.finish("new", proto::RUN_STATE_DONE, "", 0, "plan", "ok", "", "p");
  EXPECT_EQ(s.delete_finished_before(JobStore::now() + 1), 2);
  const auto all = s.list();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].id, "running");  // unfinished problems are never deleted
}

TEST_F(Store, InMemoryStoreWorksAndKeepsNothing) {
  {
    JobStore s(":memory:");
    s.put(problem("a", 1));
    EXPECT_EQ(s.list().size(), 1u);
  }
  JobStore s(":memory:");
  EXPECT_TRUE(s.list().empty());
}

/// The StoreError message of opening `p`, or "" when it opens.
std::string open_error(const std::string& p) {
  try {
    JobStore s(p);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Store, CorruptUnwritableOrForeignFilesGiveAnErrorNamingThePath) {
  const std::string corrupt = path("corrupt.db");
  std::ofstream(corrupt) << std::string(8192, 'x');
  std::string e = open_error(corrupt);
  EXPECT_NE(e.find(corrupt), std::string::npos) << e;
  EXPECT_NE(e.find("not a job store"), std::string::npos) << e;
  // A path whose parent is a regular file cannot be created (whoever runs the test, root too).
  const std::string under_file = path("corrupt.db") + "/jobs.db";
  e = open_error(under_file);
  EXPECT_NE(e.find(under_file), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open or create"), std::string::npos) << e;
  // A directory is not a store either.
  e = open_error(dir_.string());
  EXPECT_NE(e.find(dir_.string()), std::string::npos) << e;
  // A read-only file (only a non-root user is refused writes).
  if (geteuid() != 0) {
    const std::string ro = path("ro.db");
    { JobStore s(ro); }
    fs::permissions(ro, fs::perms::owner_read);
    e = open_error(ro);
    EXPECT_NE(e.find("not writable"), std::string::npos) << e;
  }
  EXPECT_EQ(open_error(""), "job store: the path is empty");
}

TEST_F(Store, ASchemaNewerThanThisOneOrAForeignDatabaseIsRefused) {
  { JobStore s(path()); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  std::string e = open_error(path());
  EXPECT_NE(e.find("schema version 99"), std::string::npos) << e;
  EXPECT_NE(e.find(path()), std::string::npos) << e;
  // Another program's SQLite file with a table of that name.
  const std::string foreign = path("foreign.db");
  ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE problems (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  e = open_error(foreign);
  EXPECT_NE(e.find("not a job store"), std::string::npos) << e;
}

proto::SubmitRequest good_submission() {
  proto::SubmitRequest r;
  r.set_budget_s(30);
  auto* p = r.mutable_problem();
  p->set_name("p");
  auto* robot = p->add_robots();
  robot->set_name("r1");
  (*robot->mutable_home())["joint_1"] = 0.5;
  p->mutable_settings()->set_time_budget_s(60);
  return r;
}

std::string number_error(const proto::SubmitRequest& r) {
  try {
    check_submission_numbers(r, "sub.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SubmissionNumbers, BudgetsOfNanNegativeAndHugeAreRefusedNamingTheField) {
  EXPECT_EQ(number_error(good_submission()), "");
  for (double bad : {std::nan(""), -5.0, 1e300, std::numeric_limits<double>::infinity()}) {
    auto r = good_submission();
    r.set_budget_s(bad);
    const std::string e = number_error(r);
    EXPECT_NE(e.find("budget_s"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("sub.json"), std::string::npos) << e;
    auto s = good_submission();
    s.mutable_problem()->mutable_settings()->set_time_budget_s(bad);
    EXPECT_NE(number_error(s).find("problem.settings.time_budget_s"), std::string::npos) << number_error(s);
  }
}

TEST(SubmissionNumbers, EveryOtherNumberIsCheckedToo) {
  auto r = good_submission();
  (*r.mutable_problem()->mutable_robots(0)->mutable_home())["joint_1"] = std::nan("");
  EXPECT_NE(number_error(r).find("problem.robots[0].home.joint_1"), std::string::npos) << number_error(r);
  auto s = good_submission();
  s.mutable_problem()->mutable_robots(0)->set_max_acceleration(1e300);
  EXPECT_NE(number_error(s).find("problem.robots[0].max_acceleration"), std::string::npos) << number_error(s);
  auto t = good_submission();
  t.mutable_problem()->mutable_robots(0)->mutable_base_pose()->add_xyz(-std::numeric_limits<double>::infinity());
  EXPECT_NE(number_error(t).find("problem.robots[0].base_pose.xyz[0]"), std::string::npos) << number_error(t);
}

}  // namespace
}  // namespace gtamp::service
