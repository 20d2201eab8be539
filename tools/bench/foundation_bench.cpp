// Micro-benchmark of the foundation layers: collision checks, IK solves and motion plans
// per second for each robot in a cluttered scene, and the wall time of the full predicate
// table of each example problem given on the command line. Prints medians of repeated runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gtamp/collision/collision_world.hpp"
#include "gtamp/motion/motion_planner.hpp"
#include "gtamp/predicates/predicates.hpp"
#include "gtamp/problem/scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct RobotCase {
  std::string name, urdf;
  gtamp::MeshGeometry meshes = gtamp::MeshGeometry::kConvexHull;
};

/// A robot in a clutter of 12 boxes within its reach.
gtamp::CollisionWorld make_clutter(const std::shared_ptr<const gtamp::RobotModel>& model, gtamp::Rng& rng,
                                   gtamp::MeshGeometry meshes) {
  gtamp::CollisionWorld world(0.005, meshes);
  world.add_robot("R", model, gtamp::Pose3::Identity());
  const double reach = model->has_planar_base() ? 3.0 : 1.2;
  world.add_object("floor", gtamp::Shape::box({8, 8, 0.1}), gtamp::make_pose({0, 0, -0.06}, {0, 0, 0}), false);
  // Boxes that would overlap the robot standing at mid-range are drawn again, so that the
  // robot's own frame (the bolter's machine body, say) is never buried in clutter.
  Eigen::VectorXd lo, hi;
  model->finite_bounds(lo, hi, {-0.5, -0.5}, {0.5, 0.5});
  const Eigen::VectorXd mid = 0.5 * (lo + hi);
  const auto cube = gtamp::Shape::box({0.08, 0.08, 0.08});
  for (int i = 0; i < 12; ++i) {
    gtamp::Pose3 pose;
    for (int attempt = 0; attempt < 100; ++attempt) {
      pose = gtamp::make_pose({rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(0.05, reach)},
                              {0, 0, 0});
      if (!world.robot_touches(0, mid, cube.inflated(0.05), pose, false)) break;
    }
    world.add_object("b" + std::to_string(i), cube, pose, true);
  }
  return world;
}

void bench_robot(const RobotCase& rc) {
  const auto model = gtamp::RobotModel::load(rc.urdf, "tool0");
  gtamp::Rng rng(11);
  gtamp::CollisionWorld world = make_clutter(model, rng, rc.meshes);
  Eigen::VectorXd lo, hi;
  model->finite_bounds(lo, hi, {-3, -3}, {3, 3});
  auto random_q = [&] {
    Eigen::VectorXd q(model->dof());
    for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
    return q;
  };
  const auto all = world.all_objects();

  std::vector<double> checks_per_s, ik_per_s, plans_per_s;
  int ik_ok = 0, ik_total = 0, plan_ok = 0, plan_total = 0, query_count = 0;
  for (int rep = 0; rep < 3; ++rep) {
    std::vector<Eigen::VectorXd> qs;
    for (int i = 0; i < 2000; ++i) qs.push_back(random_q());
    auto t0 = Clock::now();
    int collisions = 0;
    for (const auto& q : qs) collisions += world.robot_collides(0, q, all);
    checks_per_s.push_back(qs.size() / seconds_since(t0));

    gtamp::IkOptions options;
    options.lower = lo, options.upper = hi;
    options.max_solutions = 1;
    t0 = Clock::now();
    for (int i = 0; i < 50; ++i) {
      const auto target = model->tool_pose(random_q());
      ik_ok += !model->inverse_kinematics(target, options, rng).empty();
      ++ik_total;
    }
    ik_per_s.push_back(50 / seconds_since(t0));

    std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> queries;
    // Random pairs of collision-free configurations (bounded: a long robot in clutter has few).
    for (int attempt = 0; attempt < 20000 && queries.size() < 10; ++attempt) {
      const auto a = random_q(), b = random_q();
      if (!world.robot_collides(0, a, all) && !world.robot_collides(0, b, all)) queries.emplace_back(a, b);
    }
    if (queries.empty()) continue;
    t0 = Clock::now();
    for (const auto& [a, b] : queries) {
      gtamp::MotionRequest request;
      request.start = a;
      request.goals = {b};
      request.obstacles = all;
      request.lower = lo, request.upper = hi;
      request.deadline = gtamp::Deadline::in(1.0);
      request.seed = rng.fork();
      plan_ok += gtamp::plan_motion(world, request).solved();
      ++plan_total;
    }
    plans_per_s.push_back(queries.size() / seconds_since(t0));
    query_count += static_cast<int>(queries.size());
    (void)collisions;
  }
  std::printf("| %-18s | %3d | %12.0f | %10.0f (%3.0f%% solved) | %10.1f (%3.0f%% solved) |\n", rc.name.c_str(),
              model->dof(), median(checks_per_s), median(ik_per_s), 100.0 * ik_ok / ik_total, median(plans_per_s),
              plan_total ? 100.0 * plan_ok / plan_total : 0.0);
  if (query_count < 30)
    std::printf("|   (%s: only %d valid start/goal pairs found in clutter) | | | | |\n", rc.name.c_str(), query_count);
  std::fflush(stdout);
}

/// Closed-form (OPW) against numeric IK on the same reachable poses: solves per second and the
/// share of poses solved, for every solution and for the first.
void bench_ik(const std::string& name, const std::string& urdf) {
  const auto model = gtamp::RobotModel::load(urdf, "tool0");
  Eigen::VectorXd lo, hi;
  model->finite_bounds(lo, hi, {-3, -3}, {3, 3});
  gtamp::Rng rng(17);
  std::vector<gtamp::Pose3> targets;
  for (int i = 0; i < 500; ++i) {
    Eigen::VectorXd q(model->dof());
    for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(lo[j], hi[j]);
    targets.push_back(model->tool_pose(q));
  }
  for (bool analytic : {true, false}) {
    if (analytic && !model->has_analytic_ik()) continue;
    for (int max_solutions : {1, 8}) {
      gtamp::IkOptions options;
      options.lower = lo, options.upper = hi;
      options.max_solutions = max_solutions;
      options.analytic = analytic;
      int solved = 0;
      std::size_t solutions = 0;
      const auto t0 = Clock::now();
      for (const auto& target : targets) {
        const auto found = model->inverse_kinematics(target, options, rng);
        solved += !found.empty();
        solutions += found.size();
      }
      const double s = seconds_since(t0);
      std::printf("| %-28s | %-18s | %d | %10.0f | %5.1f%% | %4.2f |\n", name.c_str(),
                  analytic ? "closed form (OPW)" : "damped Newton", max_solutions, targets.size() / s,
                  100.0 * solved / targets.size(), static_cast<double>(solutions) / targets.size());
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = GTAMP_SOURCE_DIR;
  if (!std::getenv("GTAMP_PACKAGE_PATH")) setenv("GTAMP_PACKAGE_PATH", (root + "/robots/vendor").c_str(), 1);
  const std::string vendor_abb = root + "/robots/vendor/abb_irb1600_support/urdf/irb1600_8_145.urdf";
  std::printf("## Foundation micro-benchmark (medians of 3 repetitions; motion queries capped at 1 s)\n\n");
  std::printf(
      "| robot              | dof | checks/s     | IK solves/s (first solution) | motion plans/s (RRTConnect+simplify, "
      "12 boxes) |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const RobotCase& rc : {RobotCase{"Kinova Gen2 6-DOF", root + "/robots/kinova_gen2_6dof.urdf"},
                              RobotCase{"ABB IRB 1600", root + "/robots/abb_irb1600.urdf"},
                              RobotCase{"IRB 1600 meshes, hulls", vendor_abb, gtamp::MeshGeometry::kConvexHull},
                              RobotCase{"IRB 1600 meshes, BVH", vendor_abb, gtamp::MeshGeometry::kTriangles},
                              RobotCase{"roof bolter", root + "/robots/roof_bolter.urdf"},
                              RobotCase{"mobile base", root + "/robots/mobile_base.urdf"}})
    bench_robot(rc);

  std::printf("\n## IK on the same 500 reachable poses (random configurations within the limits)\n\n");
  std::printf(
      "| robot | solver | solutions wanted | solves/s | poses solved | solutions per pose "
      "|\n|---|---|---|---|---|---|\n");
  bench_ik("ABB IRB 1600 (primitives)", root + "/robots/abb_irb1600.urdf");
  bench_ik("IRB 1600-8/1.45 (vendor)", vendor_abb);
  bench_ik("Kinova Gen2 (no closed form)", root + "/robots/kinova_gen2_6dof.urdf");

  if (argc > 1) {
    std::printf("\n## Predicate table wall time (median of 3 runs, one thread per robot)\n\n");
    std::printf(
        "| problem | robots | movable | true predicates | median s | min s | max s |\n|---|---|---|---|---|---|---|\n");
  }
  for (int a = 1; a < argc; ++a) {
    const auto scene = gtamp::Scene::load(argv[a]);
    std::vector<double> times;
    int count = 0;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = Clock::now();
      const auto table = gtamp::compute_predicates(scene, gtamp::Deadline::in(600));
      times.push_back(seconds_since(t0));
      count = table.reachable_pick_size() + table.reachable_place_size() + table.occludes_pick_size() +
              table.occludes_goal_place_size() + table.enable_goal_handover_size();
    }
    std::printf("| %s | %zu | %zu | %d | %.3f | %.3f | %.3f |\n", argv[a], scene.robots().size(),
                scene.movable_objects().size(), count, median(times), *std::min_element(times.begin(), times.end()),
                *std::max_element(times.begin(), times.end()));
    std::fflush(stdout);
  }
  return 0;
}
