#pragma once
/// The collision world on FCL: fixed and movable objects, robots posed by forward
/// kinematics, carried objects, and swept volumes of trajectories.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gtamp/core/pose.hpp"
#include "gtamp/core/shape.hpp"
#include "gtamp/kinematics/robot_model.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
template <typename S>
class BroadPhaseCollisionManager;
}  // namespace fcl

namespace gtamp {

/// Which objects of a world count as obstacles in a query (indexed like the world's
/// objects). Build with CollisionWorld::all_objects() / fixed_objects() and edit.
struct ObstacleSet {
  std::vector<char> active;
  bool contains(int object) const { return object >= 0 && object < static_cast<int>(active.size()) && active[object]; }
  ObstacleSet& add(int object) {
    active.at(object) = 1;
    return *this;
  }
  ObstacleSet& remove(int object) {
    active.at(object) = 0;
    return *this;
  }
};

/// An object carried by a robot: its pose in the robot's tool frame.
struct Carried {
  int object = -1;
  Pose3 object_in_tool = Pose3::Identity();
};

class SweptVolume;

/// How meshes are checked: as their convex hulls (conservative and fast, the planner's
/// choice) or as their triangles (exact surfaces, the validator's).
enum class MeshGeometry { kConvexHull, kTriangles };

/// Link pairs of `model` whose shapes are tested for self-collision: all pairs but adjacent
/// ones and, without an SRDF, those that never collide or always collide (in 95% of 2000
/// random configurations; the MoveIt Setup Assistant's rules); with an SRDF, all but
/// adjacent ones and its disable_collisions.
/// Computed once per model content (convex hulls for meshes), then shared.
std::shared_ptr<const std::vector<std::pair<int, int>>> self_collision_link_pairs(const RobotModel& model);

/// Not thread-safe: queries pose internal FCL objects. Copy the world for each thread
/// (copies share the immutable geometry).
class CollisionWorld {
 public:
  /// `link_padding` (m) inflates every robot link shape against objects and other robots: a
  /// planner's safety margin (self-collision is checked on the exact shapes). The validator
  /// uses 0.
  explicit CollisionWorld(double link_padding = 0.0, MeshGeometry meshes = MeshGeometry::kConvexHull);
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  ~CollisionWorld();

  // ---- contents -------------------------------------------------------------------
  int add_object(const std::string& name, const Shape& shape, const Pose3& pose, bool movable);
  void set_object_pose(int object, const Pose3& pose);
  int object_count() const { return static_cast<int>(objects_.size()); }
  const std::string& object_name(int object) const { return objects_.at(object).name; }
  const Shape& object_shape(int object) const { return objects_.at(object).shape; }
  const Pose3& object_pose(int object) const { return objects_.at(object).pose; }
  bool is_movable(int object) const { return objects_.at(object).movable; }
  /// Index of a named object, or -1.
  int find_object(const std::string& name) const;

  int add_robot(const std::string& name, std::shared_ptr<const RobotModel> model, const Pose3& base);
  int robot_count() const { return static_cast<int>(robots_.size()); }
  const RobotModel& robot_model(int robot) const { return *robots_.at(robot).model; }
  const Pose3& robot_base(int robot) const { return robots_.at(robot).base; }
  const std::string& robot_name(int robot) const { return robots_.at(robot).name; }
  int find_robot(const std::string& name) const;
  /// World pose of the robot's tool link at q.
  Pose3 tool_pose(int robot, const Eigen::VectorXd& q) const;

  ObstacleSet all_objects() const;
  ObstacleSet fixed_objects() const;
  ObstacleSet no_objects() const;

  // ---- queries ----------------------------------------------------------------------
  /// True when robot `robot` at q, with `carried` in hand, hits an active obstacle, hits
  /// itself, or the carried object hits the robot's own links (except the tool link and
  /// the links next to it). The carried object itself is never an obstacle.
  /// `grasp_target` (an object index, or -1) is an object the robot is about to grasp or has
  /// just released: only the tool link and the links next to it may touch it.
  bool robot_collides(int robot, const Eigen::VectorXd& q, const ObstacleSet& obstacles,
                      const std::optional<Carried>& carried = std::nullopt, int grasp_target = -1);
  /// True when the robot at q overlaps `shape` at `pose`; with `gripper_may_touch` the tool
  /// link and the links next to it are left out.
  bool robot_touches(int robot, const Eigen::VectorXd& q, const Shape& shape, const Pose3& pose,
                     bool gripper_may_touch);
  /// Self-collision only (non-adjacent links, plus the carried object as above).
  bool robot_self_collides(int robot, const Eigen::VectorXd& q, const std::optional<Carried>& carried = std::nullopt);
  /// Marks in `hit` (resized to object_count()) every active object that the robot or its
  /// carried object overlaps at q; returns how many new ones were marked.
  int mark_objects_hit(int robot, const Eigen::VectorXd& q, const ObstacleSet& candidates,
                       const std::optional<Carried>& carried, std::vector<char>& hit);
  /// True when robots a and b (with their carried objects) overlap. Throws
  /// std::invalid_argument when a == b.
  bool robots_collide(int a, const Eigen::VectorXd& qa, const std::optional<Carried>& carried_a, int b,
                      const Eigen::VectorXd& qb, const std::optional<Carried>& carried_b);
  /// True when `shape` at `pose` overlaps an active obstacle.
  bool shape_collides(const Shape& shape, const Pose3& pose, const ObstacleSet& obstacles);

  /// The volume swept by the robot (and carried object) through `path`, posed at every
  /// configuration given (the caller densifies the path), shapes grown by the link padding.
  SweptVolume sweep(int robot, const std::vector<Eigen::VectorXd>& path, const std::optional<Carried>& carried);
  /// World pose of a carried object at q.
  Pose3 carried_pose(int robot, const Eigen::VectorXd& q, const Carried& carried) const;

  /// Shapes of the robot at q in world frame (for rendering and swept volumes).
  std::vector<std::pair<Shape, Pose3>> robot_shapes(int robot, const Eigen::VectorXd& q) const;

 private:
  struct Body;
  struct Object {
    std::string name;
    Shape shape;
    Pose3 pose;
    bool movable = false;
  };
  struct Robot {
    std::string name;
    std::shared_ptr<const RobotModel> model;
    Pose3 base;
    std::vector<std::pair<int, int>> self_pairs;  ///< shape index pairs tested for self-collision
    std::vector<char> holds_carried;              ///< shape indices exempt from the carried object
  };

  void pose_robot(int robot, const Eigen::VectorXd& q);
  /// Robot (posed already) and carried object against the active obstacles but `exclude`.
  bool collides_filtered(int robot, const Eigen::VectorXd& q, const ObstacleSet& obstacles,
                         const std::optional<Carried>& carried, int exclude);
  void rebuild_fcl();
  void add_fcl_robot(const RobotModel& model);

  double link_padding_ = 0.0;
  MeshGeometry meshes_ = MeshGeometry::kConvexHull;
  std::vector<Object> objects_;
  std::vector<Robot> robots_;
  std::unique_ptr<Body> fcl_;
};

/// A union of posed shapes that objects can be tested against (V_pick, V_place, V_fut).
class SweptVolume {
 public:
  SweptVolume(MeshGeometry meshes = MeshGeometry::kConvexHull);  // not explicit: `{}` is an empty volume
  SweptVolume(const SweptVolume& other);
  SweptVolume& operator=(const SweptVolume& other);
  SweptVolume(SweptVolume&&) noexcept;
  SweptVolume& operator=(SweptVolume&&) noexcept;
  ~SweptVolume();

  void add(const Shape& shape, const Pose3& pose);
  void append(const SweptVolume& other);
  bool empty() const { return shapes_.empty(); }
  std::size_t size() const { return shapes_.size(); }
  /// True when `shape` at `pose` overlaps any part of the volume.
  bool overlaps(const Shape& shape, const Pose3& pose) const;
  /// The active objects of `world` that overlap the volume, as indices.
  std::vector<int> objects_overlapping(const CollisionWorld& world, const ObstacleSet& candidates) const;

 private:
  struct Index;
  void ensure_index() const;
  MeshGeometry meshes_ = MeshGeometry::kConvexHull;
  std::vector<std::pair<Shape, Pose3>> shapes_;
  mutable std::unique_ptr<Index> index_;
};

}  // namespace gtamp
