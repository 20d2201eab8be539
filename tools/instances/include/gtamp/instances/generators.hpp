#pragma once
/// Seeded generators of the Sec. 5.2 benchmark instances (packaging PA, box moving BO) as
/// problem messages, and the checks every generated instance must pass.
#include <cstdint>
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp::instances {

/// Packaging (Fig. 1 left): Kinova Gen2 arms on a table, one start region, three goal boxes.
/// Goal object M1 is a bar (the class that can be handed over); the other goal objects and
/// every other movable object (O1..) are 6 cm cubes.
struct PackagingSpec {
  int goals = 3;   ///< goal objects, 1..6
  int others = 2;  ///< other movable objects (white), 0..40
  int robots = 2;  ///< 2: the layout of examples/packaging.json; 3..8: a ring around a larger table
  std::uint64_t seed = 1;
  /// When set (the robots/ folder, absolute or from the working directory), a layout is
  /// kept only when its predicate table lets every object be picked in some order
  /// (objects_can_be_cleared); otherwise the next layout is drawn.
  std::string robots_dir;
};

/// Box moving (Fig. 1 right, BO8): two mobile bases, rooms A and B joined by a door, two goal
/// boxes in the far corners of room A, six other boxes, no handover points.
struct BoxMovingSpec {
  std::uint64_t seed = 1;
};

/// `urdf_dir` is written in front of the URDF file names: the folder of robots/ as seen from
/// the folder the problem file will be written to (e.g. "../robots"). Throws InputError for
/// counts out of range, std::runtime_error when no layout was found in 2000 attempts.
proto::Problem generate_packaging(const PackagingSpec& spec, const std::string& urdf_dir);
proto::Problem generate_box_moving(const BoxMovingSpec& spec, const std::string& urdf_dir);

/// The named families of the paper: pa5, pa7, pa10 (Table 1: 3 goals, 2/4/7 others, 2 robots),
/// bo8, and t2_r2 .. t2_r6 (Table 2: 5 goals, 13 others, 2..6 robots).
std::vector<std::string> family_names();
/// Generates a named family; throws InputError for an unknown name. `robots_dir` as in
/// PackagingSpec (the check of the predicate table).
proto::Problem generate_family(const std::string& family, std::uint64_t seed, const std::string& urdf_dir,
                               const std::string& robots_dir = "");

/// Whether the movable objects can be taken away one by one, each by a pick (robot, grasp)
/// whose occluders are all gone: no set of objects occludes each other's every pick (a
/// necessary condition for a plan; the geometric pre-check of the generator misses the
/// occlusions of the arm's sweep).
bool objects_can_be_cleared(const Scene& scene, const proto::PredicateTable& table);

/// What is wrong with an instance, one line per problem (empty when valid): movable objects
/// that collide with anything or with a robot at home, robots that collide with each other at
/// home, movable objects outside every region or inside a goal region at the start, goal regions
/// too small for their goal objects (footprints above 40% of the floor area).
std::vector<std::string> check_instance(const Scene& scene);

/// The folder of robots/ relative to the folder of `problem_file` (both made absolute).
std::string relative_urdf_dir(const std::string& robots_dir, const std::string& problem_file);

/// JSON of a message with map entries in key order (Protobuf's own printer uses hash order),
/// so that one seed always gives the same bytes.
std::string deterministic_json(const google::protobuf::Message& message);

/// Writes the problem as JSON (deterministic_json), reads the file back with Scene::load and runs check_instance;
/// throws std::runtime_error listing the problems when it is not valid.
void write_checked(const proto::Problem& problem, const std::string& path);

}  // namespace gtamp::instances
