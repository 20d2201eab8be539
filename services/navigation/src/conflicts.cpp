// Conflicts and lanes (Alg. 2): collisions between trajectories, the collision regions they
// give, lanes through wide regions, and the merging of regions.
#include <algorithm>
#include <array>
#include <numbers>
#include <set>

#include "detail.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

std::vector<Conflict> detect_conflicts(const proto::NavigationProblem& problem, const proto::NavigationPlan& plan,
                                       double margin) {
  std::vector<Conflict> out;
  const int R = plan.trajectories_size();
  for (int i = 0; i < R; ++i)
    for (int j = i + 1; j < R; ++j) {
      const auto& A = plan.trajectories(i);
      const auto& B = plan.trajectories(j);
      const double limit = problem.robots(i).radius() + problem.robots(j).radius() + margin;
      std::vector<double> times;
      for (const auto& p : A.points()) times.push_back(p.t());
      for (const auto& p : B.points()) times.push_back(p.t());
      std::sort(times.begin(), times.end());
      times.erase(std::unique(times.begin(), times.end()), times.end());
      times.push_back(times.back() + 1.0);
      Conflict current;
      bool open = false;
      for (std::size_t k = 0; k + 1 < times.size(); ++k) {
        const double t0 = times[k], t1 = times[k + 1];
        double f = 0;
        const double d =
            min_distance_linear(position_at(A, t0), position_at(A, t1), position_at(B, t0), position_at(B, t1), &f);
        if (d < limit) {
          if (!open) current = Conflict{i, j, t0, t1, t0 + f * (t1 - t0), d}, open = true;
          current.t1 = t1;
          if (d < current.distance) current.distance = d, current.t_min = t0 + f * (t1 - t0);
        } else if (open) {
          out.push_back(current);
          open = false;
        }
      }
      if (open) out.push_back(current);
    }
  return out;
}

RegionNodes conflict_region(const Setup& s, const proto::NavigationPlan& plan, const Conflict& c) {
  const double rad = s.problem.robots(c.a).radius() + s.problem.robots(c.b).radius();
  std::vector<Vec2> positions;
  const double t1 = std::min(c.t1, c.t0 + 60.0);
  for (double t = c.t0; t <= t1 + 1e-9; t += 0.1) {
    positions.push_back(position_at(plan.trajectories(c.a), t));
    positions.push_back(position_at(plan.trajectories(c.b), t));
  }
  positions.push_back(position_at(plan.trajectories(c.a), c.t_min));
  positions.push_back(position_at(plan.trajectories(c.b), c.t_min));
  RegionNodes region;
  for (int v = 0; v < static_cast<int>(s.roadmap.nodes.size()); ++v)
    for (const auto& p : positions) {
      if (s.retired[v]) break;
      if (dist(s.roadmap.nodes[v], p) <= rad) {
        region.nodes.push_back(v);
        break;
      }
    }
  if (region.nodes.empty()) {
    for (const auto& p : positions) {
      int best = 0;
      for (int v = 1; v < static_cast<int>(s.roadmap.nodes.size()); ++v)
        if (!s.retired[v] && dist(s.roadmap.nodes[v], p) < dist(s.roadmap.nodes[best], p)) best = v;
      region.nodes.push_back(best);
    }
    std::sort(region.nodes.begin(), region.nodes.end());
    region.nodes.erase(std::unique(region.nodes.begin(), region.nodes.end()), region.nodes.end());
  }
  // COL_CLASS: narrow when the conflict is in free space too narrow for two robots side by
  // side; a narrow region then covers the whole passage (the samples of that narrow space
  // connected to it), so that its collision waypoints sit at the passage's ends.
  const double narrow_width = 4.0 * s.radius + 0.1;
  std::vector<int> seeds;
  for (int v : region.nodes)
    if (s.width[v] < narrow_width) seeds.push_back(v);
  region.narrow = !seeds.empty();
  if (region.narrow) {
    std::vector<char> in(s.roadmap.nodes.size(), 0);
    for (int v : region.nodes) in[v] = 1;
    std::vector<int> stack = seeds;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const auto& [w, len] : s.roadmap.adj[u])
        if (!in[w] && s.width[w] < narrow_width) in[w] = 1, stack.push_back(w), region.nodes.push_back(w);
    }
    std::sort(region.nodes.begin(), region.nodes.end());
  }
  return region;
}

namespace {

const double kMaxLaneAngle = std::numbers::pi / 6;  // lanes within 30 degrees of the robots' travel

// Where lanes may go for one conflict: the frame of the meeting and the roadmap before any
// lane node is added.
struct LaneSite {
  explicit LaneSite(const Setup& setup)
      : s(setup),
        r(setup.radius),
        spacing(2 * r + 0.1),  // between lane centre lines (conflicts: 2 r + 0.02)
        reach(6.0 * r),        // longest edge from a lane end to its entry (the casting distance)
        n0(static_cast<int>(setup.roadmap.nodes.size())) {}
  const Setup& s;
  double r, spacing, reach;
  int n0;
  Vec2 u0, p0;                // the robots' mean direction (unit) and their midpoint at t_min
  std::vector<char> fixed;    // nodes that cannot be closed: starts, goals, earlier regions, failed lanes
  std::vector<char> in_cand;  // the candidate region's nodes
  std::vector<Vec2> pts;      // the span the lanes must cover
};

struct Placement {
  double cost;
  Vec2 u;
  double smin, smax;
  std::vector<double> offsets;
};

Vec2 normal(Vec2 u) { return Vec2{-u.y, u.x}; }
double axial(const LaneSite& site, const Placement& pl, Vec2 p) { return dot(p - site.p0, pl.u); }
double lateral(const LaneSite& site, const Placement& pl, Vec2 p) { return dot(p - site.p0, normal(pl.u)); }

// Lanes are for robots passing each other: both moving, in directions within 30 degrees of
// opposite. Crossing paths need one token; following robots would merge again at the end.
bool head_on(const proto::NavigationPlan& plan, const Conflict& c, LaneSite& site) {
  const auto& ta = plan.trajectories(c.a);
  const auto& tb = plan.trajectories(c.b);
  auto heading = [&](const proto::NavTrajectory& t, Vec2* d) {
    const Vec2 v = position_at(t, c.t_min + 0.5) - position_at(t, c.t_min - 0.5);
    if (norm(v) < 0.1) return false;
    *d = (1.0 / norm(v)) * v;
    return true;
  };
  Vec2 da, db;
  if (!heading(ta, &da) || !heading(tb, &db)) return false;
  const double cos_ab = dot(da, db);
  if (-cos_ab < std::cos(kMaxLaneAngle)) return false;
  Vec2 u0 = cos_ab > 0 ? da + db : da - db;
  site.u0 = (1.0 / norm(u0)) * u0;
  site.p0 = 0.5 * (position_at(ta, c.t_min) + position_at(tb, c.t_min));
  return true;
}

// Marks the nodes that cannot be closed and the candidate's nodes; false when a candidate node
// is one that cannot be closed.
bool mark_nodes(const std::vector<RegionNodes>& regions, const RegionNodes& cand, LaneSite& site) {
  site.fixed.assign(site.n0, 0);
  site.in_cand.assign(site.n0, 0);
  for (int v : site.s.anchor_nodes) site.fixed[v] = 1;
  for (int v = 0; v < site.n0; ++v) site.fixed[v] = site.fixed[v] || site.s.lane_failed[v];
  for (const auto& reg : regions)
    for (int v : reg.nodes) site.fixed[v] = 1;
  for (int v : cand.nodes) {
    if (site.fixed[v]) return false;
    site.in_cand[v] = 1;
  }
  return true;
}

// Where the robots were during the conflict, and the region's samples: the lanes span them.
std::vector<Vec2> span_points(const Setup& s, const proto::NavigationPlan& plan, const Conflict& c,
                              const RegionNodes& cand) {
  const auto& ta = plan.trajectories(c.a);
  const auto& tb = plan.trajectories(c.b);
  std::vector<Vec2> pts;
  for (double t = c.t0; t <= std::min(c.t1, c.t0 + 60.0) + 1e-9; t += 0.1) {
    pts.push_back(position_at(ta, t));
    pts.push_back(position_at(tb, t));
  }
  for (int v : cand.nodes) pts.push_back(s.roadmap.nodes[v]);
  return pts;
}

// Lane directions tried: the robots' mean direction, along the nearest wall (a passage's
// axis), and the mean direction turned by 10 and 20 degrees.
std::vector<Vec2> lane_axes(const LaneSite& site) {
  auto turned = [](Vec2 u, double deg) {
    const double a = deg * std::numbers::pi / 180, cs = std::cos(a), sn = std::sin(a);
    return Vec2{cs * u.x - sn * u.y, sn * u.x + cs * u.y};
  };
  const Vec2 p0 = site.p0;
  std::vector<Vec2> axes{site.u0};
  double dn = 0;
  const Vec2 q = site.s.world.nearest_point(p0, &dn);
  if (dn > 1e-9) axes.push_back(Vec2{-(p0.y - q.y) / dn, (p0.x - q.x) / dn});
  for (double deg : {10.0, -10.0, 20.0, -20.0}) axes.push_back(turned(site.u0, deg));
  return axes;
}

// A passage: somewhere along the lanes, obstacles bound the free space across them on both
// sides with room for at most one more lane. In open space the closed band would only push
// other robots' paths around (a region there stays one token, as in the paper).
bool in_passage(const LaneSite& site, Vec2 u, double smin, double smax, double shift, int k) {
  const Vec2 nrm = normal(u);
  bool passage = false;
  for (double a = smin; !passage && a <= smax + 1e-9; a += 0.5 * site.r) {
    const Vec2 q = site.p0 + a * u + shift * nrm;
    passage = site.s.world.clearance(q) > 0 &&
              site.s.world.ray(q, nrm) + site.s.world.ray(q, -1.0 * nrm) <= (k + 1) * site.spacing + 2 * site.r;
  }
  return passage;
}

// Placements of k lanes, cheapest first: per axis, every sideways shift whose lane centre
// lines are free of obstacles, inside a passage.
std::vector<Placement> placements(const LaneSite& site, const std::vector<Vec2>& axes, int k) {
  const double r = site.r, spacing = site.spacing;
  const Vec2 p0 = site.p0;
  std::vector<Placement> places;
  for (const Vec2& u : axes) {
    const double deviation = std::acos(std::min(1.0, std::abs(dot(u, site.u0))));
    if (deviation > kMaxLaneAngle + 1e-9) continue;
    const Vec2 nrm = normal(u);
    double smin = kInf, smax = -kInf;
    for (const auto& p : site.pts) smin = std::min(smin, dot(p - p0, u)), smax = std::max(smax, dot(p - p0, u));
    smin -= r, smax += r;
    for (double shift = -1.5 * spacing; shift <= 1.5 * spacing + 1e-9; shift += 0.05) {
      Placement pl{std::abs(shift) + deviation, u, smin, smax, {}};
      bool ok = true;
      for (int i = 0; i < k && ok; ++i) {
        const double o = shift + (i - 0.5 * (k - 1)) * spacing;
        pl.offsets.push_back(o);
        ok = site.s.world.segment_ok(p0 + smin * u + o * nrm, p0 + smax * u + o * nrm, r + 0.02);
      }
      if (ok && in_passage(site, u, smin, smax, shift, k)) places.push_back(std::move(pl));
    }
  }
  std::stable_sort(places.begin(), places.end(),
                   [](const Placement& a, const Placement& b) { return a.cost < b.cost; });
  return places;
}

// Closes the samples between and beside the lanes over their length; false when one of them
// cannot be closed.
bool close_band(const LaneSite& site, const Placement& pl, std::vector<char>& closed) {
  const double lo = pl.offsets.front() - site.spacing, hi = pl.offsets.back() + site.spacing;
  closed.assign(site.n0, 0);
  for (int v = 0; v < site.n0; ++v) {
    const Vec2 p = site.s.roadmap.nodes[v];
    if (site.in_cand[v] || axial(site, pl, p) < pl.smin || axial(site, pl, p) > pl.smax || lateral(site, pl, p) <= lo ||
        lateral(site, pl, p) >= hi)
      continue;
    if (site.fixed[v]) return false;
    closed[v] = 1;
  }
  return true;
}

using LaneEntries = std::vector<std::array<std::vector<int>, 2>>;  // per lane, per end: entry nodes

// Entries: free samples ahead of each lane end, within half a lane spacing of its line,
// joined to the rest of the free roadmap (up to two per end). False when an end has none.
bool find_entries(const LaneSite& site, const Placement& pl, const std::vector<char>& closed, LaneEntries& entries) {
  const Setup& s = site.s;
  auto usable = [&](int v) { return !closed[v] && !site.in_cand[v] && !site.fixed[v]; };
  entries.assign(pl.offsets.size(), {});
  for (std::size_t i = 0; i < pl.offsets.size(); ++i)
    for (int end = 0; end < 2; ++end) {
      const double s_end = end == 0 ? pl.smin : pl.smax;
      const Vec2 pe = site.p0 + s_end * pl.u + pl.offsets[i] * normal(pl.u);
      std::vector<std::pair<double, int>> cands;
      for (int v = 0; v < site.n0; ++v) {
        const Vec2 p = s.roadmap.nodes[v];
        const double ahead = end == 0 ? pl.smin - axial(site, pl, p) : axial(site, pl, p) - pl.smax;
        const double side = std::abs(lateral(site, pl, p) - pl.offsets[i]);
        if (!usable(v) || ahead <= 0 || side >= 0.5 * site.spacing || dist(p, pe) > site.reach) continue;
        bool joined = false;
        for (const auto& [w, len] : s.roadmap.adj[v]) joined = joined || usable(w);
        if (!joined || !s.world.segment_ok(pe, p, site.r)) continue;
        cands.emplace_back(side + 0.1 * dist(p, pe), v);
      }
      std::sort(cands.begin(), cands.end());
      for (std::size_t j = 0; j < cands.size() && j < 2; ++j) entries[i][end].push_back(cands[j].second);
      if (entries[i][end].empty()) return false;
    }
  return true;
}

// Adds the lanes to the roadmap: nodes every <= r along each centre line, chained, the ends
// joined to their entries. Returns each lane's nodes in order.
std::vector<std::vector<int>> build_lanes(Setup& s, const LaneSite& site, const Placement& pl,
                                          const LaneEntries& entries) {
  const Vec2 u = pl.u, nrm = normal(pl.u);
  const int m = std::max(2, static_cast<int>(std::ceil((pl.smax - pl.smin) / site.r)) + 1);
  std::vector<std::vector<int>> lanes;
  for (std::size_t i = 0; i < pl.offsets.size(); ++i) {
    std::vector<int> lane;
    for (int j = 0; j < m; ++j) {
      const Vec2 p = site.p0 + (pl.smin + (pl.smax - pl.smin) * j / (m - 1)) * u + pl.offsets[i] * nrm;
      const int id = s.roadmap.add_node(p);
      s.clearance.push_back(s.world.clearance(p));
      s.width.push_back(s.world.free_width(p));
      s.retired.push_back(0);
      s.lane_failed.push_back(0);
      if (!lane.empty()) s.roadmap.add_edge(lane.back(), id, dist(s.roadmap.nodes[lane.back()], p));
      lane.push_back(id);
    }
    for (int end = 0; end < 2; ++end) {
      const int e = end == 0 ? lane.front() : lane.back();
      for (int v : entries[i][end]) s.roadmap.add_edge(e, v, dist(s.roadmap.nodes[e], s.roadmap.nodes[v]));
    }
    lanes.push_back(std::move(lane));
  }
  return lanes;
}

}  // namespace

bool add_lanes(Setup& s, const std::vector<RegionNodes>& regions, const proto::NavigationPlan& plan, const Conflict& c,
               int max_lanes, RegionNodes& cand) {
  if (cand.narrow || max_lanes < 2 || cand.nodes.empty()) return false;
  LaneSite site(s);
  if (!head_on(plan, c, site) || !mark_nodes(regions, cand, site)) return false;
  site.pts = span_points(s, plan, c, cand);
  const std::vector<Vec2> axes = lane_axes(site);
  std::vector<char> closed;
  LaneEntries entries;
  for (int k = max_lanes; k >= 2; --k)
    for (const auto& pl : placements(site, axes, k)) {
      if (!close_band(site, pl, closed) || !find_entries(site, pl, closed, entries)) continue;
      auto lanes = build_lanes(s, site, pl, entries);
      cand.base = cand.nodes;
      for (int v = 0; v < site.n0; ++v)
        if (closed[v]) cand.nodes.push_back(v);
      for (const auto& lane : lanes) cand.nodes.insert(cand.nodes.end(), lane.begin(), lane.end());
      std::sort(cand.nodes.begin(), cand.nodes.end());
      cand.lanes = std::move(lanes);
      return true;
    }
  return false;
}

void unify(std::vector<RegionNodes>& regions, RegionNodes candidate, std::vector<int>* retired) {
  std::set<int> nodes(candidate.nodes.begin(), candidate.nodes.end());
  bool narrow = candidate.narrow;
  bool merged = false;
  std::set<int> dropped;  // lane nodes of merged laned regions
  std::vector<RegionNodes> kept;
  for (auto& r : regions) {
    bool overlap = false;
    for (int v : r.nodes) overlap = overlap || nodes.count(v);
    if (overlap) {
      // A conflict touching a laned region: the lanes did not keep the robots apart (or the
      // region grows), so it falls back to one token over its samples before the lanes.
      if (r.lanes.size() >= 2) {
        nodes.insert(r.base.begin(), r.base.end());
        for (const auto& lane : r.lanes) dropped.insert(lane.begin(), lane.end());
      } else {
        nodes.insert(r.nodes.begin(), r.nodes.end());
      }
      narrow = narrow || r.narrow;
      merged = true;
    } else {
      kept.push_back(std::move(r));
    }
  }
  for (int v : dropped) nodes.erase(v);
  if (retired) retired->insert(retired->end(), dropped.begin(), dropped.end());
  RegionNodes region{std::vector<int>(nodes.begin(), nodes.end()), narrow, {}, {}};
  if (!merged) region.lanes = std::move(candidate.lanes), region.base = std::move(candidate.base);
  kept.push_back(std::move(region));
  regions = std::move(kept);
}

void retire_nodes(Setup& s, const std::vector<int>& nodes) {
  for (int v : nodes) {
    for (const auto& [w, len] : s.roadmap.adj[v]) {
      auto& back = s.roadmap.adj[w];
      back.erase(std::remove_if(back.begin(), back.end(), [v](const auto& e) { return e.first == v; }), back.end());
    }
    s.roadmap.adj[v].clear();
    s.retired[v] = 1;
  }
}

}  // namespace gtamp::nav::detail
