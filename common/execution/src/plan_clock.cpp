#include "gtamp/execution/plan_clock.hpp"

#include <algorithm>

#include "gtamp/core/error.hpp"

namespace gtamp::execution {
namespace {

std::string step_field(int step, const std::string& rest) { return "steps[" + std::to_string(step) + "]." + rest; }

int robot_of(const Scene& scene, const std::string& name, int step, const std::string& field) {
  const int r = scene.find_robot(name);
  if (r < 0) throw InputError("plan", step_field(step, field), "no robot named '" + name + "'");
  return r;
}

/// Column of each trajectory joint in the model's chain order.
std::vector<int> joint_columns(const RobotInstance& robot, const proto::Trajectory& t, const std::string& field) {
  const int dof = robot.model->dof();
  std::vector<int> cols;
  std::vector<char> seen(dof, 0);
  for (const auto& name : t.joint_names()) {
    const int j = robot.model->joint_index(name);
    if (j < 0 || seen[j])
      throw InputError("plan", field, "robot '" + robot.name + "': unknown or repeated joint '" + name + "'");
    seen[j] = 1;
    cols.push_back(j);
  }
  if (static_cast<int>(cols.size()) != dof)
    throw InputError("plan", field,
                     "robot '" + robot.name + "' has " + std::to_string(dof) + " joints, the trajectory names " +
                         std::to_string(cols.size()));
  return cols;
}

Eigen::VectorXd reorder(const google::protobuf::RepeatedField<double>& values, const std::vector<int>& cols) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) out[cols[i]] = values[static_cast<int>(i)];
  return out;
}

Segment make_segment(const RobotInstance& robot, const proto::Trajectory& t, int step, double start,
                     const std::string& field) {
  const auto cols = joint_columns(robot, t, field);
  Segment seg;
  seg.step = step;
  seg.hermite = true;
  for (const auto& wp : t.waypoints()) {
    if (wp.positions_size() != static_cast<int>(cols.size()))
      throw InputError("plan", field,
                       "robot '" + robot.name + "': a waypoint has " + std::to_string(wp.positions_size()) +
                           " positions, expected " + std::to_string(cols.size()));
    seg.times.push_back(start + wp.time());
    seg.positions.push_back(reorder(wp.positions(), cols));
    if (wp.velocities_size() == static_cast<int>(cols.size()))
      seg.velocities.push_back(reorder(wp.velocities(), cols));
    else
      seg.hermite = false;
  }
  if (!seg.hermite) seg.velocities.clear();
  return seg;
}

/// The step's own length when it gives no usable end_time: its last waypoint or action time.
double fallback_length(const proto::TimeStep& ts) {
  double length = 0.0;
  for (const auto& m : ts.motions())
    if (!m.trajectory().waypoints().empty()) length = std::max(length, m.trajectory().waypoints().rbegin()->time());
  for (const auto& a : ts.actions()) length = std::max({length, a.pick_time(), a.handover_time(), a.place_time()});
  return length;
}

void add_events(const Scene& scene, const proto::TimeStep& ts, int step, double start, std::vector<Event>& events) {
  for (int k = 0; k < ts.actions_size(); ++k) {
    const auto& a = ts.actions(k);
    const std::string f = "actions[" + std::to_string(k) + "]";
    const int pick = robot_of(scene, a.pick_robot(), step, f + ".pick_robot");
    const int place = robot_of(scene, a.place_robot(), step, f + ".place_robot");
    events.push_back({start + a.pick_time(), pick, EventKind::kPick, a.object(), step, k});
    if (pick != place) {
      events.push_back({start + a.handover_time(), pick, EventKind::kHandoverGive, a.object(), step, k});
      events.push_back({start + a.handover_time(), place, EventKind::kHandoverTake, a.object(), step, k});
    }
    events.push_back({start + a.place_time(), place, EventKind::kPlace, a.object(), step, k});
  }
}

void interpolate(const Segment& seg, double t, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const auto& ts = seg.times;
  if (ts.size() == 1) {
    q = seg.positions[0];
    v = Eigen::VectorXd::Zero(q.size());
    return;
  }
  std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  k = std::clamp<std::size_t>(k, 1, ts.size() - 1) - 1;  // interval [k, k+1]
  const double h = ts[k + 1] - ts[k];
  const Eigen::VectorXd& p0 = seg.positions[k];
  const Eigen::VectorXd& p1 = seg.positions[k + 1];
  if (!(h > 0.0)) {
    q = p1;
    v = seg.hermite ? seg.velocities[k + 1] : Eigen::VectorXd::Zero(q.size());
    return;
  }
  const double s = std::clamp(t - ts[k], 0.0, h);
  if (seg.hermite) return hermite(p0, seg.velocities[k], p1, seg.velocities[k + 1], h, s, q, v);
  v = (p1 - p0) / h;
  q = p0 + v * s;
}

}  // namespace

const char* event_name(EventKind kind) {
  switch (kind) {
    case EventKind::kPick: return "pick";
    case EventKind::kHandoverGive: return "handover_give";
    case EventKind::kHandoverTake: return "handover_take";
    case EventKind::kPlace: return "place";
  }
  return "?";
}

void hermite(const Eigen::VectorXd& p0, const Eigen::VectorXd& v0, const Eigen::VectorXd& p1, const Eigen::VectorXd& v1,
             double h, double s, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  const double u = s / h, u2 = u * u, u3 = u2 * u;
  q = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * h * v0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * h * v1;
  v = ((6 * u2 - 6 * u) * p0 + (-6 * u2 + 6 * u) * p1) / h + (3 * u2 - 4 * u + 1) * v0 + (3 * u2 - 2 * u) * v1;
}

PlanClock::PlanClock(const Scene& scene, const proto::Plan& plan) {
  const auto& robots = scene.robots();
  segments_.resize(robots.size());
  for (const auto& r : robots) home_.push_back(r.home);
  double clock = 0.0;
  for (int s = 0; s < plan.steps_size(); ++s) {
    const auto& ts = plan.steps(s);
    StepTime st{ts.start_time(), ts.end_time()};
    if (!(st.end > st.start)) st = {clock, clock + fallback_length(ts)};  // plans without step times
    steps_.push_back(st);
    clock = st.end;
    for (int k = 0; k < ts.motions_size(); ++k) {
      const auto& m = ts.motions(k);
      const std::string f = "motions[" + std::to_string(k) + "]";
      const int r = robot_of(scene, m.robot(), s, f + ".robot");
      if (m.trajectory().waypoints().empty()) continue;
      segments_[r].push_back(make_segment(robots[r], m.trajectory(), s, st.start, step_field(s, f + ".trajectory")));
    }
    add_events(scene, ts, s, st.start, events_);
  }
  for (auto& segs : segments_)
    std::stable_sort(segs.begin(), segs.end(),
                     [](const Segment& a, const Segment& b) { return a.times.front() < b.times.front(); });
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.time < b.time; });
  duration_ = plan.duration_s() > 0.0 ? plan.duration_s() : (steps_.empty() ? 0.0 : steps_.back().end);
}

std::vector<Event> PlanClock::events_of(int r) const {
  std::vector<Event> out;
  for (const auto& e : events_)
    if (e.robot == r) out.push_back(e);
  return out;
}

void PlanClock::state(int r, double t, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
  const Eigen::VectorXd* rest = &home_[r];
  for (const auto& seg : segments_[r]) {
    if (t < seg.times.front()) break;
    if (t <= seg.times.back()) return interpolate(seg, t, q, v);
    rest = &seg.positions.back();
  }
  q = *rest;
  v = Eigen::VectorXd::Zero(q.size());
}

Eigen::VectorXd PlanClock::position(int r, double t) const {
  Eigen::VectorXd q, v;
  state(r, t, q, v);
  return q;
}

Eigen::VectorXd PlanClock::velocity(int r, double t) const {
  Eigen::VectorXd q, v;
  state(r, t, q, v);
  return v;
}

}  // namespace gtamp::execution
