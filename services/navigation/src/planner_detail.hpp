#pragma once
// Internal planner structures (waypoint abstraction, timed simulation, search), shared by the
// planner's parts (setup, abstraction, simulator, task_search, motion, conflicts, planner) and
// pddl.cpp.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "detail.hpp"
#include "gtamp/core/deadline.hpp"
#include "gtamp/navigation/planner.hpp"

namespace spdlog {
class logger;
}

namespace gtamp::nav::detail {

/// The "navigation" logger (the registered one, else a clone of the default).
std::shared_ptr<spdlog::logger> logger();

struct Task {
  int goal = 0;
  std::string service;
  bool dbl = false;
  std::vector<double> cost;  // per robot, < 0 when it does not offer the service
  std::vector<int> preds;    // tasks that must finish first (same goal)
};

struct Setup {
  const proto::NavigationProblem& problem;
  World world;
  double radius = 0;
  std::vector<Task> tasks;
  std::vector<std::vector<Vec2>> goal_points;  // waypoint positions per goal (2 for double tasks)
  std::vector<Vec2> anchors;                   // robot starts, then goal points
  Roadmap roadmap;
  std::vector<int> anchor_nodes;
  std::vector<double> clearance;      // per roadmap node
  std::vector<double> width;          // per roadmap node, World::free_width
  std::vector<char> retired;          // per roadmap node: a lane node cut out again
  std::vector<char> lane_failed;      // per roadmap node: closed by lanes that failed (no lanes here again)
  std::vector<int> anchor_component;  // per anchor: its part of the free space (anchor_components)
  std::string roadmap_gap;            // after build_roadmap fails: the anchors it left apart
};

/// Per anchor, the part of the free space (for a disc of `radius`) it lies in, from a grid
/// that contains all of the free space: anchors with different ids cannot be joined by any
/// path, whatever roadmap is drawn.
std::vector<int> anchor_components(const World& world, double radius, const std::vector<Vec2>& anchors);
/// "the start of robot 'r'" or "goal 'g'".
std::string anchor_name(const Setup& s, int anchor);
/// Empty when every task can be done by robots (two for a double task) that start in its
/// goal's part of the free space; else why not, naming the goal, the service and the robots
/// that offer it.
std::string unreachable_tasks(const Setup& s);

Setup make_setup(const proto::NavigationProblem& problem, const NavigationOptions& options);
/// Alg. 1 with resampling until every anchor is connected; false when it never is.
bool build_roadmap(Setup& s, const NavigationOptions& options);

struct RegionNodes {
  std::vector<int> nodes;  // sorted roadmap nodes (collision samples)
  bool narrow = false;
  /// A wide region crossed in disjoint lanes: per lane its roadmap nodes in order from one end
  /// to the other (a subset of `nodes`; lanes are straight, parallel and at least two robot
  /// radii + 0.1 m apart, so robots in different lanes cannot meet inside). One token per lane,
  /// the region's other nodes are closed to everyone. Empty: the region is one token.
  std::vector<std::vector<int>> lanes;
  std::vector<int> base;  // a laned region: its nodes before the lanes (the conflict's samples)
};

enum WaypointKind { kNormal = 0, kCol = 1, kEntry = 2 };

struct Waypoint {
  std::string name;
  int node = -1;
  WaypointKind kind = kNormal;
  int region = -1;
};

struct Leg {
  int to = -1;
  double length = 0;
  std::vector<int> path;  // roadmap nodes
};

struct Gate {
  int entry = -1, col = -1, region = -1;
  int hold = -1;  // second entry waypoint beside the way in: where a robot waits for the token
};

struct Route {
  std::vector<int> wps;
  std::vector<const Leg*> legs;
  double length = 0;
};

/// node_region of a closed node: a sample of a laned region outside its lanes (no one passes).
constexpr int kClosedNode = -2;

struct Abstraction {
  std::vector<Waypoint> wps;
  std::vector<std::vector<Leg>> legs;
  std::vector<Gate> gates;
  std::vector<int> node_region;   // token, -1 free, kClosedNode
  std::vector<int> token_region;  // per token: the collision region (RegionNodes index) it belongs to
  std::vector<int> robot_wp;
  std::vector<std::vector<int>> goal_wps;
  std::vector<int> park_wps;  // per goal: a free waypoint near it where a finished robot moves aside
  std::vector<Vec2> wp_pos_cache;
  int num_regions = 0;  // tokens: one per region without lanes, one per lane
  /// Candidate routes between two waypoints: shortest, region-avoiding, detours via entries.
  const std::vector<Route>& routes(int from, int to) const;
  const Leg* leg(int from, int to) const {
    for (const auto& l : legs[from])
      if (l.to == to) return &l;
    return nullptr;
  }
  mutable std::map<std::pair<int, int>, std::vector<Route>> route_cache;
};

/// How an abstraction is drawn on a set of regions. The defaults are the loop's; the other
/// styles are tried on a conflict-free plan's regions only.
struct AbstractionStyle {
  /// Legs take any-angle paths over the roadmap's nodes wherever the obstacles (and, between
  /// free waypoints, the regions' samples) allow, instead of zigzagging along its edges.
  bool cut_corners = false;
  /// A region's gate on each side is the one of the shortest crossing (among entries nearly
  /// as clear as the clearest), not the clearest entry; the holding waypoint stands a few
  /// radii to the side, as near the entry as it can.
  bool short_crossings = false;
};
Abstraction build_abstraction(const Setup& s, const std::vector<RegionNodes>& regions, AbstractionStyle style = {});
Abstraction finish_abstraction(const Setup& s, Abstraction a);

struct RobotState {
  int wp = -1;
  double ready = 0;
};

struct RegionState {
  std::vector<std::pair<double, double>> busy;  // token held over [t0, t1]
  std::vector<std::pair<int, double>> open;     // robot parked inside since t
};

struct HoldUse {
  int wp;         // a gate's holding waypoint
  double t0, t1;  // a robot stands there over [t0, t1]
};

struct State {
  std::vector<RobotState> robots;
  std::vector<RegionState> regions;
  std::vector<HoldUse> holds;  // holding waypoints are exclusive: one waiting robot at a time
  std::vector<double> station_free;
  std::vector<double> task_end;
  std::vector<double> robot_end;
  double makespan = 0, last_start = 0;
  int done = 0;
};

struct Decision {
  int task = -1, r1 = -1, r2 = -1;
};

struct Event {
  enum Kind { kWait, kLeg, kTask } kind;
  double t0, t1;
  int from, to;
  const Leg* leg;
  int task = -1;
};

/// Exact timed simulation of the temporal problem: durative moves along waypoint routes,
/// region tokens (early or late release), workstation exclusivity, ordering.
struct Simulator {
  const Setup& setup;
  const Abstraction& abs;
  bool late = false;
  State initial() const;
  double move(State& st, int r, const Route& route, double depart, std::vector<Event>* log) const;
  double go(State& st, int r, int target, double not_before, std::vector<Event>* log) const;
  /// Appends a task; `log` is an array of one event list per robot (or null).
  bool apply(State& st, const Decision& d, std::vector<Event>* log, double* start) const;
  double lower_bound(const State& st) const;
};

struct TaskPlan {
  bool found = false, optimal = false;
  double makespan = 0;
  /// A lower bound on the makespan of every task plan of this search's space (decisions in
  /// nondecreasing start time on this abstraction): the makespan itself when `optimal`, else
  /// the least bound over the subtrees the node limit or the deadline left unexplored.
  double bound = 0;
  std::vector<Decision> decisions;
  long nodes = 0;
};

/// Depth-first branch and bound over (task, robot) decisions in start-time order.
/// `warm_start` (may be null): decisions tried first as the incumbent.
TaskPlan solve_tasks(const Simulator& sim, long node_limit, const Deadline& deadline,
                     const std::vector<Decision>* warm_start = nullptr);

struct Motion {
  proto::NavigationPlan plan;
};
Motion build_motion(const Simulator& sim, const TaskPlan& plan);
std::string listing(const proto::NavigationPlan& plan);
/// Writes the plan's action arguments as the PDDL problem of its abstraction names them
/// (PddlSymbols: robots, goals, job types), so that the listing is a plan of that problem.
void use_pddl_symbols(const proto::NavigationProblem& problem, proto::NavigationPlan& plan);
std::string action_name(WaypointKind a, WaypointKind b);

struct Conflict {
  int a = -1, b = -1;
  double t0 = 0, t1 = 0, t_min = 0, distance = 0;
};
std::vector<Conflict> detect_conflicts(const proto::NavigationProblem& problem, const proto::NavigationPlan& plan,
                                       double margin);
RegionNodes conflict_region(const Setup& s, const proto::NavigationPlan& plan, const Conflict& c);
/// Merges `candidate` with every region it overlaps. A merged region has no lanes: a conflict
/// on a laned region falls back to one token over the region's samples before the lanes; the
/// lane nodes are appended to `retired` (to be cut out of the roadmap).
void unify(std::vector<RegionNodes>& regions, RegionNodes candidate, std::vector<int>* retired = nullptr);
/// Cuts `nodes` out of the roadmap (no edges left) and marks them in s.retired.
void retire_nodes(Setup& s, const std::vector<int>& nodes);
/// Lanes for a wide conflict region `cand` (robots c.a and c.b meeting head-on): up to
/// `max_lanes` straight lanes along their direction of travel inside a passage, added to the
/// roadmap as new nodes, with the roadmap samples between and beside them closed (cand.base
/// keeps the samples before). Returns false (and leaves `s` and `cand` alone) when the robots
/// do not meet head-on, one of them stands, the place is open space, or no placement fits
/// (obstacles, a start or goal, an earlier region or failed lanes in the way).
bool add_lanes(Setup& s, const std::vector<RegionNodes>& regions, const proto::NavigationPlan& plan, const Conflict& c,
               int max_lanes, RegionNodes& cand);
void fill_plan_extras(const Setup& s, const Abstraction& a, const std::vector<RegionNodes>& regions,
                      proto::NavigationPlan& plan);

}  // namespace gtamp::nav::detail
