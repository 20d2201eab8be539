// CBTAMP navigation: map reading, roadmap, task planner, collision loop, validator, PDDL.
#include <gtest/gtest.h>

#include <chrono>

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/navigation/pddl.hpp"
#include "gtamp/navigation/planner.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/validator.hpp"
#include "planner_detail.hpp"

namespace nav = gtamp::nav;

namespace {

// The authors' maps, copied into examples/navigation/authors; GTAMP_CBTAMP_MAPS overrides the folder.
const std::string kMaps = [] {
  const char* env = std::getenv("GTAMP_CBTAMP_MAPS");
  return std::string(env ? env : GTAMP_SOURCE_DIR "/examples/navigation/authors") + "/";
}();
#define NEED_AUTHORS_MAPS() \
  ASSERT_TRUE(std::filesystem::exists(kMaps + "Sample.yaml")) << "no authors' maps in " << kMaps

// A hand-built map: two open rooms joined by a corridor of `width` m and `length` m.
std::string corridor_map(double width, double length, const std::string& robots, const std::string& goals) {
  const double h = width / 2, x = length / 2;
  char env[1024];
  std::snprintf(env, sizeof env,
                "environment:\n  num_of_samples: 500\n  bounds: %.2f, -3, %.2f, 3\n  obstacles:\n"
                "    low:\n      corners: [[%.2f, -3], [%.2f, %.2f], [%.2f, %.2f], [%.2f, -3]]\n"
                "    high:\n      corners: [[%.2f, %.2f], [%.2f, 3], [%.2f, 3], [%.2f, %.2f]]\n",
                -x - 4, x + 4, -x, -x, -h, x, -h, x, -x, h, -x, x, x, h);
  return "robots:\n  robot:\n" + robots + "goals:\n  goal:\n" + goals + env;
}

std::string robot(const std::string& name, double x, double y, const std::string& services, double c0, double c1) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "    %s:\n      state: [%.2f, %.2f, 90, 0, 0]\n      robot_radius: 0.3\n      service: %s\n"
                "      action_cost: [%.1f, %.1f]\n      ctr_parameter: [1.0, 0, 90, 2.5, 90]\n",
                name.c_str(), x, y, services.c_str(), c0, c1);
  return buf;
}

std::string goal(const std::string& name, double x, double y, const std::string& services,
                 const std::string& extra = "") {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "    %s:\n      corners: [[%.2f, %.2f], [%.2f, %.2f], [%.2f, %.2f], [%.2f, %.2f], [%.2f, %.2f]]\n"
                "      service: %s\n",
                name.c_str(), x - 0.5, y - 0.5, x - 0.5, y + 0.5, x + 0.5, y + 0.5, x + 0.5, y - 0.5, x - 0.5, y - 0.5,
                services.c_str());
  return buf + extra;
}

std::string open_map(const std::string& robots, const std::string& goals) {
  return "robots:\n  robot:\n" + robots + "goals:\n  goal:\n" + goals +
         "environment:\n  num_of_samples: 600\n  bounds: 0, 0, 10, 4\n";
}

nav::NavigationResult plan(const gtamp::proto::NavigationProblem& p, std::uint64_t seed = 1) {
  nav::NavigationOptions o;
  o.seed = seed;
  return nav::plan_navigation(p, o);
}

/// Three roadmaps, with lanes (`max_lanes` 2) or without (0): the lane tests compare the two
/// on the same draws. With the default twelve, the best run without lanes comes within half a
/// second of the laned one on Scenario IV.
nav::NavigationResult plan_on_three_roadmaps(const gtamp::proto::NavigationProblem& p, std::uint64_t seed,
                                             int max_lanes) {
  nav::NavigationOptions o;
  o.seed = seed;
  o.min_roadmaps = 3;
  o.max_lanes = max_lanes;
  return nav::plan_navigation(p, o);
}

}  // namespace

TEST(NavigationYaml, ReadsTheAuthorsMaps) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Sample.yaml", 1);
  ASSERT_EQ(p.robots_size(), 2);
  EXPECT_EQ(p.robots(0).name(), "robot0000");
  EXPECT_DOUBLE_EQ(p.robots(0).start().x(), -2.0);
  EXPECT_DOUBLE_EQ(p.robots(0).radius(), 0.3);
  EXPECT_EQ(p.robots(0).services(0), "bolt");
  EXPECT_DOUBLE_EQ(p.robots(0).action_costs(1), 50);
  EXPECT_DOUBLE_EQ(nav::service_cost(p.robots(1), "weld"), 5);
  ASSERT_EQ(p.goals_size(), 2);
  EXPECT_EQ(p.goals(0).services_size(), 2);
  EXPECT_EQ(p.environment().obstacles_size(), 4);
  EXPECT_EQ(p.environment().num_samples(), 600);
  const auto o = nav::load_map_yaml(kMaps + "Scenario2_Order.yaml", 1);
  ASSERT_EQ(o.goals(0).before_size(), 1);
  EXPECT_EQ(o.goals(0).before(0), "weld");
  EXPECT_EQ(o.goals(0).after(0), "bolt");
}

TEST(NavigationYaml, RandomBlockIsDrawnFromTheSeed) {
  NEED_AUTHORS_MAPS();
  const auto a = nav::load_map_yaml(kMaps + "4r_4g.yaml", 3);
  const auto b = nav::load_map_yaml(kMaps + "4r_4g.yaml", 3);
  const auto c = nav::load_map_yaml(kMaps + "4r_4g.yaml", 4);
  EXPECT_EQ(a.robots_size(), 5);
  EXPECT_EQ(a.goals_size(), 5);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_NE(a.SerializeAsString(), c.SerializeAsString());
  for (const auto& g : a.goals()) EXPECT_EQ(g.services_size(), 2);
}

TEST(NavigationYaml, ErrorsNameKeyAndLine) {
  const std::string text =
      "robots:\n  robot:\n    r0:\n      state: [0, 0, 0, 0, 0]\n      service: weld\n      action_cost: [5]\n"
      "goals:\n  goal: {}\nenvironment:\n  num_of_samples: 10\n  bounds: -1, -1, 1, 1\n";
  try {
    nav::parse_map_yaml(text, "bad.yaml", 1);
    FAIL() << "no error";
  } catch (const gtamp::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("robot_radius"), std::string::npos) << m;
    EXPECT_NE(m.find("line 4"), std::string::npos) << m;
    EXPECT_NE(m.find("bad.yaml"), std::string::npos) << m;
  }
  try {
    nav::parse_map_yaml("robots:\n  robot:\n    r0: [1, 2\n", "broken.yaml", 1);
    FAIL() << "no error";
  } catch (const gtamp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
  }
  try {
    nav::parse_map_yaml(
        "robots:\n  robot:\n    r0:\n      state: [0, 0]\n      robot_radius: 0.3\n      service: weld\n"
        "      action_cost: [five]\ngoals:\n  goal: {}\nenvironment:\n  num_of_samples: 10\n  bounds: -1, -1, 1, 1\n",
        "cost.yaml", 1);
    FAIL() << "no error";
  } catch (const gtamp::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("action_cost"), std::string::npos) << m;
    EXPECT_NE(m.find("line 7"), std::string::npos) << m;
  }
}

// Regression (found by mutating maps): a robot or goal that is not a mapping made yaml-cpp
// throw past the checks (an internal error, exit 3), a sample count of 1e12 overflowed, and a
// self-crossing goal or an absurd speed gave plans that failed validation (exit 3).
TEST(NavigationYaml, WrongShapesAndAbsurdCountsAreInputErrors) {
  const std::string env = "environment:\n  num_of_samples: 10\n  bounds: -1, -1, 1, 1\n";
  const std::string robot =
      "robots:\n  robot:\n    r0:\n      state: [0, 0]\n      robot_radius: 0.3\n      service: weld\n      "
      "action_cost: [5]\n";
  auto error_of = [](const std::string& text) -> std::string {
    try {
      nav::parse_map_yaml(text, "shape.yaml", 1);
    } catch (const gtamp::InputError& e) {
      return e.what();
    }
    return "no error";
  };
  std::string m = error_of("robots:\n  robot:\n    r0: 5\ngoals:\n  goal: {}\n" + env);
  EXPECT_NE(m.find("robots.robot.r0"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a mapping"), std::string::npos) << m;
  m = error_of(robot + "goals:\n  goal:\n    g0: [1, 2]\n" + env);
  EXPECT_NE(m.find("goals.goal.g0"), std::string::npos) << m;
  m = error_of(robot + "goals:\n  goal: {}\nenvironment:\n  num_of_samples: 1e12\n  bounds: -1, -1, 1, 1\n");
  EXPECT_NE(m.find("environment.num_of_samples"), std::string::npos) << m;
  m = error_of(robot + "goals:\n  goal: {}\nenvironment:\n  num_of_samples: 2.5\n  bounds: -1, -1, 1, 1\n");
  EXPECT_NE(m.find("whole number"), std::string::npos) << m;
  // Corners on one line: no order of them makes a polygon.
  m = error_of(
      robot +
      "goals:\n  goal:\n    g0:\n      corners: [[0, 0], [0.4, 0.4], [0.8, 0.8], [0.2, 0.2]]\n      service: weld\n" +
      env);
  EXPECT_NE(m.find("goals.goal.g0.corners"), std::string::npos) << m;
  EXPECT_NE(m.find("no order of the corners"), std::string::npos) << m;
  // Fewer costs than services (the authors' loader fails on it too).
  m = error_of(
      "robots:\n  robot:\n    r0:\n      state: [0, 0]\n      robot_radius: 0.3\n      service: weld, bolt\n"
      "      action_cost: [5]\ngoals:\n  goal: {}\n" +
      env);
  EXPECT_NE(m.find("robots.robot.r0.action_cost"), std::string::npos) << m;
  EXPECT_NE(m.find("has 1 costs for 2 services"), std::string::npos) << m;
  m = error_of(robot +
               "goals:\n  goal: {}\nenvironment:\n  num_of_samples: 10\n  bounds: -1, -1, 1, 1\n  obstacles:\n"
               "    o0:\n      shape: circle\n      corners: [[0, 0], [1, 0], [1, 1]]\n");
  EXPECT_NE(m.find("environment.obstacles.o0.shape"), std::string::npos) << m;
  // Two robots on the same start: an input error naming both, not a planner stall.
  m = error_of(robot +
               "    r1:\n      state: [0.1, 0]\n      robot_radius: 0.3\n      service: weld\n      action_cost: [5]\n"
               "goals:\n  goal: {}\n" +
               env);
  EXPECT_NE(m.find("'r0' and 'r1'"), std::string::npos) << m;
  EXPECT_NE(m.find("overlap"), std::string::npos) << m;
  // A speed of 1e12 m/s: leg times below the rounding of plan times, plans that fail validation.
  m = error_of(
      "robots:\n  robot:\n    r0:\n      state: [0, 0]\n      robot_radius: 0.3\n      service: weld\n      "
      "action_cost: [5]\n"
      "      ctr_parameter: [1e12, 0, 90, 2.5, 90]\ngoals:\n  goal: {}\n" +
      env);
  EXPECT_NE(m.find("max speed"), std::string::npos) << m;
}

namespace {
const std::string kFixtures = GTAMP_SOURCE_DIR "/tests/navigation/maps/";

bool has_warning(const nav::MapReport& report, const std::string& a, const std::string& b = "") {
  for (const auto& w : report.warnings)
    if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
  return false;
}
}  // namespace

// Regression: maps the authors' loader runs were refused (extra action costs as in their
// 4r_16t, an empty obstacle list as in Trolley, corners out of order).
TEST(NavigationYaml, ReadsWhatTheAuthorsLoaderReadsWithWarnings) {
  nav::MapReport report;
  auto p = nav::load_map_yaml(kFixtures + "extra_costs.yaml", 1, &report);
  ASSERT_EQ(p.robots(0).action_costs_size(), 2);
  EXPECT_DOUBLE_EQ(p.robots(1).action_costs(1), 1.0);
  EXPECT_TRUE(has_warning(report, "robots.robot.robot0000.action_cost", "has 4 costs for 2 services"));
  EXPECT_NE(report.drawn.find("2 goal(s)"), std::string::npos) << report.drawn;

  report = {};
  p = nav::load_map_yaml(kFixtures + "empty_obstacles.yaml", 1, &report);
  EXPECT_EQ(p.environment().obstacles_size(), 0);
  EXPECT_TRUE(has_warning(report, "environment.obstacles: line 41", "empty"));
  EXPECT_TRUE(has_warning(report, "goals.goal.goal0000.based"));
  EXPECT_TRUE(plan(p).found);

  report = {};
  p = nav::load_map_yaml(kFixtures + "unordered_corners.yaml", 1, &report);
  EXPECT_TRUE(has_warning(report, "goals.goal.goal0000.corners", "not in order"));
  EXPECT_TRUE(has_warning(report, "environment.obstacles.obstacle0000.corners", "not in order"));
  ASSERT_EQ(p.environment().obstacles_size(), 2);
  const auto& rect = p.environment().obstacles(1);  // 2 m long, turned by 90 degrees: along y
  ASSERT_EQ(rect.corners_size(), 5);
  EXPECT_NEAR(rect.corners(0).x(), -2.75, 1e-9);
  EXPECT_NEAR(rect.corners(0).y(), 1.0, 1e-9);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(nav::validate_navigation_plan(p, r.plan).valid);
}

// Regression: misspelt optional keys were silently ignored (speed fell back to 1 m/s, the
// order constraint was dropped).
TEST(NavigationYaml, MisspeltKeysWarnWithTheNearestKnownOne) {
  nav::MapReport report;
  const auto p = nav::load_map_yaml(kFixtures + "misspelt_keys.yaml", 1, &report);
  EXPECT_TRUE(has_warning(report, "robots.robot.robot0000.ctr_paramter", "did you mean 'ctr_parameter'"));
  EXPECT_TRUE(has_warning(report, "goals.goal.goal0000.service_typ", "did you mean 'service_type'"));
  EXPECT_TRUE(has_warning(report, "goals.goal.goal0000.oder", "did you mean 'order'"));
  EXPECT_TRUE(has_warning(report, "line 10"));
  EXPECT_EQ(report.warnings.size(), 3u);
  report = {};
  nav::load_map_yaml(kMaps + "Sample.yaml", 1, &report);
  EXPECT_TRUE(report.warnings.empty()) << report.warnings[0];
}

// Regression: the random: block drew self-crossing obstacles (an angular gap of more than half
// a turn) and then refused them naming a key that is not in the file.
TEST(NavigationYaml, RandomObstaclesNeverCrossThemselves) {
  const std::string map =
      "random:\n  bounds: -5, -5, 5, 5\n  number_of_samples: 300\n  max_num_goals: 3\n  max_num_obstacles: 8\n"
      "  max_polygon: 7\n  diameter: 1.0\nrobots:\n  robot:\n"
      "    a:\n      robot_radius: 0.3\n      service: weld\n      action_cost: [5]\n"
      "    b:\n      robot_radius: 0.3\n      service: weld\n      action_cost: [5]\n";
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    nav::MapReport report;
    const auto p = nav::parse_map_yaml(map, "random.yaml", seed, &report);  // throws on a crossing polygon
    EXPECT_GT(p.environment().obstacles_size(), 0) << seed;
    EXPECT_NE(report.drawn.find("obstacle(s)"), std::string::npos);
  }
}

// Regression: the roadmap's sampling ignored the deadline; a map asking for more samples
// than fit at the sampling distance drew for hours.
TEST(NavigationRoadmap, ASaturatedRoadmapStopsAtTheDeadlineWithAMessage) {
  auto p = nav::parse_map_yaml(
      "robots:\n  robot:\n    r0:\n      state: [-3, -3]\n      robot_radius: 0.3\n      service: weld\n      "
      "action_cost: [5]\n"
      "goals:\n  goal:\n    g0:\n      corners: [[2, 2], [2, 3], [3, 3], [3, 2], [2, 2]]\n      service: weld\n"
      "environment:\n  num_of_samples: 500000\n  bounds: -5, -5, 5, 5\n",
      "saturated.yaml", 1);
  nav::NavigationOptions o;
  o.deadline = gtamp::Deadline::in(1.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = nav::plan_navigation(p, o);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, gtamp::proto::NO_PLAN_TIME_BUDGET) << r.message;
  EXPECT_NE(r.message.find("while building the roadmap"), std::string::npos) << r.message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

namespace {
// Two rooms with a wall between them that nothing can pass.
std::string closed_rooms_map(const std::string& robots, const std::string& goals) {
  return "robots:\n  robot:\n" + robots + "goals:\n  goal:\n" + goals +
         "environment:\n  num_of_samples: 400\n  bounds: 0, 0, 10, 4\n  obstacles:\n"
         "    wall:\n      corners: [[4.9, -0.1], [5.1, -0.1], [5.1, 4.1], [4.9, 4.1]]\n";
}
}  // namespace

// Regression: a goal closed off from every robot able to do it took 24-57 s of resampling to
// fail, without naming it.
TEST(NavigationRoadmap, AGoalClosedOffFromItsRobotsIsReportedAtOnceByName) {
  const auto p =
      nav::parse_map_yaml(closed_rooms_map(robot("a", 1, 2, "weld, bolt", 5, 5) + robot("b", 3, 2, "bolt, weld", 5, 5),
                                           goal("g_left", 2, 1, "weld") + goal("g_right", 8, 2, "bolt")),
                          "closed.yaml", 1);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = plan(p);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, gtamp::proto::NO_PLAN_GOAL_CUT_OFF);
  EXPECT_LT(seconds, 1.0);
  EXPECT_NE(r.message.find("goal 'g_right'"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("'a', 'b'"), std::string::npos) << r.message;
}

// Regression: closed rooms that each hold a robot with the skills for their goals were
// refused (the roadmap had to join every start and goal).
TEST(NavigationRoadmap, ClosedRoomsThatServeTheirOwnGoalsPlan) {
  const auto p = nav::parse_map_yaml(
      closed_rooms_map(robot("a", 1, 2, "weld, paint", 5, 5) + robot("b", 9, 2, "bolt, paint", 5, 5),
                       goal("g_left", 3, 2, "weld") + goal("g_right", 7, 2, "bolt")),
      "rooms.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
  ASSERT_EQ(r.plan.tasks_size(), 2);
}

TEST(NavigationRoadmap, ConnectsStartsAndGoalsAndSamplesThePassage) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Scenario3_Passage.yaml", 1);
  nav::NavigationOptions o;
  auto s = nav::detail::make_setup(p, o);
  ASSERT_TRUE(nav::detail::build_roadmap(s, o));
  std::vector<char> all(s.roadmap.nodes.size(), 1);
  const auto d = nav::detail::dijkstra_all(s.roadmap, s.anchor_nodes[0], all, nullptr);
  for (int a : s.anchor_nodes) EXPECT_LT(d[a], nav::detail::kInf);
  int in_passage = 0;
  for (const auto& q : s.roadmap.nodes) {
    in_passage += std::abs(q.y) < 0.25 && std::abs(q.x) < 6.5;
    EXPECT_TRUE(s.world.point_ok(q, 0.3));
  }
  EXPECT_GT(in_passage, 5);
  for (int u = 0; u < static_cast<int>(s.roadmap.adj.size()); ++u)
    for (const auto& [v, w] : s.roadmap.adj[u])
      EXPECT_TRUE(s.world.segment_ok(s.roadmap.nodes[u], s.roadmap.nodes[v], 0.3));
}

// Regression (found by mutating maps): a goal reaching far outside the map had its grid of
// work points outside the map but for its bottom edge; the point taken lay on the edge, and
// the validator, interpolating the trajectory, found the robot just outside the goal.
TEST(NavigationTasks, AGoalReachingOutOfTheMapGetsAWorkPointInsideBoth) {
  const std::string tall =
      "    gt:\n      corners: [[6.5, 1], [6.5, 0], [7.5, 0], [7.5, 1], [6.5, 1000000000]]\n      service: bolt\n";
  const auto p =
      nav::parse_map_yaml(open_map(robot("w", 1, 2, "weld, bolt", 5, 5) + robot("b", 9, 2, "bolt, weld", 5, 5),
                                   goal("gw", 3, 2, "weld") + tall),
                          "tall.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations.front());
}

TEST(NavigationTasks, OptimalOnTinyProblem) {
  // Weld robot near the weld goal, bolt robot near the bolt goal: each does its own, 2 m + 5 s.
  const auto p =
      nav::parse_map_yaml(open_map(robot("w", 1, 2, "weld, bolt", 5, 50) + robot("b", 9, 2, "bolt, weld", 5, 50),
                                   goal("gw", 3, 2, "weld") + goal("gb", 7, 2, "bolt")),
                          "tiny.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_GE(r.plan.makespan(), 7.0 - 1e-6);
  EXPECT_LE(r.plan.makespan(), 7.3);
  for (const auto& t : r.plan.tasks()) EXPECT_EQ(t.robots(0), t.service() == "weld" ? "w" : "b");
  EXPECT_TRUE(nav::validate_navigation_plan(p, r.plan).valid);
}

TEST(NavigationTasks, OrderingAndWorkstationAndSkills) {
  // One goal needs weld then bolt: the weld robot welds (2 m + 5 s), the bolt robot comes 6 m
  // and must wait for the weld to end and for the welder to step aside from the exclusive goal
  // waypoint (to its parking waypoint, about 1-2.4 m): 12 s plus that move; one robot doing
  // both would take 57 s.
  const auto p =
      nav::parse_map_yaml(open_map(robot("w", 1, 2, "weld, bolt", 5, 50) + robot("b", 9, 2, "bolt, weld", 5, 50),
                                   goal("g", 3, 2, "weld, bolt", "      order: [weld-bolt]\n")),
                          "order.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_GE(r.plan.makespan(), 12.0 - 1e-6);
  EXPECT_LE(r.plan.makespan(), 14.6);
  ASSERT_EQ(r.plan.tasks_size(), 2);
  const auto& weld = r.plan.tasks(0).service() == "weld" ? r.plan.tasks(0) : r.plan.tasks(1);
  const auto& bolt = r.plan.tasks(0).service() == "weld" ? r.plan.tasks(1) : r.plan.tasks(0);
  EXPECT_EQ(weld.robots(0), "w");
  EXPECT_EQ(bolt.robots(0), "b");
  EXPECT_GE(bolt.start(), weld.start() + weld.duration() - 1e-9);
  EXPECT_TRUE(nav::validate_navigation_plan(p, r.plan).valid);
}

TEST(NavigationTasks, DoubleTaskUsesTwoRobotsForTheMeanDuration) {
  const auto p =
      nav::parse_map_yaml(open_map(robot("a", 1, 2, "lift, weld", 4, 9) + robot("b", 9, 2, "lift, weld", 8, 9),
                                   goal("g", 5, 2, "lift", "      service_type: double_task\n")),
                          "double.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  ASSERT_EQ(r.plan.tasks_size(), 1);
  EXPECT_EQ(r.plan.tasks(0).robots_size(), 2);
  EXPECT_NEAR(r.plan.tasks(0).duration(), 6.0, 1e-9);
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
}

TEST(NavigationLoop, HeadOnConflictInCorridorIsFoundAndResolved) {
  // Two robots swap rooms through a corridor too narrow to pass (1 m, radius 0.3).
  const auto p = nav::parse_map_yaml(
      corridor_map(1.0, 6.0,
                   robot("left", -5.5, 0, "bolt, weld", 5, 100) + robot("right", 5.5, 0, "weld, bolt", 5, 100),
                   goal("gr", 6, 2, "bolt") + goal("gl", -6, 2, "weld")),
      "corridor.yaml", 1);
  int first_conflicts = -1, calls = 0;
  nav::NavigationOptions o;
  o.progress = [&](const std::string&, int it, double, int conflicts) {
    if (it == 1 && first_conflicts < 0) first_conflicts = conflicts;
    ++calls;
  };
  const auto r = nav::plan_navigation(p, o);
  EXPECT_GT(first_conflicts, 0) << "the first plan should have the head-on conflict";
  ASSERT_TRUE(r.found) << r.message;
  bool narrow = false;
  for (const auto& reg : r.plan.regions()) narrow = narrow || reg.narrow();
  EXPECT_TRUE(narrow);
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
  // Resolved: the corridor (x in [-3, 3], y in [-0.5, 0.5]) is one token, so the robots are
  // never inside it at the same time.
  auto in_corridor = [](nav::detail::Vec2 q) { return std::abs(q.x) < 3 && std::abs(q.y) < 0.5; };
  double both_inside = -1;
  for (double t = 0; t <= r.plan.makespan() && both_inside < 0; t += 0.01)
    if (in_corridor(nav::detail::position_at(r.plan.trajectories(0), t)) &&
        in_corridor(nav::detail::position_at(r.plan.trajectories(1), t)))
      both_inside = t;
  EXPECT_LT(both_inside, 0) << "both robots in the corridor at t = " << both_inside;
  EXPECT_GT(calls, 1);
  // The conflict itself: in the first plan (no collision regions yet) the detector reports the
  // two robots meeting inside the corridor.
  auto s = nav::detail::make_setup(p, o);
  ASSERT_TRUE(nav::detail::build_roadmap(s, o));
  const auto abs = nav::detail::finish_abstraction(s, nav::detail::build_abstraction(s, {}));
  const nav::detail::Simulator sim{s, abs, false};
  const auto first = nav::detail::build_motion(sim, nav::detail::solve_tasks(sim, o.task_node_limit, o.deadline));
  const auto conflicts = nav::detail::detect_conflicts(p, first.plan, o.safety_margin);
  ASSERT_EQ(static_cast<int>(conflicts.size()), first_conflicts) << "not the loop's first plan";
  bool meet = false;
  for (const auto& c : conflicts)
    meet = meet || (in_corridor(nav::detail::position_at(first.plan.trajectories(c.a), c.t_min)) &&
                    in_corridor(nav::detail::position_at(first.plan.trajectories(c.b), c.t_min)));
  EXPECT_TRUE(meet);
}

TEST(NavigationValidator, RejectsBrokenPlans) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Sample.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  ASSERT_TRUE(nav::validate_navigation_plan(p, r.plan).valid);
  auto has = [](const nav::NavValidation& v, const std::string& what) {
    for (const auto& m : v.violations)
      if (m.find(what) != std::string::npos) return true;
    return false;
  };
  {  // robots too close: put robot 1 onto robot 0's start at the start
    auto broken = r.plan;
    auto* pt = broken.mutable_trajectories(1)->mutable_points(0);
    pt->set_x(p.robots(0).start().x() + 0.3);
    pt->set_y(p.robots(0).start().y());
    EXPECT_TRUE(has(nav::validate_navigation_plan(p, broken), "closer than"));
  }
  {  // wrong service: a robot without 'paint'
    auto broken = r.plan;
    broken.mutable_tasks(0)->set_robots(0, "robot0000");
    broken.mutable_tasks(1)->set_robots(0, "robot0000");
    auto q = p;
    q.mutable_robots(0)->set_services(0, "paint");
    q.mutable_robots(0)->set_services(1, "paint2");
    EXPECT_TRUE(has(nav::validate_navigation_plan(q, broken), "does not offer"));
  }
  {  // two tasks at one workstation at once
    auto broken = r.plan;
    const std::string g = broken.tasks(0).goal();
    for (auto& t : *broken.mutable_tasks())
      if (t.goal() == g) t.set_start(broken.tasks(0).start());
    EXPECT_TRUE(has(nav::validate_navigation_plan(p, broken), "at once"));
  }
  {  // wrong duration
    auto broken = r.plan;
    broken.mutable_tasks(0)->set_duration(broken.tasks(0).duration() + 1);
    EXPECT_TRUE(has(nav::validate_navigation_plan(p, broken), "costed"));
  }
  {  // through an obstacle: straight to the other room
    auto broken = r.plan;
    auto* tr = broken.mutable_trajectories(0);
    tr->mutable_points(1)->set_x(2.0);
    tr->mutable_points(1)->set_y(-4.0);
    tr->mutable_points(1)->set_t(tr->points(0).t() + 100);
    EXPECT_TRUE(has(nav::validate_navigation_plan(p, broken), "obstacle"));
  }
  {  // a service left undone
    auto broken = r.plan;
    broken.mutable_tasks()->RemoveLast();
    EXPECT_TRUE(has(nav::validate_navigation_plan(p, broken), "not done"));
  }
}

TEST(NavigationPddl, DomainProblemAndPlanRoundTrip) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Sample.yaml", 2);
  const auto r = plan(p, 2);
  ASSERT_TRUE(r.found) << r.message;
  for (bool late : {false, true}) {
    const auto d = nav::pddl_domain(late);
    EXPECT_NE(d.find("entry_to_col_navigate"), std::string::npos);
    EXPECT_NE(d.find(late ? "(at end (token ?c))" : "(at start (token ?c))"), std::string::npos);
  }
  const auto prob = nav::pddl_problem(p, r.plan.abstraction());
  EXPECT_NE(prob.find("(:goal (and"), std::string::npos);
  EXPECT_NE(prob.find("(finish goal0000 weld)"), std::string::npos);
  EXPECT_NE(prob.find("(at robot0000 "), std::string::npos);
  // The planner's own listing is a plan in the same syntax: importing it gives a valid plan.
  const auto imported = nav::import_optic_plan(p, r.plan, r.plan.listing(), "listing");
  const auto v = nav::validate_navigation_plan(p, imported, 5e-3);  // times printed to 1 ms
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
  EXPECT_NEAR(imported.makespan(), r.plan.makespan(), 2e-2);
  EXPECT_THROW(nav::import_optic_plan(p, r.plan, "0.000: (normal_navigate robot0000 nowhere wp1) [1.0]\n", "x"),
               gtamp::InputError);
}

namespace {
std::string import_error(const gtamp::proto::NavigationProblem& p, const gtamp::proto::NavigationPlan& reference,
                         const std::string& text) {
  try {
    nav::import_optic_plan(p, reference, text, "optic.plan");
  } catch (const gtamp::InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

// Regression: a move out of a region onto a start or goal waypoint that is a gate's entry was
// listed as a five-argument normal_navigate, which the domain has not, and import-plan took it.
TEST(NavigationPddl, ListingsUseOnlyTheActionsOfTheDomain) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Scenario1_High.yaml", 1);
  for (std::uint64_t seed : {1, 2, 4, 6}) {
    const auto r = plan(p, seed);
    ASSERT_TRUE(r.found) << r.message;
    for (const auto& a : r.plan.actions())
      if (a.name() == "normal_navigate" || a.name() == "col_navigate") {
        EXPECT_EQ(a.args_size(), 3) << seed;
      }
    std::string m = import_error(p, r.plan, r.plan.listing());
    EXPECT_EQ(m, "no error") << "seed " << seed;
    const auto imported = nav::import_optic_plan(p, r.plan, r.plan.listing(), "listing");
    EXPECT_TRUE(nav::validate_navigation_plan(p, imported, 5e-3).valid) << seed;
  }
  const auto r = plan(p, 1);
  const auto& gate = r.plan.abstraction().gates(0);
  const std::string g = "e0 c" + std::to_string(gate.region());
  std::string m = import_error(
      p, r.plan,
      "; header\n0.000: (normal_navigate robot0000 " + gate.col() + " " + gate.entry() + " " + g + ") [1.0]\n");
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  EXPECT_NE(m.find("normal_navigate takes 3 arguments"), std::string::npos) << m;
  m = import_error(p, r.plan, "0.000: (fly robot0000 wp0 wp1) [1.0]\n");
  EXPECT_NE(m.find("not an action of the domain"), std::string::npos) << m;
  m = import_error(
      p, r.plan, "0.000: (col_to_entry_navigate robot0000 " + gate.entry() + " " + gate.col() + " " + g + ") [1.0]\n");
  EXPECT_NE(m.find("is not a col_way"), std::string::npos) << m;
  m = import_error(p, r.plan,
                   "0.000: (do_task_single robot0000 " + r.plan.abstraction().robot_at().at("robot0000") + " " +
                       p.goals(0).name() + " " + p.goals(0).services(0) + ") [1.0]\n");
  EXPECT_NE(m.find("located"), std::string::npos) << m;
}

// Regression: names starting with a digit (the map '6r') were written into the PDDL problem
// as they are, which VAL rejects ("Illegal symbol").
TEST(NavigationPddl, EveryNameIsALegalSymbolAndMapsBackOnImport) {
  const std::string map = "robots:\n  robot:\n" + robot("1a", 1, 2, "weld, bolt", 5, 20) +
                          robot("wp0", 9, 2, "bolt, weld", 5, 20) + robot("r 2", 5, 3, "weld, bolt", 9, 9) +
                          "goals:\n  goal:\n" + goal("c0", 3, 1, "weld") + goal("8.g", 7, 1, "bolt") +
                          "environment:\n  num_of_samples: 600\n  bounds: 0, 0, 10, 4\n";
  const auto p = nav::parse_map_yaml(map, "6r.yaml", 1);
  const auto r = plan(p);
  ASSERT_TRUE(r.found) << r.message;
  const auto text = nav::pddl_problem(p, r.plan.abstraction());
  EXPECT_NE(text.find("(define (problem p_6r)"), std::string::npos) << text.substr(0, 200);
  const nav::PddlSymbols sym(p, r.plan.abstraction());
  std::set<std::string> seen;
  for (const std::string name : {"1a", "wp0", "r 2"}) seen.insert(sym.robot(name));
  for (const std::string name : {"c0", "8.g"}) seen.insert(sym.goal(name));
  EXPECT_EQ(seen.size(), 5u);
  for (const auto& s : seen) {
    EXPECT_TRUE(nav::legal_pddl_symbol(s)) << s;
    EXPECT_NE(s, "wp0");
    EXPECT_NE(s, "c0");
    EXPECT_NE(text.find(" " + s + " "), std::string::npos) << s;
  }
  // Objects and facts: every word of the problem outside comments is a legal symbol or a number.
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(';') != std::string::npos) line = line.substr(0, line.find(';'));
    for (char& c : line)
      if (c == '(' || c == ')') c = ' ';
    std::istringstream words(line);
    for (std::string w; words >> w;)
      EXPECT_TRUE(nav::legal_pddl_symbol(w) || w == "-" || w == "=" || w[0] == ':' || std::isdigit(w[0])) << w;
  }
  // A listing written in the symbols (upper case, as some planners print) imports to the names.
  std::string upper = r.plan.listing();
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto imported = nav::import_optic_plan(p, r.plan, upper, "optic.plan");
  for (const auto& t : imported.tasks()) {
    EXPECT_TRUE(t.goal() == "c0" || t.goal() == "8.g") << t.goal();
    EXPECT_TRUE(t.robots(0) == "1a" || t.robots(0) == "wp0" || t.robots(0) == "r 2") << t.robots(0);
  }
  const auto v = nav::validate_navigation_plan(p, imported, 5e-3);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
}

class AuthorsMap : public ::testing::TestWithParam<std::string> {};

TEST_P(AuthorsMap, PlansConflictFreeAndValidates) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + GetParam(), 1);
  const auto r = plan(p, 1);
  ASSERT_TRUE(r.found) << r.message;
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
}

INSTANTIATE_TEST_SUITE_P(Maps, AuthorsMap,
                         ::testing::Values("Sample.yaml", "Scenario1_High.yaml", "Scenario1_Low.yaml",
                                           "Scenario2_Order.yaml", "Scenario3_Passage.yaml", "4r_4g.yaml"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param.substr(0, p.param.find('.'));
                         });

namespace {
// Tasks by a robot slower at them than the fastest one offering the service, and robot passes
// across x = 0 (the wall between the rooms of the scenario maps) with the y of each pass.
void behaviour(const gtamp::proto::NavigationProblem& p, const gtamp::proto::NavigationPlan& plan, int* unskilled,
               std::vector<std::pair<double, double>>* passes) {
  *unskilled = 0;
  for (const auto& t : plan.tasks()) {
    double best = 1e300, mine = 0;
    for (const auto& r : p.robots()) {
      const double c = nav::service_cost(r, t.service());
      if (c >= 0) best = std::min(best, c);
      if (r.name() == t.robots(0)) mine = c;
    }
    *unskilled += mine > best + 1e-9;
  }
  for (const auto& tr : plan.trajectories())
    for (int i = 1; i < tr.points_size(); ++i)
      if ((tr.points(i - 1).x() < 0) != (tr.points(i).x() < 0))
        passes->emplace_back(tr.points(i).t(), tr.points(i).y());
}
}  // namespace

TEST(NavigationScenarios, BehaviourThePaperPredicts) {
  auto run = [](const std::string& name, int* unskilled, std::vector<std::pair<double, double>>* passes) {
    const auto p = nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/" + name, 1);
    const auto r = plan(p, 1);
    EXPECT_TRUE(r.found) << name << ": " << r.message;
    EXPECT_TRUE(nav::validate_navigation_plan(p, r.plan).valid) << name;
    behaviour(p, r.plan, unskilled, passes);
  };
  int u = 0;
  std::vector<std::pair<double, double>> passes;
  run("scenario1_short_cheap.yaml", &u, &passes);  // I: both tasks in the own room
  EXPECT_EQ(u, 2);
  EXPECT_TRUE(passes.empty());
  passes.clear();
  run("scenario2_short_costly.yaml", &u, &passes);  // II: specialists cross
  EXPECT_EQ(u, 0);
  EXPECT_EQ(passes.size(), 2u);
  passes.clear();
  run("scenario5_two_passages.yaml", &u, &passes);  // V: simultaneous crossings use both passages
  EXPECT_EQ(u, 0);
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_LT(passes[0].second * passes[1].second, 0) << "both robots used the same passage";
}

TEST(NavigationPlanner, CancelTokenStopsTheRun) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "4r_4g.yaml", 1);
  gtamp::CancelToken token;
  token.cancel();
  nav::NavigationOptions o;
  o.deadline = gtamp::Deadline::never(token);
  const auto r = nav::plan_navigation(p, o);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, gtamp::proto::NO_PLAN_CANCELLED) << r.message;
  EXPECT_LT(r.timings.total, 1.0);
}

// Regression: one roadmap draw left Scenario1_High seed 4 at a makespan of 59.1 s, both robots
// doing the work they are slow at, against 24.0 s on the other seeds.
TEST(NavigationPlanner, SeveralRoadmapsKeepTheSkilledRobotsAtTheirWork) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Scenario1_High.yaml", 4);
  const auto r = plan(p, 4);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_LT(r.plan.makespan(), 1.15 * 24.0);
  for (const auto& t : r.plan.tasks()) {
    double fastest = 1e300, mine = 0;
    for (const auto& robot : p.robots()) {
      const double c = nav::service_cost(robot, t.service());
      if (c >= 0) fastest = std::min(fastest, c);
      if (robot.name() == t.robots(0)) mine = c;
    }
    EXPECT_LE(mine, fastest) << t.goal() << " " << t.service() << " by " << t.robots(0);
  }
}

TEST(NavigationPlanner, SameSeedSamePlan) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "Sample.yaml", 5);
  const auto a = plan(p, 5), b = plan(p, 5);
  ASSERT_TRUE(a.found && b.found);
  EXPECT_EQ(a.plan.listing(), b.plan.listing());
}

// The roadmaps of one run are planned on several threads and merged in the order of their
// seeds: one thread or three, the same plan.
TEST(NavigationPlanner, RoadmapsOnSeveralThreadsGiveTheSamePlanAsOne) {
  NEED_AUTHORS_MAPS();
  const auto p = nav::load_map_yaml(kMaps + "4r_4g.yaml", 2);
  nav::NavigationOptions o;
  o.seed = 2;
  o.min_roadmaps = 5;
  o.threads = 1;
  const auto one = nav::plan_navigation(p, o);
  o.threads = 3;
  const auto three = nav::plan_navigation(p, o);
  ASSERT_TRUE(one.found && three.found) << one.message << three.message;
  EXPECT_EQ(one.plan.listing(), three.plan.listing());
  EXPECT_DOUBLE_EQ(one.plan.makespan(), three.plan.makespan());
  EXPECT_EQ(one.iterations, three.iterations);
}

// Region sets searched best first: the first dive is the paper's loop, so the plan is never
// worse than with one child per set. On scalability_4 (two robots through a one-robot door,
// where early regions around the crowded starts can double the makespan), one roadmap, seed 3
// goes from 42.0 s to 27.0 s with three children per set; seed 6 is already at its best. The
// same seed gives the same plan. (One roadmap each: the sanitizer build runs this too.)
TEST(NavigationPlanner, BranchingOverRegionSetsIsNeverWorseThanThePapersLoop) {
  const auto p = nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scalability_4.yaml", 1);
  for (const std::uint64_t seed : {3, 6}) {
    nav::NavigationOptions o;
    o.seed = seed;
    o.min_roadmaps = 1;
    const auto loop = nav::plan_navigation(p, o);
    o.region_branching = 3;
    const auto branched = nav::plan_navigation(p, o);
    ASSERT_TRUE(loop.found && branched.found) << loop.message << branched.message;
    EXPECT_TRUE(nav::validate_navigation_plan(p, branched.plan).valid) << "seed " << seed;
    EXPECT_LE(branched.plan.makespan(), loop.plan.makespan() + 1e-9) << "seed " << seed;
    if (seed == 3) {
      EXPECT_LT(branched.plan.makespan(), 0.8 * loop.plan.makespan());
      EXPECT_GT(branched.iterations, loop.iterations);
      EXPECT_EQ(nav::plan_navigation(p, o).plan.listing(), branched.plan.listing());
    }
  }
}

namespace {
/// Plans seeds 1-10 of `p` on one roadmap each, with `features` off and on (the other options
/// as in `base`); every plan with them must validate and be no longer. Returns how many are shorter.
int shorter_with(const gtamp::proto::NavigationProblem& p,
                 std::initializer_list<bool nav::NavigationOptions::*> features, nav::NavigationOptions base) {
  int shorter = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    nav::NavigationOptions o = base;
    o.seed = seed;
    o.min_roadmaps = 1;
    for (auto feature : features) o.*feature = false;
    const auto without = nav::plan_navigation(p, o);
    for (auto feature : features) o.*feature = true;
    const auto with = nav::plan_navigation(p, o);
    EXPECT_TRUE(without.found && with.found) << without.message << with.message;
    if (!without.found || !with.found) continue;
    const auto v = nav::validate_navigation_plan(p, with.plan);
    EXPECT_TRUE(v.valid) << "seed " << seed << ": " << (v.violations.empty() ? "" : v.violations[0]);
    EXPECT_LE(with.plan.makespan(), without.plan.makespan() + 1e-9) << "seed " << seed;
    shorter += with.plan.makespan() < without.plan.makespan() - 1e-6;
  }
  return shorter;
}
}  // namespace

// A region made early in the loop can be needless once later ones keep the robots apart;
// leaving it out shortens the plan. On the same roadmap the plan is never longer for it. On
// one roadmap of scalability_3, seeds 1-10, 5 plans are shorter (seed 3: 43.1 -> 42.0 s).
TEST(NavigationPlanner, LeavingOutNeedlessRegionsNeverLengthensAPlan) {
  const auto p = nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scalability_3.yaml", 1);
  nav::NavigationOptions base;
  base.cut_corners = false;
  EXPECT_GE(shorter_with(p, {&nav::NavigationOptions::leave_out_regions}, base), 3);
}

// The conflict-free plan planned once more on legs with their corners cut (any-angle paths
// wherever obstacles and regions allow) is kept only when it is still conflict-free and
// shorter. On one roadmap of Sample, seeds 1-10 (short crossings off): 9 plans shorter (by
// 0.22-0.81 s), none longer.
TEST(NavigationPlanner, CuttingCornersNeverLengthensAPlan) {
  NEED_AUTHORS_MAPS();
  nav::NavigationOptions base;
  base.short_crossings = false;
  EXPECT_GE(shorter_with(nav::load_map_yaml(kMaps + "Sample.yaml", 1), {&nav::NavigationOptions::cut_corners}, base),
            3);
}

// Gates where a region's crossing is shortest and holding waypoints near their entries, tried
// on the conflict-free plan's regions: kept only when still conflict-free and shorter. On one
// roadmap of Sample, seeds 1-10 (corners not cut): 6 plans shorter (by 0.73-6.7 s), none longer.
TEST(NavigationPlanner, ShortCrossingsNeverLengthenAPlan) {
  NEED_AUTHORS_MAPS();
  nav::NavigationOptions base;
  base.cut_corners = false;
  const auto p = nav::load_map_yaml(kMaps + "Sample.yaml", 1);
  EXPECT_GE(shorter_with(p, {&nav::NavigationOptions::short_crossings}, base), 3);
  // Both finishing styles on against both off.
  EXPECT_GE(shorter_with(p, {&nav::NavigationOptions::short_crossings, &nav::NavigationOptions::cut_corners}, {}), 3);
}

// Cut legs are any-angle paths over the roadmap's nodes: never longer than the roadmap's
// shortest path between the same waypoints, every segment clear of the obstacles, and
// straight between waypoints that see each other across an open room.
TEST(NavigationAbstraction, CutLegsAreAnyAnglePathsClearOfTheObstacles) {
  namespace d = nav::detail;
  const auto p = nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scalability_3.yaml", 1);
  nav::NavigationOptions o;
  d::Setup s = d::make_setup(p, o);
  ASSERT_TRUE(d::build_roadmap(s, o));
  const d::Abstraction plain = d::build_abstraction(s, {});
  const d::Abstraction cut = d::build_abstraction(s, {}, {true, false});
  ASSERT_EQ(plain.wps.size(), cut.wps.size());
  int legs = 0, visible = 0, straight = 0;
  for (std::size_t i = 0; i < cut.wps.size(); ++i)
    for (const auto& leg : cut.legs[i]) {
      const d::Leg* before = plain.leg(static_cast<int>(i), leg.to);
      ASSERT_NE(before, nullptr);
      EXPECT_LE(leg.length, before->length + 1e-9);
      for (std::size_t k = 1; k < leg.path.size(); ++k)
        EXPECT_TRUE(s.world.segment_ok(s.roadmap.nodes[leg.path[k - 1]], s.roadmap.nodes[leg.path[k]], s.radius))
            << "leg " << i << " -> " << leg.to;
      ++legs;
      const d::Vec2 from = s.roadmap.nodes[cut.wps[i].node], to = s.roadmap.nodes[cut.wps[leg.to].node];
      if (cut.wps[i].kind == d::kCol || !s.world.segment_ok(from, to, s.radius)) continue;
      ++visible;
      straight += leg.length < 1.01 * d::dist(from, to);
    }
  EXPECT_GT(legs, 20);
  EXPECT_GE(straight, visible * 9 / 10) << straight << " of " << visible << " legs between visible waypoints";
}

// The task search reports how far its plan can be from the best of its space: exact on a
// small map, and a lower bound below the task plan's makespan when its node limit stops it.
TEST(NavigationPlanner, TheTaskSearchReportsItsBound) {
  NEED_AUTHORS_MAPS();
  nav::NavigationOptions o;
  o.min_roadmaps = 1;
  const auto exact = nav::plan_navigation(nav::load_map_yaml(kMaps + "Sample.yaml", 1), o);
  ASSERT_TRUE(exact.found) << exact.message;
  EXPECT_TRUE(exact.task_search_exact);
  EXPECT_DOUBLE_EQ(exact.task_bound, exact.task_makespan);
  // Four robots and four goals: the search stops at its 20000 decisions.
  const auto cut = nav::plan_navigation(nav::load_map_yaml(kMaps + "4r_4g.yaml", 1), o);
  ASSERT_TRUE(cut.found) << cut.message;
  EXPECT_FALSE(cut.task_search_exact);
  EXPECT_GT(cut.task_bound, 0.0);
  EXPECT_LT(cut.task_bound, cut.task_makespan);
}

TEST(NavigationSimulation, OneRobotAtATimeWaitsAtAHoldingWaypoint) {
  // Regression (scalability_5, seed 9): three robots queue for one corridor; while the first
  // holds the token, the second waits at the gate's holding waypoint and the third used to
  // wait there as well. The two waiting robots met at one point, the conflict loop grew the
  // regions around it until both starts lay in one region and every variant stalled.
  namespace d = nav::detail;
  const auto p = nav::parse_map_yaml(
      corridor_map(1.0, 6.0,
                   robot("a", -5.0, 0, "bolt, weld", 5, 50) + robot("b", -6.0, 2, "bolt, weld", 5, 50) +
                       robot("c", -6.0, -2, "bolt, weld", 5, 50),
                   goal("ga", 6, 2, "bolt") + goal("gb", 6, 0, "bolt") + goal("gc", 6, -2, "bolt")),
      "queue.yaml", 1);
  nav::NavigationOptions o;
  d::Setup s = d::make_setup(p, o);
  ASSERT_TRUE(d::build_roadmap(s, o));
  d::RegionNodes corridor;
  corridor.narrow = true;
  for (int v = 0; v < static_cast<int>(s.roadmap.nodes.size()); ++v)
    if (std::abs(s.roadmap.nodes[v].x) < 2.9) corridor.nodes.push_back(v);
  const d::Abstraction a = d::finish_abstraction(s, d::build_abstraction(s, {corridor}));
  const d::Simulator sim{s, a, false};
  d::State st = sim.initial();
  std::vector<std::vector<d::Event>> logs(3);
  for (int r = 0; r < 3; ++r) ASSERT_LT(sim.go(st, r, a.goal_wps[r][0], 0.0, &logs[r]), 1e9);
  int waits = 0;
  for (int r = 0; r < 3; ++r)
    for (int q = r + 1; q < 3; ++q)
      for (const auto& e : logs[r])
        for (const auto& f : logs[q]) {
          if (e.kind != d::Event::kWait || f.kind != d::Event::kWait || e.t1 - e.t0 < 1e-6 || f.t1 - f.t0 < 1e-6)
            continue;
          ++waits;
          EXPECT_FALSE(e.from == f.from && e.t0 < f.t1 && f.t0 < e.t1)
              << "robots " << r << " and " << q << " wait at " << a.wps[e.from].name << " over [" << e.t0 << ", "
              << e.t1 << "] and [" << f.t0 << ", " << f.t1 << "]";
        }
  EXPECT_GT(waits, 0) << "the queue should make two robots wait";
  // And the whole loop: a conflict-free, valid plan.
  const auto r = nav::plan_navigation(p, o);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(nav::validate_navigation_plan(p, r.plan).valid);
}

namespace {
// Time interval over which a trajectory is inside the band lo <= x <= hi (a passage across
// x), from the first to the last time there (between points too: a straight leg may cross
// the band without a point in it); {inf, -inf} when never.
std::pair<double, double> inside_x(const gtamp::proto::NavTrajectory& tr, double lo, double hi) {
  std::pair<double, double> iv{1e300, -1e300};
  auto add = [&](double t) { iv.first = std::min(iv.first, t), iv.second = std::max(iv.second, t); };
  for (int i = 0; i < tr.points_size(); ++i) {
    const auto& q = tr.points(i);
    if (q.x() >= lo && q.x() <= hi) add(q.t());
    if (i == 0) continue;
    const auto& o = tr.points(i - 1);
    for (const double x : {lo, hi})  // where the segment from o to q crosses a side of the band
      if ((o.x() - x) * (q.x() - x) < 0) add(o.t() + (q.t() - o.t()) * (x - o.x()) / (q.x() - o.x()));
  }
  return iv;
}

int laned_regions(const gtamp::proto::NavigationPlan& plan) {
  int n = 0;
  for (const auto& reg : plan.regions()) n += reg.lanes_size() >= 2;
  return n;
}
}  // namespace

TEST(NavigationLanes, WidePassageRobotsCrossAtOverlappingTimes) {
  // Scenario IV: a 2 m passage (x in [-0.5, 0.5]). The robots swap rooms head-on; the wide
  // conflict region gets two lanes, so both are in the passage at once (one token per lane),
  // and the plan still validates (pairwise separation of the timed trajectories).
  const auto p =
      nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scenario4_wide_passage.yaml", 1);
  const auto r = plan_on_three_roadmaps(p, 1, 2);
  ASSERT_TRUE(r.found) << r.message;
  const auto v = nav::validate_navigation_plan(p, r.plan);
  EXPECT_TRUE(v.valid) << (v.violations.empty() ? "" : v.violations[0]);
  EXPECT_EQ(laned_regions(r.plan), 1);
  const auto a = inside_x(r.plan.trajectories(0), -0.5, 0.5), b = inside_x(r.plan.trajectories(1), -0.5, 0.5);
  ASSERT_LT(a.first, a.second);
  ASSERT_LT(b.first, b.second);
  EXPECT_TRUE(a.first < b.second && b.first < a.second)
      << "crossings [" << a.first << ", " << a.second << "] and [" << b.first << ", " << b.second << "] do not overlap";
  // Without lanes (one token per region) the same seed serialises the crossings and is slower;
  // so is scenario II (the 1 m passage).
  const auto mutex = plan_on_three_roadmaps(p, 1, 0);
  ASSERT_TRUE(mutex.found) << mutex.message;
  EXPECT_EQ(laned_regions(mutex.plan), 0);
  const auto ma = inside_x(mutex.plan.trajectories(0), -0.5, 0.5), mb = inside_x(mutex.plan.trajectories(1), -0.5, 0.5);
  EXPECT_FALSE(ma.first < mb.second && mb.first < ma.second);
  EXPECT_LT(r.plan.makespan(), mutex.plan.makespan() - 1.0);
  const auto p2 =
      nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scenario2_short_costly.yaml", 1);
  const auto r2 = plan_on_three_roadmaps(p2, 1, 2);
  ASSERT_TRUE(r2.found) << r2.message;
  EXPECT_LT(r.plan.makespan(), r2.plan.makespan() - 1.0);
  // The PDDL problem has one semaphore per lane, each with its gates, and the planner's
  // listing imports back into a valid plan.
  const auto prob = nav::pddl_problem(p, r.plan.abstraction());
  EXPECT_NE(prob.find("the lanes of collision region 0 (capacity 2)"), std::string::npos) << prob;
  for (const auto& reg : r.plan.regions())
    for (const auto& lane : reg.lanes()) {
      const std::string c = " c" + std::to_string(lane.token()) + ")";
      int gates = 0;
      for (std::size_t at = prob.find("(gate_of "); at != std::string::npos; at = prob.find("(gate_of ", at + 1))
        gates += prob.compare(prob.find(')', at) - c.size() + 1, c.size(), c) == 0;
      EXPECT_EQ(gates, 2) << "lane token " << lane.token();
    }
  const auto imported = nav::import_optic_plan(p, r.plan, r.plan.listing(), "listing");
  EXPECT_TRUE(nav::validate_navigation_plan(p, imported, 5e-3).valid);
}

TEST(NavigationLanes, OffCentreWiderPassageOnAGeneratedMap) {
  // Another map: a 2.4 m wide, 1.5 m long passage off the map's centre line (y in [0.2, 2.6]).
  // The robots start level with it and must cross to goals low in the other room (their
  // unskilled work costs 50 s), so their shortest paths meet head-on along its lower wall.
  const std::string map = "robots:\n  robot:\n" + robot("left", -4.0, 1.4, "bolt, weld", 5, 50) +
                          robot("right", 4.0, 1.4, "weld, bolt", 5, 50) + "goals:\n  goal:\n" +
                          goal("gr", 4.0, -1.5, "bolt") + goal("gl", -4.0, -1.5, "weld") +
                          "environment:\n  num_of_samples: 500\n  bounds: -5, -3, 5, 3\n  obstacles:\n"
                          "    low:\n      corners: [[-0.75, -3], [-0.75, 0.2], [0.75, 0.2], [0.75, -3]]\n"
                          "    high:\n      corners: [[-0.75, 2.6], [-0.75, 3], [0.75, 3], [0.75, 2.6]]\n";
  const auto p = nav::parse_map_yaml(map, "offcentre.yaml", 1);
  int laned = 0, overlapping = 0, faster = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto r = plan_on_three_roadmaps(p, seed, 2);
    ASSERT_TRUE(r.found) << "seed " << seed << ": " << r.message;
    const auto v = nav::validate_navigation_plan(p, r.plan);
    EXPECT_TRUE(v.valid) << "seed " << seed << ": " << (v.violations.empty() ? "" : v.violations[0]);
    const auto mutex = plan_on_three_roadmaps(p, seed, 0);
    ASSERT_TRUE(mutex.found) << mutex.message;
    EXPECT_LE(r.plan.makespan(), mutex.plan.makespan() + 1e-9) << "seed " << seed;  // the better of both runs
    laned += laned_regions(r.plan) > 0;
    const auto a = inside_x(r.plan.trajectories(0), -0.75, 0.75), b = inside_x(r.plan.trajectories(1), -0.75, 0.75);
    overlapping += a.first < b.second && b.first < a.second;
    faster += r.plan.makespan() < mutex.plan.makespan() - 1.0;
  }
  EXPECT_GE(laned, 2);
  EXPECT_GE(overlapping, 2);
  EXPECT_GE(faster, 2);
}

TEST(NavigationLanes, ConflictOnLanesFallsBackToOneToken) {
  // A laned region hit by a conflict goes back to its samples before the lanes, as one token,
  // and the lane nodes leave the roadmap.
  namespace d = nav::detail;
  const auto p =
      nav::load_map_yaml(std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scenario4_wide_passage.yaml", 1);
  nav::NavigationOptions o;
  d::Setup s = d::make_setup(p, o);
  ASSERT_TRUE(d::build_roadmap(s, o));
  d::Motion first;
  {  // iteration 1 (no regions): the head-on conflict in the passage
    const d::Abstraction a0 = d::finish_abstraction(s, d::build_abstraction(s, {}));
    const d::Simulator sim{s, a0, false};
    first = d::build_motion(sim, d::solve_tasks(sim, o.task_node_limit, o.deadline));
  }
  const auto conflicts = d::detect_conflicts(p, first.plan, o.safety_margin);
  ASSERT_EQ(conflicts.size(), 1u);
  d::RegionNodes cand = d::conflict_region(s, first.plan, conflicts[0]);
  EXPECT_FALSE(cand.narrow);
  const std::size_t before = s.roadmap.nodes.size();
  const auto base = cand.nodes;
  ASSERT_TRUE(d::add_lanes(s, {}, first.plan, conflicts[0], 2, cand));
  ASSERT_EQ(cand.lanes.size(), 2u);
  EXPECT_GT(s.roadmap.nodes.size(), before);
  EXPECT_EQ(cand.base, base);
  // Lanes are parallel and at least 2 r + 0.1 m apart (segment distance of every lane edge pair).
  double closest = 1e300;
  for (std::size_t i = 0; i + 1 < cand.lanes[0].size(); ++i)
    for (std::size_t j = 0; j + 1 < cand.lanes[1].size(); ++j)
      closest = std::min(closest, d::segment_segment_distance(
                                      s.roadmap.nodes[cand.lanes[0][i]], s.roadmap.nodes[cand.lanes[0][i + 1]],
                                      s.roadmap.nodes[cand.lanes[1][j]], s.roadmap.nodes[cand.lanes[1][j + 1]]));
  EXPECT_GE(closest, 2 * s.radius + 0.1 - 1e-9);
  // The abstraction: two tokens of one region, the other samples closed, two gates per lane.
  std::vector<d::RegionNodes> regions{cand};
  const d::Abstraction a = d::finish_abstraction(s, d::build_abstraction(s, regions));
  EXPECT_EQ(a.num_regions, 2);
  EXPECT_EQ(a.token_region, (std::vector<int>{0, 0}));
  int closed = 0;
  for (int v : cand.nodes) closed += a.node_region[v] == d::kClosedNode;
  EXPECT_EQ(closed, static_cast<int>(cand.nodes.size() - cand.lanes[0].size() - cand.lanes[1].size()));
  for (int t = 0; t < 2; ++t) {
    int gates = 0;
    for (const auto& g : a.gates) gates += g.region == t;
    EXPECT_EQ(gates, 2);
  }
  // A new candidate touching it merges into one token (unify) over the old samples.
  d::RegionNodes touch;
  touch.nodes = {cand.lanes[0][1]};
  std::vector<int> retired;
  d::unify(regions, touch, &retired);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_TRUE(regions[0].lanes.empty());
  EXPECT_EQ(regions[0].nodes, base);
  EXPECT_EQ(retired.size(), cand.lanes[0].size() + cand.lanes[1].size());
  d::retire_nodes(s, retired);
  for (int v : retired) EXPECT_TRUE(s.roadmap.adj[v].empty());
}
