// Ap2's forward grounding and its constraint learning.
//
// The steps are built on the reverse grounding's Timeline, and the pick / transfer / handover /
// place phases follow its StepGrounder, so that both planners produce steps of the same shape.
// What differs is the world they run in: here the world holds the current poses (objects moved
// earlier stand where they were put), placements avoid only what stands there now, not a future
// volume, and each placement is drawn before the pick is planned.
#include <spdlog/spdlog.h>

#include "gtamp/baselines/ap2.hpp"

namespace gtamp {
namespace {

/// Placements per action tried with motion planning (as in the reverse grounding).
constexpr int kPlacementCandidates = 4;
/// Relaxed groundings (fresh samples each) that learn_blockers tries before it gives up.
constexpr int kLearnAttempts = 3;

class ForwardGrounder {
 public:
  ForwardGrounder(const Scene& scene, Manipulator& m, const Deadline& deadline, bool sweep)
      : scene_(scene), m_(m), world_(m.world()), deadline_(deadline), sweep_(sweep) {}

  /// Grounds the actions in order against `obstacles` (at the world's current poses).
  std::optional<GroundedStep> ground(const std::vector<const CmtgAction*>& actions, const ObstacleSet& obstacles,
                                     int* failed) {
    Timeline timeline(scene_);
    GroundedStep step;
    std::vector<std::pair<int, Pose3>> placed;  // object, pose before the step
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const CmtgAction& a = *actions[i];
      const Pose3 before = world_.object_pose(a.object);
      bool done = false;
      for (const Pose3& p : m_.sample_placements(a.object, a.region, obstacles, kPlacementCandidates, nullptr,
                                                 4 * scene_.settings().placement_samples)) {
        if (deadline_.expired()) break;
        Timeline attempt = timeline;
        SweptVolume volume;
        GroundedAction g;
        if (!ground_action(a, before, p, obstacles, attempt, volume, g)) {
          world_.set_object_pose(a.object, before);
          continue;
        }
        timeline = attempt;
        volume.add(scene_.objects()[static_cast<std::size_t>(a.object)].shape, p);
        step.volume.append(volume);
        step.actions.push_back(g);
        placed.emplace_back(a.object, before);
        done = true;
        break;
      }
      if (!done) {
        if (failed) *failed = static_cast<int>(i);
        for (const auto& [o, pose] : placed) world_.set_object_pose(o, pose);
        return std::nullopt;
      }
    }
    timeline.time_step(step, world_, obstacles);
    return step;
  }

 private:
  bool ground_action(const CmtgAction& a, const Pose3& start_pose, const Pose3& place, const ObstacleSet& obstacles,
                     Timeline& tl, SweptVolume& volume, GroundedAction& g) {
    const int m = a.object;
    const GraspInfo* g_pick = scene_.find_grasp(a.pick_robot, m, a.pick_grasp);
    const GraspInfo* g_place = scene_.find_grasp(a.place_robot, m, a.place_grasp);
    if (!g_pick || !g_place) return false;
    const Carried held_pick = Manipulator::carried(m, *g_pick), held_place = Manipulator::carried(m, *g_place);
    g = {m, a.region, a.pick_robot, a.place_robot, a.pick_grasp, a.place_grasp, a.handover_point, place, 0, 0, 0};
    TimelineAction events{m, a.pick_robot, a.place_robot, held_pick, held_place, start_pose, place};
    int recorded = -1;  // the timeline index of the phase last recorded

    auto phase = [&](int robot, const std::vector<Eigen::VectorXd>& goals, const std::optional<Carried>& carried,
                     int target, std::vector<int> after = {}, std::vector<int> finish_after = {}) -> bool {
      if (goals.empty()) {
        spdlog::debug("forward grounding {}: {} has no collision-free grasp configuration", scene_.objects()[m].name,
                      scene_.robots()[robot].name);
        return false;
      }
      const MotionResult r =
          m_.move(robot, tl.at(robot), goals, obstacles, carried, deadline_, tl.others(robot), target);
      if (!r.solved()) {
        spdlog::debug("forward grounding {}: motion of {} failed (status {})", scene_.objects()[m].name,
                      scene_.robots()[robot].name, static_cast<int>(r.status));
        return false;
      }
      if (sweep_) volume.append(m_.sweep(robot, r.path, carried));
      recorded = tl.append(robot, r.path, carried, std::move(after), std::move(finish_after));
      return true;
    };
    const Eigen::VectorXd& home_pick = scene_.robots()[static_cast<std::size_t>(a.pick_robot)].home;
    const Eigen::VectorXd& home_place = scene_.robots()[static_cast<std::size_t>(a.place_robot)].home;

    if (!phase(a.pick_robot,
               m_.grasp_configurations(a.pick_robot, m, start_pose, *g_pick, obstacles, tl.others(a.pick_robot)),
               std::nullopt, m))
      return false;
    events.pick_phase = recorded;
    if (!a.handover()) {
      if (!phase(a.pick_robot,
                 m_.grasp_configurations(a.pick_robot, m, place, *g_pick, obstacles, tl.others(a.pick_robot)),
                 held_pick, -1))
        return false;
      events.place_phase = recorded;
      world_.set_object_pose(m, place);
      if (!phase(a.pick_robot, {home_pick}, std::nullopt, m)) return false;
      tl.add_action(events);
      return true;
    }
    const Pose3 at_point = scene_.handover_points().at(static_cast<std::size_t>(a.handover_point)).object_pose;
    if (!phase(a.pick_robot,
               m_.grasp_configurations(a.pick_robot, m, at_point, *g_pick, obstacles, tl.others(a.pick_robot)),
               held_pick, -1))
      return false;
    const int transfer = recorded;
    world_.set_object_pose(m, at_point);
    if (!phase(a.place_robot,
               m_.grasp_configurations(a.place_robot, m, at_point, *g_place, obstacles, tl.others(a.place_robot)),
               std::nullopt, m, {}, {transfer}))
      return false;
    events.handover_phase = recorded;
    if (!phase(a.pick_robot, {home_pick}, std::nullopt, m, {events.handover_phase})) return false;
    if (!phase(a.place_robot,
               m_.grasp_configurations(a.place_robot, m, place, *g_place, obstacles, tl.others(a.place_robot)),
               held_place, -1))
      return false;
    events.place_phase = recorded;
    world_.set_object_pose(m, place);
    if (!phase(a.place_robot, {home_place}, std::nullopt, m)) return false;
    tl.add_action(events);
    return true;
  }

  const Scene& scene_;
  Manipulator& m_;
  CollisionWorld& world_;
  Deadline deadline_;
  bool sweep_;
};

}  // namespace

std::optional<GroundedStep> ground_forward(const Scene& scene, Manipulator& m, const ActionCatalogue& catalogue,
                                           const std::vector<int>& joint, const Deadline& deadline, int* failed) {
  std::vector<const CmtgAction*> actions;
  for (int a : joint) actions.push_back(&catalogue.action(a));
  ForwardGrounder grounder(scene, m, deadline, false);
  return grounder.ground(actions, m.world().all_objects(), failed);
}

std::vector<int> learn_blockers(const Scene& scene, Manipulator& m, const ActionCatalogue& catalogue, int action,
                                const std::vector<char>& moved, const Deadline& deadline) {
  const CmtgAction& a = catalogue.action(action);
  CollisionWorld& world = m.world();
  ObstacleSet relaxed = world.all_objects();
  ObstacleSet unmoved = world.no_objects();
  for (int o : scene.movable_objects()) {
    if (o == a.object || (o < static_cast<int>(moved.size()) && moved[static_cast<std::size_t>(o)])) continue;
    relaxed.remove(o);
    unmoved.add(o);
  }
  const Pose3 before = world.object_pose(a.object);
  ForwardGrounder grounder(scene, m, deadline, true);
  std::optional<GroundedStep> step;
  for (int attempt = 0; attempt < kLearnAttempts && !step && !deadline.expired(); ++attempt)
    step = grounder.ground({&a}, relaxed, nullptr);
  if (!step) return {};
  world.set_object_pose(a.object, before);
  auto hit = step->volume.objects_overlapping(world, unmoved);
  std::sort(hit.begin(), hit.end());
  return hit;
}

}  // namespace gtamp
