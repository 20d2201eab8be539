#pragma once
/// The problem model: a problem file read, checked and resolved into robots, objects,
/// regions and grasps that the planning layers use by index.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/collision/collision_world.hpp"
#include "gtamp/core/pose.hpp"
#include "gtamp/kinematics/robot_model.hpp"

namespace gtamp {

struct GraspInfo {
  std::string name;  ///< unique per robot
  Pose3 tool_in_object;
};

struct RobotInstance {
  std::string name;
  std::shared_ptr<const RobotModel> model;
  Pose3 base;
  Eigen::VectorXd home;
  Eigen::VectorXd lower, upper;      ///< finite search bounds (planar x/y from the workspace)
  Eigen::VectorXd max_velocity;      ///< per joint (URDF limit), rad/s or m/s
  Eigen::VectorXd max_acceleration;  ///< per joint (problem file, or 2/s times max_velocity)
  std::map<std::string, std::vector<GraspInfo>> grasps_by_class;
};

struct RegionInfo {
  std::string name;
  Pose3 pose;
  Eigen::Vector3d size;
  /// True when every hull point of `shape` at `pose` lies inside the box (tolerance 1e-6).
  bool contains(const Shape& shape, const Pose3& shape_pose) const;
};

struct ObjectInfo {
  std::string name;
  std::string object_class;
  Shape shape;
  Pose3 pose;  ///< initial pose
  bool movable = false;
};

struct HandoverInfo {
  std::string name;
  Pose3 object_pose;
  std::vector<std::string> object_classes;  ///< empty: any
};

/// How motions are planned and checked.
enum class MotionMode {
  kTrajectories,    ///< full joint trajectories, swept and checked (box moving, roof bolting)
  kConfigurations,  ///< only the pick, handover and place configurations (the paper's packaging runs)
};
/// How the robots of one plan step move.
enum class Execution {
  kConcurrent,  ///< at the same time, waiting only where they would collide or for a handover partner
  kSequential,  ///< one robot at a time, in the order grounded
};
/// Where the motion planner samples.
enum class MotionSampler {
  kUniform,  ///< uniformly
  kBridge,   ///< half of the samples by the bridge test, meant for narrow passages
};
proto::MotionMode to_proto(MotionMode mode);
proto::Execution to_proto(Execution execution);

/// Planner settings with every default filled in.
struct Settings {
  std::uint64_t seed = 0;
  double time_budget_s = 60.0;
  int max_time_steps = 6;  ///< a problem that leaves it unset gets its movable object count (at most 32)
  int max_skeletons = 5;
  double mcts_c = 1.0;
  double mcts_alpha = 1.0;
  MotionMode motion_mode = MotionMode::kTrajectories;
  double motion_timeout_s = 1.0;
  long motion_check_budget = 20000;
  int ik_seeds = 24;
  double collision_margin = 0.005;
  int placement_samples = 50;
  Execution execution = Execution::kConcurrent;
  MotionSampler motion_sampler = MotionSampler::kUniform;
};

class Scene {
 public:
  /// Reads a problem JSON file. Throws InputError naming the file, the field and the bad
  /// value for malformed JSON, unknown names, missing or unparsable URDFs.
  static Scene load(const std::string& path);
  /// Resolves a parsed problem; URDF paths relative to `base_dir`; `source` names it in errors.
  static Scene from_proto(const proto::Problem& problem, const std::string& source, const std::string& base_dir);
  /// Resolves a problem that came over the wire: every file it needs (URDFs and the meshes
  /// they name, tool URDFs, SRDFs, object meshes) must have come inlined with it, as
  /// inline_files() puts them. Reads nothing from disk: a path alone is an InputError.
  static Scene from_received(const proto::Problem& problem, const std::string& source);

  /// The problem as it was read, kept for sending it on (to workers, to the viewer); the
  /// planning layers use the resolved members below.
  const proto::Problem& problem() const { return problem_; }
  const std::string& name() const { return problem_.name(); }
  const std::string& source() const { return source_; }
  const Settings& settings() const { return settings_; }
  const std::vector<RobotInstance>& robots() const { return robots_; }
  /// Objects in world order: fixed objects first, then movable ones.
  const std::vector<ObjectInfo>& objects() const { return objects_; }
  const std::vector<int>& movable_objects() const { return movable_; }
  const std::vector<RegionInfo>& regions() const { return regions_; }
  const std::vector<HandoverInfo>& handover_points() const { return handovers_; }
  /// Goal as (object index, region index) pairs.
  const std::vector<std::pair<int, int>>& goal() const { return goal_; }
  /// The goal region of an object, or -1 when the goal does not name it.
  int goal_region(int object) const;
  /// The region that contains the object at its initial pose, or -1.
  int initial_region(int object) const;

  int find_robot(const std::string& name) const;
  int find_object(const std::string& name) const;
  int find_region(const std::string& name) const;
  int find_handover(const std::string& name) const;
  /// The grasps robot `robot` has for `object` (empty when it has none for its class).
  const std::vector<GraspInfo>& grasps(int robot, int object) const;
  /// A grasp by name, or nullptr.
  const GraspInfo* find_grasp(int robot, int object, const std::string& name) const;
  /// Handover points usable for an object.
  std::vector<int> handovers_for(int object) const;

  /// A collision world with every object at its initial pose and every robot placed; robot
  /// links inflated by `link_padding`. Robot i of the world is robot i of the scene.
  CollisionWorld make_world(double link_padding, MeshGeometry meshes = MeshGeometry::kConvexHull) const;

 private:
  /// from_proto() with `base_dir`, from_received() without (no disk).
  static Scene resolve(const proto::Problem& problem, const std::string& source,
                       const std::optional<std::string>& base_dir);

  proto::Problem problem_;
  std::string source_;
  Settings settings_;
  std::vector<RobotInstance> robots_;
  std::vector<ObjectInfo> objects_;
  std::vector<int> movable_;
  std::vector<RegionInfo> regions_;
  std::vector<HandoverInfo> handovers_;
  std::vector<std::pair<int, int>> goal_;
};

/// Protobuf pose to transform; throws InputError (naming `source` and `field`) when xyz
/// or rpy has neither 0 nor 3 values or holds a non-finite number.
/// Puts into `problem` the contents of every file it names (URDFs, their collision meshes,
/// tool URDFs, SRDFs, object meshes), paths relative to `base_dir`, so that a daemon on another
/// host needs no copy of them. Files that cannot be read are left for the receiver to report.
void inline_files(proto::Problem& problem, const std::string& base_dir);

Pose3 pose_from_proto(const proto::Pose& pose, const std::string& source, const std::string& field);
proto::Pose pose_to_proto(const Pose3& pose);

/// Parses JSON text into a message; throws InputError naming `source` and the problem.
void parse_json(const std::string& text, google::protobuf::Message& message, const std::string& source);
/// Parses a JSON file into a message; throws InputError naming the file and the problem.
void read_json_file(const std::string& path, google::protobuf::Message& message);
/// Writes a message as indented JSON; throws InputError when the file cannot be written.
void write_json_file(const std::string& path, const google::protobuf::Message& message);
std::string to_json(const google::protobuf::Message& message);

}  // namespace gtamp
