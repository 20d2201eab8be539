// A robot URDF: model built (every mesh it names served as a small cube), then forward and
// inverse kinematics of its chain. Any input must end in a model or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/kinematics/robot_model.hpp"

namespace {

const char* const kCube =
    "solid cube\n"
    "facet normal 0 0 -1\n outer loop\n vertex 0 0 0\n vertex 0 0.1 0\n vertex 0.1 0 0\n endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n vertex 0 0 0\n vertex 0.1 0 0\n vertex 0 0 0.1\n endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n vertex 0 0 0\n vertex 0 0 0.1\n vertex 0 0.1 0\n endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n vertex 0.1 0 0\n vertex 0 0.1 0\n vertex 0 0 0.1\n endloop\nendfacet\n"
    "endsolid cube\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gtamp::RobotSpec spec;
  spec.urdf.xml.assign(reinterpret_cast<const char*>(data), size);
  spec.urdf.name = "fuzz.urdf";
  spec.urdf.read = [](const std::string& uri) {
    if (uri.size() < 4 || uri.compare(uri.size() - 4, 4, ".stl") != 0)
      throw gtamp::InputError(uri, "", "only .stl meshes are served here");
    return std::string(kCube);
  };
  try {
    const auto model = gtamp::RobotModel::build(spec);
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(model->dof());
    const gtamp::Pose3 tool = model->tool_pose(q);
    gtamp::Rng rng(1);
    gtamp::IkOptions options;
    options.restarts = 2;
    (void)model->inverse_kinematics(tool, options, rng);
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
