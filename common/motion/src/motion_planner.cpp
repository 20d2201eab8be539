#include "gtamp/motion/motion_planner.hpp"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <mutex>
#include <numbers>

#include "corridor.hpp"
#include "gtamp/core/rng.hpp"

namespace gtamp {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// Samplers and simplifier seeded per query, so a query's result depends only on its seed.
class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

class SeededSO2Sampler : public ob::SO2StateSampler {
 public:
  SeededSO2Sampler(const ob::StateSpace* space, std::uint64_t seed) : ob::SO2StateSampler(space) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

ob::StateSamplerPtr seeded_sampler(const ob::StateSpace* space, std::uint64_t seed) {
  if (const auto* compound = dynamic_cast<const ob::CompoundStateSpace*>(space)) {
    auto sampler = std::make_shared<ob::CompoundStateSampler>(space);
    for (unsigned i = 0; i < compound->getSubspaceCount(); ++i)
      sampler->addSampler(seeded_sampler(compound->getSubspace(i).get(), mix_seed(seed, i)), 1.0);
    return sampler;
  }
  if (dynamic_cast<const ob::SO2StateSpace*>(space)) return std::make_shared<SeededSO2Sampler>(space, seed);
  return std::make_shared<SeededRealVectorSampler>(space, seed);
}

/// Uniform samples mixed with bridge-test samples (Hsu et al., ICRA 2003): where two invalid
/// states a Gaussian step apart have a valid midpoint, that midpoint lies in a narrow passage.
/// RRTConnect grows towards its samples, so these pull its trees into doorways that uniform
/// samples almost never hit. Each validity check here counts against the query's budget.
class BridgeSampler : public ob::StateSampler {
 public:
  /// Share of the samples that try the bridge test, and tests per such sample.
  static constexpr double kBridgeShare = 0.5;
  static constexpr int kTries = 4;

  BridgeSampler(const ob::StateSpace* space, ob::StateSamplerPtr base, const ob::SpaceInformation* si,
                std::uint64_t seed)
      : ob::StateSampler(space),
        base_(std::move(base)),
        si_(si),
        sigma_(0.05 * space->getMaximumExtent()),
        other_(space->allocState()),
        middle_(space->allocState()) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
  ~BridgeSampler() override {
    space_->freeState(other_);
    space_->freeState(middle_);
  }
  BridgeSampler(const BridgeSampler&) = delete;
  BridgeSampler& operator=(const BridgeSampler&) = delete;

  void sampleUniform(ob::State* state) override {
    if (rng_.uniform01() < kBridgeShare)
      for (int k = 0; k < kTries; ++k) {
        base_->sampleUniform(state);
        if (si_->isValid(state)) continue;
        base_->sampleGaussian(other_, state, sigma_);
        if (si_->isValid(other_)) continue;
        space_->interpolate(state, other_, 0.5, middle_);
        if (si_->isValid(middle_)) {
          space_->copyState(state, middle_);
          return;
        }
      }
    base_->sampleUniform(state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    base_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    base_->sampleGaussian(state, mean, std_dev);
  }

 private:
  ob::StateSamplerPtr base_;
  const ob::SpaceInformation* si_;
  double sigma_;
  ob::State* other_;
  ob::State* middle_;
};

/// Maps configuration vectors to OMPL states: SE(2) [x R^(n-3)] for planar bases, R^n else.
struct SpaceMap {
  bool planar = false;
  int dof = 0;
  ob::StateSpacePtr space;

  SpaceMap(const RobotModel& model, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    planar = model.has_planar_base();
    dof = model.dof();
    if (!planar) {
      auto rv = std::make_shared<ob::RealVectorStateSpace>(dof);
      ob::RealVectorBounds b(dof);
      for (int i = 0; i < dof; ++i) {
        b.setLow(i, lower[i]);
        b.setHigh(i, upper[i]);
      }
      rv->setBounds(b);
      space = rv;
      return;
    }
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b2(2);
    b2.setLow(0, lower[0]);
    b2.setHigh(0, upper[0]);
    b2.setLow(1, lower[1]);
    b2.setHigh(1, upper[1]);
    se2->setBounds(b2);
    if (dof == 3) {
      space = se2;
      return;
    }
    auto rv = std::make_shared<ob::RealVectorStateSpace>(dof - 3);
    ob::RealVectorBounds b(dof - 3);
    for (int i = 3; i < dof; ++i) {
      b.setLow(i - 3, lower[i]);
      b.setHigh(i - 3, upper[i]);
    }
    rv->setBounds(b);
    auto compound = std::make_shared<ob::CompoundStateSpace>();
    compound->addSubspace(se2, 1.0);
    compound->addSubspace(rv, 1.0);
    space = compound;
  }

  void to_state(const Eigen::VectorXd& q, ob::State* s) const {
    if (!planar) {
      auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
      for (int i = 0; i < dof; ++i) rv->values[i] = q[i];
      return;
    }
    ob::SE2StateSpace::StateType* se2 = dof == 3 ? s->as<ob::SE2StateSpace::StateType>()
                                                 : s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
    se2->setXY(q[0], q[1]);
    // OMPL's SO(2) range is [-pi, pi): pi itself is out of bounds.
    double yaw = std::remainder(q[2], 2.0 * std::numbers::pi);
    if (yaw >= std::numbers::pi) yaw -= 2.0 * std::numbers::pi;
    se2->setYaw(yaw);
    if (dof > 3) {
      auto* rv = s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
      for (int i = 3; i < dof; ++i) rv->values[i - 3] = q[i];
    }
  }

  Eigen::VectorXd from_state(const ob::State* s) const {
    Eigen::VectorXd q(dof);
    if (!planar) {
      const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
      for (int i = 0; i < dof; ++i) q[i] = rv->values[i];
      return q;
    }
    const ob::SE2StateSpace::StateType* se2 = dof == 3
                                                  ? s->as<ob::SE2StateSpace::StateType>()
                                                  : s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
    q[0] = se2->getX();
    q[1] = se2->getY();
    q[2] = se2->getYaw();
    if (dof > 3) {
      const auto* rv = s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
      for (int i = 3; i < dof; ++i) q[i] = rv->values[i - 3];
    }
    return q;
  }
};

void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

}  // namespace

bool configuration_valid(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& q) {
  if (!q.allFinite()) return false;
  if (world.robot_collides(request.robot, q, request.obstacles, request.carried, request.grasp_target)) return false;
  for (const auto& [other, q_other] : request.static_robots)
    if (world.robots_collide(request.robot, q, request.carried, other, q_other, std::nullopt)) return false;
  return true;
}

JointPath densify(const JointPath& path, double step) {
  if (path.size() < 2) return path;
  JointPath out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::VectorXd delta = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(delta.cwiseAbs().maxCoeff() / step)));
    for (int k = 1; k < n; ++k) out.push_back(path[i - 1] + delta * (static_cast<double>(k) / n));
    out.push_back(path[i]);  // the waypoint itself, not a rounded reconstruction
  }
  return out;
}

namespace {
MotionResult search_motion(CollisionWorld& world, const MotionRequest& request);
}  // namespace

MotionResult plan_motion(CollisionWorld& world, const MotionRequest& request) {
  MotionResult result = search_motion(world, request);
  // A carried object is not padded (it rests on surfaces at pick and place), so the path
  // is checked again at a quarter of the resolution, where nothing can slip between checks.
  if (result.solved() && request.carried) {
    const JointPath fine = densify(result.path, 0.25 * request.resolution);
    for (const auto& q : fine)
      if (!configuration_valid(world, request, q)) {
        result.status = MotionResult::Status::kNoPath;
        result.path.clear();
        break;
      }
  }
  return result;
}

namespace {

// `yaw` turned by whole turns to lie within half a turn of `previous` (SE(2) interpolation
// between them is then the linear one).
double yaw_near(double previous, double yaw) {
  return previous + std::remainder(yaw - previous, 2.0 * std::numbers::pi);
}

// The straight segment a..b at the request's resolution, coarse to fine (midpoint, quarter
// points, ...): a blocked segment is usually found after a few checks; a free one costs the
// same checks in another order. The end states are not checked.
bool segment_free(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& a,
                  const Eigen::VectorXd& b, long* checks) {
  const JointPath states = densify({a, b}, request.resolution);
  const std::size_t last = states.size() - 1;
  std::size_t stride = 1;
  while (2 * stride < last) stride *= 2;
  for (; stride >= 1; stride /= 2)  // the odd multiples of each stride: every state once
    for (std::size_t i = stride; i < last; i += 2 * stride) {
      if (checks) ++*checks;
      if (!configuration_valid(world, request, states[i])) return false;
    }
  return true;
}

// Start to goal along the floor corridor of a planar base (detail::plan_corridor): states
// about half a footprint apart, facing along the corridor or back (whichever turns less at the
// two ends), joined straight where that is free and by a search of their own where not (a
// state that cannot be joined is passed over). Empty when the goal cannot be joined or the
// budget runs out.
JointPath corridor_path(CollisionWorld& world, const MotionRequest& request, const Eigen::VectorXd& goal,
                        long& checks) {
  const detail::Corridor c = detail::plan_corridor(world, request, goal, checks);
  if (c.empty()) return {};
  constexpr double kPi = std::numbers::pi;
  auto turn = [](double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); };
  const double forward = turn(request.start[2], c.heading.front()) + turn(goal[2], c.heading.back());
  const double backward = turn(request.start[2], c.heading.front() + kPi) + turn(goal[2], c.heading.back() + kPi);
  const double flip = backward < forward ? kPi : 0.0;
  const int n = static_cast<int>(c.points.size());
  const int stride = std::max(1, static_cast<int>(std::lround(0.5 * c.radius / c.cell)));
  JointPath skeleton{request.start};
  for (int k = stride; k + stride / 2 < n - 1; k += stride) {
    Eigen::VectorXd q = request.start + (goal - request.start) * (static_cast<double>(k) / (n - 1));
    q[0] = c.points[k].x();
    q[1] = c.points[k].y();
    const double previous = skeleton.back()[2];
    q[2] = yaw_near(previous, c.heading[k] + flip);
    ++checks;
    if (configuration_valid(world, request, q)) skeleton.push_back(q);
  }
  Eigen::VectorXd end = goal;
  end[2] = yaw_near(skeleton.back()[2], goal[2]);
  skeleton.push_back(end);

  const long budget = request.check_budget;
  JointPath out{request.start};
  for (std::size_t i = 1; i < skeleton.size(); ++i) {
    const Eigen::VectorXd& b = skeleton[i];
    if (segment_free(world, request, out.back(), b, &checks)) {
      out.push_back(b);
      continue;
    }
    if (request.deadline.expired() || (budget > 0 && checks >= budget)) return {};
    MotionRequest join = request;
    join.start = out.back();
    join.goals = {b};
    join.floor_corridor = false;
    join.check_budget = budget > 0 ? std::max(1L, (budget - checks) / 2) : 0;
    join.seed = mix_seed(request.seed, i);
    const MotionResult r = search_motion(world, join);
    checks += r.checks;
    if (!r.solved()) {
      if (i + 1 == skeleton.size()) return {};
      continue;
    }
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      Eigen::VectorXd q = r.path[k];
      q[2] = yaw_near(out.back()[2], q[2]);
      out.push_back(q);
    }
  }
  out.back() = end;
  return out;
}

MotionResult search_motion(CollisionWorld& world, const MotionRequest& request) {
  quiet_ompl();
  MotionResult result;
  if (!configuration_valid(world, request, request.start)) {
    result.status = MotionResult::Status::kStartInCollision;
    return result;
  }
  std::vector<int> valid_goals;
  for (std::size_t g = 0; g < request.goals.size(); ++g)
    if (configuration_valid(world, request, request.goals[g])) valid_goals.push_back(static_cast<int>(g));
  if (valid_goals.empty()) {
    result.status = MotionResult::Status::kNoValidGoal;
    return result;
  }

  // The straight segment is tried first: most queries in open space need no search.
  const RobotModel& model = world.robot_model(request.robot);
  for (int g : valid_goals)
    if (segment_free(world, request, request.start, request.goals[g], nullptr)) {
      result.status = MotionResult::Status::kSolved;
      result.path = {request.start, request.goals[g]};
      result.goal_index = g;
      return result;
    }

  const SpaceMap map(model, request.lower, request.upper);
  auto si = std::make_shared<ob::SpaceInformation>(map.space);
  long checks = 0;
  si->setStateValidityChecker([&](const ob::State* s) {
    ++checks;
    return si->satisfiesBounds(s) && configuration_valid(world, request, map.from_state(s));
  });
  // Longest checked segment: `resolution` measured in the space's own distance.
  // SE(2) weighs yaw by 0.5 in its distance, so halve the step to keep yaw steps within it.
  const double step = map.planar ? 0.5 * request.resolution : request.resolution;
  si->setStateValidityCheckingResolution(step / map.space->getMaximumExtent());
  map.space->setStateSamplerAllocator(
      [seed = request.seed, si = si.get(), bridge = request.bridge_samples](const ob::StateSpace* space) {
        ob::StateSamplerPtr uniform = seeded_sampler(space, seed);
        if (!bridge) return uniform;
        return ob::StateSamplerPtr(std::make_shared<BridgeSampler>(space, uniform, si, mix_seed(seed, 0xb41d6e)));
      });
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(map.space);
  map.to_state(request.start, start.get());
  pdef->addStartState(start);
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (int g : valid_goals) {
    ob::ScopedState<> goal(map.space);
    map.to_state(request.goals[g], goal.get());
    goals->addState(goal);
  }
  pdef->setGoal(goals);

  auto planner = std::make_shared<og::RRTConnect>(si);
  // OMPL's default GNAT picks pivots with an unseeded generator; a linear scan is exact,
  // deterministic and fast enough for the trees of one query.
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setProblemDefinition(pdef);
  planner->setup();
  const Deadline deadline = request.deadline;
  const long budget = request.check_budget;
  // A planar base searches with a quarter of the budget first (open floors need no more), then
  // follows its floor corridor; when that fails too, the same trees grow with what is left.
  const bool guided = map.planar && request.floor_corridor;
  const long search_budget = guided && budget > 0 ? budget / 4 : budget;
  auto within = [&](long limit) {
    return ob::PlannerTerminationCondition([&, limit] { return deadline.expired() || (limit > 0 && checks > limit); });
  };
  ob::PlannerStatus status = planner->solve(within(search_budget));
  og::PathGeometric corridor_states(si);
  if (status != ob::PlannerStatus::EXACT_SOLUTION && guided && !deadline.expired()) {
    const JointPath joined = corridor_path(world, request, request.goals[valid_goals.front()], checks);
    for (const auto& q : joined) {
      ob::ScopedState<> st(map.space);
      map.to_state(q, st.get());
      corridor_states.append(st.get());
    }
    if (joined.empty() && !deadline.expired() && (budget == 0 || checks < budget))
      status = planner->solve(within(budget));
  }
  if (status != ob::PlannerStatus::EXACT_SOLUTION && corridor_states.getStateCount() == 0) {
    result.checks = checks;
    result.status = MotionResult::Status::kNoPath;
    return result;
  }
  result.checks = checks;
  auto& path =
      corridor_states.getStateCount() > 0 ? corridor_states : *pdef->getSolutionPath()->as<og::PathGeometric>();
  if (request.simplify) {
    SeededSimplifier simplifier(si, mix_seed(request.seed, 77));
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.collapseCloseVertices(path);
  }
  // Map back, unwrapping the planar yaw so that linear interpolation follows SE(2).
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    Eigen::VectorXd q = map.from_state(path.getState(i));
    if (map.planar) {  // the first state against the request's start, whose yaw may lie outside [-pi, pi]
      const double previous = result.path.empty() ? request.start[2] : result.path.back()[2];
      q[2] = yaw_near(previous, q[2]);
    }
    result.path.push_back(q);
  }
  // Exact endpoints (the planner may have wrapped the yaw of start and goal).
  const Eigen::VectorXd& last = result.path.back();
  int best = valid_goals.front();
  double best_distance = std::numeric_limits<double>::infinity();
  for (int g : valid_goals) {
    Eigen::VectorXd d = request.goals[g] - last;
    if (map.planar) d[2] = std::remainder(d[2], 2.0 * std::numbers::pi);
    if (d.norm() < best_distance) {
      best_distance = d.norm();
      best = g;
    }
  }
  result.path.front() = request.start;
  Eigen::VectorXd goal = request.goals[best];
  if (map.planar && result.path.size() > 1) {
    const double prev = result.path[result.path.size() - 2][2];
    goal[2] = yaw_near(prev, goal[2]);
  }
  result.path.back() = goal;
  result.goal_index = best;
  result.status = MotionResult::Status::kSolved;
  return result;
}

}  // namespace

}  // namespace gtamp
