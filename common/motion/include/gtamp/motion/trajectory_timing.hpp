#pragma once
/// Time parameterisation of joint paths under per-joint velocity and acceleration limits.
#include <Eigen/Core>
#include <vector>

namespace gtamp {

/// Positions and velocities at times (s from the trajectory's start). Between samples each
/// joint follows the cubic Hermite spline through them, which reproduces the profiles below
/// exactly: a sample sits wherever the acceleration changes.
struct TimedTrajectory {
  std::vector<double> times;
  std::vector<Eigen::VectorXd> positions, velocities;
  double duration() const { return times.empty() ? 0.0 : times.back(); }
};

enum class TimingProfile {
  /// Along each straight segment of the path, the fastest motion from rest to rest: full
  /// acceleration, cruise at the speed limit, full deceleration (a triangle when the segment
  /// is too short to reach it). Consecutive collinear segments are one segment. A path with
  /// corners stops at each corner: turning one at speed would need unbounded acceleration or
  /// a path other than the one that was collision-checked.
  kTimeOptimal,
  /// One cubic per segment, at rest at every vertex, and no samples but the vertices: for
  /// plans that give only configurations (the motion between them is not checked, so no
  /// other configuration may appear in the plan). Peak speed 1.5 D/T, peak acceleration 6 D/T^2.
  kVerticesOnly,
};

/// Times `path` (at least one configuration) so that no joint exceeds `max_velocity` or
/// `max_acceleration` (both positive, one entry per joint). Starts and ends at rest.
TimedTrajectory time_parameterize(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& max_velocity,
                                  const Eigen::VectorXd& max_acceleration, TimingProfile profile);

/// The trajectory's position and velocity at t (clamped into [0, duration]).
void sample_trajectory(const TimedTrajectory& trajectory, double t, Eigen::VectorXd& position,
                       Eigen::VectorXd* velocity = nullptr);

}  // namespace gtamp
