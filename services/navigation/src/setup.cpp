// Setup and roadmap: the task list, the goal waypoints, and Alg. 1's roadmap joining the
// starts and goals.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

Setup make_setup(const proto::NavigationProblem& problem, const NavigationOptions& options) {
  Setup s{problem, World(problem), 0, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  s.radius = 0;
  for (const auto& r : problem.robots()) s.radius = std::max(s.radius, r.radius());
  // Task list: one task per (goal, service).
  for (int g = 0; g < problem.goals_size(); ++g) {
    const auto& goal = problem.goals(g);
    const int first = static_cast<int>(s.tasks.size());
    for (int i = 0; i < goal.services_size(); ++i) {
      Task t;
      t.goal = g;
      t.service = goal.services(i);
      t.dbl = i < goal.service_types_size() && goal.service_types(i) == proto::DOUBLE_TASK;
      for (int r = 0; r < problem.robots_size(); ++r) {
        const double c = service_cost(problem.robots(r), t.service);
        t.cost.push_back(c);
      }
      s.tasks.push_back(t);
    }
    for (int k = 0; k < goal.before_size(); ++k)
      for (int i = first; i < static_cast<int>(s.tasks.size()); ++i)
        if (s.tasks[i].service == goal.after(k))
          for (int j = first; j < static_cast<int>(s.tasks.size()); ++j)
            if (s.tasks[j].service == goal.before(k)) s.tasks[i].preds.push_back(j);
  }
  // Goal waypoints: the region's centroid if the robot fits there, otherwise the point of the
  // region with the largest clearance; a second point for double tasks.
  std::vector<Vec2> anchors;
  for (const auto& r : problem.robots()) anchors.push_back(from_proto(r.start()));
  for (int g = 0; g < problem.goals_size(); ++g) {
    const auto& goal = problem.goals(g);
    const Polygon poly = polygon_from_proto(goal.region());
    bool dbl = false;
    for (const auto& t : s.tasks) dbl = dbl || (t.goal == g && t.dbl);
    // The grid covers the region's part inside the map; a point on the region's edge is not
    // taken (interpolated along the trajectory, it may fall just outside).
    double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
    for (const auto& p : poly)
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    x0 = std::max(x0, s.world.xmin), y0 = std::max(y0, s.world.ymin), x1 = std::min(x1, s.world.xmax),
    y1 = std::min(y1, s.world.ymax);
    constexpr double kEdgeMargin = 1e-3;
    std::vector<Vec2> cands;
    const int n = 24;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const Vec2 p{x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n};
        if (well_inside(poly, p, kEdgeMargin) && s.world.point_ok(p, s.radius)) cands.push_back(p);
      }
    const Vec2 c = centroid(poly);
    std::vector<Vec2> wps;
    if (well_inside(poly, c, kEdgeMargin) && s.world.point_ok(c, s.radius) && !dbl) {
      wps.push_back(c);
    } else if (!dbl) {
      if (cands.empty())
        throw InputError(problem.name(), "goals." + goal.name(), "no room for a robot inside the goal region");
      wps.push_back(*std::max_element(cands.begin(), cands.end(), [&](Vec2 a, Vec2 b) {
        return s.world.clearance(a) - 0.1 * dist(a, c) < s.world.clearance(b) - 0.1 * dist(b, c);
      }));
    } else {
      double best = -1;
      Vec2 a, b;
      for (std::size_t i = 0; i < cands.size(); ++i)
        for (std::size_t j = i + 1; j < cands.size(); ++j) {
          const double d = dist(cands[i], cands[j]);
          if (d >= 2 * s.radius + 0.05 && (best < 0 || d < best)) best = d, a = cands[i], b = cands[j];
        }
      if (best < 0)
        throw InputError(problem.name(), "goals." + goal.name(),
                         "a double task needs room for two robots in the region");
      wps = {a, b};
    }
    s.goal_points.push_back(wps);
    for (const auto& w : wps) anchors.push_back(w);
  }
  s.anchors = anchors;
  s.anchor_component = anchor_components(s.world, s.radius, anchors);
  (void)options;
  return s;
}

namespace {

// The roadmap joins every two anchors of one part of the free space (anchors of different
// parts cannot be joined); otherwise s.roadmap_gap names two it leaves apart.
bool joins_each_part(Setup& s) {
  std::vector<char> all(s.roadmap.nodes.size(), 1);
  std::map<int, int> first_of_part;          // part -> its first anchor
  std::map<int, std::vector<double>> reach;  // part -> distances from that anchor
  for (int k = 0; k < static_cast<int>(s.anchor_nodes.size()); ++k) {
    const int part = s.anchor_component[k];
    auto [it, fresh] = first_of_part.emplace(part, k);
    if (fresh) {
      reach[part] = dijkstra_all(s.roadmap, s.anchor_nodes[k], all, nullptr);
      continue;
    }
    if (reach[part][s.anchor_nodes[k]] < kInf) continue;
    s.roadmap_gap = anchor_name(s, it->second) + " and " + anchor_name(s, k);
    return false;
  }
  s.roadmap_gap.clear();
  return true;
}

}  // namespace

bool build_roadmap(Setup& s, const NavigationOptions& options) {
  RoadmapParams p;
  p.samples = s.problem.environment().num_samples() > 0 ? s.problem.environment().num_samples() : 500;
  p.k = options.neighbours;
  p.radius = s.radius;
  p.sampling_distance = options.sampling_distance_factor * s.radius;
  p.casting_distance = options.casting_distance_factor * s.radius;
  p.bridge_fraction = options.bridge_fraction;
  p.deadline = options.deadline;
  Rng rng(mix_seed(options.seed, 0x70726d));
  for (int attempt = 0; attempt < 6; ++attempt) {
    p.seed = rng.fork();
    s.roadmap = build_prm(s.world, p, s.anchors, s.anchor_nodes);
    if (options.deadline.expired()) return false;  // cut short: the caller says why
    if (joins_each_part(s)) {
      s.clearance.resize(s.roadmap.nodes.size());
      s.width.resize(s.roadmap.nodes.size());
      s.retired.assign(s.roadmap.nodes.size(), 0);
      s.lane_failed.assign(s.roadmap.nodes.size(), 0);
      for (std::size_t i = 0; i < s.roadmap.nodes.size(); ++i) {
        s.clearance[i] = s.world.clearance(s.roadmap.nodes[i]);
        s.width[i] = s.world.free_width(s.roadmap.nodes[i]);
      }
      return true;
    }
    logger()->debug("roadmap of {} samples leaves a start or goal unconnected; resampling", p.samples);
    p.samples = p.samples * 3 / 2;  // Alg. 1 with a larger n
  }
  return false;
}

}  // namespace gtamp::nav::detail
