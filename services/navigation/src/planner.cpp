// The CBTAMP loop (Alg. 3): roadmap, waypoint abstraction, temporal task planning with
// region semaphores, Dijkstra motion, collision detection (Alg. 2), repeat.
#include "gtamp/navigation/planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <queue>
#include <set>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav {

namespace detail {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::shared_ptr<spdlog::logger> logger() {
  static auto log = [] {
    auto l = spdlog::get("navigation");
    return l ? l : spdlog::default_logger()->clone("navigation");
  }();
  return log;
}

}  // namespace

// ---------------------------------------------------------------- setup -----------------

Setup make_setup(const proto::NavigationProblem& problem, const NavigationOptions& options) {
  Setup s{problem, World(problem), 0, {}, {}, {}, {}, {}, {}, {}, {}, {}};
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
    for (const auto& p : poly) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    x0 = std::max(x0, s.world.xmin), y0 = std::max(y0, s.world.ymin), x1 = std::min(x1, s.world.xmax), y1 = std::min(y1, s.world.ymax);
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
      if (cands.empty()) throw InputError(problem.name(), "goals." + goal.name(), "no room for a robot inside the goal region");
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
        throw InputError(problem.name(), "goals." + goal.name(), "a double task needs room for two robots in the region");
      wps = {a, b};
    }
    s.goal_points.push_back(wps);
    for (const auto& w : wps) anchors.push_back(w);
  }
  s.anchors = anchors;
  (void)options;
  return s;
}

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
    std::vector<char> all(s.roadmap.nodes.size(), 1);
    const auto d = dijkstra_all(s.roadmap, s.anchor_nodes[0], all, nullptr);
    bool connected = true;
    for (int a : s.anchor_nodes) connected = connected && d[a] < kInf;
    if (connected) {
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

// ---------------------------------------------------------------- abstraction -----------

Abstraction build_abstraction(const Setup& s, const std::vector<RegionNodes>& regions) {
  Abstraction a;
  const int n = static_cast<int>(s.roadmap.nodes.size());
  a.node_region.assign(n, -1);
  // Tokens (the semaphores of the domain): one per region without lanes, one per lane of a
  // laned region, whose other nodes are closed.
  struct Token {
    const std::vector<int>* nodes;
    bool narrow, lane;
  };
  std::vector<Token> tokens;
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    if (regions[r].lanes.size() >= 2) {
      for (int v : regions[r].nodes) a.node_region[v] = kClosedNode;
      for (const auto& lane : regions[r].lanes) {
        for (int v : lane) a.node_region[v] = static_cast<int>(tokens.size());
        tokens.push_back({&lane, false, true});
        a.token_region.push_back(r);
      }
    } else {
      for (int v : regions[r].nodes) a.node_region[v] = static_cast<int>(tokens.size());
      tokens.push_back({&regions[r].nodes, regions[r].narrow, false});
      a.token_region.push_back(r);
    }
  }
  a.num_regions = static_cast<int>(tokens.size());
  std::map<int, int> wp_of_node;
  auto add_wp = [&](int node, const std::string& prefix, WaypointKind kind) {
    auto it = wp_of_node.find(node);
    if (it != wp_of_node.end()) return it->second;
    Waypoint w;
    w.node = node;
    w.region = std::max(a.node_region[node], -1);  // starts and goals are never closed (add_lanes)
    w.kind = w.region >= 0 ? kCol : kind;
    w.name = prefix + std::to_string(a.wps.size());
    a.wps.push_back(w);
    const int id = static_cast<int>(a.wps.size()) - 1;
    wp_of_node[node] = id;
    return id;
  };
  for (int r = 0; r < s.problem.robots_size(); ++r) a.robot_wp.push_back(add_wp(s.anchor_nodes[r], "wp", kNormal));
  int k = s.problem.robots_size();
  for (std::size_t g = 0; g < s.goal_points.size(); ++g) {
    std::vector<int> w;
    for (std::size_t i = 0; i < s.goal_points[g].size(); ++i) w.push_back(add_wp(s.anchor_nodes[k++], "wp", kNormal));
    a.goal_wps.push_back(w);
  }
  // Free components (the roadmap minus every collision sample).
  std::vector<int> comp(n, -1);
  int ncomp = 0;
  for (int v = 0; v < n; ++v) {
    if (a.node_region[v] != -1 || comp[v] >= 0) continue;
    std::vector<int> stack{v};
    comp[v] = ncomp;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const auto& [w, len] : s.roadmap.adj[u])
        if (a.node_region[w] == -1 && comp[w] < 0) comp[w] = ncomp, stack.push_back(w);
    }
    ++ncomp;
  }
  // Gates: per region and adjacent free component, the boundary edge whose outside node has
  // the largest clearance (a place to wait); plus, for non-narrow regions, the two samples
  // farthest apart (COL_WAY_SIMPLE_EXTRACT). A lane has a gate at each end: the free
  // neighbour straightest ahead.
  for (int r = 0; r < a.num_regions; ++r) {
    const std::vector<int>& tnodes = *tokens[r].nodes;
    std::vector<std::pair<int, int>> gates;
    if (tokens[r].lane) {
      const std::size_t L = tnodes.size();
      for (const auto& [c, inner] : {std::pair{tnodes[0], tnodes[1]}, std::pair{tnodes[L - 1], tnodes[L - 2]}}) {
        const Vec2 pc = s.roadmap.nodes[c];
        const Vec2 ahead = pc - s.roadmap.nodes[inner];
        int e = -1;
        double best_cos = -kInf;
        for (const auto& [o, len] : s.roadmap.adj[c]) {
          if (a.node_region[o] != -1) continue;
          const double cs = dot(s.roadmap.nodes[o] - pc, ahead) / std::max(1e-12, len * norm(ahead));
          if (cs > best_cos) best_cos = cs, e = o;
        }
        if (e >= 0) gates.emplace_back(c, e);
      }
    } else {
      std::map<int, std::pair<int, int>> best;  // component -> (col node, entry node)
      for (int c : tnodes)
        for (const auto& [o, len] : s.roadmap.adj[c]) {
          if (a.node_region[o] != -1) continue;
          auto it = best.find(comp[o]);
          if (it == best.end() || s.clearance[o] > s.clearance[it->second.second]) best[comp[o]] = {c, o};
        }
      for (const auto& [cc, g] : best) gates.push_back(g);
    }
    if (!tokens[r].lane && !tokens[r].narrow && tnodes.size() >= 2) {
      double far = -1;
      int fa = -1, fb = -1;
      for (int x : tnodes)
        for (int y : tnodes) {
          const double d = dist(s.roadmap.nodes[x], s.roadmap.nodes[y]);
          if (d > far) far = d, fa = x, fb = y;
        }
      for (int c : {fa, fb}) {
        int e = -1;
        for (const auto& [o, len] : s.roadmap.adj[c])
          if (a.node_region[o] == -1 && (e < 0 || s.clearance[o] > s.clearance[e])) e = o;
        if (e >= 0) gates.emplace_back(c, e);
      }
    }
    for (const auto& [c, e] : gates) {
      const int cw = add_wp(c, "wp", kCol);
      const int ew = add_wp(e, "wp", kEntry);
      // The holding waypoint: a free sample of the entry's component near the entry and as far
      // to the side of the gate's axis as possible, so that a robot leaving the region through
      // the entry does not run into the one waiting to go in.
      const Vec2 pc = s.roadmap.nodes[c], pe = s.roadmap.nodes[e];
      Vec2 axis = pe - pc;
      const double al = norm(axis);
      if (al > 0) axis = (1.0 / al) * axis;
      int hold = -1;
      double best_score = -kInf;
      for (int v = 0; v < n; ++v) {
        if (a.node_region[v] != -1 || comp[v] != comp[e] || v == e) continue;
        const Vec2 d = s.roadmap.nodes[v] - pe;
        const double de = norm(d);
        if (de < 2.5 * s.radius || de > 8.0 * s.radius) continue;
        const double side = std::abs(d.x * axis.y - d.y * axis.x);
        const double score = side + 0.5 * std::min(s.clearance[v], 3.0 * s.radius) - 0.2 * de;
        if (score > best_score) best_score = score, hold = v;
      }
      Gate gate{ew, cw, r, -1};
      if (hold >= 0) gate.hold = add_wp(hold, "wp", kEntry);
      a.gates.push_back(gate);
    }
  }
  // Parking waypoints: a robot done at a goal moves aside when another robot needs the goal.
  for (std::size_t g = 0; g < a.goal_wps.size(); ++g) {
    const int gn = a.wps[a.goal_wps[g][0]].node;
    int best = -1;
    double best_score = -kInf;
    for (int v = 0; v < n; ++v) {
      if (a.node_region[v] != -1 || wp_of_node.count(v)) continue;
      const double d = dist(s.roadmap.nodes[v], s.roadmap.nodes[gn]);
      if (d < 3.0 * s.radius || d > 8.0 * s.radius) continue;
      const double score = std::min(s.clearance[v], 3.0 * s.radius) - 0.3 * d;
      if (score > best_score) best_score = score, best = v;
    }
    a.park_wps.push_back(best >= 0 ? add_wp(best, "wp", kNormal) : -1);
  }
  const int W = static_cast<int>(a.wps.size());
  a.legs.assign(W, {});
  auto add_leg = [&](int from, int to, std::vector<int> path, double len) {
    for (const auto& l : a.legs[from])
      if (l.to == to) return;
    a.legs[from].push_back({to, len, path});
    std::reverse(path.begin(), path.end());
    a.legs[to].push_back({from, len, path});
  };
  // Free-class waypoints: Dijkstra on the collision-free roadmap.
  std::vector<char> free_mask(n);
  for (int v = 0; v < n; ++v) free_mask[v] = a.node_region[v] == -1;
  for (int i = 0; i < W; ++i) {
    if (a.wps[i].kind == kCol) continue;
    std::vector<int> prev;
    const auto d = dijkstra_all(s.roadmap, a.wps[i].node, free_mask, &prev);
    for (int j = i + 1; j < W; ++j) {
      if (a.wps[j].kind == kCol || d[a.wps[j].node] == kInf) continue;
      std::vector<int> path;
      for (int v = a.wps[j].node; v != -1; v = prev[v]) path.push_back(v);
      std::reverse(path.begin(), path.end());
      add_leg(i, j, path, d[a.wps[j].node]);
    }
  }
  // Gates: entry <-> col is one roadmap edge.
  for (const auto& g : a.gates) {
    const int e = a.wps[g.entry].node, c = a.wps[g.col].node;
    for (const auto& [v, len] : s.roadmap.adj[e])
      if (v == c) add_leg(g.entry, g.col, {e, c}, len);
  }
  // Col waypoints of one token: Dijkstra inside its samples (a lane: along the lane).
  for (int i = 0; i < W; ++i) {
    if (a.wps[i].kind != kCol) continue;
    std::vector<char> mask(n, 0);
    for (int v : *tokens[a.wps[i].region].nodes) mask[v] = 1;
    std::vector<int> prev;
    const auto d = dijkstra_all(s.roadmap, a.wps[i].node, mask, &prev);
    for (int j = i + 1; j < W; ++j) {
      if (a.wps[j].kind != kCol || a.wps[j].region != a.wps[i].region || d[a.wps[j].node] == kInf) continue;
      std::vector<int> path;
      for (int v = a.wps[j].node; v != -1; v = prev[v]) path.push_back(v);
      std::reverse(path.begin(), path.end());
      add_leg(i, j, path, d[a.wps[j].node]);
    }
  }
  return a;
}

namespace {

// Dijkstra on the waypoint graph, skipping col waypoints of `banned` regions and waypoints in
// `banned_wps`; `via` forces a stop at that waypoint when >= 0.
std::vector<int> wp_route(const Abstraction& a, int from, int to, const std::vector<char>& banned_region) {
  const int W = static_cast<int>(a.wps.size());
  std::vector<double> d(W, kInf);
  std::vector<int> prev(W, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[from] = 0;
  q.emplace(0.0, from);
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    if (u == to) break;
    for (const auto& l : a.legs[u]) {
      const auto& w = a.wps[l.to];
      if (w.kind == kCol && w.region >= 0 && banned_region[w.region] && l.to != to) continue;
      if (du + l.length < d[l.to]) d[l.to] = du + l.length, prev[l.to] = u, q.emplace(d[l.to], l.to);
    }
  }
  if (d[to] == kInf) return {};
  std::vector<int> r;
  for (int v = to; v != -1; v = prev[v]) r.push_back(v);
  std::reverse(r.begin(), r.end());
  return r;
}

}  // namespace

const std::vector<Route>& Abstraction::routes(int from, int to) const {
  const auto key = std::make_pair(from, to);
  auto it = route_cache.find(key);
  if (it != route_cache.end()) return it->second;
  std::vector<Route> out;
  auto push = [&](const std::vector<int>& seq) {
    if (seq.empty()) return;
    for (const auto& r : out)
      if (r.wps == seq) return;
    Route r;
    r.wps = seq;
    for (std::size_t i = 0; i + 1 < seq.size(); ++i)
      for (const auto& l : legs[seq[i]])
        if (l.to == seq[i + 1]) {
          r.legs.push_back(&l);
          r.length += l.length;
          break;
        }
    out.push_back(std::move(r));
  };
  std::vector<char> none(num_regions, 0);
  const auto best = wp_route(*this, from, to, none);
  push(best);
  // Alternatives: avoid each region the shortest route crosses, and all of them.
  std::vector<char> crossed(num_regions, 0);
  for (int w : best)
    if (wps[w].region >= 0) crossed[wps[w].region] = 1;
  for (int r = 0; r < num_regions; ++r) {
    if (!crossed[r] || wps[from].region == r || wps[to].region == r) continue;
    std::vector<char> ban(num_regions, 0);
    ban[r] = 1;
    push(wp_route(*this, from, to, ban));
  }
  {
    std::vector<char> ban = crossed;
    if (wps[from].region >= 0) ban[wps[from].region] = 0;
    if (wps[to].region >= 0) ban[wps[to].region] = 0;
    push(wp_route(*this, from, to, ban));
  }
  // Detours through a gate's entry waypoint (a place to wait off the way, then continue).
  if (!best.empty()) {
    std::vector<std::pair<double, int>> entries;
    for (const auto& g : gates)
      if (crossed[g.region] && g.entry != from && g.entry != to)
        entries.emplace_back(dist(wp_pos_cache[from], wp_pos_cache[g.entry]), g.entry);
    std::sort(entries.begin(), entries.end());
    for (std::size_t i = 0; i < entries.size() && i < 3; ++i) {
      auto first = wp_route(*this, from, entries[i].second, none);
      auto second = wp_route(*this, entries[i].second, to, none);
      if (first.empty() || second.empty()) continue;
      first.insert(first.end(), second.begin() + 1, second.end());
      push(first);
    }
  }
  return route_cache.emplace(key, std::move(out)).first->second;
}

// ---------------------------------------------------------------- timed simulation ------

namespace {

// Earliest t' >= t with [t', t'+occ] (occ < 0: [t', inf)) free of the region's token: its
// `busy` intervals (kept sorted) and, for good, the robots other than `r` parked inside.
double earliest_fit(const RegionState& region, int r, double t, double occ) {
  double c = t;
  for (const auto& [s0, e0] : region.busy) {
    const bool overlap = occ < 0 ? (e0 > c) : (c < e0 && c + occ > s0);
    if (overlap) c = e0;
    if (c == kInf) return kInf;
  }
  // One pass in start order is exact: an interval passed without overlap lies after the
  // window, and so do all later ones.
  for (const auto& [h, s0] : region.open)
    if (h != r && (occ < 0 || c + occ > s0)) return kInf;
  return c;
}

void add_busy(RegionState& region, double t0, double t1) {
  const std::pair<double, double> iv{t0, t1};
  region.busy.insert(std::upper_bound(region.busy.begin(), region.busy.end(), iv), iv);
}

}  // namespace

double Simulator::move(State& st, int r, const Route& route, double depart, std::vector<Event>* log) const {
  auto& rs = st.robots[r];
  const double speed = robot_speed(setup.problem.robots(r));
  // A late release waits until the leaving robot is a robot diameter past the entry waypoint.
  const double clear_time = (2 * setup.radius + 0.05) / speed;
  double t = depart;
  if (log && depart > rs.ready) log->push_back({Event::kWait, rs.ready, depart, route.wps.front(), route.wps.front(), nullptr});
  const int L = static_cast<int>(route.legs.size());
  auto dur = [&](int k) { return route.legs[k]->length / speed; };
  auto wp = [&](int k) -> const Waypoint& { return abs.wps[route.wps[k]]; };
  auto enters = [&](int k) {
    const auto& wa = wp(k);
    const auto& wb = wp(k + 1);
    return wb.kind == kCol && !(wa.kind == kCol && wa.region == wb.region);
  };
  auto release_after_exit = [&](int j) {  // time from the start of exit leg j to the release
    if (!late) return 0.0;
    return dur(j) + (j + 1 < L ? std::min(dur(j + 1), clear_time) : 0.0);
  };
  // Token interval needed when entering at leg k: from its start to the release (or for good).
  auto occupancy = [&](int k, int* stop) {
    const int R = wp(k + 1).region;
    double occ = dur(k);
    int j = k + 1;
    for (; j < L; ++j) {
      if (wp(j + 1).kind == kCol && wp(j + 1).region == R)
        occ += dur(j);
      else
        break;
    }
    if (j >= L) {
      *stop = L;
      return -1.0;  // ends inside: held until a later move leaves
    }
    *stop = j + 1;
    return occ + release_after_exit(j);
  };
  auto traverse = [&](int from_leg, int to_leg) {
    for (int m = from_leg; m < to_leg; ++m) {
      if (log) log->push_back({Event::kLeg, t, t + dur(m), route.wps[m], route.wps[m + 1], route.legs[m]});
      t += dur(m);
    }
  };
  auto reserve = [&](int R, double t_in, double occ) {
    if (occ < 0)
      st.regions[R].open.emplace_back(r, t_in);
    else
      add_busy(st.regions[R], t_in, t_in + occ);
  };
  int i = 0;
  while (i < L) {
    const int a = route.wps[i];
    if (enters(i)) {
      // Wait at the entry waypoint for the token.
      int stop = 0;
      const double occ = occupancy(i, &stop);
      const int R = wp(i + 1).region;
      const double t_in = earliest_fit(st.regions[R], r, t, occ);
      if (t_in == kInf) return kInf;
      if (log && t_in > t) log->push_back({Event::kWait, t, t_in, a, a, nullptr});
      t = t_in;
      reserve(R, t_in, occ);
      traverse(i, stop);
      i = stop;
      continue;
    }
    if (i + 1 < L && enters(i + 1) && wp(i).kind != kCol) {
      int stop = 0;
      const double occ = occupancy(i + 1, &stop);
      const int R = wp(i + 2).region;
      const double t_direct = earliest_fit(st.regions[R], r, t + dur(i), occ);
      if (t_direct == kInf) return kInf;
      const Gate* gate = nullptr;
      for (const auto& g : abs.gates)
        if (g.entry == route.wps[i + 1] && g.col == route.wps[i + 2]) gate = &g;
      const Leg* to_hold = gate && gate->hold >= 0 && gate->hold != a ? abs.leg(a, gate->hold) : nullptr;
      const Leg* from_hold = to_hold ? abs.leg(gate->hold, gate->entry) : nullptr;
      if (t_direct > t + dur(i) + 1e-9 && to_hold && from_hold) {
        // The token is taken: go to the holding waypoint beside the gate and wait there; the
        // token is held from leaving it.
        const double d1 = to_hold->length / speed, d2 = from_hold->length / speed;
        // The holding waypoint takes one robot: arrive after the one waiting there has left
        // (and is a robot diameter on its way), waiting at `a` until then.
        double t_arrive = t + d1, t_leave = kInf;
        for (int attempt = 0; attempt < 50; ++attempt) {
          t_leave = earliest_fit(st.regions[R], r, t_arrive, occ + d2);
          if (t_leave == kInf) return kInf;
          double next = t_arrive;
          for (const auto& h : st.holds)
            if (h.wp == gate->hold && t_arrive < h.t1 + clear_time && t_leave + clear_time > h.t0)
              next = std::max(next, h.t1 + clear_time);
          if (next == t_arrive) break;
          t_arrive = next;
        }
        if (log && t_arrive - d1 > t) log->push_back({Event::kWait, t, t_arrive - d1, a, a, nullptr});
        t = t_arrive - d1;
        st.holds.push_back({gate->hold, t_arrive, t_leave});
        if (log) log->push_back({Event::kLeg, t, t + d1, a, gate->hold, to_hold});
        t += d1;
        if (log && t_leave > t) log->push_back({Event::kWait, t, t_leave, gate->hold, gate->hold, nullptr});
        t = t_leave;
        reserve(R, t_leave, occ < 0 ? occ : occ + d2);
        if (log) log->push_back({Event::kLeg, t, t + d2, gate->hold, gate->entry, from_hold});
        t += d2;
      } else {
        // Wait one waypoint back, off the entry, so that the entry is passed without stopping.
        if (log && t_direct - dur(i) > t) log->push_back({Event::kWait, t, t_direct - dur(i), a, a, nullptr});
        t = t_direct - dur(i);
        traverse(i, i + 1);
        reserve(R, t_direct, occ);
      }
      traverse(i + 1, stop);
      i = stop;
      continue;
    }
    const auto& wa = wp(i);
    if (wa.kind == kCol && wa.region >= 0 && !(wp(i + 1).kind == kCol && wp(i + 1).region == wa.region)) {
      // Leaving a region held since an earlier move (parked inside).
      auto& open = st.regions[wa.region].open;
      for (std::size_t h = 0; h < open.size(); ++h)
        if (open[h].first == r) {
          add_busy(st.regions[wa.region], open[h].second, t + release_after_exit(i));
          open.erase(open.begin() + static_cast<long>(h));
          break;
        }
    }
    traverse(i, i + 1);
    ++i;
  }
  rs.wp = route.wps.back();
  rs.ready = t;
  return t;
}

State Simulator::initial() const {
  State st;
  st.regions.assign(abs.num_regions, {});
  for (int r = 0; r < setup.problem.robots_size(); ++r) {
    RobotState rs;
    rs.wp = abs.robot_wp[r];
    st.robots.push_back(rs);
    if (abs.wps[rs.wp].kind == kCol) st.regions[abs.wps[rs.wp].region].open.emplace_back(r, 0.0);
  }
  st.station_free.assign(setup.problem.goals_size(), 0.0);
  st.task_end.assign(setup.tasks.size(), -1.0);
  st.robot_end.assign(setup.problem.robots_size(), 0.0);
  return st;
}

// Moves robot r to waypoint `target` so that it arrives no earlier than `not_before` (the
// workstation is taken until then and its waypoint is occupied); the route with the earliest
// arrival wins. Returns the arrival or inf.
double Simulator::go(State& st, int r, int target, double not_before, std::vector<Event>* log) const {
  const int from = st.robots[r].wp;
  if (from == target) return st.robots[r].ready;
  const auto& routes = abs.routes(from, target);
  double best = kInf;
  int best_k = -1;
  double best_depart = 0;
  // Trial moves on a scratch copy: assigning into it reuses its buffers (no allocation).
  thread_local State trial;
  for (int k = 0; k < static_cast<int>(routes.size()); ++k) {
    double depart = st.robots[r].ready;
    double arrival = kInf;
    for (int attempt = 0; attempt < 30; ++attempt) {
      trial = st;
      arrival = move(trial, r, routes[k], depart, nullptr);
      if (arrival == kInf || arrival >= not_before - 1e-9) break;
      depart += not_before - arrival;
    }
    if (arrival < best - 1e-9) best = arrival, best_k = k, best_depart = depart;
  }
  if (best_k < 0) return kInf;
  return move(st, r, routes[best_k], best_depart, log);
}

bool Simulator::apply(State& st, const Decision& d, std::vector<Event>* log, double* start_out) const {
  const Task& task = setup.tasks[d.task];
  const auto& gw = abs.goal_wps[task.goal];
  double pred_end = 0;
  for (int p : task.preds) pred_end = std::max(pred_end, st.task_end[p]);
  double free_at = st.station_free[task.goal];
  // A robot still standing on a goal waypoint this task needs moves aside to the parking
  // waypoint first (the waypoint is exclusive); the newcomer arrives after it has left.
  for (int k = 0; k < (task.dbl ? 2 : 1); ++k) {
    const int target = gw[k];
    const int mover = k == 0 ? d.r1 : d.r2;
    for (int q = 0; q < static_cast<int>(st.robots.size()); ++q) {
      if (q == mover || q == d.r1 || q == d.r2 || st.robots[q].wp != target) continue;
      const int park = abs.park_wps[task.goal];
      if (park < 0) return false;
      const double away = go(st, q, park, 0.0, log ? &log[q] : nullptr);
      if (away == kInf) return false;
      st.robot_end[q] = std::max(st.robot_end[q], away);
      free_at = std::max(free_at, away);
    }
  }
  std::vector<Event>* l1 = log ? &log[d.r1] : nullptr;
  const double a1 = go(st, d.r1, gw[0], free_at, l1);
  if (a1 == kInf) return false;
  double start = std::max({a1, free_at, pred_end});
  double duration = task.cost[d.r1];
  if (task.dbl) {
    std::vector<Event>* l2 = log ? &log[d.r2] : nullptr;
    const double a2 = go(st, d.r2, gw[1], free_at, l2);
    if (a2 == kInf) return false;
    start = std::max(start, a2);
    duration = 0.5 * (task.cost[d.r1] + task.cost[d.r2]);
  }
  const double end = start + duration;
  for (int r : {d.r1, d.r2}) {
    if (r < 0) continue;
    auto& rs = st.robots[r];
    if (log) {
      if (start > rs.ready) log[r].push_back({Event::kWait, rs.ready, start, rs.wp, rs.wp, nullptr});
      log[r].push_back({Event::kTask, start, end, rs.wp, rs.wp, nullptr, d.task});
    }
    rs.ready = end;
    st.robot_end[r] = end;
  }
  st.station_free[task.goal] = end;
  st.task_end[d.task] = end;
  st.makespan = std::max(st.makespan, end);
  st.last_start = start;
  ++st.done;
  if (start_out) *start_out = start;
  return true;
}

double Simulator::lower_bound(const State& st) const {
  double lb = st.makespan;
  std::vector<double> station(setup.problem.goals_size());
  for (int g = 0; g < setup.problem.goals_size(); ++g) station[g] = st.station_free[g];
  for (int t = 0; t < static_cast<int>(setup.tasks.size()); ++t) {
    if (st.task_end[t] >= 0) continue;
    const Task& task = setup.tasks[t];
    const Vec2 goal = setup.goal_points[task.goal][0];
    double best = kInf, cmin = kInf;
    for (int r = 0; r < setup.problem.robots_size(); ++r) {
      if (task.cost[r] < 0) continue;
      const double travel = dist(setup.roadmap.nodes[abs.wps[st.robots[r].wp].node], goal) /
                            robot_speed(setup.problem.robots(r));
      best = std::min(best, st.robots[r].ready + travel + task.cost[r]);
      cmin = std::min(cmin, task.cost[r]);
    }
    if (task.dbl) {
      // the mean of two costs is at least the smallest cost
    }
    lb = std::max(lb, best);
    station[task.goal] += cmin;
  }
  for (double s : station) lb = std::max(lb, s);
  return lb;
}

namespace {

struct Child {
  double end = 0, start = 0;
  Decision d;
  State st;
};

struct Search {
  const Simulator& sim;
  long node_limit;
  const Deadline& deadline;
  long nodes = 0;
  double best = kInf, best_soc = kInf;
  std::vector<Decision> best_plan, current;
  bool exhausted = true;
  std::vector<std::vector<Child>> pool;  // per depth

  double soc(const State& st) const { return std::accumulate(st.robot_end.begin(), st.robot_end.end(), 0.0); }

  void dfs(const State& st) {
    const int T = static_cast<int>(sim.setup.tasks.size());
    if (st.done == T) {
      const double s = soc(st);
      if (st.makespan < best - 1e-9 || (st.makespan < best + 1e-9 && s < best_soc - 1e-9))
        best = st.makespan, best_soc = s, best_plan = current;
      return;
    }
    if (nodes >= node_limit || ((nodes & 255) == 0 && deadline.expired())) {
      exhausted = false;
      return;
    }
    // Children of this depth in a per-depth pool: assigning into a pooled State reuses its
    // buffers, so node evaluation does not allocate.
    auto& children = pool[current.size()];
    std::size_t n = 0;
    const int R = sim.setup.problem.robots_size();
    for (int t = 0; t < T; ++t) {
      if (st.task_end[t] >= 0) continue;
      const Task& task = sim.setup.tasks[t];
      bool ready = true;
      for (int p : task.preds) ready = ready && st.task_end[p] >= 0;
      if (!ready) continue;
      for (int r1 = 0; r1 < R; ++r1) {
        if (task.cost[r1] < 0) continue;
        for (int r2 = task.dbl ? 0 : -1; r2 < (task.dbl ? R : 0); ++r2) {
          if (task.dbl && (r2 == r1 || task.cost[r2] < 0)) continue;
          if (n == children.size()) children.emplace_back();
          Child& c = children[n];
          c.d = Decision{t, r1, r2};
          c.st = st;
          double start = 0;
          ++nodes;
          if (!sim.apply(c.st, c.d, nullptr, &start)) continue;
          // Forward-chaining order: tasks are added in nondecreasing start time.
          if (start < st.last_start - 1e-9) continue;
          c.end = c.st.makespan;
          c.start = start;
          ++n;
        }
      }
    }
    std::sort(children.begin(), children.begin() + static_cast<long>(n), [](const Child& a, const Child& b) {
      return a.end != b.end ? a.end < b.end : a.start < b.start;
    });
    for (std::size_t k = 0; k < n; ++k) {
      const Child& c = children[k];
      if (sim.lower_bound(c.st) >= best - 1e-9) continue;
      current.push_back(c.d);
      dfs(c.st);
      current.pop_back();
    }
  }
};

}  // namespace

TaskPlan solve_tasks(const Simulator& sim, long node_limit, const Deadline& deadline,
                     const std::vector<Decision>* warm_start) {
  Search search{sim, node_limit, deadline, 0, kInf, kInf, {}, {}, true, {}};
  search.pool.resize(sim.setup.tasks.size() + 1);
  if (warm_start && !warm_start->empty()) {
    // The previous iteration's decisions, replayed on the new regions, as the first incumbent.
    State st = sim.initial();
    bool ok = true;
    for (const auto& d : *warm_start) ok = ok && sim.apply(st, d, nullptr, nullptr);
    if (ok && st.done == static_cast<int>(sim.setup.tasks.size()))
      search.best = st.makespan, search.best_soc = search.soc(st), search.best_plan = *warm_start;
  }
  search.dfs(sim.initial());
  TaskPlan plan;
  plan.found = search.best < kInf;
  plan.optimal = search.exhausted;
  plan.makespan = search.best;
  plan.decisions = search.best_plan;
  plan.nodes = search.nodes;
  return plan;
}

// ---------------------------------------------------------------- motion ----------------

std::string action_name(WaypointKind a, WaypointKind b) {
  if (a == kCol && b == kCol) return "col_navigate";
  if (a == kEntry && b == kCol) return "entry_to_col_navigate";
  if (a == kCol && b == kEntry) return "col_to_entry_navigate";
  return "normal_navigate";  // between free waypoints (normal and entry)
}

Motion build_motion(const Simulator& sim, const TaskPlan& plan) {
  const auto& s = sim.setup;
  const int R = s.problem.robots_size();
  std::vector<std::vector<Event>> logs(R);
  State st = sim.initial();
  for (const auto& d : plan.decisions)
    if (!sim.apply(st, d, logs.data(), nullptr)) throw std::logic_error("task plan does not replay");
  Motion m;
  m.plan.set_problem(s.problem.name());
  for (int r = 0; r < R; ++r) {
    const auto& robot = s.problem.robots(r);
    auto* traj = m.plan.add_trajectories();
    traj->set_robot(robot.name());
    auto add_point = [&](double t, Vec2 p) {
      if (traj->points_size() > 0) {
        const auto& last = traj->points(traj->points_size() - 1);
        if (std::abs(last.t() - t) < 1e-12 && std::abs(last.x() - p.x) < 1e-12 && std::abs(last.y() - p.y) < 1e-12)
          return;
      }
      auto* q = traj->add_points();
      q->set_t(t);
      q->set_x(p.x);
      q->set_y(p.y);
    };
    add_point(0, from_proto(robot.start()));
    const double speed = robot_speed(robot);
    for (const auto& e : logs[r]) {
      if (e.kind == Event::kLeg) {
        double t = e.t0;
        const auto& path = e.leg->path;
        add_point(t, s.roadmap.nodes[path.front()]);
        for (std::size_t k = 1; k < path.size(); ++k) {
          t += dist(s.roadmap.nodes[path[k - 1]], s.roadmap.nodes[path[k]]) / speed;
          add_point(t, s.roadmap.nodes[path[k]]);
        }
        auto* a = m.plan.add_actions();
        a->set_start(e.t0);
        a->set_duration(e.t1 - e.t0);
        a->set_name(action_name(sim.abs.wps[e.from].kind, sim.abs.wps[e.to].kind));
        a->add_args(robot.name());
        a->add_args(sim.abs.wps[e.from].name);
        a->add_args(sim.abs.wps[e.to].name);
        for (const auto& g : sim.abs.gates) {  // the entry instance used, as in Listing 2
          if ((g.entry == e.from && g.col == e.to) || (g.col == e.from && g.entry == e.to)) {
            a->add_args("e" + std::to_string(&g - sim.abs.gates.data()));
            a->add_args("c" + std::to_string(g.region));
            break;
          }
        }
      } else {
        const Vec2 p = s.roadmap.nodes[sim.abs.wps[e.from].node];
        add_point(e.t0, p);
        add_point(e.t1, p);
        if (e.kind == Event::kTask) {
          const Task& task = s.tasks[e.task];
          // A double task appears once, under its first robot.
          bool first = true;
          for (const auto& t : m.plan.tasks())
            if (t.goal() == s.problem.goals(task.goal).name() && t.service() == task.service) first = false;
          if (first) {
            auto* a = m.plan.add_actions();
            a->set_start(e.t0);
            a->set_duration(e.t1 - e.t0);
            a->set_name(task.dbl ? "do_task_double" : "do_task_single");
            auto* nt = m.plan.add_tasks();
            nt->set_goal(s.problem.goals(task.goal).name());
            nt->set_service(task.service);
            nt->set_start(e.t0);
            nt->set_duration(e.t1 - e.t0);
            for (const auto& d : plan.decisions)
              if (d.task == e.task)
                for (int rr : {d.r1, d.r2})
                  if (rr >= 0) {
                    nt->add_robots(s.problem.robots(rr).name());
                    a->add_args(s.problem.robots(rr).name());
                    a->add_args(sim.abs.wps[sim.abs.goal_wps[task.goal][rr == d.r1 ? 0 : 1]].name);
                  }
            a->add_args(s.problem.goals(task.goal).name());
            a->add_args(task.service);
          }
        }
      }
    }
    m.plan.set_sum_of_costs(m.plan.sum_of_costs() + st.robot_end[r]);
  }
  std::stable_sort(m.plan.mutable_actions()->begin(), m.plan.mutable_actions()->end(),
                   [](const proto::NavAction& a, const proto::NavAction& b) { return a.start() < b.start(); });
  double makespan = 0;
  for (const auto& a : m.plan.actions()) makespan = std::max(makespan, a.start() + a.duration());
  m.plan.set_makespan(makespan);
  return m;
}

std::string listing(const proto::NavigationPlan& plan) {
  std::string out;
  char buf[64];
  for (const auto& a : plan.actions()) {
    std::snprintf(buf, sizeof buf, "%.3f: (", a.start());
    out += buf;
    out += a.name();
    for (const auto& arg : a.args()) out += " " + arg;
    std::snprintf(buf, sizeof buf, ") [%.3f]\n", a.duration());
    out += buf;
  }
  return out;
}

// ---------------------------------------------------------------- collision detection ---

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
        const double d = min_distance_linear(position_at(A, t0), position_at(A, t1), position_at(B, t0),
                                             position_at(B, t1), &f);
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

bool add_lanes(Setup& s, const std::vector<RegionNodes>& regions, const proto::NavigationPlan& plan, const Conflict& c,
               int max_lanes, RegionNodes& cand) {
  if (cand.narrow || max_lanes < 2 || cand.nodes.empty()) return false;
  const int n0 = static_cast<int>(s.roadmap.nodes.size());
  const double r = s.radius;
  const double spacing = 2 * r + 0.1;  // between lane centre lines (conflicts: 2 r + 0.02)
  const double reach = 6.0 * r;        // longest edge from a lane end to its entry (the casting distance)
  const auto& ta = plan.trajectories(c.a);
  const auto& tb = plan.trajectories(c.b);
  // Lanes are for robots passing each other: both moving, in directions within 30 degrees of
  // opposite. Crossing paths need one token; following robots would merge again at the end.
  auto heading = [&](const proto::NavTrajectory& t, Vec2* d) {
    const Vec2 v = position_at(t, c.t_min + 0.5) - position_at(t, c.t_min - 0.5);
    if (norm(v) < 0.1) return false;
    *d = (1.0 / norm(v)) * v;
    return true;
  };
  Vec2 da, db;
  if (!heading(ta, &da) || !heading(tb, &db)) return false;
  const double cos_ab = dot(da, db);
  const double max_angle = std::numbers::pi / 6;
  if (-cos_ab < std::cos(max_angle)) return false;
  Vec2 u0 = cos_ab > 0 ? da + db : da - db;
  u0 = (1.0 / norm(u0)) * u0;
  const Vec2 p0 = 0.5 * (position_at(ta, c.t_min) + position_at(tb, c.t_min));
  // Nodes that cannot be closed: starts, goals, earlier regions.
  std::vector<char> fixed(n0, 0), in_cand(n0, 0);
  for (int v : s.anchor_nodes) fixed[v] = 1;
  for (int v = 0; v < n0; ++v) fixed[v] = fixed[v] || s.lane_failed[v];
  for (const auto& reg : regions)
    for (int v : reg.nodes) fixed[v] = 1;
  for (int v : cand.nodes) {
    if (fixed[v]) return false;
    in_cand[v] = 1;
  }
  // Where the robots were during the conflict, and the region's samples: the lanes span them.
  std::vector<Vec2> pts;
  for (double t = c.t0; t <= std::min(c.t1, c.t0 + 60.0) + 1e-9; t += 0.1) {
    pts.push_back(position_at(ta, t));
    pts.push_back(position_at(tb, t));
  }
  for (int v : cand.nodes) pts.push_back(s.roadmap.nodes[v]);
  // Lane directions tried: the robots' mean direction, along the nearest wall (a passage's
  // axis), and the mean direction turned by 10 and 20 degrees.
  auto turned = [](Vec2 u, double deg) {
    const double a = deg * std::numbers::pi / 180, cs = std::cos(a), sn = std::sin(a);
    return Vec2{cs * u.x - sn * u.y, sn * u.x + cs * u.y};
  };
  std::vector<Vec2> axes{u0};
  {
    double dn = 0;
    const Vec2 q = s.world.nearest_point(p0, &dn);
    if (dn > 1e-9) axes.push_back(Vec2{-(p0.y - q.y) / dn, (p0.x - q.x) / dn});
  }
  for (double deg : {10.0, -10.0, 20.0, -20.0}) axes.push_back(turned(u0, deg));
  struct Placement {
    double cost;
    Vec2 u;
    double smin, smax;
    std::vector<double> offsets;
  };
  for (int k = max_lanes; k >= 2; --k) {
    std::vector<Placement> places;
    for (const Vec2& u : axes) {
      const double deviation = std::acos(std::min(1.0, std::abs(dot(u, u0))));
      if (deviation > max_angle + 1e-9) continue;
      const Vec2 nrm{-u.y, u.x};
      double smin = kInf, smax = -kInf;
      for (const auto& p : pts) smin = std::min(smin, dot(p - p0, u)), smax = std::max(smax, dot(p - p0, u));
      smin -= r, smax += r;
      for (double shift = -1.5 * spacing; shift <= 1.5 * spacing + 1e-9; shift += 0.05) {
        Placement pl{std::abs(shift) + deviation, u, smin, smax, {}};
        bool ok = true;
        for (int i = 0; i < k && ok; ++i) {
          const double o = shift + (i - 0.5 * (k - 1)) * spacing;
          pl.offsets.push_back(o);
          ok = s.world.segment_ok(p0 + smin * u + o * nrm, p0 + smax * u + o * nrm, r + 0.02);
        }
        // A passage: somewhere along the lanes, obstacles bound the free space across them on
        // both sides with room for at most one more lane. In open space the closed band would
        // only push other robots' paths around (a region there stays one token, as in the paper).
        bool passage = false;
        for (double a = smin; ok && !passage && a <= smax + 1e-9; a += 0.5 * r) {
          const Vec2 q = p0 + a * u + shift * nrm;
          passage = s.world.clearance(q) > 0 && s.world.ray(q, nrm) + s.world.ray(q, -1.0 * nrm) <= (k + 1) * spacing + 2 * r;
        }
        if (ok && passage) places.push_back(std::move(pl));
      }
    }
    std::stable_sort(places.begin(), places.end(), [](const Placement& a, const Placement& b) { return a.cost < b.cost; });
    for (const auto& pl : places) {
      const Vec2 u = pl.u, nrm{-u.y, u.x};
      auto axial = [&](Vec2 p) { return dot(p - p0, u); };
      auto lateral = [&](Vec2 p) { return dot(p - p0, nrm); };
      const double lo = pl.offsets.front() - spacing, hi = pl.offsets.back() + spacing;
      // Close the samples between and beside the lanes over their length.
      std::vector<char> closed(n0, 0);
      bool ok = true;
      for (int v = 0; v < n0 && ok; ++v) {
        const Vec2 p = s.roadmap.nodes[v];
        if (in_cand[v] || axial(p) < pl.smin || axial(p) > pl.smax || lateral(p) <= lo || lateral(p) >= hi) continue;
        if (fixed[v]) ok = false;
        closed[v] = 1;
      }
      if (!ok) continue;
      auto usable = [&](int v) { return !closed[v] && !in_cand[v] && !fixed[v]; };
      // Entries: free samples ahead of each lane end, within half a lane spacing of its line,
      // joined to the rest of the free roadmap.
      std::vector<std::array<std::vector<int>, 2>> entries(pl.offsets.size());
      for (std::size_t i = 0; i < pl.offsets.size() && ok; ++i)
        for (int end = 0; end < 2 && ok; ++end) {
          const double s_end = end == 0 ? pl.smin : pl.smax;
          const Vec2 pe = p0 + s_end * u + pl.offsets[i] * nrm;
          std::vector<std::pair<double, int>> cands;
          for (int v = 0; v < n0; ++v) {
            const Vec2 p = s.roadmap.nodes[v];
            const double ahead = end == 0 ? pl.smin - axial(p) : axial(p) - pl.smax;
            const double side = std::abs(lateral(p) - pl.offsets[i]);
            if (!usable(v) || ahead <= 0 || side >= 0.5 * spacing || dist(p, pe) > reach) continue;
            bool joined = false;
            for (const auto& [w, len] : s.roadmap.adj[v]) joined = joined || usable(w);
            if (!joined || !s.world.segment_ok(pe, p, r)) continue;
            cands.emplace_back(side + 0.1 * dist(p, pe), v);
          }
          std::sort(cands.begin(), cands.end());
          for (std::size_t j = 0; j < cands.size() && j < 2; ++j) entries[i][end].push_back(cands[j].second);
          ok = !entries[i][end].empty();
        }
      if (!ok) continue;
      // Build: lane nodes every <= r along each centre line, chained, ends joined to the entries.
      const int m = std::max(2, static_cast<int>(std::ceil((pl.smax - pl.smin) / r)) + 1);
      std::vector<std::vector<int>> lanes;
      for (std::size_t i = 0; i < pl.offsets.size(); ++i) {
        std::vector<int> lane;
        for (int j = 0; j < m; ++j) {
          const Vec2 p = p0 + (pl.smin + (pl.smax - pl.smin) * j / (m - 1)) * u + pl.offsets[i] * nrm;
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
      cand.base = cand.nodes;
      for (int v = 0; v < n0; ++v)
        if (closed[v]) cand.nodes.push_back(v);
      for (const auto& lane : lanes) cand.nodes.insert(cand.nodes.end(), lane.begin(), lane.end());
      std::sort(cand.nodes.begin(), cand.nodes.end());
      cand.lanes = std::move(lanes);
      return true;
    }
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

void fill_plan_extras(const Setup& s, const Abstraction& a, const std::vector<RegionNodes>& regions,
                      proto::NavigationPlan& plan) {
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    auto* reg = plan.add_regions();
    reg->set_narrow(regions[r].narrow);
    for (int v : regions[r].nodes) *reg->add_samples() = to_proto(s.roadmap.nodes[v]);
    for (const auto& g : a.gates)
      if (a.token_region[g.region] == r) {
        *reg->add_col_waypoints() = to_proto(s.roadmap.nodes[a.wps[g.col].node]);
        *reg->add_entry_waypoints() = to_proto(s.roadmap.nodes[a.wps[g.entry].node]);
      }
    if (regions[r].lanes.size() >= 2)
      for (int t = 0; t < a.num_regions; ++t)
        if (a.token_region[t] == r) {
          auto* lane = reg->add_lanes();
          lane->set_token(t);
          const auto& nodes = regions[r].lanes[reg->lanes_size() - 1];  // tokens follow the lane order
          for (int v : nodes) *lane->add_samples() = to_proto(s.roadmap.nodes[v]);
        }
  }
  auto* rm = plan.mutable_roadmap();
  for (const auto& p : s.roadmap.nodes) *rm->add_nodes() = to_proto(p);
  for (int u = 0; u < static_cast<int>(s.roadmap.adj.size()); ++u)
    for (const auto& [v, w] : s.roadmap.adj[u])
      if (u < v) rm->add_edges(u), rm->add_edges(v);
  auto* ab = plan.mutable_abstraction();
  static const char* kinds[] = {"normal_way", "col_way", "entry_way"};
  for (const auto& w : a.wps) {
    auto* pw = ab->add_waypoints();
    pw->set_name(w.name);
    pw->set_kind(kinds[w.kind]);
    *pw->mutable_position() = to_proto(s.roadmap.nodes[w.node]);
    pw->set_node(w.node);
    pw->set_region(w.kind == kCol ? w.region : -1);
  }
  for (int i = 0; i < static_cast<int>(a.legs.size()); ++i)
    for (const auto& l : a.legs[i]) {
      auto* c = ab->add_connections();
      c->set_from(a.wps[i].name);
      c->set_to(a.wps[l.to].name);
      c->set_distance(l.length);
      for (int v : l.path) c->add_path(v);
    }
  for (std::size_t g = 0; g < a.gates.size(); ++g) {
    auto* pg = ab->add_gates();
    pg->set_entry(a.wps[a.gates[g].entry].name);
    pg->set_col(a.wps[a.gates[g].col].name);
    pg->set_region(a.gates[g].region);
  }
  for (int r = 0; r < s.problem.robots_size(); ++r)
    (*ab->mutable_robot_at())[s.problem.robots(r).name()] = a.wps[a.robot_wp[r]].name;
  for (int g = 0; g < s.problem.goals_size(); ++g) {
    std::string names;
    for (int w : a.goal_wps[g]) names += (names.empty() ? "" : ",") + a.wps[w].name;
    (*ab->mutable_goal_at())[s.problem.goals(g).name()] = names;
  }
  ab->set_num_regions(a.num_regions);
  for (int r : a.token_region) ab->add_token_region(r);
}

Abstraction finish_abstraction(const Setup& s, Abstraction a) {
  for (const auto& w : a.wps) a.wp_pos_cache.push_back(s.roadmap.nodes[w.node]);
  return a;
}

}  // namespace detail

// ---------------------------------------------------------------- Alg. 3 ----------------

NavigationResult plan_navigation(const proto::NavigationProblem& problem, const NavigationOptions& options) {
  using namespace detail;
  const auto t_start = Clock::now();
  check_problem(problem, problem.name());
  NavigationResult result;
  std::vector<std::string> notes;
  double best_makespan = kInf, best_soc = kInf;
  // When both variants stall (the same conflict comes back with no new region), the loop is
  // restarted on a fresh roadmap (another draw of Alg. 1), at most `restarts` times.
  for (int attempt = 0; attempt <= options.restarts && !result.found; ++attempt) {
  if (options.deadline.expired()) {
    notes.push_back(attempt == 0 ? std::string("deadline or cancelled") : "deadline before restart " + std::to_string(attempt));
    break;
  }
  NavigationOptions attempt_options = options;
  attempt_options.seed = attempt == 0 ? options.seed : mix_seed(options.seed, 0x7265 + static_cast<std::uint64_t>(attempt));
  Setup setup = make_setup(problem, attempt_options);
  {
    const auto t0 = Clock::now();
    const bool ok = build_roadmap(setup, attempt_options);
    result.timings.roadmap += since(t0);
    result.roadmap_nodes = static_cast<int>(setup.roadmap.nodes.size());
    if (!ok) {
      result.message = options.deadline.expired()
                           ? "the time budget ran out (or the problem was cancelled) while building the roadmap of " +
                                 std::to_string(problem.environment().num_samples()) + " samples"
                           : "the roadmap does not connect every start and goal (resampled up to 6 times)";
      result.timings.total = since(t_start);
      return result;
    }
  }
  Rng region_rng(mix_seed(attempt_options.seed, 0x636f6c));
  for (const bool late : {false, true}) {
    if ((late && !options.late_release) || (!late && !options.early_release)) continue;
    // One run of Alg. 3 for this variant; `made` (if not null) tells whether lanes were built.
    auto run = [&](Rng& rng, int max_lanes, bool* made) {
      const std::string variant = std::string(late ? "late" : "early") + (attempt > 0 ? " (roadmap " + std::to_string(attempt + 1) + ")" : "") +
                                (max_lanes < 2 && options.max_lanes >= 2 ? ", without lanes" : "");
      // Lanes add roadmap nodes: each variant starts from the roadmap of Alg. 1.
      Setup vs = setup;
      std::vector<RegionNodes> regions;
      std::vector<Decision> previous;
      bool done = false;
      for (int it = 0; it < options.max_iterations && !done; ++it) {
        if (options.deadline.expired()) {
          notes.push_back(variant + ": deadline");
          break;
        }
        auto t0 = Clock::now();
        const Abstraction abs = finish_abstraction(vs, build_abstraction(vs, regions));
        const Simulator sim{vs, abs, late};
        const TaskPlan tp = solve_tasks(sim, options.task_node_limit, options.deadline, &previous);
        previous = tp.decisions;
        result.timings.task_planning += since(t0);
        ++result.iterations;
        if (!tp.found) {
          notes.push_back(variant + ": no task plan in iteration " + std::to_string(it + 1));
          break;
        }
        t0 = Clock::now();
        Motion motion = build_motion(sim, tp);
        result.timings.motion += since(t0);
        t0 = Clock::now();
        const auto conflicts = detect_conflicts(problem, motion.plan, options.safety_margin);
        if (options.progress) options.progress(variant, it + 1, motion.plan.makespan(), static_cast<int>(conflicts.size()));
        if (logger()->should_log(spdlog::level::debug)) {
          std::string sizes;
          for (const auto& reg : regions)
            sizes += " " + std::to_string(reg.nodes.size()) + (reg.narrow ? "n" : "w") +
                     (reg.lanes.empty() ? "" : "/" + std::to_string(reg.lanes.size()) + " lanes");
          logger()->debug("{} iteration {}: makespan {:.3f}, {} conflicts, {} regions (samples:{}), {} B&B nodes{}", variant,
                          it + 1, motion.plan.makespan(), conflicts.size(), regions.size(), sizes, tp.nodes,
                          tp.optimal ? " (exact)" : "");
        }
        for (const auto& c : conflicts) {
          const Vec2 pa = position_at(motion.plan.trajectories(c.a), c.t_min), pb = position_at(motion.plan.trajectories(c.b), c.t_min);
          logger()->debug("  conflict {}-{} over [{:.2f}, {:.2f}], closest {:.3f} m at t={:.2f} ({:.2f},{:.2f}) / ({:.2f},{:.2f})",
                          c.a, c.b, c.t0, c.t1, c.distance, c.t_min, pa.x, pa.y, pb.x, pb.y);
        }
        if (logger()->should_log(spdlog::level::trace)) logger()->trace("plan:\n{}", listing(motion.plan));
        if (conflicts.empty()) {
          done = true;
          const double soc = motion.plan.sum_of_costs();
          if (motion.plan.makespan() < best_makespan - 1e-9 ||
              (motion.plan.makespan() < best_makespan + 1e-9 && soc < best_soc - 1e-9)) {
            best_makespan = motion.plan.makespan();
            best_soc = soc;
            fill_plan_extras(vs, abs, regions, motion.plan);
            motion.plan.set_domain_variant(late ? "late" : "early");
            motion.plan.set_iterations(it + 1);
            motion.plan.set_listing(listing(motion.plan));
            result.plan = std::move(motion.plan);
            result.found = true;
          }
        } else {
          // Alg. 2: classify, pick one (narrow first, at random), unify with earlier regions.
          std::vector<RegionNodes> cands;
          for (const auto& c : conflicts) cands.push_back(conflict_region(vs, motion.plan, c));
          std::vector<int> narrow, wide;
          for (int k = 0; k < static_cast<int>(cands.size()); ++k) (cands[k].narrow ? narrow : wide).push_back(k);
          // Narrow ones first, in random order, then the others; the paper takes one per
          // iteration, with many robots several (options.regions_per_iteration) save iterations.
          std::shuffle(narrow.begin(), narrow.end(), rng.engine());
          std::shuffle(wide.begin(), wide.end(), rng.engine());
          std::vector<int> order = narrow;
          order.insert(order.end(), wide.begin(), wide.end());
          const int per_iteration = options.regions_per_iteration > 0 ? options.regions_per_iteration
                                                                      : std::max(1, problem.robots_size() / 2);
          const auto before = regions.size();
          // Progress: more regions, more samples, or lanes given up (a laned region made one token).
          auto size = [&] {
            return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                                   [](std::size_t acc, const RegionNodes& r) { return acc + r.nodes.size(); });
          };
          auto lanes = [&] {
            return std::accumulate(regions.begin(), regions.end(), std::size_t{0},
                                   [](std::size_t acc, const RegionNodes& r) { return acc + r.lanes.size(); });
          };
          const std::size_t nodes_before = size(), lanes_before = lanes();
          for (int k = 0; k < per_iteration && k < static_cast<int>(order.size()); ++k) {
            RegionNodes cand = cands[order[k]];
            auto overlaps = [&](const RegionNodes& reg) {
              for (int v : reg.nodes)
                if (std::binary_search(cand.nodes.begin(), cand.nodes.end(), v)) return true;
              return false;
            };
            // A conflict on a laned region: the lanes did not keep the robots apart. The region
            // falls back to one token over its samples before the lanes (today's region), the
            // lane nodes leave the roadmap, no lanes are tried there again, and the conflict
            // (on the lanes' paths, which are gone) is dropped.
            bool on_lanes = false;
            for (auto& reg : regions) {
              if (reg.lanes.size() < 2 || !overlaps(reg)) continue;
              on_lanes = true;
              logger()->debug("  lanes of region {} failed (conflict {}-{} at t={:.2f}); back to one token", &reg - regions.data(),
                              conflicts[order[k]].a, conflicts[order[k]].b, conflicts[order[k]].t_min);
              std::vector<int> lane_nodes;
              for (const auto& lane : reg.lanes) lane_nodes.insert(lane_nodes.end(), lane.begin(), lane.end());
              for (int v : reg.nodes) vs.lane_failed[v] = 1;
              retire_nodes(vs, lane_nodes);
              reg.nodes = std::move(reg.base);
              reg.lanes.clear();
              reg.base.clear();
            }
            if (on_lanes) continue;
            // A wide region that overlaps no earlier one may get lanes.
            bool alone = true;
            for (const auto& reg : regions) alone = alone && !overlaps(reg);
            if (alone && max_lanes >= 2 && !cand.narrow &&
                add_lanes(vs, regions, motion.plan, conflicts[order[k]], max_lanes, cand)) {
              if (made) *made = true;
              logger()->debug("  {} lanes for the conflict {}-{} at t={:.2f}", cand.lanes.size(), conflicts[order[k]].a,
                              conflicts[order[k]].b, conflicts[order[k]].t_min);
            }
            unify(regions, std::move(cand));
          }
          if (regions.size() == before && size() == nodes_before && lanes() == lanes_before) {
            notes.push_back(variant + ": stalled (no new collision region) in iteration " + std::to_string(it + 1));
            result.timings.collision += since(t0);
            break;
          }
        }
        result.timings.collision += since(t0);
      }
      if (!done && (notes.empty() || notes.back().rfind(variant + ":", 0) != 0))
        notes.push_back(variant + ": iteration limit (" + std::to_string(options.max_iterations) +
                        ") reached with conflicts left");
    };
    // With lanes first; when it built any, the run without lanes (today's capacity-1 regions,
    // from the same random state) too, and the better plan wins: lanes never make a plan worse.
    // A run that built no lanes is the run without them, which is then skipped.
    Rng with_lanes = region_rng;
    bool made = false;
    run(with_lanes, options.max_lanes, &made);
    if (made)
      run(region_rng, 0, nullptr);
    else
      region_rng = with_lanes;
  }
  }
  if (!result.found) {
    result.message = "no conflict-free plan";
    for (const auto& n : notes) result.message += "; " + n;
  }
  result.timings.total = since(t_start);
  return result;
}

}  // namespace gtamp::nav
