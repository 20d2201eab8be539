// The skeleton MIP (Sec. 4.2.1) on hand-built CMTGs whose skeletons are known, and
// check_skeleton against hand-made bad skeletons; on random graphs the MIP's output is
// compared with an exhaustive enumeration filtered by check_skeleton, and the greedy
// skeletons given to CBC as first incumbents are checked by check_skeleton.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <set>

#include "gtamp/solver/skeleton_mip.hpp"
#include "skeleton_start.hpp"

namespace {

using gtamp::Cmtg;
using gtamp::CmtgAction;
using gtamp::Skeleton;
using gtamp::SkeletonOptions;
using Steps = std::vector<std::vector<int>>;

CmtgAction action(int object, int pick_robot, int place_robot, std::vector<int> pick_blockers = {},
                  std::vector<int> place_blockers = {}, std::string grasp = "g") {
  CmtgAction a;
  a.object = object;
  a.region = 0;
  a.pick_robot = pick_robot;
  a.place_robot = place_robot;
  a.pick_grasp = grasp;
  a.place_grasp = grasp;
  a.handover_point = pick_robot == place_robot ? -1 : 0;
  a.pick_blockers = std::move(pick_blockers);
  a.place_blockers = std::move(place_blockers);
  return a;
}

SkeletonOptions options(int max_time_steps, int max_skeletons) {
  SkeletonOptions o;
  o.max_time_steps = max_time_steps;
  o.max_skeletons = max_skeletons;
  return o;
}

void expect_valid(const Cmtg& g, const std::vector<Skeleton>& skeletons) {
  for (const auto& s : skeletons) EXPECT_EQ(gtamp::check_skeleton(g, s), "");
}

// M3 blocks the pick of M2's only action, M2 the pick of target M1's only action.
Cmtg chain() {
  Cmtg g;
  g.objects = {10, 11, 12};  // M1, M2, M3 (scene-like indices)
  g.targets = {10};
  g.robot_count = 1;
  g.actions = {action(10, 0, 0, {11}), action(11, 0, 0, {12}), action(12, 0, 0)};
  return g;
}

TEST(SkeletonMip, ChainOfPickBlockersNeedsThreeSteps) {
  const Cmtg g = chain();
  const auto out = gtamp::solve_skeletons(g, options(6, 5));
  ASSERT_EQ(out.size(), 1u);  // the only order
  EXPECT_EQ(out[0].steps, (Steps{{2}, {1}, {0}}));
  EXPECT_EQ(out[0].time_steps(), 3);
  EXPECT_EQ(out[0].moved_objects(), 3);
  expect_valid(g, out);
  EXPECT_TRUE(gtamp::solve_skeletons(g, options(2, 5)).empty());
}

TEST(SkeletonMip, TwoFreeRobotsMoveTwoTargetsInOneStep) {
  Cmtg g;
  g.objects = {0, 1};
  g.targets = {0, 1};
  g.robot_count = 2;
  g.actions = {action(0, 0, 0), action(0, 1, 1), action(1, 0, 0), action(1, 1, 1)};
  const auto one = gtamp::solve_skeletons(g, options(6, 1));
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(one[0].time_steps(), 1);
  ASSERT_EQ(one[0].moved_objects(), 2);
  const auto& step = one[0].steps[0];
  EXPECT_NE(g.actions[step[0]].pick_robot, g.actions[step[1]].pick_robot);
  expect_valid(g, one);

  // All of them: 2 with one step (each robot one target), then 2 orders x 2 x 2 robots.
  const auto all = gtamp::solve_skeletons(g, options(6, 100));
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all[0].time_steps(), 1);
  EXPECT_EQ(all[1].time_steps(), 1);
  for (std::size_t i = 2; i < all.size(); ++i) EXPECT_EQ(all[i].time_steps(), 2);
  EXPECT_EQ(std::set<Steps>({all[0].steps, all[1].steps}), (std::set<Steps>{{{0, 3}}, {{1, 2}}}));
  expect_valid(g, all);
}

// Actions that differ only in their grasps are one class for the MIP (symmetry breaking):
// every grasp variant still comes back, the first of each class first, each once.
TEST(SkeletonMip, GraspVariantsComeBackOnceEach) {
  Cmtg g;
  g.objects = {0, 1, 2};
  g.targets = {0, 1};
  g.robot_count = 2;
  // M1 by R1 with grasps a, b (both blocked by M3); M2 by R2 with grasps a, b; M3 by R2.
  g.actions = {action(0, 0, 0, {2}, {}, "a"), action(0, 0, 0, {2}, {}, "b"), action(1, 1, 1, {}, {}, "a"),
               action(1, 1, 1, {}, {}, "b"), action(2, 1, 1)};
  const auto all = gtamp::solve_skeletons(g, options(6, 100));
  expect_valid(g, all);
  std::set<Steps> seen;
  for (const auto& s : all) EXPECT_TRUE(seen.insert(s.steps).second) << "returned twice";
  // The shortest: M3 (R2) at step 1, then M1 (R1) and M2 (R2) at step 2, in 2 x 2 grasp variants.
  ASSERT_GE(all.size(), 4u);
  EXPECT_EQ(all[0].steps, (Steps{{4}, {0, 2}})) << "the first grasp of each class first";
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(all[i].time_steps(), 2);
  EXPECT_EQ(std::set<Steps>(seen.begin(), seen.end()).count(Steps{{4}, {1, 3}}), 1u);
  // With a limit of one, only the first variant.
  const auto one = gtamp::solve_skeletons(g, options(6, 1));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].steps, all[0].steps);
}

TEST(SkeletonMip, HandoverOccupiesBothRobots) {
  Cmtg g;
  g.objects = {0, 1};
  g.targets = {0, 1};
  g.robot_count = 2;
  g.actions = {action(0, 0, 1), action(1, 0, 0)};  // M1 only by R1 -> R2; M2 only by R1
  const auto out = gtamp::solve_skeletons(g, options(6, 5));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::set<Steps>({out[0].steps, out[1].steps}), (std::set<Steps>{{{0}, {1}}, {{1}, {0}}}));
  expect_valid(g, out);
  // Without the handover's second robot the two fit in one step.
  g.actions[0].place_robot = 1;
  g.actions[1] = action(1, 2, 2);
  g.robot_count = 3;
  const auto three = gtamp::solve_skeletons(g, options(6, 1));
  ASSERT_EQ(three.size(), 1u);
  EXPECT_EQ(three[0].steps, (Steps{{0, 1}}));
}

TEST(SkeletonMip, BlockedForOneRobotFreeForTheOther) {
  Cmtg g;
  g.objects = {0, 1};
  g.targets = {0};
  g.robot_count = 2;
  // a0: R1 picks M1 past M2; a1: R2 picks M1 freely; a2, a3: M2 by R1 or R2.
  g.actions = {action(0, 0, 0, {1}), action(0, 1, 1), action(1, 0, 0), action(1, 1, 1)};
  const auto out = gtamp::solve_skeletons(g, options(6, 10));
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out[0].steps, (Steps{{1}}));
  EXPECT_EQ(out[0].moved_objects(), 1);
  for (const auto& s : out) {
    if (s.time_steps() != 1) continue;
    for (int a : s.steps[0]) EXPECT_NE(g.actions[a].object, 1) << "M2 moved at T = 1";
  }
  // Then M2 before a0, by either robot; moving M2 with a1 is never justified.
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(std::set<Steps>({out[1].steps, out[2].steps}), (std::set<Steps>{{{2}, {0}}, {{3}, {0}}}));
  expect_valid(g, out);
}

TEST(SkeletonMip, PlaceBlockerMayMoveInTheSameStep) {
  Cmtg g;
  g.objects = {0, 1};
  g.targets = {0};
  g.robot_count = 2;
  g.actions = {action(0, 0, 0, {}, {1}), action(1, 1, 1)};  // M2 blocks the place of M1
  const auto out = gtamp::solve_skeletons(g, options(6, 5));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].steps, (Steps{{0, 1}}));
  EXPECT_EQ(out[1].steps, (Steps{{1}, {0}}));
  expect_valid(g, out);
  // As a pick blocker it must move strictly earlier.
  g.actions[0].pick_blockers = {1};
  g.actions[0].place_blockers = {};
  const auto pick = gtamp::solve_skeletons(g, options(6, 5));
  ASSERT_EQ(pick.size(), 1u);
  EXPECT_EQ(pick[0].steps, (Steps{{1}, {0}}));
}

TEST(SkeletonMip, NoGoodCutsGiveEachSkeletonOnce) {
  Cmtg g;
  g.objects = {0};
  g.targets = {0};
  g.robot_count = 1;
  g.actions = {action(0, 0, 0, {}, {}, "g1"), action(0, 0, 0, {}, {}, "g2")};
  const auto out = gtamp::solve_skeletons(g, options(6, 5));
  // Two at T = 1; at T >= 2 one object cannot fill two steps ((5), (7) forbid idle steps).
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(std::set<Steps>({out[0].steps, out[1].steps}), (std::set<Steps>{{{0}}, {{1}}}));
  EXPECT_EQ(gtamp::solve_skeletons(g, options(6, 1)).size(), 1u);
}

TEST(SkeletonMip, DeterministicAndInfeasibleCases) {
  Cmtg g;
  g.objects = {0, 1};
  g.targets = {0, 1};
  g.robot_count = 2;
  g.actions = {action(0, 0, 0), action(0, 1, 1), action(1, 0, 0), action(1, 1, 1)};
  const auto a = gtamp::solve_skeletons(g, options(6, 7));
  const auto b = gtamp::solve_skeletons(g, options(6, 7));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].steps, b[i].steps);

  Cmtg none;  // a target without actions
  none.objects = {0};
  none.targets = {0};
  none.robot_count = 1;
  EXPECT_TRUE(gtamp::solve_skeletons(none, options(6, 5)).empty());
  Cmtg cycle;  // M1 and M2 block each other's pick
  cycle.objects = {0, 1};
  cycle.targets = {0};
  cycle.robot_count = 1;
  cycle.actions = {action(0, 0, 0, {1}), action(1, 0, 0, {0})};
  EXPECT_TRUE(gtamp::solve_skeletons(cycle, options(6, 5)).empty());
  EXPECT_TRUE(gtamp::solve_skeletons(g, options(6, 0)).empty());
  SkeletonOptions expired = options(6, 5);
  expired.deadline = gtamp::Deadline::in(0.0);
  EXPECT_TRUE(gtamp::solve_skeletons(g, expired).empty());
}

// ---------------------------------------------------------------------------------------
// check_skeleton

TEST(CheckSkeleton, RejectsBadSkeletons) {
  Cmtg g;
  g.objects = {0, 1, 2};
  g.targets = {0};
  g.robot_count = 2;
  // a0: M1 by R1 past M2 (pick); a1: M2 by R2; a2: M2 by R1; a3: M3 by R1, blocks nothing.
  g.actions = {action(0, 0, 0, {1}), action(1, 1, 1), action(1, 0, 0), action(2, 0, 0)};
  EXPECT_EQ(gtamp::check_skeleton(g, {{{1}, {0}}}), "");
  EXPECT_EQ(gtamp::check_skeleton(g, {{{2}, {0}}}), "");
  auto fails = [&](const Steps& steps, const std::string& what) {
    const std::string why = gtamp::check_skeleton(g, Skeleton{steps});
    EXPECT_NE(why.find(what), std::string::npos) << "got \"" << why << "\" for a skeleton expected to fail on " << what;
  };
  fails({}, "no time steps");
  fails({{1}}, "target");                 // target missing
  fails({{0}, {1}}, "pick blocker");      // blocker moved later
  fails({{0, 1}}, "pick blocker");        // a pick blocker must move strictly earlier
  fails({{1}, {0, 3}}, "robot");          // R1 twice in step 2
  fails({{1}, {}, {0}}, "empty");         // idle step
  fails({{1, 3}, {0}}, "non-target");     // M3 blocks nothing
  fails({{1}, {0}, {2}}, "moved twice");  // M2 twice
  fails({{1}, {0, 0}}, "twice");
  fails({{9}}, "invalid action");
  fails({{-1}}, "invalid action");

  Cmtg h;  // a handover occupies both robots; place blockers may move in the same step
  h.objects = {0, 1, 2};
  h.targets = {0, 1};
  h.robot_count = 2;
  h.actions = {action(0, 0, 1, {}, {2}), action(1, 1, 1), action(2, 1, 1)};
  EXPECT_NE(gtamp::check_skeleton(h, {{{0, 1}}}).find("robot"), std::string::npos);
  EXPECT_NE(gtamp::check_skeleton(h, {{{0}, {1}}}).find("place blocker"), std::string::npos);  // M3 never moved
  EXPECT_EQ(gtamp::check_skeleton(h, {{{2}, {0}, {1}}}), "");
  EXPECT_NE(gtamp::check_skeleton(h, {{{0}, {2}, {1}}}).find("place blocker"), std::string::npos);
  // (3): a moved non-target object must block a selected action, not just any action.
  Cmtg k;
  k.objects = {0, 1};
  k.targets = {0};
  k.robot_count = 2;
  k.actions = {action(0, 0, 0, {1}), action(0, 1, 1), action(1, 0, 0)};
  EXPECT_EQ(gtamp::check_skeleton(k, {{{2}, {0}}}), "");
  EXPECT_EQ(gtamp::check_skeleton(k, {{{1}}}), "");
  EXPECT_NE(gtamp::check_skeleton(k, {{{2}, {1}}}).find("non-target"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Random graphs: the MIP's skeletons are exactly the first ones of an exhaustive
// enumeration (every assignment of an action and a step, or none, to each object) filtered
// by check_skeleton and ordered by (time steps, moved objects); without a limit on their
// number, exactly the enumerated set.

Cmtg random_graph(unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  Cmtg g;
  g.robot_count = uniform(2, 3);
  const int objects = uniform(3, 6);
  for (int m = 0; m < objects; ++m) g.objects.push_back(m);
  const int targets = uniform(1, 2);
  for (int m = 0; m < targets; ++m) g.targets.push_back(m);
  for (int m = 0; m < objects; ++m) {
    const int actions = uniform(m < targets || uniform(0, 3) > 0 ? 1 : 0, 2);
    for (int k = 0; k < actions; ++k) {
      const int pick = uniform(0, g.robot_count - 1);
      const int place = (m < targets && uniform(0, 2) == 0) ? (pick + 1) % g.robot_count : pick;
      std::vector<int> pick_blockers, place_blockers;
      for (int j = 0; j < objects; ++j) {
        if (j == m) continue;
        if (uniform(0, 5) == 0) pick_blockers.push_back(j);
        if (m < targets && uniform(0, 5) == 0) place_blockers.push_back(j);
      }
      g.actions.push_back(action(m, pick, place, pick_blockers, place_blockers, "g" + std::to_string(k)));
    }
  }
  return g;
}

std::vector<Skeleton> enumerate(const Cmtg& g, int max_time_steps) {
  std::vector<Skeleton> out;
  for (int T = 1; T <= max_time_steps; ++T) {
    std::vector<std::pair<int, int>> choice;  // (action, step) per object
    std::function<void(std::size_t)> rec = [&](std::size_t i) {
      if (i == g.objects.size()) {
        Skeleton s;
        s.steps.assign(static_cast<std::size_t>(T), {});
        for (const auto& [a, t] : choice)
          if (a >= 0) s.steps[static_cast<std::size_t>(t)].push_back(a);
        for (auto& step : s.steps) std::sort(step.begin(), step.end());
        if (gtamp::check_skeleton(g, s).empty()) out.push_back(std::move(s));
        return;
      }
      choice.emplace_back(-1, 0);
      rec(i + 1);
      choice.pop_back();
      for (int a : g.actions_of(g.objects[i]))
        for (int t = 0; t < T; ++t) {
          choice.emplace_back(a, t);
          rec(i + 1);
          choice.pop_back();
        }
    };
    rec(0);
  }
  std::stable_sort(out.begin(), out.end(), [](const Skeleton& a, const Skeleton& b) {
    return std::pair(a.time_steps(), a.moved_objects()) < std::pair(b.time_steps(), b.moved_objects());
  });
  return out;
}

TEST(SkeletonMip, RandomGraphsMatchExhaustiveEnumeration) {
  constexpr int kMaxT = 3, kMaxSkeletons = 3;
  int with_skeletons = 0, truncated = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Cmtg g = random_graph(seed);
    const auto mip = gtamp::solve_skeletons(g, options(kMaxT, kMaxSkeletons));
    const auto all = enumerate(g, kMaxT);
    ASSERT_EQ(mip.size(), std::min<std::size_t>(all.size(), kMaxSkeletons));
    std::set<Steps> valid, seen;
    for (const auto& s : all) valid.insert(s.steps);
    for (std::size_t i = 0; i < mip.size(); ++i) {
      EXPECT_EQ(gtamp::check_skeleton(g, mip[i]), "");
      EXPECT_TRUE(valid.count(mip[i].steps));
      EXPECT_TRUE(seen.insert(mip[i].steps).second) << "returned twice";
      EXPECT_EQ(mip[i].time_steps(), all[i].time_steps()) << "skeleton " << i;
      EXPECT_EQ(mip[i].moved_objects(), all[i].moved_objects()) << "skeleton " << i;
    }
    with_skeletons += mip.empty() ? 0 : 1;
    truncated += all.size() > static_cast<std::size_t>(kMaxSkeletons) ? 1 : 0;
    // Without the limit, the MIP enumerates exactly the valid skeletons.
    const auto every = gtamp::solve_skeletons(g, options(kMaxT, 1000));
    std::set<Steps> returned;
    for (const auto& s : every) returned.insert(s.steps);
    EXPECT_EQ(every.size(), returned.size());
    EXPECT_EQ(returned, valid);
  }
  EXPECT_GE(with_skeletons, 10) << "the random graphs should mostly be solvable";
  EXPECT_GE(truncated, 3) << "some graphs should have more skeletons than the limit";
}

// The greedy start: whatever it returns is a valid skeleton of exactly the horizon asked
// for, and it finds one on most horizons where one exists.
TEST(SkeletonStart, GreedySkeletonsAreValidAndOfTheHorizonAskedFor) {
  constexpr int kMaxT = 3;
  int horizons_with_skeletons = 0, found = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Cmtg g = random_graph(seed);
    const auto all = enumerate(g, kMaxT);
    const auto earliest = gtamp::detail::earliest_steps(g);
    for (int T = 1; T <= kMaxT; ++T) {
      const bool exists = std::any_of(all.begin(), all.end(), [&](const Skeleton& s) { return s.time_steps() == T; });
      bool any = false;
      for (int attempt = 0; attempt < 16; ++attempt) {
        const auto steps = gtamp::detail::greedy_skeleton_steps(g, earliest, T, seed, attempt);
        if (steps.empty()) continue;
        ASSERT_EQ(steps.size(), g.actions.size());
        Skeleton s;
        s.steps.assign(static_cast<std::size_t>(T), {});
        for (std::size_t a = 0; a < steps.size(); ++a) {
          ASSERT_GE(steps[a], 0);
          ASSERT_LE(steps[a], T);
          if (steps[a] > 0) s.steps[static_cast<std::size_t>(steps[a] - 1)].push_back(static_cast<int>(a));
        }
        EXPECT_EQ(gtamp::check_skeleton(g, s), "") << "T = " << T << ", attempt " << attempt;
        any = true;
      }
      EXPECT_TRUE(exists || !any) << "a skeleton of " << T << " steps where none exists";
      horizons_with_skeletons += exists ? 1 : 0;
      found += any ? 1 : 0;
    }
  }
  EXPECT_GE(horizons_with_skeletons, 20);
  EXPECT_GE(found * 10, horizons_with_skeletons * 7) << found << " of " << horizons_with_skeletons;
}

}  // namespace
