#include <algorithm>
#include <queue>

#include "detail.hpp"

namespace gtamp::nav::detail {

Polygon polygon_from_proto(const proto::NavPolygon& p) {
  Polygon poly;
  for (const auto& c : p.corners()) poly.push_back(from_proto(c));
  if (poly.size() > 1 && dist(poly.front(), poly.back()) < 1e-12) poly.pop_back();
  return poly;
}

bool inside(const Polygon& poly, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return dist(p, a + t * ab);
}

namespace {
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
}  // namespace

bool well_inside(const Polygon& poly, Vec2 p, double margin) {
  if (!inside(poly, p)) return false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if (point_segment_distance(p, poly[j], poly[i]) < margin) return false;
  return true;
}

bool crosses_itself(const Polygon& poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) return true;
    }
  return false;
}

double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

Vec2 centroid(const Polygon& poly) {
  double area = 0, cx = 0, cy = 0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double f = poly[j].x * poly[i].y - poly[i].x * poly[j].y;
    area += f;
    cx += (poly[j].x + poly[i].x) * f;
    cy += (poly[j].y + poly[i].y) * f;
  }
  if (std::abs(area) < 1e-12) {
    Vec2 s;
    for (const auto& p : poly) s = s + p;
    return (1.0 / static_cast<double>(poly.size())) * s;
  }
  return {cx / (3 * area), cy / (3 * area)};
}

World::World(const proto::NavigationProblem& problem)
    : xmin(problem.environment().xmin()),
      ymin(problem.environment().ymin()),
      xmax(problem.environment().xmax()),
      ymax(problem.environment().ymax()) {
  for (const auto& o : problem.environment().obstacles()) {
    obstacles.push_back(polygon_from_proto(o));
    Box box{obstacles.back().front(), obstacles.back().front()};
    for (const Vec2& q : obstacles.back()) {
      box.lo = {std::min(box.lo.x, q.x), std::min(box.lo.y, q.y)};
      box.hi = {std::max(box.hi.x, q.x), std::max(box.hi.y, q.y)};
    }
    obstacle_boxes.push_back(box);
  }
}

double World::clearance(Vec2 p) const {
  double c = std::min({p.x - xmin, xmax - p.x, p.y - ymin, ymax - p.y});
  for (const auto& poly : obstacles) {
    double d = kInf;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      d = std::min(d, point_segment_distance(p, poly[j], poly[i]));
    if (inside(poly, p)) d = -d;
    c = std::min(c, d);
  }
  return c;
}

Vec2 World::nearest_point(Vec2 p, double* distance) const {
  double best = kInf;
  Vec2 nearest = p;
  auto consider = [&](Vec2 a, Vec2 b) {
    const Vec2 ab = b - a;
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    const Vec2 q = a + t * ab;
    const double d = dist(p, q);
    if (d < best) best = d, nearest = q;
  };
  const Vec2 box[] = {{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
  for (int i = 0; i < 4; ++i) consider(box[i], box[(i + 1) % 4]);
  for (const auto& poly : obstacles)
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) consider(poly[j], poly[i]);
  if (distance) *distance = best;
  return nearest;
}

double World::free_width(Vec2 p) const {
  double best = kInf;
  const Vec2 nearest = nearest_point(p, &best);
  if (best <= 1e-9) return 0;
  return best + ray(p, (1.0 / best) * (p - nearest));
}

double World::ray(Vec2 p, Vec2 u) const {
  const Vec2 box[] = {{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
  // Ray from p along u: first hit with any edge.
  double hit = kInf;
  auto cast = [&](Vec2 a, Vec2 b) {
    const Vec2 e = b - a;
    const double den = u.x * e.y - u.y * e.x;
    if (std::abs(den) < 1e-12) return;
    const Vec2 w = a - p;
    const double s = (w.x * e.y - w.y * e.x) / den;  // along the ray
    const double t = (w.x * u.y - w.y * u.x) / den;  // along the edge
    if (s > 1e-9 && t >= 0 && t <= 1) hit = std::min(hit, s);
  };
  for (int i = 0; i < 4; ++i) cast(box[i], box[(i + 1) % 4]);
  for (const auto& poly : obstacles)
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) cast(poly[j], poly[i]);
  return hit;
}

bool World::point_ok(Vec2 p, double r) const { return clearance(p) >= r; }

bool World::segment_ok(Vec2 a, Vec2 b, double r) const {
  return point_ok(a, r) && point_ok(b, r) && segment_clears_obstacles(a, b, r);  // the shrunk bounds are convex
}

bool World::segment_clears_obstacles(Vec2 a, Vec2 b, double r) const {
  const double lo_x = std::min(a.x, b.x) - r, hi_x = std::max(a.x, b.x) + r;
  const double lo_y = std::min(a.y, b.y) - r, hi_y = std::max(a.y, b.y) + r;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Box& box = obstacle_boxes[k];
    if (box.hi.x < lo_x || box.lo.x > hi_x || box.hi.y < lo_y || box.lo.y > hi_y) continue;
    const auto& poly = obstacles[k];
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
      if (segment_segment_distance(a, b, poly[j], poly[i]) < r) return false;
  }
  return true;
}

std::size_t Roadmap::edge_count() const {
  std::size_t n = 0;
  for (const auto& a : adj) n += a.size();
  return n / 2;
}

std::vector<double> dijkstra_all(const Roadmap& roadmap, int source, const std::vector<char>& allowed,
                                 std::vector<int>* prev) {
  const std::size_t n = roadmap.nodes.size();
  std::vector<double> d(n, kInf);
  if (prev) prev->assign(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [du, u] = queue.top();
    queue.pop();
    if (du > d[u]) continue;
    if (u != source && !allowed[u]) continue;  // reached, but not expanded through
    for (const auto& [v, w] : roadmap.adj[u]) {
      if (du + w < d[v]) {
        d[v] = du + w;
        if (prev) (*prev)[v] = u;
        queue.emplace(d[v], v);
      }
    }
  }
  return d;
}

std::vector<int> shortest_path(const Roadmap& roadmap, int source, int target, const std::vector<char>& allowed,
                               double* length) {
  std::vector<int> prev;
  const auto d = dijkstra_all(roadmap, source, allowed, &prev);
  if (length) *length = d[target];
  if (d[target] == kInf) return {};
  std::vector<int> path;
  for (int v = target; v != -1; v = prev[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

double min_distance_linear(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* at) {
  const Vec2 p = a0 - b0, v = (a1 - b1) - (a0 - b0);
  const double vv = dot(v, v);
  const double t = vv > 1e-18 ? std::clamp(-dot(p, v) / vv, 0.0, 1.0) : 0.0;
  if (at) *at = t;
  return norm(p + t * v);
}

Vec2 position_at(const proto::NavTrajectory& trajectory, double t) {
  const auto& pts = trajectory.points();
  if (pts.empty()) return {};
  if (t <= pts[0].t()) return {pts[0].x(), pts[0].y()};
  for (int i = 1; i < pts.size(); ++i) {
    if (t <= pts[i].t()) {
      const double span = pts[i].t() - pts[i - 1].t();
      const double f = span > 0 ? (t - pts[i - 1].t()) / span : 1.0;
      return {pts[i - 1].x() + f * (pts[i].x() - pts[i - 1].x()), pts[i - 1].y() + f * (pts[i].y() - pts[i - 1].y())};
    }
  }
  return {pts[pts.size() - 1].x(), pts[pts.size() - 1].y()};
}

}  // namespace gtamp::nav::detail
