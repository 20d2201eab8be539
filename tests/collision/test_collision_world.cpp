#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gtamp/collision/collision_world.hpp"
#include "urdf_snippets.hpp"

namespace gtamp {
namespace {

constexpr double kPi = std::numbers::pi;

using test::at;
using test::vec;

std::shared_ptr<const RobotModel> two_link() {
  return RobotModel::from_xml(test::two_link_arm(), "two_link.urdf", "tool");
}

/// Three links of 1.0, 0.8 and 0.8 m (boxes 0.1 thick), all revolute about z.
std::shared_ptr<const RobotModel> three_link() {
  using test::box_link;
  using test::revolute;
  const std::string xml = "<robot name='three'>" + box_link("base") + box_link("l1", "1.0 0.1 0.1", "0.5 0 0") +
                          box_link("l2", "0.8 0.1 0.1", "0.4 0 0") + box_link("l3", "0.8 0.1 0.1", "0.4 0 0") +
                          "<link name='tool'/>" + revolute("j1", "base", "l1", "0 0 0") +
                          revolute("j2", "l1", "l2", "1 0 0") + revolute("j3", "l2", "l3", "0.8 0 0") +
                          test::fixed("tf", "l3", "tool", "0.8 0 0") + "</robot>";
  return RobotModel::from_xml(xml, "three.urdf", "tool");
}

const Shape kCube = Shape::box({0.2, 0.2, 0.2});

// ---- shapes against objects ---------------------------------------------------------------

TEST(CollisionWorld, ShapeCollidesOverlapVersusOneCentimetreGap) {
  CollisionWorld world;
  world.add_object("cube", kCube, at(0, 0, 0), false);
  world.add_object("cyl", Shape::cylinder(0.1, 0.4), at(1, 0, 0), false);
  world.add_object("ball", Shape::sphere(0.1), at(0, 2, 0), false);
  const ObstacleSet all = world.all_objects();
  // Box against box: faces 1 cm apart vs 1 cm overlap.
  EXPECT_FALSE(world.shape_collides(kCube, at(0.21, 0, 0), all));
  EXPECT_TRUE(world.shape_collides(kCube, at(0.19, 0, 0), all));
  EXPECT_FALSE(world.shape_collides(kCube, at(0, 0, -0.21), all));
  EXPECT_TRUE(world.shape_collides(kCube, at(0, 0, -0.19), all));
  // Sphere against cylinder: side and end cap.
  EXPECT_FALSE(world.shape_collides(Shape::sphere(0.05), at(1.16, 0, 0), all));
  EXPECT_TRUE(world.shape_collides(Shape::sphere(0.05), at(1.14, 0, 0), all));
  EXPECT_FALSE(world.shape_collides(Shape::sphere(0.05), at(1, 0, 0.26), all));
  EXPECT_TRUE(world.shape_collides(Shape::sphere(0.05), at(1, 0, 0.24), all));
  // Sphere against sphere.
  EXPECT_FALSE(world.shape_collides(Shape::sphere(0.1), at(0, 2.21, 0), all));
  EXPECT_TRUE(world.shape_collides(Shape::sphere(0.1), at(0, 2.19, 0), all));
  // Cylinder against box, cylinder lying along x (rotated about y).
  const Pose3 lying = make_pose({0.0, 0.0, 0.16}, {0, kPi / 2, 0});
  EXPECT_FALSE(world.shape_collides(Shape::cylinder(0.05, 1.0), lying, all));
  EXPECT_TRUE(world.shape_collides(Shape::cylinder(0.05, 1.0), make_pose({0.0, 0.0, 0.14}, {0, kPi / 2, 0}), all));
  // Inside an obstacle completely.
  EXPECT_TRUE(world.shape_collides(Shape::sphere(0.01), at(0, 0, 0), all));
  // Nothing active: never a collision.
  EXPECT_FALSE(world.shape_collides(kCube, at(0, 0, 0), world.no_objects()));
}

TEST(CollisionWorld, ShapeCollidesThroughRotation) {
  CollisionWorld world;
  world.add_object("cube", kCube, at(2, 0, 0), false);
  const ObstacleSet all = world.all_objects();
  // Axis-aligned 2 cm from the face; yawed 45 deg its edge reaches 0.1414 from its centre.
  EXPECT_FALSE(world.shape_collides(kCube, at(2.22, 0, 0), all));
  EXPECT_TRUE(world.shape_collides(kCube, at(2.22, 0, 0, kPi / 4), all));
  // Rotating the obstacle itself does the same.
  world.set_object_pose(0, at(2, 0, 0, kPi / 4));
  EXPECT_TRUE(world.shape_collides(kCube, at(2.22, 0, 0), all));
  EXPECT_EQ(world.object_pose(0).translation(), Eigen::Vector3d(2, 0, 0));
  world.set_object_pose(0, at(5, 0, 0));
  EXPECT_FALSE(world.shape_collides(kCube, at(2.22, 0, 0, kPi / 4), all));
  EXPECT_TRUE(world.shape_collides(kCube, at(5, 0.1, 0), all));
}

TEST(CollisionWorld, ARotatedRodMissesWhatItsWorldBoxHolds) {
  // A 1 m rod yawed 45 deg: its world-aligned box holds a cube in its corner, the rod does not
  // (the bounding boxes in the shapes' own frames tell them apart before the exact test).
  CollisionWorld world;
  world.add_object("rod", Shape::box({1.0, 0.04, 0.04}), at(0, 0, 0, kPi / 4), false);
  const ObstacleSet all = world.all_objects();
  EXPECT_FALSE(world.shape_collides(Shape::box({0.1, 0.1, 0.1}), at(0.3, -0.3, 0), all));
  EXPECT_TRUE(world.shape_collides(Shape::box({0.1, 0.1, 0.1}), at(0.3, 0.3, 0), all));
  EXPECT_TRUE(world.shape_collides(Shape::sphere(0.03), at(0.34, 0.34, 0.04), all));  // grazes the top edge
  EXPECT_FALSE(world.shape_collides(Shape::sphere(0.03), at(0.34, 0.34, 0.06), all));
}

TEST(CollisionWorld, ObjectBookkeeping) {
  CollisionWorld world;
  EXPECT_EQ(world.add_object("a", kCube, at(0, 0, 0), false), 0);
  EXPECT_EQ(world.add_object("b", Shape::sphere(0.1), at(1, 0, 0), true), 1);
  EXPECT_EQ(world.object_count(), 2);
  EXPECT_EQ(world.object_name(1), "b");
  EXPECT_EQ(world.object_shape(1).kind, Shape::Kind::kSphere);
  EXPECT_TRUE(world.is_movable(1));
  EXPECT_FALSE(world.is_movable(0));
  EXPECT_EQ(world.find_object("b"), 1);
  EXPECT_EQ(world.find_object("zzz"), -1);
}

TEST(CollisionWorld, ObstacleSetFiltering) {
  CollisionWorld world;
  const int table = world.add_object("table", kCube, at(0, 0, 0), false);
  const int cup = world.add_object("cup", kCube, at(1, 0, 0), true);
  const int wall = world.add_object("wall", kCube, at(2, 0, 0), false);
  const ObstacleSet fixed = world.fixed_objects();
  EXPECT_TRUE(fixed.contains(table));
  EXPECT_FALSE(fixed.contains(cup));
  EXPECT_TRUE(fixed.contains(wall));
  EXPECT_FALSE(fixed.contains(-1));
  EXPECT_FALSE(fixed.contains(3));
  // Overlapping only the movable cup: an obstacle among all objects, not among fixed ones.
  EXPECT_TRUE(world.shape_collides(kCube, at(1.1, 0, 0), world.all_objects()));
  EXPECT_FALSE(world.shape_collides(kCube, at(1.1, 0, 0), fixed));
  EXPECT_TRUE(world.shape_collides(kCube, at(0.1, 0, 0), fixed));
  // remove() excludes just that object.
  ObstacleSet without_table = world.all_objects();
  without_table.remove(table);
  EXPECT_FALSE(world.shape_collides(kCube, at(0.1, 0, 0), without_table));
  EXPECT_TRUE(world.shape_collides(kCube, at(1.1, 0, 0), without_table));
  EXPECT_TRUE(world.shape_collides(kCube, at(2.1, 0, 0), without_table));
  // A bar straddling table and cup (x in [0, 1]).
  const Shape bar = Shape::box({1.0, 0.2, 0.2});
  EXPECT_FALSE(world.shape_collides(bar, at(0.5, 0, 0), world.no_objects().add(wall)));
  EXPECT_TRUE(world.shape_collides(bar, at(0.5, 0, 0), world.no_objects().add(cup)));
  EXPECT_TRUE(world.shape_collides(bar, at(0.5, 0, 0), world.no_objects().add(table)));
  EXPECT_TRUE(world.shape_collides(bar, at(0.5, 0, 0), without_table.add(cup)));
  ObstacleSet only_wall = world.no_objects();
  only_wall.add(wall);
  EXPECT_FALSE(world.shape_collides(kCube, at(0.5, 0, 0), only_wall));
  EXPECT_TRUE(world.shape_collides(kCube, at(1.9, 0, 0), only_wall));
}

// ---- robots -------------------------------------------------------------------------------

TEST(CollisionWorld, RobotCollidesWithAnObjectInItsWay) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  EXPECT_EQ(world.find_robot("arm"), robot);
  EXPECT_EQ(world.robot_count(), 1);
  world.add_object("post", Shape::box({0.1, 0.1, 0.1}), at(0.5, 0.5, 0), false);
  const ObstacleSet all = world.all_objects();
  EXPECT_FALSE(world.robot_collides(robot, vec({0.0, 0.0}), all));     // arm along x
  EXPECT_TRUE(world.robot_collides(robot, vec({kPi / 4, 0.0}), all));  // link1 through the post
  EXPECT_FALSE(world.robot_collides(robot, vec({kPi / 4, 0.0}), world.no_objects()));
  EXPECT_FALSE(world.robot_collides(robot, vec({kPi / 2, 0.0}), all));  // arm along y
  // A post that only link2 can reach: elbow at (1, 0), post 0.42 m away at 135 degrees.
  CollisionWorld world2;
  const int robot2 = world2.add_robot("arm", two_link(), Pose3::Identity());
  world2.add_object("post", Shape::box({0.1, 0.1, 0.1}), at(0.7, 0.3, 0), false);
  EXPECT_TRUE(world2.robot_collides(robot2, vec({0.0, 3 * kPi / 4}), world2.all_objects()));
  EXPECT_FALSE(world2.robot_collides(robot2, vec({0.0, kPi / 4}), world2.all_objects()));
  EXPECT_FALSE(world2.robot_collides(robot2, vec({0.0, 0.0}), world2.all_objects()));
}

TEST(CollisionWorld, RobotBasePoseIsApplied) {
  CollisionWorld world;
  const Pose3 base = at(3, 1, 0.5, kPi / 2);
  const int robot = world.add_robot("arm", two_link(), base);
  EXPECT_TRUE(world.robot_base(robot).isApprox(base));
  const Pose3 tool = world.tool_pose(robot, vec({0, 0}));
  EXPECT_LT((tool.translation() - Eigen::Vector3d(3, 2.5, 0.5)).norm(), 1e-12);
  // The arm now points along +y from (3, 1, 0.5).
  world.add_object("post", Shape::box({0.1, 0.1, 0.1}), at(3, 2, 0.5), false);
  EXPECT_TRUE(world.robot_collides(robot, vec({0, 0}), world.all_objects()));
  EXPECT_FALSE(world.robot_collides(robot, vec({kPi / 2, 0}), world.all_objects()));
  const auto shapes = world.robot_shapes(robot, vec({0, 0}));
  ASSERT_EQ(shapes.size(), 3u);
  // link1's box centre is 0.5 along the arm.
  bool found = false;
  for (const auto& [shape, pose] : shapes)
    found = found || (shape.size.x() == 1.0 && (pose.translation() - Eigen::Vector3d(3, 1.5, 0.5)).norm() < 1e-12);
  EXPECT_TRUE(found);
}

TEST(CollisionWorld, MarkObjectsHitFindsExactlyTheOverlappedObjects) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  const Shape small = Shape::box({0.06, 0.06, 0.06});
  const int on_link1 = world.add_object("on_link1", small, at(0.3, 0.0, 0.0), true);
  const int on_link2 = world.add_object("on_link2", small, at(1.3, 0.02, 0.0), true);
  const int aside = world.add_object("aside", small, at(0.7, 0.12, 0.0), true);  // 4 cm beside link1
  const int far = world.add_object("far", small, at(0.0, 1.0, 0.0), false);
  std::vector<char> hit;
  EXPECT_EQ(world.mark_objects_hit(robot, vec({0, 0}), world.all_objects(), std::nullopt, hit), 2);
  ASSERT_EQ(hit.size(), 4u);
  EXPECT_TRUE(hit[on_link1]);
  EXPECT_TRUE(hit[on_link2]);
  EXPECT_FALSE(hit[aside]);
  EXPECT_FALSE(hit[far]);
  // Already marked ones are not counted again.
  EXPECT_EQ(world.mark_objects_hit(robot, vec({0, 0}), world.all_objects(), std::nullopt, hit), 0);
  // Candidates restrict what can be marked.
  std::vector<char> hit2;
  ObstacleSet candidates = world.all_objects();
  candidates.remove(on_link2);
  EXPECT_EQ(world.mark_objects_hit(robot, vec({0, 0}), candidates, std::nullopt, hit2), 1);
  EXPECT_TRUE(hit2[on_link1]);
  EXPECT_FALSE(hit2[on_link2]);
  // Swinging up marks the far one and nothing else new.
  EXPECT_EQ(world.mark_objects_hit(robot, vec({kPi / 2, 0}), world.all_objects(), std::nullopt, hit), 1);
  EXPECT_TRUE(hit[far]);
  EXPECT_FALSE(hit[aside]);
}

TEST(CollisionWorld, CarriedObjectCollidesWhileRobotDoesNot) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  // The held box, currently recorded at the tool; tool at (1.5, 0, 0) for q = 0.
  const int held = world.add_object("held", Shape::box({0.1, 0.1, 0.1}), at(1.55, 0, 0), true);
  const int obstacle = world.add_object("obstacle", Shape::box({0.1, 0.1, 0.1}), at(1.75, 0, 0), false);
  const Carried carried{held, at(0.12, 0, 0)};  // box centre 12 cm beyond the tool: x in [1.57, 1.67]
  const Eigen::VectorXd q = vec({0, 0});
  EXPECT_LT((world.carried_pose(robot, q, carried).translation() - Eigen::Vector3d(1.62, 0, 0)).norm(), 1e-12);
  // The robot alone (link2 ends at 1.5) is clear of the obstacle at [1.70, 1.80] ...
  ObstacleSet obstacles = world.all_objects();
  obstacles.remove(held);
  EXPECT_FALSE(world.robot_collides(robot, q, obstacles));
  EXPECT_FALSE(world.robot_collides(robot, q, obstacles, carried));
  // ... and a carried box 16 cm out reaches it.
  const Carried longer{held, at(0.16, 0, 0)};
  EXPECT_TRUE(world.robot_collides(robot, q, obstacles, longer));
  std::vector<char> hit;
  EXPECT_EQ(world.mark_objects_hit(robot, q, world.all_objects(), longer, hit), 1);
  EXPECT_TRUE(hit[obstacle]);
  EXPECT_FALSE(hit[held]);  // the carried object is never an obstacle
  // The carried object is not an obstacle even where its recorded pose overlaps link2.
  world.set_object_pose(held, at(1.3, 0, 0));
  EXPECT_TRUE(world.robot_collides(robot, q, world.all_objects()));  // not carried: it is in the way
  EXPECT_FALSE(world.robot_collides(robot, q, world.all_objects(), carried));
}

TEST(CollisionWorld, CarriedObjectAgainstTheRobotsOwnLinks) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  const int held = world.add_object("held", Shape::box({0.1, 0.1, 0.1}), Pose3::Identity(), true);
  const Eigen::VectorXd q = vec({0, 0});
  // The tool link is rigid with link2, so link2 and link1 (one joint away) are the links
  // "next to" the tool: the carried object may touch them.
  EXPECT_FALSE(world.robot_self_collides(robot, q, Carried{held, at(-0.1, 0, 0)}));  // in link2
  EXPECT_FALSE(world.robot_self_collides(robot, q, Carried{held, at(-1.2, 0, 0)}));  // in link1
  // Back at the base (1.5 m behind the tool): self-collision.
  EXPECT_TRUE(world.robot_self_collides(robot, q, Carried{held, at(-1.5, 0, 0)}));
  EXPECT_TRUE(world.robot_collides(robot, q, world.no_objects(), Carried{held, at(-1.5, 0, 0)}));
  EXPECT_FALSE(world.robot_self_collides(robot, q));
}

TEST(CollisionWorld, RobotsCollideNearVersusFar) {
  CollisionWorld world;
  const int a = world.add_robot("a", two_link(), Pose3::Identity());
  // b faces a; at q = 0 both arms are stretched towards each other (1.5 m each).
  const int near = world.add_robot("near", two_link(), at(2.9, 0, 0, kPi));
  const int far = world.add_robot("far", two_link(), at(3.2, 0, 0, kPi));
  const Eigen::VectorXd zero = vec({0, 0});
  EXPECT_TRUE(world.robots_collide(a, zero, std::nullopt, near, zero, std::nullopt));
  EXPECT_TRUE(world.robots_collide(near, zero, std::nullopt, a, zero, std::nullopt));
  EXPECT_FALSE(world.robots_collide(a, zero, std::nullopt, far, zero, std::nullopt));
  EXPECT_FALSE(world.robots_collide(a, vec({kPi / 2, 0}), std::nullopt, near, zero, std::nullopt));
  // A carried box bridges the 20 cm gap to the far robot.
  const int box = world.add_object("box", Shape::box({0.3, 0.1, 0.1}), Pose3::Identity(), true);
  EXPECT_TRUE(world.robots_collide(a, zero, Carried{box, at(0.15, 0, 0)}, far, zero, std::nullopt));
  EXPECT_FALSE(world.robots_collide(a, zero, Carried{box, at(0.0, 0.3, 0)}, far, zero, std::nullopt));
}

TEST(CollisionWorld, SelfCollisionOfAFoldedArm) {
  CollisionWorld world;
  const int robot = world.add_robot("three", three_link(), Pose3::Identity());
  EXPECT_FALSE(world.robot_self_collides(robot, vec({0, 0, 0})));
  EXPECT_FALSE(world.robot_collides(robot, vec({0, 0, 0}), world.all_objects()));
  // l2 bends back by 160 deg, l3 bends again so that it crosses l1 (not adjacent to it).
  const Eigen::VectorXd folded = vec({0.0, 2.8, 2.8});
  EXPECT_TRUE(world.robot_self_collides(robot, folded));
  EXPECT_TRUE(world.robot_collides(robot, folded, world.all_objects()));
  // l2 bent back far enough to overlap l1 near the elbow, l3 pointing straight up: adjacent
  // links may overlap.
  const Eigen::VectorXd bent = vec({0.0, 2.6, kPi / 2 - 2.6});
  const auto shapes = world.robot_shapes(robot, bent);  // base, l1, l2, l3
  ASSERT_EQ(shapes.size(), 4u);
  CollisionWorld probe;
  probe.add_object("l1", shapes[1].first, shapes[1].second, false);
  ASSERT_TRUE(probe.shape_collides(shapes[2].first, shapes[2].second, probe.all_objects()));  // they do overlap
  ASSERT_FALSE(probe.shape_collides(shapes[3].first, shapes[3].second, probe.all_objects()));
  EXPECT_FALSE(world.robot_self_collides(robot, bent));
  // Bending l3 only slightly keeps it clear of l1.
  EXPECT_FALSE(world.robot_self_collides(robot, vec({0.0, 2.8, 0.5})));
}

TEST(CollisionWorld, SweepFindsObjectsCrossedByThePath) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  const Shape small = Shape::box({0.05, 0.05, 0.05});
  const int crossed = world.add_object("crossed", small, at(0.8, 0.0, 0.0), true);  // on the arm at q1 = 0
  const int beside = world.add_object("beside", small, at(0.8, 0.6, 0.0), true);    // at 36.9 deg, beyond 0.5 rad
  const int behind = world.add_object("behind", small, at(-1.0, 0.0, 0.0), true);
  std::vector<Eigen::VectorXd> path;
  for (int k = 0; k <= 100; ++k) path.push_back(vec({-0.5 + k * 0.01, 0.0}));
  // Neither end of the path touches the crossed object: only the middle does.
  EXPECT_FALSE(world.robot_collides(robot, path.front(), world.all_objects()));
  EXPECT_FALSE(world.robot_collides(robot, path.back(), world.all_objects()));
  const SweptVolume volume = world.sweep(robot, path, std::nullopt);
  EXPECT_EQ(volume.size(), path.size() * 3);
  const std::vector<int> found = volume.objects_overlapping(world, world.all_objects());
  EXPECT_EQ(found, std::vector<int>{crossed});
  ObstacleSet others = world.all_objects();
  others.remove(crossed);
  EXPECT_TRUE(volume.objects_overlapping(world, others).empty());
  EXPECT_TRUE(volume.overlaps(small, at(1.2, 0.3, 0.0)));    // near the tool at mid path (~14 deg)
  EXPECT_FALSE(volume.overlaps(small, at(1.2, -0.9, 0.0)));  // -37 deg, beyond -0.5 rad
  (void)beside;
  (void)behind;
  // Copies and appends behave like the original.
  SweptVolume copy = volume;
  EXPECT_EQ(copy.objects_overlapping(world, world.all_objects()), std::vector<int>{crossed});
  SweptVolume behind_volume = world.sweep(robot, {vec({kPi, 0.0})}, std::nullopt);
  EXPECT_EQ(behind_volume.objects_overlapping(world, world.all_objects()), std::vector<int>{behind});
  copy.append(behind_volume);
  EXPECT_EQ(copy.objects_overlapping(world, world.all_objects()), (std::vector<int>{crossed, behind}));
  EXPECT_EQ(volume.size(), path.size() * 3);  // the original is untouched
  EXPECT_TRUE(SweptVolume().empty());
  EXPECT_FALSE(SweptVolume().overlaps(small, at(0, 0, 0)));
}

TEST(CollisionWorld, SweepIncludesTheCarriedObject) {
  CollisionWorld world;
  const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
  const int held = world.add_object("held", Shape::box({0.1, 0.1, 0.1}), at(5, 5, 0), true);
  const int target = world.add_object("target", Shape::box({0.05, 0.05, 0.05}), at(1.8, 0, 0), false);
  const std::vector<Eigen::VectorXd> path = {vec({0, 0})};
  EXPECT_TRUE(world.sweep(robot, path, std::nullopt).objects_overlapping(world, world.fixed_objects()).empty());
  const SweptVolume with = world.sweep(robot, path, Carried{held, at(0.25, 0, 0)});
  EXPECT_EQ(with.size(), 4u);
  EXPECT_EQ(with.objects_overlapping(world, world.fixed_objects()), std::vector<int>{target});
}

TEST(CollisionWorld, CopiesHaveIndependentObjectPoses) {
  CollisionWorld original;
  const int robot = original.add_robot("arm", two_link(), Pose3::Identity());
  const int box = original.add_object("box", kCube, at(0.5, 0, 0), true);
  CollisionWorld copy = original;
  copy.set_object_pose(box, at(0, 3, 0));
  EXPECT_EQ(original.object_pose(box).translation(), Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(copy.object_pose(box).translation(), Eigen::Vector3d(0, 3, 0));
  EXPECT_TRUE(original.robot_collides(robot, vec({0, 0}), original.all_objects()));
  EXPECT_FALSE(copy.robot_collides(robot, vec({0, 0}), copy.all_objects()));
  EXPECT_TRUE(copy.robot_collides(robot, vec({kPi / 2, 0}), copy.all_objects()) == false);  // (0, 3) is beyond reach
  EXPECT_TRUE(copy.shape_collides(kCube, at(0, 3.1, 0), copy.all_objects()));
  EXPECT_FALSE(original.shape_collides(kCube, at(0, 3.1, 0), original.all_objects()));
  // Objects added to the copy do not appear in the original.
  copy.add_object("extra", kCube, at(0, 1, 0), false);
  EXPECT_EQ(original.object_count(), 1);
  EXPECT_EQ(copy.object_count(), 2);
  EXPECT_TRUE(copy.robot_collides(robot, vec({kPi / 2, 0}), copy.all_objects()));
  EXPECT_FALSE(original.robot_collides(robot, vec({kPi / 2, 0}), original.all_objects()));
  // Copy assignment likewise.
  CollisionWorld assigned(0.0);
  assigned = original;
  assigned.set_object_pose(box, at(-4, 0, 0));
  EXPECT_EQ(original.object_pose(box).translation(), Eigen::Vector3d(0.5, 0, 0));
  EXPECT_FALSE(assigned.robot_collides(robot, vec({0, 0}), assigned.all_objects()));
  EXPECT_TRUE(original.robot_collides(robot, vec({0, 0}), original.all_objects()));
  // Moves keep working.
  CollisionWorld moved = std::move(assigned);
  EXPECT_EQ(moved.object_pose(box).translation(), Eigen::Vector3d(-4, 0, 0));
  EXPECT_TRUE(moved.shape_collides(kCube, at(-4, 0.1, 0), moved.all_objects()));
}

TEST(CollisionWorld, LinkPaddingInflatesRobotShapes) {
  // link1 spans y in [-0.05, 0.05]; the object's face is 3 mm from it.
  const Pose3 object_pose = at(0.5, 0.05 + 0.003 + 0.05, 0);
  for (const auto& [padding, expected] :
       std::vector<std::pair<double, bool>>{{0.0, false}, {0.002, false}, {0.005, true}, {0.01, true}}) {
    CollisionWorld world(padding);
    const int robot = world.add_robot("arm", two_link(), Pose3::Identity());
    world.add_object("close", Shape::box({0.1, 0.1, 0.1}), object_pose, false);
    EXPECT_EQ(world.robot_collides(robot, vec({0, 0}), world.all_objects()), expected) << "padding " << padding;
    std::vector<char> hit;
    EXPECT_EQ(world.mark_objects_hit(robot, vec({0, 0}), world.all_objects(), std::nullopt, hit), expected ? 1 : 0)
        << "padding " << padding;
    // Padding survives copying.
    CollisionWorld copy = world;
    EXPECT_EQ(copy.robot_collides(robot, vec({0, 0}), copy.all_objects()), expected) << "copy, padding " << padding;
    // Shapes reported for rendering and sweeping are the unpadded ones.
    EXPECT_DOUBLE_EQ(world.robot_shapes(robot, vec({0, 0}))[1].first.size.y(), 0.1);
  }
}

// Regression guard for the per-robot pose cache: a world that answered many queries in a
// row (robots posed once per configuration, alternating robots, repeated configurations,
// carried objects) gives the same answers as a fresh copy that poses everything anew.
TEST(CollisionWorld, PoseCacheGivesTheAnswersOfAFreshWorld) {
  CollisionWorld world(0.01);
  const int a = world.add_robot("a", two_link(), Pose3::Identity());
  const int b = world.add_robot("b", two_link(), at(2.0, 0, 0, kPi));
  const int box = world.add_object("box", Shape::box({0.3, 0.1, 0.1}), at(1.0, 0.6, 0), true);
  world.add_object("wall", Shape::box({0.1, 0.6, 0.5}), at(0.7, 0.0, 0), false);
  EXPECT_TRUE(world.robot_collides(a, vec({0.0, 0.0}), world.all_objects()));  // through the wall
  Rng rng(5);
  std::vector<Eigen::VectorXd> qs{vec({0.0, 0.0}), vec({0.1, -0.3}), vec({0.0, 0.2})};  // these hit
  for (int i = 0; i < 5; ++i) qs.push_back(vec({rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi)}));
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd& qa = qs[rng.index(qs.size())];
    const Eigen::VectorXd& qb = qs[rng.index(qs.size())];
    const std::optional<Carried> held =
        rng.uniform(0, 1) < 0.5 ? std::optional<Carried>{} : std::optional<Carried>{Carried{box, at(0.2, 0, 0)}};
    CollisionWorld fresh = world;
    const bool c1 = world.robot_collides(a, qa, world.all_objects(), held);
    EXPECT_EQ(c1, fresh.robot_collides(a, qa, fresh.all_objects(), held)) << i;
    CollisionWorld fresh2 = world;
    const bool c2 = world.robots_collide(a, qa, held, b, qb, std::nullopt);
    EXPECT_EQ(c2, fresh2.robots_collide(a, qa, held, b, qb, std::nullopt)) << i;
    CollisionWorld fresh3 = world;
    const bool c3 = world.robot_touches(b, qb, Shape::box({0.2, 0.2, 0.2}), at(1.0, 0.2, 0), false);
    EXPECT_EQ(c3, fresh3.robot_touches(b, qb, Shape::box({0.2, 0.2, 0.2}), at(1.0, 0.2, 0), false)) << i;
    hits += c1 + c2 + c3;
  }
  EXPECT_GT(hits, 20);  // the queries are not all trivially free
  EXPECT_LT(hits, 580);
}

}  // namespace
}  // namespace gtamp
