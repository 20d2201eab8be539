#include "gtamp/service/codec.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gtamp/core/error.hpp"
#include "gtamp/service/submission_check.hpp"

namespace gtamp::service {

proto::SkeletonMsg skeleton_to_proto(const Skeleton& s) {
  proto::SkeletonMsg m;
  for (const auto& step : s.steps) m.add_steps()->mutable_actions()->Add(step.begin(), step.end());
  return m;
}

Skeleton skeleton_from_proto(const proto::SkeletonMsg& m, const Cmtg& graph) {
  Skeleton s;
  for (const auto& step : m.steps()) {
    auto& out = s.steps.emplace_back(step.actions().begin(), step.actions().end());
    for (int a : out)
      if (a < 0 || a >= static_cast<int>(graph.actions.size()))
        throw InputError("skeleton", "actions", "action " + std::to_string(a) + " is not in the CMTG");
  }
  return s;
}

namespace {

int lookup(int index, const std::string& kind, const std::string& name) {
  if (index < 0) throw InputError("plan", kind, "unknown " + kind + " '" + name + "'");
  return index;
}

/// A waypoint the planner could have written: finite, times not going back, and every
/// coordinate near the robot's search bounds (a whole turn of slack for joints that wrap).
/// Anything else would make sweeping the path take unbounded time.
void check_waypoint(const RobotInstance& robot, const proto::Waypoint& wp, double previous_time) {
  constexpr double kSlack = 2.0 * 3.14159265358979323846;
  if (!std::isfinite(wp.time()) || wp.time() < previous_time - 1e-9 || wp.time() > 1e6)
    throw InputError("plan", "waypoints.time",
                     "times must be finite and non-decreasing, got " + std::to_string(wp.time()));
  for (int j = 0; j < wp.positions_size(); ++j) {
    const double q = wp.positions(j);
    if (!std::isfinite(q) || q < robot.lower[j] - kSlack || q > robot.upper[j] + kSlack)
      throw InputError("plan", "waypoints.positions",
                       "coordinate " + std::to_string(j) + " of robot '" + robot.name + "' is " + std::to_string(q) +
                           ", outside its bounds");
  }
  for (double v : wp.velocities())
    if (!std::isfinite(v)) throw InputError("plan", "waypoints.velocities", "velocities must be finite");
}

/// Index of the first waypoint at or after time t.
std::size_t at_time(const TimedPath& p, double t) {
  std::size_t k = 0;
  while (k + 1 < p.times.size() && p.times[k] < t - 1e-9) ++k;
  return k;
}

JointPath slice(const TimedPath& p, std::size_t from, std::size_t to) {
  return JointPath(p.configs.begin() + static_cast<long>(from), p.configs.begin() + static_cast<long>(to) + 1);
}

}  // namespace

GroundedSequence sequence_from_plan(const Scene& scene, const proto::Plan& plan, Manipulator* m) {
  GroundedSequence seq;
  for (const auto& ps : plan.steps()) {
    GroundedStep step;
    step.motions.resize(scene.robots().size());
    for (const auto& motion : ps.motions()) {
      const int r = lookup(scene.find_robot(motion.robot()), "robot", motion.robot());
      TimedPath& path = step.motions[static_cast<std::size_t>(r)];
      const RobotInstance& robot = scene.robots()[static_cast<std::size_t>(r)];
      for (const auto& wp : motion.trajectory().waypoints()) {
        if (wp.positions_size() != robot.model->dof())
          throw InputError("plan", "waypoints", "wrong number of coordinates for robot '" + motion.robot() + "'");
        check_waypoint(robot, wp, path.times.empty() ? 0.0 : path.times.back());
        path.times.push_back(wp.time());
        path.configs.emplace_back(Eigen::Map<const Eigen::VectorXd>(wp.positions().data(), wp.positions_size()));
        if (wp.velocities_size() == wp.positions_size())
          path.velocities.emplace_back(Eigen::Map<const Eigen::VectorXd>(wp.velocities().data(), wp.velocities_size()));
      }
    }
    for (auto& path : step.motions)  // velocities for every waypoint or none
      if (path.velocities.size() != path.configs.size()) path.velocities.clear();
    std::vector<bool> swept(scene.robots().size(), false);
    for (const auto& pa : ps.actions()) {
      GroundedAction a;
      a.object = lookup(scene.find_object(pa.object()), "object", pa.object());
      a.region = lookup(scene.find_region(pa.region()), "region", pa.region());
      a.pick_robot = lookup(scene.find_robot(pa.pick_robot()), "robot", pa.pick_robot());
      a.place_robot = lookup(scene.find_robot(pa.place_robot()), "robot", pa.place_robot());
      a.pick_grasp = pa.pick_grasp();
      a.place_grasp = pa.place_grasp();
      a.handover_point = pa.handover_point().empty() ? -1 : scene.find_handover(pa.handover_point());
      a.place_pose = pose_from_proto(pa.place_pose(), "plan", "place_pose");
      a.t_pick = pa.pick_time();
      a.t_handover = a.pick_robot != a.place_robot ? pa.handover_time() : pa.place_time();
      a.t_place = pa.place_time();
      if (!std::isfinite(a.t_pick) || !std::isfinite(a.t_handover) || !std::isfinite(a.t_place) ||
          a.t_pick > a.t_handover || a.t_handover > a.t_place)
        throw InputError(
            "plan", "actions",
            "the pick, handover and place times of '" + pa.object() + "' must be finite and in that order");
      const GraspInfo* g_pick = scene.find_grasp(a.pick_robot, a.object, a.pick_grasp);
      const GraspInfo* g_place = scene.find_grasp(a.place_robot, a.object, a.place_grasp);
      if (!g_pick || !g_place) throw InputError("plan", "grasp", "unknown grasp of '" + pa.object() + "'");
      // Carried segments: pick robot from the pick to the handover (or place), place robot
      // from the handover to the place.
      auto sweep_robot = [&](int robot, double t_from, double t_to, const GraspInfo& grasp) {
        const TimedPath& p = step.motions[static_cast<std::size_t>(robot)];
        if (p.times.empty() || !m) return;
        const std::size_t i0 = at_time(p, t_from), i1 = at_time(p, t_to);
        if (i0 > 0) step.volume.append(m->sweep(robot, slice(p, 0, i0), std::nullopt));
        step.volume.append(m->sweep(robot, slice(p, i0, i1), Manipulator::carried(a.object, grasp)));
        if (i1 + 1 < p.times.size())
          step.volume.append(m->sweep(robot, slice(p, i1, p.times.size() - 1), std::nullopt));
        swept[static_cast<std::size_t>(robot)] = true;
      };
      sweep_robot(a.pick_robot, a.t_pick, a.t_handover, *g_pick);
      if (a.place_robot != a.pick_robot) sweep_robot(a.place_robot, a.t_handover, a.t_place, *g_place);
      if (m) step.volume.add(scene.objects()[static_cast<std::size_t>(a.object)].shape, a.place_pose);
      step.actions.push_back(a);
    }
    for (std::size_t r = 0; r < scene.robots().size(); ++r)
      if (m && !swept[r] && !step.motions[r].times.empty())
        step.volume.append(m->sweep(static_cast<int>(r), step.motions[r].configs, std::nullopt));
    seq.push_back(std::move(step));
  }
  return seq;
}

proto::GroundReply grounding_to_proto(const Scene& scene, const GroundingResult& g) {
  proto::GroundReply reply;
  reply.set_outcome(g.outcome == GroundingResult::Outcome::kComplete  ? proto::GroundReply::COMPLETE
                    : g.outcome == GroundingResult::Outcome::kPartial ? proto::GroundReply::PARTIAL
                                                                      : proto::GroundReply::FAILURE);
  *reply.mutable_sequence() = to_plan(scene, g.sequence);
  reply.mutable_to_relocate()->Add(g.to_relocate.begin(), g.to_relocate.end());
  reply.set_reason(g.reason);
  reply.set_steps_grounded(g.steps_grounded);
  reply.set_cut_short(g.cut_short);
  return reply;
}

GroundingResult grounding_from_proto(const Scene& scene, const proto::GroundReply& reply) {
  GroundingResult g;
  g.outcome = reply.outcome() == proto::GroundReply::COMPLETE  ? GroundingResult::Outcome::kComplete
              : reply.outcome() == proto::GroundReply::PARTIAL ? GroundingResult::Outcome::kPartial
                                                               : GroundingResult::Outcome::kFailure;
  g.sequence = sequence_from_plan(scene, reply.sequence(), nullptr);
  for (int m : reply.to_relocate()) {
    if (m < 0 || m >= static_cast<int>(scene.objects().size()) || !scene.objects()[static_cast<std::size_t>(m)].movable)
      throw InputError("grounding reply", "to_relocate", "object " + std::to_string(m) + " is not a movable object");
    g.to_relocate.push_back(m);
  }
  g.reason = reply.reason();
  g.steps_grounded = reply.steps_grounded();
  g.cut_short = reply.cut_short();
  return g;
}

proto::SubmitRequest read_submission(const std::string& problem_path, double budget_s, bool first) {
  const Scene scene = Scene::load(problem_path);
  proto::SubmitRequest request;
  *request.mutable_problem() = scene.problem();
  inline_files(*request.mutable_problem(), std::filesystem::path(problem_path).parent_path().string());
  request.set_budget_s(budget_s);
  request.set_first(first);
  check_submission_numbers(request, problem_path);
  return request;
}

}  // namespace gtamp::service
