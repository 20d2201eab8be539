#include "gtamp/navigation/pddl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/navigation/problem.hpp"

namespace gtamp::nav {

namespace {

std::string nav_action(const std::string& name, const std::string& params, const std::string& extra_cond,
                       const std::string& extra_eff, bool late) {
  const std::string release = late ? "at end" : "at start";
  return "(:durative-action " + name + "\n    :parameters (" + params +
         ")\n    :duration (= ?duration (/ (distance ?from ?to) (velocity ?r)))\n"
         "    :condition (and (at start (at ?r ?from))\n"
         "                    (over all (vertex_free ?to))\n"
         "                    (over all (connected ?from ?to))" +
         extra_cond +
         ")\n    :effect (and (at start (not (at ?r ?from)))\n"
         "                 (" + release + " (vertex_free ?from))\n"
         "                 (at end (not (vertex_free ?to)))\n"
         "                 (at end (at ?r ?to))" +
         extra_eff + "))\n\n";
}

std::string jobtype_name(const std::string& service, bool dbl) { return dbl ? service + "_double" : service; }

}  // namespace

std::string pddl_domain(bool late) {
  std::string d =
      std::string("; CBTAMP weld/bolt navigation domain, ") + (late ? "late" : "early") +
      "-release variant (written by gtamp).\n"
      "(define (domain cbtamp)\n"
      "(:requirements :strips :typing :fluents :durative-actions :adl :universal-preconditions)\n"
      "(:types waypoint robot job jobtype region gate - object\n"
      "        free_way col_way - waypoint\n"
      "        normal_way entry_way - free_way\n"
      "        single_task double_task - jobtype)\n"
      "(:predicates (at ?r - robot ?w - waypoint)\n"
      "             (connected ?w1 ?w2 - waypoint)\n"
      "             (located ?j - job ?w - waypoint)\n"
      "             (vertex_free ?w - waypoint)\n"
      "             (work_free ?j - job)\n"
      "             (finish ?j - job ?t - jobtype)\n"
      "             (isJobOfType ?j - job ?t - jobtype)\n"
      "             (can_perform ?r - robot ?t - jobtype)\n"
      "             (before ?j - job ?t1 ?t2 - jobtype)\n"
      "             (gate_of ?e - gate ?from - entry_way ?to - col_way ?c - region)\n"
      "             (token ?c - region))\n"
      "(:functions (distance ?from ?to - waypoint)\n"
      "            (task_duration ?r - robot ?t - jobtype)\n"
      "            (velocity ?r - robot))\n\n";
  d += nav_action("normal_navigate", "?r - robot ?from ?to - free_way", "", "", late);
  d += nav_action("col_navigate", "?r - robot ?from ?to - col_way", "", "", late);
  d += nav_action("entry_to_col_navigate", "?r - robot ?from - entry_way ?to - col_way ?e - gate ?c - region",
                  "\n                    (at start (gate_of ?e ?from ?to ?c))\n                    (at start (token ?c))",
                  "\n                 (at start (not (token ?c)))", late);
  d += nav_action("col_to_entry_navigate", "?r - robot ?from - col_way ?to - entry_way ?e - gate ?c - region",
                  "\n                    (at start (gate_of ?e ?to ?from ?c))",
                  std::string("\n                 (") + (late ? "at end" : "at start") + " (token ?c))", late);
  d += "(:durative-action do_task_single\n"
       "    :parameters (?r - robot ?w - waypoint ?j - job ?s - single_task)\n"
       "    :duration (= ?duration (task_duration ?r ?s))\n"
       "    :condition (and (at start (work_free ?j))\n"
       "                    (at start (isJobOfType ?j ?s))\n"
       "                    (at start (can_perform ?r ?s))\n"
       "                    (over all (at ?r ?w))\n"
       "                    (over all (located ?j ?w))\n"
       "                    (at start (forall (?x - jobtype) (imply (before ?j ?x ?s) (finish ?j ?x)))))\n"
       "    :effect (and (at start (not (work_free ?j)))\n"
       "                 (at end (finish ?j ?s))\n"
       "                 (at end (work_free ?j))))\n\n"
       "(:durative-action do_task_double\n"
       "    :parameters (?r1 - robot ?w1 - waypoint ?r2 - robot ?w2 - waypoint ?j - job ?d - double_task)\n"
       "    :duration (= ?duration (/ (+ (task_duration ?r1 ?d) (task_duration ?r2 ?d)) 2))\n"
       "    :condition (and (at start (work_free ?j))\n"
       "                    (at start (isJobOfType ?j ?d))\n"
       "                    (at start (can_perform ?r1 ?d))\n"
       "                    (at start (can_perform ?r2 ?d))\n"
       "                    (over all (not (= ?r1 ?r2)))\n"
       "                    (over all (not (= ?w1 ?w2)))\n"
       "                    (over all (at ?r1 ?w1))\n"
       "                    (over all (at ?r2 ?w2))\n"
       "                    (over all (located ?j ?w1))\n"
       "                    (over all (located ?j ?w2))\n"
       "                    (at start (forall (?x - jobtype) (imply (before ?j ?x ?d) (finish ?j ?x)))))\n"
       "    :effect (and (at start (not (work_free ?j)))\n"
       "                 (at end (finish ?j ?d))\n"
       "                 (at end (work_free ?j))))\n)\n";
  return d;
}

std::string pddl_problem(const proto::NavigationProblem& problem, const proto::NavAbstraction& a) {
  std::ostringstream o;
  o << "; written by gtamp from the waypoint abstraction of " << problem.name() << "\n";
  o << "(define (problem " << (problem.name().empty() ? "cbtamp" : problem.name()) << ")\n(:domain cbtamp)\n(:objects\n";
  for (const char* kind : {"normal_way", "entry_way", "col_way"}) {
    std::string names;
    for (const auto& w : a.waypoints())
      if (w.kind() == kind) names += " " + w.name();
    if (!names.empty()) o << "   " << names << " - " << kind << "\n";
  }
  o << "  ";
  for (const auto& r : problem.robots()) o << " " << r.name();
  o << " - robot\n  ";
  for (const auto& g : problem.goals()) o << " " << g.name();
  o << " - job\n";
  std::set<std::string> single, dbl;
  for (const auto& g : problem.goals())
    for (int i = 0; i < g.services_size(); ++i)
      (i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK ? dbl : single).insert(g.services(i));
  if (!single.empty()) {
    o << "  ";
    for (const auto& s : single) o << " " << jobtype_name(s, false);
    o << " - single_task\n";
  }
  if (!dbl.empty()) {
    o << "  ";
    for (const auto& s : dbl) o << " " << jobtype_name(s, true);
    o << " - double_task\n";
  }
  if (a.num_regions() > 0) {
    o << "  ";
    for (int r = 0; r < a.num_regions(); ++r) o << " c" << r;
    o << " - region\n";
    // Lanes: a wide collision region crossed in several disjoint lanes has one semaphore per
    // lane (its capacity), as the planner's simulation has.
    std::map<int, std::vector<int>> lanes;
    for (int t = 0; t < a.token_region_size(); ++t) lanes[a.token_region(t)].push_back(t);
    for (const auto& [region, tokens] : lanes) {
      if (tokens.size() < 2) continue;
      o << "   ;";
      for (int t : tokens) o << " c" << t;
      o << ": the lanes of collision region " << region << " (capacity " << tokens.size() << ")\n";
    }
  }
  if (a.gates_size() > 0) {
    o << "  ";
    for (int g = 0; g < a.gates_size(); ++g) o << " e" << g;
    o << " - gate\n";
  }
  o << ")\n(:init\n";
  std::set<std::string> occupied;
  std::set<int> held;
  std::map<std::string, int> region_of;
  for (const auto& w : a.waypoints()) region_of[w.name()] = w.region();
  for (const auto& r : problem.robots()) {
    const std::string& w = a.robot_at().at(r.name());
    o << "  (at " << r.name() << " " << w << ")\n";
    occupied.insert(w);
    if (region_of[w] >= 0) held.insert(region_of[w]);
  }
  for (const auto& w : a.waypoints())
    if (!occupied.count(w.name())) o << "  (vertex_free " << w.name() << ")\n";
  for (int r = 0; r < a.num_regions(); ++r)
    if (!held.count(r)) o << "  (token c" << r << ")\n";
  for (int g = 0; g < a.gates_size(); ++g)
    o << "  (gate_of e" << g << " " << a.gates(g).entry() << " " << a.gates(g).col() << " c" << a.gates(g).region() << ")\n";
  char buf[64];
  for (const auto& c : a.connections()) {
    std::snprintf(buf, sizeof buf, "%.3f", c.distance());
    o << "  (connected " << c.from() << " " << c.to() << ") (= (distance " << c.from() << " " << c.to() << ") " << buf
      << ")\n";
  }
  for (const auto& g : problem.goals()) {
    o << "  (work_free " << g.name() << ")";
    std::stringstream ws(a.goal_at().at(g.name()));
    std::string w;
    while (std::getline(ws, w, ',')) o << " (located " << g.name() << " " << w << ")";
    for (int i = 0; i < g.services_size(); ++i) {
      const bool d = i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK;
      o << " (isJobOfType " << g.name() << " " << jobtype_name(g.services(i), d) << ")";
    }
    for (int k = 0; k < g.before_size(); ++k) {
      auto type_of = [&](const std::string& s) {
        for (int i = 0; i < g.services_size(); ++i)
          if (g.services(i) == s) return jobtype_name(s, i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK);
        return s;
      };
      o << " (before " << g.name() << " " << type_of(g.before(k)) << " " << type_of(g.after(k)) << ")";
    }
    o << "\n";
  }
  for (const auto& r : problem.robots()) {
    std::snprintf(buf, sizeof buf, "%.3f", robot_speed(r));
    o << "  (= (velocity " << r.name() << ") " << buf << ")\n";
    for (int i = 0; i < r.services_size(); ++i)
      for (bool d : {false, true}) {
        if (!(d ? dbl : single).count(r.services(i))) continue;
        std::snprintf(buf, sizeof buf, "%.3f", r.action_costs(i));
        o << "  (can_perform " << r.name() << " " << jobtype_name(r.services(i), d) << ") (= (task_duration " << r.name()
          << " " << jobtype_name(r.services(i), d) << ") " << buf << ")\n";
      }
  }
  o << ")\n(:goal (and";
  for (const auto& g : problem.goals())
    for (int i = 0; i < g.services_size(); ++i)
      o << " (finish " << g.name() << " "
        << jobtype_name(g.services(i), i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK) << ")";
  o << "))\n(:metric minimize (total-time))\n)\n";
  return o.str();
}

proto::NavigationPlan import_optic_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& reference,
                                        const std::string& text, const std::string& source) {
  const auto& a = reference.abstraction();
  std::map<std::string, const proto::NavWaypoint*> wps;
  for (const auto& w : a.waypoints()) wps[w.name()] = &w;
  std::map<std::pair<std::string, std::string>, const proto::NavConnection*> conns;
  for (const auto& c : a.connections()) conns[{c.from(), c.to()}] = &c;
  std::map<std::string, int> robots;
  for (int r = 0; r < problem.robots_size(); ++r) robots[problem.robots(r).name()] = r;
  std::map<std::string, int> goals;
  for (int g = 0; g < problem.goals_size(); ++g) goals[problem.goals(g).name()] = g;
  struct Item {
    double start, duration;
    std::string name;
    std::vector<std::string> args;
    int line;
  };
  std::vector<Item> items;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto semi = line.find(';');
    if (semi != std::string::npos) line = line.substr(0, semi);
    const auto colon = line.find(':'), open = line.find('('), close = line.find(')');
    if (colon == std::string::npos || open == std::string::npos) continue;
    const std::string where = "line " + std::to_string(lineno);
    if (close == std::string::npos || close < open || colon > open) throw InputError(source, where, "expected 't: (action args) [d]'");
    Item it{};
    it.line = lineno;
    try {
      it.start = std::stod(line.substr(0, colon));
      const auto lb = line.find('[', close), rb = line.find(']', close);
      if (lb == std::string::npos || rb == std::string::npos) throw std::invalid_argument("duration");
      it.duration = std::stod(line.substr(lb + 1, rb - lb - 1));
    } catch (const std::exception&) {
      throw InputError(source, where, "cannot read the time or the [duration] of '" + line + "'");
    }
    std::istringstream words(line.substr(open + 1, close - open - 1));
    words >> it.name;
    for (std::string w; words >> w;) it.args.push_back(w);
    std::transform(it.name.begin(), it.name.end(), it.name.begin(), [](unsigned char c) { return std::tolower(c); });
    std::replace(it.name.begin(), it.name.end(), '.', '_');
    std::replace(it.name.begin(), it.name.end(), '-', '_');
    items.push_back(it);
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& x, const Item& y) { return x.start < y.start; });
  proto::NavigationPlan plan;
  plan.set_problem(problem.name());
  std::vector<proto::NavTrajectory> traj(problem.robots_size());
  std::vector<double> robot_end(problem.robots_size(), 0);
  for (int r = 0; r < problem.robots_size(); ++r) {
    traj[r].set_robot(problem.robots(r).name());
    auto* p = traj[r].add_points();
    p->set_t(0);
    p->set_x(problem.robots(r).start().x());
    p->set_y(problem.robots(r).start().y());
  }
  auto add_point = [](proto::NavTrajectory& t, double time, double x, double y) {
    auto* p = t.add_points();
    p->set_t(time);
    p->set_x(x);
    p->set_y(y);
  };
  for (const auto& it : items) {
    const std::string where = "line " + std::to_string(it.line);
    auto robot_of = [&](const std::string& name) {
      auto f = robots.find(name);
      if (f == robots.end()) throw InputError(source, where, "unknown robot '" + name + "'");
      return f->second;
    };
    auto* act = plan.add_actions();
    act->set_start(it.start);
    act->set_duration(it.duration);
    act->set_name(it.name);
    for (const auto& s : it.args) act->add_args(s);
    if (it.name.find("navigate") != std::string::npos) {
      if (it.args.size() < 3) throw InputError(source, where, "a navigation needs robot, from and to");
      const int r = robot_of(it.args[0]);
      auto c = conns.find({it.args[1], it.args[2]});
      if (c == conns.end())
        throw InputError(source, where, "no connection " + it.args[1] + " -> " + it.args[2] + " in the abstraction");
      auto& t = traj[r];
      const auto& last = t.points(t.points_size() - 1);
      const auto& nodes = reference.roadmap().nodes();
      const auto& path = c->second->path();
      if (path.empty() || path[0] >= nodes.size()) throw InputError(source, where, "connection without a roadmap path");
      const auto& p0 = nodes[path[0]];
      if (std::hypot(last.x() - p0.x(), last.y() - p0.y()) > 1e-6)
        throw InputError(source, where, "robot '" + it.args[0] + "' is not at " + it.args[1]);
      // Printed times have three decimals: start no earlier than the previous action ended,
      // and spread the path over the stated duration (or distance / speed when none).
      double time = std::max(it.start, last.t());
      add_point(t, time, p0.x(), p0.y());
      const double speed = robot_speed(problem.robots(r));
      double length = 0;
      for (int k = 1; k < path.size(); ++k)
        length += std::hypot(nodes[path[k]].x() - nodes[path[k - 1]].x(), nodes[path[k]].y() - nodes[path[k - 1]].y());
      const double scale = it.duration > 0 && length > 0 ? it.duration / length : 1.0 / speed;
      for (int k = 1; k < path.size(); ++k) {
        const auto& q0 = nodes[path[k - 1]];
        const auto& q1 = nodes[path[k]];
        time += std::hypot(q1.x() - q0.x(), q1.y() - q0.y()) * scale;
        add_point(t, time, q1.x(), q1.y());
      }
      robot_end[r] = std::max(robot_end[r], time);
    } else if (it.name == "do_task_single" || it.name == "do_task_double") {
      const bool dbl = it.name == "do_task_double";
      if (it.args.size() != (dbl ? 6u : 4u)) throw InputError(source, where, "wrong number of arguments for " + it.name);
      const std::string& goal = it.args[dbl ? 4 : 2];
      if (!goals.count(goal)) throw InputError(source, where, "unknown goal '" + goal + "'");
      std::string service = it.args[dbl ? 5 : 3];
      if (dbl && service.size() > 7 && service.substr(service.size() - 7) == "_double") service.resize(service.size() - 7);
      auto* task = plan.add_tasks();
      task->set_goal(goal);
      task->set_service(service);
      double start = it.start;
      for (int k = 0; k < (dbl ? 2 : 1); ++k) {
        const auto& t = traj[robot_of(it.args[2 * k])];
        start = std::max(start, t.points(t.points_size() - 1).t());
      }
      task->set_start(start);
      task->set_duration(it.duration);
      for (int k = 0; k < (dbl ? 2 : 1); ++k) {
        const int r = robot_of(it.args[2 * k]);
        task->add_robots(it.args[2 * k]);
        auto& t = traj[r];
        const auto& last = t.points(t.points_size() - 1);
        const double x = last.x(), y = last.y();
        add_point(t, start, x, y);
        add_point(t, start + it.duration, x, y);
        robot_end[r] = std::max(robot_end[r], start + it.duration);
      }
    }
  }
  double makespan = 0, soc = 0;
  for (int r = 0; r < problem.robots_size(); ++r) {
    *plan.add_trajectories() = traj[r];
    makespan = std::max(makespan, traj[r].points(traj[r].points_size() - 1).t());
    soc += robot_end[r];
  }
  plan.set_makespan(makespan);
  plan.set_sum_of_costs(soc);
  *plan.mutable_roadmap() = reference.roadmap();
  *plan.mutable_regions() = reference.regions();
  *plan.mutable_abstraction() = reference.abstraction();
  std::string listing;
  char buf[64];
  for (const auto& act : plan.actions()) {
    std::snprintf(buf, sizeof buf, "%.3f: (", act.start());
    listing += buf + act.name();
    for (const auto& s : act.args()) listing += " " + s;
    std::snprintf(buf, sizeof buf, ") [%.3f]\n", act.duration());
    listing += buf;
  }
  plan.set_listing(listing);
  return plan;
}

}  // namespace gtamp::nav
