#include "gtamp/kinematics/opw.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gtamp {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

/// Values this close to zero are rounding (kept exact so that parameters read cleanly).
double snap(double x) { return std::abs(x) < 1e-12 ? 0.0 : x; }

Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

/// The flange in the OPW base frame at OPW angles `t`.
Pose3 flange_in_base(const OpwParameters& p, const std::array<double, 6>& t) {
  const double t23 = t[1] + t[2];
  const double s2 = std::sin(t[1]), c2 = std::cos(t[1]), s23 = std::sin(t23), c23 = std::cos(t23);
  const Vector3d wrist_in_arm(p.a1 + p.c2 * s2 + p.a2 * c23 + p.c3 * s23, p.b,
                              p.c1 + p.c2 * c2 - p.a2 * s23 + p.c3 * c23);
  const Matrix3d r1 = rot_z(t[0]);
  Pose3 f = Pose3::Identity();
  f.linear() = r1 * rot_y(t23) * rot_z(t[3]) * rot_y(t[4]) * rot_z(t[5]);
  f.translation() = r1 * wrist_in_arm + p.c4 * f.linear().col(2);
  return f;
}

std::array<double, 6> opw_angles(const OpwParameters& p, const std::array<double, 6>& q) {
  std::array<double, 6> t{};
  for (int i = 0; i < 6; ++i) t[i] = p.signs[i] * q[i] - p.offsets[i];
  return t;
}

/// Rotation by `q` about the line through `point` along unit `direction`.
Pose3 screw(const Vector3d& point, const Vector3d& direction, double q) {
  Pose3 t = Pose3::Identity();
  t.linear() = Eigen::AngleAxisd(q, direction).toRotationMatrix();
  t.translation() = point - t.linear() * point;
  return t;
}

/// The point of line (p, d) closest to line (q, e) (d, e unit); p when they are parallel.
Vector3d closest_on_first(const Vector3d& p, const Vector3d& d, const Vector3d& q, const Vector3d& e) {
  const Vector3d r = p - q;
  const double de = d.dot(e);
  const double den = 1.0 - de * de;
  if (den < 1e-12) return p;
  return p + ((de * e.dot(r) - d.dot(r)) / den) * d;
}

double line_distance(const Vector3d& x, const Vector3d& p, const Vector3d& d) {
  const Vector3d r = x - p;
  return (r - r.dot(d) * d).norm();
}

}  // namespace

OpwSolver::OpwSolver(const OpwParameters& parameters, const Pose3& base, const Pose3& flange_to_tool)
    : parameters_(parameters), base_(base), flange_to_tool_(flange_to_tool) {
  if (!(parameters_.c2 > 0.0) || !(std::hypot(parameters_.a2, parameters_.c3) > 0.0))
    throw std::invalid_argument("OpwSolver: c2 and hypot(a2, c3) must be positive");
  for (int s : parameters_.signs)
    if (s != 1 && s != -1) throw std::invalid_argument("OpwSolver: signs must be +1 or -1");
  base_inverse_ = base_.inverse(Eigen::Isometry);
  tool_inverse_ = flange_to_tool_.inverse(Eigen::Isometry);
}

std::optional<OpwSolver> OpwSolver::detect(const std::array<JointAxis, 6>& axes, const Pose3& tool_at_zero,
                                           double tolerance) {
  std::array<Vector3d, 6> p, d;
  for (int i = 0; i < 6; ++i) {
    const double n = axes[i].direction.norm();
    if (!(n > 1e-9) || !std::isfinite(n) || !axes[i].point.allFinite()) return std::nullopt;
    d[i] = axes[i].direction / n;
    p[i] = axes[i].point;
  }
  if (!tool_at_zero.matrix().allFinite()) return std::nullopt;
  const double tol = tolerance;
  // Directions: 1 _|_ 2, 2 || 3, 4 _|_ 3 (axis 4 lies in the arm plane), 4 _|_ 5 _|_ 6.
  if (std::abs(d[0].dot(d[1])) > tol || d[1].cross(d[2]).norm() > tol || std::abs(d[3].dot(d[2])) > tol ||
      std::abs(d[3].dot(d[4])) > tol || std::abs(d[4].dot(d[5])) > tol)
    return std::nullopt;
  // Wrist centre: the point nearest to axes 4, 5, 6 (least squares; 4 _|_ 5 makes it unique).
  Matrix3d normal = Matrix3d::Zero();
  Vector3d rhs = Vector3d::Zero();
  for (int i = 3; i < 6; ++i) {
    const Matrix3d proj = Matrix3d::Identity() - d[i] * d[i].transpose();
    normal += proj;
    rhs += proj * p[i];
  }
  const Vector3d wrist = normal.ldlt().solve(rhs);
  for (int i = 3; i < 6; ++i)
    if (line_distance(wrist, p[i], d[i]) > tol) return std::nullopt;

  // Base frame: z along axis 1 (the sense closer to the root's +z), origin at the root
  // origin's foot on axis 1, y along +-axis 2 (so that axis 1 needs no offset).
  const Vector3d z_b = d[0].z() < 0.0 ? Vector3d(-d[0]) : d[0];
  const Vector3d origin = p[0] - p[0].dot(z_b) * z_b;
  const Vector3d j2 = closest_on_first(p[1], d[1], p[0], d[0]);
  Vector3d y_b = (d[1] - d[1].dot(z_b) * z_b).normalized();
  const double a1_candidate = (j2 - origin).dot(y_b.cross(z_b));
  const double wrist_x = (wrist - origin).dot(y_b.cross(z_b));
  if (a1_candidate < -tol || (std::abs(a1_candidate) <= tol && wrist_x < -tol)) y_b = -y_b;
  Matrix3d r_b;
  r_b.col(0) = y_b.cross(z_b);
  r_b.col(1) = y_b;
  r_b.col(2) = z_b;
  Pose3 base = Pose3::Identity();
  base.linear() = r_b;
  base.translation() = origin;
  const auto in_base = [&](const Vector3d& x) -> Vector3d { return r_b.transpose() * (x - origin); };

  OpwParameters par;
  std::array<double, 6> t0{};  // OPW angles at q = 0
  par.signs[0] = d[0].dot(z_b) > 0.0 ? 1 : -1;
  par.signs[1] = d[1].dot(y_b) > 0.0 ? 1 : -1;
  par.signs[2] = d[2].dot(y_b) > 0.0 ? 1 : -1;
  const Vector3d j2_b = in_base(j2);
  const Vector3d j3_b = in_base(p[2] + (j2 - p[2]).dot(d[2]) * d[2]);
  const Vector3d w_b = in_base(wrist);
  par.a1 = j2_b.x();
  par.c1 = j2_b.z();
  par.b = w_b.y();
  // Upper arm: axis 2 to axis 3 in the arm plane (x, z).
  const double ux = j3_b.x() - j2_b.x(), uz = j3_b.z() - j2_b.z();
  par.c2 = std::hypot(ux, uz);
  if (par.c2 <= tol) return std::nullopt;
  t0[1] = std::atan2(ux, uz);
  // Forearm: axis 4 in the arm plane, sensed so that the wrist centre lies ahead of axis 3.
  const Vector3d d4_b = r_b.transpose() * d[3];
  double fx = d4_b.x(), fz = d4_b.z();
  const double fn = std::hypot(fx, fz);
  fx /= fn;
  fz /= fn;
  const double vx = w_b.x() - j3_b.x(), vz = w_b.z() - j3_b.z();
  par.signs[3] = 1;
  if (vx * fx + vz * fz < 0.0) {
    fx = -fx;
    fz = -fz;
    par.signs[3] = -1;
  }
  const double forearm = std::atan2(fx, fz);  // theta_2 + theta_3
  par.c3 = vx * fx + vz * fz;
  par.a2 = vx * std::cos(forearm) - vz * std::sin(forearm);
  if (std::hypot(par.a2, par.c3) <= tol) return std::nullopt;
  t0[2] = forearm - t0[1];
  // Wrist: axis 5 is R_0c Rz(theta_4) y, axis 6 is R_0c Rz(theta_4) Ry(theta_5) z.
  const Matrix3d r_0c = rot_y(forearm);
  Vector3d e5 = (r_b * r_0c).transpose() * d[4];
  par.signs[4] = e5.y() >= 0.0 ? 1 : -1;
  e5 *= par.signs[4];
  t0[3] = std::atan2(-e5.x(), e5.y());
  Vector3d e6 = (r_b * r_0c * rot_z(t0[3])).transpose() * d[5];
  par.signs[5] = e6.z() >= 0.0 ? 1 : -1;
  e6 *= par.signs[5];
  t0[4] = std::atan2(e6.x(), e6.z());
  par.c4 = (tool_at_zero.translation() - wrist).dot(par.signs[5] * d[5]);
  for (int i = 0; i < 6; ++i) par.offsets[i] = snap(-wrap(t0[i]));
  for (double* x : {&par.a1, &par.a2, &par.b, &par.c1, &par.c2, &par.c3, &par.c4}) *x = snap(*x);

  const Pose3 flange_at_zero = flange_in_base(par, opw_angles(par, {}));
  const Pose3 tool = flange_at_zero.inverse(Eigen::Isometry) * base.inverse(Eigen::Isometry) * tool_at_zero;
  OpwSolver solver(par, base, tool);

  // The checks above imply the OPW structure; this compares the two models at a few
  // configurations anyway (and catches what the tolerance lets through as a whole).
  double scale = 1.0 + (tool_at_zero.translation() - p[0]).norm();
  for (int i = 1; i < 6; ++i) scale = std::max(scale, 1.0 + (p[i] - p[0]).norm());
  const double limit = 100.0 * tol * scale;
  const std::array<std::array<double, 6>, 4> probes{{{0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
                                                     {0.3, -0.7, 1.1, -2.0, 0.9, 2.5},
                                                     {-2.6, 1.4, -0.4, 0.8, -1.7, -1.1},
                                                     {1.9, 2.8, -2.9, 3.0, 2.2, 0.4}}};
  for (const auto& q : probes) {
    Pose3 poe = Pose3::Identity();
    for (int i = 0; i < 6; ++i) poe = poe * screw(p[i], d[i], q[i]);
    poe = poe * tool_at_zero;
    const Pose3 opw = solver.forward(q);
    if (translation_error(poe, opw) > limit || rotation_error(poe, opw) > limit) return std::nullopt;
  }
  return solver;
}

Pose3 OpwSolver::forward(const std::array<double, 6>& q) const {
  return base_ * flange_in_base(parameters_, opw_angles(parameters_, q)) * flange_to_tool_;
}

std::vector<std::array<double, 6>> OpwSolver::solve(const Pose3& tool) const {
  const OpwParameters& p = parameters_;
  std::vector<std::array<double, 6>> out;
  const Pose3 flange = base_inverse_ * tool * tool_inverse_;
  if (!flange.matrix().allFinite()) return out;
  const Matrix3d& r = flange.linear();
  const Vector3d c = flange.translation() - p.c4 * r.col(2);  // wrist centre

  // Axis 1: the wrist centre is Rz(theta_1) (x, b, .) with x = +-n.
  double n2 = c.x() * c.x() + c.y() * c.y() - p.b * p.b;
  if (n2 < 0.0) {
    if (n2 < -1e-18) return out;  // inside the cylinder of radius |b| (beyond 1e-9 m)
    n2 = 0.0;
  }
  const double n = std::sqrt(n2);
  const double heading = std::atan2(c.y(), c.x());
  const double k2 = p.a2 * p.a2 + p.c3 * p.c3, k = std::sqrt(k2);
  const double psi3 = std::atan2(p.a2, p.c3);  // forearm direction to the wrist centre, from axis 4

  std::vector<std::array<double, 6>> candidates;
  for (const double x : {n, -n}) {
    const double t1 = heading - std::atan2(p.b, x);
    // Axes 2, 3: a planar two-link arm (c2, k) from axis 2 to the wrist centre.
    const double dx = x - p.a1, dz = c.z() - p.c1;
    double elbow = (dx * dx + dz * dz - p.c2 * p.c2 - k2) / (2.0 * p.c2 * k);
    if (std::abs(elbow) > 1.0 + 1e-10) continue;  // beyond 1e-10 rounding: out of reach
    elbow = std::clamp(elbow, -1.0, 1.0);
    const double beta_abs = std::acos(elbow);  // angle from the upper arm to the wrist centre
    for (const double beta : {beta_abs, -beta_abs}) {
      const double t3 = beta - psi3;
      const double t2 = std::atan2(dx, dz) - std::atan2(k * std::sin(beta), p.c2 + k * std::cos(beta));
      // Wrist: R_ce = Rz(theta_4) Ry(theta_5) Rz(theta_6), theta_6 fitted to the whole matrix
      // so that near theta_5 = 0 the rounding of theta_4 does not leak into the pose.
      const Matrix3d m = (rot_z(t1) * rot_y(t2 + t3)).transpose() * r;
      const double s5 = std::hypot(m(0, 2), m(1, 2));
      const double t5 = std::atan2(s5, m(2, 2));
      const double t4 = s5 > 1e-12 ? std::atan2(m(1, 2), m(0, 2)) : 0.0;
      for (const int flip : {0, 1}) {
        const double t4f = t4 + flip * kPi, t5f = flip ? -t5 : t5;
        const Matrix3d rest = (rot_z(t4f) * rot_y(t5f)).transpose() * m;
        candidates.push_back({t1, t2, t3, t4f, t5f, std::atan2(rest(1, 0), rest(0, 0))});
      }
    }
  }

  for (const auto& t : candidates) {
    // Clamped boundary cases are checked against the closed form, duplicates dropped.
    const Pose3 f = flange_in_base(p, t);
    if (translation_error(f, flange) > 1e-6 || rotation_error(f, flange) > 1e-6) continue;
    std::array<double, 6> q{};
    for (int i = 0; i < 6; ++i) q[i] = wrap(p.signs[i] * (t[i] + p.offsets[i]));
    const bool duplicate = std::any_of(out.begin(), out.end(), [&](const std::array<double, 6>& o) {
      for (int i = 0; i < 6; ++i)
        if (std::abs(wrap(o[i] - q[i])) > 1e-9) return false;
      return true;
    });
    if (!duplicate) out.push_back(q);
  }
  return out;
}

}  // namespace gtamp
