#pragma once
/// Top-down SVG of a navigation problem and (optionally) a plan: a title (map, makespan, sum of
/// costs), bounds, obstacles, goals with their services, robots labelled at start and end, the
/// roadmap, collision regions with collision and entry waypoints, trajectories with direction
/// arrows (Okabe-Ito colours, each path offset and dashed its own way), and a legend.
#include <string>

#include "navigation.pb.h"

namespace gtamp::nav {

struct RenderOptions {
  bool roadmap = true;  ///< draw the roadmap's edges and nodes
};

/// `plan` may be null (map only).
std::string render_svg(const proto::NavigationProblem& problem, const proto::NavigationPlan* plan,
                       const RenderOptions& options = {});

}  // namespace gtamp::nav
