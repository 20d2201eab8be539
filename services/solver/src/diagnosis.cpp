// Why a goal object has no task skeleton, from its CMTG and the predicate table.
//
// An object is certainly immovable ("dead") when it has no action in the graph, or when every
// action of it has a dead blocker: a dead blocker never moves, so none of those actions can
// run. The dead set is the least fixed point of that rule. Cycles of blockers that can each be
// moved are left to the MIP, so the rule never rejects a goal object that has a skeleton.
#include "gtamp/solver/diagnosis.hpp"

#include <algorithm>
#include <set>
#include <tuple>

#include "gtamp/solver/cmtg.hpp"

namespace gtamp {
namespace {

std::string join(const std::vector<std::string>& items, const std::string& last = " and ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last : ", ";
    out += items[i];
  }
  return out;
}

class Diagnoser {
 public:
  Diagnoser(const Scene& scene, const proto::PredicateTable& table) : scene_(scene), table_(table) {}

  GoalDiagnosis run(const std::vector<int>& goals) {
    for (int g : goals) {
      const Cmtg graph = build_cmtg(scene_, table_, {g});
      const std::set<int> dead = dead_objects(graph);
      if (!dead.count(g)) continue;
      GoalDiagnosis d;
      d.object = g;
      const std::string head = "goal object " + object_name(g) + " (to " + region_name(scene_.goal_region(g)) + "): ";
      if (graph.actions_of(g).empty()) {
        const auto [reason, why] = no_action(g);
        d.reason = reason;
        d.message = head + why;
      } else {
        d.reason = proto::NO_PLAN_BLOCKED_BY_IMMOVABLE;
        d.message = head + blocked(graph, dead, g, 0);
      }
      return d;
    }
    return {};
  }

 private:
  const std::string& object_name(int o) const { return scene_.objects()[static_cast<std::size_t>(o)].name; }
  const std::string& robot_name(int r) const { return scene_.robots()[static_cast<std::size_t>(r)].name; }
  std::string region_name(int r) const {
    return r < 0 ? "no region" : scene_.regions()[static_cast<std::size_t>(r)].name;
  }
  const std::string& handover_name(int h) const { return scene_.handover_points()[static_cast<std::size_t>(h)].name; }
  int robot_count() const { return static_cast<int>(scene_.robots().size()); }

  static std::set<int> dead_objects(const Cmtg& graph) {
    std::set<int> dead;
    for (int m : graph.objects)
      if (graph.actions_of(m).empty()) dead.insert(m);
    for (bool changed = true; changed;) {
      changed = false;
      for (int m : graph.objects) {
        if (dead.count(m)) continue;
        bool all_blocked = true;
        for (int a : graph.actions_of(m)) all_blocked = all_blocked && dead_blocker(graph, dead, a) >= 0;
        if (all_blocked) dead.insert(m), changed = true;
      }
    }
    return dead;
  }

  /// A dead blocker of action `a` (the lowest scene index), or -1.
  static int dead_blocker(const Cmtg& graph, const std::set<int>& dead, int a) {
    const CmtgAction& act = graph.actions[static_cast<std::size_t>(a)];
    int best = -1;
    for (const auto* list : {&act.pick_blockers, &act.place_blockers})
      for (int b : *list)
        if (dead.count(b) && (best < 0 || b < best)) best = b;
    return best;
  }

  std::vector<int> robots_with_grasps(int o) const {
    std::vector<int> out;
    for (int r = 0; r < robot_count(); ++r)
      if (!scene_.grasps(r, o).empty()) out.push_back(r);
    return out;
  }
  std::vector<int> pick_robots(int o) const {
    std::set<int> out;
    for (const auto& p : table_.reachable_pick())
      if (p.object() == object_name(o)) out.insert(scene_.find_robot(p.robot()));
    out.erase(-1);
    return {out.begin(), out.end()};
  }
  std::vector<int> place_robots(int o, int region) const {
    std::set<int> out;
    for (const auto& p : table_.reachable_place())
      if (p.object() == object_name(o) && p.region() == region_name(region)) out.insert(scene_.find_robot(p.robot()));
    out.erase(-1);
    return {out.begin(), out.end()};
  }
  std::vector<std::string> robot_names(const std::vector<int>& robots) const {
    std::vector<std::string> out;
    for (int r : robots) out.push_back(robot_name(r));
    return out;
  }
  bool reaches_handover(int o, int robot, int point) const {
    for (const auto& h : table_.handover_reach())
      if (h.object() == object_name(o) && h.robot() == robot_name(robot) && h.handover_point() == handover_name(point))
        return true;
    return false;
  }
  bool handover_enabled(int o, int from, int to, int point) const {
    for (const auto& h : table_.enable_goal_handover())
      if (h.object() == object_name(o) && h.pick_robot() == robot_name(from) && h.place_robot() == robot_name(to) &&
          h.handover_point() == handover_name(point))
        return true;
    return false;
  }

  /// Why object `o` has no action in its CMTG: its reason and the explanation.
  std::pair<proto::NoPlanReason, std::string> no_action(int o) const {
    const ObjectInfo& info = scene_.objects()[static_cast<std::size_t>(o)];
    const int goal_region = scene_.goal_region(o);
    const int region = goal_region >= 0 ? goal_region : scene_.initial_region(o);
    const auto grasping = robots_with_grasps(o);
    if (grasping.empty())
      return {proto::NO_PLAN_GOAL_OUT_OF_REACH, "no robot has a grasp for its class '" + info.object_class + "'"};
    if (region < 0)
      return {proto::NO_PLAN_GOAL_OUT_OF_REACH, "it stands in no region, so there is no region to relocate it within"};
    const auto pick = pick_robots(o);
    const std::string in_region =
        goal_region >= 0 ? "in its goal region " + region_name(region) : "at a place in region " + region_name(region);
    if (pick.empty())
      return {proto::NO_PLAN_GOAL_OUT_OF_REACH, "no robot reaches it at its pose (robots with grasps for its class: " +
                                                    join(robot_names(grasping)) + ")"};
    const auto place = place_robots(o, region);
    if (place.empty())
      return {proto::NO_PLAN_GOAL_OUT_OF_REACH,
              "no robot reaches it " + in_region +
                  " (robots with grasps for its class: " + join(robot_names(grasping)) + ")"};
    const std::string who = join(robot_names(pick)) + (pick.size() == 1 ? " reaches" : " reach") +
                            " it at its pose and " + join(robot_names(place)) + " " + in_region;
    if (goal_region < 0)
      return {proto::NO_PLAN_GOAL_OUT_OF_REACH,
              who + ", but no robot does both with one grasp (an object outside the goal is not handed over)"};
    const std::vector<int> points = scene_.handovers_for(o);
    if (points.empty())
      return {proto::NO_PLAN_NO_HANDOVER,
              who + ", but no robot does both with one grasp and no handover point takes objects of class '" +
                  info.object_class + "'"};
    std::vector<std::string> per_point;
    for (int h : points) {
      std::vector<std::string> pairs;
      for (int p : pick)
        for (int q : place) {
          if (p == q) continue;
          const bool rp = reaches_handover(o, p, h), rq = reaches_handover(o, q, h);
          std::string why;
          if (!rp && !rq)
            why = "neither " + robot_name(p) + " nor " + robot_name(q) + " reaches it there";
          else if (!rp)
            why = robot_name(p) + " does not reach it there";
          else if (!rq)
            why = robot_name(q) + " does not reach it there";
          else if (!handover_enabled(o, p, q, h))
            why = robot_name(p) + " and " + robot_name(q) + " reach it there but collide with each other or the object";
          else
            why = "the grasps " + robot_name(p) + " and " + robot_name(q) +
                  " hand it over with are not those they pick and place it with";
          pairs.push_back(why);
        }
      if (pairs.empty()) pairs.push_back("no pair of different robots to hand over between");
      per_point.push_back(handover_name(h) + " (" + join(pairs, "; ") + ")");
    }
    return {
        proto::NO_PLAN_NO_HANDOVER,
        who + ", but no robot does both with one grasp and no handover point works for them: " + join(per_point, "; ")};
  }

  /// Why the actions of `o` (which has some) are all blocked, naming the dead blockers.
  std::string blocked(const Cmtg& graph, const std::set<int>& dead, int o, int depth) const {
    std::vector<int> blockers;
    for (int a : graph.actions_of(o)) {
      const int b = dead_blocker(graph, dead, a);
      if (b >= 0 && std::find(blockers.begin(), blockers.end(), b) == blockers.end()) blockers.push_back(b);
    }
    std::sort(blockers.begin(), blockers.end());
    std::vector<std::string> names, reasons;
    for (int b : blockers) {
      names.push_back(object_name(b));
      std::string why;
      if (graph.actions_of(b).empty())
        why = no_action(b).second;
      else if (depth < 3)
        why = blocked(graph, dead, b, depth + 1);
      else
        why = "it is blocked in turn";
      reasons.push_back(object_name(b) + " cannot be moved: " + why);
    }
    const std::string ways = graph.actions_of(o).size() == 1 ? "its only way to be moved" : "every way to move it";
    return ways + " (" + std::to_string(graph.actions_of(o).size()) + " pick-and-place or handover action" +
           (graph.actions_of(o).size() == 1 ? "" : "s") + ") is blocked by " + join(names, " or ") + "; " +
           join(reasons, "; ");
  }

  const Scene& scene_;
  const proto::PredicateTable& table_;
};

}  // namespace

GoalDiagnosis diagnose_goals(const Scene& scene, const proto::PredicateTable& predicates,
                             const std::vector<int>& goals) {
  return Diagnoser(scene, predicates).run(goals);
}

}  // namespace gtamp
