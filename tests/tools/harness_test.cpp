// The `gtamp bench` harness on the tiny example: trials in child processes, the paper's
// columns in JSON and Markdown, and failures (a child that overruns, one that crashes)
// counted as such.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gtamp/bench/harness.hpp"
#include "gtamp/core/error.hpp"

namespace {

namespace fs = std::filesystem;
namespace gb = gtamp::bench;
const std::string kTiny = std::string(GTAMP_SOURCE_DIR) + "/examples/tiny.json";

fs::path temp_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("gtamp_harness_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Harness, RunTrialInProcessValidatesThePlan) {
  const auto r = gb::run_trial({"tiny", kTiny, "ours", 0, 5}, 30, false);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.makespan, 1);
  EXPECT_EQ(r.motion_cost, 1);
  EXPECT_EQ(r.root_steps, 1);  // the plan is the root's shortest skeleton
  EXPECT_EQ(r.root_moved, 1);
  EXPECT_GT(r.planning_s, 0);
  EXPECT_LE(r.predicate_s, r.planning_s);
  EXPECT_THROW(gb::run_trial({"tiny", kTiny, "nope", 0, 5}, 30, false), gtamp::InputError);
}

TEST(Harness, TrialJsonRoundTrips) {
  gb::TrialResult r;
  r.spec = {"pa5", "x.json", "ap1", 3, 1003};
  r.exhausted = true, r.planning_s = 1.5, r.makespan = 2, r.motion_cost = 4, r.message = "all tried";
  r.root_steps = 2, r.root_moved = 3;
  const auto back = gb::trial_from_json(gb::trial_to_json(r), "t");
  EXPECT_EQ(back.spec.instance, "pa5");
  EXPECT_EQ(back.spec.seed, 1003u);
  EXPECT_TRUE(back.exhausted);
  EXPECT_FALSE(back.success);
  EXPECT_DOUBLE_EQ(back.planning_s, 1.5);
  EXPECT_EQ(back.message, "all tried");
  EXPECT_EQ(back.root_steps, 2);
  EXPECT_EQ(back.root_moved, 3);
  EXPECT_THROW(gb::trial_from_json("{\"trial\": \"x\"}", "t"), gtamp::InputError);
}

TEST(Harness, SummaryStatistics) {
  std::vector<gb::TrialResult> results(4);
  const double times[] = {1, 2, 3, 0};
  for (int i = 0; i < 4; ++i) {
    results[i].spec = {"x", "x.json", "ours", i, 0};
    results[i].success = i < 3;
    results[i].planning_s = times[i];
    results[i].makespan = 2, results[i].motion_cost = 3 + i;
    results[i].root_steps = 2, results[i].root_moved = 3;
  }
  results[3].timed_out = true;
  const auto rows = gb::summarize(results);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].success_rate, 75.0);
  EXPECT_DOUBLE_EQ(rows[0].time_mean, 2.0);
  EXPECT_DOUBLE_EQ(rows[0].time_median, 2.0);
  EXPECT_NEAR(rows[0].time_se, 1.0 / std::sqrt(3.0), 1e-12);  // sd 1 over sqrt(3)
  EXPECT_DOUBLE_EQ(rows[0].cost_mean, 4.0);
  EXPECT_EQ(rows[0].timeouts, 1);
  EXPECT_DOUBLE_EQ(rows[0].root_moved_mean, 3.0);
  EXPECT_EQ(rows[0].at_root, 1);  // only the first plan moves no more than the root skeleton
  results.resize(1);
  results[0].root_steps = 0;  // a baseline: no root skeleton
  EXPECT_EQ(gb::summarize(results)[0].at_root, -1);
}

// The CLI end to end: two trials on the tiny example, files with the paper's columns.
TEST(Harness, BenchCommandWritesJsonMarkdownAndSvg) {
  const auto dir = temp_dir("cli") / "tiny_run";
  const std::string cmd = std::string(GTAMP_EXE) + " bench --problem " + kTiny +
                          " --planner ours --trials 2 --timeout 30 --jobs 2 -q --out " + dir.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string md = read(dir / "tiny_run.md");
  for (const char* col : {"success %", "planning time s", "median s", "makespan", "motion cost", "predicates s"})
    EXPECT_NE(md.find(col), std::string::npos) << col;
  EXPECT_NE(md.find("| tiny | ours | 100.0 (2/2) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1.0 / 1.0 (2/2) |"), std::string::npos) << md;  // both plans at the root skeleton
  google::protobuf::Struct json;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(read(dir / "tiny_run.json"), &json).ok());
  const auto& summary = json.fields().at("summary").list_value();
  ASSERT_EQ(summary.values_size(), 1);
  const auto& row = summary.values(0).struct_value().fields();
  for (const char* key : {"success_rate", "planning_time_mean_s", "planning_time_se_s", "planning_time_median_s",
                          "makespan_mean", "motion_cost_mean"})
    EXPECT_TRUE(row.count(key)) << key;
  EXPECT_DOUBLE_EQ(row.at("success_rate").number_value(), 100.0);
  EXPECT_EQ(json.fields().at("trials").list_value().values_size(), 2);
  // Trials are reproducible by seed: trial i has planner seed trial-seed + i.
  EXPECT_DOUBLE_EQ(json.fields().at("trials").list_value().values(1).struct_value().fields().at("seed").number_value(),
                   1001);
  EXPECT_NE(read(dir / "tiny_run.svg").find("<svg"), std::string::npos);
  fs::remove_all(dir.parent_path());
}

// tiny.json with its URDF path made absolute, to be copied anywhere; empty if the path moved.
std::string tiny_with_absolute_urdf() {
  std::string tiny = read(kTiny);
  const std::string relative = "\"../robots/mobile_base.urdf\"";
  if (tiny.find(relative) == std::string::npos) return {};
  tiny.replace(tiny.find(relative), relative.size(),
               "\"" + std::string(GTAMP_SOURCE_DIR) + "/robots/mobile_base.urdf\"");
  return tiny;
}

// Files of one stem in different folders are told apart by their folder, not merged.
TEST(Harness, FilesOfOneStemAreNamedByTheirFolders) {
  const auto dir = temp_dir("stems");
  const std::string tiny = tiny_with_absolute_urdf();
  ASSERT_FALSE(tiny.empty());
  for (const char* folder : {"a", "b"}) {
    fs::create_directories(dir / folder);
    std::ofstream(dir / folder / "tiny.json") << tiny;
  }
  const std::string cmd = std::string(GTAMP_EXE) + " bench --problem " + (dir / "a" / "tiny.json").string() + " " +
                          (dir / "b" / "tiny.json").string() +
                          " --planner ours --trials 1 --timeout 30 --jobs 2 -q --out " + (dir / "run").string() +
                          " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string md = read(dir / "run" / "run.md");
  EXPECT_NE(md.find("| a-tiny | ours | 100.0 (1/1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b-tiny | ours | 100.0 (1/1) |"), std::string::npos) << md;
  fs::remove_all(dir);
}

// Regression: a file named like a family given with --family (examples/generated/bo8.json and
// --family bo8) was merged into the family's row.
TEST(Harness, AFileNamedLikeAFamilyIsNamedByItsFolder) {
  const auto dir = temp_dir("family_stem");
  const std::string tiny = tiny_with_absolute_urdf();
  ASSERT_FALSE(tiny.empty());
  fs::create_directories(dir / "gen");
  std::ofstream(dir / "gen" / "pa5.json") << tiny;
  const std::string cmd =
      std::string(GTAMP_EXE) + " bench --family pa5 --problem " + (dir / "gen" / "pa5.json").string() +
      " --planner ours --trials 1 --timeout 60 --jobs 2 -q --out " + (dir / "run").string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string md = read(dir / "run" / "run.md");
  EXPECT_NE(md.find("| pa5 | ours | 100.0 (1/1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gen-pa5 | ours | 100.0 (1/1) |"), std::string::npos) << md;
  fs::remove_all(dir);
}

// A worker that overruns is killed at timeout + grace and counted as a timeout; one that
// exits with an error is a failure of its own kind; neither stops the run.
TEST(Harness, OverrunningAndCrashingWorkersAreFailures) {
  const auto dir = temp_dir("kill");
  const auto write_script = [&](const std::string& name, const std::string& body) {
    const auto path = dir / name;
    std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(path, fs::perms::owner_all);
    return path.string();
  };
  gb::RunOptions o;
  o.work_dir = (dir / "trials").string();
  o.timeout_s = 0.3, o.grace_s = 0.3, o.jobs = 2, o.verbose = false;
  o.worker_exe = write_script("sleepy.sh", "exec sleep 30");
  const auto start = std::chrono::steady_clock::now();
  auto results = gb::run_trials({{"a", kTiny, "ours", 0, 1}, {"a", kTiny, "ours", 1, 2}}, o);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(elapsed, o.timeout_s + o.grace_s);
  EXPECT_LT(elapsed, 10.0);
  ASSERT_EQ(results.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(results[i].spec.trial, i);
    EXPECT_FALSE(results[i].success);
    EXPECT_TRUE(results[i].timed_out) << results[i].message;
    EXPECT_FALSE(results[i].crashed);
  }
  EXPECT_EQ(gb::summarize(results)[0].timeouts, 2);
  o.worker_exe = write_script("crash.sh", "exit 3");
  results = gb::run_trials({{"a", kTiny, "ours", 0, 1}}, o);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].success);
  EXPECT_TRUE(results[0].crashed);
  EXPECT_FALSE(results[0].timed_out);
  EXPECT_EQ(gb::summarize(results)[0].timeouts, 0);
  EXPECT_EQ(gb::summarize(results)[0].other_failures, 1);
  fs::remove_all(dir);
}

}  // namespace
