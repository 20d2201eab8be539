#pragma once
/// Top-down SVG of a navigation problem and (optionally) a plan: bounds, obstacles, goals,
/// robots, the roadmap, collision regions with collision and entry waypoints, trajectories.
#include <string>

#include "navigation.pb.h"

namespace gtamp::nav {

/// `plan` may be null (map only).
std::string render_svg(const proto::NavigationProblem& problem, const proto::NavigationPlan* plan);

}  // namespace gtamp::nav
