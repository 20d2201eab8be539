#include "gtamp/collision/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "gtamp/core/rng.hpp"

namespace gtamp {
namespace {

using FclObject = fcl::CollisionObjectd;
using FclGeometry = std::shared_ptr<fcl::CollisionGeometryd>;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;

std::shared_ptr<const void> make_convex(const Mesh& mesh) {
  auto vertices =
      std::make_shared<const std::vector<fcl::Vector3d>>(mesh.outer_vertices.begin(), mesh.outer_vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : mesh.outer_triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.outer_triangles.size()), faces);
}

/// A mesh's triangles, with its outer polytope to screen queries: the mesh lies inside it, so
/// when the polytope touches nothing neither do the triangles, and most exact queries end
/// after a few dozen support points instead of a tree of thousands of triangles.
struct ScreenedBvh : fcl::BVHModel<fcl::OBBRSSd> {
  std::shared_ptr<const fcl::Convexd> screen;
};

std::shared_ptr<const void> make_bvh(const Mesh& mesh, const std::shared_ptr<const void>& convex) {
  auto model = std::make_shared<ScreenedBvh>();
  model->screen = std::static_pointer_cast<const fcl::Convexd>(convex);
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

/// FCL geometry of a shape; a mesh's is built once and shared (FCL only reads it).
FclGeometry make_geometry(const Shape& s, MeshGeometry meshes = MeshGeometry::kConvexHull) {
  switch (s.kind) {
    case Shape::Kind::kBox: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case Shape::Kind::kCylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case Shape::Kind::kSphere: return std::make_shared<fcl::Sphered>(s.radius);
    case Shape::Kind::kMesh: {
      const Mesh& mesh = *s.mesh;
      auto shared = mesh.derived(0, [&] { return make_convex(mesh); });
      if (meshes == MeshGeometry::kTriangles) shared = mesh.derived(1, [&] { return make_bvh(mesh, shared); });
      return std::static_pointer_cast<fcl::CollisionGeometryd>(std::const_pointer_cast<void>(shared));
    }
  }
  return nullptr;
}

/// A world-frame axis-aligned box bounding a posed shape (slightly grown, so that it
/// never misses what FCL would report).
struct Aabb {
  Eigen::Vector3d lo, hi;
  bool overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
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
    case Shape::Kind::kMesh: {
      const Eigen::Vector3d centre = pose * (0.5 * (s.mesh->min + s.mesh->max));
      half = abs_r * (0.5 * (s.mesh->max - s.mesh->min)) + Eigen::Vector3d::Constant(1e-9);
      return {centre - half, centre + half};
    }
    default: half = Eigen::Vector3d::Constant(s.radius);
  }
  half.array() += 1e-9;
  return {pose.translation() - half, pose.translation() + half};
}

/// The screen of a triangle mesh (every BVH here is a ScreenedBvh), or null.
const fcl::CollisionGeometryd* screen_of(const FclObject* o) {
  if (o->getObjectType() != fcl::OT_BVH) return nullptr;
  return static_cast<const ScreenedBvh*>(o->collisionGeometry().get())->screen.get();
}

/// Whether the boxes bounding two shapes in their own frames (FCL's local AABBs), posed with
/// them, are apart: then so are the shapes. Far cheaper than a support-point search on a mesh's
/// polytope, and tighter than the world-aligned boxes of a rotated link.
bool local_boxes_apart(const FclObject* a, const FclObject* b) {
  const fcl::AABBd& box_a = a->collisionGeometry()->aabb_local;
  const fcl::AABBd& box_b = b->collisionGeometry()->aabb_local;
  const Eigen::Matrix3d& rotation_a = a->getRotation();
  const Eigen::Matrix3d& rotation_b = b->getRotation();
  const Eigen::Vector3d centre_a = a->getTranslation() + rotation_a * box_a.center();
  const Eigen::Vector3d centre_b = b->getTranslation() + rotation_b * box_b.center();
  // FCL takes the second box posed in the first one's frame.
  fcl::Transform3d b_in_a = fcl::Transform3d::Identity();
  b_in_a.linear().noalias() = rotation_a.transpose() * rotation_b;
  b_in_a.translation().noalias() = rotation_a.transpose() * (centre_b - centre_a);
  return fcl::obbDisjoint<double>(b_in_a, 0.5 * (box_a.max_ - box_a.min_), 0.5 * (box_b.max_ - box_b.min_));
}

bool narrow_collide(const FclObject* a, const FclObject* b) {
  if (local_boxes_apart(a, b)) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  const fcl::CollisionGeometryd* screen_a = screen_of(a);
  const fcl::CollisionGeometryd* screen_b = screen_of(b);
  if (screen_a || screen_b) {
    if (fcl::collide(screen_a ? screen_a : a->collisionGeometry().get(), a->getTransform(),
                     screen_b ? screen_b : b->collisionGeometry().get(), b->getTransform(), request, result) == 0)
      return false;
    result.clear();
  }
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
  std::vector<Pose3> posed_tool;                       ///< per robot: world tool pose where it was posed last
  std::vector<Eigen::VectorXd> posed_q;                ///< per robot: the configuration it was posed at last
  std::vector<const FclObject*> scratch_a, scratch_b;  ///< robots_collide's shape lists
};

CollisionWorld::CollisionWorld(double link_padding, MeshGeometry meshes)
    : link_padding_(link_padding), meshes_(meshes), fcl_(std::make_unique<Body>()) {}
CollisionWorld::CollisionWorld(const CollisionWorld& other)
    : link_padding_(other.link_padding_), meshes_(other.meshes_), objects_(other.objects_), robots_(other.robots_) {
  rebuild_fcl();
}
CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) {
    link_padding_ = other.link_padding_;
    meshes_ = other.meshes_;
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
    fcl_->object_geometry.push_back(make_geometry(objects_[i].shape, meshes_));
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
  fcl_->object_geometry.push_back(make_geometry(shape, meshes_));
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

std::shared_ptr<const std::vector<std::pair<int, int>>> self_collision_link_pairs(const RobotModel& model) {
  static std::mutex mutex;
  static std::map<std::uint64_t, std::shared_ptr<const std::vector<std::pair<int, int>>>> cache;
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(model.content_hash()); it != cache.end()) return it->second;
  }
  const auto& shapes = model.shapes();
  const int links = static_cast<int>(model.link_names().size());
  std::vector<std::vector<char>> excluded(links, std::vector<char>(links, 0));
  for (int l = 0; l < links; ++l) excluded[l][l] = 1;
  auto exclude = [&](int a, int b) { excluded[a][b] = excluded[b][a] = 1; };
  for (const auto& [a, b] : model.adjacent_links()) exclude(a, b);
  std::vector<char> has_shape(links, 0);
  for (const LinkShape& ls : shapes) has_shape[ls.link] = 1;
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < links; ++a)
    for (int b = a + 1; b < links; ++b)
      if (has_shape[a] && has_shape[b] && !excluded[a][b]) candidates.emplace_back(a, b);

  std::vector<std::pair<int, int>> checked;
  if (model.srdf_disabled_pairs()) {
    for (const auto& [a, b] : *model.srdf_disabled_pairs()) exclude(a, b);
    for (const auto& [a, b] : candidates)
      if (!excluded[a][b]) checked.emplace_back(a, b);
  } else {
    std::vector<std::unique_ptr<FclObject>> objs;
    for (const LinkShape& ls : shapes) objs.push_back(std::make_unique<FclObject>(make_geometry(ls.shape)));
    std::vector<Pose3> poses;
    auto pose_at = [&](const Eigen::VectorXd& q) {
      model.link_poses(q, poses);
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        objs[k]->setTransform(poses[shapes[k].link] * shapes[k].origin);
        objs[k]->computeAABB();
      }
    };
    std::vector<std::vector<std::size_t>> shapes_of(static_cast<std::size_t>(links));
    for (std::size_t k = 0; k < shapes.size(); ++k) shapes_of[static_cast<std::size_t>(shapes[k].link)].push_back(k);
    auto links_touch = [&](int la, int lb) {
      for (std::size_t i : shapes_of[static_cast<std::size_t>(la)])
        for (std::size_t j : shapes_of[static_cast<std::size_t>(lb)])
          if (objs[i]->getAABB().overlap(objs[j]->getAABB()) && narrow_collide(objs[i].get(), objs[j].get()))
            return true;
      return false;
    };
    constexpr int kSamples = 2000;
    constexpr int kAlwaysFree = kSamples / 20;  // free in fewer samples than this: "always" colliding
    std::vector<int> hits(candidates.size(), 0), free(candidates.size(), 0);
    Eigen::VectorXd lo, hi;
    model.finite_bounds(lo, hi, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    Rng rng(0x5e1fULL);
    Eigen::VectorXd q(model.dof());
    for (int s = 0; s < kSamples; ++s) {
      for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
      pose_at(q);
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (hits[c] > 0 && free[c] >= kAlwaysFree) continue;  // decided: checked
        (links_touch(candidates[c].first, candidates[c].second) ? hits[c] : free[c])++;
      }
    }
    for (std::size_t c = 0; c < candidates.size(); ++c)
      if (hits[c] > 0 && free[c] >= kAlwaysFree) checked.push_back(candidates[c]);
  }
  auto result = std::make_shared<const std::vector<std::pair<int, int>>>(std::move(checked));
  std::lock_guard lock(mutex);
  return cache.emplace(model.content_hash(), result).first->second;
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
  const auto link_pairs = self_collision_link_pairs(*r.model);
  for (const auto& [la, lb] : *link_pairs)
    for (std::size_t a = 0; a < shapes.size(); ++a)
      for (std::size_t b = 0; b < shapes.size(); ++b)
        if (shapes[a].link == la && shapes[b].link == lb) r.self_pairs.emplace_back(a, b);

  robots_.push_back(std::move(r));
  add_fcl_robot(*robots_.back().model);
  return static_cast<int>(robots_.size()) - 1;
}

void CollisionWorld::add_fcl_robot(const RobotModel& model) {
  std::vector<std::unique_ptr<FclObject>> padded, exact;
  for (const LinkShape& ls : model.shapes()) {
    padded.push_back(std::make_unique<FclObject>(make_geometry(ls.shape.inflated(link_padding_), meshes_)));
    exact.push_back(std::make_unique<FclObject>(make_geometry(ls.shape, meshes_)));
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
  FclObject other(make_geometry(shape, meshes_), pose);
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
  FclObject query_obj(make_geometry(shape, meshes_), pose);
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
  SweptVolume volume(meshes_);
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

SweptVolume::SweptVolume(MeshGeometry meshes) : meshes_(meshes) {}
SweptVolume::SweptVolume(const SweptVolume& other) : meshes_(other.meshes_), shapes_(other.shapes_) {}
SweptVolume& SweptVolume::operator=(const SweptVolume& other) {
  if (this != &other) {
    meshes_ = other.meshes_;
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
    auto obj = std::make_unique<FclObject>(make_geometry(shape, meshes_), pose);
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
  FclObject query(make_geometry(shape, meshes_), pose);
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
      if (!object)
        object = std::make_unique<FclObject>(make_geometry(world.object_shape(i), meshes_), world.object_pose(i));
      if (!fcl_shapes[k])
        fcl_shapes[k] = std::make_unique<FclObject>(make_geometry(shapes_[k].first, meshes_), shapes_[k].second);
      if (narrow_collide(object.get(), fcl_shapes[k].get())) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

}  // namespace gtamp
