// Goals met at the start, and searches that end without a plan because the predicates leave a
// goal object no way to be moved: the search says which object and why, within seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "gtamp/baselines/baselines.hpp"
#include "gtamp/master/backend.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/solver/diagnosis.hpp"
#include "gtamp/solver/skeleton_mip.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

gtamp::proto::Problem read_problem(const std::string& file) {
  gtamp::proto::Problem problem;
  gtamp::read_json_file(kExamples + file, problem);
  return problem;
}

/// Predicates and the search (to the first plan with `first`), as `gtamp plan --in-process` runs them.
gtamp::SearchResult plan(const gtamp::Scene& scene, double budget, bool first = true) {
  const auto deadline = gtamp::Deadline::in(budget);
  const auto table = gtamp::compute_predicates(scene, deadline);
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = first;
  return gtamp::search_plan(scene, table, options);
}

bool moves(const gtamp::proto::Plan& plan, const std::string& object) {
  for (const auto& step : plan.steps())
    for (const auto& a : step.actions())
      if (a.object() == object) return true;
  return false;
}

TEST(GoalsMetAtStart, AlreadySolvedGivesTheEmptyPlanWhichValidates) {
  const auto scene = gtamp::Scene::load(kExamples + "already_solved.json");
  ASSERT_TRUE(gtamp::goal_met_at_start(scene, scene.find_object("B1")));
  EXPECT_TRUE(gtamp::open_goal_objects(scene).empty());
  const auto start = Clock::now();
  const auto result = plan(scene, 60, false);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.time_steps, 0);
  EXPECT_EQ(result.moved_objects, 0);
  EXPECT_EQ(result.plan.steps_size(), 0);
  EXPECT_EQ(result.stats.skeletons_generated, 0);  // no MIP, no grounding
  EXPECT_LT(since(start), 10.0);
  const auto report = gtamp::validate_plan(scene, result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  EXPECT_EQ(report.steps, 0);
}

TEST(GoalsMetAtStart, TheBaselinesGiveTheEmptyPlanToo) {
  const auto scene = gtamp::Scene::load(kExamples + "already_solved.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(30);
  for (const auto& result : {gtamp::plan_ap1(scene, table, options), gtamp::plan_ap2(scene, table, options)}) {
    ASSERT_TRUE(result.found) << result.message;
    EXPECT_EQ(result.plan.steps_size(), 0);
    EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
  }
}

TEST(GoalsMetAtStart, TinyWithItsBoxOutsideTheGoalStillMovesIt) {
  const auto scene = gtamp::Scene::load(kExamples + "tiny.json");
  EXPECT_FALSE(gtamp::goal_met_at_start(scene, scene.find_object("B1")));
  EXPECT_EQ(gtamp::open_goal_objects(scene), std::vector<int>{scene.find_object("B1")});
}

TEST(GoalsMetAtStart, PartlySolvedLeavesTheObjectInPlaceUntouched) {
  const auto scene = gtamp::Scene::load(kExamples + "partly_solved.json");
  const int m2 = scene.find_object("M2");
  ASSERT_TRUE(gtamp::goal_met_at_start(scene, m2));
  const auto open = gtamp::open_goal_objects(scene);
  EXPECT_EQ(open.size(), 2u);
  EXPECT_EQ(std::count(open.begin(), open.end(), m2), 0);
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  // M2 blocks nothing in this scene, so no plan has a reason to move it.
  for (const auto& p : table.occludes_pick()) EXPECT_NE(p.occluder(), "M2");
  for (const auto& p : table.occludes_goal_place()) EXPECT_NE(p.occluder(), "M2");
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(60);
  const auto result = gtamp::search_plan(scene, table, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_FALSE(moves(result.plan, "M2"));
  EXPECT_TRUE(moves(result.plan, "M1"));
  EXPECT_TRUE(moves(result.plan, "M3"));
  const auto report = gtamp::validate_plan(scene, result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
}

TEST(GoalsMetAtStart, AnObjectInPlaceThatBlocksIsMovedWithinItsGoalRegionBeforeWhatItBlocks) {
  const auto scene = gtamp::Scene::load(kExamples + "partly_solved.json");
  const int m2 = scene.find_object("M2"), m3 = scene.find_object("M3");
  auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  // Let M2 occlude every pick of M3 (as if it stood in the way of the hands).
  const auto picks = table.reachable_pick();
  for (const auto& p : picks) {
    if (p.object() != "M3") continue;
    auto* o = table.add_occludes_pick();
    o->set_occluder("M2"), o->set_object("M3"), o->set_robot(p.robot()), o->set_grasp(p.grasp());
  }
  const auto graph = gtamp::build_cmtg(scene, table, gtamp::open_goal_objects(scene));
  EXPECT_EQ(std::count(graph.targets.begin(), graph.targets.end(), m2), 0);
  ASSERT_EQ(std::count(graph.objects.begin(), graph.objects.end(), m2), 1);
  const auto m2_actions = graph.actions_of(m2);
  ASSERT_FALSE(m2_actions.empty());
  for (int a : m2_actions) EXPECT_EQ(graph.actions[a].region, scene.goal_region(m2));  // it stays in its goal
  gtamp::SkeletonOptions options;
  options.deadline = gtamp::Deadline::in(30);
  const auto skeletons = gtamp::solve_skeletons(graph, options);
  ASSERT_FALSE(skeletons.empty());
  for (const auto& sk : skeletons) {
    int m2_step = -1, m3_step = -1;
    for (int t = 0; t < sk.time_steps(); ++t)
      for (int a : sk.steps[t]) {
        if (graph.actions[a].object == m2) m2_step = t;
        if (graph.actions[a].object == m3) m3_step = t;
      }
    EXPECT_GE(m2_step, 0);
    EXPECT_LT(m2_step, m3_step);
  }
}

// The handover point of roof bolting 1 moved beside the ABB, out of the bolter's reach: the
// bolter places the bolt and the ABB picks it, but they share no handover point.
TEST(NoPlanCause, HandoverOutOfTheBoltersReachNamesBoltRobotsAndPoint) {
  auto problem = read_problem("roof_bolting_1.json");
  problem.mutable_handover_points(0)->mutable_object_pose()->set_xyz(0, 2.0);
  problem.mutable_handover_points(0)->mutable_object_pose()->set_xyz(1, -1.0);
  const auto scene = gtamp::Scene::from_proto(problem, "roof bolting 1, H1 out of the bolter's reach", kExamples);
  const auto start = Clock::now();
  const auto result = plan(scene, 60);
  const double seconds = since(start);
  EXPECT_FALSE(result.found);
  EXPECT_EQ(result.no_plan_reason, gtamp::proto::NO_PLAN_NO_HANDOVER) << result.message;
  for (const char* name : {"M1", "H1", "R1", "R2", "hole"})
    EXPECT_NE(result.message.find(name), std::string::npos) << name << " not named in: " << result.message;
  EXPECT_NE(result.message.find("R2 does not reach it there"), std::string::npos) << result.message;
  EXPECT_EQ(result.stats.groundings, 0);
  EXPECT_LT(seconds, 30.0);  // the predicates, then no search at all
}

// A crate of a class no robot has grasps for stands on the box of tiny.json: every pick of
// the box is blocked, and nothing can move the crate.
TEST(NoPlanCause, BlockerOfAClassNoRobotGraspsNamesBoxAndCrate) {
  auto problem = read_problem("tiny.json");
  auto* crate = problem.add_movable_objects();
  crate->set_name("crate");
  crate->set_object_class("crate");
  for (double s : {0.3, 0.3, 0.1}) crate->mutable_shape()->mutable_box()->add_size(s);
  for (double v : {1.5, 0.0, 0.2015 + 0.0015 + 0.05}) crate->mutable_pose()->add_xyz(v);
  const auto scene = gtamp::Scene::from_proto(problem, "tiny with a crate on the box", kExamples);
  const auto start = Clock::now();
  const auto result = plan(scene, 60);
  const double seconds = since(start);
  EXPECT_FALSE(result.found);
  EXPECT_EQ(result.no_plan_reason, gtamp::proto::NO_PLAN_BLOCKED_BY_IMMOVABLE) << result.message;
  EXPECT_NE(result.message.find("goal object B1"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("crate cannot be moved: no robot has a grasp for its class 'crate'"), std::string::npos)
      << result.message;
  EXPECT_LT(seconds, 10.0);
}

// The goal region of tiny.json lifted out of reach: no robot reaches the box there.
TEST(NoPlanCause, GoalRegionOutOfReachNamesObjectAndRegion) {
  auto problem = read_problem("tiny.json");
  for (auto& r : *problem.mutable_regions())
    if (r.name() == problem.goal(0).region()) r.mutable_pose()->set_xyz(2, 3.0);
  const auto scene = gtamp::Scene::from_proto(problem, "tiny, goal in the air", kExamples);
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  const auto why = gtamp::diagnose_goals(scene, table, gtamp::open_goal_objects(scene));
  EXPECT_EQ(why.reason, gtamp::proto::NO_PLAN_GOAL_OUT_OF_REACH);
  EXPECT_EQ(why.object, scene.find_object("B1"));
  EXPECT_NE(why.message.find("goal object B1 (to target): no robot reaches it in its goal region target"),
            std::string::npos)
      << why.message;
}

TEST(NoPlanCause, SolvableExamplesHaveNoCause) {
  for (const char* file : {"tiny.json", "partly_solved.json"}) {
    const auto scene = gtamp::Scene::load(kExamples + file);
    const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
    const auto why = gtamp::diagnose_goals(scene, table, gtamp::open_goal_objects(scene));
    EXPECT_EQ(why.reason, gtamp::proto::NO_PLAN_REASON_NONE) << file << ": " << why.message;
  }
}

}  // namespace

namespace {

/// Skeletons from the real MIP, but every grounding fails at once: each round of the search
/// tries every branch and the search restarts, `max_restarts` times.
class FailingGroundings final : public gtamp::SearchBackend {
 public:
  FailingGroundings(const gtamp::Scene& scene, const gtamp::proto::PredicateTable& table) : local_(scene, table) {}
  gtamp::SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                 const gtamp::Deadline& deadline, int limit) override {
    return local_.skeletons(targets, excluded, deadline, limit);
  }
  int capacity() const override { return 1; }
  void start(int ticket, gtamp::GroundingJob, const gtamp::Deadline&) override { tickets_.push_back(ticket); }
  std::optional<gtamp::GroundingDone> wait(const gtamp::Deadline&) override {
    if (tickets_.empty()) return std::nullopt;
    gtamp::GroundingDone done;
    done.ticket = tickets_.back();
    tickets_.pop_back();
    done.result.reason = "step 1 could not be grounded";
    return done;
  }

 private:
  gtamp::LocalBackend local_;
  std::vector<int> tickets_;
};

TEST(SearchProgress, CountsOnlyGrowAcrossRestarts) {
  const auto scene = gtamp::Scene::load(kExamples + "tiny.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  FailingGroundings backend(scene, table);
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(30);
  options.max_restarts = 3;
  std::vector<int> iterations, groundings, failures;
  options.progress = [&](const gtamp::SearchResult& r, bool) {
    iterations.push_back(r.stats.iterations);
    groundings.push_back(r.stats.groundings);
    failures.push_back(r.stats.grounding_failures);
  };
  const auto result = gtamp::search_plan(scene, backend, options);
  EXPECT_FALSE(result.found);
  EXPECT_EQ(result.restarts, 3);
  ASSERT_GE(iterations.size(), 4u);
  EXPECT_TRUE(std::is_sorted(iterations.begin(), iterations.end()));
  EXPECT_TRUE(std::is_sorted(groundings.begin(), groundings.end()));
  EXPECT_TRUE(std::is_sorted(failures.begin(), failures.end()));
  EXPECT_EQ(result.stats.groundings, groundings.back());
  EXPECT_EQ(result.stats.groundings % 4, 0);  // the same skeletons in each of the 4 rounds
  EXPECT_NE(result.message.find("4 rounds"), std::string::npos) << result.message;
}

/// Answers the first `cuts` groundings as stopped by the end of their slice (as a worker does
/// when the deadline it was given runs out), then grounds for real; records the time each
/// grounding was given.
class SlicedGroundings final : public gtamp::SearchBackend {
 public:
  SlicedGroundings(const gtamp::Scene& scene, const gtamp::proto::PredicateTable& table, int cuts)
      : local_(scene, table), cuts_(cuts) {}
  gtamp::SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                 const gtamp::Deadline& deadline, int limit) override {
    return local_.skeletons(targets, excluded, deadline, limit);
  }
  int capacity() const override { return 1; }
  void start(int ticket, gtamp::GroundingJob job, const gtamp::Deadline& deadline) override {
    given.emplace_back(ticket, deadline.remaining());
    if (cuts_ > 0) {
      --cuts_;
      cut_ = ticket;
      return;
    }
    local_.start(ticket, std::move(job), deadline);
  }
  std::optional<gtamp::GroundingDone> wait(const gtamp::Deadline& deadline) override {
    if (cut_ < 0) return local_.wait(deadline);
    gtamp::GroundingDone done;
    done.ticket = std::exchange(cut_, -1);
    done.result.reason = "deadline";
    done.result.cut_short = true;
    return done;
  }
  std::vector<std::pair<int, double>> given;  ///< (ticket, seconds it was given)

 private:
  gtamp::LocalBackend local_;
  int cuts_, cut_ = -1;
};

TEST(GroundingSlices, AGroundingCutShortIsTriedAgainWithTwiceTheTime) {
  const auto scene = gtamp::Scene::load(kExamples + "tiny.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  SlicedGroundings backend(scene, table, 2);
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(60);
  options.stop_at_first = true;
  options.grounding_slice_s = 4;
  const auto result = gtamp::search_plan(scene, backend, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
  EXPECT_EQ(result.stats.groundings_cut_short, 2);
  // Each edge's k-th grounding got 4 * 2^k s (less the few ms since the search began).
  std::map<int, int> tries;
  ASSERT_GE(backend.given.size(), 3u);
  for (const auto& [ticket, seconds] : backend.given) {
    const double slice = 4.0 * (1 << tries[ticket]++);
    EXPECT_LE(seconds, slice + 1e-6) << "ticket " << ticket;
    EXPECT_GT(seconds, slice - 1.0) << "ticket " << ticket;
  }
}

TEST(GroundingSlices, AGroundingStoppedByItsDeadlineSaysItWasCutShort) {
  const auto scene = gtamp::Scene::load(kExamples + "tiny.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  const std::vector<int> goals = gtamp::open_goal_objects(scene);
  const auto batch = gtamp::solve_skeleton_batch(scene, table, goals, {}, gtamp::Deadline::in(30), 1);
  ASSERT_FALSE(batch.skeletons.empty());
  const gtamp::GroundedSequence none;
  const auto cut = gtamp::ground_skeleton(scene, *batch.graph, batch.skeletons[0], none, 1, gtamp::Deadline::in(0));
  EXPECT_EQ(cut.outcome, gtamp::GroundingResult::Outcome::kFailure);
  EXPECT_TRUE(cut.cut_short);
  const auto whole = gtamp::ground_skeleton(scene, *batch.graph, batch.skeletons[0], none, 1, gtamp::Deadline::in(30));
  EXPECT_EQ(whole.outcome, gtamp::GroundingResult::Outcome::kComplete) << whole.reason;
  EXPECT_FALSE(whole.cut_short);
}

}  // namespace
