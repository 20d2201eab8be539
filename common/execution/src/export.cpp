#include "gtamp/execution/export.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>

#include "gtamp/core/error.hpp"

namespace gtamp::execution {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError(path.string(), "-o", "cannot write the file");
}

fs::path make_folder(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw InputError(folder, "-o", "cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
  return folder;
}

/// File stems per robot; InputError when two robots (or a robot and `reserved`) collide.
std::vector<std::string> stems(const Scene& scene, const std::vector<int>& robots, const std::string& reserved) {
  std::set<std::string> seen{reserved};
  std::vector<std::string> out;
  for (const int r : robots) {
    out.push_back(file_stem(scene.robots()[r].name));
    if (!seen.insert(out.back()).second)
      throw InputError(scene.source(), "robots",
                       "robot '" + scene.robots()[r].name + "' would overwrite the file " + out.back());
  }
  return out;
}

std::vector<int> all_robots(const Scene& scene) {
  std::vector<int> r(scene.robots().size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = static_cast<int>(i);
  return r;
}

std::vector<std::string> task_names(const Scene& scene, const std::vector<int>& robots, const ExportOptions& options) {
  std::vector<std::string> tasks = options.rapid_tasks;
  if (tasks.empty())
    for (std::size_t i = 0; i < robots.size(); ++i) tasks.push_back("T_ROB" + std::to_string(i + 1));
  if (tasks.size() != robots.size())
    throw InputError(scene.source(), "--rapid-tasks",
                     "needs one task name per RAPID robot (" + std::to_string(robots.size()) + ")");
  for (const auto& t : tasks)
    if (t.empty() || rapid_identifier(t) != t)
      throw InputError(scene.source(), "--rapid-tasks", "'" + t + "' is not a RAPID task name");
  return tasks;
}

}  // namespace

const std::vector<std::string>& format_names() {
  static const std::vector<std::string> names{"csv", "trajectory-json", "rapid"};
  return names;
}

std::optional<Format> parse_format(const std::string& name) {
  if (name == "csv") return Format::kCsv;
  if (name == "trajectory-json") return Format::kTrajectoryJson;
  if (name == "rapid") return Format::kRapid;
  return std::nullopt;
}

std::string file_stem(const std::string& name) {
  std::string s;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    s += (u < 0x80 && (std::isalnum(u) || c == '-' || c == '_')) || (c == '.' && !s.empty()) ? c : '_';
  }
  return s.empty() ? "_" : s;
}

std::vector<std::string> export_plan(const Scene& scene, const PlanClock& clock, Format format,
                                     const std::string& folder, const ExportOptions& options) {
  std::vector<int> robots = format == Format::kRapid ? rapid_robots(scene, options.rapid_robots) : all_robots(scene);
  if (robots.empty())
    throw InputError(scene.source(), "--format",
                     "rapid: no robot is an ABB arm with 6 revolute joints (name them with --rapid-robots)");
  const auto tasks = format == Format::kRapid ? task_names(scene, robots, options) : std::vector<std::string>{};
  const auto names = stems(scene, robots, format == Format::kCsv ? "events" : "");
  const fs::path dir = make_folder(folder);
  std::vector<std::string> written;
  const auto put = [&](const std::string& file, const std::string& text) {
    write_file(dir / file, text);
    written.push_back((dir / file).string());
  };
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int r = robots[i];
    if (format == Format::kCsv) put(names[i] + ".csv", robot_csv(scene, clock, r, options.rate_hz));
    if (format == Format::kTrajectoryJson) put(names[i] + ".json", trajectory_json(scene, clock, r));
    if (format == Format::kRapid) put(names[i] + ".mod", rapid_module(scene, clock, r, robots, tasks));
  }
  if (format == Format::kCsv) put("events.csv", events_csv(scene, clock));
  return written;
}

}  // namespace gtamp::execution
