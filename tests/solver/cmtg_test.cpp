// build_cmtg (Alg. 1) on the hand-built planar scene of the predicate tests: M1 sits in a
// cup open towards R1 with M2 in its mouth (M2 blocks every pick of M1 by R1, R2 cannot
// pick M1); M1's goal cup Re1 has M4 in its mouth; M3 is picked by R2 only and placed in
// Re2 by R1 only, so it needs a handover at H1. M2 and M4 lie in no region, so as non-goal
// objects they get nodes without actions.
//
// In the computed table R1 picks M1 only with grasp "side" but places it in Re1 only with
// other grasps, and R2 cannot place into Re1: Alg. 1 (no regrasp) gives M1 no action. The
// tests that need an action for M1 add REACHABLEPLACE(M1, Re1, side, R1) and
// OCCLUDESGOALPLACE(M4, M1, Re1, side, R1) to a copy of the table.
#include <gtest/gtest.h>

#include <algorithm>

#include "gtamp/core/error.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/solver/cmtg.hpp"
#include "gtamp/solver/skeleton_mip.hpp"

namespace {

const std::string kProblem = std::string(GTAMP_SOURCE_DIR) + "/tests/predicates/data/planar_problem.json";

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

class PlanarCmtg : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new gtamp::Scene(gtamp::Scene::load(kProblem));
    table_ = new gtamp::proto::PredicateTable(gtamp::compute_predicates(*scene_, gtamp::Deadline::in(120)));
  }
  static void TearDownTestSuite() {
    delete table_;
    delete scene_;
  }
  static int object(const std::string& name) { return scene_->find_object(name); }
  static int robot(const std::string& name) { return scene_->find_robot(name); }

  static gtamp::Scene* scene_;
  static gtamp::proto::PredicateTable* table_;
};

gtamp::Scene* PlanarCmtg::scene_ = nullptr;
gtamp::proto::PredicateTable* PlanarCmtg::table_ = nullptr;

// The predicate table with R1 able to place M1 in Re1 with its pick grasp "side".
gtamp::proto::PredicateTable with_m1_place(const gtamp::proto::PredicateTable& table) {
  gtamp::proto::PredicateTable t = table;
  auto* place = t.add_reachable_place();
  place->set_object("M1");
  place->set_region("Re1");
  place->set_robot("R1");
  place->set_grasp("side");
  auto* occludes = t.add_occludes_goal_place();
  occludes->set_occluder("M4");
  occludes->set_object("M1");
  occludes->set_region("Re1");
  occludes->set_robot("R1");
  occludes->set_grasp("side");
  return t;
}

TEST_F(PlanarCmtg, ComputedTableGivesM3AHandoverAndM1NoAction) {
  const int m1 = object("M1"), m3 = object("M3");
  const int r1 = robot("R1"), r2 = robot("R2");
  const gtamp::Cmtg g = gtamp::build_cmtg(*scene_, *table_, {m1, m3});
  EXPECT_EQ(g.targets, (std::vector<int>{m1, m3}));
  EXPECT_EQ(g.robot_count, 2);
  EXPECT_EQ(g.objects, (std::vector<int>{m1, m3}));  // M1's blockers come only with its actions
  EXPECT_TRUE(g.actions_of(m1).empty()) << "no same-grasp place for R1, no place into Re1 for R2";

  // M3: R2 picks (side@2, side@3 hand over), R1 places in Re2 at H1; never the other way.
  const auto acts = g.actions_of(m3);
  ASSERT_FALSE(acts.empty());
  for (int i : acts) {
    const auto& a = g.actions[static_cast<std::size_t>(i)];
    EXPECT_TRUE(a.handover());
    EXPECT_EQ(a.pick_robot, r2);
    EXPECT_EQ(a.place_robot, r1);
    EXPECT_EQ(a.region, scene_->find_region("Re2"));
    EXPECT_EQ(a.handover_point, scene_->find_handover("H1"));
    EXPECT_TRUE(a.pick_blockers.empty()) << "nothing stands near M3";
  }
  // Deterministic.
  const gtamp::Cmtg again = gtamp::build_cmtg(*scene_, *table_, {m1, m3});
  EXPECT_EQ(again.to_dot(*scene_), g.to_dot(*scene_));

  // Skeletons: none while M1 has no action; M3 alone takes one handover step.
  EXPECT_TRUE(gtamp::solve_skeletons(g, {}).empty());
  const gtamp::Cmtg only_m3 = gtamp::build_cmtg(*scene_, *table_, {m3});
  const auto skeletons = gtamp::solve_skeletons(only_m3, {});
  ASSERT_FALSE(skeletons.empty());
  for (const auto& s : skeletons) {
    EXPECT_EQ(gtamp::check_skeleton(only_m3, s), "");
    EXPECT_EQ(s.time_steps(), 1);
    EXPECT_EQ(s.moved_objects(), 1);
  }
}

TEST_F(PlanarCmtg, BlockersOfM1AndDot) {
  const int m1 = object("M1"), m2 = object("M2"), m3 = object("M3"), m4 = object("M4");
  const int r1 = robot("R1");
  const auto table = with_m1_place(*table_);
  const gtamp::Cmtg g = gtamp::build_cmtg(*scene_, table, {m1});
  EXPECT_EQ(g.targets, std::vector<int>{m1});
  EXPECT_EQ(g.objects, (std::vector<int>{m1, m2, m4}));  // M1, its pick blocker, its place blocker
  EXPECT_FALSE(contains(g.objects, m3)) << "M3 blocks nothing of M1";

  const auto acts = g.actions_of(m1);
  ASSERT_EQ(acts.size(), 1u) << "the same-robot action R1 side/side";
  const auto& a = g.actions[static_cast<std::size_t>(acts[0])];
  EXPECT_FALSE(a.handover());
  EXPECT_EQ(a.pick_robot, r1);
  EXPECT_EQ(a.pick_grasp, "side");
  EXPECT_EQ(a.place_grasp, "side");
  EXPECT_EQ(a.region, scene_->find_region("Re1"));
  EXPECT_EQ(a.pick_blockers, std::vector<int>{m2}) << "M2 blocks every pick of M1 by R1";
  EXPECT_EQ(a.place_blockers, std::vector<int>{m4}) << "M4 sits in the goal cup's mouth";
  EXPECT_EQ(g.actions.size(), 1u) << "M2 and M4 lie in no region: no relocation action";

  const std::string dot = g.to_dot(*scene_);
  EXPECT_NE(dot.find("digraph"), std::string::npos);
  for (const char* name : {"\"M1\"", "\"M2\"", "\"M4\"", "M1 R1->R1 side/side", "fillcolor=red", "color=yellow",
                           "color=blue", "color=purple"})
    EXPECT_NE(dot.find(name), std::string::npos) << name << " in\n" << dot;
}

TEST_F(PlanarCmtg, ExcludedObjectsGetNoNode) {
  const int m1 = object("M1"), m2 = object("M2"), m3 = object("M3"), m4 = object("M4");
  const auto table = with_m1_place(*table_);
  // M3 blocks nothing of M1: excluding it changes nothing.
  const gtamp::Cmtg g = gtamp::build_cmtg(*scene_, table, {m1}, {m3});
  EXPECT_EQ(g.objects, (std::vector<int>{m1, m2, m4}));
  ASSERT_EQ(g.actions_of(m1).size(), 1u);
  // An excluded target is not a target.
  const gtamp::Cmtg none = gtamp::build_cmtg(*scene_, table, {m1}, {m1});
  EXPECT_TRUE(none.targets.empty());
  EXPECT_TRUE(none.objects.empty());
}

// Regression: an excluded object (moved by the grounded sequence S' that follows) was
// dropped from the blockers, so sub-skeletons picked M1 with M2 still in the cup's mouth and
// every grounding of them failed at the pick (3+ arm packaging instances). It stands in
// place until S' runs: the actions it blocks are infeasible.
TEST_F(PlanarCmtg, ActionsBlockedByExcludedObjectsAreLeftOut) {
  const int m1 = object("M1"), m2 = object("M2"), m4 = object("M4");
  const auto table = with_m1_place(*table_);
  for (int excluded : {m2, m4}) {  // pick blocker, place blocker
    SCOPED_TRACE(scene_->objects()[static_cast<std::size_t>(excluded)].name);
    const gtamp::Cmtg g = gtamp::build_cmtg(*scene_, table, {m1}, {excluded});
    EXPECT_EQ(g.targets, std::vector<int>{m1});
    EXPECT_EQ(g.objects, std::vector<int>{m1});
    EXPECT_TRUE(g.actions_of(m1).empty());
    EXPECT_EQ(g.to_dot(*scene_).find("\"" + scene_->objects()[static_cast<std::size_t>(excluded)].name + "\""),
              std::string::npos);
    EXPECT_TRUE(gtamp::solve_skeletons(g, {}).empty());
  }
}

}  // namespace

// Targets and excluded objects arrive in jobs over the wire: an index that is not a movable
// object of the problem is an input error, not a read past the scene's objects.
TEST_F(PlanarCmtg, IndicesThatAreNotMovableObjectsAreInputErrors) {
  const int n = static_cast<int>(scene_->objects().size());
  int fixed = -1;
  for (int i = 0; i < n; ++i)
    if (!scene_->objects()[static_cast<std::size_t>(i)].movable) fixed = i;
  for (int bad : {-1, n, n + 1000}) EXPECT_THROW(gtamp::build_cmtg(*scene_, *table_, {bad}), gtamp::InputError) << bad;
  EXPECT_THROW(gtamp::build_cmtg(*scene_, *table_, {object("M1")}, {n}), gtamp::InputError);
  if (fixed >= 0) {
    EXPECT_THROW(gtamp::build_cmtg(*scene_, *table_, {fixed}), gtamp::InputError);
  }
}
