#include "gtamp/manipulation/manipulator.hpp"

#include <numbers>

namespace gtamp {

Manipulator::Manipulator(const Scene& scene, std::uint64_t seed)
    : scene_(&scene), world_(scene.make_world(scene.settings().collision_margin)), rng_(seed) {}

namespace {
constexpr int kAnalyticIkSolutions = 3;
}  // namespace

Carried Manipulator::carried(int object, const GraspInfo& grasp) { return {object, grasp.tool_in_object.inverse()}; }

std::vector<Eigen::VectorXd> Manipulator::grasp_configurations(
    int robot, int object, const Pose3& object_pose, const GraspInfo& grasp, const ObstacleSet& obstacles,
    const std::vector<std::pair<int, Eigen::VectorXd>>& other_robots, const Eigen::VectorXd* near) {
  const RobotInstance& r = scene_->robots().at(robot);
  IkOptions options;
  options.restarts = scene_->settings().ik_seeds;
  options.seeds = {r.home};
  if (near) options.seeds.push_back(*near);
  // The closed form gives every branch (about 7.6 per pose on the IRB 1600, against 3 from
  // Newton with restarts); each is a grasp configuration the grounding searches, so the
  // nearest few to home are kept.
  if (r.model->has_analytic_ik()) options.max_solutions = kAnalyticIkSolutions;
  options.lower = r.lower;
  options.upper = r.upper;
  const Pose3 tool_in_root = r.base.inverse() * object_pose * grasp.tool_in_object;
  // The world holds the object at its current pose; the held copy is posed by the grasp.
  const Carried held = carried(object, grasp);
  ObstacleSet without_object = obstacles;
  if (without_object.contains(object)) without_object.remove(object);
  std::vector<Eigen::VectorXd> out;
  for (auto& q : r.model->inverse_kinematics(tool_in_root, options, rng_)) {
    if (world_.robot_collides(robot, q, without_object, held)) continue;
    // The held object may touch another robot's gripper only (a handover partner's).
    bool clear = true;
    for (const auto& [other, q_other] : other_robots)
      if (world_.robots_collide(robot, q, std::nullopt, other, q_other, std::nullopt) ||
          world_.robot_touches(other, q_other, scene_->objects()[object].shape, object_pose, true))
        clear = false;
    if (clear) out.push_back(std::move(q));
  }
  return out;
}

MotionResult Manipulator::move(int robot, const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& goals,
                               const ObstacleSet& obstacles, const std::optional<Carried>& carried,
                               const Deadline& deadline,
                               const std::vector<std::pair<int, Eigen::VectorXd>>& other_robots, int grasp_target) {
  const RobotInstance& r = scene_->robots().at(robot);
  MotionRequest request;
  request.robot = robot;
  request.start = start;
  request.goals = goals;
  request.obstacles = obstacles;
  if (carried && request.obstacles.contains(carried->object)) request.obstacles.remove(carried->object);
  request.carried = carried;
  request.static_robots = other_robots;
  request.grasp_target = grasp_target;
  request.lower = r.lower;
  request.upper = r.upper;
  request.resolution = resolution(robot);
  request.deadline = deadline.capped(scene_->settings().motion_timeout_s);
  // The budget is set for the coarsest resolution; finer steps need proportionally more checks.
  request.check_budget =
      static_cast<long>(scene_->settings().motion_check_budget * (kPlannerResolution / request.resolution));
  request.seed = rng_.fork();
  request.bridge_samples = scene_->settings().motion_sampler == MotionSampler::kBridge;
  if (scene_->settings().motion_mode != MotionMode::kConfigurations) return plan_motion(world_, request);

  MotionResult result;
  result.status = MotionResult::Status::kNoValidGoal;
  for (std::size_t g = 0; g < goals.size(); ++g)
    if (configuration_valid(world_, request, goals[g])) {
      result.status = MotionResult::Status::kSolved;
      result.path = {start, goals[g]};
      result.goal_index = static_cast<int>(g);
      break;
    }
  return result;
}

std::vector<Pose3> Manipulator::sample_placements(int object, int region, const ObstacleSet& obstacles, int count,
                                                  const SweptVolume* avoid, int attempts) {
  const ObjectInfo& o = scene_->objects().at(object);
  const RegionInfo& re = scene_->regions().at(region);
  ObstacleSet others = obstacles;
  if (others.contains(object)) others.remove(object);
  const Eigen::Vector3d rpy0 = rpy_of(o.pose.linear());
  std::vector<Pose3> out;
  for (int a = 0; a < attempts && static_cast<int>(out.size()) < count; ++a) {
    const double yaw = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    Pose3 local = make_pose(Eigen::Vector3d::Zero(), {rpy0.x(), rpy0.y(), yaw});
    // Rest the object's lowest hull point on the region floor.
    double min_z = 1e9;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (const auto& p : o.shape.hull_points()) {
      const Eigen::Vector3d v = local.linear() * p;
      min_z = std::min(min_z, v.z());
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3d half = 0.5 * re.size;
    if (hi.x() - lo.x() > re.size.x() || hi.y() - lo.y() > re.size.y()) continue;
    const double x = rng_.uniform(-half.x() - lo.x(), half.x() - hi.x());
    const double y = rng_.uniform(-half.y() - lo.y(), half.y() - hi.y());
    local.translation() = Eigen::Vector3d(x, y, -half.z() - min_z + kPlacementClearance);
    const Pose3 pose = re.pose * local;
    if (!re.contains(o.shape, pose)) continue;
    if (world_.shape_collides(o.shape, pose, others)) continue;
    if (avoid && avoid->overlaps(o.shape, pose)) continue;
    if (home_volume().overlaps(o.shape, pose)) continue;
    out.push_back(pose);
  }
  return out;
}

const SweptVolume& Manipulator::home_volume() {
  if (!home_volume_) {
    home_volume_.emplace();
    for (std::size_t r = 0; r < scene_->robots().size(); ++r)
      home_volume_->append(sweep(static_cast<int>(r), {scene_->robots()[r].home}, std::nullopt));
  }
  return *home_volume_;
}

double Manipulator::resolution(int robot) const {
  const RobotModel& model = *scene_->robots().at(robot).model;
  constexpr double kCarriedLever = 0.6;
  const double lever = (model.has_planar_base() ? 0.6 : model.reach_radius()) + kCarriedLever;
  return std::clamp(1.5 * scene_->settings().collision_margin / lever, 0.0005, kPlannerResolution);
}

SweptVolume Manipulator::sweep(int robot, const JointPath& path, const std::optional<Carried>& carried) {
  if (path.empty()) return {};
  if (scene_->settings().motion_mode == MotionMode::kConfigurations) return world_.sweep(robot, {path.back()}, carried);
  return world_.sweep(robot, densify(path, resolution(robot)), carried);
}

}  // namespace gtamp
