#include "gtamp/motion/trajectory_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gtamp {
namespace {

/// Coordinates closer than this are one configuration; directions closer than this are one.
constexpr double kSamePoint = 1e-12;
constexpr double kCollinear = 1e-9;

/// The path's vertices with repeated points dropped and, for the time-optimal profile,
/// interior vertices on a straight line dropped.
std::vector<Eigen::VectorXd> corners(const std::vector<Eigen::VectorXd>& path, bool merge_collinear) {
  std::vector<Eigen::VectorXd> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i] - out.back()).cwiseAbs().maxCoeff() <= kSamePoint) continue;
    if (merge_collinear && out.size() >= 2) {
      const Eigen::VectorXd a = (out.back() - out[out.size() - 2]).normalized();
      const Eigen::VectorXd b = (path[i] - out.back()).normalized();
      if (a.dot(b) >= 1.0 - kCollinear)
        out.back() = path[i];
      else
        out.push_back(path[i]);
    } else {
      out.push_back(path[i]);
    }
  }
  return out;
}

/// Largest path speed and acceleration (in units of the segment, s from 0 to 1) that keep
/// every joint within its limits along `delta`.
void segment_limits(const Eigen::VectorXd& delta, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax, double& vs,
                    double& as) {
  vs = as = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const double d = std::abs(delta[j]);
    if (d <= kSamePoint) continue;
    vs = std::min(vs, vmax[j] / d);
    as = std::min(as, amax[j] / d);
  }
}

void push(TimedTrajectory& out, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  out.times.push_back(t);
  out.positions.push_back(q);
  out.velocities.push_back(v);
}

/// Appends the rest-to-rest trapezoid (or triangle) from a to b, starting at out's end.
void append_time_optimal(TimedTrajectory& out, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax) {
  const Eigen::VectorXd delta = b - a;
  double vs = 0, as = 0;
  segment_limits(delta, vmax, amax, vs, as);
  const double t0 = out.times.back();
  if (vs * vs / as >= 1.0) {  // never reaches cruise speed: accelerate to the middle
    const double t_half = std::sqrt(1.0 / as);
    push(out, t0 + t_half, a + 0.5 * delta, delta * (as * t_half));
    push(out, t0 + 2 * t_half, b, Eigen::VectorXd::Zero(delta.size()));
    return;
  }
  const double t_ramp = vs / as, s_ramp = 0.5 * vs * t_ramp;
  const double t_cruise = (1.0 - 2 * s_ramp) / vs;
  push(out, t0 + t_ramp, a + s_ramp * delta, delta * vs);
  push(out, t0 + t_ramp + t_cruise, b - s_ramp * delta, delta * vs);
  push(out, t0 + 2 * t_ramp + t_cruise, b, Eigen::VectorXd::Zero(delta.size()));
}

/// Appends one rest-to-rest cubic from a to b, as short as the limits allow.
void append_cubic(TimedTrajectory& out, const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& vmax,
                  const Eigen::VectorXd& amax) {
  double vs = 0, as = 0;
  segment_limits(b - a, vmax, amax, vs, as);
  const double t = std::max(1.5 / vs, std::sqrt(6.0 / as));
  push(out, out.times.back() + t, b, Eigen::VectorXd::Zero(a.size()));
}

}  // namespace

TimedTrajectory time_parameterize(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& max_velocity,
                                  const Eigen::VectorXd& max_acceleration, TimingProfile profile) {
  if (path.empty()) throw std::invalid_argument("time_parameterize: empty path");
  const Eigen::Index n = path.front().size();
  if (max_velocity.size() != n || max_acceleration.size() != n || (max_velocity.array() <= 0).any() ||
      (max_acceleration.array() <= 0).any())
    throw std::invalid_argument("time_parameterize: limits must be positive, one per joint");
  const bool optimal = profile == TimingProfile::kTimeOptimal;
  const std::vector<Eigen::VectorXd> vertices = corners(path, optimal);
  TimedTrajectory out;
  push(out, 0.0, vertices.front(), Eigen::VectorXd::Zero(n));
  for (std::size_t i = 1; i < vertices.size(); ++i) {
    if (optimal)
      append_time_optimal(out, vertices[i - 1], vertices[i], max_velocity, max_acceleration);
    else
      append_cubic(out, vertices[i - 1], vertices[i], max_velocity, max_acceleration);
  }
  // The exact path end (merging may have moved nothing, but rounding in a + s*delta may).
  out.positions.back() = path.back();
  return out;
}

void sample_trajectory(const TimedTrajectory& tr, double t, Eigen::VectorXd& position, Eigen::VectorXd* velocity) {
  const auto& ts = tr.times;
  if (t <= ts.front() || ts.size() == 1) {
    position = tr.positions.front();
    if (velocity) *velocity = tr.velocities.front();
    return;
  }
  if (t >= ts.back()) {
    position = tr.positions.back();
    if (velocity) *velocity = tr.velocities.back();
    return;
  }
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const double h = ts[i] - ts[i - 1], s = (t - ts[i - 1]) / h;
  const double s2 = s * s, s3 = s2 * s;
  const Eigen::VectorXd &p0 = tr.positions[i - 1], &p1 = tr.positions[i];
  const Eigen::VectorXd &v0 = tr.velocities[i - 1], &v1 = tr.velocities[i];
  position = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1;
  if (velocity)
    *velocity =
        ((6 * s2 - 6 * s) * p0 + (-6 * s2 + 6 * s) * p1) / h + (3 * s2 - 4 * s + 1) * v0 + (3 * s2 - 2 * s) * v1;
}

}  // namespace gtamp
