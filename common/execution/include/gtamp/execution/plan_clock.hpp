#pragma once
/// A plan on one clock: every robot's configuration and velocity at any plan time, the
/// steps' start and end times and the gripper events, as a controller would execute them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp::execution {

enum class EventKind { kPick, kHandoverGive, kHandoverTake, kPlace };
/// "pick", "handover_give", "handover_take", "place".
const char* event_name(EventKind kind);

struct Event {
  double time = 0.0;  ///< s on the plan clock
  int robot = -1;     ///< scene robot index
  EventKind kind = EventKind::kPick;
  std::string object;
  int step = 0;    ///< 0-based
  int action = 0;  ///< index in the step's actions
};

struct StepTime {
  double start = 0.0;
  double end = 0.0;
};

/// One robot's trajectory in one step, times on the plan clock, coordinates in the model's
/// chain order. `hermite`: every waypoint gave velocities (else `velocities` are empty).
struct Segment {
  int step = 0;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> positions;
  std::vector<Eigen::VectorXd> velocities;
  bool hermite = false;
};

class PlanClock {
 public:
  /// Throws InputError for robots the scene does not have, joint names that are not a
  /// permutation of the robot's joints, or waypoints of the wrong size. It checks nothing
  /// else (continuity, limits, collisions: use validate_plan first).
  PlanClock(const Scene& scene, const proto::Plan& plan);

  int robot_count() const { return static_cast<int>(segments_.size()); }
  /// plan.duration_s when > 0, else the last step's end (0 for an empty plan).
  double duration() const { return duration_; }
  const std::vector<StepTime>& steps() const { return steps_; }
  /// Sorted by time; ties keep plan order (step, action, then pick, give, take, place).
  const std::vector<Event>& events() const { return events_; }
  /// Robot `r`'s events only, in the same order.
  std::vector<Event> events_of(int r) const;
  /// Robot `r`'s trajectories in time order (robots at rest in a step have none).
  const std::vector<Segment>& segments(int r) const { return segments_[r]; }
  const Eigen::VectorXd& home(int r) const { return home_[r]; }

  /// Configuration and velocity at plan time t; at rest before, between and after motions.
  void state(int r, double t, Eigen::VectorXd& q, Eigen::VectorXd& v) const;
  Eigen::VectorXd position(int r, double t) const;
  Eigen::VectorXd velocity(int r, double t) const;

 private:
  std::vector<StepTime> steps_;
  std::vector<std::vector<Segment>> segments_;
  std::vector<Eigen::VectorXd> home_;
  std::vector<Event> events_;
  double duration_ = 0.0;
};

/// Cubic Hermite interpolation on [0, h] at time s in [0, h], per coordinate.
void hermite(const Eigen::VectorXd& p0, const Eigen::VectorXd& v0, const Eigen::VectorXd& p1, const Eigen::VectorXd& v1,
             double h, double s, Eigen::VectorXd& q, Eigen::VectorXd& v);

}  // namespace gtamp::execution
