// Forward kinematics of the robots/ URDFs against tests/kinematics/fk_reference.json, which
// fk_reference.py computes from models that do not read the URDF (DH tables, closed forms);
// and inverse kinematics round trips at the same configurations.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "gtamp/kinematics/robot_model.hpp"

namespace gtamp {
namespace {

struct Case {
  Eigen::VectorXd q;
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;  ///< from the row-major list
};

struct Reference {
  std::string urdf;  ///< relative to the source tree
  std::string tool_link;
  std::vector<std::string> joints;
  std::vector<Case> cases;
};

std::vector<Reference> load_reference() {
  const std::string path = std::string(GTAMP_SOURCE_DIR) + "/tests/kinematics/fk_reference.json";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  google::protobuf::Struct root;
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &root);
  EXPECT_TRUE(status.ok()) << path << ": " << status.ToString();
  std::vector<Reference> out;
  if (!status.ok() || !root.fields().contains("robots")) return out;
  for (const auto& robot_value : root.fields().at("robots").list_value().values()) {
    const auto& robot = robot_value.struct_value().fields();
    Reference ref;
    ref.urdf = robot.at("urdf").string_value();
    ref.tool_link = robot.at("tool_link").string_value();
    for (const auto& j : robot.at("joints").list_value().values()) ref.joints.push_back(j.string_value());
    for (const auto& case_value : robot.at("cases").list_value().values()) {
      const auto& c = case_value.struct_value().fields();
      Case k;
      const auto& q = c.at("q").list_value().values();
      k.q.resize(q.size());
      for (int i = 0; i < q.size(); ++i) k.q[i] = q[i].number_value();
      const auto& p = c.at("position").list_value().values();
      EXPECT_EQ(p.size(), 3);
      for (int i = 0; i < 3 && i < p.size(); ++i) k.position[i] = p[i].number_value();
      const auto& r = c.at("rotation").list_value().values();
      EXPECT_EQ(r.size(), 9);
      for (int i = 0; i < 9 && i < r.size(); ++i) k.rotation(i / 3, i % 3) = r[i].number_value();
      ref.cases.push_back(k);
    }
    out.push_back(std::move(ref));
  }
  return out;
}

std::shared_ptr<const RobotModel> load_model(const Reference& ref) {
  return RobotModel::load(std::string(GTAMP_SOURCE_DIR) + "/" + ref.urdf, ref.tool_link);
}

TEST(FkReference, CoversTheFourRobots) {
  const auto refs = load_reference();
  std::vector<std::string> urdfs;
  for (const auto& r : refs) {
    urdfs.push_back(r.urdf);
    EXPECT_FALSE(r.cases.empty()) << r.urdf;
  }
  for (const std::string expected : {"robots/kinova_gen2_6dof.urdf", "robots/abb_irb1600.urdf",
                                     "robots/roof_bolter.urdf", "robots/mobile_base.urdf"})
    EXPECT_NE(std::find(urdfs.begin(), urdfs.end(), expected), urdfs.end()) << expected;
}

TEST(FkReference, ForwardKinematicsMatches) {
  for (const auto& ref : load_reference()) {
    SCOPED_TRACE(ref.urdf);
    const auto model = load_model(ref);
    // The coordinate order is the one the reference was computed for.
    ASSERT_EQ(model->dof(), static_cast<int>(ref.joints.size()));
    for (int i = 0; i < model->dof(); ++i) EXPECT_EQ(model->joints()[i].name, ref.joints[i]);
    EXPECT_EQ(model->link_names()[model->tool_link()], ref.tool_link);
    for (std::size_t c = 0; c < ref.cases.size(); ++c) {
      const Case& k = ref.cases[c];
      ASSERT_EQ(k.q.size(), model->dof());
      const Pose3 tool = model->tool_pose(k.q);
      EXPECT_LT((tool.translation() - k.position).cwiseAbs().maxCoeff(), 1e-6)
          << "case " << c << " q " << k.q.transpose() << "\n got " << tool.translation().transpose() << "\nwant "
          << k.position.transpose();
      EXPECT_LT((tool.linear() - k.rotation).cwiseAbs().maxCoeff(), 1e-6)
          << "case " << c << " q " << k.q.transpose() << "\n got\n"
          << tool.linear() << "\nwant\n"
          << k.rotation;
    }
  }
}

/// Whether `q` lies inside every bounded joint's limits.
bool within_limits(const RobotModel& model, const Eigen::VectorXd& q) {
  for (int i = 0; i < model.dof(); ++i) {
    const auto& j = model.joints()[i];
    if (j.is_bounded() && (q[i] < j.lower - 1e-9 || q[i] > j.upper + 1e-9)) return false;
  }
  return true;
}

TEST(FkReference, InverseKinematicsRoundTrip) {
  for (const auto& ref : load_reference()) {
    SCOPED_TRACE(ref.urdf);
    const auto model = load_model(ref);
    ASSERT_EQ(model->dof(), static_cast<int>(ref.joints.size()));
    for (std::size_t c = 0; c < ref.cases.size(); ++c) {
      const Case& k = ref.cases[c];
      // Only configurations inside the limits are guaranteed to have a solution.
      const bool inside = within_limits(*model, k.q);
      const Pose3 target = model->tool_pose(k.q);
      Rng rng(1000 + c);
      IkOptions options;
      if (model->has_planar_base()) {  // keep the base near the target
        model->finite_bounds(options.lower, options.upper, k.q.head<2>().array() - 2.0, k.q.head<2>().array() + 2.0);
      }
      const auto solutions = model->inverse_kinematics(target, options, rng);
      if (inside) {
        EXPECT_FALSE(solutions.empty()) << "case " << c << " q " << k.q.transpose();
      }
      for (const auto& s : solutions) {
        const Pose3 reached = model->tool_pose(s);
        EXPECT_LT(translation_error(reached, target), 1e-4) << "case " << c << " solution " << s.transpose();
        EXPECT_LT(rotation_error(reached, target), 1e-3) << "case " << c << " solution " << s.transpose();
        for (int i = 0; i < model->dof(); ++i) {
          const Joint& j = model->joints()[i];
          if (!j.is_bounded()) continue;
          EXPECT_GE(s[i], j.lower) << "case " << c << " joint " << j.name;
          EXPECT_LE(s[i], j.upper) << "case " << c << " joint " << j.name;
        }
      }
      std::cout << ref.urdf << " case " << c << ": " << solutions.size() << " IK solutions"
                << (inside ? "" : " (reference q outside the limits)") << "\n";
    }
  }
}

// Regression: the KDL NR_JL solver took full pseudo-inverse steps, which from a random seed
// mostly jumped about between the joint limits for all 40 iterations: for the Kinova arm
// 9 of these 80 single random restarts converged (11%), and most of the predicate time
// went into failing restarts. The damped solver converges from 17 of them.
TEST(FkReference, SingleRandomRestartsConvergeOften) {
  for (const auto& ref : load_reference()) {
    SCOPED_TRACE(ref.urdf);
    const auto model = load_model(ref);
    int tried = 0, converged = 0;
    for (std::size_t c = 0; c < ref.cases.size(); ++c) {
      const Case& k = ref.cases[c];
      const bool inside = within_limits(*model, k.q);
      if (!inside) continue;
      const Pose3 target = model->tool_pose(k.q);
      IkOptions options;
      options.restarts = 1;
      options.max_solutions = 1;
      if (model->has_planar_base())
        model->finite_bounds(options.lower, options.upper, k.q.head<2>().array() - 2.0, k.q.head<2>().array() + 2.0);
      for (int s = 0; s < 20; ++s) {
        Rng rng(7000 + 31 * c + s);
        ++tried;
        converged += !model->inverse_kinematics(target, options, rng).empty();
      }
    }
    ASSERT_GT(tried, 0);
    const double rate = static_cast<double>(converged) / tried;
    std::cout << ref.urdf << ": " << converged << "/" << tried << " single random restarts converged\n";
    EXPECT_GE(rate, 0.18) << ref.urdf;
  }
}

}  // namespace
}  // namespace gtamp
