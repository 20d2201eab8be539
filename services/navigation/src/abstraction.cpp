// The waypoint abstraction of Alg. 3: region tokens, gates, waypoints and legs over the
// roadmap, the candidate routes between waypoints, and their export into a plan.
#include <algorithm>
#include <map>
#include <optional>
#include <queue>

#include "detail.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

namespace {

// A token's samples: a region without lanes, or one lane of a laned region.
struct Token {
  const std::vector<int>* nodes;
  bool narrow, lane;
};

// Tokens (the semaphores of the domain): one per region without lanes, one per lane of a
// laned region, whose other nodes are closed. Fills node_region, token_region, num_regions.
std::vector<Token> make_tokens(const Setup& s, const std::vector<RegionNodes>& regions, Abstraction& a) {
  a.node_region.assign(s.roadmap.nodes.size(), -1);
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
  return tokens;
}

// At most one waypoint per roadmap node; waypoints are numbered in the order they are added.
class WaypointTable {
 public:
  explicit WaypointTable(Abstraction& a) : a_(a) {}
  int add(int node, const std::string& prefix, WaypointKind kind) {
    auto it = wp_of_node_.find(node);
    if (it != wp_of_node_.end()) return it->second;
    Waypoint w;
    w.node = node;
    w.region = std::max(a_.node_region[node], -1);  // starts and goals are never closed (add_lanes)
    w.kind = w.region >= 0 ? kCol : kind;
    w.name = prefix + std::to_string(a_.wps.size());
    a_.wps.push_back(w);
    const int id = static_cast<int>(a_.wps.size()) - 1;
    wp_of_node_[node] = id;
    return id;
  }
  bool has(int node) const { return wp_of_node_.count(node) > 0; }

 private:
  Abstraction& a_;
  std::map<int, int> wp_of_node_;
};

void add_anchor_waypoints(const Setup& s, WaypointTable& table, Abstraction& a) {
  for (int r = 0; r < s.problem.robots_size(); ++r) a.robot_wp.push_back(table.add(s.anchor_nodes[r], "wp", kNormal));
  int k = s.problem.robots_size();
  for (std::size_t g = 0; g < s.goal_points.size(); ++g) {
    std::vector<int> w;
    for (std::size_t i = 0; i < s.goal_points[g].size(); ++i)
      w.push_back(table.add(s.anchor_nodes[k++], "wp", kNormal));
    a.goal_wps.push_back(w);
  }
}

// Free components (the roadmap minus every collision sample): a component id per free node.
std::vector<int> free_components(const Setup& s, const Abstraction& a) {
  const int n = static_cast<int>(s.roadmap.nodes.size());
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
  return comp;
}

using NodeGates = std::vector<std::pair<int, int>>;  // (col node, entry node)

// A lane's gates: at each end, the free neighbour straightest ahead.
void add_lane_gates(const Setup& s, const Abstraction& a, const std::vector<int>& tnodes, NodeGates& gates) {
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
}

// Per adjacent free component, the boundary edge whose outside node has the largest clearance
// (a place to wait). With `short_crossings`, among the edges whose outside node is at least
// three quarters as clear as that, the one of the shortest crossing to the other components
// (entry to col node, through the region to the col node of a candidate on the other side,
// out to its entry; summed over the other components).
void add_boundary_gates(const Setup& s, const Abstraction& a, const std::vector<int>& comp,
                        const std::vector<int>& tnodes, bool short_crossings, NodeGates& gates) {
  std::map<int, std::vector<std::pair<int, int>>> edges;  // component -> (col node, entry node)
  for (int c : tnodes)
    for (const auto& [o, len] : s.roadmap.adj[c])
      if (a.node_region[o] == -1) edges[comp[o]].emplace_back(c, o);
  std::map<int, std::vector<std::pair<int, int>>> candidates;
  for (const auto& [cc, list] : edges) {
    double clearest = -kInf;
    for (const auto& [c, o] : list) clearest = std::max(clearest, s.clearance[o]);
    for (const auto& e : list)
      if (s.clearance[e.second] >= (short_crossings ? 0.75 : 1.0) * clearest) candidates[cc].push_back(e);
  }
  if (!short_crossings || candidates.size() < 2) {
    for (const auto& [cc, list] : candidates) gates.push_back(list.front());
    return;
  }
  std::vector<char> inside(s.roadmap.nodes.size(), 0);
  for (int c : tnodes) inside[c] = 1;
  auto edge_length = [&](int c, int o) { return dist(s.roadmap.nodes[c], s.roadmap.nodes[o]); };
  for (const auto& [cc, list] : candidates) {
    std::pair<int, int> best = list.front();
    double best_cost = kInf;
    for (const auto& [c, o] : list) {
      const auto d = dijkstra_all(s.roadmap, c, inside, nullptr);
      double cost = 0;
      for (const auto& [other, other_list] : candidates) {
        if (other == cc) continue;
        double crossing = kInf;
        for (const auto& [c2, o2] : other_list) crossing = std::min(crossing, d[c2] + edge_length(c2, o2));
        cost += edge_length(c, o) + crossing;
      }
      if (cost < best_cost - 1e-9) best_cost = cost, best = {c, o};
    }
    gates.push_back(best);
  }
}

// The two samples farthest apart (COL_WAY_SIMPLE_EXTRACT), each with its clearest free neighbour.
void add_farthest_gates(const Setup& s, const Abstraction& a, const std::vector<int>& tnodes, NodeGates& gates) {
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

// The holding node of gate (c, e): a free sample of the entry's component near the entry and
// to the side of the gate's axis, so that a robot leaving the region through the entry does
// not run into the one waiting to go in. By default as far to the side as possible; with
// `near` (short crossings) four radii to the side are enough and nearness counts more: every
// metre between it and the entry is travelled after the token comes free. -1 when there is none.
int holding_node(const Setup& s, const Abstraction& a, const std::vector<int>& comp, int c, int e, bool near) {
  const int n = static_cast<int>(s.roadmap.nodes.size());
  const Vec2 pc = s.roadmap.nodes[c], pe = s.roadmap.nodes[e];
  Vec2 axis = pe - pc;
  const double al = norm(axis);
  if (al > 0) axis = (1.0 / al) * axis;
  const double side_enough = near ? 4.0 * s.radius : kInf, nearness = near ? 0.5 : 0.2;
  int hold = -1;
  double best_score = -kInf;
  for (int v = 0; v < n; ++v) {
    if (a.node_region[v] != -1 || comp[v] != comp[e] || v == e) continue;
    const Vec2 d = s.roadmap.nodes[v] - pe;
    const double de = norm(d);
    if (de < 2.5 * s.radius || de > 8.0 * s.radius) continue;
    const double side = std::min(side_enough, std::abs(d.x * axis.y - d.y * axis.x));
    const double score = side + 0.5 * std::min(s.clearance[v], 3.0 * s.radius) - nearness * de;
    if (score > best_score) best_score = score, hold = v;
  }
  return hold;
}

// Gates: per token its boundary gates (a lane: one at each end), plus the farthest pair for
// wide regions; each with its col, entry and holding waypoints.
void add_gates(const Setup& s, const std::vector<Token>& tokens, const std::vector<int>& comp, bool short_crossings,
               WaypointTable& table, Abstraction& a) {
  for (int r = 0; r < a.num_regions; ++r) {
    const std::vector<int>& tnodes = *tokens[r].nodes;
    NodeGates gates;
    if (tokens[r].lane)
      add_lane_gates(s, a, tnodes, gates);
    else
      add_boundary_gates(s, a, comp, tnodes, short_crossings, gates);
    if (!tokens[r].lane && !tokens[r].narrow && tnodes.size() >= 2) add_farthest_gates(s, a, tnodes, gates);
    for (const auto& [c, e] : gates) {
      const int cw = table.add(c, "wp", kCol);
      const int ew = table.add(e, "wp", kEntry);
      // A start or goal waypoint that is also a gate's entry is an entry_way (a free_way still)
      // for the domain: the move out of the region onto it is a col_to_entry_navigate.
      if (a.wps[ew].kind == kNormal) a.wps[ew].kind = kEntry;
      const int hold = holding_node(s, a, comp, c, e, short_crossings);
      Gate gate{ew, cw, r, -1};
      if (hold >= 0) gate.hold = table.add(hold, "wp", kEntry);
      a.gates.push_back(gate);
    }
  }
}

// Parking waypoints: a robot done at a goal moves aside when another robot needs the goal.
void add_parking(const Setup& s, WaypointTable& table, Abstraction& a) {
  const int n = static_cast<int>(s.roadmap.nodes.size());
  for (std::size_t g = 0; g < a.goal_wps.size(); ++g) {
    const int gn = a.wps[a.goal_wps[g][0]].node;
    int best = -1;
    double best_score = -kInf;
    for (int v = 0; v < n; ++v) {
      if (a.node_region[v] != -1 || table.has(v)) continue;
      const double d = dist(s.roadmap.nodes[v], s.roadmap.nodes[gn]);
      if (d < 3.0 * s.radius || d > 8.0 * s.radius) continue;
      const double score = std::min(s.clearance[v], 3.0 * s.radius) - 0.3 * d;
      if (score > best_score) best_score = score, best = v;
    }
    a.park_wps.push_back(best >= 0 ? table.add(best, "wp", kNormal) : -1);
  }
}

// A leg both ways (the first one between two waypoints is kept).
void add_leg(Abstraction& a, int from, int to, std::vector<int> path, double len) {
  for (const auto& l : a.legs[from])
    if (l.to == to) return;
  a.legs[from].push_back({to, len, path});
  std::reverse(path.begin(), path.end());
  a.legs[to].push_back({from, len, path});
}

// The samples of every region (tokens and closed nodes), and per roadmap node its distance
// to the nearest of them (computed when first asked for; infinite when there is none).
class RegionSamples {
 public:
  RegionSamples(const Setup& s, const Abstraction& a) : nodes_(s.roadmap.nodes), distance_(nodes_.size(), -1) {
    for (std::size_t v = 0; v < nodes_.size(); ++v)
      if (a.node_region[v] != -1) points_.push_back(nodes_[v]);
  }
  double distance(int v) {
    double& d = distance_[static_cast<std::size_t>(v)];
    if (d < 0) {
      d = kInf;
      for (const Vec2& p : points_) d = std::min(d, dist(nodes_[static_cast<std::size_t>(v)], p));
    }
    return d;
  }
  /// True when no sample lies nearer than `keep` to the segment a-b.
  bool keeps_away(Vec2 a, Vec2 b, double keep) const {
    const double lo_x = std::min(a.x, b.x) - keep, hi_x = std::max(a.x, b.x) + keep;
    const double lo_y = std::min(a.y, b.y) - keep, hi_y = std::max(a.y, b.y) + keep;
    for (const Vec2& p : points_)
      if (p.x > lo_x && p.x < hi_x && p.y > lo_y && p.y < hi_y && segment_segment_distance(a, b, p, p) < keep - 1e-9)
        return false;
    return true;
  }

 private:
  const std::vector<Vec2>& nodes_;
  std::vector<Vec2> points_;
  std::vector<double> distance_;
};

// Shortest any-angle paths from `source` inside `mask` (Theta*): a node's predecessor may be
// the predecessor of the node it is reached from, when the straight segment between them stays
// clear of the obstacles (for the largest disc) and, with `regions` (a free leg), no nearer to
// any region's sample than the nodes it skips were. Nodes outside `mask` are reached, not
// expanded through, as in dijkstra_all.
std::vector<double> any_angle_all(const Setup& s, int source, const std::vector<char>& mask, RegionSamples* regions,
                                  std::vector<int>& prev) {
  const auto& nodes = s.roadmap.nodes;
  const std::size_t n = nodes.size();
  auto near = [&](int v) { return regions ? regions->distance(v) : kInf; };
  // segment_ok between roadmap nodes: their clearance is known, and a segment no longer than
  // twice the clearance left at both ends beyond the radius is clear throughout.
  auto clear = [&](int a, int b) {
    const double ca = s.clearance[a] - s.radius, cb = s.clearance[b] - s.radius;
    if (ca < 0 || cb < 0) return false;
    return dist(nodes[a], nodes[b]) <= 2 * std::min(ca, cb) ||
           s.world.segment_clears_obstacles(nodes[a], nodes[b], s.radius);
  };
  std::vector<double> d(n, kInf), keep(n, kInf);  // keep: the least `near` its segment skips
  prev.assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > d[u]) continue;
    if (u != source && !mask[u]) continue;
    const int p = prev[u];
    for (const auto& [v, w] : s.roadmap.adj[u]) {
      if (v == p) continue;
      if (p >= 0) {
        const double through_p = d[p] + dist(nodes[p], nodes[v]);
        const double k = std::min(keep[u], near(v));
        if (through_p < d[v] - 1e-9 && clear(p, v) && (!regions || regions->keeps_away(nodes[p], nodes[v], k))) {
          d[v] = through_p, prev[v] = p, keep[v] = k;
          queue.emplace(d[v], v);
          continue;
        }
      }
      if (du + w < d[v] - 1e-9) {
        d[v] = du + w, prev[v] = u, keep[v] = std::min(near(u), near(v));
        queue.emplace(d[v], v);
      }
    }
  }
  return d;
}

// Legs from waypoint i to every later waypoint `joins` accepts, along shortest paths inside
// `mask`; with `cut`, any-angle paths (`regions`: see any_angle_all).
template <class Joins>
void add_legs_from(const Setup& s, Abstraction& a, int i, const std::vector<char>& mask, Joins joins, bool cut,
                   RegionSamples* regions) {
  const int W = static_cast<int>(a.wps.size());
  std::vector<int> prev;
  const auto d =
      cut ? any_angle_all(s, a.wps[i].node, mask, regions, prev) : dijkstra_all(s.roadmap, a.wps[i].node, mask, &prev);
  for (int j = i + 1; j < W; ++j) {
    if (!joins(j) || d[a.wps[j].node] == kInf) continue;
    std::vector<int> path;
    for (int v = a.wps[j].node; v != -1; v = prev[v]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    if (!cut) {
      add_leg(a, i, j, path, d[a.wps[j].node]);
      continue;
    }
    // A node's distance can fall after a later node took it as predecessor (Theta* reaches
    // nodes through shortcuts), so the length is that of the path itself.
    double len = 0;
    for (std::size_t k = 1; k < path.size(); ++k) len += dist(s.roadmap.nodes[path[k - 1]], s.roadmap.nodes[path[k]]);
    add_leg(a, i, j, path, len);
  }
}

void add_legs(const Setup& s, const std::vector<Token>& tokens, bool cut, Abstraction& a) {
  const int n = static_cast<int>(s.roadmap.nodes.size());
  const int W = static_cast<int>(a.wps.size());
  a.legs.assign(W, {});
  // Free-class waypoints: Dijkstra on the collision-free roadmap.
  std::vector<char> free_mask(n);
  for (int v = 0; v < n; ++v) free_mask[v] = a.node_region[v] == -1;
  std::optional<RegionSamples> regions;  // only cut legs keep away from them
  if (cut) regions.emplace(s, a);
  for (int i = 0; i < W; ++i)
    if (a.wps[i].kind != kCol)
      add_legs_from(
          s, a, i, free_mask, [&](int j) { return a.wps[j].kind != kCol; }, cut, regions ? &*regions : nullptr);
  // Gates: entry <-> col is one roadmap edge.
  for (const auto& g : a.gates) {
    const int e = a.wps[g.entry].node, c = a.wps[g.col].node;
    for (const auto& [v, len] : s.roadmap.adj[e])
      if (v == c) add_leg(a, g.entry, g.col, {e, c}, len);
  }
  // Col waypoints of one token: Dijkstra inside its samples (a lane: along the lane).
  for (int i = 0; i < W; ++i) {
    if (a.wps[i].kind != kCol) continue;
    std::vector<char> mask(n, 0);
    for (int v : *tokens[a.wps[i].region].nodes) mask[v] = 1;
    add_legs_from(
        s, a, i, mask, [&](int j) { return a.wps[j].kind == kCol && a.wps[j].region == a.wps[i].region; }, cut,
        nullptr);
  }
}

}  // namespace

Abstraction build_abstraction(const Setup& s, const std::vector<RegionNodes>& regions, AbstractionStyle style) {
  Abstraction a;
  const std::vector<Token> tokens = make_tokens(s, regions, a);
  WaypointTable table(a);
  add_anchor_waypoints(s, table, a);
  const std::vector<int> comp = free_components(s, a);
  add_gates(s, tokens, comp, style.short_crossings, table, a);
  add_parking(s, table, a);
  add_legs(s, tokens, style.cut_corners, a);
  return a;
}

namespace {

// Dijkstra on the waypoint graph from `from` to `to`, not passing col waypoints of regions
// marked in `banned_region` (`to` itself may be one). Empty when `to` cannot be reached.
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

}  // namespace gtamp::nav::detail
