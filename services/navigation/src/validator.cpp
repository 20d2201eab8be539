// The independent validator: only the problem's geometry and the plan's trajectories/tasks.
#include "gtamp/navigation/validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "gtamp/navigation/problem.hpp"

namespace gtamp::nav {

namespace {

struct P {
  double x, y;
};
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
double dotp(P a, P b) { return a.x * b.x + a.y * b.y; }
double len(P a) { return std::sqrt(dotp(a, a)); }
double crs(P a, P b) { return a.x * b.y - a.y * b.x; }

double pt_seg(P p, P a, P b) {
  const P ab = b - a;
  const double l2 = dotp(ab, ab);
  double t = l2 > 0 ? dotp(p - a, ab) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return len(p - P{a.x + t * ab.x, a.y + t * ab.y});
}
bool cross_segments(P a, P b, P c, P d) {
  const double d1 = crs(b - a, c - a), d2 = crs(b - a, d - a), d3 = crs(d - c, a - c), d4 = crs(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
std::vector<P> poly(const proto::NavPolygon& p) {
  std::vector<P> v;
  for (const auto& c : p.corners()) v.push_back({c.x(), c.y()});
  if (v.size() > 1 && len(v.front() - v.back()) < 1e-12) v.pop_back();
  return v;
}
bool in_poly(const std::vector<P>& pl, P p) {
  bool in = false;
  for (std::size_t i = 0, j = pl.size() - 1; i < pl.size(); j = i++)
    if ((pl[i].y > p.y) != (pl[j].y > p.y) &&
        p.x < (pl[j].x - pl[i].x) * (p.y - pl[i].y) / (pl[j].y - pl[i].y) + pl[i].x)
      in = !in;
  return in;
}
// Distance between segment ab and polygon (0 when touching or inside).
double seg_poly(P a, P b, const std::vector<P>& pl) {
  if (in_poly(pl, a) || in_poly(pl, b)) return 0;
  double d = 1e300;
  for (std::size_t i = 0, j = pl.size() - 1; i < pl.size(); j = i++) {
    if (cross_segments(a, b, pl[j], pl[i])) return 0;
    d = std::min({d, pt_seg(a, pl[j], pl[i]), pt_seg(b, pl[j], pl[i]), pt_seg(pl[j], a, b), pt_seg(pl[i], a, b)});
  }
  return d;
}
P at(const proto::NavTrajectory& tr, double t) {
  const auto& p = tr.points();
  if (t <= p[0].t()) return {p[0].x(), p[0].y()};
  for (int i = 1; i < p.size(); ++i)
    if (t <= p[i].t()) {
      const double s = p[i].t() - p[i - 1].t();
      const double f = s > 0 ? (t - p[i - 1].t()) / s : 1;
      return {p[i - 1].x() + f * (p[i].x() - p[i - 1].x()), p[i - 1].y() + f * (p[i].y() - p[i - 1].y())};
    }
  return {p[p.size() - 1].x(), p[p.size() - 1].y()};
}
std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

NavValidation validate_navigation_plan(const proto::NavigationProblem& problem, const proto::NavigationPlan& plan,
                                       double tol) {
  NavValidation v;
  auto bad = [&](std::string m) { v.violations.push_back(std::move(m)); };
  const auto& env = problem.environment();
  std::vector<std::vector<P>> obstacles;
  for (const auto& o : env.obstacles()) obstacles.push_back(poly(o));
  std::map<std::string, int> robot_index;
  for (int r = 0; r < problem.robots_size(); ++r) robot_index[problem.robots(r).name()] = r;
  std::vector<const proto::NavTrajectory*> traj(problem.robots_size(), nullptr);
  for (const auto& t : plan.trajectories()) {
    auto it = robot_index.find(t.robot());
    if (it == robot_index.end()) {
      bad("trajectory of unknown robot '" + t.robot() + "'");
      continue;
    }
    if (traj[it->second]) bad("two trajectories for robot '" + t.robot() + "'");
    traj[it->second] = &t;
  }
  // Trajectories: start, time order, speed, obstacles, bounds.
  for (int r = 0; r < problem.robots_size(); ++r) {
    const auto& robot = problem.robots(r);
    const auto* tr = traj[r];
    if (!tr || tr->points().empty()) {
      bad("robot '" + robot.name() + "' has no trajectory");
      continue;
    }
    const double rad = robot.radius(), speed = robot_speed(robot);
    const P s{robot.start().x(), robot.start().y()};
    if (len(P{tr->points(0).x(), tr->points(0).y()} - s) > tol || std::abs(tr->points(0).t()) > tol)
      bad("robot '" + robot.name() + "' does not start at its start at t = 0");
    for (int i = 0; i < tr->points_size(); ++i) {
      const P b{tr->points(i).x(), tr->points(i).y()};
      if (b.x - rad < env.xmin() - tol || b.x + rad > env.xmax() + tol || b.y - rad < env.ymin() - tol ||
          b.y + rad > env.ymax() + tol)
        bad("robot '" + robot.name() + "' leaves the bounds" + fmt(" at t = %.3f", tr->points(i).t()));
      if (i == 0) continue;
      const P a{tr->points(i - 1).x(), tr->points(i - 1).y()};
      const double dt = tr->points(i).t() - tr->points(i - 1).t();
      if (dt < -tol) bad("robot '" + robot.name() + "': time goes backwards" + fmt(" at t = %.3f", tr->points(i).t()));
      if (len(b - a) > speed * std::max(dt, 0.0) + tol)
        bad("robot '" + robot.name() + "' faster than its speed" + fmt(" at t = %.3f", tr->points(i).t()));
      for (std::size_t o = 0; o < obstacles.size(); ++o)
        if (seg_poly(a, b, obstacles[o]) < rad - tol)
          bad("robot '" + robot.name() + "' overlaps obstacle '" + env.obstacles(static_cast<int>(o)).name() + "'" +
              fmt(" between t = %.3f and %.3f", tr->points(i - 1).t(), tr->points(i).t()));
    }
  }
  // Pairwise separation, exact on the piecewise-linear paths.
  v.min_separation = 1e300;
  for (int i = 0; i < problem.robots_size(); ++i)
    for (int j = i + 1; j < problem.robots_size(); ++j) {
      if (!traj[i] || !traj[j] || traj[i]->points().empty() || traj[j]->points().empty()) continue;
      std::vector<double> ts;
      for (const auto& p : traj[i]->points()) ts.push_back(p.t());
      for (const auto& p : traj[j]->points()) ts.push_back(p.t());
      std::sort(ts.begin(), ts.end());
      ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
      const double need = problem.robots(i).radius() + problem.robots(j).radius();
      bool reported = false;
      for (std::size_t k = 0; k < ts.size(); ++k) {
        const double t0 = ts[k], t1 = k + 1 < ts.size() ? ts[k + 1] : ts[k];
        const P a0 = at(*traj[i], t0), a1 = at(*traj[i], t1), b0 = at(*traj[j], t0), b1 = at(*traj[j], t1);
        const P p = a0 - b0, w = (a1 - b1) - (a0 - b0);
        const double ww = dotp(w, w);
        const double f = ww > 1e-18 ? std::clamp(-dotp(p, w) / ww, 0.0, 1.0) : 0.0;
        const double d = len(P{p.x + f * w.x, p.y + f * w.y});
        v.min_separation = std::min(v.min_separation, d - need);
        if (d < need - tol && !reported) {
          bad("robots '" + problem.robots(i).name() + "' and '" + problem.robots(j).name() + "' closer than " +
              fmt("%.3f m (%.3f m) at t = %.3f", need, d, t0 + f * (t1 - t0)));
          reported = true;
        }
      }
    }
  // Tasks.
  std::map<std::pair<std::string, std::string>, const proto::NavTask*> done;
  std::map<std::string, int> goal_index;
  for (int g = 0; g < problem.goals_size(); ++g) goal_index[problem.goals(g).name()] = g;
  for (const auto& t : plan.tasks()) {
    v.makespan = std::max(v.makespan, t.start() + t.duration());
    auto git = goal_index.find(t.goal());
    if (git == goal_index.end()) {
      bad("task at unknown goal '" + t.goal() + "'");
      continue;
    }
    const auto& goal = problem.goals(git->second);
    int si = -1;
    for (int i = 0; i < goal.services_size(); ++i)
      if (goal.services(i) == t.service()) si = i;
    if (si < 0) {
      bad("goal '" + t.goal() + "' does not need service '" + t.service() + "'");
      continue;
    }
    if (done.count({t.goal(), t.service()})) bad("service '" + t.service() + "' of '" + t.goal() + "' done twice");
    done[{t.goal(), t.service()}] = &t;
    const bool dbl = si < goal.service_types_size() && goal.service_types(si) == proto::DOUBLE_TASK;
    if (t.robots_size() != (dbl ? 2 : 1)) {
      bad("task '" + t.service() + "' of '" + t.goal() + "' needs " + (dbl ? "two robots" : "one robot"));
      continue;
    }
    double expected = 0;
    bool ok = true;
    const auto region = poly(goal.region());
    for (const auto& name : t.robots()) {
      auto rit = robot_index.find(name);
      if (rit == robot_index.end()) {
        bad("task by unknown robot '" + name + "'");
        ok = false;
        continue;
      }
      const double c = service_cost(problem.robots(rit->second), t.service());
      if (c < 0) {
        bad("robot '" + name + "' does not offer service '" + t.service() + "' (goal '" + t.goal() + "')");
        ok = false;
        continue;
      }
      expected += c / t.robots_size();
      if (const auto* tr = traj[rit->second]; tr && !tr->points().empty()) {
        const P p0 = at(*tr, t.start());
        if (!in_poly(region, p0)) bad("robot '" + name + "' is not inside goal '" + t.goal() + "' while working");
        for (const auto& q : tr->points())
          if (q.t() > t.start() + tol && q.t() < t.start() + t.duration() - tol && len(P{q.x(), q.y()} - p0) > tol) {
            bad("robot '" + name + "' moves while working at '" + t.goal() + "'");
            break;
          }
        const P p1 = at(*tr, t.start() + t.duration());
        if (len(p1 - p0) > tol) bad("robot '" + name + "' moves while working at '" + t.goal() + "'");
      }
    }
    if (ok && std::abs(expected - t.duration()) > std::max(1e-3, tol))
      bad("task '" + t.service() + "' of '" + t.goal() + "' lasts " +
          fmt("%.3f s, costed %.3f s", t.duration(), expected));
  }
  for (const auto& g : problem.goals()) {
    for (const auto& s : g.services())
      if (!done.count({g.name(), s})) bad("service '" + s + "' of goal '" + g.name() + "' is not done");
    for (int k = 0; k < g.before_size(); ++k) {
      auto a = done.find({g.name(), g.before(k)}), b = done.find({g.name(), g.after(k)});
      if (a != done.end() && b != done.end() && b->second->start() < a->second->start() + a->second->duration() - tol)
        bad("at '" + g.name() + "' " + g.after(k) + " starts before " + g.before(k) + " ends");
    }
  }
  // One task per workstation at a time.
  for (const auto& a : plan.tasks())
    for (const auto& b : plan.tasks()) {
      if (&a >= &b || a.goal() != b.goal()) continue;
      if (a.start() < b.start() + b.duration() - tol && b.start() < a.start() + a.duration() - tol)
        bad("goal '" + a.goal() + "' worked by two tasks at once (" + a.service() + ", " + b.service() + ")");
    }
  for (const auto* tr : traj)
    if (tr && !tr->points().empty()) v.makespan = std::max(v.makespan, tr->points(tr->points_size() - 1).t());
  if (std::abs(plan.makespan() - v.makespan) > std::max(1e-3, tol))
    bad(fmt("stated makespan %.3f s, recomputed %.3f s", plan.makespan(), v.makespan));
  v.valid = v.violations.empty();
  return v;
}

}  // namespace gtamp::nav
