// Predicates of Sec. 4.1 on a hand-built planar scene where each one is known to be true or
// false: M1 sits in a cup open towards R1 with M2 in its mouth; the goal region Re1 is a
// cup open towards R1 with M4 in its mouth; M3 is out of R1's reach but near R2; Re2 is
// out of R2's reach; H1 is between the arms, H_far out of reach of both.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "gtamp/predicates/predicates.hpp"

namespace {

const std::string kProblem = std::string(GTAMP_SOURCE_DIR) + "/tests/predicates/data/planar_problem.json";

class PlanarPredicates : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new gtamp::Scene(gtamp::Scene::load(kProblem));
    table_ = new gtamp::proto::PredicateTable(gtamp::compute_predicates(*scene_, gtamp::Deadline::in(120)));
  }
  static void TearDownTestSuite() {
    delete table_;
    delete scene_;
  }
  static int count_pick(const std::string& object, const std::string& robot) {
    int n = 0;
    for (const auto& p : table_->reachable_pick()) n += p.object() == object && p.robot() == robot;
    return n;
  }
  static int count_place(const std::string& object, const std::string& region, const std::string& robot) {
    int n = 0;
    for (const auto& p : table_->reachable_place())
      n += p.object() == object && p.region() == region && p.robot() == robot;
    return n;
  }
  static int count_occludes_pick(const std::string& occluder, const std::string& object, const std::string& robot) {
    int n = 0;
    for (const auto& p : table_->occludes_pick())
      n += p.occluder() == occluder && p.object() == object && p.robot() == robot;
    return n;
  }
  static int count_occludes_place(const std::string& occluder, const std::string& object, const std::string& robot) {
    int n = 0;
    for (const auto& p : table_->occludes_goal_place())
      n += p.occluder() == occluder && p.object() == object && p.robot() == robot;
    return n;
  }
  static int count_handover(const std::string& object, const std::string& from, const std::string& to,
                            const std::string& point) {
    int n = 0;
    for (const auto& h : table_->enable_goal_handover())
      n += h.object() == object && h.pick_robot() == from && h.place_robot() == to && h.handover_point() == point;
    return n;
  }

  static gtamp::Scene* scene_;
  static gtamp::proto::PredicateTable* table_;
};

gtamp::Scene* PlanarPredicates::scene_ = nullptr;
gtamp::proto::PredicateTable* PlanarPredicates::table_ = nullptr;

TEST_F(PlanarPredicates, ReachablePickTrueAndFalse) {
  EXPECT_GT(count_pick("M1", "R1"), 0);
  EXPECT_EQ(count_pick("M1", "R2"), 0);  // the cup's back wall faces R2
  EXPECT_EQ(count_pick("M3", "R1"), 0);  // out of reach
  EXPECT_GT(count_pick("M3", "R2"), 0);
  // Every pick of M1 by R1 enters the cup from its mouth: only grasp "side" (approach +x).
  for (const auto& p : table_->reachable_pick()) {
    if (p.object() == "M1") {
      EXPECT_EQ(p.grasp(), "side");
    }
  }
}

TEST_F(PlanarPredicates, OccludesPickTrueAndFalse) {
  EXPECT_EQ(count_occludes_pick("M2", "M1", "R1"), count_pick("M1", "R1"));  // M2 blocks every pick of M1
  for (const auto& p : table_->occludes_pick()) {
    EXPECT_NE(p.occluder(), p.object());
    EXPECT_NE(p.object(), "M3") << "nothing stands near M3";
  }
  EXPECT_EQ(count_occludes_pick("M4", "M1", "R1"), 0);
}

TEST_F(PlanarPredicates, ReachablePlaceTrueAndFalse) {
  EXPECT_GT(count_place("M1", "Re1", "R1"), 0);
  EXPECT_GT(count_place("M3", "Re2", "R1"), 0);
  EXPECT_EQ(count_place("M3", "Re2", "R2"), 0);  // Re2 is out of R2's reach
  EXPECT_EQ(count_place("M1", "Re1", "R2"), 0);  // the goal cup opens away from R2
}

TEST_F(PlanarPredicates, OccludesGoalPlaceTrueAndFalse) {
  EXPECT_GT(count_occludes_place("M4", "M1", "R1"), 0);  // M4 sits in the goal cup's mouth
  EXPECT_EQ(count_occludes_place("M1", "M3", "R1"), 0);
  // Place occlusions exist only for goal objects.
  for (const auto& p : table_->occludes_goal_place()) EXPECT_TRUE(p.object() == "M1" || p.object() == "M3");
}

TEST_F(PlanarPredicates, EnableGoalHandoverTrueAndFalse) {
  EXPECT_GT(count_handover("M3", "R2", "R1", "H1"), 0);  // R2 picks M3, R1 places it in Re2
  EXPECT_GT(count_handover("M3", "R1", "R2", "H1"), 0);
  EXPECT_EQ(count_handover("M3", "R2", "R1", "H_far"), 0);
  EXPECT_EQ(count_handover("M1", "R1", "R2", "H_far"), 0);
  for (const auto& h : table_->enable_goal_handover()) EXPECT_TRUE(h.object() == "M1" || h.object() == "M3");
}

TEST_F(PlanarPredicates, DeterministicForASeed) {
  auto strip = [](gtamp::proto::PredicateTable t) {
    t.clear_robot_seconds();
    return t;
  };
  const auto again = gtamp::robot_predicates(*scene_, 1, gtamp::Deadline::in(120));
  const auto again2 = gtamp::robot_predicates(*scene_, 1, gtamp::Deadline::in(120));
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(strip(again), strip(again2)));
  // One thread or one per robot: the same table.
  const auto serial = gtamp::compute_predicates(*scene_, gtamp::Deadline::in(120), 1);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(strip(serial), strip(*table_)))
      << gtamp::format_predicates(serial) << "\n---\n"
      << gtamp::format_predicates(*table_);
}

TEST_F(PlanarPredicates, ExpiredDeadlineStopsEarly) {
  const auto t = gtamp::compute_predicates(*scene_, gtamp::Deadline::in(0.0));
  EXPECT_EQ(t.reachable_pick_size(), 0);
}

// Only movable objects can be moved out of the way: fixed ones (the floor under the goal region
// of box moving, which sweeps of the transfers graze) are never occluders.
TEST(FixedObjects, AreNeverOccluders) {
  const auto scene = gtamp::Scene::load(std::string(GTAMP_SOURCE_DIR) + "/examples/box_moving.json");
  const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(120));
  auto movable = [&](const std::string& name) {
    const int o = scene.find_object(name);
    return o >= 0 && scene.objects()[o].movable;
  };
  EXPECT_GT(table.occludes_pick_size() + table.occludes_goal_place_size(), 0);
  for (const auto& p : table.occludes_pick()) EXPECT_TRUE(movable(p.occluder())) << p.ShortDebugString();
  for (const auto& p : table.occludes_goal_place()) EXPECT_TRUE(movable(p.occluder())) << p.ShortDebugString();
  EXPECT_EQ(gtamp::format_predicates(table).find("(floor,"), std::string::npos);
}

}  // namespace
