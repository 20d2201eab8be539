#pragma once
/// Plan exporters: CSV samples, ROS-style joint trajectories as JSON, and ABB RAPID modules,
/// each written as one file per robot into a folder (docs/exports.md).
#include <optional>
#include <string>
#include <vector>

#include "gtamp/execution/plan_clock.hpp"
#include "gtamp/problem/scene.hpp"

namespace gtamp::execution {

enum class Format { kCsv, kTrajectoryJson, kRapid };

/// "csv", "trajectory-json", "rapid".
const std::vector<std::string>& format_names();
std::optional<Format> parse_format(const std::string& name);

struct ExportOptions {
  double rate_hz = 100.0;                 ///< csv sampling rate
  std::vector<std::string> rapid_robots;  ///< empty: every robot that looks like an ABB arm
  std::vector<std::string> rapid_tasks;   ///< controller task per RAPID robot; empty: T_ROB1, T_ROB2, ...
};

// ---- csv --------------------------------------------------------------------------------
/// `time,<joints>` and one row per sample i / rate for i = 0 .. floor(duration * rate).
std::string robot_csv(const Scene& scene, const PlanClock& clock, int robot, double rate_hz);
/// `time,robot,event,object`, sorted by time.
std::string events_csv(const Scene& scene, const PlanClock& clock);

// ---- trajectory-json --------------------------------------------------------------------
/// {"joint_names", "points": [{"positions", "velocities", "time_from_start"}], "events"}.
std::string trajectory_json(const Scene& scene, const PlanClock& clock, int robot);

// ---- rapid ------------------------------------------------------------------------------
/// Six revolute joints.
bool is_six_axis_arm(const RobotInstance& robot);
/// The robots to export: `names` when given (InputError when one is unknown or not a
/// six-axis arm), else the six-axis arms whose URDF robot name or file name contains "abb"
/// or "irb" (any case). Empty when none qualifies.
std::vector<int> rapid_robots(const Scene& scene, const std::vector<std::string>& names);
/// A legal RAPID identifier: letters, digits and '_', starting with a letter, <= 32 chars.
std::string rapid_identifier(const std::string& name);
/// One module for `robot`. Exported robot `robots[i]` runs as task `tasks[i]`; `robot` must
/// be one of them. All tasks meet at the step boundaries, and the two arms of a handover
/// between exported robots meet around it; with one task there is no synchronisation.
std::string rapid_module(const Scene& scene, const PlanClock& clock, int robot, const std::vector<int>& robots,
                         const std::vector<std::string>& tasks);

// ---- files ------------------------------------------------------------------------------
/// Writes the files of `format` into `folder` (created when missing) and returns their paths.
/// Throws InputError naming the path when the folder or a file cannot be written, or for
/// rapid when no robot qualifies.
std::vector<std::string> export_plan(const Scene& scene, const PlanClock& clock, Format format,
                                     const std::string& folder, const ExportOptions& options = {});

/// A robot name as a file name: characters other than letters, digits, '.', '-', '_' become '_'.
std::string file_stem(const std::string& name);

}  // namespace gtamp::execution
