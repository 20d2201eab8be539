#include "gtamp/grounding/grounding.hpp"

#include <algorithm>
#include <optional>
#include <set>
#include <tuple>

#include <spdlog/spdlog.h>

namespace gtamp {
namespace {

/// Placements per action that are tried with motion planning before the step gives up. The
/// pick (and a handover) is planned once per action, so a candidate costs one grasp IK and
/// the place and retreat motions.
constexpr int kPlacementCandidates = 16;
/// Of those, the ones drawn (from that many times `settings.placement_samples`) before the pick.
constexpr int kFirstPlacementCandidates = 4;
/// Candidates drawn per action at most, counting those the placing robot has no free grasp
/// configuration at (they cost an IK, no motion planning). A region is often larger than an
/// arm's reach with its grasp: on the 4-arm packaging layout most of the start region is out
/// of reach for each arm, and such candidates used to take most of the 16.
constexpr int kMaxPlacementDraws = 64;
/// Candidates in a row whose place or retreat query ran out of its budget, with no place
/// motion found in between, after which the action gives up. The placements of one region are
/// reached the same way (through one door, past the same objects and robots): when that way is
/// shut, every further candidate costs a full motion budget for nothing (box moving, instance
/// seed 41: 16 of 16 in the strict pass, then 16 of 16 in the relaxed one).
constexpr int kNoPathInARow = 8;
/// Placement samples drawn per `settings.placement_samples` to find the later candidates; a
/// sample costs one shape check against the objects and the future's swept volume. In the
/// crowded start region of the 6-arm Table 2 instance one sample in several hundred is free
/// (with 16 per sample, 11 of 20 planner seeds grounded its root skeleton; with 256, 20 of 20).
constexpr int kPlacementAttemptsPerSample = 256;
/// Another reverse pass is made while the last one relaxed a step for want of room (see
/// StepGrounder::out_of_room and ground_skeleton). A pass costs about as much as the first
/// (2 s with motion planning on box moving), so a skeleton that fails outright is left after
/// this many.
constexpr int kFailedPasses = 3;

class StepGrounder {
 public:
  /// Whether the last ground() failed (also) for want of room: an action found no placement
  /// it could reach (the placements of the later steps, in V_fut, may have taken it), or an
  /// action failed after the step's earlier actions had placed their objects.
  bool out_of_room() const { return out_of_room_; }
  /// What stopped the last ground() that failed: the action and its cause, for reports.
  const std::string& failure() const { return failure_; }

  StepGrounder(const Scene& scene, Manipulator& m, const Deadline& deadline)
      : scene_(scene), m_(m), world_(m.world()), deadline_(deadline) {}

  /// Grounds the actions of one step in sequence. `obstacles` holds every object that
  /// stands in the way during the step (the step's own objects included); placements must
  /// also stay out of `v_fut`. World poses are restored before returning.
  std::optional<GroundedStep> ground(const Cmtg& graph, const std::vector<int>& actions, const ObstacleSet& obstacles,
                                     const SweptVolume& v_fut) {
    out_of_room_ = false;
    failure_.clear();
    Timeline timeline(scene_);
    GroundedStep step;
    std::vector<int> placed;
    bool ok = true;
    for (int index : actions) {
      cause_.clear();
      if (deadline_.expired() || !ground_action(graph.actions[index], obstacles, v_fut, timeline, step)) {
        const CmtgAction& a = graph.actions[index];
        failure_ = scene_.objects()[a.object].name + " " + scene_.robots()[a.pick_robot].name + "->" +
                   scene_.robots()[a.place_robot].name + ": " +
                   (deadline_.expired() ? "the deadline"
                    : cause_.empty()    ? "no grasp of it"
                                        : cause_);
        // The objects this step has placed may stand where this action's grasp must go:
        // other placements (another pass) may leave it room.
        if (!placed.empty()) out_of_room_ = true;
        ok = false;
        break;
      }
      placed.push_back(graph.actions[index].object);
    }
    if (ok) timeline.time_step(step, world_, obstacles);
    for (int o : placed) world_.set_object_pose(o, scene_.objects()[o].pose);
    if (!ok) return std::nullopt;
    return step;
  }

 private:
  /// Plans one pick-and-place (or handover). The part before the place (the pick, and for a
  /// handover the transfer) does not depend on the placement, so it is planned once; then
  /// placements are sampled until the placing robot can put the object there and go home.
  /// On success the action is appended to `step`, `tl` advanced and the object stands at its
  /// placement in the world; on failure the world and `tl` are as they were.
  bool ground_action(const CmtgAction& a, const ObstacleSet& obstacles, const SweptVolume& v_fut, Timeline& tl,
                     GroundedStep& step) {
    const int m = a.object;
    const GraspInfo* g_pick = scene_.find_grasp(a.pick_robot, m, a.pick_grasp);
    const GraspInfo* g_place = scene_.find_grasp(a.place_robot, m, a.place_grasp);
    if (!g_pick || !g_place) return false;
    const Carried held_pick = Manipulator::carried(m, *g_pick), held_place = Manipulator::carried(m, *g_place);
    const Pose3 start_pose = scene_.objects()[m].pose;
    GroundedAction g{
        m, a.region, a.pick_robot, a.place_robot, a.pick_grasp, a.place_grasp, a.handover_point, Pose3::Identity(), 0,
        0, 0};
    Timeline attempt = tl;
    SweptVolume volume;
    // The first few candidates are drawn before anything else, more only when they all fail.
    const std::vector<Pose3> placements =
        m_.sample_placements(m, a.region, obstacles, kFirstPlacementCandidates, &v_fut,
                             kFirstPlacementCandidates * scene_.settings().placement_samples);

    int phase_index = 0;
    int recorded = -1;  // the timeline index of the phase last recorded
    TimelineAction events{m, a.pick_robot, a.place_robot, held_pick, held_place, start_pose};
    auto phase = [&](Timeline& timeline, SweptVolume& swept, int robot, const std::vector<Eigen::VectorXd>& goals,
                     const std::optional<Carried>& carried, int target, std::vector<int> after = {},
                     std::vector<int> finish_after = {}) -> bool {
      ++phase_index;
      no_path_ = false;
      if (goals.empty()) {
        cause_ = "no collision-free grasp configuration of " + scene_.robots()[robot].name;
        spdlog::debug("grounding {}: phase {} of {}: no collision-free grasp configuration", scene_.objects()[m].name,
                      phase_index, scene_.robots()[robot].name);
        return false;
      }
      const MotionResult r =
          m_.move(robot, timeline.at(robot), goals, obstacles, carried, deadline_, timeline.others(robot), target);
      no_path_ = !r.solved() && r.status == MotionResult::Status::kNoPath;
      if (!r.solved()) {
        // RRT-Connect cannot prove that no path exists: a query without a path used up its
        // budget (motion_check_budget collision checks, or motion_timeout_s).
        const std::string& who = scene_.robots()[robot].name;
        if (r.status == MotionResult::Status::kNoPath)
          cause_ = "a motion query of " + who + " ran out of its budget";
        else if (r.status == MotionResult::Status::kStartInCollision)
          cause_ = "a motion of " + who + " starts in collision";
        else
          cause_ = "no goal configuration of " + who + " is valid";
        spdlog::debug("grounding {}: phase {} of {}: motion failed (status {}, {} goals)", scene_.objects()[m].name,
                      phase_index, scene_.robots()[robot].name, static_cast<int>(r.status), goals.size());
        return false;
      }
      swept.append(m_.sweep(robot, r.path, carried));
      recorded = timeline.append(robot, r.path, carried, std::move(after), std::move(finish_after));
      return true;
    };
    auto restore = [&] { world_.set_object_pose(m, start_pose); };

    // Pick robot: home -> grasp.
    if (!phase(attempt, volume, a.pick_robot,
               m_.grasp_configurations(a.pick_robot, m, start_pose, *g_pick, obstacles, attempt.others(a.pick_robot)),
               std::nullopt, m))
      return false;
    events.pick_phase = recorded;
    // Handover: the pick robot brings the object to the handover point, the place robot takes
    // it there and the pick robot leaves; then the place robot places it and goes home.
    Pose3 held_at = start_pose;
    if (a.handover()) {
      held_at = scene_.handover_points().at(a.handover_point).object_pose;
      if (!phase(attempt, volume, a.pick_robot,
                 m_.grasp_configurations(a.pick_robot, m, held_at, *g_pick, obstacles, attempt.others(a.pick_robot)),
                 held_pick, -1))
        return false;
      const int transfer = recorded;
      world_.set_object_pose(m, held_at);
      // The place robot arrives once the object waits at the handover point; the pick robot
      // lets go once the place robot holds it.
      if (!phase(attempt, volume, a.place_robot,
                 m_.grasp_configurations(a.place_robot, m, held_at, *g_place, obstacles, attempt.others(a.place_robot)),
                 std::nullopt, m, {}, {transfer})) {
        restore();
        return false;
      }
      events.handover_phase = recorded;
      if (!phase(attempt, volume, a.pick_robot, {scene_.robots()[a.pick_robot].home}, std::nullopt, m,
                 {events.handover_phase})) {
        restore();
        return false;
      }
    }
    const int placer = a.handover() ? a.place_robot : a.pick_robot;
    const GraspInfo& g_placer = a.handover() ? *g_place : *g_pick;
    const Carried& held = a.handover() ? held_place : held_pick;

    const int prefix_phases = phase_index;
    int tried = 0, unreachable = 0;  // candidates tried with motion planning, and without a grasp
    int no_path = 0;                 // candidates whose place or retreat query ran out of its budget
    int no_path_in_a_row = 0;        // of those, the last ones with no place motion found since
    // Places the object at one of `candidates` and takes the placing robot home.
    auto place_at_one_of = [&](const std::vector<Pose3>& candidates) -> bool {
      for (const Pose3& p : candidates) {
        if (deadline_.expired()) return false;
        phase_index = prefix_phases;
        Timeline t = attempt;
        SweptVolume v = volume;
        // The placer holds the object at its pick (or handover) configuration: the IK starts
        // from there too (after home), which finds placements nearby that restarts may miss.
        auto goals = m_.grasp_configurations(placer, m, p, g_placer, obstacles, t.others(placer), &t.at(placer));
        if (goals.empty())
          ++unreachable;
        else
          ++tried;
        if (!phase(t, v, placer, std::move(goals), held, -1)) {
          no_path += no_path_;
          no_path_in_a_row += no_path_;
          if (no_path_in_a_row >= kNoPathInARow) return false;
          continue;
        }
        no_path_in_a_row = 0;
        const int place_phase = recorded;
        world_.set_object_pose(m, p);
        if (!phase(t, v, placer, {scene_.robots()[placer].home}, std::nullopt, m)) {
          no_path += no_path_;
          no_path_in_a_row += no_path_;
          world_.set_object_pose(m, held_at);
          if (no_path_in_a_row >= kNoPathInARow) return false;
          continue;
        }
        g.place_pose = p;
        events.place_pose = p;
        events.place_phase = place_phase;
        t.add_action(events);
        v.add(scene_.objects()[m].shape, p);
        tl = std::move(t);
        step.volume.append(v);
        step.actions.push_back(g);
        return true;
      }
      return false;
    };
    if (place_at_one_of(placements)) return true;
    // The first candidates failed, or the first draw found none: sample more, until 16 were
    // tried with motion planning or 64 drawn.
    while (!deadline_.expired() && tried < kPlacementCandidates && tried + unreachable < kMaxPlacementDraws &&
           no_path_in_a_row < kNoPathInARow) {
      const int want = std::min(kPlacementCandidates - tried, kMaxPlacementDraws - tried - unreachable);
      const auto more = m_.sample_placements(m, a.region, obstacles, want, &v_fut,
                                             kPlacementAttemptsPerSample * scene_.settings().placement_samples);
      if (place_at_one_of(more)) return true;
      if (static_cast<int>(more.size()) < want) break;  // the region has no more free room
    }
    const int drawn = tried + unreachable;
    spdlog::debug("grounding {}: no placement of {} tried worked ({} had no free grasp configuration{})",
                  scene_.objects()[m].name, drawn, unreachable,
                  no_path_in_a_row >= kNoPathInARow ? ", the last ones' motions ran out of their budget" : "");
    cause_ = drawn == 0 ? "no free placement in " + scene_.regions()[a.region].name
                        : "none of " + std::to_string(drawn) + " placements in " + scene_.regions()[a.region].name +
                              " worked" + (cause_.empty() ? "" : " (last: " + cause_ + ")");
    out_of_room_ = short_of_room(drawn, no_path);
    restore();
    return false;
  }

  const Scene& scene_;
  Manipulator& m_;
  CollisionWorld& world_;
  Deadline deadline_;
  bool out_of_room_ = false;
  bool no_path_ = false;  ///< the last phase failed because its motion query ran out of its budget
  std::string cause_;     ///< why the action being grounded failed
  std::string failure_;   ///< the failed action and its cause
};

}  // namespace

bool short_of_room(int drawn, int no_path) {
  // Other placements of the later steps leave other room here, but not other paths: this
  // step's motions meet the objects where they stand now.
  return drawn == 0 || 2 * no_path < drawn;
}

std::vector<int> GroundedStep::moved() const {
  std::vector<int> out;
  for (const auto& a : actions) out.push_back(a.object);
  return out;
}

double GroundedStep::duration() const {
  double d = 0.0;
  for (const auto& m : motions)
    if (!m.times.empty()) d = std::max(d, m.times.back());
  return d;
}

std::vector<int> objects_moved(const GroundedSequence& sequence) {
  std::vector<int> out;
  for (const auto& s : sequence)
    for (int o : s.moved()) out.push_back(o);
  return out;
}

namespace {

/// One reverse pass of Alg. 2 over `skeleton` with the samples of `m`. `out_of_room` is set
/// when a step found no strict grounding for want of room (see StepGrounder::out_of_room): the
/// result is then a failure or a relaxed partial, and other samples may do better.
GroundingResult ground_once(const Scene& scene, Manipulator& m, const Cmtg& graph, const Skeleton& skeleton,
                            const GroundedSequence& future, const Deadline& deadline, bool& out_of_room) {
  GroundingResult result;
  out_of_room = false;
  CollisionWorld& world = m.world();
  StepGrounder grounder(scene, m, deadline);

  std::set<int> m_fut;
  for (int o : objects_moved(future)) m_fut.insert(o);
  SweptVolume v_fut;
  for (const auto& s : future) v_fut.append(s.volume);
  std::set<int> in_skeleton;
  for (const auto& step : skeleton.steps)
    for (int a : step) in_skeleton.insert(graph.actions.at(a).object);
  std::set<int> m_out;
  for (int o : scene.movable_objects())
    if (!m_fut.count(o) && !in_skeleton.count(o)) m_out.insert(o);

  GroundedSequence s_fut = future;
  auto unmoved_goals = [&](const GroundedSequence& seq) {
    std::set<int> moved;
    for (int o : objects_moved(seq)) moved.insert(o);
    std::vector<int> out;
    for (int o : open_goal_objects(scene))  // a goal object in place at the start stays there
      if (!moved.count(o)) out.push_back(o);
    return out;
  };

  for (int t = skeleton.time_steps() - 1; t >= 0; --t) {
    if (deadline.expired()) {
      result.reason = "deadline";
      return result;
    }
    const auto& actions = skeleton.steps[t];
    // Objects of earlier skeleton steps are gone by now; everything else stands where it is.
    std::set<int> gone;
    for (int u = 0; u < t; ++u)
      for (int a : skeleton.steps[u]) gone.insert(graph.actions[a].object);
    ObstacleSet strict = world.all_objects();
    for (int o : gone) strict.remove(o);
    ObstacleSet relaxed = strict;
    for (int o : m_out) relaxed.remove(o);

    std::optional<GroundedStep> step = grounder.ground(graph, actions, strict, v_fut);
    bool relaxed_step = false;
    if (!step) {
      out_of_room = out_of_room || (!deadline.expired() && grounder.out_of_room());
      // Relaxation (Alg. 2 lines 10-29): placements and trajectories may hit M_out.
      step = grounder.ground(graph, actions, relaxed, v_fut);
      if (!step) {
        result.reason = "step " + std::to_string(t + 1) + " could not be grounded (" + grounder.failure() + ")";
        return result;
      }
      relaxed_step = true;
    }
    if (spdlog::should_log(spdlog::level::debug)) {
      std::string objs, gone_names;
      for (int o : step->moved()) objs += scene.objects()[o].name + " ";
      for (int o : gone) gone_names += scene.objects()[o].name + " ";
      spdlog::debug("grounded step {}/{} [{}] {} (gone: {})", t + 1, skeleton.time_steps(), objs,
                    relaxed_step ? "relaxed" : "strict", gone_names);
    }
    for (int o : step->moved()) m_fut.insert(o);
    v_fut.append(step->volume);
    s_fut.insert(s_fut.begin(), std::move(*step));
    ++result.steps_grounded;
    // MOVABLESOCCLUDE(M, S'): with the earlier skeleton steps dropped, their objects stay
    // where they are too, so every object not moved in S' that any step of S' hits (the
    // future included: an ancestor's M* may have been dropped the same way) is relocated.
    std::vector<int> hit;
    if (relaxed_step) {
      ObstacleSet unmoved = world.no_objects();
      for (int o : scene.movable_objects())
        if (!m_fut.count(o)) unmoved.add(o);
      hit = v_fut.objects_overlapping(world, unmoved);
    }
    if (!hit.empty()) {
      result.outcome = GroundingResult::Outcome::kPartial;
      result.sequence = s_fut;
      result.to_relocate = unmoved_goals(s_fut);
      for (int o : hit)
        if (std::find(result.to_relocate.begin(), result.to_relocate.end(), o) == result.to_relocate.end())
          result.to_relocate.push_back(o);
      result.reason = "relocate objects hit by step " + std::to_string(t + 1);
      return result;
    }
  }
  const auto left = unmoved_goals(s_fut);
  result.sequence = std::move(s_fut);
  if (left.empty()) {
    result.outcome = GroundingResult::Outcome::kComplete;
  } else {  // the skeleton did not cover every goal object (a sub-problem's skeleton)
    result.outcome = GroundingResult::Outcome::kPartial;
    result.to_relocate = left;
  }
  return result;
}

/// Complete beats partial beats failure; of two partials, the one that leaves fewer objects
/// to relocate (then the one with more steps grounded) is better.
bool better(const GroundingResult& a, const GroundingResult& b) {
  auto rank = [](const GroundingResult& r) {
    const int kind = r.outcome == GroundingResult::Outcome::kComplete  ? 0
                     : r.outcome == GroundingResult::Outcome::kPartial ? 1
                                                                       : 2;
    return std::make_tuple(kind, r.to_relocate.size(), -r.steps_grounded);
  };
  return rank(a) < rank(b);
}

}  // namespace

GroundingResult ground_skeleton(const Scene& scene, const Cmtg& graph, const Skeleton& skeleton,
                                const GroundedSequence& future, std::uint64_t seed, const Deadline& deadline,
                                int max_passes) {
  Manipulator m(scene, seed);
  bool out_of_room = false;
  GroundingResult best = ground_once(scene, m, graph, skeleton, future, deadline, out_of_room);
  // Alg. 2 is greedy: the placements chosen for the later steps fill V_fut, and in a crowded
  // region they can leave no room for an earlier step, which then relaxes and makes a longer
  // plan. Other samples of the later steps (the same generator, drawn on) may leave room.
  int passes = 1, failed_passes = 0;
  while (passes < max_passes && out_of_room && failed_passes < kFailedPasses && !deadline.expired()) {
    ++passes;
    GroundingResult next = ground_once(scene, m, graph, skeleton, future, deadline, out_of_room);
    spdlog::debug("grounding pass {}: {}", passes, next.reason.empty() ? "complete" : next.reason);
    if (better(next, best)) best = std::move(next);
    // Passes that fail outright stop sooner: a partial may still turn complete, a skeleton
    // that fails pass after pass (no placement even hitting M_out) rarely does.
    failed_passes = best.outcome == GroundingResult::Outcome::kFailure ? failed_passes + 1 : 0;
  }
  best.passes = passes;
  best.cut_short = best.outcome == GroundingResult::Outcome::kFailure && deadline.expired();
  return best;
}

proto::Plan to_plan(const Scene& scene, const GroundedSequence& sequence) {
  proto::Plan plan;
  plan.set_problem(scene.name());
  plan.set_motion_mode(to_proto(scene.settings().motion_mode));
  plan.set_execution(to_proto(scene.settings().execution));
  double clock = 0.0;
  for (const auto& step : sequence) {
    auto* ps = plan.add_steps();
    ps->set_start_time(clock);
    clock += step.duration();
    ps->set_end_time(clock);
    for (const auto& a : step.actions) {
      auto* pa = ps->add_actions();
      pa->set_object(scene.objects()[a.object].name);
      pa->set_region(scene.regions()[a.region].name);
      pa->set_pick_robot(scene.robots()[a.pick_robot].name);
      pa->set_place_robot(scene.robots()[a.place_robot].name);
      pa->set_pick_grasp(a.pick_grasp);
      pa->set_place_grasp(a.place_grasp);
      *pa->mutable_place_pose() = pose_to_proto(a.place_pose);
      pa->set_pick_time(a.t_pick);
      pa->set_place_time(a.t_place);
      if (a.pick_robot != a.place_robot) {
        pa->set_handover_time(a.t_handover);
        if (a.handover_point >= 0) pa->set_handover_point(scene.handover_points()[a.handover_point].name);
      }
    }
    for (std::size_t r = 0; r < step.motions.size(); ++r) {
      const TimedPath& path = step.motions[r];
      if (path.times.empty()) continue;
      auto* motion = ps->add_motions();
      motion->set_robot(scene.robots()[r].name);
      auto* traj = motion->mutable_trajectory();
      for (const auto& j : scene.robots()[r].model->joints()) traj->add_joint_names(j.name);
      for (std::size_t k = 0; k < path.times.size(); ++k) {
        auto* wp = traj->add_waypoints();
        wp->set_time(path.times[k]);
        wp->mutable_positions()->Add(path.configs[k].data(), path.configs[k].data() + path.configs[k].size());
        if (k < path.velocities.size())
          wp->mutable_velocities()->Add(path.velocities[k].data(),
                                        path.velocities[k].data() + path.velocities[k].size());
      }
    }
  }
  plan.set_duration_s(clock);
  return plan;
}

}  // namespace gtamp
