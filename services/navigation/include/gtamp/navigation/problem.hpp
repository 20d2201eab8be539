#pragma once
/// CBTAMP navigation problems: the authors' map YAML (read as is) and the project's JSON
/// (Protobuf JSON mapping of gtamp.proto.NavigationProblem).
#include <cstdint>
#include <string>
#include <vector>

#include "navigation.pb.h"

namespace gtamp::nav {

/// What reading a map found besides the problem: `warnings` for what the map has that is odd
/// but read the way the authors' loader reads it (extra costs, polygon corners out of order, an
/// empty obstacle list, unknown keys with the nearest known one, ...), each naming the file, the
/// key and its line; `drawn` says what a `random:` block drew (empty without one).
struct MapReport {
  std::vector<std::string> warnings;
  std::string drawn;
};

/// Parses map YAML text. Maps with a top-level `random:` block draw robot starts, goals and
/// (when not given) obstacles from `seed`, so the same seed gives the same scene.
/// Throws InputError naming `source`, the key and its line when the text does not parse or a
/// key is missing or malformed. Warnings go to `report`, or to the log when it is null.
proto::NavigationProblem parse_map_yaml(const std::string& text, const std::string& source, std::uint64_t seed,
                                        MapReport* report = nullptr);
/// Reads a map YAML file (see parse_map_yaml).
proto::NavigationProblem load_map_yaml(const std::string& path, std::uint64_t seed, MapReport* report = nullptr);
/// Reads `.yaml`/`.yml` as a map, anything else as NavigationProblem JSON; checks the result.
proto::NavigationProblem load_navigation_problem(const std::string& path, std::uint64_t seed,
                                                 MapReport* report = nullptr);
/// Throws InputError (naming `source` and the field) when the problem is inconsistent:
/// no robots, radius <= 0, services and costs of different lengths, a goal service no robot
/// offers, a degenerate polygon, empty bounds, a start inside an obstacle, two robots whose
/// start discs overlap.
void check_problem(const proto::NavigationProblem& problem, const std::string& source);

/// A robot's speed in m/s (1 when the problem gives none).
double robot_speed(const proto::NavRobot& robot);
/// The robot's duration for `service` in s, or a negative number when it does not offer it.
double service_cost(const proto::NavRobot& robot, const std::string& service);

}  // namespace gtamp::nav
