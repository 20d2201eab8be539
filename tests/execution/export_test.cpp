// The exporters' text: CSV rows and header, JSON shape, RAPID modules through the checker,
// and the checker rejecting broken modules.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include "gtamp/core/error.hpp"
#include "gtamp/execution/export.hpp"
#include "rapid_check.hpp"
#include "test_util.hpp"

namespace gx = gtamp::execution;
namespace fs = std::filesystem;
using gtamp::test::add_motion;
using gtamp::test::add_waypoint;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

gtamp::proto::Plan tiny_plan() {
  gtamp::proto::Plan plan;
  gtamp::read_json_file(gtamp::test::example("tiny_plan.json"), plan);
  return plan;
}

const gtamp::Scene& tiny() {
  static const gtamp::Scene scene = gtamp::Scene::load(gtamp::test::example("tiny.json"));
  return scene;
}

const gtamp::Scene& two_arms() {
  static const gtamp::Scene scene = gtamp::test::two_arm_scene();
  return scene;
}

// Two steps for the ABB arms R1 and R3 with timed (Hermite) trajectories; R3 rests in
// step 2, R1 picks M3 in step 1 and places it in step 2; the bolter R2 waits.
gtamp::proto::Plan two_arm_plan() {
  const double h = std::numbers::pi / 2;
  gtamp::proto::Plan plan;
  auto* s1 = plan.add_steps();
  s1->set_start_time(0);
  s1->set_end_time(4);
  auto& a = add_motion(*s1, two_arms(), "R1");
  add_waypoint(a, 0.5, {0, 0, 0, 0, h, h}, {0, 0, 0, 0, 0, 0});
  add_waypoint(a, 1.5, {0.3, 0.2, 0, 0, h, h}, {0.5, 0.2, 0, 0, 0, 0});
  add_waypoint(a, 2.5, {0.6, 0.3, -0.2, 0, h, h}, {0, 0, 0, 0, 0, 0});
  auto& c = add_motion(*s1, two_arms(), "R3");
  add_waypoint(c, 0, {0, 0, 0, 0, h, h}, {0, 0, 0, 0, 0, 0});
  add_waypoint(c, 3, {-0.5, 0, 0, 0, h, h}, {0, 0, 0, 0, 0, 0});
  auto* pick = s1->add_actions();
  pick->set_object("M3");
  pick->set_pick_robot("R1");
  pick->set_place_robot("R1");
  pick->set_pick_time(2.5);
  pick->set_place_time(2.5);
  auto* s2 = plan.add_steps();
  s2->set_start_time(4);
  s2->set_end_time(6);
  auto& b = add_motion(*s2, two_arms(), "R1");
  add_waypoint(b, 0, {0.6, 0.3, -0.2, 0, h, h}, {0, 0, 0, 0, 0, 0});
  add_waypoint(b, 1, {0, 0, 0, 0, h, h}, {0, 0, 0, 0, 0, 0});
  return plan;
}

std::vector<double> limits_deg(const gtamp::Scene& scene, int r, bool upper) {
  std::vector<double> out;
  for (const auto& j : scene.robots()[r].model->joints())
    out.push_back((upper ? j.upper : j.lower) * 180 / std::numbers::pi);
  return out;
}

std::string module_of(const std::string& robot) {
  const gx::PlanClock clock(two_arms(), two_arm_plan());
  const int r = two_arms().find_robot(robot);
  return gx::rapid_module(two_arms(), clock, r, {0, 2}, {"T_ROB1", "T_ROB2"});
}

std::vector<std::string> check(const std::string& module) {
  const int r = two_arms().find_robot("R1");
  return gtamp::test::check_rapid(module, limits_deg(two_arms(), r, false), limits_deg(two_arms(), r, true));
}

std::string replace_first(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST(CsvExport, HeaderAndRowCount) {
  const gx::PlanClock clock(tiny(), tiny_plan());
  ASSERT_DOUBLE_EQ(clock.duration(), 80.0);
  for (double rate : {100.0, 7.0, 0.3}) {
    const auto rows = lines(gx::robot_csv(tiny(), clock, 0, rate));
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(std::floor(80.0 * rate)) + 2) << rate;  // + header
    EXPECT_EQ(rows[0], "time,base_planar/x,base_planar/y,base_planar/yaw,lift");
    EXPECT_EQ(rows[1], "0.000000,0.000000,0.000000,0.000000,0.330000");
  }
  const auto rows = lines(gx::robot_csv(tiny(), clock, 0, 100));
  EXPECT_EQ(rows.back(), "80.000000,0.000000,0.000000,0.000000,0.330000");
  EXPECT_EQ(rows[151], "1.500000,0.492500,0.000000,0.000000,0.330000");  // halfway to x = 0.985
  EXPECT_THROW(gx::robot_csv(tiny(), clock, 0, 0.0), gtamp::InputError);
}

TEST(CsvExport, NonIntegerDurationRowCount) {
  auto plan = tiny_plan();
  plan.set_duration_s(2.345);
  const gx::PlanClock clock(tiny(), plan);
  EXPECT_EQ(lines(gx::robot_csv(tiny(), clock, 0, 10)).size(), 24u + 1);
}

TEST(CsvExport, EventsSortedWithHeader) {
  const gx::PlanClock clock(tiny(), tiny_plan());
  const auto rows = lines(gx::events_csv(tiny(), clock));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], "time,robot,event,object");
  EXPECT_EQ(rows[1], "21.000000,R1,pick,B1");
  EXPECT_EQ(rows[2], "59.000000,R1,place,B1");
}

TEST(JsonExport, JointTrajectoryShape) {
  const gx::PlanClock clock(tiny(), tiny_plan());
  google::protobuf::Struct json;
  const std::string text = gx::trajectory_json(tiny(), clock, 0);
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text, &json).ok()) << text;
  const auto& f = json.fields();
  ASSERT_EQ(f.at("joint_names").list_value().values_size(), 4);
  EXPECT_EQ(f.at("joint_names").list_value().values(3).string_value(), "lift");
  const auto& points = f.at("points").list_value();
  ASSERT_EQ(points.values_size(), 8);  // the 8 waypoints: starts at 0, ends at the duration
  double last = -1;
  for (const auto& p : points.values()) {
    const auto& pf = p.struct_value().fields();
    EXPECT_EQ(pf.at("positions").list_value().values_size(), 4);
    EXPECT_EQ(pf.at("velocities").list_value().values_size(), 4);
    EXPECT_GT(pf.at("time_from_start").number_value(), last);
    last = pf.at("time_from_start").number_value();
  }
  EXPECT_DOUBLE_EQ(last, 80.0);
  EXPECT_DOUBLE_EQ(points.values(1).struct_value().fields().at("positions").list_value().values(0).number_value(),
                   0.985);
  const auto& events = f.at("events").list_value();
  ASSERT_EQ(events.values_size(), 2);
  EXPECT_EQ(events.values(0).struct_value().fields().at("event").string_value(), "pick");
  EXPECT_DOUBLE_EQ(events.values(1).struct_value().fields().at("time").number_value(), 59.0);
}

TEST(JsonExport, MergesStepsKeepsRestsAndVelocities) {
  const gx::PlanClock clock(two_arms(), two_arm_plan());
  google::protobuf::Struct json;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(gx::trajectory_json(two_arms(), clock, 0), &json).ok());
  const auto& points = json.fields().at("points").list_value();
  // 0 (home), 0.5, 1.5, 2.5, then step 2 at 4 and 5, and the end at 6.
  std::vector<double> times;
  for (const auto& p : points.values()) times.push_back(p.struct_value().fields().at("time_from_start").number_value());
  EXPECT_EQ(times, (std::vector<double>{0, 0.5, 1.5, 2.5, 4, 5, 6}));
  EXPECT_DOUBLE_EQ(points.values(2).struct_value().fields().at("velocities").list_value().values(0).number_value(),
                   0.5);
  // The bolter never moves: home at 0 and at the end.
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(gx::trajectory_json(two_arms(), clock, 1), &json).ok());
  EXPECT_EQ(json.fields().at("points").list_value().values_size(), 2);
}

TEST(JsonExport, EscapesStrings) {
  gtamp::proto::Problem p = tiny().problem();
  p.mutable_movable_objects(0)->set_name("B\"1\\\n");
  p.mutable_goal(0)->set_object("B\"1\\\n");
  const auto scene = gtamp::Scene::from_proto(p, "tiny", std::string(GTAMP_SOURCE_DIR) + "/examples");
  auto plan = tiny_plan();
  plan.mutable_steps(0)->mutable_actions(0)->set_object("B\"1\\\n");
  google::protobuf::Struct json;
  ASSERT_TRUE(
      google::protobuf::util::JsonStringToMessage(gx::trajectory_json(scene, gx::PlanClock(scene, plan), 0), &json)
          .ok());
  EXPECT_EQ(json.fields().at("events").list_value().values(0).struct_value().fields().at("object").string_value(),
            "B\"1\\\n");
}

TEST(RapidExport, SelectsAbbArms) {
  EXPECT_EQ(gx::rapid_robots(two_arms(), {}), (std::vector<int>{0, 2}));
  EXPECT_TRUE(gx::rapid_robots(tiny(), {}).empty());
  EXPECT_EQ(gx::rapid_robots(two_arms(), {"R3"}), (std::vector<int>{2}));
  EXPECT_THROW(gx::rapid_robots(two_arms(), {"R2"}), gtamp::InputError);  // the bolter: 4 joints
  EXPECT_THROW(gx::rapid_robots(two_arms(), {"R9"}), gtamp::InputError);
}

TEST(RapidExport, Identifiers) {
  EXPECT_EQ(gx::rapid_identifier("R1"), "R1");
  EXPECT_EQ(gx::rapid_identifier("1st arm-left"), "R1st_arm_left");
  EXPECT_EQ(gx::rapid_identifier("_x"), "R_x");
  EXPECT_EQ(gx::rapid_identifier(std::string(40, 'a')).size(), 32u);
}

TEST(RapidExport, ModulesPassTheChecker) {
  for (const char* robot : {"R1", "R3"}) {
    const std::string m = module_of(robot);
    EXPECT_EQ(check(m), std::vector<std::string>{}) << m;
    EXPECT_EQ(count(m, "WaitSyncTask sync"), 3) << m;  // start, end of step 1, end of step 2
    EXPECT_NE(m.find("PERS tasks task_list{2} := [[\"T_ROB1\"],[\"T_ROB2\"]];"), std::string::npos);
    EXPECT_NE(m.find("MODULE gtamp_" + std::string(robot)), std::string::npos);
  }
  const std::string r1 = module_of("R1");
  EXPECT_NE(r1.find("GripperClose \"M3\";"), std::string::npos) << r1;
  EXPECT_NE(r1.find("GripperOpen \"M3\";"), std::string::npos) << r1;
  EXPECT_NE(r1.find("WaitTime 0.500;"), std::string::npos) << r1;              // first motion at 0.5 s
  EXPECT_NE(r1.find("v1000\\T:=1.000, z1, tool0;"), std::string::npos) << r1;  // moving on at 1.5 s
  EXPECT_NE(r1.find("[[34.3775,17.1887,-11.4592,0.0000,90.0000,90.0000],[9E9,9E9,9E9,9E9,9E9,9E9]]"), std::string::npos)
      << r1;
  EXPECT_EQ(count(r1, "MoveAbsJ"), 4);  // home + 2 + 1
  const std::string r3 = module_of("R3");
  EXPECT_NE(r3.find("v1000\\T:=3.000, fine, tool0;"), std::string::npos) << r3;
  EXPECT_NE(r3.find("WaitTime 2.000;"), std::string::npos) << r3;  // rests through step 2
}

TEST(RapidExport, OneTaskHasNoSync) {
  const gx::PlanClock clock(two_arms(), two_arm_plan());
  const std::string m = gx::rapid_module(two_arms(), clock, 0, {0}, {"T_ROB1"});
  EXPECT_EQ(check(m), std::vector<std::string>{}) << m;
  EXPECT_EQ(m.find("WaitSyncTask "), std::string::npos);
  EXPECT_EQ(m.find("syncident"), std::string::npos);
}

// R1 hands M1 to R3 at 1 s; the bolter R2 takes nothing.
TEST(RapidExport, HandoverBetweenArmsMeetsTwice) {
  const double h = std::numbers::pi / 2;
  gtamp::proto::Plan plan;
  auto* step = plan.add_steps();
  for (const char* robot : {"R1", "R3"}) {
    auto& t = add_motion(*step, two_arms(), robot);
    add_waypoint(t, 0, {0, 0, 0, 0, h, h});
    add_waypoint(t, 1, {robot[1] == '1' ? 0.4 : -0.4, 0.1, 0, 0, h, h});
    add_waypoint(t, 2, {0, 0, 0, 0, h, h});
  }
  auto* a = step->add_actions();
  a->set_object("M1");
  a->set_pick_robot("R1");
  a->set_place_robot("R3");
  a->set_handover_time(1);
  a->set_place_time(2);
  const gx::PlanClock clock(two_arms(), plan);
  const auto module = [&](int r) { return gx::rapid_module(two_arms(), clock, r, {0, 2}, {"T_ROB1", "T_ROB2"}); };
  const std::string give = module(0), take = module(2);
  const std::string pers = "PERS tasks ho1_1l{2} := [[\"T_ROB1\"],[\"T_ROB2\"]];";
  for (const auto& m : {give, take}) {
    EXPECT_EQ(check(m), std::vector<std::string>{}) << m;
    EXPECT_NE(m.find(pers), std::string::npos) << m;
  }
  const auto at = [](const std::string& m, const std::string& what) { return m.find(what); };
  EXPECT_LT(at(give, "WaitSyncTask ho1_1a, ho1_1l;"), at(give, "WaitSyncTask ho1_1b, ho1_1l;"));
  EXPECT_LT(at(give, "WaitSyncTask ho1_1b, ho1_1l;"), at(give, "GripperOpen \"M1\";"));
  EXPECT_LT(at(take, "WaitSyncTask ho1_1a, ho1_1l;"), at(take, "GripperClose \"M1\";"));
  EXPECT_LT(at(take, "GripperClose \"M1\";"), at(take, "WaitSyncTask ho1_1b, ho1_1l;"));
  EXPECT_NE(at(take, "WaitSyncTask ho1_1b"), std::string::npos);
  // Exported alone, R1 has no partner task to meet.
  EXPECT_EQ(gx::rapid_module(two_arms(), clock, 0, {0}, {"T_ROB1"}).find("ho1_1"), std::string::npos);
}

TEST(RapidCheck, RejectsBrokenModules) {
  const std::string good = module_of("R1");
  ASSERT_TRUE(check(good).empty());
  const std::vector<std::pair<std::string, std::string>> breaks{
      {"GripperClose \"M3\";", "GripperClose \"M3\""},                // no ';'
      {"  ENDPROC\n", "\n"},                                          // PROC without ENDPROC
      {"ENDMODULE\n", "\n"},                                          // no ENDMODULE
      {"CONST jointtarget jt1 :=", "CONST jointtarget jt99 :="},      // MoveAbsJ jt1 undeclared
      {"VAR syncident sync1;", "VAR syncident other;"},               // WaitSyncTask sync1 undeclared
      {"[[34.3775,", "[[500.0,"},                                     // axis 1 beyond 180 deg
      {"[[34.3775,17.1887,", "[[34.3775,"},                           // 5 robax
      {"[9E9,9E9,9E9,9E9,9E9,9E9]];", "[9E9,9E9,9E9,9E9,9E9,9E9];"},  // unbalanced brackets
      {"PROC main()", "PROC main("},                                  // unclosed parameters
      {"MODULE gtamp_R1", "MODULE 1gtamp"},                           // not an identifier
      {"WaitTime 0.500;", "WaitTime;"},
      {"GripperClose \"M3\";", "GripperClose \"M3;"},          // unterminated string
      {"  PROC main()\n", "  PROC main()\n  PROC inner()\n"},  // nested PROC
  };
  for (const auto& [from, to] : breaks) {
    const std::string bad = replace_first(good, from, to);
    EXPECT_FALSE(check(bad).empty()) << "accepted after replacing '" << from << "' by '" << to << "'";
  }
}

TEST(ExportFiles, WritesOneFilePerRobotAndCreatesTheFolder) {
  const auto dir = fs::temp_directory_path() / ("gtamp_export_files_" + std::to_string(::getpid())) / "a" / "b";
  const gx::PlanClock clock(two_arms(), two_arm_plan());
  EXPECT_EQ(gx::export_plan(two_arms(), clock, gx::Format::kCsv, dir.string()).size(), 4u);
  EXPECT_TRUE(fs::exists(dir / "R2.csv") && fs::exists(dir / "events.csv"));
  EXPECT_EQ(gx::export_plan(two_arms(), clock, gx::Format::kTrajectoryJson, dir.string()).size(), 3u);
  EXPECT_EQ(gx::export_plan(two_arms(), clock, gx::Format::kRapid, dir.string()).size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "R1.mod") && fs::exists(dir / "R3.mod") && !fs::exists(dir / "R2.mod"));
  gx::ExportOptions o;
  o.rapid_tasks = {"T_ROB1"};
  EXPECT_THROW(gx::export_plan(two_arms(), clock, gx::Format::kRapid, dir.string(), o), gtamp::InputError);
  EXPECT_THROW(gx::export_plan(tiny(), gx::PlanClock(tiny(), tiny_plan()), gx::Format::kRapid, dir.string()),
               gtamp::InputError);
  EXPECT_THROW(gx::export_plan(tiny(), gx::PlanClock(tiny(), tiny_plan()), gx::Format::kCsv, "/proc/gtamp_x"),
               gtamp::InputError);
  fs::remove_all(dir.parent_path().parent_path());
  EXPECT_EQ(gx::parse_format("rapid"), gx::Format::kRapid);
  EXPECT_FALSE(gx::parse_format("ros"));
}
