// Meshes in the collision world: convex hulls and triangles, padding, and the computed
// self-collision pairs of a vendor arm.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "gtamp/collision/collision_world.hpp"
#include "gtamp/kinematics/resources.hpp"

namespace gtamp {
namespace {

const std::string kRepo = GTAMP_SOURCE_DIR;
const std::string kAbb = kRepo + "/robots/vendor/abb_irb1600_support";

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// An L-shaped prism (non-convex): the square [0,1]^2 minus [0.5,1]^2, 1 m tall.
std::shared_ptr<const Mesh> l_prism() {
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};
  std::vector<Eigen::Vector3d> v;
  for (double z : {0.0, 1.0})
    for (const auto& p : outline) v.emplace_back(p.x(), p.y(), z);
  std::vector<std::array<int, 3>> t;
  const int n = static_cast<int>(outline.size());
  for (int i = 0; i < n; ++i) {  // sides
    const int j = (i + 1) % n;
    t.push_back({i, j, n + j});
    t.push_back({i, n + j, n + i});
  }
  // Bottom (outward -z) and top (+z) as fans from the corner (0,0) / (0,1) halves.
  for (const auto& tri : std::vector<std::array<int, 3>>{{0, 3, 1}, {1, 3, 2}, {0, 5, 3}, {3, 5, 4}}) {
    t.push_back({tri[0], tri[1], tri[2]});
    t.push_back({n + tri[0], n + tri[2], n + tri[1]});
  }
  return Mesh::from_triangles(v, t, "l_prism");
}

TEST(MeshCollision, HullCoversTheNotchTrianglesDoNot) {
  const Shape probe = Shape::box({0.1, 0.1, 0.1});
  const Pose3 in_notch = make_pose({0.65, 0.65, 0.5}, {0, 0, 0});  // inside the hull, outside the L
  const Pose3 inside = make_pose({0.25, 0.25, 0.5}, {0, 0, 0});
  const Pose3 far = make_pose({3, 3, 3}, {0, 0, 0});
  for (MeshGeometry mode : {MeshGeometry::kConvexHull, MeshGeometry::kTriangles}) {
    CollisionWorld world(0.0, mode);
    world.add_object("l", Shape::from_mesh(l_prism()), Pose3::Identity(), false);
    const ObstacleSet all = world.all_objects();
    EXPECT_EQ(world.shape_collides(probe, in_notch, all), mode == MeshGeometry::kConvexHull);
    EXPECT_FALSE(world.shape_collides(probe, far, all));
    // A probe crossing the L's surface collides either way.
    EXPECT_TRUE(world.shape_collides(Shape::box({0.2, 0.2, 0.2}), make_pose({1.0, 0.25, 0.5}, {0, 0, 0}), all));
    if (mode == MeshGeometry::kConvexHull) {
      EXPECT_TRUE(world.shape_collides(probe, inside, all));  // the hull is solid
    }
  }
}

TEST(MeshCollision, PaddedMeshLinksCollideWithinTheMargin) {
  const std::string urdf =
      "<robot name='m'><link name='base_link'><collision><geometry><mesh filename='l.obj'/>"
      "</geometry></collision></link><link name='tool0'/><joint name='t' type='fixed'>"
      "<parent link='base_link'/><child link='tool0'/></joint></robot>";
  std::ostringstream obj;
  const auto l = l_prism();
  for (const auto& v : l->vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : l->triangles) obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  const std::string data = obj.str();
  RobotSpec spec;
  spec.urdf = {urdf, "m.urdf", [&](const std::string&) { return data; }};
  spec.tip_link = "tool0";
  const auto model = RobotModel::build(spec);
  const Shape probe = Shape::sphere(0.01);
  const Pose3 near = make_pose({1.05, 0.25, 0.5}, {0, 0, 0});  // 4 cm off the face x = 1
  for (MeshGeometry mode : {MeshGeometry::kConvexHull, MeshGeometry::kTriangles}) {
    CollisionWorld exact(0.0, mode), padded(0.05, mode);
    exact.add_robot("r", model, Pose3::Identity());
    padded.add_robot("r", model, Pose3::Identity());
    const Eigen::VectorXd q(0);
    EXPECT_FALSE(exact.robot_touches(0, q, probe, near, false)) << static_cast<int>(mode);
    EXPECT_TRUE(padded.robot_touches(0, q, probe, near, false)) << static_cast<int>(mode);
  }
}

TEST(MeshCollision, DistanceAndSweepsWorkOnMeshes) {
  CollisionWorld world(0.0);
  world.add_object("l", Shape::from_mesh(l_prism()), Pose3::Identity(), false);
  SweptVolume volume;
  volume.add(Shape::from_mesh(l_prism()), make_pose({0, 0, 2}, {0, 0, 0}));
  EXPECT_TRUE(volume.overlaps(Shape::sphere(0.1), make_pose({0.2, 0.2, 2.5}, {0, 0, 0})));
  EXPECT_FALSE(volume.overlaps(Shape::sphere(0.1), make_pose({0.2, 0.2, 0.5}, {0, 0, 0})));
  const auto hit = volume.objects_overlapping(world, world.all_objects());
  EXPECT_TRUE(hit.empty());  // 1 m apart in z
}

TEST(MeshCollision, VendorArmSelfCollisionPairsAreComputedNotListed) {
  RobotSpec spec;
  const std::string path = kAbb + "/urdf/irb1600_6_12.urdf";
  spec.urdf = {read(path), path, file_reader(kAbb + "/urdf", {kRepo + "/robots/vendor"})};
  const auto model = RobotModel::build(spec);
  const auto pairs = self_collision_link_pairs(*model);
  auto name = [&](int l) { return model->link_names()[l]; };
  std::set<std::pair<std::string, std::string>> checked;
  for (const auto& [a, b] : *pairs) checked.insert(std::minmax(name(a), name(b)));
  // Adjacent links are never checked.
  for (const auto& [a, b] : model->adjacent_links()) EXPECT_FALSE(checked.count(std::minmax(name(a), name(b))));
  // The wrist can reach the turret and the base: those pairs are checked (the vendor's SRDF
  // checks them too).
  EXPECT_TRUE(checked.count({"link_1", "link_5"}) || checked.count({"link_1", "link_6"}));
  EXPECT_TRUE(checked.count({"base_link", "link_6"}) || checked.count({"base_link", "link_5"}));
  // Every pair the vendor's SRDF disables as never colliding stays unchecked here as well,
  // except where our hulls (larger than the meshes) do meet.
  std::size_t agree = 0;
  for (const auto& p : std::vector<std::pair<std::string, std::string>>{{"base_link", "link_2"},
                                                                        {"link_2", "link_4"},
                                                                        {"link_2", "link_5"},
                                                                        {"link_2", "link_6"},
                                                                        {"link_3", "link_5"},
                                                                        {"link_3", "link_6"}})
    agree += !checked.count(p);
  EXPECT_GE(agree, 4u) << "computed pairs disagree with the vendor's SRDF";
  EXPECT_EQ(self_collision_link_pairs(*model), pairs);  // cached by content

  // With the SRDF, its pairs decide.
  spec.srdf_xml = read(kAbb + "/moveit_config/abb_irb1600_6_12.srdf");
  const auto with_srdf = RobotModel::build(spec);
  std::set<std::pair<std::string, std::string>> srdf_checked;
  for (const auto& [a, b] : *self_collision_link_pairs(*with_srdf)) srdf_checked.insert(std::minmax(name(a), name(b)));
  // 7 links with meshes: 21 pairs, of which the SRDF disables 12 (6 adjacent, 6 never).
  EXPECT_EQ(srdf_checked.size(), 9u);
}

TEST(MeshCollision, VendorArmAtHomeIsFreeAndHitsABoxThroughItsUpperArm) {
  RobotSpec spec;
  const std::string path = kAbb + "/urdf/irb1600_8_145.urdf";
  spec.urdf = {read(path), path, file_reader(kAbb + "/urdf", {kRepo + "/robots/vendor"})};
  const auto model = RobotModel::build(spec);
  for (MeshGeometry mode : {MeshGeometry::kConvexHull, MeshGeometry::kTriangles}) {
    CollisionWorld world(0.0, mode);
    world.add_robot("r", model, Pose3::Identity());
    Eigen::VectorXd home(6);
    home << 0, 0, 0, 0, 1.5708, 0;
    EXPECT_FALSE(world.robot_self_collides(0, home));
    EXPECT_FALSE(world.robot_collides(0, home, world.all_objects()));
    // A bar through the upper arm (it crosses the mesh surface: triangles see only surfaces).
    world.add_object("bar", Shape::box({0.05, 0.3, 0.05}), make_pose({0.15, 0, 0.85}, {0, 0, 0}), false);
    EXPECT_TRUE(world.robot_collides(0, home, world.all_objects()));
    world.set_object_pose(world.find_object("bar"), make_pose({0.15, 0, 2.5}, {0, 0, 0}));  // above the arm
    EXPECT_FALSE(world.robot_collides(0, home, world.all_objects()));
  }
}

}  // namespace
}  // namespace gtamp
