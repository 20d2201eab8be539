// Reading the authors' map YAML (examples/navigation/authors) and the project's JSON.
#include "gtamp/navigation/problem.hpp"

#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"

namespace gtamp::nav {

namespace {

using detail::Vec2;

/// More samples than this is a typo, not a map (the roadmap would take hours).
constexpr int kMaxSamples = 1000000;
/// Faster than this is a typo (and leg times would drown in the rounding of plan times).
constexpr int kMaxSpeed = 100;

struct Ctx {
  std::string source;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& msg) const {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw InputError(source, key, (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + msg);
  }
  YAML::Node need(const YAML::Node& parent, const std::string& key, const std::string& path) const {
    if (!parent.IsMap()) fail(parent, path, "expected a mapping");
    YAML::Node child = parent[key];
    if (!child) fail(parent, path + "." + key, "missing key '" + key + "'");
    return child;
  }
  double number(const YAML::Node& node, const std::string& path) const {
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, path, "not a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(node, path, "expected a number, got '" + (node.IsScalar() ? node.Scalar() : std::string("<non-scalar>")) + "'");
    }
  }
  /// A whole number in [lo, hi].
  int count(const YAML::Node& node, const std::string& path, int lo, int hi) const {
    const double v = number(node, path);
    if (v != std::floor(v) || v < lo || v > hi)
      fail(node, path, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + node.Scalar());
    return static_cast<int>(v);
  }
  /// `parent.bounds` (xmin, ymin, xmax, ymax) into `env`.
  void bounds(const YAML::Node& parent, const std::string& path, proto::NavEnvironment& env) const {
    const auto b = numbers(need(parent, "bounds", path), path + ".bounds");
    if (b.size() != 4) fail(parent["bounds"], path + ".bounds", "expected xmin, ymin, xmax, ymax");
    env.set_xmin(b[0]);
    env.set_ymin(b[1]);
    env.set_xmax(b[2]);
    env.set_ymax(b[3]);
  }
  // "a, b, c" or a sequence [a, b, c] -> strings
  std::vector<std::string> list(const YAML::Node& node, const std::string& path) const {
    std::vector<std::string> out;
    auto split = [&](const std::string& s) {
      std::stringstream ss(s);
      std::string item;
      while (std::getline(ss, item, ',')) {
        item.erase(0, item.find_first_not_of(" \t"));
        item.erase(item.find_last_not_of(" \t") + 1);
        if (!item.empty()) out.push_back(item);
      }
    };
    if (node.IsScalar())
      split(node.Scalar());
    else if (node.IsSequence())
      for (const auto& e : node) {
        if (!e.IsScalar()) fail(e, path, "expected a list of names");
        split(e.Scalar());
      }
    else
      fail(node, path, "expected a comma-separated list");
    return out;
  }
  std::vector<double> numbers(const YAML::Node& node, const std::string& path) const {
    std::vector<double> out;
    if (node.IsSequence()) {
      for (const auto& e : node) out.push_back(number(e, path));
      return out;
    }
    for (const auto& s : list(node, path)) {
      try {
        std::size_t used = 0;
        out.push_back(std::stod(s, &used));
        if (used != s.size()) throw std::invalid_argument(s);
      } catch (const std::exception&) {
        fail(node, path, "expected numbers, got '" + s + "'");
      }
    }
    return out;
  }
  proto::NavPolygon polygon(const YAML::Node& parent, const std::string& name, const std::string& path) const {
    const YAML::Node corners = need(parent, "corners", path);
    if (!corners.IsSequence()) fail(corners, path + ".corners", "expected a list of [x, y] corners");
    proto::NavPolygon poly;
    poly.set_name(name);
    for (const auto& c : corners) {
      const auto xy = numbers(c, path + ".corners");
      if (xy.size() != 2) fail(c, path + ".corners", "a corner needs two numbers [x, y]");
      auto* p = poly.add_corners();
      p->set_x(xy[0]);
      p->set_y(xy[1]);
    }
    auto open = detail::polygon_from_proto(poly);
    if (open.size() < 3) fail(corners, path + ".corners", "a polygon needs at least 3 distinct corners");
    return poly;
  }
};

proto::NavPolygon square(const std::string& name, Vec2 c, double side) {
  proto::NavPolygon poly;
  poly.set_name(name);
  const double h = side / 2;
  const Vec2 corners[] = {{c.x - h, c.y - h}, {c.x - h, c.y + h}, {c.x + h, c.y + h}, {c.x + h, c.y - h}, {c.x - h, c.y - h}};
  for (const auto& v : corners) *poly.add_corners() = detail::to_proto(v);
  return poly;
}

// The random: block (see docs/navigation.md): robot starts, square goals, random
// simple polygons, all drawn from `seed`.
void draw_random(proto::NavigationProblem& problem, const YAML::Node& random, const Ctx& ctx, std::uint64_t seed,
                 bool have_obstacles, bool have_goals) {
  auto* env = problem.mutable_environment();
  ctx.bounds(random, "random", *env);
  if (random["number_of_samples"])
    env->set_num_samples(ctx.count(random["number_of_samples"], "random.number_of_samples", 1, kMaxSamples));
  const double diameter = random["diameter"] ? ctx.number(random["diameter"], "random.diameter") : 1.0;
  const int max_goals = random["max_num_goals"] ? ctx.count(random["max_num_goals"], "random.max_num_goals", 0, 10000) : 0;
  const int max_obst = random["max_num_obstacles"]
                           ? ctx.count(random["max_num_obstacles"], "random.max_num_obstacles", 0, 10000)
                           : 0;
  const int max_polygon = random["max_polygon"] ? ctx.count(random["max_polygon"], "random.max_polygon", 3, 1000) : 7;
  Rng rng(mix_seed(seed, 0x6d6170));
  std::vector<std::pair<Vec2, double>> placed;  // centre, radius
  auto clear = [&](Vec2 p, double r, double gap) {
    for (const auto& [q, rq] : placed)
      if (detail::dist(p, q) < r + rq + gap) return false;
    return true;
  };
  const double lo_x = env->xmin() + diameter, hi_x = env->xmax() - diameter, lo_y = env->ymin() + diameter, hi_y = env->ymax() - diameter;
  if (lo_x >= hi_x || lo_y >= hi_y) ctx.fail(random["bounds"], "random.bounds", "bounds too small for the diameter");
  for (auto& robot : *problem.mutable_robots()) {
    if (robot.has_start()) {
      placed.emplace_back(detail::from_proto(robot.start()), robot.radius());
      continue;
    }
    bool ok = false;
    for (int attempt = 0; attempt < 10000 && !ok; ++attempt) {
      const Vec2 p{rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)};
      if (clear(p, 0, 1.25 * diameter)) {
        *robot.mutable_start() = detail::to_proto(p);
        placed.emplace_back(p, 0.0);
        ok = true;
      }
    }
    if (!ok) ctx.fail(random, "random", "cannot place robot '" + robot.name() + "' clear of the others");
  }
  if (!have_goals) {
    std::vector<std::string> services;
    for (const auto& r : problem.robots())
      for (const auto& s : r.services())
        if (std::find(services.begin(), services.end(), s) == services.end()) services.push_back(s);
    std::vector<Vec2> centres;
    for (int g = 0; g < max_goals; ++g) {
      bool ok = false;
      for (int attempt = 0; attempt < 10000 && !ok; ++attempt) {
        const Vec2 c{rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)};
        bool far = clear(c, 0.5, 1.25 * diameter - 0.5);
        for (const auto& o : centres) far = far && detail::dist(c, o) >= 3.0;
        if (!far) continue;
        char name[32];
        std::snprintf(name, sizeof name, "goal%04d", g);
        auto* goal = problem.add_goals();
        goal->set_name(name);
        *goal->mutable_region() = square(name, c, 0.7);
        for (const auto& s : services) {
          goal->add_services(s);
          goal->add_service_types(proto::SINGLE_TASK);
        }
        centres.push_back(c);
        placed.emplace_back(c, 0.5);
        ok = true;
      }
      if (!ok) break;  // "max": as many as fit
    }
  }
  if (!have_obstacles) {
    for (int o = 0; o < max_obst; ++o) {
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const Vec2 c{rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)};
        const double rad = rng.uniform(0.3, 0.5) * diameter * 1.5;
        if (!clear(c, rad, diameter)) continue;
        const int n = 4 + static_cast<int>(rng.index(static_cast<std::size_t>(std::max(1, std::min(max_polygon, 7) - 3))));
        std::vector<double> angles;
        for (int i = 0; i < n; ++i) angles.push_back(rng.uniform(0, 2 * M_PI));
        std::sort(angles.begin(), angles.end());
        char name[32];
        std::snprintf(name, sizeof name, "obstacle%04d", o);
        auto* poly = env->add_obstacles();
        poly->set_name(name);
        for (double a : angles) {
          const double rr = rad * rng.uniform(0.6, 1.0);
          *poly->add_corners() = detail::to_proto({c.x + rr * std::cos(a), c.y + rr * std::sin(a)});
        }
        *poly->add_corners() = poly->corners(0);
        placed.emplace_back(c, rad);
        break;
      }
    }
  }
}

}  // namespace

double robot_speed(const proto::NavRobot& robot) { return robot.speed() > 0 ? robot.speed() : 1.0; }

double service_cost(const proto::NavRobot& robot, const std::string& service) {
  for (int i = 0; i < robot.services_size(); ++i)
    if (robot.services(i) == service) return i < robot.action_costs_size() ? robot.action_costs(i) : -1;
  return -1;
}

proto::NavigationProblem parse_map_yaml(const std::string& text, const std::string& source, std::uint64_t seed) {
  Ctx ctx{source};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, "yaml", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source, "yaml", "the map must be a YAML mapping");
  proto::NavigationProblem problem;
  // The checks below name what they expect; yaml-cpp's own (a key looked up in a scalar,
  // a number that is not one) are bad input too, not internal errors.
  try {

    {
      auto stem = source.substr(source.find_last_of('/') + 1);
      problem.set_name(stem.substr(0, stem.find_last_of('.')));
    }
    const YAML::Node random = root["random"];
    const YAML::Node robots = ctx.need(root, "robots", "map");
    const YAML::Node robot_map = ctx.need(robots, "robot", "robots");
    if (!robot_map.IsMap()) ctx.fail(robot_map, "robots.robot", "expected a mapping of robot names");
    for (const auto& entry : robot_map) {
      const std::string name = entry.first.as<std::string>();
      const std::string path = "robots.robot." + name;
      const YAML::Node r = entry.second;
      if (!r.IsMap()) ctx.fail(r, path, "expected a mapping (state, robot_radius, service, action_cost)");
      auto* robot = problem.add_robots();
      robot->set_name(name);
      if (r["state"]) {
        const auto s = ctx.numbers(r["state"], path + ".state");
        if (s.size() < 2) ctx.fail(r["state"], path + ".state", "expected [x, y, yaw, v, omega]");
        robot->mutable_start()->set_x(s[0]);
        robot->mutable_start()->set_y(s[1]);
      } else if (!random) {
        ctx.need(r, "state", path);
      }
      robot->set_radius(ctx.number(ctx.need(r, "robot_radius", path), path + ".robot_radius"));
      for (const auto& s : ctx.list(ctx.need(r, "service", path), path + ".service")) robot->add_services(s);
      for (double c : ctx.numbers(ctx.need(r, "action_cost", path), path + ".action_cost")) robot->add_action_costs(c);
      if (robot->services_size() != robot->action_costs_size())
        ctx.fail(r["action_cost"], path + ".action_cost",
                 "has " + std::to_string(robot->action_costs_size()) + " costs for " +
                     std::to_string(robot->services_size()) + " services");
      if (r["ctr_parameter"]) {
        const auto c = ctx.numbers(r["ctr_parameter"], path + ".ctr_parameter");
        if (c.empty() || c[0] <= 0 || c[0] > kMaxSpeed)
          ctx.fail(r["ctr_parameter"], path + ".ctr_parameter", "max speed must be > 0 and at most " + std::to_string(kMaxSpeed) + " m/s");
        robot->set_speed(c[0]);
      }
    }
    if (root["goals"]) {
      const YAML::Node goal_map = ctx.need(root["goals"], "goal", "goals");
      if (!goal_map.IsMap()) ctx.fail(goal_map, "goals.goal", "expected a mapping of goal names");
      for (const auto& entry : goal_map) {
        const std::string name = entry.first.as<std::string>();
        const std::string path = "goals.goal." + name;
        const YAML::Node g = entry.second;
        if (!g.IsMap()) ctx.fail(g, path, "expected a mapping (corners, service, service_type)");
        auto* goal = problem.add_goals();
        goal->set_name(name);
        *goal->mutable_region() = ctx.polygon(g, name, path);
        for (const auto& s : ctx.list(ctx.need(g, "service", path), path + ".service")) goal->add_services(s);
        std::vector<std::string> types;
        if (g["service_type"]) types = ctx.list(g["service_type"], path + ".service_type");
        if (!types.empty() && static_cast<int>(types.size()) != goal->services_size())
          ctx.fail(g["service_type"], path + ".service_type", "needs one type per service");
        for (int i = 0; i < goal->services_size(); ++i) {
          const std::string t = types.empty() ? "single_task" : types[i];
          if (t == "single_task")
            goal->add_service_types(proto::SINGLE_TASK);
          else if (t == "double_task")
            goal->add_service_types(proto::DOUBLE_TASK);
          else
            ctx.fail(g["service_type"], path + ".service_type", "unknown type '" + t + "' (single_task or double_task)");
        }
        if (g["order"]) {
          for (const auto& o : ctx.list(g["order"], path + ".order")) {
            const auto dash = o.find('-');
            if (dash == std::string::npos) ctx.fail(g["order"], path + ".order", "expected 'first-second', got '" + o + "'");
            const std::string a = o.substr(0, dash), b = o.substr(dash + 1);
            for (const auto& s : {a, b})
              if (std::find(goal->services().begin(), goal->services().end(), s) == goal->services().end())
                ctx.fail(g["order"], path + ".order", "service '" + s + "' is not a service of the goal");
            goal->add_before(a);
            goal->add_after(b);
          }
        }
      }
    } else if (!random) {
      ctx.need(root, "goals", "map");
    }
    bool have_obstacles = false;
    if (root["environment"]) {
      const YAML::Node env = root["environment"];
      auto* e = problem.mutable_environment();
      ctx.bounds(env, "environment", *e);
      e->set_num_samples(ctx.count(ctx.need(env, "num_of_samples", "environment"), "environment.num_of_samples", 1, kMaxSamples));
      if (env["obstacles"]) {
        if (!env["obstacles"].IsMap()) ctx.fail(env["obstacles"], "environment.obstacles", "expected a mapping of obstacles");
        for (const auto& entry : env["obstacles"]) {
          const std::string name = entry.first.as<std::string>();
          *e->add_obstacles() = ctx.polygon(entry.second, name, "environment.obstacles." + name);
        }
        have_obstacles = true;
      }
    } else if (!random) {
      ctx.need(root, "environment", "map");
    }
    if (random) draw_random(problem, random, ctx, seed, have_obstacles, root["goals"].IsDefined());
    check_problem(problem, source);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "yaml", (e.mark.is_null() ? std::string() : "line " + std::to_string(e.mark.line + 1) + ": ") + e.msg);
  }
  return problem;
}

proto::NavigationProblem load_map_yaml(const std::string& path, std::uint64_t seed) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot open the map");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_map_yaml(buffer.str(), path, seed);
}

proto::NavigationProblem load_navigation_problem(const std::string& path, std::uint64_t seed) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "yaml" || ext == "yml") return load_map_yaml(path, seed);
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot open the problem");
  std::stringstream buffer;
  buffer << in.rdbuf();
  proto::NavigationProblem problem;
  google::protobuf::util::JsonParseOptions options;
  const auto status = google::protobuf::util::JsonStringToMessage(buffer.str(), &problem, options);
  if (!status.ok()) throw InputError(path, "json", std::string(status.message()));
  if (problem.name().empty()) {
    auto stem = path.substr(path.find_last_of('/') + 1);
    problem.set_name(stem.substr(0, stem.find_last_of('.')));
  }
  check_problem(problem, path);
  return problem;
}

void check_problem(const proto::NavigationProblem& problem, const std::string& source) {
  if (problem.robots().empty()) throw InputError(source, "robots", "no robots");
  const auto& env = problem.environment();
  if (!(env.xmax() > env.xmin() && env.ymax() > env.ymin()))
    throw InputError(source, "environment.bounds", "empty bounds");
  if (problem.environment().num_samples() < 0 || problem.environment().num_samples() > kMaxSamples)
    throw InputError(source, "environment.num_samples", "must be from 0 (the default, 500) to " + std::to_string(kMaxSamples));
  const detail::World world(problem);
  std::map<std::string, int> names;
  for (const auto& r : problem.robots()) {
    const std::string f = "robots." + r.name();
    if (names[r.name()]++) throw InputError(source, f, "duplicate robot name");
    if (!(r.radius() > 0)) throw InputError(source, f + ".radius", "must be > 0");
    if (r.speed() < 0 || r.speed() > kMaxSpeed)
      throw InputError(source, f + ".speed", "must be from 0 (the default) to " + std::to_string(kMaxSpeed) + " m/s");
    if (r.services_size() != r.action_costs_size())
      throw InputError(source, f + ".action_costs", "one cost per service");
    for (double c : r.action_costs())
      if (!(c >= 0)) throw InputError(source, f + ".action_costs", "costs must be >= 0");
    if (!r.has_start()) throw InputError(source, f + ".start", "missing start");
    if (!world.point_ok(detail::from_proto(r.start()), r.radius()))
      throw InputError(source, f + ".start", "the robot overlaps an obstacle or the bounds at its start");
  }
  for (const auto& g : problem.goals()) {
    const std::string f = "goals." + g.name();
    if (names[g.name()]++) throw InputError(source, f, "duplicate name");
    if (detail::polygon_from_proto(g.region()).size() < 3) throw InputError(source, f + ".region", "degenerate polygon");
    if (detail::crosses_itself(detail::polygon_from_proto(g.region())))
      throw InputError(source, f + ".region", "the polygon crosses itself (list its corners in order around it)");
    if (g.services().empty()) throw InputError(source, f + ".services", "no services");
    if (g.service_types_size() > g.services_size()) throw InputError(source, f + ".service_types", "more types than services");
    if (g.before_size() != g.after_size()) throw InputError(source, f + ".before", "before and after differ in length");
    for (int i = 0; i < g.services_size(); ++i) {
      const bool dbl = i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK;
      int offer = 0;
      for (const auto& r : problem.robots()) offer += service_cost(r, g.services(i)) >= 0;
      if (offer < (dbl ? 2 : 1))
        throw InputError(source, f + ".services", "service '" + g.services(i) + "' is offered by " +
                                                      std::to_string(offer) + " robot(s), needs " + (dbl ? "2" : "1"));
    }
  }
  for (const auto& o : env.obstacles()) {
    const detail::Polygon poly = detail::polygon_from_proto(o);
    if (poly.size() < 3) throw InputError(source, "environment.obstacles." + o.name(), "degenerate polygon");
    if (detail::crosses_itself(poly))
      throw InputError(source, "environment.obstacles." + o.name(), "the polygon crosses itself (list its corners in order around it)");
  }
}

}  // namespace gtamp::nav
