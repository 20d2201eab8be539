// The master's job scheduling on a fake clock: assignment, results counted once, retries,
// leases, restarts, failed sends, cancel; the texts of the protocol's enums.
#include <gtest/gtest.h>

#include <chrono>

#include "gtamp/service/job_scheduler.hpp"
#include "gtamp/service/protocol.hpp"

namespace gtamp::service {
namespace {

using std::chrono::milliseconds;

struct Fixture {
  JobScheduler::Clock::time_point t{};
  JobScheduler s{[this] { return t; }};
  std::vector<JobOutcome> outcomes;
  Completions finished;

  JobCallback record() {
    return [this](JobOutcome o) { outcomes.push_back(std::move(o)); };
  }
  void advance(double seconds) {
    t += std::chrono::duration_cast<JobScheduler::Clock::duration>(std::chrono::duration<double>(seconds));
  }
  void status(const std::string& id, const std::string& kind, long pid = 1, int capacity = 1) {
    s.on_status(id, kind, "host", pid, capacity);
  }
  std::vector<JobSend> assign(const std::set<std::string>& reachable) { return s.assign(reachable, finished); }
  void result(const JobSend& send, bool ok, const std::string& text = "") {
    if (auto done = s.on_result(send.job, send.worker, send.attempt, ok, ok ? "" : text, ok ? text : ""))
      done->first(std::move(done->second));
  }
};

TEST(JobScheduler, SendsToAnIdleReachableWorkerOfTheRightKind) {
  Fixture f;
  f.status("p1", kPredicates);
  f.status("s1", kSolver);
  f.status("s2", kSolver);
  const auto id = f.s.add(JobKind::kSkeletons, "prob", "bytes", f.record());
  EXPECT_TRUE(f.assign({"p1"}).empty()) << "a predicates worker does not plan skeletons";
  const auto sends = f.assign({"p1", "s2"});
  ASSERT_EQ(sends.size(), 1u);
  EXPECT_EQ(sends[0].job, id);
  EXPECT_EQ(sends[0].worker, "s2");  // s1 is not reachable
  EXPECT_EQ(sends[0].kind, JobKind::kSkeletons);
  EXPECT_EQ(sends[0].problem, "prob");
  EXPECT_EQ(sends[0].payload, "bytes");
  EXPECT_EQ(sends[0].attempt, 1);
  EXPECT_TRUE(f.assign({"p1", "s1", "s2"}).empty()) << "the job is out";
}

TEST(JobScheduler, RespectsCapacityAndSpreadsLoad) {
  Fixture f;
  f.status("a", kSolver, 1, 2);
  f.status("b", kSolver, 2, 1);
  for (int i = 0; i < 4; ++i) f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  const auto sends = f.assign({"a", "b"});
  ASSERT_EQ(sends.size(), 3u) << "capacities 2 + 1";
  int on_a = 0;
  for (const auto& s : sends) on_a += s.worker == "a";
  EXPECT_EQ(on_a, 2);
  EXPECT_EQ(sends[0].worker, "a");  // equal load: the first worker
  EXPECT_EQ(sends[1].worker, "b");  // then the less busy one
  f.result(sends[1], true, "done");
  const auto next = f.assign({"a", "b"});
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].worker, "b");
}

TEST(JobScheduler, CountsEachResultOnce) {
  Fixture f;
  f.status("s1", kSolver);
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  const auto sends = f.assign({"s1"});
  ASSERT_EQ(sends.size(), 1u);
  auto wrong_sender = sends[0];
  wrong_sender.worker = "s9";
  f.result(wrong_sender, true, "x");
  auto wrong_attempt = sends[0];
  wrong_attempt.attempt = 2;
  f.result(wrong_attempt, true, "x");
  EXPECT_TRUE(f.outcomes.empty());
  f.result(sends[0], true, "plan");
  f.result(sends[0], true, "plan");
  ASSERT_EQ(f.outcomes.size(), 1u);
  EXPECT_TRUE(f.outcomes[0].ok);
  EXPECT_EQ(f.outcomes[0].payload, "plan");
}

TEST(JobScheduler, RetriesAFailedJobUpToTheAttemptLimit) {
  Fixture f;
  f.status("s1", kSolver);
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    const auto sends = f.assign({"s1"});
    ASSERT_EQ(sends.size(), 1u) << attempt;
    EXPECT_EQ(sends[0].attempt, attempt);
    f.result(sends[0], false, "boom");
    EXPECT_EQ(f.outcomes.size(), attempt < kMaxAttempts ? 0u : 1u);
  }
  ASSERT_EQ(f.outcomes.size(), 1u);
  EXPECT_FALSE(f.outcomes[0].ok);
  EXPECT_EQ(f.outcomes[0].error, "failed 3 times, last on s1: boom");
  EXPECT_TRUE(f.assign({"s1"}).empty());
}

TEST(JobScheduler, ASilentWorkerIsGoneAfterItsLeaseAndItsJobsGoElsewhere) {
  Fixture f;
  f.status("s1", kSolver);
  f.status("s2", kSolver);
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  const auto first = f.assign({"s1"});
  ASSERT_EQ(first.size(), 1u);
  f.advance(kWorkerTimeoutS * 0.75);
  f.status("s2", kSolver);  // s2 renews its lease, s1 stays silent
  EXPECT_TRUE(f.s.expire().empty());
  f.advance(kWorkerTimeoutS * 0.5);
  EXPECT_EQ(f.s.expire(), std::vector<std::string>{"s1"});
  EXPECT_FALSE(f.s.has_worker("s1"));
  EXPECT_EQ(f.s.workers(), std::vector<std::string>{"s2"});
  const auto resent = f.assign({"s1", "s2"});
  ASSERT_EQ(resent.size(), 1u);
  EXPECT_EQ(resent[0].job, first[0].job);
  EXPECT_EQ(resent[0].worker, "s2");
  EXPECT_EQ(resent[0].attempt, 2);
  f.result(first[0], true, "late");  // the gone worker's result does not count
  EXPECT_TRUE(f.outcomes.empty());
  f.result(resent[0], true, "plan");
  ASSERT_EQ(f.outcomes.size(), 1u);
  EXPECT_EQ(f.outcomes[0].payload, "plan");
}

TEST(JobScheduler, JobsOfARestartedWorkerAreSentAgain) {
  Fixture f;
  f.status("s1", kSolver, 100);
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  ASSERT_EQ(f.assign({"s1"}).size(), 1u);
  f.status("s1", kSolver, 100);  // the same process: nothing changes
  EXPECT_TRUE(f.assign({"s1"}).empty());
  f.status("s1", kSolver, 200);  // another process under the same id
  const auto again = f.assign({"s1"});
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].attempt, 2);
}

TEST(JobScheduler, AJobOutOfAttemptsGivesUp) {
  Fixture f;
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    f.status("s1", kSolver, attempt);  // each send's worker restarts before answering
    ASSERT_EQ(f.assign({"s1"}).size(), 1u);
  }
  f.status("s1", kSolver, 99);
  EXPECT_TRUE(f.assign({"s1"}).empty());
  ASSERT_EQ(f.finished.size(), 1u);
  EXPECT_FALSE(f.finished[0].second.ok);
  EXPECT_EQ(f.finished[0].second.error.rfind("gave up after 3 attempts: worker s1 restarted", 0), 0u)
      << f.finished[0].second.error;
}

TEST(JobScheduler, AFailedSendGoesBackUnlessTheJobMovedOn) {
  Fixture f;
  f.status("s1", kSolver);
  f.status("s2", kSolver);
  f.s.add(JobKind::kSkeletons, "prob", "", f.record());
  const auto first = f.assign({"s1"});
  ASSERT_EQ(first.size(), 1u);
  f.s.send_failed(first[0].job, "s2");  // not where it is: ignored
  EXPECT_TRUE(f.assign({"s1", "s2"}).empty());
  f.s.send_failed(first[0].job, "s1");
  const auto again = f.assign({"s2"});
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].worker, "s2");
  EXPECT_EQ(again[0].attempt, 2);
}

TEST(JobScheduler, CancelDropsAProblemsJobsOrOneJob) {
  Fixture f;
  f.status("s1", kSolver, 1, 4);
  const auto a = f.s.add(JobKind::kSkeletons, "p", "", f.record());
  const auto b = f.s.add(JobKind::kSkeletons, "p", "", f.record());
  const auto c = f.s.add(JobKind::kSkeletons, "q", "", f.record());
  const auto sent = f.assign({"s1"});
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_EQ(f.s.cancel("p", b).size(), 1u);
  EXPECT_EQ(f.s.cancel("p").size(), 1u);  // a
  EXPECT_TRUE(f.s.cancel("p").empty());
  for (const auto& s : sent) f.result(s, true, s.job);
  ASSERT_EQ(f.outcomes.size(), 1u) << "results of cancelled jobs are dropped";
  EXPECT_EQ(f.outcomes[0].payload, c);
  (void)a;
}

TEST(JobScheduler, CountsReachableWorkersOfAKind) {
  Fixture f;
  f.status("s1", kSolver);
  f.status("s2", kSolver);
  f.status("g1", kGrounder);
  EXPECT_EQ(f.s.count(kSolver, {"s1", "g1"}), 1);
  EXPECT_EQ(f.s.count(kGrounder, {"s1", "g1"}), 1);
  EXPECT_EQ(f.s.count(kGrounder, {}), 0);
}

TEST(JobScheduler, WaitEndsAfterStop) {
  Fixture f;
  EXPECT_TRUE(f.s.wait(milliseconds(1)));
  f.s.stop();
  EXPECT_FALSE(f.s.wait(milliseconds(1)));
}

/// Every value of `E` from 0 to `count` - 1 parses back from its text.
template <class E>
void expect_round_trip(int count) {
  for (int i = 0; i < count; ++i) {
    const auto value = static_cast<E>(i);
    EXPECT_EQ(parse<E>(to_string(value)), value) << to_string(value);
  }
}

TEST(Protocol, EveryKindAndStatusParsesBackFromItsText) {
  expect_round_trip<SubmitKind>(2);
  expect_round_trip<ControlKind>(4);
  expect_round_trip<BroadcastKind>(3);
  expect_round_trip<ReplyKind>(10);
  expect_round_trip<ReplyStatus>(10);
  expect_round_trip<JobKind>(4);
  expect_round_trip<JobStatus>(2);
  expect_round_trip<proto::RunState>(proto::RunState_ARRAYSIZE);
  expect_round_trip<proto::NoPlanReason>(proto::NoPlanReason_ARRAYSIZE);
}

TEST(Protocol, TheWireTextsStayAsTheyWere) {
  EXPECT_EQ(to_string(SubmitKind::kNavigation), "submit_nav");
  EXPECT_EQ(to_string(ReplyKind::kNoPlan), "no_plan");
  EXPECT_EQ(to_string(ReplyKind::kCancelAck), "cancel_ack");
  EXPECT_EQ(to_string(ReplyStatus::kUnknownProblem), "unknown_problem");
  EXPECT_EQ(to_string(JobKind::kGround), "ground");
  EXPECT_EQ(to_string(proto::RUN_STATE_QUEUED), "queued");
  EXPECT_EQ(to_string(proto::NO_PLAN_TIME_BUDGET), "time budget ran out");
}

TEST(Protocol, AnUnknownTextParsesToNothing) {
  EXPECT_FALSE(parse<ReplyKind>("plans"));
  EXPECT_FALSE(parse<JobKind>(""));
  EXPECT_FALSE(parse<ControlKind>("submit"));
}

}  // namespace
}  // namespace gtamp::service
