#pragma once
// Internal pieces of the CBTAMP planner shared by its source files (not installed).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gtamp/core/deadline.hpp"
#include "navigation.pb.h"

namespace gtamp::nav::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
inline double dist(Vec2 a, Vec2 b) { return norm(a - b); }
inline Vec2 from_proto(const proto::NavPoint& p) { return {p.x(), p.y()}; }
inline proto::NavPoint to_proto(Vec2 v) {
  proto::NavPoint p;
  p.set_x(v.x);
  p.set_y(v.y);
  return p;
}

using Polygon = std::vector<Vec2>;  // open (closing corner dropped)

Polygon polygon_from_proto(const proto::NavPolygon& p);
bool inside(const Polygon& poly, Vec2 p);
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
Vec2 centroid(const Polygon& poly);
/// Inside `poly` and at least `margin` from its edges (so that rounding cannot move it out).
bool well_inside(const Polygon& poly, Vec2 p, double margin);
/// Two edges that are not neighbours cross (properly): the region is not well defined.
bool crosses_itself(const Polygon& poly);

/// Obstacles and bounds of a map; a robot of radius r is valid where its disc is inside the
/// bounds and touches no obstacle.
class World {
 public:
  explicit World(const proto::NavigationProblem& problem);
  /// Distance from p to the nearest obstacle or bound (negative inside an obstacle).
  double clearance(Vec2 p) const;
  bool point_ok(Vec2 p, double r) const;
  bool segment_ok(Vec2 a, Vec2 b, double r) const;
  /// The segment keeps r from every obstacle edge (segment_ok for valid end points).
  bool segment_clears_obstacles(Vec2 a, Vec2 b, double r) const;
  /// Width of free space through p: clearance plus the free distance in the direction away
  /// from the nearest obstacle point (a narrow passage is narrower than two robots).
  double free_width(Vec2 p) const;
  /// Distance from p along the unit direction u to the first obstacle or bound edge.
  double ray(Vec2 p, Vec2 u) const;
  /// The obstacle or bound point nearest to p (on an edge); its distance in `distance`.
  Vec2 nearest_point(Vec2 p, double* distance) const;
  struct Box {
    Vec2 lo, hi;
  };
  double xmin, ymin, xmax, ymax;
  std::vector<Polygon> obstacles;  // set once, with their bounding boxes
  std::vector<Box> obstacle_boxes;
};

/// The shared PRM (Alg. 1): nodes and undirected weighted edges (length in m).
struct Roadmap {
  std::vector<Vec2> nodes;
  std::vector<std::vector<std::pair<int, double>>> adj;
  int add_node(Vec2 p) {
    nodes.push_back(p);
    adj.emplace_back();
    return static_cast<int>(nodes.size()) - 1;
  }
  void add_edge(int a, int b, double w) {
    adj[a].emplace_back(b, w);
    adj[b].emplace_back(a, w);
  }
  std::size_t edge_count() const;
};

struct RoadmapParams {
  int samples = 500;
  int k = 10;
  double sampling_distance = 0.15;
  double casting_distance = 1.8;
  double bridge_fraction = 0.5;
  double radius = 0.3;
  std::uint64_t seed = 1;
  Deadline deadline = Deadline::never();  ///< when it expires, the roadmap so far is returned
};

/// Samples `params.samples` nodes (uniform and OMPL bridge-test), connects k nearest within
/// the casting distance, then adds `anchors` as nodes connected the same way. Returns the
/// anchor node indices in `anchor_nodes`.
Roadmap build_prm(const World& world, const RoadmapParams& params, const std::vector<Vec2>& anchors,
                  std::vector<int>& anchor_nodes);

/// Dijkstra from `source` over nodes with allowed[n] (source and target always allowed).
/// Returns the node path (empty when unreachable) and its length in `length`.
std::vector<int> shortest_path(const Roadmap& roadmap, int source, int target, const std::vector<char>& allowed,
                               double* length);
/// Distances from `source` to all nodes over allowed nodes (source always allowed); `prev`
/// receives predecessors.
std::vector<double> dijkstra_all(const Roadmap& roadmap, int source, const std::vector<char>& allowed,
                                 std::vector<int>* prev);

/// Smallest distance between two robots moving linearly from (a0->a1) and (b0->b1) over
/// the same time interval; `at` receives the fraction in [0,1] where it occurs.
double min_distance_linear(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* at);

/// Position of a piecewise-linear timed path at time t (clamped at both ends).
Vec2 position_at(const proto::NavTrajectory& trajectory, double t);

}  // namespace gtamp::nav::detail
