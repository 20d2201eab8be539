// The Sec. 5.1 baselines: both solve small problems with plans the independent validator
// accepts; Ap1 (reverse search) moves the blocker first; Ap2 learns the blocker constraint from
// a motion-planning failure and its task planner then puts the blocker first; deadlines hold;
// a seed fixes the plan.
//
// blocker.json: a planar arm; M1 stands in a cup open towards the arm, M2 in the cup's mouth
// (OCCLUDESPICK(M2, M1)); the goal region is open; M2 can be put aside in region `side`.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "gtamp/baselines/ap2.hpp"
#include "gtamp/baselines/baselines.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/validator/validator.hpp"

namespace {

const std::string kSource = GTAMP_SOURCE_DIR;

using Planner = gtamp::SearchResult (*)(const gtamp::Scene&, const gtamp::proto::PredicateTable&,
                                        const gtamp::SearchOptions&);

struct Problem {
  gtamp::Scene scene;
  gtamp::proto::PredicateTable table;
  explicit Problem(const gtamp::Scene& s)
      : scene(s), table(gtamp::compute_predicates(scene, gtamp::Deadline::in(60))) {}
  explicit Problem(const std::string& path) : Problem(gtamp::Scene::load(path)) {}

  gtamp::SearchResult run(Planner planner, double budget, bool first = true) const {
    gtamp::SearchOptions options;
    options.deadline = gtamp::Deadline::in(budget);
    options.stop_at_first = first;
    return planner(scene, table, options);
  }
  /// 1-based step that moves `object`, 0 when none.
  static int step_of(const gtamp::proto::Plan& plan, const std::string& object) {
    for (int i = 0; i < plan.steps_size(); ++i)
      for (const auto& a : plan.steps(i).actions())
        if (a.object() == object) return i + 1;
    return 0;
  }
};

const Problem& tiny() {
  static const Problem p(kSource + "/examples/tiny.json");
  return p;
}
const Problem& blocker() {
  static const Problem p(kSource + "/tests/baselines/data/blocker.json");
  return p;
}

void expect_valid(const Problem& p, const gtamp::SearchResult& r) {
  ASSERT_TRUE(r.found) << r.message;
  const auto report = gtamp::validate_plan(p.scene, r.plan);
  EXPECT_TRUE(report.valid) << report.violations.front().to_string();
  EXPECT_EQ(r.time_steps, r.plan.steps_size());
  EXPECT_EQ(r.moved_objects, report.objects_moved);
  EXPECT_LE(r.seconds_to_first, r.seconds_to_best);
}

TEST(Ap1, SolvesTiny) {
  const auto r = tiny().run(gtamp::plan_ap1, 60);
  expect_valid(tiny(), r);
  EXPECT_EQ(r.time_steps, 1);
}

TEST(Ap2, SolvesTiny) {
  const auto r = tiny().run(gtamp::plan_ap2, 60);
  expect_valid(tiny(), r);
  EXPECT_EQ(r.time_steps, 1);
}

TEST(Ap1, MovesTheBlockerFirst) {
  const auto& p = blocker();
  const auto r = p.run(gtamp::plan_ap1, 90);
  expect_valid(p, r);
  EXPECT_GT(Problem::step_of(r.plan, "M2"), 0);
  EXPECT_LT(Problem::step_of(r.plan, "M2"), Problem::step_of(r.plan, "M1"));
}

TEST(Ap2, MovesTheBlockerFirst) {
  const auto& p = blocker();
  const auto r = p.run(gtamp::plan_ap2, 90);
  expect_valid(p, r);
  EXPECT_GT(Problem::step_of(r.plan, "M2"), 0);
  EXPECT_LT(Problem::step_of(r.plan, "M2"), Problem::step_of(r.plan, "M1"));
}

TEST(Ap2, LearnsTheBlockerFromAMotionFailure) {
  if (std::getenv("GTAMP_LOG")) spdlog::set_level(spdlog::level::from_str(std::getenv("GTAMP_LOG")));
  const auto& p = blocker();
  const auto catalogue = gtamp::reachability_catalogue(p.scene, p.table);
  const int m1 = p.scene.find_object("M1"), m2 = p.scene.find_object("M2");
  ASSERT_FALSE(catalogue.actions_of(m1).empty());
  // The catalogue has no block edges: Ap2 is not told about OCCLUDESPICK.
  for (const auto& a : catalogue.graph.actions) EXPECT_TRUE(a.pick_blockers.empty() && a.place_blockers.empty());

  gtamp::Ap2TaskPlanner planner(catalogue, {m1}, 2);
  auto first = planner.next(gtamp::Deadline::in(30));
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->time_steps(), 1);  // knows nothing yet: M1 alone
  const std::vector<char> moved(p.scene.objects().size(), 0);
  for (int a : catalogue.actions_of(m1)) {
    gtamp::Manipulator m(p.scene, 11);
    int failed = -1;
    EXPECT_FALSE(gtamp::ground_forward(p.scene, m, catalogue, {a}, gtamp::Deadline::in(30), &failed).has_value());
    EXPECT_EQ(failed, 0);
    EXPECT_EQ(m.world().object_pose(m1).translation(), p.scene.objects()[m1].pose.translation());  // world unchanged
    const auto blockers = gtamp::learn_blockers(p.scene, m, catalogue, a, moved, gtamp::Deadline::in(30));
    ASSERT_EQ(blockers, std::vector<int>{m2});
    EXPECT_TRUE(planner.add_precedence({a, m2}));
    EXPECT_FALSE(planner.add_precedence({a, m2}));  // known already
  }
  // Once M2 is out of the way, the same action goes through and learns nothing.
  {
    gtamp::Manipulator m(p.scene, 12);
    std::vector<char> m2_moved = moved;
    m2_moved[static_cast<std::size_t>(m2)] = 1;
    gtamp::Pose3 aside = p.scene.objects()[m2].pose;
    aside.translation() = Eigen::Vector3d(-1.0, 1.0, aside.translation().z());  // out of the arm's reach
    m.world().set_object_pose(m2, aside);
    bool grounded = false;
    for (int attempt = 0; attempt < 10 && !grounded; ++attempt)  // sampling: fresh samples each time
      grounded =
          gtamp::ground_forward(p.scene, m, catalogue, {catalogue.actions_of(m1).front()}, gtamp::Deadline::in(30))
              .has_value();
    EXPECT_TRUE(grounded);
    EXPECT_TRUE(gtamp::learn_blockers(p.scene, m, catalogue, catalogue.actions_of(m1).front(), m2_moved,
                                      gtamp::Deadline::in(30))
                    .empty());
  }
  // With the constraints the task planner needs two steps and moves M2 first.
  auto second = planner.next(gtamp::Deadline::in(30));
  ASSERT_TRUE(second.has_value());
  ASSERT_EQ(second->time_steps(), 2);
  ASSERT_EQ(second->steps[0].size(), 1u);
  EXPECT_EQ(catalogue.action(second->steps[0][0]).object, m2);
  EXPECT_EQ(catalogue.action(second->steps[1][0]).object, m1);
  // A cut prefix (M2 first, any assignment) sends it elsewhere; with every plan cut it is exhausted.
  planner.add_nogood({{{m2}}, {1}});
  for (int guard = 0; guard < 200; ++guard) {
    auto next = planner.next(gtamp::Deadline::in(30));
    if (!next) break;
    EXPECT_NE(catalogue.action(next->steps[0][0]).object, m2);
    planner.add_nogood({next->steps, std::vector<char>(next->steps.size(), 0)});
  }
  EXPECT_TRUE(planner.exhausted());
}

/// Two 6 cm cubes to a goal region that holds only one: impossible, but every object can be
/// placed there alone, so the predicates allow every action and the search has to find out.
/// (The blocker M2 is left out.)
gtamp::Scene impossible_scene() {
  gtamp::proto::Problem problem;
  gtamp::read_json_file(kSource + "/tests/baselines/data/blocker.json", problem);
  problem.mutable_movable_objects()->RemoveLast();  // M2
  auto* m3 = problem.add_movable_objects();
  *m3 = problem.movable_objects(0);  // a copy of M1
  m3->set_name("M3");
  m3->mutable_pose()->clear_xyz();
  for (double v : {0.3, 0.45, 0.0}) m3->mutable_pose()->add_xyz(v);
  for (auto& r : *problem.mutable_regions())
    if (r.name() == "goal") {
      r.clear_size();
      for (double v : {0.1, 0.1, 0.1}) r.add_size(v);
    }
  auto* g = problem.add_goal();
  g->set_object("M3");
  g->set_region("goal");
  return gtamp::Scene::from_proto(problem, "impossible", kSource + "/tests/baselines/data");
}

void expect_deadline_held(Planner planner) {
  static const Problem p(impossible_scene());
  for (double budget : {0.5, 2.0}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = p.run(planner, budget, false);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(r.found);
    EXPECT_LE(s, budget + 1.5) << r.message;
    if (budget > 1.0) {
      EXPECT_GT(r.stats.groundings, 0) << r.message;  // it was searching, not turned away
    }
    EXPECT_FALSE(r.message.empty());
  }
  // A cancelled token stops it as well.
  gtamp::CancelToken token;
  gtamp::SearchOptions options;
  options.deadline = gtamp::Deadline::in(60, token);
  std::thread canceller([token] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    token.cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = planner(p.scene, p.table, options);
  canceller.join();
  EXPECT_FALSE(r.found);
  EXPECT_LE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0) << r.message;
}

TEST(Ap1, DeadlineHoldsOnAnImpossibleProblem) { expect_deadline_held(gtamp::plan_ap1); }
TEST(Ap2, DeadlineHoldsOnAnImpossibleProblem) { expect_deadline_held(gtamp::plan_ap2); }

TEST(Baselines, ImpossibleProblemIsExhaustedWithAReason) {
  static const Problem p(impossible_scene());
  for (Planner planner : {gtamp::plan_ap1, gtamp::plan_ap2}) {
    const auto r = p.run(planner, 120, false);
    EXPECT_FALSE(r.found);
    EXPECT_TRUE(r.exhausted) << r.message;
    EXPECT_EQ(r.no_plan_reason, gtamp::proto::NO_PLAN_SEARCH_EXHAUSTED) << r.message;
  }
}

TEST(Baselines, DeterministicForASeed) {
  const auto& p = blocker();
  for (Planner planner : {gtamp::plan_ap1, gtamp::plan_ap2}) {
    // About a second each here; under ASan + UBSan, near 50 s (the collision code is
    // instrumented, FCL is not).
    const auto a = p.run(planner, 180), b = p.run(planner, 180);
    ASSERT_TRUE(a.found && b.found) << a.message << " / " << b.message;
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a.plan, b.plan));
    EXPECT_EQ(a.stats.groundings, b.stats.groundings);
  }
}

}  // namespace
