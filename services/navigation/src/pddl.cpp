#include "gtamp/navigation/pddl.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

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
         "                 (" +
         release +
         " (vertex_free ?from))\n"
         "                 (at end (not (vertex_free ?to)))\n"
         "                 (at end (at ?r ?to))" +
         extra_eff + "))\n\n";
}

}  // namespace

std::string pddl_domain(bool late) {
  std::string d = std::string("; CBTAMP weld/bolt navigation domain, ") + (late ? "late" : "early") +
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
  d += nav_action(
      "entry_to_col_navigate", "?r - robot ?from - entry_way ?to - col_way ?e - gate ?c - region",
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

namespace {

bool symbol_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool is_double(const proto::NavGoal& g, int i) {
  return i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK;
}

/// The form of the waypoint, gate and region names (wp12, e3, c0), kept for them whatever
/// the abstraction holds.
bool generated_name(const std::string& s) {
  const std::string l = lower(s);
  const std::size_t digits = l.rfind("wp", 0) == 0 ? 2 : (l[0] == 'e' || l[0] == 'c' ? 1 : 0);
  return digits > 0 && l.size() > digits &&
         std::all_of(l.begin() + static_cast<long>(digits), l.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

bool legal_pddl_symbol(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), symbol_char);
}

PddlSymbols::PddlSymbols(const proto::NavigationProblem& problem, const proto::NavAbstraction& a) {
  // Taken before any name: the waypoints, gates and regions, the domain's names and keywords.
  for (const auto& w : a.waypoints()) taken_.insert(lower(w.name()));
  for (int g = 0; g < a.gates_size(); ++g) taken_.insert("e" + std::to_string(g));
  for (int r = 0; r < a.num_regions(); ++r) taken_.insert("c" + std::to_string(r));
  for (const char* k :
       {"cbtamp",   "object",  "waypoint",   "robot",     "job",         "jobtype",     "region", "gate",
        "free_way", "col_way", "normal_way", "entry_way", "single_task", "double_task", "and",    "or",
        "not",      "imply",   "forall",     "exists",    "either",      "at",          "over",   "all",
        "start",    "end",     "define",     "domain",    "problem"})
    taken_.insert(k);
  problem_ = make(problem.name().empty() ? "cbtamp-problem" : problem.name(), "p_");
  for (const auto& r : problem.robots()) add(robots_, r.name(), "r_");
  for (const auto& g : problem.goals()) add(goals_, g.name(), "g_");
  for (bool dbl : {false, true})
    for (const auto& g : problem.goals())
      for (int i = 0; i < g.services_size(); ++i)
        if (is_double(g, i) == dbl && !jobtypes_[dbl].symbol.count(g.services(i)))
          add(jobtypes_[dbl], g.services(i), "s_", dbl ? "_double" : "");
}

std::string PddlSymbols::make(const std::string& name, const std::string& prefix) {
  std::string s = name;
  for (char& c : s)
    if (!symbol_char(c)) c = '_';
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = prefix + s;
  const std::string base = s;
  for (int k = 2; taken_.count(lower(s)) || generated_name(s); ++k) s = base + "_" + std::to_string(k);
  taken_.insert(lower(s));
  return s;
}

void PddlSymbols::add(Table& table, const std::string& name, const std::string& prefix, const std::string& suffix) {
  const std::string symbol = make(name + suffix, prefix);
  table.symbol[name] = symbol;
  table.name[lower(symbol)] = name;
}

const std::string& PddlSymbols::Table::of(const std::string& original) const { return symbol.at(original); }

const std::string* PddlSymbols::Table::find(const std::string& written) const {
  auto it = name.find(lower(written));
  if (it != name.end()) return &it->second;
  auto same = symbol.find(written);  // the original name (the planner's own listing)
  return same != symbol.end() ? &same->first : nullptr;
}

std::string pddl_problem(const proto::NavigationProblem& problem, const proto::NavAbstraction& a) {
  const PddlSymbols sym(problem, a);
  std::ostringstream o;
  o << "; written by gtamp from the waypoint abstraction of " << problem.name() << "\n";
  o << "(define (problem " << sym.problem() << ")\n(:domain cbtamp)\n(:objects\n";
  for (const char* kind : {"normal_way", "entry_way", "col_way"}) {
    std::string names;
    for (const auto& w : a.waypoints())
      if (w.kind() == kind) names += " " + w.name();
    if (!names.empty()) o << "   " << names << " - " << kind << "\n";
  }
  o << "  ";
  for (const auto& r : problem.robots()) o << " " << sym.robot(r.name());
  o << " - robot\n  ";
  for (const auto& g : problem.goals()) o << " " << sym.goal(g.name());
  o << " - job\n";
  std::set<std::string> single, dbl;
  for (const auto& g : problem.goals())
    for (int i = 0; i < g.services_size(); ++i) (is_double(g, i) ? dbl : single).insert(g.services(i));
  if (!single.empty()) {
    o << "  ";
    for (const auto& s : single) o << " " << sym.jobtype(s, false);
    o << " - single_task\n";
  }
  if (!dbl.empty()) {
    o << "  ";
    for (const auto& s : dbl) o << " " << sym.jobtype(s, true);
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
    o << "  (at " << sym.robot(r.name()) << " " << w << ")\n";
    occupied.insert(w);
    if (region_of[w] >= 0) held.insert(region_of[w]);
  }
  for (const auto& w : a.waypoints())
    if (!occupied.count(w.name())) o << "  (vertex_free " << w.name() << ")\n";
  for (int r = 0; r < a.num_regions(); ++r)
    if (!held.count(r)) o << "  (token c" << r << ")\n";
  for (int g = 0; g < a.gates_size(); ++g)
    o << "  (gate_of e" << g << " " << a.gates(g).entry() << " " << a.gates(g).col() << " c" << a.gates(g).region()
      << ")\n";
  char buf[64];
  for (const auto& c : a.connections()) {
    std::snprintf(buf, sizeof buf, "%.3f", c.distance());
    o << "  (connected " << c.from() << " " << c.to() << ") (= (distance " << c.from() << " " << c.to() << ") " << buf
      << ")\n";
  }
  for (const auto& g : problem.goals()) {
    const std::string& job = sym.goal(g.name());
    o << "  (work_free " << job << ")";
    std::stringstream ws(a.goal_at().at(g.name()));
    std::string w;
    while (std::getline(ws, w, ',')) o << " (located " << job << " " << w << ")";
    for (int i = 0; i < g.services_size(); ++i)
      o << " (isJobOfType " << job << " " << sym.jobtype(g.services(i), is_double(g, i)) << ")";
    for (int k = 0; k < g.before_size(); ++k) {
      auto type_of = [&](const std::string& s) {
        for (int i = 0; i < g.services_size(); ++i)
          if (g.services(i) == s) return sym.jobtype(s, is_double(g, i));
        return s;
      };
      o << " (before " << job << " " << type_of(g.before(k)) << " " << type_of(g.after(k)) << ")";
    }
    o << "\n";
  }
  for (const auto& r : problem.robots()) {
    std::snprintf(buf, sizeof buf, "%.3f", robot_speed(r));
    o << "  (= (velocity " << sym.robot(r.name()) << ") " << buf << ")\n";
    for (int i = 0; i < r.services_size(); ++i)
      for (bool d : {false, true}) {
        if (!(d ? dbl : single).count(r.services(i))) continue;
        std::snprintf(buf, sizeof buf, "%.3f", r.action_costs(i));
        const std::string& type = sym.jobtype(r.services(i), d);
        o << "  (can_perform " << sym.robot(r.name()) << " " << type << ") (= (task_duration " << sym.robot(r.name())
          << " " << type << ") " << buf << ")\n";
      }
  }
  o << ")\n(:goal (and";
  for (const auto& g : problem.goals())
    for (int i = 0; i < g.services_size(); ++i)
      o << " (finish " << sym.goal(g.name()) << " " << sym.jobtype(g.services(i), is_double(g, i)) << ")";
  o << "))\n(:metric minimize (total-time))\n)\n";
  return o.str();
}

namespace {

// One action line of an OPTIC plan: `t: (name args...) [d]`; names in lower case.
struct PlanLine {
  double start = 0, duration = 0;
  std::string name;
  std::vector<std::string> args;
  int line = 0;
  std::string service;  // a task's service (resolved from its job type)
};

std::vector<PlanLine> read_plan_lines(const std::string& text, const std::string& source) {
  std::vector<PlanLine> items;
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
    if (close == std::string::npos || close < open || colon > open)
      throw InputError(source, where, "expected 't: (action args) [d]'");
    PlanLine it;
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
    it.name = lower(it.name);
    std::replace(it.name.begin(), it.name.end(), '.', '_');
    std::replace(it.name.begin(), it.name.end(), '-', '_');
    items.push_back(it);
  }
  return items;
}

// The actions of pddl_domain and the types of their parameters.
struct Signature {
  const char* name;
  std::vector<const char*> types;
};

const std::vector<Signature>& domain_actions() {
  static const std::vector<Signature> actions = {
      {"normal_navigate", {"robot", "free_way", "free_way"}},
      {"col_navigate", {"robot", "col_way", "col_way"}},
      {"entry_to_col_navigate", {"robot", "entry_way", "col_way", "gate", "region"}},
      {"col_to_entry_navigate", {"robot", "col_way", "entry_way", "gate", "region"}},
      {"do_task_single", {"robot", "waypoint", "job", "single_task"}},
      {"do_task_double", {"robot", "waypoint", "robot", "waypoint", "job", "double_task"}}};
  return actions;
}

std::string parameters_of(const Signature& s) {
  std::string out;
  for (const char* t : s.types) out += std::string(out.empty() ? "" : " ") + t;
  return out;
}

// Checks plan lines against the domain and the static facts of the PDDL problem written from
// `reference`, and puts the problem's names in place of the symbols.
class DomainCheck {
 public:
  DomainCheck(const proto::NavigationProblem& problem, const proto::NavigationPlan& reference, std::string source)
      : problem_(problem), a_(reference.abstraction()), symbols_(problem, a_), source_(std::move(source)) {
    for (const auto& w : a_.waypoints()) kinds_[lower(w.name())] = w.kind();
    for (const auto& c : a_.connections()) connected_.insert({lower(c.from()), lower(c.to())});
  }

  void check(PlanLine& it) const {
    const Signature* sig = nullptr;
    for (const auto& s : domain_actions())
      if (it.name == s.name) sig = &s;
    if (!sig) reject(it, "'" + it.name + "' is not an action of the domain");
    if (it.args.size() != sig->types.size())
      reject(it, it.name + " takes " + std::to_string(sig->types.size()) + " arguments (" + parameters_of(*sig) +
                     "), got " + std::to_string(it.args.size()));
    for (std::size_t k = 0; k < it.args.size(); ++k)
      if (!has_type(it.args[k], sig->types[k]))
        reject(it, "argument " + std::to_string(k + 1) + " '" + it.args[k] + "' of " + it.name + " is not a " +
                       sig->types[k]);
    if (it.name.find("navigate") != std::string::npos)
      check_move(it);
    else
      check_task(it);
    for (std::size_t k = 0; k < it.args.size(); ++k) rename(it, k, sig->types[k]);
  }

 private:
  [[noreturn]] void reject(const PlanLine& it, const std::string& msg) const {
    std::string action = it.name;
    for (const auto& a : it.args) action += " " + a;
    throw InputError(source_, "line " + std::to_string(it.line), "(" + action + "): " + msg);
  }

  static int index_of(const std::string& arg, char prefix, int count) {
    if (arg.size() < 2 || std::tolower(static_cast<unsigned char>(arg[0])) != prefix) return -1;
    if (!std::all_of(arg.begin() + 1, arg.end(), [](unsigned char c) { return std::isdigit(c); })) return -1;
    const int k = std::stoi(arg.substr(1));
    return k < count ? k : -1;
  }

  std::string kind(const std::string& arg) const {
    auto it = kinds_.find(lower(arg));
    return it == kinds_.end() ? std::string() : it->second;
  }

  bool has_type(const std::string& arg, const std::string& type) const {
    if (type == "robot") return symbols_.robots().find(arg) != nullptr;
    if (type == "job") return symbols_.goals().find(arg) != nullptr;
    if (type == "single_task") return symbols_.jobtypes(false).find(arg) != nullptr;
    if (type == "double_task") return symbols_.jobtypes(true).find(arg) != nullptr;
    if (type == "gate") return index_of(arg, 'e', a_.gates_size()) >= 0;
    if (type == "region") return index_of(arg, 'c', a_.num_regions()) >= 0;
    const std::string k = kind(arg);
    if (type == "waypoint") return !k.empty();
    if (type == "free_way") return k == "normal_way" || k == "entry_way";
    return k == type;  // col_way, entry_way
  }

  void check_move(const PlanLine& it) const {
    const std::string &from = it.args[1], &to = it.args[2];
    if (!connected_.count({lower(from), lower(to)}))
      reject(it, "(connected " + from + " " + to + ") is not in the problem");
    if (it.args.size() < 5) return;
    const bool in = it.name == "entry_to_col_navigate";
    const auto& gate = a_.gates(index_of(it.args[3], 'e', a_.gates_size()));
    const std::string& entry = in ? from : to;
    const std::string& col = in ? to : from;
    if (lower(gate.entry()) != lower(entry) || lower(gate.col()) != lower(col) ||
        gate.region() != index_of(it.args[4], 'c', a_.num_regions()))
      reject(it, "(gate_of " + it.args[3] + " " + entry + " " + col + " " + it.args[4] + ") is not in the problem");
  }

  void check_task(PlanLine& it) const {
    const bool dbl = it.name == "do_task_double";
    const std::string& goal_name = *symbols_.goals().find(it.args[dbl ? 4 : 2]);
    it.service = *symbols_.jobtypes(dbl).find(it.args[dbl ? 5 : 3]);
    const proto::NavGoal* goal = nullptr;
    for (const auto& g : problem_.goals())
      if (g.name() == goal_name) goal = &g;
    bool typed = false;
    for (int i = 0; i < goal->services_size(); ++i)
      typed = typed || (goal->services(i) == it.service && is_double(*goal, i) == dbl);
    if (!typed)
      reject(it, "(isJobOfType " + it.args[dbl ? 4 : 2] + " " + it.args[dbl ? 5 : 3] + ") is not in the problem");
    std::set<std::string> located;
    std::stringstream ws(a_.goal_at().at(goal_name));
    for (std::string w; std::getline(ws, w, ',');) located.insert(lower(w));
    for (int k = 0; k < (dbl ? 2 : 1); ++k) {
      const std::string& robot_name = *symbols_.robots().find(it.args[2 * k]);
      for (const auto& r : problem_.robots())
        if (r.name() == robot_name && service_cost(r, it.service) < 0)
          reject(it, "robot '" + it.args[2 * k] + "' cannot perform " + it.args[dbl ? 5 : 3]);
      if (!located.count(lower(it.args[2 * k + 1])))
        reject(it, "(located " + it.args[dbl ? 4 : 2] + " " + it.args[2 * k + 1] + ") is not in the problem");
    }
    if (dbl && (*symbols_.robots().find(it.args[0]) == *symbols_.robots().find(it.args[2]) ||
                lower(it.args[1]) == lower(it.args[3])))
      reject(it, "a double task needs two robots at two waypoints");
  }

  void rename(PlanLine& it, std::size_t k, const std::string& type) const {
    if (type == "robot")
      it.args[k] = *symbols_.robots().find(it.args[k]);
    else if (type == "job")
      it.args[k] = *symbols_.goals().find(it.args[k]);
    else if (type == "single_task" || type == "double_task")
      it.args[k] = it.service;
    else
      it.args[k] = lower(it.args[k]);
  }

  const proto::NavigationProblem& problem_;
  const proto::NavAbstraction& a_;
  const PddlSymbols symbols_;
  const std::string source_;
  std::map<std::string, std::string> kinds_;  // lower-case waypoint name -> kind
  std::set<std::pair<std::string, std::string>> connected_;
};

}  // namespace

proto::NavigationPlan import_optic_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& reference,
                                        const std::string& text, const std::string& source) {
  const auto& a = reference.abstraction();
  std::map<std::pair<std::string, std::string>, const proto::NavConnection*> conns;
  for (const auto& c : a.connections()) conns[{lower(c.from()), lower(c.to())}] = &c;
  std::map<std::string, int> robots;
  for (int r = 0; r < problem.robots_size(); ++r) robots[problem.robots(r).name()] = r;
  std::vector<PlanLine> items = read_plan_lines(text, source);
  const DomainCheck domain(problem, reference, source);
  for (auto& it : items) domain.check(it);
  std::stable_sort(items.begin(), items.end(), [](const PlanLine& x, const PlanLine& y) { return x.start < y.start; });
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
    auto* act = plan.add_actions();
    act->set_start(it.start);
    act->set_duration(it.duration);
    act->set_name(it.name);
    for (const auto& s : it.args) act->add_args(s);
    if (it.name.find("navigate") != std::string::npos) {
      const int r = robots.at(it.args[0]);
      const auto* c = conns.at({it.args[1], it.args[2]});
      auto& t = traj[r];
      const auto& last = t.points(t.points_size() - 1);
      const auto& nodes = reference.roadmap().nodes();
      const auto& path = c->path();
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
      continue;
    }
    const bool dbl = it.name == "do_task_double";
    auto* task = plan.add_tasks();
    task->set_goal(it.args[dbl ? 4 : 2]);
    task->set_service(it.service);
    double start = it.start;
    for (int k = 0; k < (dbl ? 2 : 1); ++k) {
      const auto& t = traj[robots.at(it.args[2 * k])];
      start = std::max(start, t.points(t.points_size() - 1).t());
    }
    task->set_start(start);
    task->set_duration(it.duration);
    for (int k = 0; k < (dbl ? 2 : 1); ++k) {
      const int r = robots.at(it.args[2 * k]);
      task->add_robots(it.args[2 * k]);
      auto& t = traj[r];
      const auto& last = t.points(t.points_size() - 1);
      const double x = last.x(), y = last.y();
      add_point(t, start, x, y);
      add_point(t, start + it.duration, x, y);
      robot_end[r] = std::max(robot_end[r], start + it.duration);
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

namespace gtamp::nav::detail {

void use_pddl_symbols(const proto::NavigationProblem& problem, proto::NavigationPlan& plan) {
  const PddlSymbols sym(problem, plan.abstraction());
  for (auto& act : *plan.mutable_actions()) {
    const bool task = act.name().rfind("do_task", 0) == 0, dbl = act.name() == "do_task_double";
    for (int k = 0; k < act.args_size(); ++k) {
      std::string& arg = *act.mutable_args(k);
      const bool robot_arg = k == 0 || (dbl && k == 2);
      if (robot_arg)
        arg = sym.robot(arg);
      else if (task && k == act.args_size() - 2)
        arg = sym.goal(arg);
      else if (task && k == act.args_size() - 1)
        arg = sym.jobtype(arg, dbl);
    }
  }
}

}  // namespace gtamp::nav::detail
