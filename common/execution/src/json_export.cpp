#include "gtamp/execution/export.hpp"
#include "gtamp/execution/text.hpp"

namespace gtamp::execution {
namespace {

struct Point {
  double time;
  Eigen::VectorXd q, v;
};

/// The plan's waypoints on the plan clock, one point per instant, from 0 to the duration.
/// Waypoints without velocities get zero ones: a ROS controller then stops at each of them
/// and keeps to the straight joint-space segments the validator checked.
std::vector<Point> points_of(const PlanClock& clock, int robot) {
  std::vector<Point> pts;
  const auto add = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    if (pts.empty() || t > pts.back().time + 1e-9) pts.push_back({t, q, v});
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(clock.home(robot).size());
  const auto& segs = clock.segments(robot);
  if (segs.empty() || segs.front().times.front() > 1e-9) add(0.0, clock.home(robot), zero);
  for (const auto& s : segs)
    for (std::size_t k = 0; k < s.times.size(); ++k)
      add(s.times[k], s.positions[k], s.hermite ? s.velocities[k] : zero);
  add(clock.duration(), clock.position(robot, clock.duration()), zero);
  return pts;
}

std::string array(const Eigen::VectorXd& x) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < x.size(); ++i) out += (i ? ", " : "") + text::json_number(x[i]);
  return out + "]";
}

}  // namespace

std::string trajectory_json(const Scene& scene, const PlanClock& clock, int robot) {
  std::string out = "{\n  \"joint_names\": [";
  const auto& joints = scene.robots()[robot].model->joints();
  for (std::size_t i = 0; i < joints.size(); ++i) out += (i ? ", " : "") + text::json_string(joints[i].name);
  out += "],\n  \"points\": [";
  const auto pts = points_of(clock, robot);
  for (std::size_t i = 0; i < pts.size(); ++i)
    out += std::string(i ? "," : "") + "\n    {\"positions\": " + array(pts[i].q) +
           ", \"velocities\": " + array(pts[i].v) + ", \"time_from_start\": " + text::json_number(pts[i].time) + "}";
  out += "\n  ],\n  \"events\": [";
  const auto events = clock.events_of(robot);
  for (std::size_t i = 0; i < events.size(); ++i)
    out += std::string(i ? "," : "") + "\n    {\"time\": " + text::json_number(events[i].time) +
           ", \"event\": " + text::json_string(event_name(events[i].kind)) +
           ", \"object\": " + text::json_string(events[i].object) + "}";
  out += events.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

}  // namespace gtamp::execution
