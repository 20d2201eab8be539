// End-to-end planning in process: the roof-bolting scenario 1 of Sec. 6.2 must come out as
// the paper describes it (M3, M4 and M2 relocated, then the bolt handed over), the
// three-blocker roof must clear its blockers first, and every plan returned must pass the
// independent validator.
#include <gtest/gtest.h>

#include <chrono>

#include <algorithm>

#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include "gtamp/master/backend.hpp"
#include "gtamp/master/mcts.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";
// `gtamp generate pa --robots 6 --goals 5 --others 16 --seed 2`: 21 objects in the start region
// of the 6-arm ring, denser than Table 2's 18. Its first skeletons often ground only partially,
// and with planner seed 2 (among others) the first round of the search runs out.

const std::string kTestData = std::string(GTAMP_SOURCE_DIR) + "/tests/master/data/";

/// The problem file `file` (in `folder`) with planner seed `seed`.
gtamp::Scene with_seed(const std::string& folder, const std::string& file, std::uint64_t seed) {
  gtamp::proto::Problem problem;
  gtamp::read_json_file(folder + file, problem);
  problem.mutable_settings()->set_seed(seed);
  return gtamp::Scene::from_proto(problem, file + " planner seed " + std::to_string(seed), folder);
}

/// The dense 6-arm instance with planner seed `seed`.
gtamp::Scene dense_six_arms(std::uint64_t seed) { return with_seed(kTestData, "dense_r6.json", seed); }

/// The root's batch of at most `limit` skeletons, from the scene's predicates.
gtamp::SkeletonBatch root_batch(const gtamp::Scene& scene, int limit) {
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  std::vector<int> goals;
  for (const auto& [o, r] : scene.goal()) goals.push_back(o);
  return gtamp::solve_skeleton_batch(scene, table, goals, {}, gtamp::Deadline::in(60), limit);
}

/// The search to the first plan, with the predicates, within `seconds` in all.
gtamp::SearchResult first_plan(const gtamp::Scene& scene, double seconds) {
  const auto deadline = gtamp::Deadline::in(seconds);
  const auto table = gtamp::compute_predicates(scene, deadline);
  gtamp::SearchOptions options;
  options.deadline = deadline;
  options.stop_at_first = true;
  return gtamp::search_plan(scene, table, options);
}

/// Box moving with `seed` plans to the first plan, which the validator accepts at once.
void expect_box_moving_plans_first_time(std::uint64_t seed) {
  const auto scene = with_seed(kExamples, "box_moving.json", seed);
  const auto result = first_plan(scene, 120);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.stats.plans_rejected_by_validator, 0);
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
}

struct Planned {
  gtamp::Scene scene;
  gtamp::SearchResult result;
  explicit Planned(const std::string& file, double budget = 120)
      : scene(gtamp::Scene::load(kExamples + file)), result(first_plan(scene, budget)) {}
  /// Whether `object` is handed over from robot `from` to robot `to`.
  bool handed_over(const std::string& object, const std::string& from, const std::string& to) const {
    for (const auto& step : result.plan.steps())
      for (const auto& a : step.actions())
        if (a.object() == object) return a.pick_robot() == from && a.place_robot() == to;
    return false;
  }
  /// Time step (1-based) in which an object is moved, or 0.
  int step_of(const std::string& object) const {
    for (int i = 0; i < result.plan.steps_size(); ++i)
      for (const auto& a : result.plan.steps(i).actions())
        if (a.object() == object) return i + 1;
    return 0;
  }
};

TEST(PlanRoofBolting, Scenario1RelocatesM3M4M2ThenHandsTheBoltOver) {
  const Planned p("roof_bolting_1.json");
  ASSERT_TRUE(p.result.found) << p.result.message;
  const auto report = gtamp::validate_plan(p.scene, p.result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  // M4 blocks the pick of M1, M3 blocks the pick of M4, M2 blocks the handover.
  EXPECT_GT(p.step_of("M3"), 0);
  EXPECT_GT(p.step_of("M4"), p.step_of("M3"));
  EXPECT_GT(p.step_of("M2"), 0);
  EXPECT_GT(p.step_of("M1"), std::max(p.step_of("M4"), p.step_of("M2")));
  EXPECT_TRUE(p.handed_over("M1", "R1", "R2"));
  EXPECT_EQ(p.result.moved_objects, 4);
  EXPECT_GE(p.result.stats.grounding_partial, 1);  // M2 is only found by grounding
}

TEST(PlanErrors, UnreachableGoalSaysNoPlanWithWhatWasTried) {
  // Move the goal region of the tiny example out of every robot's reach.
  gtamp::proto::Problem problem;
  gtamp::read_json_file(kExamples + "tiny.json", problem);
  for (auto& r : *problem.mutable_regions())
    if (r.name() == problem.goal(0).region()) r.mutable_pose()->set_xyz(2, 3.0);  // in the air
  const auto scene = gtamp::Scene::from_proto(problem, "tiny-unreachable", kExamples);
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(30);
  const auto result = gtamp::search_plan(scene, table, options);
  EXPECT_FALSE(result.found);
  EXPECT_TRUE(result.exhausted);
  // The predicates show why before any MIP runs: no robot reaches the box in its goal region.
  EXPECT_EQ(result.no_plan_reason, gtamp::proto::NO_PLAN_GOAL_OUT_OF_REACH) << result.message;
  EXPECT_NE(result.message.find("B1"), std::string::npos) << result.message;
  EXPECT_EQ(result.stats.groundings, 0);
}

}  // namespace

namespace {

// Regression: grounding returned a partial plan whose M* left out an object that an earlier
// (ancestor's) step of S' ran through, because MOVABLESOCCLUDE looked only at the steps
// grounded in that call; the complete plan then failed the validator. Seed 1009 of the
// box-moving example hit it.
TEST(RegressionDroppedOccluder, BoxMovingSeed1009PlansAndValidates) { expect_box_moving_plans_first_time(1009); }

// Regression: grounding the actions of a step last to first, each earlier placement avoiding
// the whole sweep of the later actions (a change made for the 3-arm packaging set), left the
// two goal boxes of box-moving seed 1005 no placement in room B: every skeleton failed and
// the search ran dry. Reverted to execution order.
TEST(RegressionStepOrder, BoxMovingSeed1005PlansAndValidates) { expect_box_moving_plans_first_time(1005); }

}  // namespace

// Reported by the benchmark harness: a root MIP cut by the deadline was reported as
// "every branch was tried" (exhausted), which made timeouts look like infeasible problems.
TEST(RegressionFalseExhausted, RootCutByTheDeadlineIsATimeoutNotExhausted) {
  const auto scene = gtamp::Scene::load(kExamples + "tiny.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(30));
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(0);  // already over when the MIP starts
  const auto result = gtamp::search_plan(scene, table, options);
  EXPECT_FALSE(result.found);
  EXPECT_FALSE(result.exhausted);
  EXPECT_EQ(result.no_plan_reason, gtamp::proto::NO_PLAN_TIME_BUDGET) << result.message;
}

// The in-process search with groundings on two threads (several edges in flight) still
// returns a validated plan.
TEST(ParallelSearch, TwoGroundingThreadsPlanRoofBolting1) {
  const auto scene = gtamp::Scene::load(kExamples + "roof_bolting_1.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(120));
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(240);
  options.stop_at_first = true;
  options.grounding_threads = 2;
  const auto result = gtamp::search_plan(scene, table, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
}

// With two grounding threads, a partially grounded node's MIP runs beside the other
// groundings and its reward arrives later: the anytime search must still take every
// expansion in, plan, and end on its own (optimal or exhausted) well before the deadline.
// (Box moving and then the 6-arm Table 2 instance used to be the instance here; their first
// skeletons now ground completely, so they have no partial node. The dense one, planner seed 1,
// grounds its root's first skeleton partially.)
TEST(ParallelSearch, AsynchronousExpansionsAreTakenInAndTheAnytimeSearchEnds) {
  const auto scene = dense_six_arms(1);
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(120));
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(300);
  options.grounding_threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = gtamp::search_plan(scene, table, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
  EXPECT_GT(result.stats.grounding_partial, 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 300.0);
}

/// The search with `backend` to its first plan, within 120 s.
gtamp::SearchResult search_to_first_plan(const gtamp::Scene& scene, gtamp::SearchBackend& backend) {
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(120);
  options.stop_at_first = true;
  return gtamp::search_plan(scene, backend, options);
}

/// A local backend (`threads` grounding threads) that records the skeleton requests and
/// holds a request for a whole batch until a grounding has started.
class HoldingBackend final : public gtamp::SearchBackend {
 public:
  HoldingBackend(const gtamp::Scene& scene, const gtamp::proto::PredicateTable& table, int threads = 2)
      : inner_(scene, table, threads) {}
  gtamp::SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                 const gtamp::Deadline& deadline, int limit) override {
    bool started = false;
    if (limit == 0) {
      std::unique_lock lock(mutex_);
      started = changed_.wait_for(lock, std::chrono::seconds(30), [&] { return starts_ > 0; });
    }
    auto batch = inner_.skeletons(targets, excluded, deadline, limit);
    std::lock_guard lock(mutex_);
    requests.push_back({limit, static_cast<int>(batch.skeletons.size()), started, {targets, excluded}});
    return batch;
  }
  int capacity() const override { return inner_.capacity(); }
  void start(int ticket, gtamp::GroundingJob job, const gtamp::Deadline& deadline) override {
    {
      std::lock_guard lock(mutex_);
      ++starts_;
    }
    changed_.notify_all();
    inner_.start(ticket, std::move(job), deadline);
  }
  std::optional<gtamp::GroundingDone> wait(const gtamp::Deadline& deadline) override { return inner_.wait(deadline); }

  struct Request {
    int limit, returned;
    bool after_a_grounding_started;
    std::pair<std::vector<int>, std::vector<int>> key;  ///< (targets, excluded)
  };
  std::vector<Request> requests;

 private:
  gtamp::LocalBackend inner_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int starts_ = 0;
};

// With groundings to spare, the root's first skeletons, one per grounding thread, are asked
// for apart and grounded while the solver finds the rest of the batch (on box moving one MIP
// solve takes 0.3 s, a batch of 5 1.1 s); the rest must still come and be searched.
TEST(ParallelSearch, TheFirstSkeletonsAreGroundedWhileTheRestOfTheBatchIsSolved) {
  const auto scene = gtamp::Scene::load(kExamples + "packaging.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  HoldingBackend backend(scene, table);
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(120);
  const auto result = gtamp::search_plan(scene, backend, options);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
  ASSERT_GE(backend.requests.size(), 2u);
  EXPECT_EQ(backend.requests[0].limit, 2);  // one per grounding thread
  EXPECT_EQ(backend.requests[0].returned, 2);
  int firsts = 0, rests = 0;
  for (const auto& r : backend.requests) {
    if (r.limit == 2 && r.returned > 0) ++firsts;
    if (r.limit == 0) {
      ++rests;
      EXPECT_TRUE(r.after_a_grounding_started);
    }
  }
  EXPECT_EQ(firsts, rests);  // every first skeleton was followed by the rest of its batch
  EXPECT_GT(result.stats.skeletons_generated, 1);
}

/// A local backend with 2 grounding threads whose skeletons for any node but the root come
/// `delay` late, and that records when groundings start and when partial ones come back.
class SlowChildSkeletons final : public gtamp::SearchBackend {
 public:
  using Clock = std::chrono::steady_clock;
  SlowChildSkeletons(const gtamp::Scene& scene, const gtamp::proto::PredicateTable& table,
                     std::chrono::milliseconds delay)
      : inner_(scene, table, 2), delay_(delay) {}
  gtamp::SkeletonBatch skeletons(const std::vector<int>& targets, const std::vector<int>& excluded,
                                 const gtamp::Deadline& deadline, int limit) override {
    if (!excluded.empty()) std::this_thread::sleep_for(delay_);
    auto batch = inner_.skeletons(targets, excluded, deadline, limit);
    std::lock_guard lock(mutex_);
    if (!excluded.empty()) child_skeletons.push_back(Clock::now());
    return batch;
  }
  int capacity() const override { return inner_.capacity(); }
  void start(int ticket, gtamp::GroundingJob job, const gtamp::Deadline& deadline) override {
    {
      std::lock_guard lock(mutex_);
      starts.push_back(Clock::now());
    }
    inner_.start(ticket, std::move(job), deadline);
  }
  std::optional<gtamp::GroundingDone> wait(const gtamp::Deadline& deadline) override {
    auto done = inner_.wait(deadline);
    std::lock_guard lock(mutex_);
    if (done && done->result.outcome == gtamp::GroundingResult::Outcome::kPartial) partials.push_back(Clock::now());
    return done;
  }
  std::vector<Clock::time_point> starts, partials, child_skeletons;

 private:
  gtamp::LocalBackend inner_;
  std::chrono::milliseconds delay_;
  std::mutex mutex_;
};

// Regression: roof bolting 3's first grounding leaves the blockers to relocate, and alone the
// search grounds the new node's skeleton next, which completes the plan. With a second
// grounding thread the free thread did not wait for that node's skeletons (a 1 ms MIP) and
// grounded a sibling of the root instead, the bolt's step again: 2 grounding workers took
// 3.2 s where 1 took 2.1 s. A node's skeletons that come within a fifth of the mean grounding
// time (here 30 ms against about 0.5 s) are now waited for.
TEST(ParallelSearch, AFreeThreadWaitsForTheSkeletonsOfTheNodeAGroundingJustReached) {
  const auto scene = gtamp::Scene::load(kExamples + "roof_bolting_3.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  SlowChildSkeletons backend(scene, table, std::chrono::milliseconds(30));
  const auto result = search_to_first_plan(scene, backend);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
  ASSERT_FALSE(backend.partials.empty());
  ASSERT_FALSE(backend.child_skeletons.empty());
  const auto partial = backend.partials.front();
  const auto after =
      std::find_if(backend.child_skeletons.begin(), backend.child_skeletons.end(), [&](auto t) { return t > partial; });
  ASSERT_NE(after, backend.child_skeletons.end());
  const auto skeletons = *after;
  for (const auto t : backend.starts)
    EXPECT_FALSE(t > partial && t < skeletons)
        << "a grounding started " << std::chrono::duration<double>(t - partial).count()
        << " s after the first partial grounding, before its node's skeletons came";
}

// With one grounding at a time the first skeleton also comes alone (one MIP solve instead of
// a batch of 5: on PA10 0.12 s of MIP was most of what ours spent after the predicates), and
// it is the edge the selection takes first anyway: a first plan from it needs no other MIP
// solve. The rest of a batch is solved when the search comes back to the node, and every
// node the search came back to got it.
TEST(SequentialSearch, TheFirstSkeletonComesAloneAndTheRestWhenTheSearchComesBack) {
  const auto scene = gtamp::Scene::load(kExamples + "packaging.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  {
    HoldingBackend backend(scene, table, 1);
    const auto result = search_to_first_plan(scene, backend);
    ASSERT_TRUE(result.found) << result.message;
    EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
    ASSERT_EQ(result.stats.groundings, 1);  // the first skeleton grounds completely
    ASSERT_EQ(backend.requests.size(), 1u);
    EXPECT_EQ(backend.requests[0].limit, 1);
    EXPECT_EQ(result.stats.skeletons_generated, 1);
  }
  // The dense 6-arm instance with planner seed 2 tries every branch of its first round and
  // finds nothing: a node is spent only once the rest of its batch has been searched too.
  const auto crowded = dense_six_arms(2);
  const auto crowded_table = gtamp::compute_predicates(crowded, gtamp::Deadline::in(60));
  HoldingBackend backend(crowded, crowded_table, 1);
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(120);
  options.stop_at_first = true;
  options.max_restarts = 0;
  const auto round = gtamp::search_plan(crowded, backend, options);
  ASSERT_FALSE(round.found);
  ASSERT_TRUE(round.exhausted) << round.message;
  std::set<std::pair<std::vector<int>, std::vector<int>>> firsts, rests;
  for (const auto& r : backend.requests) {
    ASSERT_TRUE(r.limit == 1 || r.limit == 0);
    if (r.limit == 1 && r.returned > 0) firsts.insert(r.key);
    if (r.limit == 0) {
      EXPECT_TRUE(firsts.count(r.key)) << "a whole batch was asked for before its first skeleton";
      rests.insert(r.key);
    }
  }
  EXPECT_GT(firsts.size(), 1u);
  EXPECT_EQ(firsts, rests);
}

// The first round of the 4-arm Table 2 instance used to fail every grounding within seconds;
// the search stopped there ("every branch was tried") with most of its budget left. It now
// searches again with new grounding seeds while time is left. Since the grounding samples
// more placements that instance plans in its first round, and since a skeleton is grounded
// again while a step runs out of room, so does the 6-arm one; the dense 6-arm instance with
// planner seed 2 still exhausts its first round and plans after more.
TEST(Restarts, AnExhaustedRoundIsSearchedAgainWithNewSeedsUntilAPlanComes) {
  const auto scene = dense_six_arms(2);
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(60));
  gtamp::SearchOptions options;
  options.stop_at_first = true;
  options.max_restarts = 0;
  options.deadline = gtamp::Deadline::in(120);
  const auto once = gtamp::search_plan(scene, table, options);
  ASSERT_FALSE(once.found);
  EXPECT_TRUE(once.exhausted);
  options.max_restarts = 1000;
  options.deadline = gtamp::Deadline::in(120);
  const auto again = gtamp::search_plan(scene, table, options);
  ASSERT_TRUE(again.found) << again.message;
  EXPECT_GT(again.restarts, 0);
  EXPECT_TRUE(gtamp::validate_plan(scene, again.plan).valid);
}

// Placements ignored the robots standing at home, where every step starts and ends: a box
// placed in an early step was hit by a robot at home later, and all three complete
// groundings of box-moving seed 1006 were rejected by the validator.
TEST(RegressionPlacementOnARobotsHome, BoxMovingSeed1006PlansAndValidates) { expect_box_moving_plans_first_time(1006); }

// Three blockers: the board M4 and the case M3 (which blocks the board) stand in the arm's
// way to the bolt, and the bar M5 on the tool cart in the bolter's way to the hole.
TEST(PlanRoofBolting, ThreeBlockersAreClearedBeforeTheBoltIsHandedOver) {
  const Planned p("roof_bolting_3.json");
  ASSERT_TRUE(p.result.found) << p.result.message;
  const auto report = gtamp::validate_plan(p.scene, p.result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  EXPECT_GT(p.step_of("M3"), 0);
  EXPECT_GT(p.step_of("M4"), p.step_of("M3"));
  EXPECT_GT(p.step_of("M5"), 0);
  EXPECT_GT(p.step_of("M1"), std::max(p.step_of("M4"), p.step_of("M5")));
  EXPECT_TRUE(p.handed_over("M1", "R1", "R2"));
}

// A second vendor arm, taken as DART ships it (robots/vendor/kuka_kr5): every grasp of M1 is
// blocked by O1 or O2, so one of them moves first.
TEST(PlanVendorArm, KukaKr5MovesAWallFirst) {
  const Planned p("real/kr5_walled.json");
  ASSERT_TRUE(p.result.found) << p.result.message;
  const auto report = gtamp::validate_plan(p.scene, p.result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  EXPECT_EQ(p.result.plan.steps_size(), 2);
  EXPECT_EQ(p.step_of("M1"), 2);
  EXPECT_TRUE(p.step_of("O1") == 1 || p.step_of("O2") == 1);
}

// box_moving.json with the door narrowed to 0.72 m for 0.65 m bases (3 cm a side, the base
// facing the door within a few degrees). Uniform RRTConnect found no way through with the
// default budget (no REACHABLEPLACE row for goal_b, "goal object out of reach"), and with
// bridge-test samples and 10x the budget it took about 170 s; the floor corridor of the bases
// takes them through with the default settings.
TEST(PlanNarrowDoor, BothBasesDriveThroughTheDoorWithTheDefaultMotionSettings) {
  const Planned p("narrow_door.json");
  EXPECT_EQ(p.scene.settings().motion_sampler, gtamp::MotionSampler::kUniform);
  EXPECT_EQ(p.scene.settings().motion_check_budget, gtamp::Settings{}.motion_check_budget);
  ASSERT_TRUE(p.result.found) << p.result.message;
  const auto report = gtamp::validate_plan(p.scene, p.result.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  EXPECT_GT(p.step_of("M1"), 0);
  EXPECT_GT(p.step_of("M2"), 0);
}

// `gtamp generate family t2_r4 --seed 31`: a chain of blockers makes every skeleton 10 steps
// long. With the old default horizon of 6 steps the search said at once that no skeleton
// exists; unset, the horizon is now the number of movable objects. The 10-step MIP also
// took 24 s to prove its first skeleton optimal; a greedy start and a shorter cap on a
// solve that has one bring the first plan to about 6 s.
TEST(RegressionDeepSkeleton, TenStepInstancePlansWithTheDefaultHorizon) {
  const std::string dir = std::string(GTAMP_SOURCE_DIR) + "/tests/master/data/";
  const auto scene = gtamp::Scene::load(dir + "deep_r4.json");
  EXPECT_EQ(scene.settings().max_time_steps, 18);
  const auto result = first_plan(scene, 60);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_GE(result.time_steps, 7);
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
}

// The 6-arm Table 2 instance (18 objects, 5 goals) timed out in 40-80% of the trials at 60 s:
// the root MIP took 10-35 s (bare branch and bound in CBC, no cut generators) and most
// blocker groundings failed because each action tried only 4 placements in the crowded start
// region, planning the pick again for each. With CBC's cut generators, the pick planned once
// and up to 16 placements per action, planner seed 1 plans in about 3 s (it took 44 s); the
// 30 s budget leaves room for a loaded machine and still fails the old planner.
TEST(RegressionCrowdedStart, SixArmTable2InstancePlansWithinThirtySeconds) {
  const auto scene = gtamp::Scene::load(kExamples + "generated/t2_r6.json");
  const auto result = first_plan(scene, 30);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
}

// Alg. 2 grounds a skeleton greedily from its last step: on t2_r6 the placements and arm
// configurations of steps 2-3 (V_fut) often left no room in the crowded start region for the
// blockers of step 1, which then relaxed, and the first plan came from a chain of partial
// nodes (planner seeds 1005 and 1010: 6 steps / 14 objects and 8 / 17, against the root's
// optimum of 3 / 10). The skeleton is now grounded again with further samples while a step
// runs out of placements, and both seeds plan at the root's optimum in about 3 s.
TEST(RegressionCrowdedStart, SixArmFirstPlansReachTheRootOptimum) {
  for (const std::uint64_t seed : {1005u, 1010u}) {
    const auto scene = with_seed(kExamples + "generated/", "t2_r6.json", seed);
    const auto result = first_plan(scene, 30);
    ASSERT_TRUE(result.found) << "seed " << seed << ": " << result.message;
    EXPECT_EQ(result.time_steps, 3) << "seed " << seed;
    EXPECT_EQ(result.moved_objects, 10) << "seed " << seed;
    EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid) << "seed " << seed;
  }
}

// In the crowded start region of t2_r6 the grounding of the root's first skeleton (3 steps, 10
// objects) was complete for 4 of 20 grounding seeds: a blocker's first draw of 48 placement
// samples found no free spot and no more were drawn (one sample in several hundred is free),
// and a pick that failed because the step's earlier actions had placed their objects in its
// way did not count as a want of room, so no further pass was made. Now every seed grounds it.
TEST(RegressionCrowdedStart, SixArmRootSkeletonGroundsCompletelyForEveryGroundingSeed) {
  const auto scene = gtamp::Scene::load(kExamples + "generated/t2_r6.json");
  const auto batch = root_batch(scene, 1);
  ASSERT_EQ(batch.skeletons.size(), 1u);
  ASSERT_EQ(batch.skeletons[0].time_steps(), 3);
  int complete = 0;
  for (std::uint64_t seed = 1000; seed < 1020; ++seed) {
    const auto g = gtamp::ground_skeleton(scene, *batch.graph, batch.skeletons[0], {}, gtamp::mix_seed(seed, 0),
                                          gtamp::Deadline::in(60));
    if (g.outcome == gtamp::GroundingResult::Outcome::kComplete) {
      ++complete;
      const auto report = gtamp::validate_plan(scene, gtamp::to_plan(scene, g.sequence));
      EXPECT_TRUE(report.valid) << "seed " << seed << ": " << report.violations.front().to_string();
    } else {
      ADD_FAILURE() << "seed " << seed << " did not ground completely: " << g.reason;
    }
  }
  EXPECT_EQ(complete, 20);
}

// `gtamp generate pa --robots 4 --goals 3 --others 20 --seed 2`: 23 objects in the start
// region of the 4-arm ring, which reaches from 0.40 to 0.88 m from each arm's base, so most of
// it is out of an arm's reach with its top grasp. Each blocker action drew 16 placements and
// most had no grasp configuration at all: the search ran out of 60 s on planner seeds 1000
// and 1002 (about 300 groundings, none complete) and took 7.7 s with 1001. Candidates without
// a grasp configuration no longer count against the 16 tried with motion planning (up to 64
// are drawn), and the IK starts from the configuration holding the object too: each of these
// seeds plans in 1.3-3.5 s.
TEST(RegressionReach, FourArmPackagingWhereMostOfTheStartRegionIsOutOfReachPlans) {
  for (const std::uint64_t seed : {1000u, 1001u, 1002u}) {
    const auto scene = with_seed(kTestData, "dense_r4.json", seed);
    const auto result = first_plan(scene, 30);
    ASSERT_TRUE(result.found) << "seed " << seed << ": " << result.message;
    EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid) << "seed " << seed;
  }
}

// `gtamp generate family bo8 --seed 41`: the root's first skeleton has R1 carry M1 into
// goal_b, where no path is found within the motion budget for any placement; a few
// placements had no free grasp configuration, which counted as a want of room, so the
// skeleton was grounded again and again (four passes, 7 s) until its slice ran out, and the
// first plan came after 9-10 s (Ap1 and Ap2: 4-5 s). A step whose candidates mostly failed
// on a motion query's budget is not a want of room: one pass, and the search moves on.
// Within that pass, every placement of M1 in goal_b is reached through the door: the action
// drew 18 candidates in the strict try and 17 in the relaxed one (about 50 ms of motion
// planning each). After kNoPathInARow (8) such candidates in a row it now gives up.
TEST(RegressionRepeatedPasses, AStepWhoseMotionsRunOutIsNotGroundedAgain) {
  const auto scene = with_seed(kTestData, "bo8_s41.json", 1000);
  const auto batch = root_batch(scene, 1);
  ASSERT_EQ(batch.skeletons.size(), 1u);
  const auto g = gtamp::ground_skeleton(scene, *batch.graph, batch.skeletons[0], {}, gtamp::mix_seed(1000, 0),
                                        gtamp::Deadline::in(60));
  ASSERT_EQ(g.outcome, gtamp::GroundingResult::Outcome::kFailure) << "the test needs the skeleton that fails";
  EXPECT_NE(g.reason.find("ran out of its budget"), std::string::npos) << g.reason;
  EXPECT_EQ(g.passes, 1) << g.reason;
  const auto at = g.reason.find("none of ");
  ASSERT_NE(at, std::string::npos) << g.reason;
  EXPECT_LE(std::stoi(g.reason.substr(at + 8)), 12) << g.reason;  // 8, and a few without a grasp configuration
  // And the search plans, at the root's optimum.
  const auto result = first_plan(scene, 60);
  ASSERT_TRUE(result.found) << result.message;
  EXPECT_EQ(result.time_steps, 3);
  EXPECT_TRUE(gtamp::validate_plan(scene, result.plan).valid);
}

// The repeated passes paid for a skeleton that fails outright pass after pass: box moving
// with planner seed 1006 grounded its root skeleton with motion planning (about 2 s a pass),
// finds no placement for M1 even hitting M_out, and made all 16 passes (its test took 44 s
// instead of 15). Such a skeleton is now left after three more failed passes at most (after
// one when its failed step's placements mostly ran out of motion budget, as these do).
TEST(RegressionRepeatedPasses, ASkeletonThatFailsOutrightIsLeftAfterFourPasses) {
  const auto scene = with_seed(kExamples, "box_moving.json", 1006);
  // The root's batch; which of its skeletons fail outright depends on which optimal skeletons
  // the MIP picks, but some do (two of five with the greedy starts).
  const auto batch = root_batch(scene, 5);
  int failed = 0;
  for (const auto& skeleton : batch.skeletons) {
    // The seed the search gives its first edge.
    const auto g =
        gtamp::ground_skeleton(scene, *batch.graph, skeleton, {}, gtamp::mix_seed(1006, 0), gtamp::Deadline::in(120));
    if (g.outcome != gtamp::GroundingResult::Outcome::kFailure) continue;
    ++failed;
    EXPECT_LE(g.passes, 4) << g.reason;
  }
  EXPECT_GE(failed, 1);
}
