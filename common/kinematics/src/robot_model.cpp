#include "gtamp/kinematics/robot_model.hpp"

#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <Eigen/Cholesky>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>

#include "gtamp/core/error.hpp"

namespace gtamp {

// One KDL segment, plus its motion in Eigen form: KDL::Joint::pose() caches its last
// result in mutable members, so it must not be shared between threads; link_poses() uses
// these copies instead and IK works on a private copy of the chain.
struct RobotModel::Step {
  KDL::Segment segment;
  int coordinate = -1;
  enum class Motion { kFixed, kRotate, kTranslate } motion = Motion::kFixed;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< a point on the axis (parent frame)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Pose3 tip = Pose3::Identity();

  /// Pose of the segment's tip in its parent frame at coordinate value q (KDL semantics:
  /// rotation about the axis through `origin`, or translation along it, then the tip).
  Pose3 pose(double q) const {
    Pose3 joint = Pose3::Identity();
    if (motion == Motion::kRotate) {
      joint.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
      joint.translation() = origin - joint.linear() * origin;
    } else if (motion == Motion::kTranslate) {
      joint.translation() = axis * q;
    }
    return joint * tip;
  }
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Collects urdfdom's console messages while a parse runs, so errors can name the cause.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

KDL::Frame to_kdl(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w), KDL::Vector(p.position.x, p.position.y, p.position.z));
}

Pose3 to_eigen(const KDL::Frame& f) {
  Pose3 pose = Pose3::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = f.M(r, c);
  }
  return pose;
}

Pose3 to_eigen(const urdf::Pose& p) { return to_eigen(to_kdl(p)); }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open URDF file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

RobotModel::~RobotModel() = default;

std::shared_ptr<const RobotModel> RobotModel::load(const std::string& urdf_path, const std::string& tool_link) {
  return from_xml(read_file(urdf_path), urdf_path, tool_link);
}

std::shared_ptr<const RobotModel> RobotModel::from_xml(const std::string& xml, const std::string& source,
                                                       const std::string& tool_link) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    std::lock_guard lock(parse_mutex());
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf_model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf_model)
      throw InputError(source, "", "URDF does not parse" + (handler.messages.empty() ? "" : ": " + handler.messages));
  }
  auto model = std::shared_ptr<RobotModel>(new RobotModel());
  model->name_ = urdf_model->getName();
  model->source_ = source;

  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw InputError(source, "robot", "URDF has no root link");
  if (!urdf_model->getLink(tool_link))
    throw InputError(source, "tool_link", "no link named '" + tool_link + "' in the URDF");

  // Links in breadth-first order so that parents precede children.
  std::map<std::string, int> link_index;
  std::vector<urdf::LinkConstSharedPtr> order{root};
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const auto& child : order[i]->child_links) order.push_back(child);

  // Links on the chain root -> tool: the only place movable joints may be.
  std::set<std::string> chain_links;
  for (auto l = urdf_model->getLink(tool_link); l; l = l->getParent()) chain_links.insert(l->name);

  model->link_steps_.resize(order.size());
  model->link_parent_.assign(order.size(), -1);
  std::vector<int> rigid_group(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto& link = order[i];
    link_index[link->name] = static_cast<int>(i);
    model->link_names_.push_back(link->name);
    rigid_group[i] = static_cast<int>(i);
    if (i > 0) {
      const urdf::JointConstSharedPtr joint = link->parent_joint;
      const int parent = link_index.at(joint->parent_link_name);
      model->link_parent_[i] = parent;
      const KDL::Frame origin = to_kdl(joint->parent_to_joint_origin_transform);
      const KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
      const std::string where = "joint '" + joint->name + "'";
      const bool movable = joint->type != urdf::Joint::FIXED;
      if (movable && !chain_links.count(link->name))
        throw InputError(source, where,
                         "movable joint is not on the chain from '" + root->name + "' to '" + tool_link +
                             "'; only fixed joints may branch off it");
      auto add_coordinate = [&](const std::string& name, Joint::Kind kind, double lo, double hi) {
        Joint j;
        j.name = name;
        j.kind = kind;
        j.lower = lo;
        j.upper = hi;
        if (joint->limits && joint->limits->velocity > 0) j.max_velocity = joint->limits->velocity;
        model->joints_.push_back(j);
        return static_cast<int>(model->joints_.size()) - 1;
      };
      auto& steps = model->link_steps_[i];
      switch (joint->type) {
        case urdf::Joint::FIXED:
          steps.push_back({KDL::Segment(link->name, KDL::Joint(joint->name, KDL::Joint::None), origin), -1});
          rigid_group[i] = rigid_group[parent];
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          if (axis.Norm() < 1e-9) throw InputError(source, where, "joint axis is zero");
          const bool prismatic = joint->type == urdf::Joint::PRISMATIC;
          Joint::Kind kind = prismatic ? Joint::Kind::kPrismatic
                                       : (joint->type == urdf::Joint::CONTINUOUS ? Joint::Kind::kContinuous
                                                                                 : Joint::Kind::kRevolute);
          double lo = -kInf, hi = kInf;
          if (kind != Joint::Kind::kContinuous) {
            if (!joint->limits) throw InputError(source, where, "revolute and prismatic joints need <limit>");
            lo = joint->limits->lower;
            hi = joint->limits->upper;
            if (!(lo <= hi))
              throw InputError(source, where, "limit lower " + std::to_string(lo) + " > upper " + std::to_string(hi));
          }
          const int c = add_coordinate(joint->name, kind, lo, hi);
          KDL::Joint kdl_joint(joint->name, origin.p, origin.M * (axis / axis.Norm()),
                               prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
          steps.push_back({KDL::Segment(link->name, kdl_joint, origin), c});
          break;
        }
        case urdf::Joint::PLANAR: {
          if (axis.Norm() < 1e-9 || axis.z() < (1.0 - 1e-9) * axis.Norm())  // urdfdom does not normalise
            throw InputError(source, where, "planar joints must have axis 0 0 1 (motion in the joint frame's xy plane)");
          if (!model->joints_.empty())
            throw InputError(source, where, "a planar joint must be the first movable joint of the chain");
          const int cx = add_coordinate(joint->name + "/x", Joint::Kind::kPlanarX, -kInf, kInf);
          const int cy = add_coordinate(joint->name + "/y", Joint::Kind::kPlanarY, -kInf, kInf);
          const int cyaw = add_coordinate(joint->name + "/yaw", Joint::Kind::kPlanarYaw, -kInf, kInf);
          steps.push_back({KDL::Segment(link->name + "/x",
                                        KDL::Joint(joint->name + "/x", origin.p, origin.M * KDL::Vector(1, 0, 0),
                                                   KDL::Joint::TransAxis),
                                        origin),
                           cx});
          steps.push_back({KDL::Segment(link->name + "/y", KDL::Joint(joint->name + "/y", KDL::Joint::TransY)), cy});
          steps.push_back({KDL::Segment(link->name, KDL::Joint(joint->name + "/yaw", KDL::Joint::RotZ)), cyaw});
          model->planar_base_ = true;
          break;
        }
        default:
          throw InputError(source, where, "joint type is not supported (use fixed, revolute, continuous, prismatic or planar)");
      }
    }
    for (std::size_t k = 0; k < link->collision_array.size(); ++k) {
      const auto& collision = link->collision_array[k];
      if (!collision || !collision->geometry) continue;
      const std::string where = "link '" + link->name + "' collision " + std::to_string(k);
      LinkShape ls;
      ls.link = static_cast<int>(i);
      ls.origin = to_eigen(collision->origin);
      switch (collision->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*collision->geometry);
          ls.shape = Shape::box({b.dim.x, b.dim.y, b.dim.z});
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*collision->geometry);
          ls.shape = Shape::cylinder(c.radius, c.length);
          break;
        }
        case urdf::Geometry::SPHERE:
          ls.shape = Shape::sphere(static_cast<const urdf::Sphere&>(*collision->geometry).radius);
          break;
        default:
          throw InputError(source, where, "only box, cylinder and sphere collision geometry is supported");
      }
      model->shapes_.push_back(ls);
    }
  }
  model->tool_link_ = link_index.at(tool_link);
  for (auto& steps : model->link_steps_)
    for (auto& step : steps) {
      const KDL::Joint& j = step.segment.getJoint();
      switch (j.getType()) {
        case KDL::Joint::None: step.motion = Step::Motion::kFixed; break;
        case KDL::Joint::RotAxis: case KDL::Joint::RotX: case KDL::Joint::RotY: case KDL::Joint::RotZ:
          step.motion = Step::Motion::kRotate; break;
        default: step.motion = Step::Motion::kTranslate;
      }
      const KDL::Vector o = j.JointOrigin(), a = j.JointAxis();
      step.origin = Eigen::Vector3d(o.x(), o.y(), o.z());
      step.axis = Eigen::Vector3d(a.x(), a.y(), a.z());
      step.tip = to_eigen(step.segment.getFrameToTip());
    }

  // Adjacent: same rigid group, or rigid groups joined by one movable joint.
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const int ga = rigid_group[a], gb = rigid_group[b];
      const int pa = model->link_parent_[ga], pb = model->link_parent_[gb];
      const bool joined = ga == gb || (pb >= 0 && rigid_group[pb] == ga) || (pa >= 0 && rigid_group[pa] == gb);
      if (joined) model->adjacent_.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }

  // The IK chain root -> tool, in coordinate order.
  model->chain_ = std::make_unique<KDL::Chain>();
  std::vector<int> path;
  for (int l = model->tool_link_; l > 0; l = model->link_parent_[l]) path.push_back(l);
  int expected = 0;
  for (auto it = path.rbegin(); it != path.rend(); ++it)
    for (const auto& step : model->link_steps_[*it]) {
      if (step.coordinate >= 0 && step.coordinate != expected++)
        throw InputError(source, "joints", "internal: chain coordinates out of order");
      model->chain_->addSegment(step.segment);
      // For IK: fixed steps folded into the movable step before them (or the prefix).
      if (step.coordinate >= 0) model->chain_steps_.push_back(step);
      else if (model->chain_steps_.empty()) model->chain_prefix_ = model->chain_prefix_ * step.tip;
      else model->chain_steps_.back().tip = model->chain_steps_.back().tip * step.tip;
    }

  // A sphere the tool cannot leave, centred where the first movable joint's axis passes:
  // IK skips targets outside it at once.
  KDL::Frame before = KDL::Frame::Identity();
  bool moving = false;
  double radius = 0.0;
  for (unsigned s = 0; s < model->chain_->getNrOfSegments(); ++s) {
    const KDL::Segment& seg = model->chain_->getSegment(s);
    const KDL::Joint& j = seg.getJoint();
    if (!moving && j.getType() == KDL::Joint::None) {
      before = before * seg.getFrameToTip();
      continue;
    }
    if (!moving) {
      moving = true;
      const KDL::Vector c = before * j.JointOrigin();
      model->reach_center_ = Eigen::Vector3d(c.x(), c.y(), c.z());
      radius = (seg.getFrameToTip().p - j.JointOrigin()).Norm();
    } else {
      radius += j.JointOrigin().Norm() + (seg.getFrameToTip().p - j.JointOrigin()).Norm();
    }
    if (j.getType() != KDL::Joint::None && j.getType() != KDL::Joint::RotAxis && j.getType() != KDL::Joint::RotX &&
        j.getType() != KDL::Joint::RotY && j.getType() != KDL::Joint::RotZ) {
      const int c = [&] {  // the coordinate of this prismatic segment
        int n = 0;
        for (unsigned k = 0; k < s; ++k) n += model->chain_->getSegment(k).getJoint().getType() != KDL::Joint::None;
        return n;
      }();
      const Joint& coordinate = model->joints_[c];
      radius += std::max(std::abs(coordinate.lower), std::abs(coordinate.upper));
    }
  }
  model->reach_radius_ = radius + 1e-6;  // infinite for planar bases (unbounded x, y)
  return model;
}

int RobotModel::joint_index(const std::string& name) const {
  for (int i = 0; i < dof(); ++i)
    if (joints_[i].name == name) return i;
  return -1;
}

void RobotModel::link_poses(const Eigen::VectorXd& q, std::vector<Pose3>& out) const {
  out.resize(link_names_.size());
  out[0] = Pose3::Identity();
  for (std::size_t i = 1; i < link_names_.size(); ++i) {
    Pose3 f = out[link_parent_[i]];
    for (const auto& step : link_steps_[i]) f = f * step.pose(step.coordinate >= 0 ? q[step.coordinate] : 0.0);
    out[i] = f;
  }
}

Pose3 RobotModel::tool_pose(const Eigen::VectorXd& q) const {
  std::vector<Pose3> poses;
  link_poses(q, poses);
  return poses[tool_link_];
}

void RobotModel::finite_bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper, const Eigen::Vector2d& xy_min,
                               const Eigen::Vector2d& xy_max) const {
  lower.resize(dof());
  upper.resize(dof());
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[i];
    switch (j.kind) {
      case Joint::Kind::kPlanarX: lower[i] = xy_min.x(); upper[i] = xy_max.x(); break;
      case Joint::Kind::kPlanarY: lower[i] = xy_min.y(); upper[i] = xy_max.y(); break;
      case Joint::Kind::kContinuous:
      case Joint::Kind::kPlanarYaw: lower[i] = -std::numbers::pi; upper[i] = std::numbers::pi; break;
      default: lower[i] = j.lower; upper[i] = j.upper;
    }
  }
}

Eigen::VectorXd RobotModel::normalized(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[i];
    if (j.is_bounded()) out[i] = std::clamp(q[i], j.lower, j.upper);
    else if (j.is_angular()) out[i] = wrap_angle(q[i]);
  }
  return out;
}

std::vector<Eigen::VectorXd> RobotModel::inverse_kinematics(const Pose3& tool_in_root, const IkOptions& options,
                                                            Rng& rng) const {
  Eigen::VectorXd lower = options.lower, upper = options.upper;
  if (lower.size() != dof() || upper.size() != dof())
    finite_bounds(lower, upper, Eigen::Vector2d::Constant(-10.0), Eigen::Vector2d::Constant(10.0));

  // Damped Newton iteration within the joint bounds (unbounded angles get two turns of room
  // and are wrapped afterwards), in Eigen on the chain's own steps. It replaces KDL's
  // ChainIkSolverPos_NR_JL: its full pseudo-inverse steps mostly bounce between the joint
  // limits from a random seed, and its SVD runs on non-inlined JntArray accessors (97% of
  // the packaging predicate time). KDL's LMA solver is not used: in Debian's build it aborts
  // on an Eigen assertion for chains of fewer than six joints.
  const int n = dof();
  Eigen::VectorXd q_min(n), q_max(n);
  for (int i = 0; i < n; ++i) {
    const bool wraps = joints_[i].is_angular() && !joints_[i].is_bounded();
    q_min[i] = wraps ? lower[i] - 2.0 * std::numbers::pi : lower[i];
    q_max[i] = wraps ? upper[i] + 2.0 * std::numbers::pi : upper[i];
  }
  // At most 40 Newton steps: converging solves need under 20, failing ones stop at a local
  // minimum (below).
  constexpr int kMaxIterations = 40;
  constexpr double kTwistEpsilon = 1e-9;     // per twist component, as KDL's Equal()
  // Damped least squares, (J^T J + lambda I) qdot = J^T e: the damping only matters near
  // singular configurations (singular values below ~1e-3), where it bounds the step.
  constexpr double kDamping = 1e-6;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, n);
  Eigen::MatrixXd normal(n, n);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  Eigen::VectorXd seed(n), qdot(n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> trial_jacobian(6, n);
  // The error twist (root frame: position, then rotation vector) of the tool at q, and the
  // Jacobian there (reference point at the tool).
  auto evaluate = [&](const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>& jac) {
    Pose3 frame = chain_prefix_;
    for (const Step& step : chain_steps_) {
      const Eigen::Vector3d axis = frame.linear() * step.axis;
      if (step.motion == Step::Motion::kRotate) {
        jac.col(step.coordinate).head<3>() = frame * step.origin;  // a point on the axis, crossed below
        jac.col(step.coordinate).tail<3>() = axis;
      } else {
        jac.col(step.coordinate).head<3>() = axis;
        jac.col(step.coordinate).tail<3>().setZero();
      }
      frame = frame * step.pose(q[step.coordinate]);
    }
    const Eigen::Vector3d tool = frame.translation();
    for (const Step& step : chain_steps_)
      if (step.motion == Step::Motion::kRotate) {
        const Eigen::Vector3d point = jac.col(step.coordinate).head<3>();
        jac.col(step.coordinate).head<3>() = jac.col(step.coordinate).tail<3>().cross(tool - point);
      }
    Eigen::Matrix<double, 6, 1> twist;
    twist.head<3>() = tool_in_root.translation() - tool;
    const Eigen::AngleAxisd error(frame.linear().transpose() * tool_in_root.linear());
    twist.tail<3>() = frame.linear() * (error.axis() * error.angle());
    return twist;
  };
  // One damped Newton solve from `q` (in place); false when it did not converge. A step
  // that does not reduce the error is halved (up to kHalvings times): full pseudo-inverse
  // steps from a random seed mostly jump about between the joint limits and never settle.
  // When no halving helps, the solve is at a local minimum and stops.
  constexpr int kHalvings = 4;
  Eigen::VectorXd trial(n);
  auto newton = [&](Eigen::VectorXd& q) {
    Eigen::Matrix<double, 6, 1> twist = evaluate(q, jacobian);
    double error = twist.squaredNorm();
    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      if (twist.cwiseAbs().maxCoeff() <= kTwistEpsilon) return true;
      normal.noalias() = jacobian.transpose() * jacobian;
      normal.diagonal().array() += kDamping;
      ldlt.compute(normal);
      qdot.noalias() = jacobian.transpose() * twist;
      qdot = ldlt.solve(qdot);
      bool improved = false;
      for (int h = 0; h <= kHalvings && !improved; ++h, qdot *= 0.5) {
        trial = (q + qdot).cwiseMax(q_min).cwiseMin(q_max);
        if (!trial.allFinite()) return false;
        const Eigen::Matrix<double, 6, 1> trial_twist = evaluate(trial, trial_jacobian);
        const double trial_error = trial_twist.squaredNorm();
        if (trial_error < error) {
          improved = true;
          q.swap(trial);
          jacobian.swap(trial_jacobian);
          twist = trial_twist;
          error = trial_error;
        }
      }
      if (!improved) break;
    }
    return false;
  };
  std::vector<Eigen::VectorXd> solutions;

  // Brings a converged solution into the bounds by whole turns of angular joints.
  auto fit = [&](Eigen::VectorXd& q) {
    for (int i = 0; i < dof(); ++i) {
      if (joints_[i].is_angular()) {
        q[i] = wrap_angle(q[i]);
        const double two_pi = 2.0 * std::numbers::pi;
        while (q[i] < lower[i] - 1e-9 && q[i] + two_pi <= upper[i] + 1e-9) q[i] += two_pi;
        while (q[i] > upper[i] + 1e-9 && q[i] - two_pi >= lower[i] - 1e-9) q[i] -= two_pi;
      }
      if (q[i] < lower[i] - 1e-9 || q[i] > upper[i] + 1e-9) return false;
      q[i] = std::clamp(q[i], lower[i], upper[i]);
    }
    return true;
  };

  if ((tool_in_root.translation() - reach_center_).norm() > reach_radius_) return {};
  const int total = static_cast<int>(options.seeds.size()) + options.restarts;
  for (int attempt = 0; attempt < total && static_cast<int>(solutions.size()) < options.max_solutions; ++attempt) {
    for (int i = 0; i < n; ++i)
      seed[i] = attempt < static_cast<int>(options.seeds.size()) ? options.seeds[attempt][i]
                                                                  : rng.uniform(lower[i], upper[i]);
    Eigen::VectorXd q = seed.cwiseMax(q_min).cwiseMin(q_max);
    newton(q);  // the tolerance test below decides, as a stalled solve may still be close enough
    if (!q.allFinite() || !fit(q)) continue;  // the solver can diverge to NaN near singularities
    const Pose3 reached = tool_pose(q);
    if (!(translation_error(reached, tool_in_root) <= options.position_tolerance &&
          rotation_error(reached, tool_in_root) <= options.rotation_tolerance))
      continue;
    bool distinct = true;
    for (const auto& s : solutions)
      if ((s - q).cwiseAbs().maxCoeff() < options.distinct_tolerance) distinct = false;
    if (distinct) solutions.push_back(q);
  }
  return solutions;
}

}  // namespace gtamp
