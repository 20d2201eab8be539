// The Sec. 5.2 instance generators: deterministic by seed, valid, with the family's counts,
// and cluttered enough that the predicate table holds occlusions.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "gtamp/core/error.hpp"
#include "gtamp/instances/generators.hpp"
#include "gtamp/predicates/predicates.hpp"

namespace {

namespace gi = gtamp::instances;
const std::string kRobots = std::string(GTAMP_SOURCE_DIR) + "/robots";

std::string temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("gtamp_gen_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

gtamp::Scene scene_of(const gtamp::proto::Problem& p) {
  return gtamp::Scene::from_proto(p, "generated", GTAMP_SOURCE_DIR "/examples");
}

TEST(Generators, SameSeedGivesTheSameFile) {
  for (const auto& f : gi::family_names())
    EXPECT_EQ(gi::deterministic_json(gi::generate_family(f, 7, "../robots")),
              gi::deterministic_json(gi::generate_family(f, 7, "../robots")))
        << f;
  // And the files written are byte for byte the same.
  const std::string dir = temp_dir();
  const std::string urdf = gi::relative_urdf_dir(kRobots, dir + "/a.json");
  gi::write_checked(gi::generate_family("t2_r3", 4, urdf), dir + "/a.json");
  gi::write_checked(gi::generate_family("t2_r3", 4, urdf), dir + "/b.json");
  std::ifstream a(dir + "/a.json"), b(dir + "/b.json");
  const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, tb);
  std::filesystem::remove_all(dir);
}

TEST(Generators, DifferentSeedsGiveDifferentInstances) {
  for (const auto& f : gi::family_names()) {
    auto a = gi::generate_family(f, 1, "../robots"), b = gi::generate_family(f, 2, "../robots");
    a.mutable_settings()->clear_seed(), b.mutable_settings()->clear_seed();
    a.clear_name(), b.clear_name();
    EXPECT_NE(gtamp::to_json(a), gtamp::to_json(b)) << f;
  }
}

TEST(Generators, CountsMatchTheFamily) {
  struct Want {
    const char* family;
    int robots, movable, goals, regions;
  };
  for (const Want& w :
       {Want{"pa5", 2, 5, 3, 4}, Want{"pa7", 2, 7, 3, 4}, Want{"pa10", 2, 10, 3, 4}, Want{"bo8", 2, 8, 2, 2},
        Want{"t2_r2", 2, 18, 5, 4}, Want{"t2_r4", 4, 18, 5, 4}, Want{"t2_r6", 6, 18, 5, 4}}) {
    const auto p = gi::generate_family(w.family, 3, "../robots");
    EXPECT_EQ(p.robots_size(), w.robots) << w.family;
    EXPECT_EQ(p.movable_objects_size(), w.movable) << w.family;
    EXPECT_EQ(p.goal_size(), w.goals) << w.family;
    EXPECT_EQ(p.regions_size(), w.regions) << w.family;
    const bool bo = std::string(w.family) == "bo8";
    EXPECT_EQ(p.handover_points_size(), bo ? 0 : (w.robots == 2 ? 1 : w.robots)) << w.family;
    EXPECT_EQ(p.settings().motion_mode(), bo ? gtamp::proto::TRAJECTORIES : gtamp::proto::CONFIGURATIONS);
  }
}

TEST(Generators, EveryFamilyIsValidForManySeeds) {
  const std::string dir = temp_dir();
  for (const auto& f : gi::family_names())
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const std::string file = dir + "/" + f + "_" + std::to_string(seed) + ".json";
      // write_checked reads the file back with Scene::load (URDFs relative to the file) and
      // runs check_instance.
      EXPECT_NO_THROW(gi::write_checked(gi::generate_family(f, seed, gi::relative_urdf_dir(kRobots, file)), file))
          << f << " seed " << seed;
      const auto scene = gtamp::Scene::load(file);
      // White objects start in a region, so the planner can relocate them within it.
      for (int o : scene.movable_objects())
        EXPECT_GE(scene.initial_region(o), 0) << f << " " << scene.objects()[o].name;
    }
  std::filesystem::remove_all(dir);
}

TEST(Generators, CheckInstanceFindsBrokenInstances) {
  auto p = gi::generate_family("pa7", 1, "../robots");
  ASSERT_TRUE(gi::check_instance(scene_of(p)).empty());
  // O1 onto M1: a collision.
  auto collide = p;
  *collide.mutable_movable_objects(3)->mutable_pose() = p.movable_objects(0).pose();
  EXPECT_FALSE(gi::check_instance(scene_of(collide)).empty());
  // M2 into its goal box at the start.
  auto in_goal = p;
  auto* pose = in_goal.mutable_movable_objects(1)->mutable_pose();
  pose->set_xyz(0, p.regions(2).pose().xyz(0)), pose->set_xyz(1, p.regions(2).pose().xyz(1));
  EXPECT_FALSE(gi::check_instance(scene_of(in_goal)).empty());
  // A goal box too small for its object.
  auto small = p;
  small.mutable_regions(1)->set_size(0, 0.07), small.mutable_regions(1)->set_size(1, 0.07);
  EXPECT_FALSE(gi::check_instance(scene_of(small)).empty());
}

TEST(Generators, BadRequestsAreInputErrors) {
  EXPECT_THROW(gi::generate_family("pa99", 1, "../robots"), gtamp::InputError);
  gi::PackagingSpec spec;
  spec.robots = 9;
  EXPECT_THROW(gi::generate_packaging(spec, "../robots"), gtamp::InputError);
  spec.robots = 2, spec.others = -1;
  EXPECT_THROW(gi::generate_packaging(spec, "../robots"), gtamp::InputError);
  spec.others = 41;
  EXPECT_THROW(gi::generate_packaging(spec, "../robots"), gtamp::InputError);
  spec.others = 37;  // within the limits, but more than the 2-arm start region holds
  EXPECT_THROW(gi::generate_packaging(spec, "../robots"), gtamp::InputError);
}

// The scaling runs go to 8 arms and 40 movable objects (the start region grows past 20
// other objects): those instances are valid too.
TEST(Generators, EightArmsAndFortyObjectsAreValid) {
  for (const int robots : {7, 8})
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      gi::PackagingSpec spec;
      spec.robots = robots, spec.goals = 3, spec.others = 37, spec.seed = seed;
      const auto p = gi::generate_packaging(spec, "../robots");
      EXPECT_EQ(p.robots_size(), robots);
      EXPECT_EQ(p.movable_objects_size(), 40);
      EXPECT_TRUE(gi::check_instance(scene_of(p)).empty()) << robots << " arms, seed " << seed;
    }
}

// The acceptance test of a layout: objects that occlude each other's every pick (here M2, O1
// and O2 in a ring, each the only occluder of the next one's pick) can never be cleared; a chain can.
TEST(Generators, ObjectsCanBeClearedOnlyWithoutAnOcclusionCycle) {
  const auto scene = scene_of(gi::generate_family("pa5", 1, "../robots"));
  gtamp::proto::PredicateTable table;
  for (int o : scene.movable_objects()) {
    auto* p = table.add_reachable_pick();
    p->set_object(scene.objects()[o].name), p->set_robot("R1"), p->set_grasp("top");
  }
  auto occlude = [&](const std::string& occluder, const std::string& object) {
    auto* occ = table.add_occludes_pick();
    occ->set_occluder(occluder), occ->set_object(object), occ->set_robot("R1"), occ->set_grasp("top");
  };
  occlude("O1", "M2");
  occlude("O2", "O1");
  EXPECT_TRUE(gi::objects_can_be_cleared(scene, table));  // O2, then O1, then M2
  occlude("M2", "O2");
  EXPECT_FALSE(gi::objects_can_be_cleared(scene, table));  // M2 -> O2 -> O1 -> M2
  // A second, free grasp breaks the cycle.
  auto* free_pick = table.add_reachable_pick();
  free_pick->set_object("O2"), free_pick->set_robot("R2"), free_pick->set_grasp("top");
  EXPECT_TRUE(gi::objects_can_be_cleared(scene, table));
}

// Generated with the check (as `gtamp generate` and `gtamp bench` do), the Table 2 set can be
// cleared; the 4-object occlusion cycle of an earlier t2_r2 layout is not drawn again.
TEST(Generators, CheckedFamiliesCanBeCleared) {
  for (const char* f : {"pa10", "t2_r2"}) {
    const auto scene = scene_of(gi::generate_family(f, 1, "../robots", kRobots));
    EXPECT_TRUE(gi::objects_can_be_cleared(scene, gtamp::compute_predicates(scene, gtamp::Deadline::in(120)))) << f;
  }
}

// The clutter must really block: occlusions in the predicate table of a generated PA5 and
// PA10 (a few seconds each).
TEST(Generators, PackagingInstancesHaveOcclusions) {
  for (const char* f : {"pa5", "pa10"}) {
    const auto scene = scene_of(gi::generate_family(f, 1, "../robots"));
    const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(120));
    EXPECT_GE(table.occludes_pick_size() + table.occludes_goal_place_size(), 1) << f;
    // Some goal object has every pick occluded: a blocker must move (a blocker on one face
    // only leaves the other finger axis free, and the plans moved no blocker).
    bool blocked = false;
    for (const auto& [o, r] : scene.goal()) {
      const std::string& name = scene.objects()[o].name;
      bool any_pick = false, all_occluded = true;
      for (const auto& rp : table.reachable_pick()) {
        if (rp.object() != name) continue;
        any_pick = true;
        bool occluded = false;
        for (const auto& op : table.occludes_pick())
          occluded = occluded || (op.object() == name && op.grasp() == rp.grasp() && op.robot() == rp.robot());
        all_occluded = all_occluded && occluded;
      }
      blocked = blocked || (any_pick && all_occluded);
    }
    EXPECT_TRUE(blocked) << f;
    // The goal objects can be picked by some robot.
    for (const auto& [o, r] : scene.goal()) {
      bool pick = false;
      for (const auto& rp : table.reachable_pick()) pick = pick || rp.object() == scene.objects()[o].name;
      EXPECT_TRUE(pick) << f << " " << scene.objects()[o].name;
    }
  }
}

}  // namespace
