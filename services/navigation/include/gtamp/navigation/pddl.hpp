#pragma once
/// PDDL 2.1 output for a user with OPTIC, and the import of its plan (Listing 2 syntax).
#include <map>
#include <set>
#include <string>

#include "navigation.pb.h"

namespace gtamp::nav {

/// A PDDL name: a letter, then letters, digits, '-' and '_'.
bool legal_pddl_symbol(const std::string& name);

/// The PDDL symbols of a problem's names (map, robots, goals, services as job types): a name
/// that is no legal symbol gets its other characters replaced by '_' and, when it does not
/// start with a letter, a prefix (p_, r_, g_, s_); a symbol that would equal (ignoring case, as
/// PDDL does) a waypoint, gate, region, domain name or an earlier symbol gets a suffix _2, _3,
/// ... The tables map back from a symbol written in any case.
class PddlSymbols {
 public:
  PddlSymbols(const proto::NavigationProblem& problem, const proto::NavAbstraction& abstraction);
  struct Table {
    std::map<std::string, std::string> symbol;  // name -> symbol
    std::map<std::string, std::string> name;    // lower-case symbol -> name
    const std::string& of(const std::string& original) const;
    /// The name a written symbol (any case) or original name stands for; null when none.
    const std::string* find(const std::string& written) const;
  };
  const std::string& problem() const { return problem_; }
  const std::string& robot(const std::string& name) const { return robots_.of(name); }
  const std::string& goal(const std::string& name) const { return goals_.of(name); }
  /// The job type of a service (single or double task).
  const std::string& jobtype(const std::string& service, bool dbl) const { return jobtypes_[dbl].of(service); }
  const Table& robots() const { return robots_; }
  const Table& goals() const { return goals_; }
  const Table& jobtypes(bool dbl) const { return jobtypes_[dbl]; }

 private:
  std::string make(const std::string& name, const std::string& prefix);
  void add(Table& table, const std::string& name, const std::string& prefix, const std::string& suffix = "");
  std::set<std::string> taken_;  // lower case
  std::string problem_;
  Table robots_, goals_, jobtypes_[2];
};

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
/// from its dispatch time at the robot's speed; robots wait between actions. Names are read
/// as PDDL symbols (PddlSymbols, any case) or as the problem's own names. Every action must be
/// one of the domain's, with its arguments of the right types and its static facts true in the
/// problem (connected, gate_of, located, isJobOfType, can_perform); InputError naming `source`
/// and the line otherwise, or when a line does not parse or the robot is not where the action
/// starts. The result is not validated here.
proto::NavigationPlan import_optic_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& reference,
                                        const std::string& plan_text, const std::string& source);

}  // namespace gtamp::nav
