#pragma once
/// Reachability and occlusion predicates of Sec. 4.1: for every robot, object and grasp,
/// first a trajectory that avoids every object, else one that avoids only fixed objects,
/// with the occluders read from the chosen trajectory's swept volume.
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/core/deadline.hpp"
#include "gtamp/problem/scene.hpp"

namespace gtamp {

/// The predicates of one robot (REACHABLEPICK, REACHABLEPLACE, OCCLUDESPICK,
/// OCCLUDESGOALPLACE, and its half of ENABLEGOALHANDOVER as HandoverReach). Deterministic
/// for the scene's seed. Stops early (with what it has) when the deadline expires.
proto::PredicateTable robot_predicates(const Scene& scene, int robot, const Deadline& deadline);

/// Merges per-robot tables and pairs their HandoverReach entries into EnableGoalHandover:
/// both robots hold the object at the handover point and do not collide with each other.
proto::PredicateTable merge_predicates(const Scene& scene, const std::vector<proto::PredicateTable>& per_robot);

/// All predicates, one thread per robot (at most `threads` at once; 0 = one per robot).
proto::PredicateTable compute_predicates(const Scene& scene, const Deadline& deadline, int threads = 0);

/// One line per true predicate instance, e.g. "OCCLUDESPICK(M4, M1, top, R1)".
std::string format_predicates(const proto::PredicateTable& table);

}  // namespace gtamp
