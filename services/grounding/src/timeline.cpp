// The timeline of one step: phases recorded in planning order, then timed.
//
// Why the concurrent schedule is safe where it is not checked: phases are timed in the
// order they were planned, and phase p was planned with every other robot standing where
// its earlier phases left it and every object as their events left it. Once all those
// earlier phases have ended (time L below), the world is exactly that, so p may run from
// then on unchecked. Before L, p (its robot, its load, the object it places) is checked in
// time against everything the earlier phases move; nothing else changes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "gtamp/grounding/grounding.hpp"
#include "gtamp/motion/trajectory_timing.hpp"

namespace gtamp {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();
/// Largest change of any coordinate between checked instants (rad or m), as the validator's.
constexpr double kCheckResolution = 0.0025;
/// Candidates are first screened at this many times the resolution.
constexpr double kCoarseFactor = 4.0;
/// Start times tried for a phase before it waits for every earlier phase to end.
constexpr int kMaxCandidates = 16;

class Scheduler {
 public:
  Scheduler(const Scene& scene, CollisionWorld& world, const ObstacleSet& obstacles,
            const std::vector<Timeline::Phase>& phases, const std::vector<TimelineAction>& actions)
      : scene_(scene),
        world_(world),
        obstacles_(obstacles),
        phases_(phases),
        actions_(actions),
        n_robots_(static_cast<int>(scene.robots().size())) {
    const bool vertices = scene.settings().motion_mode == MotionMode::kConfigurations;
    for (const auto& p : phases) {
      const RobotInstance& robot = scene.robots()[static_cast<std::size_t>(p.robot)];
      timed_.push_back({time_parameterize(p.path, robot.max_velocity, robot.max_acceleration,
                                          vertices ? TimingProfile::kVerticesOnly : TimingProfile::kTimeOptimal),
                        kNever});
    }
    handled_.assign(static_cast<std::size_t>(n_robots_), -1);
    for (const auto& a : actions) handled_[a.pick_robot] = handled_[a.place_robot] = a.object;
    for (const auto& a : actions) saved_poses_.emplace_back(a.object, world.object_pose(a.object));
  }

  ~Scheduler() {
    for (const auto& [o, pose] : saved_poses_) world_.set_object_pose(o, pose);
  }

  StepTiming run() {
    const bool sequential = scene_.settings().execution == Execution::kSequential;
    for (std::size_t p = 0; p < phases_.size(); ++p) {
      const int r = phases_[p].robot;
      double earliest = 0.0, others_end = 0.0, all_end = 0.0;
      for (std::size_t q = 0; q < p; ++q) {
        all_end = std::max(all_end, end(q));
        if (phases_[q].robot == r)
          earliest = std::max(earliest, end(q));
        else
          others_end = std::max(others_end, end(q));
      }
      for (int q : phases_[p].after) earliest = std::max(earliest, end(static_cast<std::size_t>(q)));
      for (int q : phases_[p].finish_after)
        earliest = std::max(earliest, end(static_cast<std::size_t>(q)) - timed_[p].trajectory.duration());
      timed_[p].start = sequential ? std::max(earliest, all_end) : choose_start(p, earliest, others_end);
    }
    return result();
  }

 private:
  struct Timed {
    TimedTrajectory trajectory;
    double start;
  };
  struct State {
    std::vector<Eigen::VectorXd> q;
    std::vector<std::optional<Carried>> carried;  ///< per robot
    std::vector<int> in_hand;                     ///< objects carried at this instant
  };

  double end(std::size_t p) const { return timed_[p].start + timed_[p].trajectory.duration(); }

  /// The first candidate start in [earliest, others_end) at which phase p is clear of the
  /// earlier phases; others_end when none is (from there on nothing else moves).
  double choose_start(std::size_t p, double earliest, double others_end) {
    if (earliest >= others_end) return earliest;
    std::vector<double> candidates{earliest};
    for (std::size_t q = 0; q < p; ++q)
      if (phases_[q].robot != phases_[p].robot && end(q) > earliest && end(q) < others_end)
        candidates.push_back(end(q));
    for (int k = 1; k < 8; ++k) candidates.push_back(earliest + (others_end - earliest) * k / 8.0);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    if (candidates.size() > static_cast<std::size_t>(kMaxCandidates)) candidates.resize(kMaxCandidates);
    for (double s : candidates) {
      timed_[p].start = s;
      if (clear(p, s, others_end, kCoarseFactor * kCheckResolution) && clear(p, s, others_end, kCheckResolution))
        return s;
    }
    return others_end;
  }

  /// Whether phase p, started at `from` (timed_[p].start), collides with nothing during
  /// [from, until]: its robot and load against everything, and the others against what it
  /// carries or places. With configurations only, every robot at the instants the plan
  /// lists, since those are the only ones checked (the motion between them is not).
  bool clear(std::size_t p, double from, double until, double resolution) {
    const bool vertices = scene_.settings().motion_mode == MotionMode::kConfigurations;
    const std::vector<double> instants = vertices ? knots(p, from, until) : samples(p, from, until, resolution);
    const int r = phases_[p].robot;
    for (double t : instants) {
      const State st = state(p, t);
      if (vertices) {
        for (int b = 0; b < n_robots_; ++b)
          if (!robot_clear(b, st, !between_configurations(b, p, t))) return false;
      } else if (!robot_clear(r, st) || !placed_clear(p, r, t, st)) {
        return false;
      }
    }
    return true;
  }

  /// Every waypoint and event time of phases 0..p inside [from, until].
  std::vector<double> knots(std::size_t p, double from, double until) const {
    std::vector<double> out;
    for (std::size_t q = 0; q <= p; ++q)
      for (double t : timed_[q].trajectory.times)
        if (t + timed_[q].start >= from && t + timed_[q].start <= until) out.push_back(t + timed_[q].start);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  /// Instants in [from, until] between which no coordinate of any robot changes by more than
  /// `resolution`. Between consecutive knots every joint moves monotonically.
  std::vector<double> samples(std::size_t p, double from, double until, double resolution) {
    std::vector<double> breaks = knots(p, from, until);
    breaks.push_back(from);
    breaks.push_back(until);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    std::vector<double> out{breaks.front()};
    State previous = state(p, breaks.front());
    for (std::size_t b = 1; b < breaks.size(); ++b) {
      State next = state(p, breaks[b]);
      double delta = 0.0;
      for (int r = 0; r < n_robots_; ++r) delta = std::max(delta, (next.q[r] - previous.q[r]).cwiseAbs().maxCoeff());
      const int n = std::max(1, static_cast<int>(std::ceil(delta / resolution)));
      for (int k = 1; k <= n; ++k) out.push_back(breaks[b - 1] + (breaks[b] - breaks[b - 1]) * k / n);
      previous = std::move(next);
    }
    return out;
  }

  /// Robot b's configuration at t under the phases timed so far (phases 0..p).
  Eigen::VectorXd configuration(int b, std::size_t p, double t) const {
    const Timed* last = nullptr;
    for (std::size_t q = 0; q <= p; ++q)
      if (phases_[q].robot == b && timed_[q].start <= t) last = &timed_[q];
    if (!last) {
      for (std::size_t q = 0; q <= p; ++q)
        if (phases_[q].robot == b) return phases_[q].path.front();
      return scene_.robots()[static_cast<std::size_t>(b)].home;
    }
    Eigen::VectorXd q;
    sample_trajectory(last->trajectory, t - last->start, q);
    return q;
  }

  double event_time(int phase, std::size_t p) const {
    return phase < 0 || static_cast<std::size_t>(phase) > p ? kNever : end(static_cast<std::size_t>(phase));
  }

  /// Every robot's configuration and every action object's pose at t (set in the world).
  State state(std::size_t p, double t) {
    State st;
    for (int b = 0; b < n_robots_; ++b) st.q.push_back(configuration(b, p, t));
    st.carried.resize(static_cast<std::size_t>(n_robots_));
    for (const auto& a : actions_) {
      const double t_pick = event_time(a.pick_phase, p), t_place = event_time(a.place_phase, p);
      const double t_handover = a.handover_phase >= 0 ? event_time(a.handover_phase, p) : t_place;
      if (t < t_pick || t >= t_place) {
        world_.set_object_pose(a.object, t < t_pick ? a.start_pose : a.place_pose);
        continue;
      }
      const bool first = t < t_handover;
      const int holder = first ? a.pick_robot : a.place_robot;
      st.carried[holder] = first ? a.by_pick : a.by_place;
      world_.set_object_pose(a.object, world_.carried_pose(holder, st.q[holder], *st.carried[holder]));
      st.in_hand.push_back(a.object);
    }
    return st;
  }

  /// Whether robot b, at t, is strictly between two different configurations of its path.
  bool between_configurations(int b, std::size_t p, double t) const {
    for (std::size_t q = 0; q <= p; ++q) {
      if (phases_[q].robot != b || t <= timed_[q].start || t >= end(q)) continue;
      const auto& tr = timed_[q].trajectory;
      const double local = t - timed_[q].start;
      const std::size_t i =
          static_cast<std::size_t>(std::upper_bound(tr.times.begin(), tr.times.end(), local) - tr.times.begin());
      if (i == 0 || i >= tr.times.size()) return false;
      return std::abs(local - tr.times[i - 1]) > 1e-9 && std::abs(tr.times[i] - local) > 1e-9 &&
             tr.positions[i] != tr.positions[i - 1];
    }
    return false;
  }

  /// Robot r and its load against the other robots and the loads of others, and unless
  /// `against_objects` is false (a motion between configurations that are the only ones
  /// checked), against the resting objects; the object it handles may touch its gripper.
  bool robot_clear(int r, const State& st, bool against_objects = true) {
    const Eigen::VectorXd& q = st.q[r];
    for (int b = 0; b < n_robots_; ++b)
      if (b != r && world_.robots_collide(r, q, std::nullopt, b, st.q[b], std::nullopt)) return false;
    ObstacleSet resting = obstacles_;
    for (int o : st.in_hand)
      if (resting.contains(o)) resting.remove(o);
    const int handled = handled_[r];
    const int target = resting.contains(handled) ? handled : -1;
    if (target >= 0) resting.remove(target);
    if (against_objects && world_.robot_collides(r, q, resting, st.carried[r], target)) return false;
    for (int o : st.in_hand) {
      if (st.carried[r] && st.carried[r]->object == o) continue;
      if (world_.robot_touches(r, q, scene_.objects()[o].shape, world_.object_pose(o), handled == o)) return false;
    }
    if (!st.carried[r]) return true;
    const int load = st.carried[r]->object;
    for (int b = 0; b < n_robots_; ++b)
      if (b != r &&
          world_.robot_touches(b, st.q[b], scene_.objects()[load].shape, world_.object_pose(load), handled_[b] == load))
        return false;
    ObstacleSet loads = world_.no_objects();
    for (int o : st.in_hand)
      if (o != load) loads.add(o);
    return !world_.shape_collides(scene_.objects()[load].shape, world_.object_pose(load), loads);
  }

  /// When phase p places an object, that object at rest against the other robots and loads.
  bool placed_clear(std::size_t p, int r, double t, const State& st) {
    for (const auto& a : actions_) {
      if (a.place_phase != static_cast<int>(p) || t < end(p)) continue;
      const Shape& shape = scene_.objects()[a.object].shape;
      for (int b = 0; b < n_robots_; ++b)
        if (b != r && world_.robot_touches(b, st.q[b], shape, a.place_pose, handled_[b] == a.object)) return false;
      ObstacleSet placed = world_.no_objects();
      placed.add(a.object);
      for (int o : st.in_hand)
        if (world_.shape_collides(scene_.objects()[o].shape, world_.object_pose(o), placed)) return false;
    }
    return true;
  }

  StepTiming result() const {
    StepTiming out;
    out.motions.resize(static_cast<std::size_t>(n_robots_));
    for (std::size_t p = 0; p < phases_.size(); ++p) {
      TimedPath& path = out.motions[static_cast<std::size_t>(phases_[p].robot)];
      const Timed& timed = timed_[p];
      const TimedTrajectory& tr = timed.trajectory;
      std::size_t first = 0;
      if (!path.times.empty() && path.times.back() >= timed.start - 1e-12) first = 1;  // continues without a pause
      for (std::size_t k = first; k < tr.times.size(); ++k) {
        path.times.push_back(timed.start + tr.times[k]);
        path.configs.push_back(tr.positions[k]);
        path.velocities.push_back(tr.velocities[k]);
      }
    }
    for (const auto& a : actions_) {
      const std::size_t last = phases_.size() - 1;
      StepTiming::Events e;
      e.pick = event_time(a.pick_phase, last);
      e.place = event_time(a.place_phase, last);
      e.handover = a.handover_phase >= 0 ? event_time(a.handover_phase, last) : e.place;
      out.events.push_back(e);
    }
    return out;
  }

  const Scene& scene_;
  CollisionWorld& world_;
  const ObstacleSet& obstacles_;
  const std::vector<Timeline::Phase>& phases_;
  const std::vector<TimelineAction>& actions_;
  const int n_robots_;
  std::vector<Timed> timed_;
  std::vector<int> handled_;  ///< per robot: the object it handles in this step, or -1
  std::vector<std::pair<int, Pose3>> saved_poses_;
};

}  // namespace

Timeline::Timeline(const Scene& scene) : scene_(&scene) {
  for (const auto& r : scene.robots()) current_.push_back(r.home);
}

int Timeline::append(int robot, const JointPath& path, const std::optional<Carried>& carried, std::vector<int> after,
                     std::vector<int> finish_after) {
  if (path.empty()) return -1;
  phases_.push_back({robot, path, carried, std::move(after), std::move(finish_after)});
  current_.at(static_cast<std::size_t>(robot)) = path.back();
  return static_cast<int>(phases_.size()) - 1;
}

std::vector<std::pair<int, Eigen::VectorXd>> Timeline::others(int robot) const {
  std::vector<std::pair<int, Eigen::VectorXd>> out;
  for (std::size_t r = 0; r < current_.size(); ++r)
    if (static_cast<int>(r) != robot) out.emplace_back(static_cast<int>(r), current_[r]);
  return out;
}

StepTiming Timeline::schedule(CollisionWorld& world, const ObstacleSet& obstacles) const {
  return Scheduler(*scene_, world, obstacles, phases_, actions_).run();
}

void Timeline::time_step(GroundedStep& step, CollisionWorld& world, const ObstacleSet& obstacles) const {
  StepTiming timing = schedule(world, obstacles);
  for (std::size_t k = 0; k < step.actions.size(); ++k) {
    step.actions[k].t_pick = timing.events.at(k).pick;
    step.actions[k].t_handover = timing.events.at(k).handover;
    step.actions[k].t_place = timing.events.at(k).place;
  }
  step.motions = std::move(timing.motions);
}

}  // namespace gtamp
