#include "gtamp/collision/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "gtamp/core/rng.hpp"

namespace gtamp {
namespace {

using FclObject = fcl::CollisionObjectd;
using FclGeometry = std::shared_ptr<fcl::CollisionGeometryd>;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;

FclGeometry make_geometry(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case Shape::Kind::kCylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case Shape::Kind::kSphere: return std::make_shared<fcl::Sphered>(s.radius);
  }
  return nullptr;
}

/// A world-frame axis-aligned box bounding a posed shape (slightly grown, so that it
/// never misses what FCL would report).
struct Aabb {
  Eigen::Vector3d lo, hi;
  bool overlaps(const Aabb& o) const { return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all(); }
};

Aabb aabb_of(const Shape& s, const Pose3& pose) {
  Eigen::Vector3d half;
  const Eigen::Matrix3d abs_r = pose.linear().cwiseAbs();
  switch (s.kind) {
    case Shape::Kind::kBox: half = abs_r * (0.5 * s.size); break;
    case Shape::Kind::kCylinder:  // axis = local z
      for (int i = 0; i < 3; ++i)
        half[i] = s.radius * std::sqrt(std::max(0.0, 1.0 - abs_r(i, 2) * abs_r(i, 2))) + 0.5 * s.length * abs_r(i, 2);
      break;
    default: half = Eigen::Vector3d::Constant(s.radius);
  }
  half.array() += 1e-9;
  return {pose.translation() - half, pose.translation() + half};
}

bool narrow_collide(const FclObject* a, const FclObject* b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(a, b, request, result) > 0;
}

// World objects carry (index + 1) as user data; query objects carry none.
int object_index(const FclObject* a, const FclObject* b) {
  const void* tag = a->getUserData() ? a->getUserData() : b->getUserData();
  return static_cast<int>(reinterpret_cast<std::intptr_t>(tag)) - 1;
}

void* tag_of(int index) { return reinterpret_cast<void*>(static_cast<std::intptr_t>(index + 1)); }

struct Query {
  const ObstacleSet* obstacles = nullptr;
  int exclude = -1;
  std::vector<char>* hit = nullptr;  // collect all when set, else stop at the first
  int found = 0;
};

bool query_callback(FclObject* a, FclObject* b, void* data) {
  auto* q = static_cast<Query*>(data);
  const int index = object_index(a, b);
  if (index == q->exclude || !q->obstacles->contains(index)) return false;
  if (q->hit && (*q->hit)[index]) return false;
  if (!narrow_collide(a, b)) return false;
  ++q->found;
  if (!q->hit) return true;
  (*q->hit)[index] = 1;
  return false;
}

}  // namespace

struct CollisionWorld::Body {
  /// A world object's geometry at another pose (a carried object, say), AABB computed.
  FclObject posed(int object, const Pose3& pose) const {
    FclObject obj(object_geometry.at(object), pose);
    obj.computeAABB();
    return obj;
  }

  std::vector<FclGeometry> object_geometry;
  std::vector<std::unique_ptr<FclObject>> objects;
  Manager manager;
  std::vector<std::vector<std::unique_ptr<FclObject>>> robot_shapes;  // per robot, per link shape (padded)
  std::vector<std::vector<std::unique_ptr<FclObject>>> self_shapes;   // the same unpadded, for self-collision
  std::vector<Pose3> link_buffer;
  std::vector<Pose3> posed_tool;           ///< per robot: world tool pose where it was posed last
  std::vector<Eigen::VectorXd> posed_q;    ///< per robot: the configuration it was posed at last
  std::vector<const FclObject*> scratch_a, scratch_b;  ///< robots_collide's shape lists
};

CollisionWorld::CollisionWorld(double link_padding) : link_padding_(link_padding), fcl_(std::make_unique<Body>()) {}
CollisionWorld::CollisionWorld(const CollisionWorld& other)
    : link_padding_(other.link_padding_), objects_(other.objects_), robots_(other.robots_) {
  rebuild_fcl();
}
CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) {
    link_padding_ = other.link_padding_;
    objects_ = other.objects_;
    robots_ = other.robots_;
    rebuild_fcl();
  }
  return *this;
}
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::rebuild_fcl() {
  fcl_ = std::make_unique<Body>();
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    fcl_->object_geometry.push_back(make_geometry(objects_[i].shape));
    auto obj = std::make_unique<FclObject>(fcl_->object_geometry.back(), objects_[i].pose);
    obj->setUserData(tag_of(static_cast<int>(i)));
    obj->computeAABB();
    fcl_->manager.registerObject(obj.get());
    fcl_->objects.push_back(std::move(obj));
  }
  fcl_->manager.setup();
  for (const Robot& r : robots_) add_fcl_robot(*r.model);
}

int CollisionWorld::add_object(const std::string& name, const Shape& shape, const Pose3& pose, bool movable) {
  objects_.push_back({name, shape, pose, movable});
  const int index = static_cast<int>(objects_.size()) - 1;
  fcl_->object_geometry.push_back(make_geometry(shape));
  auto obj = std::make_unique<FclObject>(fcl_->object_geometry.back(), pose);
  obj->setUserData(tag_of(index));
  obj->computeAABB();
  fcl_->manager.registerObject(obj.get());
  fcl_->manager.update();
  fcl_->objects.push_back(std::move(obj));
  return index;
}

void CollisionWorld::set_object_pose(int object, const Pose3& pose) {
  objects_.at(object).pose = pose;
  FclObject* obj = fcl_->objects[object].get();
  obj->setTransform(pose);
  obj->computeAABB();
  fcl_->manager.update(obj);
}

int CollisionWorld::find_object(const std::string& name) const {
  for (int i = 0; i < object_count(); ++i)
    if (objects_[i].name == name) return i;
  return -1;
}

int CollisionWorld::find_robot(const std::string& name) const {
  for (int i = 0; i < robot_count(); ++i)
    if (robots_[i].name == name) return i;
  return -1;
}

int CollisionWorld::add_robot(const std::string& name, std::shared_ptr<const RobotModel> model, const Pose3& base) {
  Robot r;
  r.name = name;
  r.model = std::move(model);
  r.base = base;
  const auto& shapes = r.model->shapes();
  const auto& adjacent = r.model->adjacent_links();
  auto is_adjacent = [&](int la, int lb) {
    if (la == lb) return true;
    for (const auto& [a, b] : adjacent)
      if ((a == la && b == lb) || (a == lb && b == la)) return true;
    return false;
  };
  const int tool = r.model->tool_link();
  for (const LinkShape& ls : shapes) r.holds_carried.push_back(is_adjacent(ls.link, tool) ? 1 : 0);
  std::vector<std::pair<int, int>> candidates;
  for (std::size_t a = 0; a < shapes.size(); ++a)
    for (std::size_t b = a + 1; b < shapes.size(); ++b)
      if (!is_adjacent(shapes[a].link, shapes[b].link)) candidates.emplace_back(a, b);

  // Pairs that touch in every sampled configuration are modelling overlaps, not collisions.
  std::vector<std::unique_ptr<FclObject>> objs;
  for (const LinkShape& ls : shapes) objs.push_back(std::make_unique<FclObject>(make_geometry(ls.shape)));
  Eigen::VectorXd lo, hi;
  r.model->finite_bounds(lo, hi, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  Rng rng(0x5e1fULL);
  std::vector<int> touching(candidates.size(), 0);
  constexpr int kSamples = 100;
  std::vector<Pose3> poses;
  for (int s = 0; s < kSamples; ++s) {
    Eigen::VectorXd q(r.model->dof());
    for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
    r.model->link_poses(q, poses);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      objs[k]->setTransform(poses[shapes[k].link] * shapes[k].origin);
      objs[k]->computeAABB();
    }
    for (std::size_t c = 0; c < candidates.size(); ++c)
      touching[c] += narrow_collide(objs[candidates[c].first].get(), objs[candidates[c].second].get());
  }
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (touching[c] < kSamples) r.self_pairs.push_back(candidates[c]);

  robots_.push_back(std::move(r));
  add_fcl_robot(*robots_.back().model);
  return static_cast<int>(robots_.size()) - 1;
}

void CollisionWorld::add_fcl_robot(const RobotModel& model) {
  std::vector<std::unique_ptr<FclObject>> padded, exact;
  for (const LinkShape& ls : model.shapes()) {
    padded.push_back(std::make_unique<FclObject>(make_geometry(ls.shape.inflated(link_padding_))));
    exact.push_back(std::make_unique<FclObject>(make_geometry(ls.shape)));
  }
  fcl_->robot_shapes.push_back(std::move(padded));
  fcl_->self_shapes.push_back(std::move(exact));
}

Pose3 CollisionWorld::tool_pose(int robot, const Eigen::VectorXd& q) const {
  return robots_.at(robot).base * robots_[robot].model->tool_pose(q);
}

Pose3 CollisionWorld::carried_pose(int robot, const Eigen::VectorXd& q, const Carried& carried) const {
  return tool_pose(robot, q) * carried.object_in_tool;
}

ObstacleSet CollisionWorld::all_objects() const { return {std::vector<char>(objects_.size(), 1)}; }
ObstacleSet CollisionWorld::no_objects() const { return {std::vector<char>(objects_.size(), 0)}; }
ObstacleSet CollisionWorld::fixed_objects() const {
  ObstacleSet set = no_objects();
  for (std::size_t i = 0; i < objects_.size(); ++i) set.active[i] = objects_[i].movable ? 0 : 1;
  return set;
}

void CollisionWorld::pose_robot(int robot, const Eigen::VectorXd& q) {
  const Robot& r = robots_.at(robot);
  if (fcl_->posed_q.size() <= static_cast<std::size_t>(robot)) {
    fcl_->posed_q.resize(robots_.size());
    fcl_->posed_tool.resize(robots_.size(), Pose3::Identity());
  }
  // Queries in a row at one configuration (self, objects, other robots) pose it once.
  Eigen::VectorXd& last = fcl_->posed_q[robot];
  if (last.size() == q.size() && last == q) return;
  r.model->link_poses(q, fcl_->link_buffer);
  const auto& shapes = r.model->shapes();
  auto& objs = fcl_->robot_shapes[robot];
  auto& exact = fcl_->self_shapes[robot];
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const Pose3 pose = r.base * fcl_->link_buffer[shapes[k].link] * shapes[k].origin;
    objs[k]->setTransform(pose);
    objs[k]->computeAABB();
    exact[k]->setTransform(pose);
    exact[k]->computeAABB();
  }
  fcl_->posed_tool[robot] = r.base * fcl_->link_buffer[r.model->tool_link()];
  last = q;
}

bool CollisionWorld::robot_collides(int robot, const Eigen::VectorXd& q, const ObstacleSet& obstacles,
                                    const std::optional<Carried>& carried, int grasp_target) {
  if (robot_self_collides(robot, q, carried)) return true;  // also poses the robot
  if (grasp_target >= 0 && grasp_target != (carried ? carried->object : -1)) {
    const FclObject target = fcl_->posed(grasp_target, objects_[grasp_target].pose);
    const Robot& r = robots_[robot];
    auto& objs = fcl_->robot_shapes[robot];
    for (std::size_t k = 0; k < objs.size(); ++k)
      if (!r.holds_carried[k] && target.getAABB().overlap(objs[k]->getAABB()) && narrow_collide(&target, objs[k].get()))
        return true;
  }
  if (carried && carried->object != grasp_target) {
    // Neither the carried object nor the grasp target is an obstacle here.
    ObstacleSet filtered = obstacles;
    if (filtered.contains(carried->object)) filtered.remove(carried->object);
    return collides_filtered(robot, q, filtered, carried, grasp_target);
  }
  return collides_filtered(robot, q, obstacles, carried, grasp_target);
}

bool CollisionWorld::collides_filtered(int robot, const Eigen::VectorXd& /*q*/, const ObstacleSet& obstacles,
                                       const std::optional<Carried>& carried, int exclude) {
  Query query{&obstacles, exclude, nullptr, 0};
  for (auto& obj : fcl_->robot_shapes[robot]) {
    fcl_->manager.collide(obj.get(), &query, query_callback);
    if (query.found) return true;
  }
  if (carried) {
    FclObject held = fcl_->posed(carried->object, fcl_->posed_tool[robot] * carried->object_in_tool);
    fcl_->manager.collide(&held, &query, query_callback);
    if (query.found) return true;
  }
  return false;
}

bool CollisionWorld::robot_touches(int robot, const Eigen::VectorXd& q, const Shape& shape, const Pose3& pose,
                                   bool gripper_may_touch) {
  pose_robot(robot, q);
  FclObject other(make_geometry(shape), pose);
  other.computeAABB();
  const Robot& r = robots_[robot];
  auto& objs = fcl_->robot_shapes[robot];
  for (std::size_t k = 0; k < objs.size(); ++k) {
    if (gripper_may_touch && r.holds_carried[k]) continue;
    if (other.getAABB().overlap(objs[k]->getAABB()) && narrow_collide(&other, objs[k].get())) return true;
  }
  return false;
}

bool CollisionWorld::robot_self_collides(int robot, const Eigen::VectorXd& q, const std::optional<Carried>& carried) {
  pose_robot(robot, q);
  const Robot& r = robots_[robot];
  auto& objs = fcl_->self_shapes[robot];  // self-collision on exact shapes
  for (const auto& [a, b] : r.self_pairs)
    if (objs[a]->getAABB().overlap(objs[b]->getAABB()) && narrow_collide(objs[a].get(), objs[b].get())) return true;
  if (carried) {
    FclObject held = fcl_->posed(carried->object, fcl_->posed_tool[robot] * carried->object_in_tool);
    for (std::size_t k = 0; k < objs.size(); ++k)
      if (!r.holds_carried[k] && held.getAABB().overlap(objs[k]->getAABB()) && narrow_collide(&held, objs[k].get()))
        return true;
  }
  return false;
}

int CollisionWorld::mark_objects_hit(int robot, const Eigen::VectorXd& q, const ObstacleSet& candidates,
                                     const std::optional<Carried>& carried, std::vector<char>& hit) {
  hit.resize(objects_.size(), 0);
  pose_robot(robot, q);
  Query query{&candidates, carried ? carried->object : -1, &hit, 0};
  for (auto& obj : fcl_->robot_shapes[robot]) fcl_->manager.collide(obj.get(), &query, query_callback);
  if (carried) {
    FclObject held = fcl_->posed(carried->object, fcl_->posed_tool[robot] * carried->object_in_tool);
    fcl_->manager.collide(&held, &query, query_callback);
  }
  return query.found;
}

bool CollisionWorld::robots_collide(int a, const Eigen::VectorXd& qa, const std::optional<Carried>& carried_a, int b,
                                    const Eigen::VectorXd& qb, const std::optional<Carried>& carried_b) {
  // Each robot has its own FCL shapes, so both can stand posed at once (a == b cannot).
  if (a == b) throw std::invalid_argument("robots_collide: a robot against itself");
  pose_robot(a, qa);
  pose_robot(b, qb);
  std::optional<FclObject> held_a, held_b;
  if (carried_a) held_a.emplace(fcl_->posed(carried_a->object, fcl_->posed_tool[a] * carried_a->object_in_tool));
  if (carried_b) held_b.emplace(fcl_->posed(carried_b->object, fcl_->posed_tool[b] * carried_b->object_in_tool));
  std::vector<const FclObject*>& shapes_a = fcl_->scratch_a;
  std::vector<const FclObject*>& shapes_b = fcl_->scratch_b;
  shapes_a.clear();
  shapes_b.clear();
  for (const auto& obj : fcl_->robot_shapes[a]) shapes_a.push_back(obj.get());
  for (const auto& obj : fcl_->robot_shapes[b]) shapes_b.push_back(obj.get());
  if (held_a) shapes_a.push_back(&*held_a);
  if (held_b) shapes_b.push_back(&*held_b);
  for (const FclObject* sa : shapes_a)
    for (const FclObject* sb : shapes_b)
      if (sa->getAABB().overlap(sb->getAABB()) && narrow_collide(sa, sb)) return true;
  return false;
}

bool CollisionWorld::shape_collides(const Shape& shape, const Pose3& pose, const ObstacleSet& obstacles) {
  FclObject query_obj(make_geometry(shape), pose);
  query_obj.computeAABB();
  Query query{&obstacles, -1, nullptr, 0};
  fcl_->manager.collide(&query_obj, &query, query_callback);
  return query.found > 0;
}

std::vector<std::pair<Shape, Pose3>> CollisionWorld::robot_shapes(int robot, const Eigen::VectorXd& q) const {
  const Robot& r = robots_.at(robot);
  std::vector<Pose3> poses;
  r.model->link_poses(q, poses);
  std::vector<std::pair<Shape, Pose3>> out;
  for (const LinkShape& ls : r.model->shapes()) out.emplace_back(ls.shape, r.base * poses[ls.link] * ls.origin);
  return out;
}

SweptVolume CollisionWorld::sweep(int robot, const std::vector<Eigen::VectorXd>& path,
                                  const std::optional<Carried>& carried) {
  // Shapes are padded like the robot's links: the padding covers the motion between the
  // sampled configurations, so what avoids the volume also avoids the continuous motion.
  SweptVolume volume;
  for (const auto& q : path) {
    for (const auto& [shape, pose] : robot_shapes(robot, q)) volume.add(shape.inflated(link_padding_), pose);
    if (carried)
      volume.add(objects_.at(carried->object).shape.inflated(link_padding_), carried_pose(robot, q, *carried));
  }
  return volume;
}

// ---- SweptVolume ------------------------------------------------------------------------

struct SweptVolume::Index {
  std::vector<std::unique_ptr<FclObject>> objects;
  Manager manager;
};

SweptVolume::SweptVolume() = default;
SweptVolume::SweptVolume(const SweptVolume& other) : shapes_(other.shapes_) {}
SweptVolume& SweptVolume::operator=(const SweptVolume& other) {
  if (this != &other) {
    shapes_ = other.shapes_;
    index_.reset();
  }
  return *this;
}
SweptVolume::SweptVolume(SweptVolume&&) noexcept = default;
SweptVolume& SweptVolume::operator=(SweptVolume&&) noexcept = default;
SweptVolume::~SweptVolume() = default;

void SweptVolume::add(const Shape& shape, const Pose3& pose) {
  shapes_.emplace_back(shape, pose);
  index_.reset();
}

void SweptVolume::append(const SweptVolume& other) {
  shapes_.insert(shapes_.end(), other.shapes_.begin(), other.shapes_.end());
  index_.reset();
}

void SweptVolume::ensure_index() const {
  if (index_) return;
  index_ = std::make_unique<Index>();
  std::vector<FclObject*> raw;
  for (const auto& [shape, pose] : shapes_) {
    auto obj = std::make_unique<FclObject>(make_geometry(shape), pose);
    obj->computeAABB();
    raw.push_back(obj.get());
    index_->objects.push_back(std::move(obj));
  }
  // In one go: an empty manager builds its tree top-down, far cheaper than leaf by leaf.
  index_->manager.registerObjects(raw);
  index_->manager.setup();
}

namespace {
bool any_callback(FclObject* a, FclObject* b, void* data) {
  if (!narrow_collide(a, b)) return false;
  *static_cast<bool*>(data) = true;
  return true;
}
}  // namespace

bool SweptVolume::overlaps(const Shape& shape, const Pose3& pose) const {
  if (shapes_.empty()) return false;
  ensure_index();
  FclObject query(make_geometry(shape), pose);
  query.computeAABB();
  bool found = false;
  index_->manager.collide(&query, &found, any_callback);
  return found;
}

std::vector<int> SweptVolume::objects_overlapping(const CollisionWorld& world, const ObstacleSet& candidates) const {
  std::vector<int> out;
  if (shapes_.empty()) return out;
  // Few candidates against many shapes: world-frame boxes first, FCL only where they meet
  // (building a broadphase tree of the whole volume costs more than the queries).
  std::vector<Aabb> boxes;
  boxes.reserve(shapes_.size());
  for (const auto& [shape, pose] : shapes_) boxes.push_back(aabb_of(shape, pose));
  std::vector<std::unique_ptr<FclObject>> fcl_shapes(shapes_.size());
  for (int i = 0; i < world.object_count(); ++i) {
    if (!candidates.contains(i)) continue;
    const Aabb box = aabb_of(world.object_shape(i), world.object_pose(i));
    std::unique_ptr<FclObject> object;
    for (std::size_t k = 0; k < shapes_.size(); ++k) {
      if (!box.overlaps(boxes[k])) continue;
      if (!object) object = std::make_unique<FclObject>(make_geometry(world.object_shape(i)), world.object_pose(i));
      if (!fcl_shapes[k]) fcl_shapes[k] = std::make_unique<FclObject>(make_geometry(shapes_[k].first), shapes_[k].second);
      if (narrow_collide(object.get(), fcl_shapes[k].get())) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

}  // namespace gtamp
