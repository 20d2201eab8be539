// Motion: a task plan replayed into timed trajectories along the roadmap and its action list.
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "detail.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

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

}  // namespace gtamp::nav::detail
