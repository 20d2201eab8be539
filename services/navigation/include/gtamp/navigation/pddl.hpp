#pragma once
/// PDDL 2.1 output for a user with OPTIC, and the import of its plan (Listing 2 syntax).
#include <string>

#include "navigation.pb.h"

namespace gtamp::nav {

/// The temporal domain: durative navigation between waypoints at the robot's speed,
/// exclusive waypoints, a semaphore token per collision region taken when a robot moves from
/// an entry waypoint onto a col waypoint and released when it moves back out, at the start of
/// that move (`late == false`, early release) or at its end (late release); the origin
/// waypoint is freed at the start or end of a move likewise. Single and double tasks,
/// workstation exclusivity, ordering; metric: total time.
std::string pddl_domain(bool late);

/// The PDDL problem of a waypoint abstraction (NavigationPlan.abstraction of a plan, i.e. the
/// collision regions of the iteration that produced it).
std::string pddl_problem(const proto::NavigationProblem& problem, const proto::NavAbstraction& abstraction);

/// Parses an OPTIC plan (lines `t: (action args...) [d]`; `;` comments and other lines
/// ignored) against the abstraction and roadmap in `reference` (a plan written by the planner)
/// and builds a plan: each navigation follows the connection's Dijkstra path on the roadmap
/// from its dispatch time at the robot's speed; robots wait between actions. Throws
/// InputError naming `source` and the line when an action line does not parse or names an
/// unknown robot, waypoint, connection or goal. The result is not validated here.
proto::NavigationPlan import_optic_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& reference,
                                        const std::string& plan_text, const std::string& source);

}  // namespace gtamp::nav
