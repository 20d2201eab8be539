#include "gtamp/baselines/catalogue.hpp"

#include <set>

#include "gtamp/validator/validator.hpp"

namespace gtamp {

ActionCatalogue reachability_catalogue(const Scene& scene, const proto::PredicateTable& predicates) {
  proto::PredicateTable reach = predicates;
  reach.clear_occludes_pick();
  reach.clear_occludes_goal_place();
  ActionCatalogue c;
  c.graph = build_cmtg(scene, reach, scene.movable_objects());
  c.by_object.assign(scene.objects().size(), {});
  for (std::size_t i = 0; i < c.graph.actions.size(); ++i)
    c.by_object[static_cast<std::size_t>(c.graph.actions[i].object)].push_back(static_cast<int>(i));
  return c;
}

namespace {

void enumerate(const ActionCatalogue& c, const std::vector<int>& objects, std::size_t i, std::set<int>& robots,
               std::vector<int>& current, std::vector<std::vector<int>>& out, std::size_t limit, bool& truncated) {
  if (truncated) return;
  if (i == objects.size()) {
    if (current.empty()) return;
    if (out.size() >= limit) {
      truncated = true;
      return;
    }
    out.push_back(current);
    return;
  }
  enumerate(c, objects, i + 1, robots, current, out, limit, truncated);  // object i waits
  for (int a : c.actions_of(objects[i])) {
    const CmtgAction& act = c.action(a);
    if (robots.count(act.pick_robot) || robots.count(act.place_robot)) continue;
    robots.insert(act.pick_robot);
    robots.insert(act.place_robot);
    current.push_back(a);
    enumerate(c, objects, i + 1, robots, current, out, limit, truncated);
    current.pop_back();
    robots.erase(act.pick_robot);
    robots.erase(act.place_robot);
  }
}

}  // namespace

std::vector<std::vector<int>> joint_actions(const ActionCatalogue& catalogue, const std::vector<int>& objects,
                                            std::size_t limit, bool* truncated) {
  std::vector<std::vector<int>> out;
  std::set<int> robots;
  std::vector<int> current;
  bool cut = false;
  enumerate(catalogue, objects, 0, robots, current, out, limit, cut);
  if (truncated) *truncated = cut;
  return out;
}

ResultKeeper::ResultKeeper(const Scene& scene, const SearchOptions& options)
    : scene_(scene), options_(options), start_(options.started.value_or(std::chrono::steady_clock::now())) {}

double ResultKeeper::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool ResultKeeper::accept(const GroundedSequence& s) {
  const auto t0 = std::chrono::steady_clock::now();
  proto::Plan plan = to_plan(scene_, s);
  const ValidationReport report = validate_plan(scene_, plan);
  result_.stats.validation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!report.valid) {
    ++result_.stats.plans_rejected_by_validator;
    last_rejection_ = report.violations.front().to_string();
    return false;
  }
  const int steps = static_cast<int>(s.size()), moved = static_cast<int>(objects_moved(s).size());
  const bool better =
      !result_.found || steps < result_.time_steps || (steps == result_.time_steps && moved < result_.moved_objects);
  if (better) {
    if (!result_.found) result_.seconds_to_first = elapsed();
    result_.found = true;
    result_.plan = std::move(plan);
    result_.time_steps = steps;
    result_.moved_objects = moved;
    result_.seconds_to_best = elapsed();
    if (options_.progress) options_.progress(result_, true);
  }
  return true;
}

void ResultKeeper::tick() {
  if (options_.progress) options_.progress(result_, false);
}

SearchResult ResultKeeper::finish(const std::string& planner, const std::string& tried) {
  if (!result_.found) {
    if (result_.no_plan_reason == proto::NO_PLAN_REASON_NONE)
      result_.no_plan_reason = no_plan_reason(result_.exhausted, options_.deadline);
    const auto& st = result_.stats;
    result_.message = planner + ": no plan found: " + tried + "; " + std::to_string(st.groundings) + " groundings (" +
                      std::to_string(st.grounding_failures) + " failed, " + std::to_string(st.grounding_partial) +
                      " partial, " + std::to_string(st.grounding_complete) + " complete, " +
                      std::to_string(st.plans_rejected_by_validator) + " rejected by the validator)" +
                      (result_.exhausted ? "; every task plan was tried" : "; the time budget ran out") +
                      (last_rejection_.empty() ? "" : "; last rejection: " + last_rejection_);
  }
  return result_;
}

}  // namespace gtamp
