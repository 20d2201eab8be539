#pragma once
/// Small inline URDFs and helpers shared by the kinematics, collision and motion tests.
#include <Eigen/Core>
#include <initializer_list>
#include <string>

#include "gtamp/core/pose.hpp"

namespace gtamp::test {

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// A pose at (x, y, z) turned by `yaw` about z.
inline Pose3 at(double x, double y, double z, double yaw = 0.0) { return make_pose({x, y, z}, {0, 0, yaw}); }

inline std::string box_link(const std::string& name, const std::string& size = "0.1 0.1 0.1",
                            const std::string& xyz = "0 0 0") {
  return "<link name='" + name + "'><collision><origin xyz='" + xyz + "'/><geometry><box size='" + size +
         "'/></geometry></collision></link>";
}

inline std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                            const std::string& xyz, const std::string& axis = "0 0 1", double lower = -3.14159,
                            double upper = 3.14159, const std::string& rpy = "0 0 0") {
  return "<joint name='" + name + "' type='revolute'><parent link='" + parent + "'/><child link='" + child +
         "'/><origin xyz='" + xyz + "' rpy='" + rpy + "'/><axis xyz='" + axis + "'/><limit lower='" +
         std::to_string(lower) + "' upper='" + std::to_string(upper) + "' effort='10' velocity='2'/></joint>";
}

inline std::string fixed(const std::string& name, const std::string& parent, const std::string& child,
                         const std::string& xyz, const std::string& rpy = "0 0 0") {
  return "<joint name='" + name + "' type='fixed'><parent link='" + parent + "'/><child link='" + child +
         "'/><origin xyz='" + xyz + "' rpy='" + rpy + "'/></joint>";
}

/// Planar two-link arm: joints j1 (at the base) and j2 (1.0 further along x), tool 0.5
/// beyond j2. Links are boxes along their length.
inline std::string two_link_arm(double lower = -3.14159, double upper = 3.14159) {
  return "<robot name='two_link'>" + box_link("base", "0.2 0.2 0.1") + box_link("link1", "1.0 0.1 0.1", "0.5 0 0") +
         box_link("link2", "0.5 0.1 0.1", "0.25 0 0") + "<link name='tool'/>" +
         revolute("j1", "base", "link1", "0 0 0", "0 0 1", lower, upper) +
         revolute("j2", "link1", "link2", "1 0 0", "0 0 1", lower, upper) +
         fixed("tool_fixed", "link2", "tool", "0.5 0 0") + "</robot>";
}

}  // namespace gtamp::test
