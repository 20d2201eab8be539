// `gtamp export` through the built binary: error exits and an end-to-end run from planning
// the tiny example to files in all formats.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "gtamp/execution/plan_clock.hpp"
#include "gtamp/problem/scene.hpp"
#include "rapid_check.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kExe = GTAMP_EXE;
const std::string kExamples = std::string(GTAMP_SOURCE_DIR) + "/examples/";

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

fs::path temp_dir(const std::string& tag) {
  const auto dir = fs::temp_directory_path() / ("gtamp_export_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

Result run(const std::string& args) {
  const auto log = temp_dir("log") / "out.txt";
  const std::string cmd = kExe + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(log)};
  fs::remove_all(log.parent_path());
  return r;
}

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

gtamp::execution::PlanClock clock_of(const std::string& problem, const std::string& plan_path) {
  const auto scene = gtamp::Scene::load(problem);
  gtamp::proto::Plan plan;
  gtamp::read_json_file(plan_path, plan);
  return gtamp::execution::PlanClock(scene, plan);
}

}  // namespace

TEST(ExportCli, WrongFormatListsTheFormats) {
  const auto dir = temp_dir("format");
  const Result r =
      run("export " + kExamples + "tiny.json " + kExamples + "tiny_plan.json --format ros -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("csv, trajectory-json, rapid"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(ExportCli, PlanOfAnotherProblem) {
  const auto dir = temp_dir("other");
  const Result r = run("export " + kExamples + "roof_bolting_1.json " + kExamples + "tiny_plan.json --format csv -o " +
                       dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the plan does not belong to this problem"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(ExportCli, UnwritableFolderIsNamed) {
  const Result r = run("export " + kExamples + "tiny.json " + kExamples + "tiny_plan.json --format csv -o /proc/x");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/x"), std::string::npos) << r.output;
}

TEST(ExportCli, RapidWithoutAnAbbArm) {
  const auto dir = temp_dir("rapid");
  const Result r =
      run("export " + kExamples + "tiny.json " + kExamples + "tiny_plan.json --format rapid -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no robot"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// Plans tiny.json in process, then exports every format that applies.
TEST(ExportCli, PlanThenExportEndToEnd) {
  const auto dir = temp_dir("e2e");
  const std::string plan = (dir / "plan.json").string();
  const Result p = run("plan " + kExamples + "tiny.json --in-process -q --first --budget 60 -o " + plan);
  ASSERT_EQ(p.code, 0) << p.output;
  const std::string io = kExamples + "tiny.json " + plan;

  const Result csv = run("export " + io + " --format csv --rate 20 -o " + (dir / "csv").string());
  ASSERT_EQ(csv.code, 0) << csv.output;
  const std::string r1 = read(dir / "csv" / "R1.csv");
  EXPECT_EQ(r1.substr(0, r1.find('\n')), "time,base_planar/x,base_planar/y,base_planar/yaw,lift");
  const double duration = clock_of(kExamples + "tiny.json", plan).duration();
  EXPECT_GT(duration, 0.0);
  EXPECT_EQ(line_count(r1), static_cast<std::size_t>(std::floor(duration * 20 + 1e-9)) + 2);  // + header
  const std::string events = read(dir / "csv" / "events.csv");
  EXPECT_EQ(events.substr(0, events.find('\n')), "time,robot,event,object");
  EXPECT_NE(events.find(",R1,pick,B1"), std::string::npos) << events;
  EXPECT_NE(events.find(",R1,place,B1"), std::string::npos) << events;

  const Result json = run("export " + io + " --format trajectory-json -o " + (dir / "json").string());
  ASSERT_EQ(json.code, 0) << json.output;
  google::protobuf::Struct s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(read(dir / "json" / "R1.json"), &s).ok());
  EXPECT_GE(s.fields().at("points").list_value().values_size(), 2);
  EXPECT_EQ(s.fields().at("events").list_value().values_size(), 2);

  // tiny has no ABB arm; a six-axis arm named explicitly is needed, and R1 is not one.
  const Result rapid = run("export " + io + " --format rapid --rapid-robots R1 -o " + (dir / "rapid").string());
  EXPECT_EQ(rapid.code, 2) << rapid.output;
  fs::remove_all(dir);
}

// Plans roof bolting scenario 2 (the ABB arm hands the bolt to the bolter) and exports the
// arm's RAPID module.
TEST(ExportCli, PlanThenExportRapidEndToEnd) {
  const auto dir = temp_dir("rapid_e2e");
  const std::string problem = kExamples + "roof_bolting_2.json";
  const std::string plan = (dir / "plan.json").string();
  const Result p = run("plan " + problem + " --in-process -q --first --budget 120 -o " + plan);
  ASSERT_EQ(p.code, 0) << p.output;
  const Result r = run("export " + problem + " " + plan + " --format rapid -o " + (dir / "rapid").string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "rapid" / "R1.mod"));
  EXPECT_FALSE(fs::exists(dir / "rapid" / "R2.mod"));  // the bolter is no ABB arm
  const auto scene = gtamp::Scene::load(problem);
  std::vector<double> lo, hi;
  for (const auto& j : scene.robots()[0].model->joints()) {
    lo.push_back(j.lower * 180 / std::numbers::pi);
    hi.push_back(j.upper * 180 / std::numbers::pi);
  }
  const std::string mod = read(dir / "rapid" / "R1.mod");
  EXPECT_EQ(gtamp::test::check_rapid(mod, lo, hi), std::vector<std::string>{}) << mod;
  for (const char* call : {"GripperClose \"M1\";", "GripperOpen \"M1\";", "MoveAbsJ jt1\\NoEOffs, v1000\\T:="})
    EXPECT_NE(mod.find(call), std::string::npos) << call << "\n" << mod;
  const Result csv = run("export " + problem + " " + plan + " --format csv -o " + (dir / "csv").string());
  ASSERT_EQ(csv.code, 0) << csv.output;
  const double duration = clock_of(problem, plan).duration();
  for (const char* robot : {"R1.csv", "R2.csv"})
    EXPECT_EQ(line_count(read(dir / "csv" / robot)), static_cast<std::size_t>(std::floor(duration * 100 + 1e-9)) + 2)
        << robot;
  fs::remove_all(dir);
}

// A timed plan (step times, duration, zero velocities at every waypoint): the CSV follows the
// Hermite ease between waypoints rather than the straight line, and the JSON keeps the times.
TEST(ExportCli, TimedPlanWithVelocities) {
  const auto dir = temp_dir("timed");
  gtamp::proto::Plan plan;
  gtamp::read_json_file(kExamples + "tiny_plan.json", plan);
  auto* step = plan.mutable_steps(0);
  step->set_start_time(0);
  step->set_end_time(160);
  plan.set_duration_s(160);
  // Twice as slow: a Hermite ease peaks at 1.5 times the straight line's speed, which the
  // hand-written plan already takes to the lift's limit.
  for (auto& wp : *step->mutable_motions(0)->mutable_trajectory()->mutable_waypoints()) {
    wp.set_time(2 * wp.time());
    for (int i = 0; i < wp.positions_size(); ++i) wp.add_velocities(0);
  }
  for (auto& a : *step->mutable_actions()) a.set_pick_time(2 * a.pick_time()), a.set_place_time(2 * a.place_time());
  const std::string path = (dir / "timed.json").string();
  gtamp::write_json_file(path, plan);
  const std::string io = kExamples + "tiny.json " + path;
  const Result csv = run("export " + io + " --format csv --rate 4 -o " + (dir / "csv").string());
  ASSERT_EQ(csv.code, 0) << csv.output;
  const std::string rows = read(dir / "csv" / "R1.csv");
  EXPECT_EQ(line_count(rows), 160u * 4 + 1 + 1);
  // x goes 0 -> 0.985 in 6 s; at 1.5 s (u = 1/4) Hermite gives 0.985 * (3u^2 - 2u^3) = 0.1539.
  EXPECT_NE(rows.find("\n1.500000,0.153906,0.000000,0.000000,0.330000\n"), std::string::npos) << rows.substr(0, 200);
  const Result json = run("export " + io + " --format trajectory-json -o " + (dir / "json").string());
  ASSERT_EQ(json.code, 0) << json.output;
  google::protobuf::Struct s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(read(dir / "json" / "R1.json"), &s).ok());
  const auto& points = s.fields().at("points").list_value();
  ASSERT_EQ(points.values_size(), 8);
  EXPECT_DOUBLE_EQ(points.values(7).struct_value().fields().at("time_from_start").number_value(), 160.0);
  fs::remove_all(dir);
}
