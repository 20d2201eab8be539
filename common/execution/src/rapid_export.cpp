// ABB RAPID modules: one MoveAbsJ per waypoint, timed with \T, gripper calls at events and
// WaitSyncTask at step boundaries (docs/exports.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "gtamp/core/error.hpp"
#include "gtamp/execution/export.hpp"
#include "gtamp/execution/text.hpp"

namespace gtamp::execution {
namespace {

constexpr double kEps = 1e-6;        // s, and rad for "the same position"
constexpr double kMinWait = 0.0005;  // s; RAPID's WaitTime resolves 1 ms

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool looks_like_abb(const Scene& scene, int r) {
  const auto& model = *scene.robots()[r].model;
  const std::string file = std::filesystem::path(scene.problem().robots(r).urdf()).filename().string();
  for (const auto& s : {model.name(), file, std::filesystem::path(model.source()).filename().string()}) {
    const std::string l = lower(s);
    if (l.find("abb") != std::string::npos || l.find("irb") != std::string::npos) return true;
  }
  return false;
}

/// A RAPID string literal: quotes doubled, backslashes doubled, control characters dropped.
std::string rapid_string(const std::string& s) {
  std::string out = "\"";
  int n = 0;
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20) continue;
    if (++n > 80) break;  // RAPID strings hold at most 80 characters
    if (c == '"' || c == '\\') out += c;
    out += c;
  }
  return out + "\"";
}

std::string comment_text(std::string s) {
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// Builds one robot's module text; statements go into `body`, declarations into `decl`.
class ModuleWriter {
 public:
  /// `task_of[r]`: the task of robot r, empty for robots not exported.
  ModuleWriter(const PlanClock& clock, int robot, std::vector<std::string> task_of, bool sync)
      : clock_(clock), robot_(robot), task_of_(std::move(task_of)), sync_(sync) {}

  std::string decl, body;

  void run() {
    line("MoveAbsJ " + target(clock_.home(robot_)) + "\\NoEOffs, v100, fine, tool0;", "home, untimed");
    sync_point();
    const auto events = clock_.events_of(robot_);
    for (std::size_t s = 0; s < clock_.steps().size(); ++s) step(static_cast<int>(s), events);
  }

 private:
  const PlanClock& clock_;
  int robot_;
  std::vector<std::string> task_of_;
  bool sync_;
  int targets_ = 0, syncs_ = 0;
  double cursor_ = 0.0;
  std::vector<Event> pending_;

  void line(const std::string& statement, const std::string& note = "") {
    body += "    " + statement + (note.empty() ? "" : "  ! " + note) + "\n";
  }

  std::string target(const Eigen::VectorXd& q) {
    const std::string name = "jt" + std::to_string(targets_++);
    std::string robax;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double deg = q[i] * 180.0 / std::numbers::pi;
      robax += (i ? "," : "") + text::fixed(std::abs(deg) < 5e-5 ? 0.0 : deg, 4);  // no "-0.0000"
    }
    decl += "  CONST jointtarget " + name + " := [[" + robax + "],[9E9,9E9,9E9,9E9,9E9,9E9]];\n";
    return name;
  }

  void sync_point() {
    const std::string name = "sync" + std::to_string(syncs_++);
    if (!sync_) return;
    decl += "  VAR syncident " + name + ";\n";
    line("WaitSyncTask " + name + ", task_list;");
  }

  void wait_until(double t) {
    if (t - cursor_ > kMinWait) line("WaitTime " + text::fixed(t - cursor_, 3) + ";");
    cursor_ = std::max(cursor_, t);
  }

  /// Gripper calls for the pending events up to time t (waiting for each one's time).
  void flush(double t) {
    while (!pending_.empty() && pending_.front().time <= t + kEps) {
      const Event e = pending_.front();
      pending_.erase(pending_.begin());
      wait_until(e.time);
      const bool close = e.kind == EventKind::kPick || e.kind == EventKind::kHandoverTake;
      const std::string call = std::string(close ? "GripperClose " : "GripperOpen ") + rapid_string(e.object) + ";";
      const std::string tag = handover_tag(e);
      if (!tag.empty()) line("WaitSyncTask " + tag + "a, " + tag + "l;", "both arms at the handover");
      if (e.kind != EventKind::kHandoverGive) line(call, event_name(e.kind));
      if (!tag.empty()) line("WaitSyncTask " + tag + "b, " + tag + "l;", "the taker holds it");
      if (e.kind == EventKind::kHandoverGive) line(call, event_name(e.kind));
    }
  }

  /// For a handover between two exported robots: the name stem of its sync data (declared
  /// here), else "". The giver opens only after the taker has closed.
  std::string handover_tag(const Event& e) {
    if (!sync_ || (e.kind != EventKind::kHandoverGive && e.kind != EventKind::kHandoverTake)) return "";
    int give = -1, take = -1;
    for (const auto& x : clock_.events())
      if (x.step == e.step && x.action == e.action) {
        if (x.kind == EventKind::kHandoverGive) give = x.robot;
        if (x.kind == EventKind::kHandoverTake) take = x.robot;
      }
    if (give < 0 || take < 0 || task_of_[give].empty() || task_of_[take].empty()) return "";
    const std::string tag = "ho" + std::to_string(e.step + 1) + "_" + std::to_string(e.action + 1);
    decl += "  PERS tasks " + tag + "l{2} := [[\"" + task_of_[give] + "\"],[\"" + task_of_[take] + "\"]];\n";
    decl += "  VAR syncident " + tag + "a;\n  VAR syncident " + tag + "b;\n";
    return tag;
  }

  bool event_in(double from, double to) const {
    return std::any_of(pending_.begin(), pending_.end(),
                       [&](const Event& e) { return e.time > from + kEps && e.time <= to + kEps; });
  }

  /// `fine` where the robot stops: zero velocity, the end of the motion, a hold or a gripper event.
  bool rest_at(const Segment& seg, std::size_t k) const {
    if (k + 1 == seg.times.size() || event_in(seg.times[k - 1], seg.times[k])) return true;
    if (seg.hermite) return seg.velocities[k].cwiseAbs().maxCoeff() < kEps;
    return (seg.positions[k + 1] - seg.positions[k]).cwiseAbs().maxCoeff() < kEps;
  }

  void motion(const Segment& seg) {
    flush(seg.times.front());
    wait_until(seg.times.front());
    for (std::size_t k = 1; k < seg.times.size(); ++k) {
      flush(seg.times[k - 1]);
      const double dt = seg.times[k] - seg.times[k - 1];
      if ((seg.positions[k] - seg.positions[k - 1]).cwiseAbs().maxCoeff() < kEps) {
        wait_until(seg.times[k]);
        continue;
      }
      const std::string zone = rest_at(seg, k) ? "fine" : "z1";
      line("MoveAbsJ " + target(seg.positions[k]) + "\\NoEOffs, v1000\\T:=" + text::fixed(std::max(dt, 0.001), 3) +
           ", " + zone + ", tool0;");
      cursor_ = seg.times[k];
    }
    flush(seg.times.back());
  }

  void step(int s, const std::vector<Event>& events) {
    const StepTime& st = clock_.steps()[s];
    body += "    ! step " + std::to_string(s + 1) + ": " + text::fixed(st.start, 3) + " .. " + text::fixed(st.end, 3) +
            " s\n";
    cursor_ = st.start;
    pending_.clear();
    for (const auto& e : events)
      if (e.step == s) pending_.push_back(e);
    for (const auto& seg : clock_.segments(robot_))
      if (seg.step == s) motion(seg);
    flush(std::max(st.end, pending_.empty() ? st.end : pending_.back().time));
    wait_until(st.end);
    sync_point();
  }
};

std::string header(const Scene& scene, const PlanClock& clock, int robot, const std::vector<std::string>& tasks,
                   int index) {
  std::string h = "MODULE " + rapid_identifier("gtamp_" + scene.robots()[robot].name) + "\n";
  h += "  ! Generated by gtamp export: robot " + comment_text(scene.robots()[robot].name) + " of problem '" +
       comment_text(scene.name()) + "', " + std::to_string(clock.steps().size()) + " steps, " +
       text::fixed(clock.duration(), 3) + " s.\n";
  h += "  ! Run as PROC main of task " + tasks[index] + ". The task must also provide:\n";
  h += "  !   PROC GripperClose(string object)  close the gripper on the named object\n";
  h += "  !   PROC GripperOpen(string object)   open the gripper and release it\n";
  h += "  ! Joint targets are the plan's waypoints (URDF joint order = axes 1..6, degrees).\n";
  h += "  ! Moves take the plan's time (\\T); fine at rest points, z1 where the robot moves on.\n";
  if (tasks.size() < 2)
    return h + "  ! One RAPID task: no WaitSyncTask; steps follow the plan clock by WaitTime only.\n";
  h += "  ! WaitSyncTask at the start and at the end of every step, with all tasks below, and\n";
  h += "  ! around each handover between two exported arms, with those two tasks.\n";
  h += "  PERS tasks task_list{" + std::to_string(tasks.size()) + "} := [";
  for (std::size_t i = 0; i < tasks.size(); ++i) h += (i ? "," : "") + std::string("[\"") + tasks[i] + "\"]";
  return h + "];\n";
}

}  // namespace

bool is_six_axis_arm(const RobotInstance& robot) {
  const auto& joints = robot.model->joints();
  return joints.size() == 6 && std::all_of(joints.begin(), joints.end(), [](const Joint& j) {
           return j.kind == Joint::Kind::kRevolute || j.kind == Joint::Kind::kContinuous;
         });
}

std::vector<int> rapid_robots(const Scene& scene, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& name : names) {
    const int r = scene.find_robot(name);
    if (r < 0) throw InputError(scene.source(), "--rapid-robots", "no robot named '" + name + "'");
    if (!is_six_axis_arm(scene.robots()[r]))
      throw InputError(scene.source(), "--rapid-robots", "robot '" + name + "' is not an arm with 6 revolute joints");
    if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  }
  if (!names.empty()) return out;
  for (int r = 0; r < static_cast<int>(scene.robots().size()); ++r)
    if (is_six_axis_arm(scene.robots()[r]) && looks_like_abb(scene, r)) out.push_back(r);
  return out;
}

std::string rapid_identifier(const std::string& name) {
  std::string id;
  for (const char c : name)
    id += std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 0x80 ? c : '_';
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) id = "R" + id;
  return id.substr(0, 32);
}

std::string rapid_module(const Scene& scene, const PlanClock& clock, int robot, const std::vector<int>& robots,
                         const std::vector<std::string>& tasks) {
  const auto own = std::find(robots.begin(), robots.end(), robot);
  if (own == robots.end() || robots.size() != tasks.size())
    throw InputError(scene.source(), "--rapid-tasks", "no task name for robot '" + scene.robots()[robot].name + "'");
  std::vector<std::string> task_of(scene.robots().size());
  for (std::size_t i = 0; i < robots.size(); ++i) task_of[robots[i]] = tasks[i];
  ModuleWriter w(clock, robot, task_of, tasks.size() >= 2);
  w.run();
  return header(scene, clock, robot, tasks, static_cast<int>(own - robots.begin())) + w.decl + "\n  PROC main()\n" +
         w.body + "  ENDPROC\nENDMODULE\n";
}

}  // namespace gtamp::execution
