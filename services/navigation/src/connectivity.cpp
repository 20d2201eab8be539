// Which starts and goals can reach each other at all: the free space for a robot disc on a
// grid, before any roadmap is drawn.
#include <algorithm>
#include <cmath>
#include <set>

#include "detail.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

namespace {

constexpr double kMaxCells = 4e5;

// An 8-connected grid over the bounds; a cell is open when its centre has clearance of at
// least radius - half the cell diagonal. Every point a robot can stand on lies in an open
// cell, and a path of such points crosses cells that touch, so two points in different open
// components are cut off from each other for certain.
struct FreeGrid {
  FreeGrid(const World& world, double radius) {
    const double w = world.xmax - world.xmin, h = world.ymax - world.ymin;
    cell = std::max(radius / 4, std::sqrt(w * h / kMaxCells));
    nx = std::max(1, static_cast<int>(std::ceil(w / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(h / cell)));
    x0 = world.xmin;
    y0 = world.ymin;
    const double slack = cell * 0.7072;  // half the diagonal, rounded up
    open.assign(static_cast<std::size_t>(nx) * ny, 0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) open[index(i, j)] = world.clearance(centre(i, j)) >= radius - slack;
    label_components();
  }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  Vec2 centre(int i, int j) const { return {x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell}; }
  int component_at(Vec2 p) const {
    const int i = std::clamp(static_cast<int>((p.x - x0) / cell), 0, nx - 1);
    const int j = std::clamp(static_cast<int>((p.y - y0) / cell), 0, ny - 1);
    return component[index(i, j)];
  }
  void label_components() {
    component.assign(open.size(), -1);
    int next = 0;
    std::vector<std::size_t> stack;
    for (std::size_t c = 0; c < open.size(); ++c) {
      if (!open[c] || component[c] >= 0) continue;
      component[c] = next;
      stack.push_back(c);
      while (!stack.empty()) {
        const std::size_t u = stack.back();
        stack.pop_back();
        const int i = static_cast<int>(u % nx), j = static_cast<int>(u / nx);
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
            const std::size_t v = index(a, b);
            if (open[v] && component[v] < 0) component[v] = next, stack.push_back(v);
          }
      }
      ++next;
    }
  }
  double cell = 1, x0 = 0, y0 = 0;
  int nx = 1, ny = 1;
  std::vector<char> open;
  std::vector<int> component;
};

std::string name_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

}  // namespace

std::vector<int> anchor_components(const World& world, double radius, const std::vector<Vec2>& anchors) {
  const FreeGrid grid(world, radius);
  std::vector<int> out;
  for (const auto& a : anchors) out.push_back(grid.component_at(a));
  return out;
}

std::string anchor_name(const Setup& s, int anchor) {
  const int robots = s.problem.robots_size();
  if (anchor < robots) return "the start of robot '" + s.problem.robots(anchor).name() + "'";
  int k = robots;
  for (std::size_t g = 0; g < s.goal_points.size(); ++g) {
    k += static_cast<int>(s.goal_points[g].size());
    if (anchor < k) return "goal '" + s.problem.goals(static_cast<int>(g)).name() + "'";
  }
  return "anchor " + std::to_string(anchor);
}

std::string unreachable_tasks(const Setup& s) {
  const int robots = s.problem.robots_size();
  int first_point = robots;
  for (std::size_t g = 0; g < s.goal_points.size(); ++g) {
    const int part = s.anchor_component[first_point];
    first_point += static_cast<int>(s.goal_points[g].size());
    for (const auto& task : s.tasks) {
      if (task.goal != static_cast<int>(g)) continue;
      std::vector<std::string> inside, outside;
      for (int r = 0; r < robots; ++r)
        if (task.cost[r] >= 0) (s.anchor_component[r] == part ? inside : outside).push_back(s.problem.robots(r).name());
      const std::size_t need = task.dbl ? 2 : 1;
      if (inside.size() >= need) continue;
      return "goal '" + s.problem.goals(static_cast<int>(g)).name() + "' (service '" + task.service +
             "') lies in a part of the map closed off from where the robots offering '" + task.service + "' start (" +
             name_list(outside) + ")" +
             (inside.empty() ? "" : "; only " + name_list(inside) + " can reach it, it needs two") + ": no plan exists";
    }
  }
  return {};
}

}  // namespace gtamp::nav::detail
