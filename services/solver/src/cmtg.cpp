// Collaborative manipulation task graph (Alg. 1, ADDOBJECT) from the predicate table.
//
// Order (deterministic): targets in the given order; for each object, pick robots in scene
// order, their grasps in scene order, the same-robot action first, then handovers by place
// robot and grasp in scene order; blockers by ascending scene index, pick blockers recursed
// into before place blockers (Alg. 1, lines 28-36). A handover action records the lowest
// scene index among the handover points that enable it.
#include "gtamp/solver/cmtg.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "gtamp/core/error.hpp"

namespace gtamp {

std::vector<int> Cmtg::actions_of(int object) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < actions.size(); ++i)
    if (actions[i].object == object) out.push_back(static_cast<int>(i));
  return out;
}

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

template <typename Items>
std::string name_or_index(const Items& items, int i) {
  if (i >= 0 && i < static_cast<int>(items.size())) return items[static_cast<std::size_t>(i)].name;
  return std::to_string(i);
}

using Key3 = std::tuple<std::string, std::string, std::string>;
using Key4 = std::tuple<std::string, std::string, std::string, std::string>;
using Key5 = std::tuple<std::string, std::string, std::string, std::string, std::string>;

/// The predicate table indexed by name.
struct Predicates {
  std::set<Key3> pick;                                      ///< (object, robot, grasp)
  std::set<Key4> place;                                     ///< (object, region, robot, grasp)
  std::map<Key3, std::vector<std::string>> occludes_pick;   ///< (object, robot, grasp) -> occluders
  std::map<Key4, std::vector<std::string>> occludes_place;  ///< (object, region, robot, grasp) -> occluders
  std::map<Key5, std::vector<std::string>> handover;        ///< (object, R, g, R2, g2) -> points

  explicit Predicates(const proto::PredicateTable& t) {
    for (const auto& p : t.reachable_pick()) pick.emplace(p.object(), p.robot(), p.grasp());
    for (const auto& p : t.reachable_place()) place.emplace(p.object(), p.region(), p.robot(), p.grasp());
    for (const auto& p : t.occludes_pick()) occludes_pick[{p.object(), p.robot(), p.grasp()}].push_back(p.occluder());
    for (const auto& p : t.occludes_goal_place())
      occludes_place[{p.object(), p.region(), p.robot(), p.grasp()}].push_back(p.occluder());
    for (const auto& h : t.enable_goal_handover())
      handover[{h.object(), h.pick_robot(), h.pick_grasp(), h.place_robot(), h.place_grasp()}].push_back(
          h.handover_point());
  }
};

class Builder {
 public:
  Builder(const Scene& scene, const proto::PredicateTable& table, const std::vector<int>& excluded)
      : scene_(scene), predicates_(table), excluded_(excluded.begin(), excluded.end()) {
    graph_.robot_count = static_cast<int>(scene.robots().size());
  }

  void add_target(int m) {
    if (excluded_.count(m)) return;
    if (std::find(graph_.targets.begin(), graph_.targets.end(), m) == graph_.targets.end()) graph_.targets.push_back(m);
    add_object(m);
  }

  Cmtg take() { return std::move(graph_); }

 private:
  /// Scene indices of the named movable occluders but `m`, ascending. Sets `excluded_hit`
  /// when one of them is in `excluded`.
  std::vector<int> blockers(const std::vector<std::string>* names, int m, bool& excluded_hit) const {
    std::vector<int> out;
    if (names == nullptr) return out;
    for (const auto& name : *names) {
      const int j = scene_.find_object(name);
      if (j < 0 || j == m || !scene_.objects()[static_cast<std::size_t>(j)].movable) continue;
      if (excluded_.count(j)) excluded_hit = true;
      out.push_back(j);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  int handover_point(const std::vector<std::string>& names) const {
    int best = -1;
    for (const auto& name : names) {
      const int h = scene_.find_handover(name);
      if (h >= 0 && (best < 0 || h < best)) best = h;
    }
    return best;
  }

  void add_object(int m) {
    if (excluded_.count(m) || !nodes_.insert(m).second) return;  // lines 2-3
    graph_.objects.push_back(m);                                 // line 4
    const int goal_region = scene_.goal_region(m);
    const bool goal = goal_region >= 0;
    const int region = goal ? goal_region : scene_.initial_region(m);  // lines 5-8
    if (region < 0) return;
    const std::string& object = scene_.objects()[static_cast<std::size_t>(m)].name;
    const std::string& region_name = scene_.regions()[static_cast<std::size_t>(region)].name;
    const auto& robots = scene_.robots();

    for (int r = 0; r < static_cast<int>(robots.size()); ++r) {  // line 9
      const std::string& robot = robots[static_cast<std::size_t>(r)].name;
      for (const auto& g : scene_.grasps(r, m)) {  // line 10
        std::vector<CmtgAction> found;
        if (!predicates_.pick.count({object, robot, g.name})) continue;  // line 12
        auto make = [&](int place_robot, const std::string& place_grasp) {
          CmtgAction a;
          a.object = m;
          a.region = region;
          a.pick_robot = r;
          a.place_robot = place_robot;
          a.pick_grasp = g.name;
          a.place_grasp = place_grasp;
          return a;
        };
        if (predicates_.place.count({object, region_name, robot, g.name})) found.push_back(make(r, g.name));  // 13-14
        if (goal) {  // lines 15-20
          for (int r2 = 0; r2 < static_cast<int>(robots.size()); ++r2) {
            if (r2 == r) continue;
            const std::string& robot2 = robots[static_cast<std::size_t>(r2)].name;
            for (const auto& g2 : scene_.grasps(r2, m)) {
              const auto it = predicates_.handover.find({object, robot, g.name, robot2, g2.name});
              if (it == predicates_.handover.end()) continue;
              if (!predicates_.place.count({object, region_name, robot2, g2.name})) continue;
              CmtgAction a = make(r2, g2.name);
              a.handover_point = handover_point(it->second);
              found.push_back(std::move(a));
            }
          }
        }
        for (auto& a : found) {  // lines 21-36
          // An object of `excluded` moves only in the grounded sequence that follows, so it
          // stands in place while this graph's actions run: an action it blocks is left out.
          bool excluded_hit = false;
          const auto pick_it = predicates_.occludes_pick.find({object, robot, a.pick_grasp});
          a.pick_blockers =
              blockers(pick_it == predicates_.occludes_pick.end() ? nullptr : &pick_it->second, m, excluded_hit);
          if (goal) {
            const std::string& place_robot = robots[static_cast<std::size_t>(a.place_robot)].name;
            const auto place_it = predicates_.occludes_place.find({object, region_name, place_robot, a.place_grasp});
            a.place_blockers =
                blockers(place_it == predicates_.occludes_place.end() ? nullptr : &place_it->second, m, excluded_hit);
          }
          if (excluded_hit) continue;
          const std::vector<int> pick_blockers = a.pick_blockers, place_blockers = a.place_blockers;
          graph_.actions.push_back(std::move(a));  // before recursing: indices stay stable
          for (int j : pick_blockers) add_object(j);
          for (int j : place_blockers) add_object(j);
        }
      }
    }
  }

  const Scene& scene_;
  Predicates predicates_;
  std::set<int> excluded_;
  std::set<int> nodes_;
  Cmtg graph_;
};

}  // namespace

std::string Cmtg::to_dot(const Scene& scene) const {
  const std::set<int> target_set(targets.begin(), targets.end());
  std::ostringstream dot;
  dot << "digraph CMTG {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  for (int m : objects) {
    dot << "  o" << m << " [label=" << quoted(name_or_index(scene.objects(), m))
        << ", shape=circle, style=filled, fillcolor=" << (target_set.count(m) ? "red" : "white") << "];\n";
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const auto& a = actions[i];
    const std::string label = name_or_index(scene.objects(), a.object) + " " +
                              name_or_index(scene.robots(), a.pick_robot) + "->" +
                              name_or_index(scene.robots(), a.place_robot) + " " + a.pick_grasp + "/" + a.place_grasp;
    dot << "  a" << i << " [label=" << quoted(label) << ", shape=box, style=rounded];\n";
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const auto& a = actions[i];
    dot << "  o" << a.object << " -> a" << i << " [color=yellow];\n";
    for (int m : a.pick_blockers) dot << "  a" << i << " -> o" << m << " [color=blue];\n";
    for (int m : a.place_blockers) dot << "  a" << i << " -> o" << m << " [color=purple];\n";
  }
  dot << "}\n";
  return dot.str();
}

bool goal_met_at_start(const Scene& scene, int object) {
  const int region = scene.goal_region(object);
  if (region < 0) return false;
  const ObjectInfo& o = scene.objects()[static_cast<std::size_t>(object)];
  return scene.regions()[static_cast<std::size_t>(region)].contains(o.shape, o.pose);
}

std::vector<int> open_goal_objects(const Scene& scene) {
  std::vector<int> out;
  for (const auto& [o, r] : scene.goal())
    if (!goal_met_at_start(scene, o) && std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
  return out;
}

Cmtg build_cmtg(const Scene& scene, const proto::PredicateTable& predicates, const std::vector<int>& targets,
                const std::vector<int>& excluded) {
  for (const auto* list : {&targets, &excluded})
    for (int m : *list)
      if (m < 0 || m >= static_cast<int>(scene.objects().size()) ||
          !scene.objects()[static_cast<std::size_t>(m)].movable)
        throw InputError(scene.source(), list == &targets ? "targets" : "excluded",
                         "object " + std::to_string(m) + " is not a movable object of the problem");
  Builder builder(scene, predicates, excluded);
  for (int m : targets) builder.add_target(m);
  return builder.take();
}

}  // namespace gtamp
