// Reading the authors' map YAML (examples/navigation/authors) and the project's JSON.
#include "gtamp/navigation/problem.hpp"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>

#include "detail.hpp"
#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav {

namespace {

using detail::Vec2;

/// More samples than this is a typo, not a map (the roadmap would take hours).
constexpr int kMaxSamples = 1000000;
/// Faster than this is a typo (and leg times would drown in the rounding of plan times).
constexpr int kMaxSpeed = 100;

/// Levenshtein distance, for the nearest known key of a misspelt one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

double signed_area(const detail::Polygon& poly) {
  double area = 0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    area += poly[j].x * poly[i].y - poly[i].x * poly[j].y;
  return area / 2;
}

bool simple_polygon(const detail::Polygon& poly) {
  return poly.size() >= 3 && std::abs(signed_area(poly)) > 1e-9 && !detail::crosses_itself(poly);
}

/// The corners in an order that makes a simple polygon, as the authors' loader finds one (it
/// tries orderings until shapely calls the polygon valid): the given order first, then the
/// permutations keeping the first corner (up to 8 corners), else the order by angle around
/// their mean. Empty when no order works (e.g. collinear corners).
detail::Polygon simple_ordering(detail::Polygon poly) {
  if (simple_polygon(poly)) return poly;
  if (poly.size() <= 8) {
    std::vector<std::size_t> order(poly.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    while (std::next_permutation(order.begin() + 1, order.end())) {
      detail::Polygon trial;
      for (std::size_t i : order) trial.push_back(poly[i]);
      if (simple_polygon(trial)) return trial;
    }
    return {};
  }
  Vec2 mean;
  for (const auto& p : poly) mean = mean + (1.0 / static_cast<double>(poly.size())) * p;
  std::stable_sort(poly.begin(), poly.end(), [&](Vec2 a, Vec2 b) {
    return std::atan2(a.y - mean.y, a.x - mean.x) < std::atan2(b.y - mean.y, b.x - mean.x);
  });
  return simple_polygon(poly) ? poly : detail::Polygon{};
}

std::string corner_list(const detail::Polygon& poly) {
  std::string out;
  char buf[64];
  for (const auto& p : poly) {
    std::snprintf(buf, sizeof buf, "%s[%g, %g]", out.empty() ? "" : ", ", p.x, p.y);
    out += buf;
  }
  return out;
}

proto::NavPolygon to_polygon(const std::string& name, const detail::Polygon& corners) {
  proto::NavPolygon poly;
  poly.set_name(name);
  for (const auto& v : corners) *poly.add_corners() = detail::to_proto(v);
  *poly.add_corners() = poly.corners(0);
  return poly;
}

struct Ctx {
  std::string source;
  MapReport* report = nullptr;
  static std::string at_line(const YAML::Node& node) {
    const int line = node.IsDefined() && !node.Mark().is_null() ? node.Mark().line + 1 : 0;
    return line > 0 ? "line " + std::to_string(line) + ": " : std::string();
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& msg) const {
    throw InputError(source, key, at_line(node) + msg);
  }
  void warn(const YAML::Node& node, const std::string& key, const std::string& msg) const {
    const std::string text = source + ": " + key + ": " + at_line(node) + msg;
    if (report)
      report->warnings.push_back(text);
    else
      detail::logger()->warn("{}", text);
  }
  /// Warns about each key of `node` that is not in `known`, naming the nearest known key when
  /// it is a likely misspelling (an unknown key is ignored, as the authors' loader ignores it).
  void check_keys(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> known) const {
    if (!node.IsMap()) return;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) continue;
      const std::string key = entry.first.Scalar();
      std::string nearest;
      std::size_t best = std::string::npos;
      for (const char* k : known) {
        const std::size_t d = edit_distance(key, k);
        if (d == 0) best = 0;
        if (d < best) best = d, nearest = k;
      }
      if (best == 0) continue;
      const bool close = best <= std::max<std::size_t>(2, key.size() / 3);
      warn(entry.first, path + "." + key,
           "unknown key '" + key + "' ignored" + (close ? " (did you mean '" + nearest + "'?)" : std::string()));
    }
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
      fail(node, path,
           "expected a number, got '" + (node.IsScalar() ? node.Scalar() : std::string("<non-scalar>")) + "'");
    }
  }
  /// A whole number in [lo, hi].
  int count(const YAML::Node& node, const std::string& path, int lo, int hi) const {
    const double v = number(node, path);
    if (v != std::floor(v) || v < lo || v > hi)
      fail(node, path,
           "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
               node.Scalar());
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
  Vec2 point(const YAML::Node& node, const std::string& path) const {
    const auto xy = numbers(node, path);
    if (xy.size() != 2) fail(node, path, "a point needs two numbers [x, y]");
    return {xy[0], xy[1]};
  }
  /// `shape: rectangle`: `center`, `length` (along x), `width` and `rotation` (degrees,
  /// counterclockwise about the centre), as the authors' loader reads it.
  proto::NavPolygon rectangle(const YAML::Node& parent, const std::string& name, const std::string& path) const {
    const Vec2 c = point(need(parent, "center", path), path + ".center");
    const double length = number(need(parent, "length", path), path + ".length");
    const double width = number(need(parent, "width", path), path + ".width");
    const double turn = parent["rotation"] ? number(parent["rotation"], path + ".rotation") * M_PI / 180 : 0.0;
    if (!(length > 0 && width > 0)) fail(parent, path, "a rectangle needs length > 0 and width > 0");
    detail::Polygon corners;
    for (const auto& [u, v] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}) {
      const double x = u * length, y = v * width;
      corners.push_back({c.x + x * std::cos(turn) - y * std::sin(turn), c.y + x * std::sin(turn) + y * std::cos(turn)});
    }
    return to_polygon(name, corners);
  }
  /// `corners` in any order (see simple_ordering); a reordering is a warning.
  proto::NavPolygon polygon(const YAML::Node& parent, const std::string& name, const std::string& path) const {
    const YAML::Node corners = need(parent, "corners", path);
    if (!corners.IsSequence()) fail(corners, path + ".corners", "expected a list of [x, y] corners");
    detail::Polygon given;
    for (const auto& c : corners) {
      const Vec2 p = point(c, path + ".corners");
      bool repeated = false;  // the authors repeat the first corner at the end
      for (const auto& q : given) repeated = repeated || detail::dist(p, q) < 1e-12;
      if (!repeated) given.push_back(p);
    }
    if (given.size() < 3) fail(corners, path + ".corners", "a polygon needs at least 3 distinct corners");
    const detail::Polygon ordered = simple_ordering(given);
    if (ordered.empty())
      fail(corners, path + ".corners", "no order of the corners gives a polygon that does not cross itself");
    const bool reordered = !std::equal(ordered.begin(), ordered.end(), given.begin(), given.end(),
                                       [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; });
    if (reordered)
      warn(corners, path + ".corners",
           "the corners are not in order around the polygon (it would cross itself); read as " + corner_list(ordered));
    return to_polygon(name, ordered);
  }
  /// An obstacle or goal shape: `shape: polygon` (the default) or `rectangle` (obstacles only).
  proto::NavPolygon shape(const YAML::Node& parent, const std::string& name, const std::string& path,
                          bool rectangle_allowed) const {
    const std::string kind = parent["shape"] && parent["shape"].IsScalar() ? parent["shape"].Scalar() : "polygon";
    if (kind == "rectangle" && rectangle_allowed) return rectangle(parent, name, path);
    if (kind != "polygon")
      fail(parent["shape"], path + ".shape",
           "unknown shape '" + kind + "' (" + (rectangle_allowed ? "polygon or rectangle" : "polygon") + ")");
    return polygon(parent, name, path);
  }
};

proto::NavPolygon square(const std::string& name, Vec2 c, double side) {
  const double h = side / 2;
  return to_polygon(name, {{c.x - h, c.y - h}, {c.x - h, c.y + h}, {c.x + h, c.y + h}, {c.x + h, c.y - h}});
}

/// A random obstacle of `corners` corners around `c` within `radius`: corners at angles spread
/// evenly with a jitter of 40 % of the spacing, so no gap between neighbours reaches half a turn
/// and the polygon is star-shaped about `c` (it never crosses itself).
detail::Polygon random_obstacle(Rng& rng, Vec2 c, double radius, int corners) {
  const double spacing = 2 * M_PI / corners, offset = rng.uniform(0, spacing);
  detail::Polygon poly;
  for (int i = 0; i < corners; ++i) {
    const double a = offset + spacing * (i + rng.uniform(-0.4, 0.4));
    const double r = radius * rng.uniform(0.6, 1.0);
    poly.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return poly;
}

struct RandomBlock {
  double diameter = 1.0;
  int max_goals = 0, max_obstacles = 0, max_polygon = 7;
};

RandomBlock read_random_block(const YAML::Node& random, const Ctx& ctx, proto::NavEnvironment& env) {
  ctx.check_keys(random, "random",
                 {"bounds", "number_of_samples", "max_num_goals", "max_num_obstacles", "max_polygon", "diameter"});
  ctx.bounds(random, "random", env);
  if (random["number_of_samples"])
    env.set_num_samples(ctx.count(random["number_of_samples"], "random.number_of_samples", 1, kMaxSamples));
  RandomBlock b;
  if (random["diameter"]) b.diameter = ctx.number(random["diameter"], "random.diameter");
  if (random["max_num_goals"]) b.max_goals = ctx.count(random["max_num_goals"], "random.max_num_goals", 0, 10000);
  if (random["max_num_obstacles"])
    b.max_obstacles = ctx.count(random["max_num_obstacles"], "random.max_num_obstacles", 0, 10000);
  if (random["max_polygon"]) b.max_polygon = ctx.count(random["max_polygon"], "random.max_polygon", 3, 1000);
  if (!(b.diameter > 0)) ctx.fail(random["diameter"], "random.diameter", "must be > 0");
  return b;
}

// The random: block (see docs/navigation.md): robot starts, square goals, random
// simple polygons, all drawn from `seed`. Returns what it drew, in words.
std::string draw_random(proto::NavigationProblem& problem, const YAML::Node& random, const Ctx& ctx, std::uint64_t seed,
                        bool have_obstacles, bool have_goals) {
  auto* env = problem.mutable_environment();
  const RandomBlock block = read_random_block(random, ctx, *env);
  const double diameter = block.diameter;
  Rng rng(mix_seed(seed, 0x6d6170));
  std::vector<std::pair<Vec2, double>> placed;  // centre, radius
  auto clear = [&](Vec2 p, double r, double gap) {
    for (const auto& [q, rq] : placed)
      if (detail::dist(p, q) < r + rq + gap) return false;
    return true;
  };
  const double lo_x = env->xmin() + diameter, hi_x = env->xmax() - diameter, lo_y = env->ymin() + diameter,
               hi_y = env->ymax() - diameter;
  if (lo_x >= hi_x || lo_y >= hi_y) ctx.fail(random["bounds"], "random.bounds", "bounds too small for the diameter");
  int starts = 0;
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
    ++starts;
  }
  int goals = 0;
  if (!have_goals) {
    std::vector<std::string> services;
    for (const auto& r : problem.robots())
      for (const auto& s : r.services())
        if (std::find(services.begin(), services.end(), s) == services.end()) services.push_back(s);
    std::vector<Vec2> centres;
    for (int g = 0; g < block.max_goals; ++g) {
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
      ++goals;
    }
  }
  int obstacles = 0;
  if (!have_obstacles) {
    const int most_corners = std::max(4, std::min(block.max_polygon, 7));
    for (int o = 0; o < block.max_obstacles; ++o) {
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const Vec2 c{rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y)};
        const double rad = rng.uniform(0.3, 0.5) * diameter * 1.5;
        if (!clear(c, rad, diameter)) continue;
        const int n = 4 + static_cast<int>(rng.index(static_cast<std::size_t>(most_corners - 3)));
        char name[32];
        std::snprintf(name, sizeof name, "obstacle%04d", o);
        *env->add_obstacles() = to_polygon(name, random_obstacle(rng, c, rad, n));
        placed.emplace_back(c, rad);
        ++obstacles;
        break;
      }
    }
  }
  std::ostringstream drawn;
  drawn << "random: seed " << seed << " drew " << starts << " robot start(s), ";
  if (have_goals)
    drawn << "no goals (the map gives them), ";
  else
    drawn << goals << " goal(s) of max_num_goals " << block.max_goals << ", ";
  if (have_obstacles)
    drawn << "no obstacles (the map gives them)";
  else
    drawn << obstacles << " obstacle(s) of max_num_obstacles " << block.max_obstacles;
  return drawn.str();
}

void parse_robot(const Ctx& ctx, const std::string& name, const YAML::Node& r, bool random, proto::NavRobot& robot) {
  const std::string path = "robots.robot." + name;
  if (!r.IsMap()) ctx.fail(r, path, "expected a mapping (state, robot_radius, service, action_cost)");
  ctx.check_keys(r, path, {"state", "robot_radius", "service", "action_cost", "ctr_parameter", "dwa_parameter"});
  robot.set_name(name);
  if (r["state"]) {
    const auto s = ctx.numbers(r["state"], path + ".state");
    if (s.size() < 2) ctx.fail(r["state"], path + ".state", "expected [x, y, yaw, v, omega]");
    robot.mutable_start()->set_x(s[0]);
    robot.mutable_start()->set_y(s[1]);
  } else if (!random) {
    ctx.need(r, "state", path);
  }
  robot.set_radius(ctx.number(ctx.need(r, "robot_radius", path), path + ".robot_radius"));
  if (r["service"])
    for (const auto& s : ctx.list(r["service"], path + ".service")) robot.add_services(s);
  else
    ctx.warn(r, path + ".service", "no 'service': the robot offers no service (it only moves)");
  std::vector<double> costs;
  if (r["action_cost"] || robot.services_size() > 0)
    costs = ctx.numbers(ctx.need(r, "action_cost", path), path + ".action_cost");
  const auto services = static_cast<std::size_t>(robot.services_size());
  if (costs.size() < services)
    ctx.fail(r["action_cost"], path + ".action_cost",
             "has " + std::to_string(costs.size()) + " costs for " + std::to_string(services) + " services");
  if (costs.size() > services)
    ctx.warn(r["action_cost"], path + ".action_cost",
             "has " + std::to_string(costs.size()) + " costs for " + std::to_string(services) +
                 " services; the costs after the first " + std::to_string(services) +
                 " are ignored (as the authors' loader does)");
  for (std::size_t i = 0; i < services; ++i) robot.add_action_costs(costs[i]);
  if (r["ctr_parameter"]) {
    const auto c = ctx.numbers(r["ctr_parameter"], path + ".ctr_parameter");
    if (c.empty() || c[0] <= 0 || c[0] > kMaxSpeed)
      ctx.fail(r["ctr_parameter"], path + ".ctr_parameter",
               "max speed must be > 0 and at most " + std::to_string(kMaxSpeed) + " m/s");
    robot.set_speed(c[0]);
  }
}

void parse_robots(const Ctx& ctx, const YAML::Node& root, bool random, proto::NavigationProblem& problem) {
  const YAML::Node robots = ctx.need(root, "robots", "map");
  ctx.check_keys(robots, "robots", {"num_of_robot", "robot"});
  const YAML::Node robot_map = ctx.need(robots, "robot", "robots");
  if (!robot_map.IsMap()) ctx.fail(robot_map, "robots.robot", "expected a mapping of robot names");
  for (const auto& entry : robot_map)
    parse_robot(ctx, entry.first.as<std::string>(), entry.second, random, *problem.add_robots());
  if (robots["num_of_robot"] && ctx.number(robots["num_of_robot"], "robots.num_of_robot") != problem.robots_size())
    ctx.warn(robots["num_of_robot"], "robots.num_of_robot",
             "says " + robots["num_of_robot"].Scalar() + " but " + std::to_string(problem.robots_size()) +
                 " robots are listed; the listed ones are read");
}

void parse_order(const Ctx& ctx, const YAML::Node& order, const std::string& path, proto::NavGoal& goal) {
  for (const auto& o : ctx.list(order, path + ".order")) {
    const auto dash = o.find('-');
    if (dash == std::string::npos) ctx.fail(order, path + ".order", "expected 'first-second', got '" + o + "'");
    const std::string a = o.substr(0, dash), b = o.substr(dash + 1);
    for (const auto& s : {a, b})
      if (std::find(goal.services().begin(), goal.services().end(), s) == goal.services().end())
        ctx.fail(order, path + ".order", "service '" + s + "' is not a service of the goal");
    goal.add_before(a);
    goal.add_after(b);
  }
}

void parse_goal(const Ctx& ctx, const std::string& name, const YAML::Node& g, proto::NavGoal& goal) {
  const std::string path = "goals.goal." + name;
  if (!g.IsMap()) ctx.fail(g, path, "expected a mapping (corners, service, service_type)");
  ctx.check_keys(g, path, {"corners", "based", "shape", "service", "service_type", "order"});
  goal.set_name(name);
  *goal.mutable_region() = ctx.shape(g, name, path, false);
  if (g["based"] && g["based"].IsScalar() && g["based"].Scalar() == "obstacle")
    ctx.warn(g["based"], path + ".based",
             "'based: obstacle' is read as a goal region robots stand in to work (not as an obstacle)");
  for (const auto& s : ctx.list(ctx.need(g, "service", path), path + ".service")) goal.add_services(s);
  std::vector<std::string> types;
  if (g["service_type"]) types = ctx.list(g["service_type"], path + ".service_type");
  if (!types.empty() && static_cast<int>(types.size()) != goal.services_size())
    ctx.fail(g["service_type"], path + ".service_type", "needs one type per service");
  for (int i = 0; i < goal.services_size(); ++i) {
    const std::string t = types.empty() ? "single_task" : types[i];
    if (t == "single_task")
      goal.add_service_types(proto::SINGLE_TASK);
    else if (t == "double_task")
      goal.add_service_types(proto::DOUBLE_TASK);
    else
      ctx.fail(g["service_type"], path + ".service_type", "unknown type '" + t + "' (single_task or double_task)");
  }
  if (g["order"]) parse_order(ctx, g["order"], path, goal);
}

void parse_goals(const Ctx& ctx, const YAML::Node& goals, proto::NavigationProblem& problem) {
  ctx.check_keys(goals, "goals", {"num_of_goals", "goal"});
  const YAML::Node goal_map = ctx.need(goals, "goal", "goals");
  if (!goal_map.IsMap()) ctx.fail(goal_map, "goals.goal", "expected a mapping of goal names");
  for (const auto& entry : goal_map) parse_goal(ctx, entry.first.as<std::string>(), entry.second, *problem.add_goals());
  if (goals["num_of_goals"] && ctx.number(goals["num_of_goals"], "goals.num_of_goals") != problem.goals_size())
    ctx.warn(goals["num_of_goals"], "goals.num_of_goals",
             "says " + goals["num_of_goals"].Scalar() + " but " + std::to_string(problem.goals_size()) +
                 " goals are listed; the listed ones are read");
}

/// The `obstacles` mapping of `parent` (`path` names it); empty (`obstacles:` with nothing
/// under it) is a map without obstacles, as the authors' loader reads it.
void parse_obstacles(const Ctx& ctx, const YAML::Node& parent, const std::string& path, proto::NavEnvironment& env) {
  const YAML::Node obstacles = parent["obstacles"];
  if (obstacles.IsNull()) {
    for (const auto& entry : parent)  // the line of the key: an empty value has none of its own
      if (entry.first.IsScalar() && entry.first.Scalar() == "obstacles")
        ctx.warn(entry.first, path, "empty: the map has no obstacles");
    return;
  }
  if (!obstacles.IsMap()) ctx.fail(obstacles, path, "expected a mapping of obstacles");
  for (const auto& entry : obstacles) {
    const std::string name = entry.first.as<std::string>();
    const std::string key = path + "." + name;
    if (!entry.second.IsMap()) ctx.fail(entry.second, key, "expected a mapping (shape, corners)");
    ctx.check_keys(entry.second, key, {"corners", "shape", "center", "length", "width", "rotation"});
    *env.add_obstacles() = ctx.shape(entry.second, name, key, true);
  }
}

/// `environment` (bounds, samples, obstacles); true when it gives obstacles (even none).
bool parse_environment(const Ctx& ctx, const YAML::Node& env, proto::NavEnvironment& e) {
  ctx.check_keys(env, "environment", {"num_of_samples", "bounds", "obstacles"});
  ctx.bounds(env, "environment", e);
  e.set_num_samples(
      ctx.count(ctx.need(env, "num_of_samples", "environment"), "environment.num_of_samples", 1, kMaxSamples));
  if (!env["obstacles"]) return false;
  parse_obstacles(ctx, env, "environment.obstacles", e);
  return true;
}

void parse_map(const Ctx& ctx, const YAML::Node& root, std::uint64_t seed, proto::NavigationProblem& problem) {
  const YAML::Node random = root["random"];
  if (random)
    ctx.check_keys(root, "map", {"robots", "goals", "environment", "random", "obstacles"});
  else
    ctx.check_keys(root, "map", {"robots", "goals", "environment", "random"});
  parse_robots(ctx, root, random.IsDefined(), problem);
  if (root["goals"])
    parse_goals(ctx, root["goals"], problem);
  else if (!random)
    ctx.need(root, "goals", "map");
  bool have_obstacles = false;
  if (root["environment"])
    have_obstacles = parse_environment(ctx, root["environment"], *problem.mutable_environment());
  else if (!random)
    ctx.need(root, "environment", "map");
  if (random && root["obstacles"]) {  // the fixed obstacles of a random map, as the authors place them
    parse_obstacles(ctx, root, "obstacles", *problem.mutable_environment());
    have_obstacles = true;
  }
  if (!random) return;
  const std::string drawn = draw_random(problem, random, ctx, seed, have_obstacles, root["goals"].IsDefined());
  if (ctx.report) ctx.report->drawn = drawn;
}

}  // namespace

double robot_speed(const proto::NavRobot& robot) { return robot.speed() > 0 ? robot.speed() : 1.0; }

double service_cost(const proto::NavRobot& robot, const std::string& service) {
  for (int i = 0; i < robot.services_size(); ++i)
    if (robot.services(i) == service) return i < robot.action_costs_size() ? robot.action_costs(i) : -1;
  return -1;
}

proto::NavigationProblem parse_map_yaml(const std::string& text, const std::string& source, std::uint64_t seed,
                                        MapReport* report) {
  Ctx ctx{source, report};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, "yaml", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source, "yaml", "the map must be a YAML mapping");
  proto::NavigationProblem problem;
  {
    auto stem = source.substr(source.find_last_of('/') + 1);
    problem.set_name(stem.substr(0, stem.find_last_of('.')));
  }
  // The checks name what they expect; yaml-cpp's own (a key looked up in a scalar, a number
  // that is not one) are bad input too, not internal errors.
  try {
    parse_map(ctx, root, seed, problem);
    check_problem(problem, source);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "yaml",
                     (e.mark.is_null() ? std::string() : "line " + std::to_string(e.mark.line + 1) + ": ") + e.msg);
  }
  return problem;
}

proto::NavigationProblem load_map_yaml(const std::string& path, std::uint64_t seed, MapReport* report) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot open the map");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_map_yaml(buffer.str(), path, seed, report);
}

proto::NavigationProblem load_navigation_problem(const std::string& path, std::uint64_t seed, MapReport* report) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "yaml" || ext == "yml") return load_map_yaml(path, seed, report);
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

namespace {

/// Two robots whose start discs overlap collide at t = 0: no plan can exist.
void check_starts_apart(const proto::NavigationProblem& problem, const std::string& source) {
  for (int i = 0; i < problem.robots_size(); ++i)
    for (int j = i + 1; j < problem.robots_size(); ++j) {
      const auto &a = problem.robots(i), &b = problem.robots(j);
      const double d = detail::dist(detail::from_proto(a.start()), detail::from_proto(b.start()));
      if (d >= a.radius() + b.radius()) continue;
      char buf[160];
      std::snprintf(
          buf, sizeof buf,
          "robots '%s' and '%s' start %.3f m apart, closer than the sum of their radii (%.3f m): they overlap",
          a.name().c_str(), b.name().c_str(), d, a.radius() + b.radius());
      throw InputError(source, "robots." + b.name() + ".start", buf);
    }
}

}  // namespace

void check_problem(const proto::NavigationProblem& problem, const std::string& source) {
  if (problem.robots().empty()) throw InputError(source, "robots", "no robots");
  const auto& env = problem.environment();
  if (!(env.xmax() > env.xmin() && env.ymax() > env.ymin()))
    throw InputError(source, "environment.bounds", "empty bounds");
  if (problem.environment().num_samples() < 0 || problem.environment().num_samples() > kMaxSamples)
    throw InputError(source, "environment.num_samples",
                     "must be from 0 (the default, 500) to " + std::to_string(kMaxSamples));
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
  check_starts_apart(problem, source);
  for (const auto& g : problem.goals()) {
    const std::string f = "goals." + g.name();
    if (names[g.name()]++) throw InputError(source, f, "duplicate name");
    if (detail::polygon_from_proto(g.region()).size() < 3)
      throw InputError(source, f + ".region", "degenerate polygon");
    if (detail::crosses_itself(detail::polygon_from_proto(g.region())))
      throw InputError(source, f + ".region", "the polygon crosses itself (list its corners in order around it)");
    if (g.services().empty()) throw InputError(source, f + ".services", "no services");
    if (g.service_types_size() > g.services_size())
      throw InputError(source, f + ".service_types", "more types than services");
    if (g.before_size() != g.after_size()) throw InputError(source, f + ".before", "before and after differ in length");
    for (int i = 0; i < g.services_size(); ++i) {
      const bool dbl = i < g.service_types_size() && g.service_types(i) == proto::DOUBLE_TASK;
      int offer = 0;
      for (const auto& r : problem.robots()) offer += service_cost(r, g.services(i)) >= 0;
      if (offer < (dbl ? 2 : 1))
        throw InputError(source, f + ".services",
                         "service '" + g.services(i) + "' is offered by " + std::to_string(offer) +
                             " robot(s), needs " + (dbl ? "2" : "1"));
    }
  }
  for (const auto& o : env.obstacles()) {
    const detail::Polygon poly = detail::polygon_from_proto(o);
    if (poly.size() < 3) throw InputError(source, "environment.obstacles." + o.name(), "degenerate polygon");
    if (detail::crosses_itself(poly))
      throw InputError(source, "environment.obstacles." + o.name(),
                       "the polygon crosses itself (list its corners in order around it)");
  }
}

}  // namespace gtamp::nav
