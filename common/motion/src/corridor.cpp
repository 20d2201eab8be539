#include "corridor.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

namespace gtamp::detail {

namespace {

// Extra cylinder radii (in cells) tested beyond the inscribed one; each that fits makes a cell
// cheaper, which centres the path in a passage.
constexpr int kClearanceLevels = 2;
constexpr double kLevelCost = 2.0;
constexpr long kMaxCells = 400000;
constexpr double kHeuristicWeight = 3.0;

struct Footprint {
  double radius = 0;    // inscribed cylinder radius, m
  double z_centre = 0;  // in the base frame
  double height = 0;
};

// The robot at its start, seen from its own planar frame: the cylinder that fits inside it.
Footprint footprint(CollisionWorld& world, const MotionRequest& request) {
  const Pose3 to_base = world.robot_base(request.robot).inverse();
  const double x0 = request.start[0], y0 = request.start[1], yaw = request.start[2];
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& [shape, pose] : world.robot_shapes(request.robot, request.start))
    for (const Eigen::Vector3d& p : shape.hull_points()) {
      const Eigen::Vector3d b = to_base * (pose * p);
      const double dx = b.x() - x0, dy = b.y() - y0;
      const Eigen::Vector3d local(c * dx + s * dy, -s * dx + c * dy, b.z());
      lo = lo.cwiseMin(local);
      hi = hi.cwiseMax(local);
    }
  Footprint f;
  if (!lo.allFinite() || !hi.allFinite()) return f;
  double reach = std::min({-lo.x(), hi.x(), -lo.y(), hi.y()});
  if (reach < 0.02) reach = 0.5 * std::min(hi.x() - lo.x(), hi.y() - lo.y());  // origin off the body
  f.radius = 0.8 * reach;
  // Clear of the floor the robot stands on: the cylinder starts 2 cm above the robot's bottom.
  f.height = std::max(0.02, hi.z() - lo.z() - 0.02);
  f.z_centre = 0.5 * (lo.z() + 0.02 + hi.z());
  return f;
}

// Along `across` within three cells either side of p (in quarter cells): the spot with room
// for the widest cylinder (radii from `radius` up in eighths of a cell), the nearest to p
// among equals.
template <class Fits>
Eigen::Vector2d widest_spot(Eigen::Vector2d p, Eigen::Vector2d across, double h, Fits& fits, double radius) {
  constexpr int kLevels = 16, kOffsets = 12;
  Eigen::Vector2d best = p;
  int best_level = -1;
  for (int o = 0; o <= 2 * kOffsets; ++o) {
    const int offset = (o % 2 ? 1 : -1) * ((o + 1) / 2);  // 0, 1, -1, 2, -2, ...
    const Eigen::Vector2d q = p + (offset * h / 4) * across;
    int lo = -1, hi = kLevels;  // the largest level that fits, by bisection
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (fits(q, radius + mid * h / 8))
        lo = mid;
      else
        hi = mid - 1;
    }
    if (lo > best_level) best_level = lo, best = q;
  }
  return best;
}

}  // namespace

Corridor plan_corridor(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& goal, long& checks) {
  Corridor out;
  const Footprint f = footprint(world, request);
  if (f.radius <= 0) return out;
  const double x_lo = request.lower[0], y_lo = request.lower[1];
  const double width = request.upper[0] - x_lo, depth = request.upper[1] - y_lo;
  if (!(width > 0 && depth > 0) || !std::isfinite(width * depth)) return out;
  double h = std::clamp(f.radius / 5.0, 0.02, 0.1);
  if (width * depth / (h * h) > kMaxCells) h = std::sqrt(width * depth / kMaxCells);
  const int nx = static_cast<int>(std::ceil(width / h)) + 1, ny = static_cast<int>(std::ceil(depth / h)) + 1;
  out.cell = h;
  out.radius = f.radius;
  auto cell_of = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::lround((x - x_lo) / h)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::lround((y - y_lo) / h)), 0, ny - 1);
    return j * nx + i;
  };
  auto centre = [&](int c) { return Eigen::Vector2d(x_lo + (c % nx) * h, y_lo + (c / nx) * h); };
  const int start = cell_of(request.start[0], request.start[1]), target = cell_of(goal[0], goal[1]);
  const Eigen::Vector2d p_start = centre(start), p_goal = centre(target);

  // Per cell: -1 untested, 0 closed, else the cost of entering it.
  std::vector<float> cost(static_cast<std::size_t>(nx) * ny, -1.0f);
  const Pose3 base = world.robot_base(request.robot);
  auto fits = [&](Eigen::Vector2d p, double radius) {
    ++checks;
    Pose3 pose = base;
    pose.translate(Eigen::Vector3d(p.x(), p.y(), f.z_centre));
    return !world.shape_collides(Shape::cylinder(radius, f.height), pose, request.obstacles);
  };
  auto cell_cost = [&](int c) -> double {
    float& v = cost[static_cast<std::size_t>(c)];
    if (v >= 0) return v;
    const Eigen::Vector2d p = centre(c);
    const bool near_end = (p - p_start).norm() <= f.radius || (p - p_goal).norm() <= f.radius;
    if (!near_end && !fits(p, f.radius)) return v = 0.0f;
    int missing = kClearanceLevels;
    for (int l = 1; l <= kClearanceLevels && fits(p, f.radius + l * h); ++l) --missing;
    return v = static_cast<float>(1.0 + kLevelCost * missing);
  };

  std::vector<double> g(cost.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(cost.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  // Weighted A*: a guide need not be the cheapest path, and the weight keeps the search narrow.
  auto heuristic = [&](int c) { return kHeuristicWeight * (centre(c) - p_goal).norm(); };
  g[static_cast<std::size_t>(start)] = 0;
  open.emplace(heuristic(start), start);
  bool reached = false;
  while (!open.empty()) {
    const auto [fc, c] = open.top();
    open.pop();
    if (c == target) {
      reached = true;
      break;
    }
    const double gc = g[static_cast<std::size_t>(c)];
    if (fc > gc + heuristic(c) + 1e-9) continue;
    const double here = cell_cost(c);
    const int ci = c % nx, cj = c / nx;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int i = ci + di, j = cj + dj;
        if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
        const int n = j * nx + i;
        const double there = cell_cost(n);
        if (there <= 0) continue;
        const double step = h * ((di != 0 && dj != 0) ? std::sqrt(2.0) : 1.0) * 0.5 * (here + there);
        if (gc + step < g[static_cast<std::size_t>(n)] - 1e-12) {
          g[static_cast<std::size_t>(n)] = gc + step;
          parent[static_cast<std::size_t>(n)] = c;
          open.emplace(gc + step + heuristic(n), n);
        }
      }
  }
  if (!reached) return out;
  std::vector<int> cells;
  for (int c = target; c != -1; c = parent[static_cast<std::size_t>(c)]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  for (int c : cells) out.points.push_back(centre(c));
  if (out.points.size() < 2) return out;
  // Open stretches: headings over a few cells either side, so that the grid's 45-degree steps
  // average out. Narrow stretches (a cell without room for the wider cylinders), where the
  // robot must be placed to within millimetres: each point is moved across the path to where
  // the widest cylinder fits, the heading is the stretch's axis (first to last point), and a
  // footprint's length before and after it is laid on that axis, so that the robot comes in
  // straight.
  const int n = static_cast<int>(out.points.size());
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d d = out.points[std::min(n - 1, k + 3)] - out.points[std::max(0, k - 3)];
    out.heading.push_back(std::atan2(d.y(), d.x()));
  }
  auto narrow = [&](int k) { return cost[static_cast<std::size_t>(cells[k])] > 1.5f; };
  const int lead = static_cast<int>(std::ceil(2.5 * f.radius / h));
  for (int k = 0; k < n;) {
    if (!narrow(k)) {
      ++k;
      continue;
    }
    int e = k;
    while (e + 1 < n && narrow(e + 1)) ++e;
    // Centred across the stretch's rough direction, then laid on the line fitted through them.
    Eigen::Vector2d axis = out.points[e] - out.points[k];
    axis = axis.norm() > 1e-9 ? axis.normalized() : Eigen::Vector2d(std::cos(out.heading[k]), std::sin(out.heading[k]));
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int m = k; m <= e; ++m) {
      out.points[m] = widest_spot(out.points[m], Eigen::Vector2d(-axis.y(), axis.x()), h, fits, f.radius);
      mean += out.points[m];
    }
    mean /= (e - k + 1);
    if (e > k) {
      Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
      for (int m = k; m <= e; ++m) scatter += (out.points[m] - mean) * (out.points[m] - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
      Eigen::Vector2d line = eig.eigenvectors().col(1);
      if (line.dot(axis) < 0) line = -line;
      // A stretch that bends (an L-shaped passage) is no line: its centred points keep their
      // own headings.
      double off = 0;
      for (int m = k; m <= e; ++m) {
        const Eigen::Vector2d d = out.points[m] - mean;
        off = std::max(off, std::abs(d.x() * line.y() - d.y() * line.x()));
      }
      if (off > 2 * h) {
        k = e + 1;
        continue;
      }
      axis = line;
      for (int m = k; m <= e; ++m) out.points[m] = mean + (out.points[m] - mean).dot(axis) * axis;
    }
    const double heading = std::atan2(axis.y(), axis.x());
    for (int m = std::max(0, k - lead); m <= std::min(n - 1, e + lead); ++m) {
      out.heading[m] = heading;
      if (m < k) out.points[m] = out.points[k] - (k - m) * h * axis;
      if (m > e) out.points[m] = out.points[e] + (m - e) * h * axis;
    }
    k = e + 1;
  }
  return out;
}

}  // namespace gtamp::detail
