// The roof-bolting scenarios of Sec. 6.2 have the predicate structure the paper describes
// (Fig. 8 and Fig. 10): computed from the example files, not asserted by construction.
#include <gtest/gtest.h>

#include "gtamp/manipulation/manipulator.hpp"
#include "gtamp/predicates/predicates.hpp"

namespace {

const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";

struct Table {
  gtamp::Scene scene;
  gtamp::proto::PredicateTable t;
  explicit Table(const std::string& file)
      : scene(gtamp::Scene::load(kExamples + file)), t(gtamp::compute_predicates(scene, gtamp::Deadline::in(300))) {}

  bool picks(const std::string& m, const std::string& r) const {
    for (const auto& p : t.reachable_pick())
      if (p.object() == m && p.robot() == r) return true;
    return false;
  }
  bool places(const std::string& m, const std::string& r) const {
    for (const auto& p : t.reachable_place())
      if (p.object() == m && p.robot() == r) return true;
    return false;
  }
  bool occludes_pick(const std::string& o, const std::string& m, const std::string& r) const {
    for (const auto& p : t.occludes_pick())
      if (p.occluder() == o && p.object() == m && p.robot() == r) return true;
    return false;
  }
  bool occludes_place(const std::string& o, const std::string& m, const std::string& r) const {
    for (const auto& p : t.occludes_goal_place())
      if (p.occluder() == o && p.object() == m && p.robot() == r) return true;
    return false;
  }
  bool occludes_anything_of(const std::string& o, const std::string& m) const {
    for (const auto& p : t.occludes_pick())
      if (p.occluder() == o && p.object() == m) return true;
    for (const auto& p : t.occludes_goal_place())
      if (p.occluder() == o && p.object() == m) return true;
    return false;
  }
  bool handover(const std::string& m, const std::string& from, const std::string& to) const {
    for (const auto& h : t.enable_goal_handover())
      if (h.object() == m && h.pick_robot() == from && h.place_robot() == to) return true;
    return false;
  }
  /// True when `object` overlaps robot `robot` at one of its handover configurations for M1:
  /// the conflict that only grounding (which plans the handover motion) can find.
  bool blocks_handover(const std::string& object, const std::string& robot) const {
    gtamp::CollisionWorld world = scene.make_world(scene.settings().collision_margin);
    const int r = scene.find_robot(robot), o = scene.find_object(object);
    for (const auto& reach : t.handover_reach()) {
      if (reach.robot() != robot || reach.object() != "M1") continue;
      for (const auto& c : reach.configurations()) {
        const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(c.positions().data(), c.positions_size());
        std::vector<char> hit;
        world.mark_objects_hit(r, q, world.all_objects(), std::nullopt, hit);
        if (hit[o]) return true;
      }
    }
    return false;
  }
};

TEST(RoofBolting, Scenario1MatchesFig8) {
  const Table s("roof_bolting_1.json");
  // The bolt needs the handover: only the arm (R1) picks it, only the bolter (R2) places it.
  EXPECT_TRUE(s.picks("M1", "R1"));
  EXPECT_FALSE(s.picks("M1", "R2"));
  EXPECT_TRUE(s.places("M1", "R2"));
  EXPECT_FALSE(s.places("M1", "R1"));
  EXPECT_TRUE(s.handover("M1", "R1", "R2"));
  // M4 blocks the arm's pick of the bolt; M3 blocks the arm's pick of M4.
  EXPECT_TRUE(s.occludes_pick("M4", "M1", "R1"));
  EXPECT_TRUE(s.occludes_pick("M3", "M4", "R1"));
  // M2 is invisible to the predicates of M1, yet stands where the handover takes place.
  EXPECT_FALSE(s.occludes_anything_of("M2", "M1"));
  EXPECT_TRUE(s.blocks_handover("M2", "R2"));
  // The obstacles can be relocated by the arm.
  for (const char* m : {"M2", "M3", "M4"}) {
    EXPECT_TRUE(s.picks(m, "R1")) << m;
    EXPECT_TRUE(s.places(m, "R1")) << m;
  }
}

TEST(RoofBolting, Scenario2MatchesFig10) {
  const Table s("roof_bolting_2.json");
  EXPECT_TRUE(s.picks("M1", "R1"));
  EXPECT_FALSE(s.picks("M1", "R2"));
  EXPECT_TRUE(s.places("M1", "R2"));
  EXPECT_FALSE(s.places("M1", "R1"));
  EXPECT_TRUE(s.handover("M1", "R1", "R2"));
  // M2 blocks the bolter from placing the bolt in the roof.
  EXPECT_TRUE(s.occludes_place("M2", "M1", "R2"));
  // M3 is found only during grounding: it is in the way of the handover.
  EXPECT_FALSE(s.occludes_anything_of("M3", "M1"));
  EXPECT_TRUE(s.blocks_handover("M3", "R2"));
  for (const char* m : {"M2", "M3"}) {
    EXPECT_TRUE(s.picks(m, "R1")) << m;
    EXPECT_TRUE(s.places(m, "R1")) << m;
  }
}

}  // namespace
