#include "gtamp/validator/validator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace gtamp {
namespace {

struct StepAction {
  int object = -1, region = -1, pick_robot = -1, place_robot = -1;
  const GraspInfo* pick_grasp = nullptr;
  const GraspInfo* place_grasp = nullptr;
  Pose3 place_pose;
  double t_pick = 0, t_handover = 0, t_place = 0;
  bool handover = false;
  int handover_point = -1;
};

/// One robot's trajectory in a step: linear between waypoints, or the cubic Hermite spline
/// through positions and velocities when every waypoint gives velocities.
struct TimedPath {
  std::vector<double> times;
  std::vector<Eigen::VectorXd> configs, velocities;

  /// Segment index i (times[i-1] < t <= times[i]) and the fraction s of it.
  std::size_t segment(double t, double& s) const {
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - times.begin()), times.size() - 1);
    const double span = times[i] - times[i - 1];
    s = span > 0 ? (t - times[i - 1]) / span : 1.0;
    return i;
  }
  Eigen::VectorXd at(double t, const Eigen::VectorXd& idle) const {
    if (configs.empty()) return idle;
    if (t <= times.front()) return configs.front();
    if (t >= times.back()) return configs.back();
    double s = 0;
    const std::size_t i = segment(t, s);
    if (velocities.empty()) return configs[i - 1] + s * (configs[i] - configs[i - 1]);
    const double h = times[i] - times[i - 1], s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * configs[i - 1] + (s3 - 2 * s2 + s) * h * velocities[i - 1] +
           (-2 * s3 + 3 * s2) * configs[i] + (s3 - s2) * h * velocities[i];
  }
  /// Strictly inside a segment whose ends differ: between two of the robot's configurations.
  bool between_waypoints(double t) const {
    if (configs.size() < 2 || t <= times.front() || t >= times.back()) return false;
    double s = 0;
    const std::size_t i = segment(t, s);
    return std::abs(times[i - 1] - t) > 1e-9 && std::abs(times[i] - t) > 1e-9 && configs[i] != configs[i - 1];
  }
  /// Velocity at t (zero at rest, the segment's slope when linear).
  Eigen::VectorXd velocity_at(double t, int dof) const {
    if (configs.size() < 2 || t <= times.front() || t >= times.back()) return Eigen::VectorXd::Zero(dof);
    double s = 0;
    const std::size_t i = segment(t, s);
    const double h = times[i] - times[i - 1];
    if (h <= 0) return Eigen::VectorXd::Zero(dof);
    if (velocities.empty()) return (configs[i] - configs[i - 1]) / h;
    const Eigen::VectorXd d = (configs[i - 1] - configs[i]) / h;
    return (6 * s * s - 6 * s) * d + (3 * s * s - 4 * s + 1) * velocities[i - 1] + (3 * s * s - 2 * s) * velocities[i];
  }
};

class Replay {
 public:
  Replay(const Scene& scene, const proto::Plan& plan, const ValidatorOptions& options)
      : scene_(scene), plan_(plan), options_(options), world_(scene.make_world(0.0, MeshGeometry::kTriangles)) {
    for (const auto& r : scene.robots()) q_.push_back(r.home);
    free_robot_.resize(scene.robots().size());
    for (const auto& o : scene.objects()) pose_.push_back(o.pose);
    moved_.assign(scene.objects().size(), 0);
    configurations_only_ =
        (plan.motion_mode() == proto::CONFIGURATIONS) || (plan.motion_mode() == proto::MOTION_MODE_UNSPECIFIED &&
                                                          scene.settings().motion_mode == MotionMode::kConfigurations);
  }

  ValidationReport run() {
    report_.steps = plan_.steps_size();
    check_clock();
    for (int j = 0; j < plan_.steps_size() && !stop_; ++j) replay_step(j + 1, plan_.steps(j));
    if (!stop_) check_goal();
    report_.valid = report_.violations.empty();
    report_.timed = !untimed_;
    report_.duration_s = plan_.duration_s() > 0 ? plan_.duration_s() : untimed_duration_;
    report_.objects_moved = static_cast<int>(std::count(moved_.begin(), moved_.end(), 1));
    return report_;
  }

 private:
  void fail(int step, double t, const std::string& kind, std::vector<int> robots, std::vector<int> objects,
            const std::string& message) {
    Violation v;
    v.step = step;
    v.time = t;
    v.kind = kind;
    for (int r : robots) v.robots.push_back(scene_.robots()[r].name);
    for (int o : objects) v.objects.push_back(scene_.objects()[o].name);
    v.message = message;
    report_.violations.push_back(v);
    if (options_.stop_at_first) stop_ = true;
  }

  bool same_pose(const Pose3& a, const Pose3& b) const {
    return translation_error(a, b) <= options_.position_tolerance &&
           rotation_error(a, b) <= options_.rotation_tolerance;
  }

  static std::string describe(const Pose3& a, const Pose3& b) {
    std::ostringstream out;
    out << "off by " << translation_error(a, b) * 1000.0 << " mm and " << rotation_error(a, b) << " rad";
    return out.str();
  }

  bool same_configuration(int robot, const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const auto& joints = scene_.robots()[robot].model->joints();
    for (int i = 0; i < a.size(); ++i) {
      double d = a[i] - b[i];
      if (joints[i].is_angular() && !joints[i].is_bounded()) d = std::remainder(d, 2.0 * std::numbers::pi);
      if (std::abs(d) > 1e-4) return false;
    }
    return true;
  }

  // ---- parsing one step --------------------------------------------------------------
  bool parse_actions(int step, const proto::TimeStep& ts, std::vector<StepAction>& actions) {
    std::set<int> busy;
    for (int k = 0; k < ts.actions_size(); ++k) {
      const auto& a = ts.actions(k);
      StepAction s;
      const std::string where = "actions[" + std::to_string(k) + "]";
      s.object = scene_.find_object(a.object());
      if (s.object < 0 || !scene_.objects()[s.object].movable)
        return fail(step, 0, "format", {}, {}, where + ".object: no movable object named '" + a.object() + "'"), false;
      s.region = scene_.find_region(a.region());
      if (s.region < 0)
        return fail(step, 0, "format", {}, {s.object}, where + ".region: no region named '" + a.region() + "'"), false;
      s.pick_robot = scene_.find_robot(a.pick_robot());
      s.place_robot = scene_.find_robot(a.place_robot());
      if (s.pick_robot < 0 || s.place_robot < 0)
        return fail(step, 0, "format", {}, {s.object},
                    where + ": unknown robot '" + (s.pick_robot < 0 ? a.pick_robot() : a.place_robot()) + "'"),
               false;
      s.pick_grasp = scene_.find_grasp(s.pick_robot, s.object, a.pick_grasp());
      s.place_grasp = scene_.find_grasp(s.place_robot, s.object, a.place_grasp());
      if (!s.pick_grasp || !s.place_grasp)
        return fail(step, 0, "format", {s.pick_robot, s.place_robot}, {s.object},
                    where + ": robot has no grasp named '" + (!s.pick_grasp ? a.pick_grasp() : a.place_grasp()) +
                        "' for this object"),
               false;
      if (moved_[s.object])
        return fail(step, 0, "moved-twice", {s.pick_robot}, {s.object},
                    "object is moved a second time (plans are monotone)"),
               false;
      for (int r : {s.pick_robot, s.place_robot})
        if (busy.count(r) && !(r == s.place_robot && s.pick_robot == s.place_robot))
          return fail(step, 0, "format", {r}, {s.object}, "robot takes part in two actions of one time step"), false;
      busy.insert(s.pick_robot);
      busy.insert(s.place_robot);
      try {
        s.place_pose = pose_from_proto(a.place_pose(), "plan", where + ".place_pose");
      } catch (const std::exception& e) {
        return fail(step, 0, "format", {}, {s.object}, e.what()), false;
      }
      s.handover = s.pick_robot != s.place_robot;
      s.t_pick = a.pick_time();
      s.t_place = a.place_time();
      s.t_handover = s.handover ? a.handover_time() : s.t_place;
      if (!(0 <= s.t_pick && s.t_pick <= s.t_handover && s.t_handover <= s.t_place))
        return fail(step, s.t_pick, "format", {s.pick_robot, s.place_robot}, {s.object},
                    "action times must satisfy 0 <= pick_time <= handover_time <= place_time"),
               false;
      if (s.handover && !a.handover_point().empty()) {
        s.handover_point = scene_.find_handover(a.handover_point());
        if (s.handover_point < 0)
          return fail(step, s.t_handover, "format", {}, {s.object},
                      where + ".handover_point: no handover point named '" + a.handover_point() + "'"),
                 false;
      }
      if (!scene_.regions()[s.region].contains(scene_.objects()[s.object].shape, s.place_pose))
        return fail(step, s.t_place, "placement", {s.place_robot}, {s.object},
                    "place_pose is not inside region '" + a.region() + "'"),
               false;
      actions.push_back(s);
    }
    return true;
  }

  bool parse_motions(int step, const proto::TimeStep& ts, std::vector<TimedPath>& paths) {
    paths.assign(scene_.robots().size(), {});
    std::set<int> seen;
    for (int k = 0; k < ts.motions_size(); ++k) {
      const auto& m = ts.motions(k);
      const int r = scene_.find_robot(m.robot());
      const std::string where = "motions[" + std::to_string(k) + "]";
      if (r < 0) return fail(step, 0, "format", {}, {}, where + ".robot: no robot named '" + m.robot() + "'"), false;
      if (seen.count(r)) return fail(step, 0, "format", {r}, {}, "robot has two motions in one time step"), false;
      seen.insert(r);
      const RobotInstance& robot = scene_.robots()[r];
      const auto& joints = robot.model->joints();
      const auto& t = m.trajectory();
      if (t.waypoints().empty()) continue;
      bool names_ok = t.joint_names_size() == robot.model->dof();
      for (int i = 0; names_ok && i < t.joint_names_size(); ++i) names_ok = t.joint_names(i) == joints[i].name;
      if (!names_ok) {
        std::string expected;
        for (const auto& j : joints) expected += (expected.empty() ? "" : ", ") + j.name;
        return fail(step, 0, "format", {r}, {}, where + ".trajectory.joint_names must be [" + expected + "]"), false;
      }
      double last = 0.0;
      for (int w = 0; w < t.waypoints_size(); ++w) {
        const auto& wp = t.waypoints(w);
        const std::string wf = where + ".trajectory.waypoints[" + std::to_string(w) + "]";
        if (wp.positions_size() != robot.model->dof())
          return fail(step, wp.time(), "format", {r}, {},
                      wf + ": expected " + std::to_string(robot.model->dof()) + " positions"),
                 false;
        if (!(wp.time() >= last) || !std::isfinite(wp.time()))
          return fail(step, wp.time(), "format", {r}, {}, wf + ".time: times must be finite, >= 0 and non-decreasing"),
                 false;
        last = wp.time();
        Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(wp.positions().data(), wp.positions_size());
        for (int i = 0; i < q.size(); ++i) {
          const Joint& jt = joints[i];
          const bool planar_xy = jt.kind == Joint::Kind::kPlanarX || jt.kind == Joint::Kind::kPlanarY;
          const double lo = (jt.is_bounded() || planar_xy) ? robot.lower[i] : -1e9;
          const double hi = (jt.is_bounded() || planar_xy) ? robot.upper[i] : 1e9;
          if (!std::isfinite(q[i]) || q[i] < lo - 1e-6 || q[i] > hi + 1e-6)
            return fail(step, wp.time(), "joint-limit", {r}, {},
                        wf + ": joint " + jt.name + " = " + std::to_string(q[i]) + " is outside [" +
                            std::to_string(lo) + ", " + std::to_string(hi) + "]"),
                   false;
        }
        paths[r].times.push_back(wp.time());
        paths[r].configs.push_back(q);
        if (wp.velocities_size() != 0 && wp.velocities_size() != robot.model->dof())
          return fail(step, wp.time(), "format", {r}, {},
                      wf + ": expected " + std::to_string(robot.model->dof()) + " velocities or none"),
                 false;
        if (wp.velocities_size() != 0) {
          paths[r].velocities.emplace_back(
              Eigen::Map<const Eigen::VectorXd>(wp.velocities().data(), wp.velocities_size()));
          if (!paths[r].velocities.back().allFinite())
            return fail(step, wp.time(), "format", {r}, {}, wf + ".velocities: must be finite"), false;
        }
      }
      if (!paths[r].velocities.empty() && paths[r].velocities.size() != paths[r].configs.size())
        return fail(step, 0, "format", {r}, {}, where + ": either every waypoint gives velocities or none does"), false;
      if (paths[r].velocities.empty()) untimed_ = true;
      if (!check_limits(step, r, paths[r])) return false;
      if (!same_configuration(r, paths[r].configs.front(), q_[r]))
        return fail(step, 0, "continuity", {r}, {},
                    "trajectory does not start where the robot is (end of the previous step)"),
               false;
    }
    return true;
  }

  /// Joint velocity limits on every trajectory, acceleration limits where velocities are given
  /// (a linear trajectory turns its corners with unbounded acceleration, so none is claimed).
  /// On a Hermite segment the velocity is quadratic and the acceleration linear in time, so
  /// their extremes are at the ends or at the velocity's turning point.
  bool check_limits(int step, int r, const TimedPath& path) {
    const RobotInstance& robot = scene_.robots()[r];
    const auto& joints = robot.model->joints();
    for (std::size_t i = 1; i < path.times.size(); ++i) {
      const double h = path.times[i] - path.times[i - 1];
      if (h <= 0) {
        if (!same_configuration(r, path.configs[i], path.configs[i - 1]))
          return fail(step, path.times[i], "velocity", {r}, {}, "robot jumps between two waypoints at the same time"),
                 false;
        continue;
      }
      for (int j = 0; j < robot.model->dof(); ++j) {
        const double dp = path.configs[i][j] - path.configs[i - 1][j];
        double v_peak = std::abs(dp / h), a_peak = 0.0;
        if (!path.velocities.empty()) {
          const double v0 = path.velocities[i - 1][j], v1 = path.velocities[i][j];
          const double A = -6 * dp / h + 3 * v0 + 3 * v1, B = 6 * dp / h - 4 * v0 - 2 * v1;  // v(s) = A s^2 + B s + v0
          v_peak = std::max(std::abs(v0), std::abs(v1));
          if (A != 0 && -B / (2 * A) > 0 && -B / (2 * A) < 1) v_peak = std::max(v_peak, std::abs(v0 - B * B / (4 * A)));
          a_peak = std::max(std::abs(B), std::abs(2 * A + B)) / h;
        }
        const double v_max = robot.max_velocity[j], a_max = robot.max_acceleration[j];
        if (v_peak > v_max * (1 + options_.limit_tolerance) + 1e-9)
          return fail(step, path.times[i - 1], "velocity", {r}, {},
                      "joint " + joints[j].name + " reaches " + std::to_string(v_peak) + " /s, over its limit " +
                          std::to_string(v_max)),
                 false;
        if (a_peak > a_max * (1 + options_.limit_tolerance) + 1e-9)
          return fail(step, path.times[i - 1], "acceleration", {r}, {},
                      "joint " + joints[j].name + " reaches " + std::to_string(a_peak) + " /s^2, over its limit " +
                          std::to_string(a_max)),
                 false;
      }
    }
    if (!path.velocities.empty() && (!path.velocities.front().isZero(1e-9) || !path.velocities.back().isZero(1e-9)))
      return fail(step, path.times.front(), "velocity", {r}, {}, "a timed trajectory must start and end at rest"),
             false;
    return true;
  }

  /// Steps back to back on the plan clock, each long enough for its motions and events.
  void check_clock() {
    if (plan_.duration_s() == 0.0 && std::all_of(plan_.steps().begin(), plan_.steps().end(),
                                                 [](const proto::TimeStep& ts) { return ts.end_time() == 0.0; }))
      return;  // an untimed plan: steps back to back by convention
    double clock = 0.0;
    for (int j = 0; j < plan_.steps_size() && !stop_; ++j) {
      const auto& ts = plan_.steps(j);
      if (!std::isfinite(ts.start_time()) || std::abs(ts.start_time() - clock) > 1e-6)
        return fail(j + 1, 0, "timing", {}, {},
                    "start_time " + std::to_string(ts.start_time()) + " is not the previous step's end_time " +
                        std::to_string(clock));
      double needed = 0.0;
      for (const auto& m : ts.motions())
        for (const auto& wp : m.trajectory().waypoints()) needed = std::max(needed, wp.time());
      for (const auto& a : ts.actions()) needed = std::max({needed, a.pick_time(), a.handover_time(), a.place_time()});
      if (!std::isfinite(ts.end_time()) || ts.end_time() - ts.start_time() < needed - 1e-6)
        return fail(j + 1, needed, "timing", {}, {},
                    "end_time " + std::to_string(ts.end_time()) + " leaves the step less time than its motions take (" +
                        std::to_string(needed) + " s)");
      clock = ts.end_time();
    }
    if (!stop_ && std::abs(plan_.duration_s() - clock) > 1e-6)
      fail(0, 0, "timing", {}, {},
           "duration_s " + std::to_string(plan_.duration_s()) + " is not the last step's end_time " +
               std::to_string(clock));
  }

  // ---- replay ---------------------------------------------------------------------------
  void replay_step(int step, const proto::TimeStep& ts) {
    std::vector<StepAction> actions;
    std::vector<TimedPath> paths;
    if (!parse_actions(step, ts, actions) || !parse_motions(step, ts, paths)) return;

    std::vector<double> breaks{0.0};
    for (const auto& p : paths) breaks.insert(breaks.end(), p.times.begin(), p.times.end());
    for (const auto& a : actions) breaks.insert(breaks.end(), {a.t_pick, a.t_handover, a.t_place});
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

    std::vector<double> samples;
    for (std::size_t b = 0; b < breaks.size(); ++b) {
      if (b > 0 && !configurations_only_) {
        // A Hermite piece may bulge past its ends: bound its travel by its end speeds too.
        double delta = 0.0;
        const double h = breaks[b] - breaks[b - 1];
        for (std::size_t r = 0; r < paths.size(); ++r) {
          const int dof = static_cast<int>(q_[r].size());
          delta = std::max({delta,
                            (paths[r].at(breaks[b], q_[r]) - paths[r].at(breaks[b - 1], q_[r])).cwiseAbs().maxCoeff(),
                            h * paths[r].velocity_at(breaks[b - 1], dof).cwiseAbs().maxCoeff(),
                            h * paths[r].velocity_at(breaks[b], dof).cwiseAbs().maxCoeff()});
        }
        const int n = std::max(1, static_cast<int>(std::ceil(delta / options_.resolution)));
        for (int k = 1; k < n; ++k) samples.push_back(breaks[b - 1] + (breaks[b] - breaks[b - 1]) * k / n);
      }
      samples.push_back(breaks[b]);
    }
    std::sort(samples.begin(), samples.end());

    untimed_duration_ += breaks.back();
    std::vector<char> event_done(actions.size() * 3, 0);
    for (double t : samples) {
      if (stop_) return;
      check_instant(step, t, actions, paths, event_done);
    }
    if (stop_) return;
    for (std::size_t r = 0; r < paths.size(); ++r)
      if (!paths[r].configs.empty()) q_[r] = paths[r].configs.back();
    for (const auto& a : actions) {
      pose_[a.object] = a.place_pose;
      world_.set_object_pose(a.object, a.place_pose);
      moved_[a.object] = 1;
    }
  }

  void check_instant(int step, double t, const std::vector<StepAction>& actions, const std::vector<TimedPath>& paths,
                     std::vector<char>& event_done) {
    const int n_robots = static_cast<int>(scene_.robots().size());
    std::vector<Eigen::VectorXd> q(n_robots);
    for (int r = 0; r < n_robots; ++r) q[r] = paths[r].at(t, q_[r]);

    // Who holds what at t; objects of this step's actions get their pose at t.
    std::vector<std::optional<Carried>> carried(n_robots);
    std::vector<int> handled_by(n_robots, -1);  // the object each robot manipulates this step
    std::vector<int> carried_objects;
    for (std::size_t k = 0; k < actions.size(); ++k) {
      const StepAction& a = actions[k];
      handled_by[a.pick_robot] = a.object;
      handled_by[a.place_robot] = a.object;
      const Carried by_pick{a.object, a.pick_grasp->tool_in_object.inverse()};
      const Carried by_place{a.object, a.place_grasp->tool_in_object.inverse()};
      if (!event_done[3 * k] && t >= a.t_pick) {
        event_done[3 * k] = 1;
        const Pose3 held = world_.carried_pose(a.pick_robot, q[a.pick_robot], by_pick);
        if (!same_pose(held, pose_[a.object]))
          return fail(
              step, t, "grasp", {a.pick_robot}, {a.object},
              "at pick_time the pick grasp does not hold the object where it is: " + describe(held, pose_[a.object]));
      }
      if (a.handover && !event_done[3 * k + 1] && t >= a.t_handover) {
        event_done[3 * k + 1] = 1;
        const Pose3 from = world_.carried_pose(a.pick_robot, q[a.pick_robot], by_pick);
        const Pose3 to = world_.carried_pose(a.place_robot, q[a.place_robot], by_place);
        if (!same_pose(from, to))
          return fail(step, t, "handover", {a.pick_robot, a.place_robot}, {a.object},
                      "at handover_time the two grasps do not hold the object at one pose: " + describe(from, to));
        if (a.handover_point >= 0 && !same_pose(from, scene_.handover_points()[a.handover_point].object_pose))
          return fail(step, t, "handover", {a.pick_robot, a.place_robot}, {a.object},
                      "handover is not at its handover point: " +
                          describe(from, scene_.handover_points()[a.handover_point].object_pose));
      }
      if (!event_done[3 * k + 2] && t >= a.t_place) {
        event_done[3 * k + 2] = 1;
        const Pose3 released = world_.carried_pose(a.place_robot, q[a.place_robot], by_place);
        if (!same_pose(released, a.place_pose))
          return fail(step, t, "placement", {a.place_robot}, {a.object},
                      "at place_time the object is not at place_pose: " + describe(released, a.place_pose));
        world_.set_object_pose(a.object, a.place_pose);
        ObstacleSet others = world_.all_objects();
        others.remove(a.object);
        for (const auto& other : actions)  // objects still in hand are checked as carried
          if (other.object != a.object && t < other.t_place && t >= other.t_pick) others.remove(other.object);
        if (world_.shape_collides(scene_.objects()[a.object].shape, a.place_pose, others))
          return fail(step, t, "placement", {a.place_robot}, {a.object}, "placed object collides with another object");
      }
      if (t >= a.t_pick && t < a.t_place) {
        const int holder = t < a.t_handover ? a.pick_robot : a.place_robot;
        carried[holder] = holder == a.pick_robot && t < a.t_handover ? by_pick : by_place;
        world_.set_object_pose(a.object, world_.carried_pose(holder, q[holder], *carried[holder]));
        carried_objects.push_back(a.object);
      } else {
        world_.set_object_pose(a.object, t < a.t_pick ? pose_[a.object] : a.place_pose);
      }
    }
    ++report_.samples_checked;

    ObstacleSet resting = world_.all_objects();
    for (int o : carried_objects) resting.remove(o);
    // With configurations only, a robot between two of its listed configurations is on a motion
    // that is not checked against objects (nor is its load); robots and loads still meet.
    std::vector<char> unchecked(n_robots, 0);
    for (int r = 0; r < n_robots && configurations_only_; ++r) unchecked[r] = paths[r].between_waypoints(t);
    for (int r = 0; r < n_robots; ++r) {
      // The object this robot manipulates, while resting, may touch only its gripper.
      const bool target_resting = handled_by[r] >= 0 && resting.contains(handled_by[r]);
      if (!unchecked[r]) {
        ObstacleSet obstacles = resting;
        if (target_resting) obstacles.remove(handled_by[r]);
        const int target = target_resting ? handled_by[r] : -1;
        FreeCheck check = free_check(q[r], carried[r], target, obstacles);
        if (!(check == free_robot_[r])) {
          if (world_.robot_collides(r, q[r], obstacles, carried[r], target)) {
            std::vector<char> hit;
            world_.mark_objects_hit(r, q[r], obstacles, carried[r], hit);
            std::vector<int> objects;
            for (std::size_t o = 0; o < hit.size(); ++o)
              if (hit[o]) objects.push_back(static_cast<int>(o));
            if (carried[r]) objects.push_back(carried[r]->object);
            return fail(step, t, "collision", {r}, objects,
                        objects.empty() || (objects.size() == 1 && carried[r])
                            ? "robot collides with itself or its load, or the load hits something"
                            : "robot or its load collides with an object");
          }
          free_robot_[r] = std::move(check);
        }
      }
      for (int o : carried_objects) {
        if (carried[r] && carried[r]->object == o) continue;
        if (world_.robot_touches(r, q[r], scene_.objects()[o].shape, world_.object_pose(o), handled_by[r] == o))
          return fail(step, t, "collision", {r}, {o}, "robot collides with an object carried by another robot");
      }
    }
    for (int a = 0; a < n_robots; ++a)
      for (int b = a + 1; b < n_robots; ++b) {
        auto& last = free_pair_[{a, b}];
        if (last.first.size() && last.first == q[a] && last.second == q[b]) continue;
        if (world_.robots_collide(a, q[a], std::nullopt, b, q[b], std::nullopt))
          return fail(step, t, "collision", {a, b}, {}, "robots collide with each other");
        last = {q[a], q[b]};
      }
    for (int o : carried_objects) {
      int holder = -1;
      for (int r = 0; r < n_robots; ++r)
        if (carried[r] && carried[r]->object == o) holder = r;
      ObstacleSet others = world_.all_objects();
      if (holder >= 0 && unchecked[holder]) {
        others = world_.no_objects();
        for (int c : carried_objects) others.add(c);
      }
      others.remove(o);
      if (world_.shape_collides(scene_.objects()[o].shape, world_.object_pose(o), others))
        return fail(step, t, "collision", {}, {o}, "carried object collides with another object");
    }
  }

  /// Everything a robot's check against resting objects depends on. A robot found free is
  /// not checked again while all of it stays the same (a robot waiting while another moves).
  struct FreeCheck {
    Eigen::VectorXd q;
    int carried = -1, target = -1;
    Pose3 carried_in_tool = Pose3::Identity();
    std::vector<char> obstacles;
    std::vector<Pose3> obstacle_poses;
    bool operator==(const FreeCheck& o) const {
      return q.size() == o.q.size() && q == o.q && carried == o.carried && target == o.target &&
             carried_in_tool.matrix() == o.carried_in_tool.matrix() && obstacles == o.obstacles &&
             std::equal(obstacle_poses.begin(), obstacle_poses.end(), o.obstacle_poses.begin(), o.obstacle_poses.end(),
                        [](const Pose3& x, const Pose3& y) { return x.matrix() == y.matrix(); });
    }
  };
  FreeCheck free_check(const Eigen::VectorXd& q, const std::optional<Carried>& carried, int target,
                       const ObstacleSet& obstacles) const {
    FreeCheck c{q,
                carried ? carried->object : -1,
                target,
                carried ? carried->object_in_tool : Pose3::Identity(),
                obstacles.active,
                {}};
    for (std::size_t o = 0; o < obstacles.active.size(); ++o)
      if (obstacles.active[o]) c.obstacle_poses.push_back(world_.object_pose(static_cast<int>(o)));
    return c;
  }

  void check_goal() {
    for (const auto& [object, region] : scene_.goal())
      if (!scene_.regions()[region].contains(scene_.objects()[object].shape, pose_[object]))
        fail(0, 0, "goal", {}, {object},
             "goal INREGION(" + scene_.objects()[object].name + ", " + scene_.regions()[region].name +
                 ") is not reached");
  }

  const Scene& scene_;
  const proto::Plan& plan_;
  ValidatorOptions options_;
  CollisionWorld world_;
  std::vector<Eigen::VectorXd> q_;
  std::vector<Pose3> pose_;
  std::vector<char> moved_;
  std::vector<FreeCheck> free_robot_;  ///< per robot: the last check that found it free
  std::map<std::pair<int, int>, std::pair<Eigen::VectorXd, Eigen::VectorXd>> free_pair_;  ///< robots found apart
  bool configurations_only_ = false;
  bool untimed_ = false;           ///< some trajectory gives no velocities
  double untimed_duration_ = 0.0;  ///< steps back to back, for plans without a clock
  bool stop_ = false;
  ValidationReport report_;
};

}  // namespace

std::string Violation::to_string() const {
  std::ostringstream out;
  if (step > 0)
    out << "step " << step << " t=" << time << "s ";
  else
    out << "end state ";
  out << kind;
  if (!robots.empty()) {
    out << " [robots";
    for (const auto& r : robots) out << " " << r;
    out << "]";
  }
  if (!objects.empty()) {
    out << " [objects";
    for (const auto& o : objects) out << " " << o;
    out << "]";
  }
  out << ": " << message;
  return out.str();
}

ValidationReport validate_plan(const Scene& scene, const proto::Plan& plan, const ValidatorOptions& options) {
  return Replay(scene, plan, options).run();
}

}  // namespace gtamp
