#include "gtamp/kinematics/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/kinematics/resources.hpp"

namespace gtamp {

// One joint's motion from its parent link's frame: a rotation about `axis` through `origin`
// (or a translation along it) by value(q), then `tip`. The value is multiplier * q[coordinate]
// + offset; coordinate -1 means a constant (a fixed joint, or a movable one that is frozen).
struct RobotModel::Step {
  int coordinate = -1;
  double multiplier = 1.0, offset = 0.0;
  enum class Motion { kFixed, kRotate, kTranslate } motion = Motion::kFixed;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< a point on the axis (parent frame)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Pose3 tip = Pose3::Identity();

  double value(const Eigen::VectorXd& q) const {
    return coordinate >= 0 ? multiplier * q[coordinate] + offset : offset;
  }
  Pose3 pose(double v) const {
    Pose3 joint = Pose3::Identity();
    if (motion == Motion::kRotate) {
      joint.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
      joint.translation() = origin - joint.linear() * origin;
    } else if (motion == Motion::kTranslate) {
      joint.translation() = axis * v;
    }
    return joint * tip;
  }
  Pose3 pose(const Eigen::VectorXd& q) const { return pose(value(q)); }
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

/// Rejects joint graphs that are not trees before urdfdom sees them: urdfdom links a child
/// into its parent before it checks the tree, so a link with two parent joints, a joint from
/// a link to itself or a cycle leaves shared_ptr cycles that are never freed.
void check_joint_tree(const UrdfSource& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(source.xml.c_str(), source.xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(source.name, "", std::string("URDF does not parse: not well-formed XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child link -> (parent link, joint)
  for (const auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const auto* parent = j->FirstChildElement("parent");
    const auto* child = j->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (!p || !c) continue;  // urdfdom reports the missing element
    const std::string joint = j->Attribute("name") ? j->Attribute("name") : "?";
    if (std::string(p) == c)
      throw InputError(source.name, "joint", "joint '" + joint + "' has link '" + c + "' as its parent and its child");
    const auto [it, added] = parent_of.try_emplace(c, p, joint);
    if (!added)
      throw InputError(
          source.name, "joint",
          "link '" + std::string(c) + "' is the child of two joints ('" + it->second.second + "' and '" + joint + "')");
  }
  for (const auto& [start, unused] : parent_of) {
    std::string link = start;
    for (std::size_t steps = 0; parent_of.count(link); ++steps) {
      if (steps > parent_of.size())
        throw InputError(source.name, "joint", "the joints form a cycle through link '" + start + "'");
      link = parent_of.at(link).first;
    }
  }
}

urdf::ModelInterfaceSharedPtr parse_urdf(const UrdfSource& source) {
  check_joint_tree(source);
  static std::mutex mutex;  // console_bridge's handler is global
  std::lock_guard lock(mutex);
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(source.xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw InputError(source.name, "",
                     "URDF does not parse" + (handler.messages.empty() ? "" : ": " + handler.messages));
  if (!model->getRoot()) throw InputError(source.name, "robot", "URDF has no root link");
  return model;
}

Pose3 to_eigen(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose3 pose = Pose3::Identity();
  pose.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return pose;
}

/// The longest length a URDF may give (m): a robot the size of a building, not of 1e100 m
/// (collision code loops on such shapes).
constexpr double kMaxLength = 1000.0;

/// Throws InputError (`source`, `where`) unless every value of `what` is a finite number
/// within +-kMaxLength (and not negative when `non_negative`).
void check_lengths(std::initializer_list<double> values, bool non_negative, const std::string& source,
                   const std::string& where, const std::string& what) {
  for (double v : values)
    if (!std::isfinite(v) || std::abs(v) > kMaxLength || (non_negative && v < 0.0))
      throw InputError(source, where,
                       what + " must be " + (non_negative ? "lengths from 0" : "finite numbers from -1000") +
                           " to 1000 m, got " + number_text(v));
}

void check_pose(const urdf::Pose& p, const std::string& source, const std::string& where) {
  check_lengths({p.position.x, p.position.y, p.position.z}, false, source, where, "origin xyz values");
  check_lengths({p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w}, false, source, where, "origin rpy values");
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open URDF file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::uint64_t fnv1a(std::uint64_t h, const std::string& data) {
  for (unsigned char c : data) h = (h ^ c) * 1099511628211ULL;
  return (h ^ 0xff) * 1099511628211ULL;  // a separator, so "ab"+"c" differs from "a"+"bc"
}

/// A link of the model with where it came from.
struct Entry {
  urdf::LinkConstSharedPtr link;
  int parent = -1;
  const UrdfSource* source = nullptr;
  bool tool_root = false;  ///< the tool's root: fixed to its parent at the mount pose
};

}  // namespace

/// Builds one model from a spec: links in breadth-first order (parents first), the tool's
/// links after the link it is mounted on.
struct RobotModel::Builder {
  const RobotSpec& spec;
  RobotModel& model;
  urdf::ModelInterfaceSharedPtr arm, tool;
  std::vector<Entry> entries;
  std::map<std::string, int> link_index;
  std::set<int> chain;           ///< links whose parent joint lies on the chain base -> tip
  std::vector<int> rigid_group;  ///< links joined by fixed or frozen joints share a group

  std::string where_joint(const urdf::Joint& j, const Entry& e) const {
    return e.source->name + ": joint '" + j.name + "'";
  }

  void collect_links() {
    arm = parse_urdf(spec.urdf);
    if (spec.tool) {
      tool = parse_urdf(spec.tool->urdf);
      if (!arm->getLink(spec.tool->mount_link))
        throw InputError(spec.urdf.name, "tool.mount_link",
                         "no link named '" + spec.tool->mount_link + "' to mount the tool on");
    }
    entries.push_back({arm->getRoot(), -1, &spec.urdf, false});
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry e = entries[i];
      if (link_index.count(e.link->name))
        throw InputError(spec.tool ? spec.tool->urdf.name : e.source->name, "link '" + e.link->name + "'",
                         "the tool and the arm both have a link of this name");
      link_index[e.link->name] = static_cast<int>(i);
      for (const auto& child : e.link->child_links) entries.push_back({child, static_cast<int>(i), e.source, false});
      if (tool && e.source == &spec.urdf && e.link->name == spec.tool->mount_link)
        entries.push_back({tool->getRoot(), static_cast<int>(i), &spec.tool->urdf, true});
    }
  }

  int find_link(const std::string& name, const std::string& field) const {
    const auto it = link_index.find(name);
    if (it == link_index.end()) throw InputError(spec.urdf.name, field, "no link named '" + name + "'");
    return it->second;
  }

  const urdf::Joint* joint_of(int i) const {
    return entries[i].tool_root || entries[i].parent < 0 ? nullptr : entries[i].link->parent_joint.get();
  }

  /// The chain base -> tip; the base must be reached from the tip, and nothing above the base moves.
  void find_chain(int base, int tip) {
    int l = tip;
    for (; l >= 0 && l != base; l = entries[l].parent) chain.insert(l);
    if (l != base)
      throw InputError(spec.urdf.name, "tip_link",
                       "tip link '" + spec.tip_link + "' is not below base link '" + model.base_link_name_ + "'");
  }

  int add_coordinate(const urdf::Joint& joint, const std::string& name, Joint::Kind kind, double lo, double hi) {
    Joint j;
    j.name = name;
    j.kind = kind;
    j.lower = lo;
    j.upper = hi;
    if (joint.limits && joint.limits->velocity > 0) j.max_velocity = joint.limits->velocity;
    model.joints_.push_back(j);
    return static_cast<int>(model.joints_.size()) - 1;
  }

  /// The steps of link i's parent joint; coordinates for chain joints (mimic ones later).
  void add_steps(int i) {
    auto& steps = model.link_steps_[i];
    const Entry& e = entries[i];
    if (e.tool_root) {
      Step fixed;
      fixed.tip = spec.tool->pose;
      steps.push_back(fixed);
      return;
    }
    const urdf::Joint& joint = *e.link->parent_joint;
    const std::string where = where_joint(joint, e);
    check_pose(joint.parent_to_joint_origin_transform, where, "origin");
    const Pose3 origin = to_eigen(joint.parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    const bool on_chain = chain.count(i) > 0;
    const bool driven = on_chain && !joint.mimic;
    Step step;
    step.tip = origin;
    step.origin = origin.translation();
    switch (joint.type) {
      case urdf::Joint::FIXED: break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (axis.norm() < 1e-9) throw InputError(where, "axis", "joint axis is zero");
        const bool prismatic = joint.type == urdf::Joint::PRISMATIC;
        const Joint::Kind kind =
            prismatic ? Joint::Kind::kPrismatic
                      : (joint.type == urdf::Joint::CONTINUOUS ? Joint::Kind::kContinuous : Joint::Kind::kRevolute);
        double lo = -kInf, hi = kInf;
        if (kind != Joint::Kind::kContinuous) {
          if (!joint.limits) throw InputError(where, "limit", "revolute and prismatic joints need <limit>");
          lo = joint.limits->lower;
          hi = joint.limits->upper;
          if (!(lo <= hi))
            throw InputError(where, "limit", "lower " + std::to_string(lo) + " > upper " + std::to_string(hi));
          if (prismatic) check_lengths({lo, hi}, false, where, "limit", "prismatic limits");
        }
        step.motion = prismatic ? Step::Motion::kTranslate : Step::Motion::kRotate;
        step.axis = origin.linear() * axis.normalized();
        if (driven)
          step.coordinate = add_coordinate(joint, joint.name, kind, lo, hi);
        else
          step.offset = std::isfinite(lo) ? std::clamp(0.0, lo, hi) : 0.0;  // frozen (or mimic, resolved later)
        break;
      }
      case urdf::Joint::PLANAR: {
        if (!driven) throw InputError(where, "type", "a planar joint must be on the chain from base to tip");
        if (axis.norm() < 1e-9 || axis.z() < (1.0 - 1e-9) * axis.norm())  // urdfdom does not normalise
          throw InputError(where, "axis", "planar joints must have axis 0 0 1 (motion in the joint frame's xy plane)");
        if (!model.joints_.empty())
          throw InputError(where, "type", "a planar joint must be the first movable joint of the chain");
        Step x, y, yaw;
        x.motion = y.motion = Step::Motion::kTranslate;
        yaw.motion = Step::Motion::kRotate;
        x.coordinate = add_coordinate(joint, joint.name + "/x", Joint::Kind::kPlanarX, -kInf, kInf);
        y.coordinate = add_coordinate(joint, joint.name + "/y", Joint::Kind::kPlanarY, -kInf, kInf);
        yaw.coordinate = add_coordinate(joint, joint.name + "/yaw", Joint::Kind::kPlanarYaw, -kInf, kInf);
        x.axis = origin.linear() * Eigen::Vector3d::UnitX();
        x.tip = origin;
        y.axis = Eigen::Vector3d::UnitY();
        yaw.axis = Eigen::Vector3d::UnitZ();
        steps = {x, y, yaw};
        model.planar_base_ = true;
        return;
      }
      default:
        throw InputError(where, "type",
                         "joint type is not supported (use fixed, revolute, continuous, prismatic or planar)");
    }
    steps.push_back(step);
  }

  /// Mimic joints follow their joint: a chain coordinate, or a frozen value.
  void resolve_mimics() {
    std::map<std::string, int> joint_link;
    for (std::size_t i = 1; i < entries.size(); ++i)
      if (const urdf::Joint* j = joint_of(static_cast<int>(i))) joint_link[j->name] = static_cast<int>(i);
    std::function<Step(int, int)> source_of = [&](int link, int depth) -> Step {
      const urdf::Joint& joint = *joint_of(link);
      if (!joint.mimic) return model.link_steps_[link].front();
      const std::string where = where_joint(joint, entries[link]);
      if (depth > 16) throw InputError(where, "mimic", "mimic joints form a cycle");
      const auto it = joint_link.find(joint.mimic->joint_name);
      if (it == joint_link.end())
        throw InputError(where, "mimic", "mimics joint '" + joint.mimic->joint_name + "', which does not exist");
      if (joint_of(it->second)->type == urdf::Joint::PLANAR || joint_of(it->second)->type == urdf::Joint::FIXED)
        throw InputError(
            where, "mimic",
            "mimics '" + joint.mimic->joint_name + "', which is not a revolute, continuous or prismatic joint");
      const Step leader = source_of(it->second, depth + 1);
      Step out = leader;
      out.multiplier = joint.mimic->multiplier * leader.multiplier;
      out.offset = joint.mimic->multiplier * leader.offset + joint.mimic->offset;
      return out;
    };
    for (std::size_t i = 1; i < entries.size(); ++i) {
      const urdf::Joint* j = joint_of(static_cast<int>(i));
      if (!j || !j->mimic || j->type == urdf::Joint::FIXED) continue;
      const Step leader = source_of(static_cast<int>(i), 0);
      Step& step = model.link_steps_[i].front();
      step.coordinate = leader.coordinate;
      step.multiplier = leader.multiplier;
      step.offset = leader.offset;
    }
  }

  std::shared_ptr<const Mesh> load_mesh(const urdf::Mesh& m, const Entry& e, const std::string& where,
                                        std::map<std::string, std::shared_ptr<const Mesh>>& cache) {
    if (!e.source->read)
      throw InputError(e.source->name, where,
                       "mesh '" + m.filename + "' cannot be read here (no file access for this URDF)");
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    check_lengths({scale.x(), scale.y(), scale.z()}, false, e.source->name, where, "mesh scale values");
    const std::string key = e.source->name + "|" + m.filename + "|" + std::to_string(scale.x()) + "," +
                            std::to_string(scale.y()) + "," + std::to_string(scale.z());
    auto& mesh = cache[key];
    if (mesh) return mesh;
    std::string data;
    try {
      data = e.source->read(m.filename);
    } catch (const InputError& error) {
      throw InputError(e.source->name, where, std::string("mesh ") + error.what());
    }
    model.content_hash_ = fnv1a(model.content_hash_, data);
    try {
      mesh = Mesh::parse(data, m.filename, scale);
    } catch (const InputError& error) {
      throw InputError(e.source->name, where, std::string("mesh ") + error.what());
    }
    return mesh;
  }

  void add_shapes(int i, std::map<std::string, std::shared_ptr<const Mesh>>& cache) {
    const Entry& e = entries[i];
    for (std::size_t k = 0; k < e.link->collision_array.size(); ++k) {
      const auto& collision = e.link->collision_array[k];
      if (!collision || !collision->geometry) continue;
      const std::string where = "link '" + e.link->name + "' collision " + std::to_string(k);
      LinkShape ls;
      ls.link = i;
      check_pose(collision->origin, e.source->name, where);
      ls.origin = to_eigen(collision->origin);
      const std::string& source = e.source->name;
      // Primitives of no volume (a size of 0) hold nothing to collide with: they are left out.
      switch (collision->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*collision->geometry);
          check_lengths({b.dim.x, b.dim.y, b.dim.z}, true, source, where, "box sizes");
          if (b.dim.x * b.dim.y * b.dim.z == 0.0) continue;
          ls.shape = Shape::box({b.dim.x, b.dim.y, b.dim.z});
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*collision->geometry);
          check_lengths({c.radius, c.length}, true, source, where, "cylinder radius and length");
          if (c.radius * c.length == 0.0) continue;
          ls.shape = Shape::cylinder(c.radius, c.length);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const double radius = static_cast<const urdf::Sphere&>(*collision->geometry).radius;
          check_lengths({radius}, true, source, where, "sphere radius");
          if (radius == 0.0) continue;
          ls.shape = Shape::sphere(radius);
          break;
        }
        case urdf::Geometry::MESH:
          ls.shape = Shape::from_mesh(load_mesh(static_cast<const urdf::Mesh&>(*collision->geometry), e, where, cache));
          break;
      }
      model.shapes_.push_back(ls);
    }
  }

  void find_adjacent() {
    const auto n = entries.size();
    rigid_group.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const bool moves =
          !model.link_steps_[i].empty() && std::any_of(model.link_steps_[i].begin(), model.link_steps_[i].end(),
                                                       [](const Step& s) { return s.coordinate >= 0; });
      rigid_group[i] = i == 0 || moves ? static_cast<int>(i) : rigid_group[entries[i].parent];
    }
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const int ga = rigid_group[a], gb = rigid_group[b];
        const int pa = entries[ga].parent, pb = entries[gb].parent;
        const bool joined = ga == gb || (pb >= 0 && rigid_group[pb] == ga) || (pa >= 0 && rigid_group[pa] == gb);
        if (joined) model.adjacent_.emplace_back(static_cast<int>(a), static_cast<int>(b));
      }
  }

  void read_srdf() {
    if (spec.srdf_xml.empty()) return;
    const std::string& name = spec.srdf_name.empty() ? std::string("SRDF") : spec.srdf_name;
    tinyxml2::XMLDocument doc;
    if (doc.Parse(spec.srdf_xml.c_str(), spec.srdf_xml.size()) != tinyxml2::XML_SUCCESS)
      throw InputError(name, "", std::string("SRDF does not parse: ") + (doc.ErrorStr() ? doc.ErrorStr() : ""));
    const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
    if (!robot) throw InputError(name, "robot", "SRDF has no <robot> element");
    std::vector<std::pair<int, int>> pairs;
    for (auto* d = robot->FirstChildElement("disable_collisions"); d; d = d->NextSiblingElement("disable_collisions")) {
      const char* a = d->Attribute("link1");
      const char* b = d->Attribute("link2");
      if (!a || !b) throw InputError(name, "disable_collisions", "needs the attributes link1 and link2");
      for (const char* l : {a, b})
        if (!link_index.count(l))
          throw InputError(name, "disable_collisions",
                           "names link '" + std::string(l) + "', which the URDF does not have");
      pairs.emplace_back(link_index.at(a), link_index.at(b));
    }
    model.srdf_disabled_ = std::move(pairs);
    model.content_hash_ = fnv1a(model.content_hash_, spec.srdf_xml);
  }

  /// The chain's steps for IK: movable steps with the fixed ones after them folded in.
  void build_ik_chain(int base, int tip) {
    std::vector<int> path;
    for (int l = tip; l != base; l = entries[l].parent) path.push_back(l);
    for (auto it = path.rbegin(); it != path.rend(); ++it)
      for (const Step& step : model.link_steps_[*it]) {
        if (step.coordinate >= 0)
          model.chain_steps_.push_back(step);
        else if (model.chain_steps_.empty())
          model.chain_prefix_ = model.chain_prefix_ * step.pose(step.offset);
        else
          model.chain_steps_.back().tip = model.chain_steps_.back().tip * step.pose(step.offset);
      }
    // A sphere the tool cannot leave, centred on the first movable joint's axis: IK skips
    // targets outside it at once (infinite for planar bases: unbounded x, y).
    Pose3 frame = model.chain_prefix_;
    double radius = 0.0;
    for (std::size_t k = 0; k < model.chain_steps_.size(); ++k) {
      const Step& step = model.chain_steps_[k];
      if (k == 0)
        model.reach_center_ = frame * step.origin;
      else
        radius += step.origin.norm();
      radius += (step.tip.translation() - step.origin).norm();
      if (step.motion == Step::Motion::kTranslate) {
        const Joint& j = model.joints_[step.coordinate];
        radius += std::abs(step.multiplier) * std::max(std::abs(j.lower), std::abs(j.upper)) + std::abs(step.offset);
      }
    }
    model.reach_radius_ = radius + 1e-6;
    detect_opw();
  }

  /// Six independent revolute joints may form an OPW arm (closed-form IK).
  void detect_opw() {
    const auto& steps = model.chain_steps_;
    if (steps.size() != 6 || model.dof() != 6 || model.planar_base_) return;
    std::array<JointAxis, 6> axes;
    Pose3 frame = model.chain_prefix_;
    for (std::size_t k = 0; k < 6; ++k) {
      const Step& step = steps[k];
      if (step.motion != Step::Motion::kRotate || step.coordinate != static_cast<int>(k) || step.multiplier != 1.0 ||
          step.offset != 0.0)
        return;
      axes[k] = {frame * step.origin, (frame.linear() * step.axis).normalized()};
      frame = frame * step.pose(0.0);
    }
    model.opw_ = OpwSolver::detect(axes, frame);
  }

  void run() {
    collect_links();
    model.name_ = arm->getName();
    model.source_ = spec.urdf.name;
    for (const auto& e : entries) model.link_names_.push_back(e.link->name);
    model.base_link_name_ = !spec.base_link.empty()         ? spec.base_link
                            : link_index.count("base_link") ? "base_link"
                                                            : arm->getRoot()->name;
    const int base = find_link(model.base_link_name_, "base_link");
    const int tip = find_link(spec.tip_link, "tool_link");
    model.tool_link_ = tip;
    find_chain(base, tip);
    model.link_steps_.resize(entries.size());
    model.link_parent_.assign(entries.size(), -1);
    for (std::size_t i = 1; i < entries.size(); ++i) {
      model.link_parent_[i] = entries[i].parent;
      add_steps(static_cast<int>(i));
    }
    resolve_mimics();
    std::map<std::string, std::shared_ptr<const Mesh>> meshes;
    for (std::size_t i = 0; i < entries.size(); ++i) add_shapes(static_cast<int>(i), meshes);
    find_adjacent();
    read_srdf();
    // The base link's frame is the model's frame; what lies above it does not move.
    Pose3 root_to_base = Pose3::Identity();
    for (int l = base; l > 0; l = entries[l].parent) {
      Pose3 f = Pose3::Identity();
      for (const Step& step : model.link_steps_[l]) f = f * step.pose(step.offset);
      root_to_base = f * root_to_base;
    }
    model.base_from_root_ = root_to_base.inverse();
    build_ik_chain(base, tip);
    std::ostringstream mount;
    if (spec.tool) mount << spec.tool->mount_link << spec.tool->pose.matrix();
    for (const std::string* text : {&spec.urdf.xml, &spec.base_link, &spec.tip_link})
      model.content_hash_ = fnv1a(model.content_hash_, *text);
    if (spec.tool) model.content_hash_ = fnv1a(fnv1a(model.content_hash_, spec.tool->urdf.xml), mount.str());
  }
};

RobotModel::~RobotModel() = default;

std::shared_ptr<const RobotModel> RobotModel::build(const RobotSpec& spec) {
  auto model = std::shared_ptr<RobotModel>(new RobotModel());
  model->content_hash_ = 1469598103934665603ULL;
  Builder{spec, *model, {}, {}, {}, {}, {}, {}}.run();
  return model;
}

std::shared_ptr<const RobotModel> RobotModel::load(const std::string& urdf_path, const std::string& tool_link) {
  RobotSpec spec;
  spec.urdf = {read_text_file(urdf_path), urdf_path,
               file_reader(std::filesystem::path(urdf_path).parent_path().string(), package_path_from_env())};
  spec.tip_link = tool_link;
  return build(spec);
}

std::shared_ptr<const RobotModel> RobotModel::from_xml(const std::string& xml, const std::string& source,
                                                       const std::string& tool_link) {
  RobotSpec spec;
  spec.urdf = {xml, source, nullptr};
  spec.tip_link = tool_link;
  return build(spec);
}

int RobotModel::joint_index(const std::string& name) const {
  for (int i = 0; i < dof(); ++i)
    if (joints_[i].name == name) return i;
  return -1;
}

void RobotModel::link_poses(const Eigen::VectorXd& q, std::vector<Pose3>& out) const {
  out.resize(link_names_.size());
  out[0] = base_from_root_;
  for (std::size_t i = 1; i < link_names_.size(); ++i) {
    Pose3 f = out[link_parent_[i]];
    for (const auto& step : link_steps_[i]) f = f * step.pose(q);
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
      case Joint::Kind::kPlanarX:
        lower[i] = xy_min.x();
        upper[i] = xy_max.x();
        break;
      case Joint::Kind::kPlanarY:
        lower[i] = xy_min.y();
        upper[i] = xy_max.y();
        break;
      case Joint::Kind::kContinuous:
      case Joint::Kind::kPlanarYaw:
        lower[i] = -std::numbers::pi;
        upper[i] = std::numbers::pi;
        break;
      default: lower[i] = j.lower; upper[i] = j.upper;
    }
  }
}

Eigen::VectorXd RobotModel::normalized(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[i];
    if (j.is_bounded())
      out[i] = std::clamp(q[i], j.lower, j.upper);
    else if (j.is_angular())
      out[i] = wrap_angle(q[i]);
  }
  return out;
}

void RobotModel::add_if_solution(const Eigen::VectorXd& q, const Pose3& tool_in_root, const IkOptions& options,
                                 std::vector<Eigen::VectorXd>& solutions) const {
  const Pose3 reached = tool_pose(q);
  if (!(translation_error(reached, tool_in_root) <= options.position_tolerance &&
        rotation_error(reached, tool_in_root) <= options.rotation_tolerance))
    return;
  // Without movable joints the one solution is the empty vector (maxCoeff of it is undefined).
  for (const auto& s : solutions)
    if (q.size() == 0 || (s - q).cwiseAbs().maxCoeff() < options.distinct_tolerance) return;
  solutions.push_back(q);
}

void RobotModel::analytic_ik(const Pose3& tool_in_root, const IkOptions& options, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, std::vector<Eigen::VectorXd>& solutions) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Per closed-form solution (an arm branch), its angles at every whole-turn shift inside the
  // bounds (joint 6 of +-400 deg has three). Each branch's variant nearest the first seed
  // comes first, so that few wanted solutions still cover different branches.
  const Eigen::VectorXd seed =
      !options.seeds.empty() && options.seeds[0].size() == 6 ? options.seeds[0] : Eigen::VectorXd::Zero(6);
  auto nearer = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - seed).squaredNorm() < (b - seed).squaredNorm();
  };
  std::vector<Eigen::VectorXd> best_of_branch, other_variants;
  for (const auto& solution : opw_->solve(tool_in_root)) {
    std::vector<std::vector<double>> values(6);
    for (int i = 0; i < 6; ++i)
      for (double v = solution[i] - kTwoPi * std::ceil((solution[i] - lower[i]) / kTwoPi - 1e-12); v <= upper[i] + 1e-9;
           v += kTwoPi)
        if (v >= lower[i] - 1e-9) values[i].push_back(std::clamp(v, lower[i], upper[i]));
    // At most the kMaxTurnVariants shifts nearest the seed per joint: limits of thousands of
    // turns (a malformed URDF) would otherwise multiply the variants without bound.
    constexpr std::size_t kMaxTurnVariants = 3;
    for (int i = 0; i < 6; ++i)
      if (values[i].size() > kMaxTurnVariants) {
        std::sort(values[i].begin(), values[i].end(),
                  [&](double a, double b) { return std::abs(a - seed[i]) < std::abs(b - seed[i]); });
        values[i].resize(kMaxTurnVariants);
        std::sort(values[i].begin(), values[i].end());
      }
    std::vector<Eigen::VectorXd> variants{Eigen::VectorXd(6)};
    for (int i = 0; i < 6; ++i) {
      std::vector<Eigen::VectorXd> next;
      for (const auto& q : variants)
        for (double v : values[i]) {
          next.push_back(q);
          next.back()[i] = v;
        }
      variants.swap(next);
    }
    if (variants.empty()) continue;
    std::sort(variants.begin(), variants.end(), nearer);
    best_of_branch.push_back(variants.front());
    other_variants.insert(other_variants.end(), variants.begin() + 1, variants.end());
  }
  std::sort(best_of_branch.begin(), best_of_branch.end(), nearer);
  std::sort(other_variants.begin(), other_variants.end(), nearer);
  std::vector<Eigen::VectorXd> candidates = std::move(best_of_branch);
  candidates.insert(candidates.end(), other_variants.begin(), other_variants.end());
  for (const auto& q : candidates) {
    if (static_cast<int>(solutions.size()) >= options.max_solutions) break;
    add_if_solution(q, tool_in_root, options, solutions);
  }
}

std::vector<Eigen::VectorXd> RobotModel::inverse_kinematics(const Pose3& tool_in_root, const IkOptions& options,
                                                            Rng& rng) const {
  Eigen::VectorXd lower = options.lower, upper = options.upper;
  if (lower.size() != dof() || upper.size() != dof())
    finite_bounds(lower, upper, Eigen::Vector2d::Constant(-10.0), Eigen::Vector2d::Constant(10.0));
  if (opw_ && options.analytic) {
    // Newton from the given seeds first (at a wrist singularity it finds the member of the
    // continuum nearest the seed, where the closed form gives one arbitrary member), then
    // every closed-form branch instead of random restarts.
    IkOptions seeded = options;
    seeded.restarts = 0;
    seeded.analytic = false;
    seeded.lower = lower;
    seeded.upper = upper;
    std::vector<Eigen::VectorXd> solutions = inverse_kinematics(tool_in_root, seeded, rng);
    analytic_ik(tool_in_root, options, lower, upper, solutions);
    return solutions;
  }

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
  constexpr double kTwistEpsilon = 1e-9;  // per twist component, as KDL's Equal()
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
  // A coordinate that drives several steps (mimic joints) sums their columns.
  std::vector<Eigen::Vector3d> axis_points(chain_steps_.size()), axis_directions(chain_steps_.size());
  auto evaluate = [&](const Eigen::VectorXd& q, Eigen::Matrix<double, 6, Eigen::Dynamic>& jac) {
    Pose3 frame = chain_prefix_;
    for (std::size_t k = 0; k < chain_steps_.size(); ++k) {
      const Step& step = chain_steps_[k];
      axis_directions[k] = frame.linear() * step.axis;
      axis_points[k] = frame * step.origin;
      frame = frame * step.pose(q);
    }
    const Eigen::Vector3d tool = frame.translation();
    jac.setZero();
    for (std::size_t k = 0; k < chain_steps_.size(); ++k) {
      const Step& step = chain_steps_[k];
      if (step.motion == Step::Motion::kRotate) {
        jac.col(step.coordinate).head<3>() += step.multiplier * axis_directions[k].cross(tool - axis_points[k]);
        jac.col(step.coordinate).tail<3>() += step.multiplier * axis_directions[k];
      } else {
        jac.col(step.coordinate).head<3>() += step.multiplier * axis_directions[k];
      }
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
    add_if_solution(q, tool_in_root, options, solutions);
  }
  return solutions;
}

}  // namespace gtamp
