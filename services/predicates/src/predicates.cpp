#include "gtamp/predicates/predicates.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>

#include "gtamp/manipulation/manipulator.hpp"

namespace gtamp {
namespace {

/// Placements tried with motion planning per phase; IK failures do not count.
constexpr int kPlacementsPlanned = 3;
/// Handover configurations tried with motion planning per (object, grasp, point).
constexpr int kHandoverConfigsPlanned = 6;

struct Reach {
  bool reachable = false;
  std::vector<int> occluders;
};

class RobotPredicateComputer {
 public:
  RobotPredicateComputer(const Scene& scene, int robot, const Deadline& deadline)
      : scene_(scene),
        robot_(robot),
        deadline_(deadline),
        m_(scene, mix_seed(scene.settings().seed, static_cast<std::uint64_t>(robot))),
        all_(m_.world().all_objects()),
        fixed_(m_.world().fixed_objects()),
        home_(scene.robots().at(robot).home) {}

  // The fixed-objects-only query runs first: when it fails the all-objects one must fail
  // too, and when its path happens to miss every movable object it already is the
  // all-objects answer. Only otherwise is the all-objects query run (Sec. 4.1 order of
  // preference, fewer motion-planning calls).
  Reach pick(int object, const GraspInfo& grasp) {
    const Pose3& pose = scene_.objects()[object].pose;
    const ObstacleSet others = without(all_, object);
    const auto fixed_configs = m_.grasp_configurations(robot_, object, pose, grasp, fixed_);
    if (fixed_configs.empty()) return {};
    const MotionResult r = m_.move(robot_, home_, fixed_configs, fixed_, std::nullopt, deadline_, {}, object);
    if (!r.solved()) return {};
    Reach reach{true, m_.sweep(robot_, r.path, std::nullopt).objects_overlapping(m_.world(), others)};
    if (reach.occluders.empty()) return reach;
    // The same IK solutions, kept where they are also free of the movable objects.
    std::vector<Eigen::VectorXd> configs;
    const Carried held = Manipulator::carried(object, grasp);
    for (const auto& q : fixed_configs)
      if (!m_.world().robot_collides(robot_, q, others, held)) configs.push_back(q);
    if (!configs.empty() && m_.move(robot_, home_, configs, others, std::nullopt, deadline_, {}, object).solved())
      reach.occluders.clear();
    return reach;
  }

  Reach place(int object, int region, const GraspInfo& grasp) {
    const ObstacleSet others = without(all_, object);
    const Carried held = Manipulator::carried(object, grasp);
    const int samples = scene_.settings().placement_samples;
    // Tries placements free of `obstacles`; returns the first reached with what it hits.
    auto attempt = [&](const ObstacleSet& obstacles) -> Reach {
      int planned = 0;
      for (const Pose3& p : m_.sample_placements(object, region, obstacles, samples, nullptr, 4 * samples)) {
        if (planned >= kPlacementsPlanned || deadline_.expired()) break;
        auto configs = m_.grasp_configurations(robot_, object, p, grasp, obstacles);
        if (configs.empty()) continue;
        ++planned;
        const MotionResult r = m_.move(robot_, home_, configs, obstacles, held, deadline_);
        if (!r.solved()) continue;
        SweptVolume volume = m_.sweep(robot_, r.path, held);
        volume.add(scene_.objects()[object].shape, p);
        return {true, volume.objects_overlapping(m_.world(), others)};
      }
      return {};
    };
    Reach reach = attempt(fixed_);
    if (!reach.reachable || reach.occluders.empty()) return reach;
    if (attempt(others).reachable) reach.occluders.clear();
    return reach;
  }

  std::vector<Eigen::VectorXd> handover(int object, int point, const GraspInfo& grasp) {
    const Carried held = Manipulator::carried(object, grasp);
    auto configs = m_.grasp_configurations(robot_, object, scene_.handover_points()[point].object_pose, grasp, fixed_);
    std::vector<Eigen::VectorXd> reached;
    for (int k = 0; k < std::min<int>(configs.size(), kHandoverConfigsPlanned); ++k)
      if (m_.move(robot_, home_, {configs[k]}, fixed_, held, deadline_).solved()) reached.push_back(configs[k]);
    return reached;
  }

 private:
  static ObstacleSet without(ObstacleSet set, int object) { return set.remove(object), set; }

  const Scene& scene_;
  int robot_;
  Deadline deadline_;
  Manipulator m_;
  ObstacleSet all_, fixed_;
  Eigen::VectorXd home_;
};

}  // namespace

proto::PredicateTable robot_predicates(const Scene& scene, int robot, const Deadline& deadline) {
  const auto start = std::chrono::steady_clock::now();
  proto::PredicateTable table;
  table.set_problem(scene.problem().name());
  RobotPredicateComputer computer(scene, robot, deadline);
  const std::string& robot_name = scene.robots()[robot].name;
  for (int object : scene.movable_objects()) {
    const std::string& name = scene.objects()[object].name;
    const int goal_region = scene.goal_region(object);
    const int region = goal_region >= 0 ? goal_region : scene.initial_region(object);
    for (const GraspInfo& grasp : scene.grasps(robot, object)) {
      if (deadline.expired()) break;
      const Reach pick = computer.pick(object, grasp);
      if (pick.reachable) {
        auto* p = table.add_reachable_pick();
        p->set_object(name), p->set_robot(robot_name), p->set_grasp(grasp.name);
        for (int o : pick.occluders) {
          if (!scene.objects()[o].movable) continue;  // only movable objects can be moved out of the way
          auto* occ = table.add_occludes_pick();
          occ->set_occluder(scene.objects()[o].name), occ->set_object(name), occ->set_robot(robot_name),
              occ->set_grasp(grasp.name);
        }
      }
      if (region >= 0) {
        const Reach place = computer.place(object, region, grasp);
        if (place.reachable) {
          auto* p = table.add_reachable_place();
          p->set_object(name), p->set_region(scene.regions()[region].name), p->set_robot(robot_name),
              p->set_grasp(grasp.name);
          // Place occlusions are only computed for goal pairs (Sec. 4.1).
          for (int o : goal_region >= 0 ? place.occluders : std::vector<int>{}) {
            if (!scene.objects()[o].movable) continue;
            auto* occ = table.add_occludes_goal_place();
            occ->set_occluder(scene.objects()[o].name), occ->set_object(name),
                occ->set_region(scene.regions()[region].name), occ->set_robot(robot_name), occ->set_grasp(grasp.name);
          }
        }
      }
      if (goal_region >= 0)
        for (int point : scene.handovers_for(object)) {
          const auto configs = computer.handover(object, point, grasp);
          if (configs.empty()) continue;
          auto* h = table.add_handover_reach();
          h->set_object(name), h->set_robot(robot_name), h->set_grasp(grasp.name),
              h->set_handover_point(scene.handover_points()[point].name);
          for (const auto& q : configs)
            h->add_configurations()->mutable_positions()->Add(q.data(), q.data() + q.size());
        }
    }
  }
  (*table.mutable_robot_seconds())[robot_name] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return table;
}

proto::PredicateTable merge_predicates(const Scene& scene, const std::vector<proto::PredicateTable>& per_robot) {
  proto::PredicateTable merged;
  merged.set_problem(scene.problem().name());
  for (const auto& t : per_robot) {
    proto::PredicateTable copy = t;
    copy.clear_problem();
    merged.MergeFrom(copy);
  }
  CollisionWorld world = scene.make_world(scene.settings().collision_margin);
  auto to_vector = [](const proto::Configuration& c) {
    return Eigen::Map<const Eigen::VectorXd>(c.positions().data(), c.positions_size()).eval();
  };
  const auto& reach = merged.handover_reach();
  for (const auto& a : reach)
    for (const auto& b : reach) {
      if (a.object() != b.object() || a.handover_point() != b.handover_point() || a.robot() == b.robot()) continue;
      const int ra = scene.find_robot(a.robot()), rb = scene.find_robot(b.robot());
      const int object = scene.find_object(a.object());
      const GraspInfo* ga = scene.find_grasp(ra, object, a.grasp());
      const GraspInfo* gb = scene.find_grasp(rb, object, b.grasp());
      if (ra < 0 || rb < 0 || !ga || !gb) continue;
      bool feasible = false;
      for (const auto& ca : a.configurations()) {
        for (const auto& cb : b.configurations()) {
          const Eigen::VectorXd qa = to_vector(ca), qb = to_vector(cb);
          // At the transfer the object is in both grippers: it may touch only those.
          const Carried held = Manipulator::carried(object, *ga);
          const Pose3 held_pose = world.carried_pose(ra, qa, held);
          if (!world.robots_collide(ra, qa, std::nullopt, rb, qb, std::nullopt) &&
              !world.robot_self_collides(ra, qa, held) &&
              !world.robot_touches(rb, qb, scene.objects()[object].shape, held_pose, true)) {
            feasible = true;
            break;
          }
        }
        if (feasible) break;
      }
      if (!feasible) continue;
      auto* h = merged.add_enable_goal_handover();
      h->set_object(a.object()), h->set_pick_robot(a.robot()), h->set_pick_grasp(a.grasp()),
          h->set_place_robot(b.robot()), h->set_place_grasp(b.grasp()), h->set_handover_point(a.handover_point());
    }
  return merged;
}

proto::PredicateTable compute_predicates(const Scene& scene, const Deadline& deadline, int threads) {
  const int n = static_cast<int>(scene.robots().size());
  std::vector<proto::PredicateTable> tables(n);
  std::vector<std::thread> pool;
  std::mutex next_mutex;
  int next = 0;
  const int workers = threads <= 0 ? n : std::min(threads, n);
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (;;) {
        int robot;
        {
          std::lock_guard lock(next_mutex);
          if (next >= n) return;
          robot = next++;
        }
        tables[robot] = robot_predicates(scene, robot, deadline);
      }
    });
  for (auto& t : pool) t.join();
  return merge_predicates(scene, tables);
}

std::string format_predicates(const proto::PredicateTable& t) {
  std::ostringstream out;
  for (const auto& p : t.reachable_pick())
    out << "REACHABLEPICK(" << p.object() << ", " << p.grasp() << ", " << p.robot() << ")\n";
  for (const auto& p : t.reachable_place())
    out << "REACHABLEPLACE(" << p.object() << ", " << p.region() << ", " << p.grasp() << ", " << p.robot() << ")\n";
  for (const auto& p : t.occludes_pick())
    out << "OCCLUDESPICK(" << p.occluder() << ", " << p.object() << ", " << p.grasp() << ", " << p.robot() << ")\n";
  for (const auto& p : t.occludes_goal_place())
    out << "OCCLUDESGOALPLACE(" << p.occluder() << ", " << p.object() << ", " << p.region() << ", " << p.grasp() << ", "
        << p.robot() << ")\n";
  for (const auto& p : t.enable_goal_handover())
    out << "ENABLEGOALHANDOVER(" << p.object() << ", " << p.pick_grasp() << ", " << p.place_grasp() << ", "
        << p.pick_robot() << ", " << p.place_robot() << ") at " << p.handover_point() << "\n";
  return out.str();
}

}  // namespace gtamp
