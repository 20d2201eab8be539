// `gtamp render`: the SVG has its title, labels and legend, --no-roadmap leaves the roadmap
// out, and -o X.png writes a PNG (through rsvg-convert).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gtamp/navigation/planner.hpp"
#include "gtamp/navigation/problem.hpp"
#include "gtamp/navigation/render.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kMap = std::string(GTAMP_SOURCE_DIR) + "/examples/navigation/scenario6_four_robots.yaml";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Planned {
  gtamp::proto::NavigationProblem problem;
  gtamp::proto::NavigationPlan plan;
};

const Planned& planned() {
  static const Planned p = [] {
    Planned out;
    out.problem = gtamp::nav::load_navigation_problem(kMap, 1);
    const auto r = gtamp::nav::plan_navigation(out.problem, {});
    EXPECT_TRUE(r.found) << r.message;
    out.plan = r.plan;
    return out;
  }();
  return p;
}

TEST(Render, TitleLabelsLegendAndArrows) {
  const auto& p = planned();
  const std::string svg = gtamp::nav::render_svg(p.problem, &p.plan);
  EXPECT_NE(svg.find("class=\"title\""), std::string::npos);
  EXPECT_NE(svg.find("makespan"), std::string::npos);
  EXPECT_NE(svg.find("sum of costs"), std::string::npos);
  EXPECT_NE(svg.find("class=\"legend\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"arrow\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"roadmap\""), std::string::npos);
  for (const auto& r : p.problem.robots()) {
    EXPECT_NE(svg.find(">" + r.name() + "</text>"), std::string::npos) << r.name() << " at its start";
    EXPECT_NE(svg.find(">" + r.name() + " end</text>"), std::string::npos) << r.name() << " at its end";
  }
  for (const auto& g : p.problem.goals()) EXPECT_NE(svg.find(">" + g.name() + ": "), std::string::npos) << g.name();
  if (p.plan.regions_size() > 0) {
    EXPECT_NE(svg.find(">region 0"), std::string::npos);
  }
  // Okabe-Ito colours, one per robot.
  EXPECT_NE(svg.find("#E69F00"), std::string::npos);
  EXPECT_NE(svg.find("#56B4E9"), std::string::npos);
}

TEST(Render, NoRoadmapLeavesItOut) {
  const auto& p = planned();
  gtamp::nav::RenderOptions o;
  o.roadmap = false;
  const std::string svg = gtamp::nav::render_svg(p.problem, &p.plan, o);
  EXPECT_EQ(svg.find("class=\"roadmap\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"path\""), std::string::npos);
}

TEST(Render, MapWithoutPlan) {
  const auto& p = planned();
  const std::string svg = gtamp::nav::render_svg(p.problem, nullptr);
  EXPECT_NE(svg.find("class=\"legend\""), std::string::npos);
  EXPECT_EQ(svg.find("makespan"), std::string::npos);
}

TEST(Render, CommandLineWritesSvgAndPng) {
  const fs::path dir = fs::temp_directory_path() / ("gtamp_render_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string exe = GTAMP_EXE;
  const std::string plan = (dir / "plan.json").string();
  ASSERT_EQ(std::system((exe + " nav plan " + kMap + " -q -o " + plan + " > /dev/null").c_str()), 0);
  ASSERT_EQ(
      std::system((exe + " render " + kMap + " " + plan + " --no-roadmap -o " + (dir / "m.svg").string()).c_str()), 0);
  const std::string svg = read(dir / "m.svg");
  EXPECT_NE(svg.find("class=\"legend\""), std::string::npos);
  EXPECT_EQ(svg.find("class=\"roadmap\""), std::string::npos);
  ASSERT_EQ(std::system((exe + " render " + kMap + " " + plan + " -o " + (dir / "m.png").string()).c_str()), 0);
  const std::string png = read(dir / "m.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_FALSE(fs::exists(dir / "m.png.tmp.svg"));
  fs::remove_all(dir);
}

}  // namespace
