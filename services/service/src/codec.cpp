#include "gtamp/service/codec.hpp"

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
      for (const auto& wp : motion.trajectory().waypoints()) {
        if (wp.positions_size() != scene.robots()[static_cast<std::size_t>(r)].model->dof())
          throw InputError("plan", "waypoints", "wrong number of coordinates for robot '" + motion.robot() + "'");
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
