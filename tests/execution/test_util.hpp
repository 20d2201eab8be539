#pragma once
// Scenes and hand-built plans shared by the execution tests.
#include <string>
#include <vector>

#include "gtamp.pb.h"
#include "gtamp/problem/scene.hpp"

namespace gtamp::test {

inline std::string example(const std::string& name) { return std::string(GTAMP_SOURCE_DIR) + "/examples/" + name; }

/// roof_bolting_1 with a second ABB arm "R3" (a copy of R1 1.5 m further along x).
inline Scene two_arm_scene() {
  proto::Problem p;
  read_json_file(example("roof_bolting_1.json"), p);
  auto* r3 = p.add_robots();
  *r3 = p.robots(0);
  r3->set_name("R3");
  r3->mutable_base_pose()->set_xyz(0, p.robots(0).base_pose().xyz(0) + 1.5);
  return Scene::from_proto(p, example("roof_bolting_1.json"), std::string(GTAMP_SOURCE_DIR) + "/examples");
}

inline void add_waypoint(proto::Trajectory& t, double time, const std::vector<double>& q,
                         const std::vector<double>& v = {}) {
  auto* w = t.add_waypoints();
  w->set_time(time);
  for (double x : q) w->add_positions(x);
  for (double x : v) w->add_velocities(x);
}

inline proto::Trajectory& add_motion(proto::TimeStep& step, const Scene& scene, const std::string& robot) {
  auto* m = step.add_motions();
  m->set_robot(robot);
  for (const auto& j : scene.robots()[scene.find_robot(robot)].model->joints())
    m->mutable_trajectory()->add_joint_names(j.name);
  return *m->mutable_trajectory();
}

}  // namespace gtamp::test
