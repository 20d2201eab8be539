#include "gtamp/problem/scene.hpp"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/kinematics/resources.hpp"

namespace gtamp {
namespace {

namespace fs = std::filesystem;

/// The largest coordinate, size or angle a problem may hold (metres, radians).
constexpr double kMaxMagnitude = 10000;
/// The longest time budget a problem may set (s): about 11.5 days.
constexpr double kMaxSeconds = 1e6;
constexpr int kMaxTimeSteps = 32;

std::string indexed(const std::string& field, int i) { return field + "[" + std::to_string(i) + "]"; }

Eigen::Vector3d vec3(const google::protobuf::RepeatedField<double>& values, const std::string& source,
                     const std::string& field, bool allow_empty) {
  if (values.empty() && allow_empty) return Eigen::Vector3d::Zero();
  if (values.size() != 3) throw InputError(source, field, "expected 3 numbers, got " + std::to_string(values.size()));
  Eigen::Vector3d v(values[0], values[1], values[2]);
  // Beyond this a scene is a typo; near the double range, transforms overflow to inf and NaN
  // (FCL's trees then crash).
  if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxMagnitude)
    throw InputError(source, field,
                     "values must be finite numbers within +-" + std::to_string(static_cast<int>(kMaxMagnitude)));
  return v;
}

std::string read_file_bytes(const std::string& path, const std::string& source, const std::string& field) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > Mesh::kMaxFileBytes)
    throw InputError(source, field,
                     "file '" + path + "' has " + std::to_string(size >> 20) + " MB; at most " +
                         std::to_string(Mesh::kMaxFileBytes >> 20) + " MB are accepted");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source, field, "cannot open file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Where files are looked up for one problem: its folder and its package path.
struct FileContext {
  std::string base_dir;
  std::vector<std::string> package_path;
  bool disk = true;  ///< false: only inlined contents may be used (a problem received over the wire)

  /// Throws unless files may be read from disk.
  void require_disk(const std::string& source, const std::string& field, const std::string& path) const {
    if (!disk)
      throw InputError(source, field,
                       "'" + path +
                           "' did not come with the problem, and a daemon reads no file a submission names: "
                           "submit with `gtamp submit`, which sends the contents of every file");
  }
};

Shape mesh_from_proto(const proto::MeshShape& m, const FileContext& files, const std::string& source,
                      const std::string& field) {
  if (m.path().empty()) throw InputError(source, field + ".path", "a mesh needs a path");
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (!m.scale().empty()) scale = vec3(m.scale(), source, field + ".scale", false);
  if ((scale.array() == 0.0).any()) throw InputError(source, field + ".scale", "scale factors must be non-zero");
  std::string data = m.data();
  if (data.empty()) {
    files.require_disk(source, field + ".path", m.path());
    try {
      data = file_reader(files.base_dir, files.package_path)(m.path());
    } catch (const InputError& e) {
      throw InputError(source, field + ".path", e.what());
    }
  }
  try {
    return Shape::from_mesh(Mesh::parse(data, m.path(), scale));
  } catch (const InputError& e) {
    throw InputError(source, field, e.what());
  }
}

Shape shape_from_proto(const proto::Shape& s, const FileContext& files, const std::string& source,
                       const std::string& field) {
  auto positive = [&](double v, const std::string& what) {
    if (!(v > 0.0) || !(v <= kMaxMagnitude))
      throw InputError(source, field + "." + what,
                       "must be a positive number up to " + std::to_string(static_cast<int>(kMaxMagnitude)) + ", got " +
                           std::to_string(v));
  };
  switch (s.kind_case()) {
    case proto::Shape::kBox: {
      const Eigen::Vector3d size = vec3(s.box().size(), source, field + ".box.size", false);
      for (int i = 0; i < 3; ++i) positive(size[i], "box.size");
      return Shape::box(size);
    }
    case proto::Shape::kCylinder:
      positive(s.cylinder().radius(), "cylinder.radius");
      positive(s.cylinder().length(), "cylinder.length");
      return Shape::cylinder(s.cylinder().radius(), s.cylinder().length());
    case proto::Shape::kSphere:
      positive(s.sphere().radius(), "sphere.radius");
      return Shape::sphere(s.sphere().radius());
    case proto::Shape::kMesh: return mesh_from_proto(s.mesh(), files, source, field + ".mesh");
    default: throw InputError(source, field, "shape needs one of box, cylinder, sphere or mesh");
  }
}

template <typename T>
void check_unique(const std::set<std::string>& seen, const std::string& name, const std::string& source,
                  const std::string& field, const T& what) {
  if (name.empty()) throw InputError(source, field + ".name", std::string(what) + " needs a name");
  if (seen.count(name)) throw InputError(source, field + ".name", "duplicate name '" + name + "'");
}

Settings settings_from_proto(const proto::PlannerSettings& s, const std::string& source) {
  Settings out;
  // Upper limits keep a submission from asking for days of planning or unbounded memory.
  auto positive_or_default = [&](double v, double& target, const std::string& field, double max) {
    if (v < 0.0 || !std::isfinite(v) || v > max)
      throw InputError(source, "settings." + field,
                       "must be in [0, " + std::to_string(max) + "] (0: default), got " + std::to_string(v));
    if (v > 0.0) target = v;
  };
  auto count_or_default = [&](long v, auto& target, const std::string& field, long max) {
    if (v < 0 || v > max)
      throw InputError(source, "settings." + field,
                       "must be in [0, " + std::to_string(max) + "] (0: default), got " + std::to_string(v));
    if (v > 0) target = static_cast<std::remove_reference_t<decltype(target)>>(v);
  };
  out.seed = s.seed();
  positive_or_default(s.time_budget_s(), out.time_budget_s, "time_budget_s", kMaxSeconds);
  count_or_default(s.max_time_steps(), out.max_time_steps, "max_time_steps", kMaxTimeSteps);
  count_or_default(s.max_skeletons(), out.max_skeletons, "max_skeletons", 1000);
  positive_or_default(s.mcts_c(), out.mcts_c, "mcts_c", 1e6);
  positive_or_default(s.mcts_alpha(), out.mcts_alpha, "mcts_alpha", 1e6);
  switch (s.motion_mode()) {
    case proto::CONFIGURATIONS: out.motion_mode = MotionMode::kConfigurations; break;
    case proto::TRAJECTORIES:
    case proto::MOTION_MODE_UNSPECIFIED: out.motion_mode = MotionMode::kTrajectories; break;
    default: throw InputError(source, "settings.motion_mode", "unknown motion mode " + std::to_string(s.motion_mode()));
  }
  positive_or_default(s.motion_timeout_s(), out.motion_timeout_s, "motion_timeout_s", kMaxSeconds);
  count_or_default(s.motion_check_budget(), out.motion_check_budget, "motion_check_budget", 1'000'000'000);
  count_or_default(s.ik_seeds(), out.ik_seeds, "ik_seeds", 10000);
  positive_or_default(s.collision_margin(), out.collision_margin, "collision_margin", 1.0);
  count_or_default(s.placement_samples(), out.placement_samples, "placement_samples", 100000);
  switch (s.execution()) {
    case proto::SEQUENTIAL: out.execution = Execution::kSequential; break;
    case proto::CONCURRENT:
    case proto::EXECUTION_UNSPECIFIED: out.execution = Execution::kConcurrent; break;
    default: throw InputError(source, "settings.execution", "unknown execution " + std::to_string(s.execution()));
  }
  switch (s.motion_sampler()) {
    case proto::BRIDGE: out.motion_sampler = MotionSampler::kBridge; break;
    case proto::UNIFORM:
    case proto::MOTION_SAMPLER_UNSPECIFIED: out.motion_sampler = MotionSampler::kUniform; break;
    default:
      throw InputError(source, "settings.motion_sampler",
                       "unknown motion sampler " + std::to_string(s.motion_sampler()));
  }
  return out;
}

/// Full speed in this many seconds: the default acceleration limit is velocity / this.
constexpr double kDefaultRampTime = 0.5;

void set_motion_limits(const proto::Robot& r, const RobotModel& model, const std::string& source, const std::string& f,
                       RobotInstance& inst) {
  auto check_limit = [&](double v, const std::string& field) {
    if (!std::isfinite(v) || v <= 0.0 || v > kMaxMagnitude)
      throw InputError(
          source, field,
          "acceleration limit must be in (0, " + std::to_string(kMaxMagnitude) + "], got " + std::to_string(v));
  };
  if (r.max_acceleration() != 0.0) check_limit(r.max_acceleration(), f + ".max_acceleration");
  const int n = model.dof();
  inst.max_velocity.resize(n);
  inst.max_acceleration.resize(n);
  for (int j = 0; j < n; ++j) {
    inst.max_velocity[j] = model.joints()[j].max_velocity;
    inst.max_acceleration[j] =
        r.max_acceleration() > 0 ? r.max_acceleration() : inst.max_velocity[j] / kDefaultRampTime;
  }
  for (const auto& [joint, value] : r.joint_accelerations()) {
    const int j = model.joint_index(joint);
    if (j < 0)
      throw InputError(source, f + ".joint_accelerations", "robot '" + r.name() + "' has no joint '" + joint + "'");
    check_limit(value, f + ".joint_accelerations." + joint);
    inst.max_acceleration[j] = value;
  }
}

}  // namespace

Pose3 pose_from_proto(const proto::Pose& pose, const std::string& source, const std::string& field) {
  return make_pose(vec3(pose.xyz(), source, field + ".xyz", true), vec3(pose.rpy(), source, field + ".rpy", true));
}

proto::MotionMode to_proto(MotionMode mode) {
  return mode == MotionMode::kConfigurations ? proto::CONFIGURATIONS : proto::TRAJECTORIES;
}

proto::Execution to_proto(Execution execution) {
  return execution == Execution::kSequential ? proto::SEQUENTIAL : proto::CONCURRENT;
}

proto::Pose pose_to_proto(const Pose3& pose) {
  proto::Pose out;
  for (int i = 0; i < 3; ++i) out.add_xyz(pose.translation()[i]);
  const Eigen::Vector3d rpy = rpy_of(pose.linear());
  for (int i = 0; i < 3; ++i) out.add_rpy(rpy[i]);
  return out;
}

void parse_json(const std::string& text, google::protobuf::Message& message, const std::string& source) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &message, options);
  if (!status.ok())
    throw InputError(source, "", "not a valid " + message.GetTypeName() + " JSON: " + std::string(status.message()));
}

void read_json_file(const std::string& path, google::protobuf::Message& message) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  parse_json(buffer.str(), message, path);
}

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string text;
  const auto status = google::protobuf::util::MessageToJsonString(message, &text, options);
  if (!status.ok()) throw std::runtime_error("JSON conversion failed: " + std::string(status.message()));
  return text;
}

void write_json_file(const std::string& path, const google::protobuf::Message& message) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot open file for writing");
  out << to_json(message);
  if (!out) throw InputError(path, "", "write failed");
}

bool RegionInfo::contains(const Shape& shape, const Pose3& shape_pose) const {
  const Pose3 to_region = pose.inverse() * shape_pose;
  const Eigen::Vector3d half = 0.5 * size + Eigen::Vector3d::Constant(1e-6);
  for (const auto& p : shape.hull_points()) {
    const Eigen::Vector3d local = to_region * p;
    if ((local.cwiseAbs() - half).maxCoeff() > 0.0) return false;
  }
  return true;
}

Scene Scene::load(const std::string& path) {
  proto::Problem problem;
  read_json_file(path, problem);
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  return from_proto(problem, path, dir.string());
}

namespace {

/// A URDF as a problem names it: inlined by a client (its files with it), or a file.
UrdfSource urdf_source(const std::string& path, const std::string& xml,
                       const google::protobuf::Map<std::string, std::string>& inlined, const FileContext& files,
                       const std::string& source, const std::string& field) {
  if (!xml.empty()) {
    std::map<std::string, std::string> contents(inlined.begin(), inlined.end());
    return {xml, path.empty() ? field : path, inline_reader(std::move(contents))};
  }
  if (path.empty()) throw InputError(source, field + ".urdf", "missing URDF path");
  files.require_disk(source, field + ".urdf", path);
  fs::path urdf = path;
  if (urdf.is_relative()) urdf = fs::path(files.base_dir) / urdf;
  if (!fs::exists(urdf)) throw InputError(source, field + ".urdf", "URDF file '" + urdf.string() + "' does not exist");
  return {read_file_bytes(urdf.string(), source, field + ".urdf"), urdf.string(),
          file_reader(urdf.parent_path().string(), files.package_path)};
}

RobotSpec robot_spec(const proto::Robot& r, const FileContext& files, const std::string& source,
                     const std::string& field) {
  RobotSpec spec;
  spec.urdf = urdf_source(r.urdf(), r.urdf_xml(), r.files(), files, source, field);
  spec.base_link = r.base_link();
  spec.tip_link = r.tool_link().empty() ? "tool0" : r.tool_link();
  if (r.has_tool()) {
    const auto& t = r.tool();
    if (t.mount_link().empty())
      throw InputError(source, field + ".tool.mount_link", "a tool needs the link it is mounted on");
    ToolMount mount;
    mount.urdf = urdf_source(t.urdf(), t.urdf_xml(), t.files(), files, source, field + ".tool");
    mount.mount_link = t.mount_link();
    mount.pose = pose_from_proto(t.pose(), source, field + ".tool.pose");
    spec.tool = std::move(mount);
  }
  if (!r.srdf_xml().empty()) {
    spec.srdf_xml = r.srdf_xml();
    spec.srdf_name = r.srdf().empty() ? "SRDF" : r.srdf();
  } else if (!r.srdf().empty()) {
    files.require_disk(source, field + ".srdf", r.srdf());
    fs::path srdf = r.srdf();
    if (srdf.is_relative()) srdf = fs::path(files.base_dir) / srdf;
    spec.srdf_xml = read_file_bytes(srdf.string(), source, field + ".srdf");
    spec.srdf_name = srdf.string();
  }
  return spec;
}

/// Two robots built from the same texts, chain and tool share one model.
std::string model_key(const RobotSpec& spec) {
  std::ostringstream key;
  key << spec.urdf.name << '\0' << spec.urdf.xml << '\0' << spec.base_link << '\0' << spec.tip_link << '\0'
      << spec.srdf_xml << '\0';
  if (spec.tool)
    key << spec.tool->urdf.name << '\0' << spec.tool->urdf.xml << '\0' << spec.tool->mount_link << '\0'
        << spec.tool->pose.matrix();
  return key.str();
}

}  // namespace

namespace {

/// Every motion of a robot starts at its home: a home that touches a fixed object (with the
/// planner's padding) or the robot itself leaves the robot nothing to do, so it is refused
/// here with the objects named, not reported later as goals out of reach.
void check_homes(const Scene& scene, const std::string& source) {
  const double margin = scene.settings().collision_margin;
  CollisionWorld world = scene.make_world(margin);
  const ObstacleSet fixed = world.fixed_objects();
  for (int r = 0; r < static_cast<int>(scene.robots().size()); ++r) {
    const auto& robot = scene.robots()[r];
    const std::string field = indexed("robots", r) + ".home";
    if (world.robot_self_collides(r, robot.home))
      throw InputError(source, field, "robot '" + robot.name + "' collides with itself at its home configuration");
    std::vector<char> hit;
    if (!world.mark_objects_hit(r, robot.home, fixed, std::nullopt, hit)) continue;
    std::string names;
    for (std::size_t o = 0; o < hit.size(); ++o)
      if (hit[o]) names += (names.empty() ? "'" : ", '") + scene.objects()[o].name + "'";
    throw InputError(source, field,
                     "robot '" + robot.name + "' at its home configuration collides with fixed object " + names +
                         " (robot links are padded by settings.collision_margin = " + number_text(margin) +
                         " m; a base standing on a surface must clear it by more than that)");
  }
}

FileContext file_context(const proto::Problem& problem, const std::string& base_dir) {
  FileContext files{base_dir, {}};
  for (const auto& folder : problem.package_path()) {
    fs::path p = folder;
    files.package_path.push_back((p.is_relative() && !base_dir.empty() ? fs::path(base_dir) / p : p).string());
  }
  for (const auto& folder : package_path_from_env()) files.package_path.push_back(folder);
  return files;
}

/// Inlines one URDF (path field, xml field, files map) and the meshes it names.
void inline_urdf(std::string* path, std::string* xml, google::protobuf::Map<std::string, std::string>* inlined,
                 const FileContext& files) {
  if (!xml->empty() || path->empty()) return;
  fs::path urdf = *path;
  if (urdf.is_relative()) urdf = fs::path(files.base_dir) / urdf;
  std::ifstream in(urdf, std::ios::binary);
  if (!in) {
    *path = urdf.string();  // the receiver reports it, naming the path
    return;
  }
  std::stringstream text;
  text << in.rdbuf();
  *xml = text.str();
  *path = urdf.filename().string();
  const ResourceReader read = file_reader(urdf.parent_path().string(), files.package_path);
  try {
    for (const auto& uri : collision_mesh_uris(*xml, urdf.string())) {
      try {
        (*inlined)[uri] = read(uri);
      } catch (const InputError&) {
        // Not sent: the receiver names the URI as missing.
      }
    }
  } catch (const InputError&) {
    // A URDF that does not parse goes as it is; the receiver reports it.
  }
}

}  // namespace

void inline_files(proto::Problem& problem, const std::string& base_dir) {
  const FileContext files = file_context(problem, base_dir);
  for (auto& r : *problem.mutable_robots()) {
    inline_urdf(r.mutable_urdf(), r.mutable_urdf_xml(), r.mutable_files(), files);
    if (r.has_tool()) {
      auto* t = r.mutable_tool();
      inline_urdf(t->mutable_urdf(), t->mutable_urdf_xml(), t->mutable_files(), files);
    }
    if (!r.srdf().empty() && r.srdf_xml().empty()) {
      fs::path srdf = r.srdf();
      if (srdf.is_relative()) srdf = fs::path(base_dir) / srdf;
      std::ifstream in(srdf);
      if (!in) continue;
      std::stringstream text;
      text << in.rdbuf();
      r.set_srdf_xml(text.str());
      r.set_srdf(srdf.filename().string());
    }
  }
  for (auto* list : {problem.mutable_fixed_objects(), problem.mutable_movable_objects()})
    for (auto& o : *list) {
      if (!o.shape().has_mesh() || !o.shape().mesh().data().empty()) continue;
      try {
        o.mutable_shape()->mutable_mesh()->set_data(file_reader(base_dir, files.package_path)(o.shape().mesh().path()));
      } catch (const InputError&) {
        // The receiver reports the missing file.
      }
    }
  problem.clear_package_path();  // everything it served is inlined
}

Scene Scene::from_proto(const proto::Problem& problem, const std::string& source, const std::string& base_dir) {
  return resolve(problem, source, base_dir);
}

Scene Scene::from_received(const proto::Problem& problem, const std::string& source) {
  return resolve(problem, source, std::nullopt);
}

Scene Scene::resolve(const proto::Problem& problem, const std::string& source,
                     const std::optional<std::string>& base_dir) {
  Scene scene;
  scene.problem_ = problem;
  scene.source_ = source;
  scene.settings_ = settings_from_proto(problem.settings(), source);
  // Unset, the MIP horizon is as deep as a skeleton can be: each step moves an object, once.
  if (problem.settings().max_time_steps() == 0)
    scene.settings_.max_time_steps = std::clamp(problem.movable_objects_size(), 1, kMaxTimeSteps);

  Eigen::Vector3d ws_min(-5, -5, -1), ws_max(5, 5, 4);
  if (problem.has_workspace()) {
    ws_min = vec3(problem.workspace().min(), source, "workspace.min", false);
    ws_max = vec3(problem.workspace().max(), source, "workspace.max", false);
    if ((ws_max - ws_min).minCoeff() <= 0.0) throw InputError(source, "workspace", "max must exceed min on every axis");
  }

  FileContext files{};
  if (base_dir) {
    files = file_context(problem, *base_dir);
  } else {
    files.disk = false;
  }

  // Objects: fixed first, then movable.
  std::set<std::string> names;
  auto add_objects = [&](const auto& list, const std::string& field, bool movable) {
    for (int i = 0; i < list.size(); ++i) {
      const proto::Object& o = list[i];
      const std::string f = indexed(field, i);
      check_unique(names, o.name(), source, f, "an object");
      names.insert(o.name());
      ObjectInfo info;
      info.name = o.name();
      info.object_class = o.object_class().empty() ? o.name() : o.object_class();
      info.shape = shape_from_proto(o.shape(), files, source, f + ".shape");
      info.pose = pose_from_proto(o.pose(), source, f + ".pose");
      info.movable = movable;
      if (movable) scene.movable_.push_back(static_cast<int>(scene.objects_.size()));
      scene.objects_.push_back(info);
    }
  };
  add_objects(problem.fixed_objects(), "fixed_objects", false);
  add_objects(problem.movable_objects(), "movable_objects", true);

  std::set<std::string> region_names;
  for (int i = 0; i < problem.regions_size(); ++i) {
    const auto& r = problem.regions(i);
    const std::string f = indexed("regions", i);
    check_unique(region_names, r.name(), source, f, "a region");
    region_names.insert(r.name());
    RegionInfo info;
    info.name = r.name();
    info.pose = pose_from_proto(r.pose(), source, f + ".pose");
    info.size = vec3(r.size(), source, f + ".size", false);
    if (info.size.minCoeff() <= 0.0) throw InputError(source, f + ".size", "region sizes must be positive");
    scene.regions_.push_back(info);
  }

  for (int i = 0; i < problem.goal_size(); ++i) {
    const auto& g = problem.goal(i);
    const std::string f = indexed("goal", i);
    const int object = scene.find_object(g.object());
    if (object < 0) throw InputError(source, f + ".object", "no object named '" + g.object() + "'");
    if (!scene.objects_[object].movable)
      throw InputError(source, f + ".object", "'" + g.object() + "' is a fixed object; goals name movable objects");
    const int region = scene.find_region(g.region());
    if (region < 0) throw InputError(source, f + ".region", "no region named '" + g.region() + "'");
    for (const auto& [o, r] : scene.goal_)
      if (o == object)
        throw InputError(source, f + ".object", "object '" + g.object() + "' is named twice in the goal");
    scene.goal_.emplace_back(object, region);
  }
  if (scene.goal_.empty())
    throw InputError(source, "goal", "the goal is empty: name at least one INREGION(object, region)");

  std::set<std::string> handover_names;
  for (int i = 0; i < problem.handover_points_size(); ++i) {
    const auto& h = problem.handover_points(i);
    const std::string f = indexed("handover_points", i);
    check_unique(handover_names, h.name(), source, f, "a handover point");
    handover_names.insert(h.name());
    scene.handovers_.push_back({h.name(),
                                pose_from_proto(h.object_pose(), source, f + ".object_pose"),
                                {h.object_classes().begin(), h.object_classes().end()}});
  }

  std::set<std::string> robot_names;
  std::map<std::string, std::shared_ptr<const RobotModel>> models;  // by everything they are built from
  if (problem.robots().empty()) throw InputError(source, "robots", "a problem needs at least one robot");
  for (int i = 0; i < problem.robots_size(); ++i) {
    const auto& r = problem.robots(i);
    const std::string f = indexed("robots", i);
    check_unique(robot_names, r.name(), source, f, "a robot");
    robot_names.insert(r.name());
    const RobotSpec spec = robot_spec(r, files, source, f);
    auto& model = models[model_key(spec)];
    try {
      if (!model) model = RobotModel::build(spec);
    } catch (const InputError& e) {
      throw InputError(source, f + (r.urdf_xml().empty() ? ".urdf" : ".urdf_xml"),
                       "robot '" + r.name() + "': " + e.what());
    }
    if (model->dof() == 0)
      throw InputError(source, f + ".tool_link",
                       "robot '" + r.name() + "': the chain from base link '" + model->base_link_name() +
                           "' to its tip link has no movable joint");
    RobotInstance inst;
    inst.name = r.name();
    inst.model = model;
    inst.base = pose_from_proto(r.base_pose(), source, f + ".base_pose");
    // Planar coordinates are bounded by the workspace, expressed in the base frame.
    const Eigen::Vector3d lo = inst.base.inverse() * ws_min, hi = inst.base.inverse() * ws_max;
    model->finite_bounds(inst.lower, inst.upper, lo.head<2>().cwiseMin(hi.head<2>()),
                         lo.head<2>().cwiseMax(hi.head<2>()));
    inst.home = Eigen::VectorXd::Zero(model->dof());
    for (const auto& [joint, value] : r.home()) {
      const int j = model->joint_index(joint);
      if (j < 0) throw InputError(source, f + ".home", "robot '" + r.name() + "' has no joint '" + joint + "'");
      if (!std::isfinite(value)) throw InputError(source, f + ".home." + joint, "value must be finite");
      inst.home[j] = value;
    }
    for (int j = 0; j < model->dof(); ++j) {
      const Joint& joint = model->joints()[j];
      if (joint.is_angular() && !joint.is_bounded())
        inst.home[j] = std::remainder(inst.home[j], 2.0 * std::numbers::pi);
      if (inst.home[j] < inst.lower[j] - 1e-6 || inst.home[j] > inst.upper[j] + 1e-6)
        throw InputError(source, f + ".home." + joint.name,
                         "value " + std::to_string(inst.home[j]) + " is outside [" + std::to_string(inst.lower[j]) +
                             ", " + std::to_string(inst.upper[j]) + "]");
      inst.home[j] = std::clamp(inst.home[j], inst.lower[j], inst.upper[j]);
    }
    set_motion_limits(r, *model, source, f, inst);
    for (int k = 0; k < r.grasp_sets_size(); ++k) {
      const auto& gs = r.grasp_sets(k);
      const std::string gf = indexed(f + ".grasp_sets", k);
      if (gs.object_class().empty()) throw InputError(source, gf + ".object_class", "missing object class");
      auto& list = inst.grasps_by_class[gs.object_class()];
      if (!list.empty())
        throw InputError(source, gf + ".object_class", "duplicate grasp set for class '" + gs.object_class() + "'");
      if (gs.symmetric_about_z() < 0) throw InputError(source, gf + ".symmetric_about_z", "must be >= 0");
      const int copies = std::max(1, gs.symmetric_about_z());
      std::set<std::string> grasp_names;
      for (int g = 0; g < gs.grasps_size(); ++g) {
        const auto& grasp = gs.grasps(g);
        const std::string name = grasp.name().empty() ? "g" + std::to_string(g) : grasp.name();
        const Pose3 base_grasp =
            pose_from_proto(grasp.tool_in_object(), source, indexed(gf + ".grasps", g) + ".tool_in_object");
        for (int c = 0; c < copies; ++c) {
          const std::string n = c == 0 ? name : name + "@" + std::to_string(c);
          if (grasp_names.count(n))
            throw InputError(source, indexed(gf + ".grasps", g) + ".name", "duplicate grasp name '" + n + "'");
          grasp_names.insert(n);
          Pose3 rot = Pose3::Identity();
          rot.linear() =
              Eigen::AngleAxisd(c * 2.0 * std::numbers::pi / copies, Eigen::Vector3d::UnitZ()).toRotationMatrix();
          list.push_back({n, rot * base_grasp});
        }
      }
    }
    scene.robots_.push_back(std::move(inst));
  }
  check_homes(scene, source);
  return scene;
}

int Scene::goal_region(int object) const {
  for (const auto& [o, r] : goal_)
    if (o == object) return r;
  return -1;
}

int Scene::initial_region(int object) const {
  for (std::size_t r = 0; r < regions_.size(); ++r)
    if (regions_[r].contains(objects_[object].shape, objects_[object].pose)) return static_cast<int>(r);
  return -1;
}

int Scene::find_robot(const std::string& name) const {
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (robots_[i].name == name) return static_cast<int>(i);
  return -1;
}
int Scene::find_object(const std::string& name) const {
  for (std::size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].name == name) return static_cast<int>(i);
  return -1;
}
int Scene::find_region(const std::string& name) const {
  for (std::size_t i = 0; i < regions_.size(); ++i)
    if (regions_[i].name == name) return static_cast<int>(i);
  return -1;
}
int Scene::find_handover(const std::string& name) const {
  for (std::size_t i = 0; i < handovers_.size(); ++i)
    if (handovers_[i].name == name) return static_cast<int>(i);
  return -1;
}

const std::vector<GraspInfo>& Scene::grasps(int robot, int object) const {
  static const std::vector<GraspInfo> kNone;
  const auto& by_class = robots_.at(robot).grasps_by_class;
  const auto it = by_class.find(objects_.at(object).object_class);
  return it == by_class.end() ? kNone : it->second;
}

const GraspInfo* Scene::find_grasp(int robot, int object, const std::string& name) const {
  for (const auto& g : grasps(robot, object))
    if (g.name == name) return &g;
  return nullptr;
}

std::vector<int> Scene::handovers_for(int object) const {
  std::vector<int> out;
  for (std::size_t h = 0; h < handovers_.size(); ++h) {
    const auto& classes = handovers_[h].object_classes;
    if (classes.empty() || std::find(classes.begin(), classes.end(), objects_[object].object_class) != classes.end())
      out.push_back(static_cast<int>(h));
  }
  return out;
}

CollisionWorld Scene::make_world(double link_padding, MeshGeometry meshes) const {
  CollisionWorld world(link_padding, meshes);
  for (const auto& o : objects_) world.add_object(o.name, o.shape, o.pose, o.movable);
  for (const auto& r : robots_) world.add_robot(r.name, r.model, r.base);
  return world;
}

}  // namespace gtamp
