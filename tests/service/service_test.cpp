// The planning service in one process: the codec, then an embedded cluster on its own DDS
// domain serving good and bad problems, and cancel.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "gtamp/core/error.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/validator.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/service/client.hpp"
#include "gtamp/service/cluster.hpp"
#include "gtamp/service/codec.hpp"
#include "gtamp/service/protocol.hpp"
#include "gtamp/service/worker.hpp"
#include "gtamp/validator/validator.hpp"

namespace gtamp::service {
namespace {

const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";

DdsConfig test_config() {
  DdsConfig c;
  c.domain = static_cast<int>(getpid() % 200) + 10;  // each test process on its own domain
  c.profile = "loopback";
  c.cluster = "test-" + random_id();
  return c;
}

proto::SubmitRequest submission(const std::string& file, double budget, bool first) {
  return read_submission(kExamples + file, budget, first);
}

TEST(Codec, SkeletonRoundTripAndBadIndex) {
  Cmtg graph;
  graph.actions.resize(3);
  Skeleton s;
  s.steps = {{0, 2}, {1}};
  const Skeleton back = skeleton_from_proto(skeleton_to_proto(s), graph);
  EXPECT_EQ(back.steps, s.steps);
  proto::SkeletonMsg bad;
  bad.add_steps()->add_actions(7);
  EXPECT_THROW(skeleton_from_proto(bad, graph), InputError);
}

TEST(Codec, GroundedSequenceSurvivesThePlanFormat) {
  const Scene scene = Scene::load(kExamples + "tiny.json");
  const auto table = compute_predicates(scene, Deadline::in(30));
  SearchOptions options;
  options.deadline = Deadline::in(30);
  options.stop_at_first = true;
  const SearchResult result = search_plan(scene, table, options);
  ASSERT_TRUE(result.found) << result.message;
  Manipulator m(scene, 1);
  const GroundedSequence seq = sequence_from_plan(scene, result.plan, &m);
  ASSERT_EQ(seq.size(), static_cast<std::size_t>(result.plan.steps_size()));
  // Written again, the sequence gives the same plan.
  EXPECT_EQ(to_plan(scene, seq).SerializeAsString(), result.plan.SerializeAsString());
  EXPECT_EQ(objects_moved(seq).size(), 1u);
  // The rebuilt volume holds the moved box at its place pose.
  const auto& a = seq[0].actions[0];
  EXPECT_TRUE(seq[0].volume.overlaps(scene.objects()[a.object].shape, a.place_pose));
  EXPECT_GT(seq[0].volume.size(), 1u);  // and the robot's sweep
  // Without a manipulator, no volume is built.
  EXPECT_TRUE(sequence_from_plan(scene, result.plan, nullptr)[0].volume.empty());
}

TEST(Codec, UnknownNamesInAPlanAreInputErrors) {
  const Scene scene = Scene::load(kExamples + "tiny.json");
  proto::Plan plan;
  plan.add_steps()->add_motions()->set_robot("R9");
  EXPECT_THROW(sequence_from_plan(scene, plan, nullptr), InputError);
}

// A waypoint far outside a robot's bounds once made sweeping the path overflow (fuzz
// regression ground-job-huge-waypoint): it is an input error naming the robot.
TEST(Codec, WaypointsOutsideTheBoundsOrTimesGoingBackAreInputErrors) {
  const Scene scene = Scene::load(kExamples + "tiny.json");
  Manipulator m(scene, 1);
  const RobotInstance& robot = scene.robots().front();
  auto plan_with = [&](double q0, double t1) {
    proto::Plan plan;
    auto* motion = plan.add_steps()->add_motions();
    motion->set_robot(robot.name);
    for (double t : {0.0, t1}) {
      auto* wp = motion->mutable_trajectory()->add_waypoints();
      wp->set_time(t);
      for (int j = 0; j < robot.model->dof(); ++j) wp->add_positions(j == 0 && t > 0 ? q0 : robot.home[j]);
    }
    return plan;
  };
  EXPECT_EQ(sequence_from_plan(scene, plan_with(robot.home[0], 1.0), &m).size(), 1u);
  for (double bad : {5.7e233, -1e9, std::nan("")}) {
    try {
      sequence_from_plan(scene, plan_with(bad, 1.0), &m);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(robot.name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(sequence_from_plan(scene, plan_with(robot.home[0], -1.0), &m), InputError);
}

// Action times out of order once made the carried sweep slice a path backwards (fuzz
// regression ground-job-action-times-out-of-order).
TEST(Codec, ActionTimesOutOfOrderAreInputErrors) {
  const Scene scene = Scene::load(kExamples + "tiny.json");
  proto::Plan plan;
  read_json_file(kExamples + "tiny_plan.json", plan);
  ASSERT_GT(plan.steps_size(), 0);
  ASSERT_GT(plan.steps(0).actions_size(), 0);
  Manipulator m(scene, 1);
  EXPECT_EQ(sequence_from_plan(scene, plan, &m).size(), static_cast<std::size_t>(plan.steps_size()));
  auto* action = plan.mutable_steps(0)->mutable_actions(0);
  action->set_pick_time(action->place_time() + 1.0);
  EXPECT_THROW(sequence_from_plan(scene, plan, &m), InputError);
  action->set_pick_time(std::nan(""));
  EXPECT_THROW(sequence_from_plan(scene, plan, &m), InputError);
}

TEST(Codec, AGroundingReplyNamingAnObjectThatIsNotMovableIsAnInputError) {
  const Scene scene = Scene::load(kExamples + "tiny.json");
  GroundingResult g;
  g.outcome = GroundingResult::Outcome::kPartial;
  g.to_relocate = {scene.movable_objects().front()};
  const GroundingResult back = grounding_from_proto(scene, grounding_to_proto(scene, g));
  EXPECT_EQ(back.outcome, GroundingResult::Outcome::kPartial);
  EXPECT_EQ(back.to_relocate, g.to_relocate);
  for (int bad : {-1, static_cast<int>(scene.objects().size()), 0}) {
    if (bad == 0 && scene.objects()[0].movable) continue;  // object 0 is fixed when the scene has a fixed object
    proto::GroundReply reply = grounding_to_proto(scene, g);
    reply.set_to_relocate(0, bad);
    EXPECT_THROW(grounding_from_proto(scene, reply), InputError) << bad;
  }
}

class EmbeddedService : public ::testing::Test {
 protected:
  void SetUp() override {
    cluster_ = std::make_unique<EmbeddedCluster>(test_config(), 1);
    client_ = std::make_unique<Client>(cluster_->participant());
    ASSERT_TRUE(client_->wait_for_master(10));
  }
  std::unique_ptr<EmbeddedCluster> cluster_;
  std::unique_ptr<Client> client_;
};

TEST_F(EmbeddedService, PlansTinyAndThePlanValidates) {
  const std::string id = client_->submit(submission("tiny.json", 60, true));
  const auto reply = client_->wait(id, 90);
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->kind, ReplyKind::kPlan) << reply->message;
  proto::SearchReport report;
  ASSERT_TRUE(report.ParseFromString(reply->payload));
  const Scene scene = Scene::load(kExamples + "tiny.json");
  const ValidationReport v = validate_plan(scene, report.plan());
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations.front().to_string());
}

TEST_F(EmbeddedService, AnAlreadySolvedProblemGetsTheEmptyPlanWithTimesFromTheStart) {
  const std::string id = client_->submit(submission("already_solved.json", 60, false));
  const auto reply = client_->wait(id, 90);
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->kind, ReplyKind::kPlan) << reply->message;
  proto::SearchReport report;
  ASSERT_TRUE(report.ParseFromString(reply->payload));
  EXPECT_EQ(report.time_steps(), 0);
  EXPECT_EQ(report.plan().steps_size(), 0);
  EXPECT_EQ(report.groundings(), 0);
  // The plan times count from the start of the run, the predicates included.
  EXPECT_GE(report.seconds_to_first(), report.predicate_seconds());
  EXPECT_LE(report.seconds_to_first(), report.elapsed_s());
  const Scene scene = Scene::load(kExamples + "already_solved.json");
  EXPECT_TRUE(validate_plan(scene, report.plan()).valid);
}

TEST_F(EmbeddedService, NoPlanBecauseOfAnImmovableBlockerSaysSoInTheReport) {
  proto::SubmitRequest request = submission("tiny.json", 60, false);
  auto* crate = request.mutable_problem()->add_movable_objects();  // on the box, of a class no robot grasps
  crate->set_name("crate");
  crate->set_object_class("crate");
  for (double s : {0.3, 0.3, 0.1}) crate->mutable_shape()->mutable_box()->add_size(s);
  for (double v : {1.5, 0.0, 0.2015 + 0.0015 + 0.05}) crate->mutable_pose()->add_xyz(v);
  const std::string id = client_->submit(request);
  const auto reply = client_->wait(id, 90);
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->kind, ReplyKind::kNoPlan) << reply->message;
  proto::SearchReport report;
  ASSERT_TRUE(report.ParseFromString(reply->payload));
  EXPECT_EQ(report.no_plan_reason(), proto::NO_PLAN_BLOCKED_BY_IMMOVABLE) << reply->message;
  EXPECT_NE(reply->message.find("goal object B1"), std::string::npos) << reply->message;
  EXPECT_NE(reply->message.find("crate"), std::string::npos) << reply->message;
  EXPECT_LT(report.elapsed_s(), 30.0);
}

TEST_F(EmbeddedService, BadProblemsGetErrorsThatNameTheCauseAndServiceGoesOn) {
  // A URDF path that does not exist on the master's host.
  proto::SubmitRequest missing = submission("tiny.json", 30, true);
  missing.mutable_problem()->mutable_robots(0)->clear_urdf_xml();
  missing.mutable_problem()->mutable_robots(0)->set_urdf("/nonexistent/robot.urdf");
  const std::string a = client_->submit(missing);
  auto ra = client_->wait(a, 30);
  ASSERT_TRUE(ra);
  EXPECT_EQ(ra->kind, ReplyKind::kError);
  EXPECT_EQ(ra->status, ReplyStatus::kBadInput);
  EXPECT_NE(ra->message.find("/nonexistent/robot.urdf"), std::string::npos) << ra->message;

  // URDF text that does not parse.
  proto::SubmitRequest broken = submission("tiny.json", 30, true);
  broken.mutable_problem()->mutable_robots(0)->set_urdf_xml("<robot name='x'><link name=");
  const std::string b = client_->submit(broken);
  auto rb = client_->wait(b, 30);
  ASSERT_TRUE(rb);
  EXPECT_EQ(rb->kind, ReplyKind::kError);
  EXPECT_NE(rb->message.find("urdf_xml"), std::string::npos) << rb->message;

  // A goal naming an object that does not exist.
  proto::SubmitRequest unknown = submission("tiny.json", 30, true);
  unknown.mutable_problem()->mutable_goal(0)->set_object("NoSuchBox");
  const std::string c = client_->submit(unknown);
  auto rc = client_->wait(c, 30);
  ASSERT_TRUE(rc);
  EXPECT_EQ(rc->kind, ReplyKind::kError);
  EXPECT_NE(rc->message.find("NoSuchBox"), std::string::npos) << rc->message;

  // And the next good problem is served.
  const std::string d = client_->submit(submission("tiny.json", 60, true));
  auto rd = client_->wait(d, 90);
  ASSERT_TRUE(rd);
  EXPECT_EQ(rd->kind, ReplyKind::kPlan) << rd->message;
}

TEST_F(EmbeddedService, CancelStopsOneProblemWithinASecondAndLeavesOthersRunning) {
  // Three arms among 18 objects, anytime, with planned trajectories (RRTConnect among the
  // clutter) instead of configurations: far more than the 2 s before the cancel (in
  // CONFIGURATIONS mode the instance now plans to its optimum within them).
  proto::SubmitRequest slow_request = submission("generated/t2_r3.json", 200, false);
  slow_request.mutable_problem()->mutable_settings()->set_motion_mode(proto::TRAJECTORIES);
  const std::string slow = client_->submit(slow_request);
  const std::string other = client_->submit(submission("tiny.json", 120, true));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto t0 = std::chrono::steady_clock::now();
  const auto ack = client_->cancel(slow, 5);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->status, ReplyStatus::kOk) << ack->message;
  auto r = client_->wait(slow, 10);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplyKind::kCancelled);
  EXPECT_LT(took, 1.0);
  auto s = client_->status(slow, 5);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->problems_size(), 1);
  EXPECT_EQ(s->problems(0).run_state(), proto::RUN_STATE_CANCELLED);
  EXPECT_EQ(s->problems(0).state(), "cancelled");  // the readable text, kept on the wire
  auto ro = client_->wait(other, 120);
  ASSERT_TRUE(ro);
  EXPECT_EQ(ro->kind, ReplyKind::kPlan) << ro->message;
}

TEST_F(EmbeddedService, PlansANavigationMapAndRejectsABadOne) {
  proto::NavigationJob job;
  *job.mutable_problem() = nav::load_navigation_problem(kExamples + "navigation/authors/Sample.yaml", 1);
  job.set_seed(1);
  job.set_budget_s(60);
  const std::string id = client_->submit_navigation(job);
  const auto r = client_->wait(id, 90);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->kind, ReplyKind::kPlan) << r->message;
  proto::NavigationJobReply reply;
  ASSERT_TRUE(reply.ParseFromString(r->payload));
  ASSERT_TRUE(reply.found());
  const auto v = nav::validate_navigation_plan(job.problem(), reply.plan());
  EXPECT_TRUE(v.valid);

  proto::NavigationJob bad = job;
  bad.mutable_problem()->mutable_robots(0)->set_radius(-1);
  const auto rb = client_->wait(client_->submit_navigation(bad), 30);
  ASSERT_TRUE(rb);
  EXPECT_EQ(rb->kind, ReplyKind::kError);
  EXPECT_EQ(rb->status, ReplyStatus::kBadInput);
  EXPECT_NE(rb->message.find("radius"), std::string::npos) << rb->message;
}

TEST_F(EmbeddedService, StatusOfAnUnknownProblemIsEmpty) {
  auto s = client_->status("no-such-problem", 5);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->problems_size(), 0);
}

}  // namespace
}  // namespace gtamp::service

namespace gtamp::service {
namespace {

/// Polls `done` every 20 ms for up to `seconds`.
template <class F>
void wait_until(F done, double seconds = 30) {
  for (int i = 0; i < static_cast<int>(seconds * 50) && !done(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

/// A predicate worker that answers every job `answers` times with `status`. With
/// `restart_on_first_job`, the first job is dropped and the status goes on without a gap but
/// from another pid, as when a daemon is restarted under the same id.
class FakePredicateWorker {
 public:
  FakePredicateWorker(Participant& p, JobStatus status, int answers, bool restart_on_first_job = false)
      : status_(status),
        answers_(answers),
        results_(p, topic::kResults, kStream),
        presence_(p, topic::kWorkers, kState) {
    jobs_ = std::make_unique<Reader<Envelope>>(p, topic::jobs("fake"), kStream,
                                               [this, restart_on_first_job](Envelope&& job) {
                                                 if (++jobs_seen_ == 1 && restart_on_first_job) {
                                                   pid_ = 2;
                                                   return;
                                                 }
                                                 Envelope r;
                                                 r.problem_id(job.problem_id());
                                                 r.job_id(job.job_id());
                                                 r.kind(job.kind());
                                                 r.sender("fake");
                                                 r.attempt(job.attempt());
                                                 r.status(to_string(status_));
                                                 r.message("synthetic failure");
                                                 for (int i = 0; i < answers_; ++i) results_.write(r);
                                               });
    beat_ = std::thread([this] {
      while (!stop_) {
        WorkerStatus s;
        s.worker_id("fake");
        s.kind(kPredicates);
        s.capacity(1);
        s.pid(pid_);
        presence_.write(s);
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~FakePredicateWorker() {
    stop_ = true;
    beat_.join();
  }
  int jobs_seen() const { return jobs_seen_; }

 private:
  JobStatus status_;
  int answers_;
  std::atomic<int> jobs_seen_{0}, pid_{1};
  std::atomic<bool> stop_{false};
  Writer<Envelope> results_;
  Writer<WorkerStatus> presence_;
  std::unique_ptr<Reader<Envelope>> jobs_;
  std::thread beat_;
};

// The master serves a bounded number of problems at a time (each on one of its threads; every
// submission started a thread of its own): the next one waits, queued, and is served once a
// slot frees.
TEST(ServiceFailures, AProblemBeyondTheMastersCapWaitsQueuedUntilASlotFrees) {
  EmbeddedCluster cluster(test_config(), 1, 1, 1, /*max_running=*/1);
  Client client(cluster.participant());
  ASSERT_TRUE(client.wait_for_master(10));
  const std::string slow = client.submit(submission("box_moving.json", 120, false));  // anytime: runs on
  const std::string next = client.submit(submission("tiny.json", 60, true));
  proto::RunState state = proto::RUN_STATE_UNSPECIFIED;
  for (int i = 0; i < 50 && state != proto::RUN_STATE_QUEUED; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto st = client.status(next, 5);
    if (st && st->problems_size() == 1) state = st->problems(0).run_state();
  }
  EXPECT_EQ(state, proto::RUN_STATE_QUEUED);
  ASSERT_TRUE(client.cancel(slow, 10));
  const auto r = client.wait(next, 90);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplyKind::kPlan) << r->message;
}

TEST(ServiceFailures, AJobThatKeepsFailingIsRetriedThreeTimesThenFailsTheProblemWithTheMessage) {
  EmbeddedCluster cluster(test_config(), 0, 1, 1);                         // no real predicate worker
  FakePredicateWorker fake(cluster.participant(), JobStatus::kFailed, 2);  // each failure arrives twice
  Client client(cluster.participant());
  ASSERT_TRUE(client.wait_for_master(10));
  const std::string id = client.submit(submission("tiny.json", 60, true));
  const auto r = client.wait(id, 60);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplyKind::kError);
  EXPECT_NE(r->message.find("synthetic failure"), std::string::npos) << r->message;
  EXPECT_NE(r->message.find("3 times"), std::string::npos) << r->message;
  // Three attempts, duplicates counted once: the job was sent exactly three times.
  EXPECT_EQ(fake.jobs_seen(), kMaxAttempts);
}

// Regression: a worker restarted under its id within kWorkerTimeoutS never counted as gone,
// so the job its old process held was never re-sent and the problem waited out its budget.
TEST(ServiceFailures, AJobOfAWorkerRestartedUnderTheSameIdIsSentAgain) {
  EmbeddedCluster cluster(test_config(), 0, 1, 1);
  FakePredicateWorker fake(cluster.participant(), JobStatus::kFailed, 1, true);
  Client client(cluster.participant());
  ASSERT_TRUE(client.wait_for_master(10));
  const std::string id = client.submit(submission("tiny.json", 120, true));
  const auto r = client.wait(id, 30);
  ASSERT_TRUE(r) << "the job held by the restarted worker was not sent again";
  EXPECT_EQ(r->kind, ReplyKind::kError);
  EXPECT_NE(r->message.find("synthetic failure"), std::string::npos) << r->message;
  EXPECT_EQ(fake.jobs_seen(), kMaxAttempts);
}

// Regression: the worker's problem cache counted each publication of a problem (a master
// publishes each twice) and dropped a problem after 32 newer ones, even while it ran: its
// next jobs failed with "never published".
TEST(ServiceFailures, AWorkerKeepsARunningProblemWhileManyOthersArePublished) {
  Participant p(test_config(), "test");
  Worker worker(p, kPredicates, "w-cache");
  Writer<Envelope> problems(p, topic::kProblems, kState), jobs(p, topic::jobs("w-cache"), kStream);
  std::mutex m;
  std::vector<Envelope> results;
  Reader<Envelope> reader(p, topic::kResults, kStream, [&](Envelope&& e) {
    std::lock_guard lock(m);
    results.push_back(std::move(e));
  });
  for (int i = 0; i < 200 && (jobs.matched() == 0 || problems.matched() == 0 || reader.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  proto::ProblemBundle bundle;
  *bundle.mutable_problem() = submission("tiny.json", 30, true).problem();
  auto publish = [&](const std::string& id) {
    Envelope e;
    e.problem_id(id);
    e.kind(to_string(BroadcastKind::kProblem));
    set_payload(e, bundle.SerializeAsString());
    problems.write(e);
  };
  publish("p-running");
  publish("p-running");
  for (int k = 0; k < 40; ++k) publish("p-other-" + std::to_string(k)), publish("p-other-" + std::to_string(k));
  proto::PredicateJob job;
  job.set_robot(bundle.problem().robots(0).name());
  Envelope j;
  j.problem_id("p-running");
  j.job_id("predicates-p-running");
  j.kind(to_string(JobKind::kPredicates));
  j.attempt(1);
  set_payload(j, job.SerializeAsString());
  jobs.write(j);
  wait_until([&] {
    std::lock_guard lock(m);
    return !results.empty();
  });
  std::lock_guard lock(m);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(parse<JobStatus>(results[0].status()), JobStatus::kOk) << results[0].message();
}

// A job of a kind the worker does not know is answered with a failed result (it used to be
// dropped in silence, leaving the master waiting), not run.
TEST(ServiceFailures, AWorkerAnswersAJobOfAnUnknownKindWithAFailedResult) {
  Participant p(test_config(), "test");
  Worker worker(p, kSolver, "w-kind");
  Writer<Envelope> jobs(p, topic::jobs("w-kind"), kStream);
  std::mutex m;
  std::vector<Envelope> results;
  Reader<Envelope> reader(p, topic::kResults, kStream, [&](Envelope&& e) {
    std::lock_guard lock(m);
    results.push_back(std::move(e));
  });
  for (int i = 0; i < 200 && (jobs.matched() == 0 || reader.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Envelope j;
  j.problem_id("p-kind");
  j.job_id("job-kind");
  j.kind("teleport");
  j.attempt(1);
  jobs.write(j);
  wait_until([&] {
    std::lock_guard lock(m);
    return !results.empty();
  });
  std::lock_guard lock(m);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(parse<JobStatus>(results[0].status()), JobStatus::kFailed);
  EXPECT_NE(results[0].message().find("'teleport' is not a job kind"), std::string::npos) << results[0].message();
}

// Regression: a submission written before any master had matched was lost (the writer is
// volatile), and so was a reply written before the master's writer matched the client: the
// client then waited out its whole timeout. Unanswered submissions are now re-sent each
// second, and the master answers a re-sent one again instead of ignoring it.
TEST(ServiceFailures, ASubmissionSentBeforeTheMasterIsUpIsServedOnceItIs) {
  const DdsConfig config = test_config();
  Participant p(config, "test");
  Client client(p);
  const std::string id = client.submit(submission("tiny.json", 60, true));  // nobody listens yet
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EmbeddedCluster cluster(config, 1);
  const auto r = client.wait(id, 90);
  ASSERT_TRUE(r) << "the submission was lost";
  EXPECT_EQ(r->kind, ReplyKind::kPlan) << r->message;
}

TEST(ServiceFailures, AReSentSubmissionIsAnsweredAgainAndRunsOnce) {
  EmbeddedCluster cluster(test_config(), 1);
  Participant& p = cluster.participant();
  Writer<Envelope> submit(p, topic::kSubmit, kStream);
  std::mutex m;
  std::vector<std::optional<ReplyKind>> kinds;
  Reader<Envelope> replies(p, topic::kReplies, kStream, [&](Envelope&& e) {
    if (e.target() != "raw-client") return;
    std::lock_guard lock(m);
    kinds.push_back(parse<ReplyKind>(e.kind()));
  });
  for (int i = 0; i < 200 && (submit.matched() == 0 || replies.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Envelope e;
  e.problem_id("p-resent");
  e.kind(to_string(SubmitKind::kProblem));
  e.sender("raw-client");
  set_payload(e, "not a submission");
  auto count = [&](ReplyKind kind) {
    std::lock_guard lock(m);
    return std::count(kinds.begin(), kinds.end(), kind);
  };
  auto wait_for = [&](ReplyKind kind, long n) {
    for (int i = 0; i < 500 && count(kind) < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return count(kind);
  };
  submit.write(e);
  EXPECT_EQ(wait_for(ReplyKind::kError, 1), 1);
  submit.write(e);  // as a client that heard nothing would
  EXPECT_EQ(wait_for(ReplyKind::kError, 2), 2);
  EXPECT_EQ(count(ReplyKind::kAccepted), 2);
  Client client(p);
  ASSERT_TRUE(client.wait_for_master(10));
  const auto status = client.status("p-resent", 10);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->problems_size(), 1);  // one run
}

// Regression: jobs and cancels travel on different topics, so a job sent just before its
// problem was cancelled can reach the worker after the cancel. The worker used to run it.
TEST(ServiceFailures, AWorkerDropsAJobOfAProblemCancelledBeforeTheJobArrived) {
  Participant p(test_config(), "test");
  Worker worker(p, kSolver, "w-test");
  Writer<Envelope> jobs(p, topic::jobs("w-test"), kStream), cancel(p, topic::kCancel, kStream);
  std::mutex m;
  std::vector<std::string> results;
  Reader<Envelope> reader(p, topic::kResults, kStream, [&](Envelope&& e) {
    std::lock_guard lock(m);
    results.push_back(e.problem_id());
  });
  for (int i = 0; i < 200 && (jobs.matched() == 0 || cancel.matched() == 0 || reader.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  proto::NavigationJob nav_job;
  *nav_job.mutable_problem() = nav::load_navigation_problem(kExamples + "navigation/authors/Sample.yaml", 1);
  nav_job.set_budget_s(30);
  Envelope c;
  c.problem_id("p-cancelled");
  c.kind(to_string(BroadcastKind::kCancel));
  cancel.write(c);  // intra-process: delivered before write returns
  for (const std::string problem : {"p-cancelled", "p-live"}) {
    Envelope j;
    j.problem_id(problem);
    j.job_id("navigate-" + problem);
    j.kind(to_string(JobKind::kNavigate));
    j.attempt(1);
    set_payload(j, nav_job.SerializeAsString());
    jobs.write(j);
  }
  wait_until([&] {
    std::lock_guard lock(m);
    return !results.empty();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::lock_guard lock(m);
  EXPECT_EQ(results, std::vector<std::string>{"p-live"});
}

/// Writes a predicate job of the never-published problem "p-unpublished" from `master`: the
/// worker waits 10 s for the problem, then fails the job (a result) unless it is dropped first.
void write_unpublished_predicate_job(Writer<Envelope>& jobs, const std::string& id, const std::string& master) {
  proto::PredicateJob pj;
  pj.set_robot("r1");
  Envelope j;
  j.problem_id("p-unpublished");
  j.job_id(id);
  j.kind(to_string(JobKind::kPredicates));
  j.sender(master);
  j.attempt(1);
  set_payload(j, pj.SerializeAsString());
  jobs.write(j);
}

// A worker busy with a job of one master incarnation hears of another (a restarted master):
// it cancels that job, sends no result for it, drops the old master's queued jobs, and takes
// the new master's. The jobs are predicate jobs of a problem never published: each waits 10 s
// for the problem, then fails (a result), unless it is cancelled first (no result).
TEST(ServiceFailures, AWorkerDropsTheJobsOfAMasterThatWasReplaced) {
  Participant p(test_config(), "test");
  Worker worker(p, kPredicates, "w-incarnation");
  Writer<Envelope> jobs(p, topic::jobs("w-incarnation"), kStream), cancel(p, topic::kCancel, kStream);
  std::mutex m;
  std::vector<std::string> results;
  Reader<Envelope> reader(p, topic::kResults, kStream, [&](Envelope&& e) {
    std::lock_guard lock(m);
    results.push_back(e.job_id());
  });
  for (int i = 0; i < 200 && (jobs.matched() == 0 || cancel.matched() == 0 || reader.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto job = [&](const std::string& id, const std::string& master) {
    write_unpublished_predicate_job(jobs, id, master);
  };
  job("old-running", "master-old");
  job("old-queued", "master-old");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the first one is running
  Envelope announce;
  announce.kind(to_string(BroadcastKind::kMaster));
  announce.sender("master-new");
  cancel.write(announce);
  job("new", "master-new");
  wait_until([&] {
    std::lock_guard lock(m);
    return !results.empty();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::lock_guard lock(m);
  EXPECT_EQ(results, std::vector<std::string>{"new"});
}

// A master that dies with no successor is not heard again: after 15 s of silence its worker
// drops the job it runs and those queued, and sends no result for them. Predicate jobs of a
// problem never published wait 10 s for it and then fail with a result: the first one does so
// (10 s), the second is cancelled at 15 s and never answers (without the drop it would at 20 s).
TEST(ServiceFailures, AWorkerDropsTheJobsOfAMasterThatFellSilent) {
  Participant p(test_config(), "test");
  Worker worker(p, kPredicates, "w-silent");
  Writer<Envelope> jobs(p, topic::jobs("w-silent"), kStream);
  std::mutex m;
  std::vector<std::string> results;
  Reader<Envelope> reader(p, topic::kResults, kStream, [&](Envelope&& e) {
    std::lock_guard lock(m);
    results.push_back(e.job_id());
  });
  for (int i = 0; i < 200 && (jobs.matched() == 0 || reader.matched() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (const char* id : {"first", "second"}) write_unpublished_predicate_job(jobs, id, "master-silent");
  std::this_thread::sleep_for(std::chrono::seconds(23));
  std::lock_guard lock(m);
  EXPECT_EQ(results, std::vector<std::string>{"first"});
}

}  // namespace
}  // namespace gtamp::service
