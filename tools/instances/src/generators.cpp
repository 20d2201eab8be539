// Seeded instance generators for the packaging and box-moving domains of Sec. 5.2.
#include "gtamp/instances/generators.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/type_resolver_util.h>

#include <fstream>
#include <memory>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "gtamp/core/error.hpp"
#include "gtamp/core/rng.hpp"
#include "gtamp/predicates/predicates.hpp"

namespace gtamp::instances {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kTableTop = 0.8;  // packaging table top (m)
constexpr double kCube = 0.06;     // cube edge (m)
constexpr double kBarLength = 0.18, kBarWidth = 0.05;
constexpr double kObjectGap = 0.008;                  // smallest gap between two movable objects (m)
constexpr double kReachMin = 0.22, kReachMax = 0.70;  // top-grasp reach of a Kinova on the table

// ---- proto builders -------------------------------------------------------------------------
void set_pose(proto::Pose* pose, double x, double y, double z, double yaw = 0.0) {
  pose->clear_xyz();
  pose->add_xyz(x), pose->add_xyz(y), pose->add_xyz(z);
  pose->clear_rpy();
  if (yaw != 0.0) pose->add_rpy(0.0), pose->add_rpy(0.0), pose->add_rpy(yaw);
}

void set_box(proto::Object* object, double sx, double sy, double sz) {
  auto* box = object->mutable_shape()->mutable_box();
  box->add_size(sx), box->add_size(sy), box->add_size(sz);
}

void add_region(proto::Problem& p, const std::string& name, double x, double y, double z, double yaw, double sx,
                double sy, double sz) {
  auto* r = p.add_regions();
  r->set_name(name);
  set_pose(r->mutable_pose(), x, y, z, yaw);
  r->add_size(sx), r->add_size(sy), r->add_size(sz);
}

void add_grasp(proto::GraspSet* set, const std::string& name, double x, double y, double z, double roll, double yaw) {
  auto* g = set->add_grasps();
  g->set_name(name);
  auto* t = g->mutable_tool_in_object();
  t->add_xyz(x), t->add_xyz(y), t->add_xyz(z);
  t->add_rpy(roll), t->add_rpy(0.0), t->add_rpy(yaw);
}

proto::GraspSet* add_grasp_set(proto::Robot* robot, const std::string& object_class, int symmetric_about_z) {
  auto* set = robot->add_grasp_sets();
  set->set_object_class(object_class);
  set->set_symmetric_about_z(symmetric_about_z);
  return set;
}

// A Kinova Gen2 on the table with the recommended home and the grasps of examples/packaging.json.
void add_kinova(proto::Problem& p, const std::string& name, const std::string& urdf_dir, double x, double y,
                double yaw) {
  auto* r = p.add_robots();
  r->set_name(name);
  r->set_urdf(urdf_dir + "/kinova_gen2_6dof.urdf");
  set_pose(r->mutable_base_pose(), x, y, kTableTop + 0.01, yaw);
  auto& home = *r->mutable_home();
  home["joint_1"] = 0.0;
  home["joint_2"] = 3.141592654;
  home["joint_3"] = 4.188790205;
  home["joint_4"] = 1.570796327;
  home["joint_5"] = 3.141592654;
  home["joint_6"] = 0.0;
  auto* cube = add_grasp_set(r, "cube", 4);
  add_grasp(cube, "top", 0, 0, 0, 3.141592654, 0);
  auto* bar = add_grasp_set(r, "bar", 2);
  add_grasp(bar, "end_a", -0.06, 0, 0, 3.141592654, 1.570796327);
  add_grasp(bar, "end_b", 0.06, 0, 0, 3.141592654, 1.570796327);
}

// ---- planar geometry ------------------------------------------------------------------------
struct Rect {  // an oriented rectangle in the table plane
  double x = 0, y = 0, yaw = 0, hx = 0, hy = 0;
  std::array<std::array<double, 2>, 4> corners() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    std::array<std::array<double, 2>, 4> out{};
    const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
    for (int i = 0; i < 4; ++i) out[i] = {x + c * sx[i] * hx - s * sy[i] * hy, y + s * sx[i] * hx + c * sy[i] * hy};
    return out;
  }
  bool contains(double px, double py, double margin = 0.0) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double lx = c * (px - x) + s * (py - y), ly = -s * (px - x) + c * (py - y);
    return std::abs(lx) <= hx - margin && std::abs(ly) <= hy - margin;
  }
  bool inside(const Rect& outer, double margin = 0.0) const {
    for (const auto& p : corners())
      if (!outer.contains(p[0], p[1], margin)) return false;
    return true;
  }
};

// Separating-axis test for two rectangles grown by `margin`.
bool overlap(const Rect& a, const Rect& b, double margin) {
  Rect ga = a, gb = b;
  ga.hx += margin / 2, ga.hy += margin / 2, gb.hx += margin / 2, gb.hy += margin / 2;
  for (const Rect* r : {&ga, &gb})
    for (int k = 0; k < 2; ++k) {
      const double ax = k == 0 ? std::cos(r->yaw) : -std::sin(r->yaw);
      const double ay = k == 0 ? std::sin(r->yaw) : std::cos(r->yaw);
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : ga.corners())
        amin = std::min(amin, p[0] * ax + p[1] * ay), amax = std::max(amax, p[0] * ax + p[1] * ay);
      for (const auto& p : gb.corners())
        bmin = std::min(bmin, p[0] * ax + p[1] * ay), bmax = std::max(bmax, p[0] * ax + p[1] * ay);
      if (amax < bmin || bmax < amin) return false;
    }
  return true;
}

// ---- packaging layout -----------------------------------------------------------------------
struct Base {
  double x, y, yaw;
};
struct GoalBox {
  Rect rect;
  std::vector<int> robots;
};  // robots that reach its centre
struct Handover {
  double x, y, yaw;
  int a, b;
};

struct PackagingLayout {
  std::vector<Base> bases;
  double table_x = 0, table_y = 0;  // full table size
  Rect start;                       // start region footprint
  std::vector<GoalBox> goals;
  std::vector<Handover> handovers;
};

double reach_distance(const Base& b, double x, double y) { return std::hypot(x - b.x, y - b.y); }

PackagingLayout packaging_layout(int robots, int others, const std::vector<double>& goal_sizes) {
  PackagingLayout l;
  if (robots == 2) {
    // The layout of examples/packaging.json: arms at the short ends facing each other.
    l.bases = {{-0.55, 0, 0}, {0.55, 0, kPi}};
    l.table_x = 1.6, l.table_y = 0.9;
    l.start = {-0.16, 0, 0, 0.26, 0.38};
    l.goals = {{{0.30, 0, 0, goal_sizes[0] / 2, goal_sizes[0] / 2}, {}},
               {{0.0, 0.45 - 0.01 - goal_sizes[1] / 2, 0, goal_sizes[1] / 2, goal_sizes[1] / 2}, {}},
               {{0.22, -0.45 + 0.03 + goal_sizes[2] / 2, 0, goal_sizes[2] / 2, goal_sizes[2] / 2}, {}}};
    l.handovers = {{0, 0, kPi, 0, 1}};
  } else {
    // A ring of arms facing the centre of a square table; neighbours 0.52-1.07 m apart, so
    // every neighbour pair shares the workspace between them. From 7 arms on the ring keeps
    // the 6-arm radius: a wider one would put the centre out of reach.
    const double r = 0.56 + 0.02 * std::min(robots, 6);
    for (int i = 0; i < robots; ++i) {
      const double th = kPi + 2 * kPi * i / robots;
      l.bases.push_back({r * std::cos(th), r * std::sin(th), std::remainder(th + kPi, 2 * kPi)});
    }
    l.table_x = l.table_y = 2 * (r + 0.32);
    // The start region grows past 20 other objects (0.24 m to 0.40 m half-width at 40).
    const double half = 0.24 + 0.008 * std::max(0, others - 20);
    l.start = {0, 0, 0, half, half};
    for (int k = 0; k < 3; ++k) {
      const int a = k * robots / 3;
      const double phi = kPi + 2 * kPi * a / robots + kPi / robots;
      const double rg = r * std::cos(kPi / robots) + 0.12;
      l.goals.push_back(
          {{rg * std::cos(phi), rg * std::sin(phi), std::remainder(phi, 2 * kPi), goal_sizes[k] / 2, goal_sizes[k] / 2},
           {}});
    }
    for (int i = 0; i < robots; ++i) {
      const int j = (i + 1) % robots;
      const Base &a = l.bases[i], &b = l.bases[j];
      l.handovers.push_back({(a.x + b.x) / 2, (a.y + b.y) / 2, std::atan2(b.y - a.y, b.x - a.x), i, j});
    }
  }
  for (auto& g : l.goals)
    for (int i = 0; i < robots; ++i) {
      const double d = reach_distance(l.bases[i], g.rect.x, g.rect.y);
      if (d >= kReachMin && d <= kReachMax - 0.04) g.robots.push_back(i);
    }
  return l;
}

struct Placed {
  std::string name;
  bool bar = false;
  Rect rect;
  int goal = -1;  // index into layout.goals, or -1
};

std::vector<int> robots_reaching(const PackagingLayout& l, const Rect& r) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(l.bases.size()); ++i) {
    const double d = reach_distance(l.bases[i], r.x, r.y);
    if (d >= kReachMin && d <= kReachMax) out.push_back(i);
  }
  return out;
}

// Can the object at `r` get to goal box `goal`: one robot reaches both, or (bars) a handover
// point joins a robot at the start with a robot at the goal.
bool goal_feasible(const PackagingLayout& l, const Rect& r, int goal, bool bar) {
  const auto pick = robots_reaching(l, r);
  const auto& place = l.goals[goal].robots;
  for (int a : pick)
    if (std::find(place.begin(), place.end(), a) != place.end()) return true;
  if (!bar) return false;
  for (const auto& h : l.handovers)
    for (int a : pick)
      for (int b : place)
        if ((h.a == a && h.b == b) || (h.a == b && h.b == a)) return true;
  return false;
}

class PackagingBuilder {
 public:
  PackagingBuilder(const PackagingSpec& spec, const PackagingLayout& layout, Rng& rng)
      : spec_(spec), l_(layout), rng_(rng) {}

  bool fits(const Rect& r) const {
    if (!r.inside(l_.start, 0.004)) return false;
    for (const auto& g : l_.goals)
      if (overlap(r, g.rect, 0.01)) return false;
    for (const auto& o : placed_)
      if (overlap(r, o.rect, kObjectGap)) return false;
    return !robots_reaching(l_, r).empty();
  }

  std::optional<std::vector<Placed>> build() {
    placed_.clear();
    const int G = spec_.goals;
    // Goal objects: M1 is a bar for goal box 0; the cubes alternate between boxes 1 and 2.
    for (int g = 0; g < G; ++g) {
      Placed p;
      p.name = "M" + std::to_string(g + 1);
      p.bar = g == 0;
      p.goal = g == 0 ? 0 : 1 + (g - 1) % 2;
      bool ok = false;
      for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
        double x = rng_.uniform(l_.start.x - l_.start.hx, l_.start.x + l_.start.hx);
        const double y = rng_.uniform(l_.start.y - l_.start.hy, l_.start.y + l_.start.hy);
        // Two arms: put the bar on R1's side more often than not, so that it needs the handover.
        if (p.bar && spec_.robots == 2 && rng_.uniform(0, 1) < 0.6) x = rng_.uniform(-0.36, -0.21);
        const double yaw = p.bar ? rng_.uniform(-0.3, 0.3) : rng_.uniform(-kPi / 4, kPi / 4);
        p.rect = p.bar ? Rect{x, y, yaw, kBarLength / 2, kBarWidth / 2} : Rect{x, y, yaw, kCube / 2, kCube / 2};
        ok = fits(p.rect) && goal_feasible(l_, p.rect, p.goal, p.bar);
      }
      if (!ok) return std::nullopt;
      placed_.push_back(p);
    }
    // Blockers: some goal objects get cubes right beside them, where the fingers go. A cube
    // gets two, on adjacent faces, so that both finger axes of the top grasp are blocked and
    // one blocker must move (a single one leaves the other axis free); cubes come first,
    // then the bar (one beside an end).
    int next_other = 1;
    const int blocked = std::min(G, std::max(1, spec_.others / 3));
    std::vector<int> order;
    for (int g = 1; g < G; ++g) order.push_back(g);
    order.push_back(0);
    int remaining = spec_.others;
    int blockers_placed = 0;
    for (int k = 0; k < blocked && remaining > 0; ++k) {
      const int g = order[static_cast<std::size_t>(k)];
      const int want = placed_[static_cast<std::size_t>(g)].bar ? 1 : std::min(2, remaining);
      // `want` blockers on consecutive faces, starting from a random one; all or none.
      const int first_face = static_cast<int>(rng_.index(4));
      bool done = false;
      for (int attempt = 0; attempt < 40 && !done; ++attempt) {
        const std::size_t before = placed_.size();
        for (int b = 0; b < want; ++b) {
          const Rect r = beside(placed_[static_cast<std::size_t>(g)], (first_face + attempt + b) % 4,
                                rng_.uniform(kObjectGap + 0.002, 0.016));
          if (!fits(r)) break;
          placed_.push_back({"O" + std::to_string(next_other + b), false, r, -1});
        }
        done = static_cast<int>(placed_.size() - before) == want;
        if (!done) placed_.resize(before);
      }
      if (!done) return std::nullopt;
      next_other += want, remaining -= want, blockers_placed += want;
    }
    if (spec_.others > 0 && blockers_placed == 0) return std::nullopt;
    // Clutter: half of the rest next to an object already placed, half anywhere.
    while (remaining > 0) {
      bool ok = false;
      for (int attempt = 0; attempt < 300 && !ok; ++attempt) {
        Rect r;
        if (rng_.uniform(0, 1) < 0.5) {
          const auto& near = placed_[rng_.index(placed_.size())];
          r = beside(near, static_cast<int>(rng_.index(4)), rng_.uniform(kObjectGap + 0.002, 0.03));
          r.yaw += rng_.uniform(-0.2, 0.2);
        } else {
          r = {rng_.uniform(l_.start.x - l_.start.hx, l_.start.x + l_.start.hx),
               rng_.uniform(l_.start.y - l_.start.hy, l_.start.y + l_.start.hy), rng_.uniform(-kPi / 4, kPi / 4),
               kCube / 2, kCube / 2};
        }
        if (fits(r)) {
          placed_.push_back({"O" + std::to_string(next_other++), false, r, -1});
          ok = true;
        }
      }
      if (!ok) return std::nullopt;
      --remaining;
    }
    if (!peelable()) return std::nullopt;
    return placed_;
  }

  /// Whether the objects can be taken away one by one, each with a grasp whose two finger
  /// zones (3 cm deep) are clear of the objects still there. Rejects tight clusters (e.g. a
  /// 2 x 2 block of cubes) that no order of top grasps can undo.
  bool peelable() const {
    constexpr double kDepth = 0.03, kWidth = 0.02;
    auto grasp_clear = [&](const Placed& o, const std::vector<bool>& gone, std::size_t self) {
      // Finger axes: a cube is gripped across x or across y; a bar across y at either end.
      std::vector<std::array<double, 3>> grasps;  // (centre x along o's x, axis 0 = x / 1 = y, half extent)
      if (o.bar)
        grasps = {{-0.06, 1, o.rect.hy}, {0.06, 1, o.rect.hy}};
      else
        grasps = {{0, 0, o.rect.hx}, {0, 1, o.rect.hy}};
      const double c = std::cos(o.rect.yaw), sn = std::sin(o.rect.yaw);
      for (const auto& [cx, axis, half] : grasps) {
        bool clear = true;
        for (double side : {-1.0, 1.0}) {
          const double lx = axis == 0 ? side * (half + kDepth / 2) : cx;
          const double ly = axis == 0 ? 0.0 : side * (half + kDepth / 2);
          const Rect zone{o.rect.x + c * lx - sn * ly, o.rect.y + sn * lx + c * ly, o.rect.yaw,
                          axis == 0 ? kDepth / 2 : kWidth / 2, axis == 0 ? kWidth / 2 : kDepth / 2};
          for (std::size_t k = 0; k < placed_.size() && clear; ++k)
            if (k != self && !gone[k] && overlap(zone, placed_[k].rect, 0.0)) clear = false;
        }
        if (clear) return true;
      }
      return false;
    };
    std::vector<bool> gone(placed_.size(), false);
    for (std::size_t left = placed_.size(); left > 0;) {
      bool progress = false;
      for (std::size_t k = 0; k < placed_.size(); ++k)
        if (!gone[k] && grasp_clear(placed_[k], gone, k)) gone[k] = true, --left, progress = true;
      if (!progress) return false;
    }
    return true;
  }

 private:
  // A cube `gap` beside `o` on face `face` (0..3: +x, +y, -x, -y in o's frame); for a bar the
  // y faces are split at a random end.
  Rect beside(const Placed& o, int face, double gap) {
    double lx = 0, ly = 0;
    const double h = kCube / 2;
    switch (face) {
      case 0: lx = o.rect.hx + gap + h; break;
      case 1: ly = o.rect.hy + gap + h; break;
      case 2: lx = -(o.rect.hx + gap + h); break;
      default: ly = -(o.rect.hy + gap + h); break;
    }
    if (o.bar && (face == 1 || face == 3))
      lx = (rng_.uniform(0, 1) < 0.5 ? -1 : 1) * 0.06 + rng_.uniform(-0.01, 0.01);
    else if (face == 0 || face == 2)
      ly += rng_.uniform(-0.01, 0.01);
    else
      lx += rng_.uniform(-0.01, 0.01);
    const double c = std::cos(o.rect.yaw), s = std::sin(o.rect.yaw);
    return {o.rect.x + c * lx - s * ly, o.rect.y + s * lx + c * ly, o.rect.yaw + rng_.uniform(-0.05, 0.05), h, h};
  }

  const PackagingSpec& spec_;
  const PackagingLayout& l_;
  Rng& rng_;
  std::vector<Placed> placed_;
};

/// The problem of one packaging layout.
proto::Problem packaging_problem(const PackagingSpec& spec, const PackagingLayout& layout,
                                 const std::vector<Placed>& objects, const std::string& urdf_dir) {
  proto::Problem p;
  std::ostringstream name;
  name << "packaging PA" << spec.goals + spec.others << ": " << spec.goals << " goal objects, " << spec.others
       << " other movable objects, " << spec.robots << " Kinova Gen2 arms (generated, seed " << spec.seed << ")";
  p.set_name(name.str());
  for (int i = 0; i < spec.robots; ++i)
    add_kinova(p, "R" + std::to_string(i + 1), urdf_dir, layout.bases[i].x, layout.bases[i].y, layout.bases[i].yaw);
  auto* table = p.add_fixed_objects();
  table->set_name("table");
  set_box(table, layout.table_x, layout.table_y, 0.05);
  set_pose(table->mutable_pose(), 0, 0, kTableTop - 0.025);
  for (const auto& o : objects) {
    auto* m = p.add_movable_objects();
    m->set_name(o.name);
    m->set_object_class(o.bar ? "bar" : "cube");
    if (o.bar)
      set_box(m, kBarLength, kBarWidth, kBarWidth);
    else
      set_box(m, kCube, kCube, kCube);
    const double half = o.bar ? kBarWidth / 2 : kCube / 2;
    set_pose(m->mutable_pose(), o.rect.x, o.rect.y, kTableTop + half + 0.0015, o.rect.yaw);
  }
  const double rz = kTableTop + 0.075;
  add_region(p, "start", layout.start.x, layout.start.y, rz, 0, 2 * layout.start.hx, 2 * layout.start.hy, 0.15);
  for (int k = 0; k < 3; ++k) {
    const Rect& g = layout.goals[k].rect;
    add_region(p, "goal" + std::to_string(k + 1), g.x, g.y, rz, g.yaw, 2 * g.hx, 2 * g.hy, 0.15);
  }
  for (const auto& o : objects)
    if (o.goal >= 0) {
      auto* t = p.add_goal();
      t->set_object(o.name);
      t->set_region("goal" + std::to_string(o.goal + 1));
    }
  for (std::size_t h = 0; h < layout.handovers.size(); ++h) {
    auto* hp = p.add_handover_points();
    hp->set_name("H" + std::to_string(h + 1));
    set_pose(hp->mutable_object_pose(), layout.handovers[h].x, layout.handovers[h].y, 1.05, layout.handovers[h].yaw);
    hp->add_object_classes("bar");
  }
  auto* s = p.mutable_settings();
  s->set_seed(spec.seed);
  s->set_motion_mode(proto::CONFIGURATIONS);
  s->set_placement_samples(12);
  return p;
}

/// The generated problem with its URDFs taken from `robots_dir` passes objects_can_be_cleared.
bool clearable(const proto::Problem& problem, const std::string& robots_dir) {
  proto::Problem copy = problem;
  for (auto& r : *copy.mutable_robots())
    r.set_urdf((std::filesystem::path(robots_dir) / std::filesystem::path(r.urdf()).filename()).string());
  const Scene scene = Scene::from_proto(copy, "generated " + problem.name(), ".");
  return objects_can_be_cleared(scene, compute_predicates(scene, Deadline::in(300)));
}

}  // namespace

bool objects_can_be_cleared(const Scene& scene, const proto::PredicateTable& table) {
  // Occluders of each (object, robot, grasp) pick.
  std::map<std::tuple<std::string, std::string, std::string>, std::set<std::string>> occluders;
  for (const auto& o : table.occludes_pick()) occluders[{o.object(), o.robot(), o.grasp()}].insert(o.occluder());
  std::set<std::string> gone;
  for (bool progress = true; progress;) {
    progress = false;
    for (const auto& pick : table.reachable_pick()) {
      if (gone.count(pick.object())) continue;
      const auto& occ = occluders[{pick.object(), pick.robot(), pick.grasp()}];
      if (std::all_of(occ.begin(), occ.end(), [&](const std::string& n) { return gone.count(n) > 0; }))
        gone.insert(pick.object()), progress = true;
    }
  }
  for (int o : scene.movable_objects())
    if (!gone.count(scene.objects()[o].name)) return false;
  return true;
}

proto::Problem generate_packaging(const PackagingSpec& spec, const std::string& urdf_dir) {
  if (spec.robots < 2 || spec.robots > 8)
    throw InputError("generate pa", "--robots", "must be 2..8, got " + std::to_string(spec.robots));
  if (spec.goals < 1 || spec.goals > 6)
    throw InputError("generate pa", "--goals", "must be 1..6, got " + std::to_string(spec.goals));
  if (spec.others < 0 || spec.others > 40)
    throw InputError("generate pa", "--others", "must be 0..40, got " + std::to_string(spec.others));
  // Goal box 0 holds the bar; boxes 1 and 2 grow to hold two cubes when they get two.
  std::vector<int> per_goal(3, 0);
  for (int g = 0; g < spec.goals; ++g) ++per_goal[g == 0 ? 0 : 1 + (g - 1) % 2];
  std::vector<double> sizes = {0.22, per_goal[1] > 1 ? 0.20 : 0.16, per_goal[2] > 1 ? 0.20 : 0.16};
  if (per_goal[1] > 2 || per_goal[2] > 2) sizes[1] = sizes[2] = 0.24;
  const PackagingLayout layout = packaging_layout(spec.robots, spec.others, sizes);

  Rng rng(mix_seed(spec.seed, 0x5041));  // "PA"
  for (int layouts = 0; layouts < 30; ++layouts) {
    std::optional<std::vector<Placed>> objects;
    for (int attempt = 0; attempt < 2000 && !objects; ++attempt) objects = PackagingBuilder(spec, layout, rng).build();
    if (!objects)
      throw InputError("generate pa", "--others",
                       "no layout with " + std::to_string(spec.goals) + " goal and " + std::to_string(spec.others) +
                           " other objects fits the start region of the " + std::to_string(spec.robots) +
                           "-arm table in 2000 draws; ask for fewer objects");
    proto::Problem p = packaging_problem(spec, layout, *objects, urdf_dir);
    if (spec.robots_dir.empty() || clearable(p, spec.robots_dir)) return p;
  }
  throw std::runtime_error("generate pa: 30 layouts drawn, none whose objects can all be picked in some order");
}

namespace {

void add_mobile(proto::Problem& p, const std::string& name, const std::string& urdf_dir, double x, double y) {
  auto* r = p.add_robots();
  r->set_name(name);
  r->set_urdf(urdf_dir + "/mobile_base.urdf");
  auto& home = *r->mutable_home();
  home["base_planar/x"] = x;
  home["base_planar/y"] = y;
  home["base_planar/yaw"] = 0.0;
  home["lift"] = 0.33;
  auto* box = add_grasp_set(r, "box", 4);
  add_grasp(box, "top", 0, 0, 0.1, 3.141592654, 0);
}

void add_fixed_box(proto::Problem& p, const std::string& name, double x, double y, double z, double sx, double sy,
                   double sz) {
  auto* o = p.add_fixed_objects();
  o->set_name(name);
  set_box(o, sx, sy, sz);
  set_pose(o->mutable_pose(), x, y, z);
}

}  // namespace

proto::Problem generate_box_moving(const BoxMovingSpec& spec, const std::string& urdf_dir) {
  Rng rng(mix_seed(spec.seed, 0x424f));  // "BO"
  constexpr double kBox = 0.2, kGap = 0.05;
  // The two goal boxes stand in the far corners of room A (walls take two of their four
  // approaches); two boxes block each of the other approaches; one box stands in front of the
  // door; one stands along a side wall of room A's west half. Which corner holds M1, the exact places and the yaws
  // are drawn from the seed.
  std::vector<std::pair<std::string, Rect>> boxes;
  auto free_of_others = [&](const Rect& r) {
    for (const auto& [n, o] : boxes)
      if (overlap(r, o, kGap)) return false;
    return true;
  };
  const double flip = rng.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
  auto jitter = [&](double a) { return rng.uniform(-a, a); };
  for (int g = 0; g < 2; ++g) {
    const double side = g == 0 ? flip : -flip;
    const double mx = 3.5 + jitter(0.08), my = side * (1.5 + jitter(0.05));
    boxes.push_back({"M" + std::to_string(g + 1), {mx, my, jitter(0.15), kBox / 2, kBox / 2}});
  }
  boxes.push_back({"O1", {3.7 + jitter(0.05), jitter(0.25), jitter(0.2), kBox / 2, kBox / 2}});
  std::vector<std::pair<std::string, Rect>> blockers;
  for (int g = 0; g < 2; ++g) {
    const Rect& m = boxes[g].second;
    const double inward = m.y > 0 ? -1.0 : 1.0;
    blockers.push_back({"", {m.x - 0.5 + jitter(0.04), m.y + jitter(0.06), jitter(0.2), kBox / 2, kBox / 2}});
    blockers.push_back(
        {"", {m.x + jitter(0.06), m.y + inward * (0.55 + jitter(0.04)), jitter(0.2), kBox / 2, kBox / 2}});
  }
  Rect o2;
  bool placed = false;
  for (int attempt = 0; attempt < 500 && !placed; ++attempt) {
    // Along the north or south wall of room A's west half: clutter that the transfer paths
    // (corner to door) do not cross.
    o2 = {rng.uniform(0.4, 2.2), (rng.uniform(0, 1) < 0.5 ? 1 : -1) * rng.uniform(1.55, 1.75), jitter(0.4), kBox / 2,
          kBox / 2};
    placed = std::hypot(o2.x - 0.8, o2.y - 0.8) > 0.8 && std::hypot(o2.x - 0.8, o2.y + 0.8) > 0.8;
    for (const auto& [n, o] : boxes) placed = placed && !overlap(o2, o, 0.45);
    for (const auto& [n, o] : blockers) placed = placed && !overlap(o2, o, 0.45);
  }
  if (!placed) throw std::runtime_error("generate bo: no free place for O2");
  boxes.push_back({"O2", o2});
  int next = 3;
  for (auto& [n, r] : blockers) {
    if (!free_of_others(r))
      throw std::runtime_error("generate bo: blockers overlap (seed " + std::to_string(spec.seed) + ")");
    boxes.push_back({"O" + std::to_string(next++), r});
  }

  proto::Problem p;
  p.set_name("box moving BO8: 2 mobile bases, rooms A and B, 2 goal boxes, 6 other boxes (generated, seed " +
             std::to_string(spec.seed) + ")");
  add_mobile(p, "R1", urdf_dir, 0.8, 0.8);
  add_mobile(p, "R2", urdf_dir, 0.8, -0.8);
  add_fixed_box(p, "floor", 3.5, 0, -0.025, 7.2, 4.2, 0.05);
  add_fixed_box(p, "wall_west", -0.05, 0, 0.5, 0.1, 4.2, 1);
  add_fixed_box(p, "wall_east", 7.05, 0, 0.5, 0.1, 4.2, 1);
  add_fixed_box(p, "wall_north", 3.5, 2.05, 0.5, 7, 0.1, 1);
  add_fixed_box(p, "wall_south", 3.5, -2.05, 0.5, 7, 0.1, 1);
  add_fixed_box(p, "wall_mid_north", 4.1, 1.275, 0.5, 0.2, 1.45, 1);
  add_fixed_box(p, "wall_mid_south", 4.1, -1.275, 0.5, 0.2, 1.45, 1);
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) {
    return a.first[0] != b.first[0] ? a.first[0] == 'M' : std::stoi(a.first.substr(1)) < std::stoi(b.first.substr(1));
  });
  for (const auto& [n, r] : boxes) {
    auto* m = p.add_movable_objects();
    m->set_name(n);
    m->set_object_class("box");
    set_box(m, kBox, kBox, kBox);
    set_pose(m->mutable_pose(), r.x, r.y, kBox / 2 + 0.0015, r.yaw);
  }
  add_region(p, "room_a", 2, 0, 0.25, 0, 3.98, 3.98, 0.5);
  add_region(p, "goal_b", 5.7, 0, 0.25, 0, 1.8, 2.4, 0.5);
  for (const char* m : {"M1", "M2"}) {
    auto* t = p.add_goal();
    t->set_object(m);
    t->set_region("goal_b");
  }
  auto* ws = p.mutable_workspace();
  ws->add_min(0), ws->add_min(-2), ws->add_min(-0.1);
  ws->add_max(7), ws->add_max(2), ws->add_max(1.5);
  p.mutable_settings()->set_seed(spec.seed);
  p.mutable_settings()->set_motion_mode(proto::TRAJECTORIES);
  return p;
}

std::vector<std::string> family_names() {
  return {"pa5", "pa7", "pa10", "bo8", "t2_r2", "t2_r3", "t2_r4", "t2_r5", "t2_r6"};
}

proto::Problem generate_family(const std::string& family, std::uint64_t seed, const std::string& urdf_dir,
                               const std::string& robots_dir) {
  if (family == "bo8") return generate_box_moving({seed}, urdf_dir);
  PackagingSpec spec;
  spec.seed = seed;
  spec.robots_dir = robots_dir;
  if (family == "pa5")
    spec.others = 2;
  else if (family == "pa7")
    spec.others = 4;
  else if (family == "pa10")
    spec.others = 7;
  else if (family.size() == 5 && family.rfind("t2_r", 0) == 0 && family[4] >= '2' && family[4] <= '6') {
    spec.goals = 5, spec.others = 13, spec.robots = family[4] - '0';
  } else {
    std::string known;
    for (const auto& n : family_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("generate", "--family", "unknown family '" + family + "' (known: " + known + ")");
  }
  auto p = generate_packaging(spec, urdf_dir);
  if (spec.goals == 5) p.mutable_settings()->set_placement_samples(16);
  return p;
}

namespace {

// True when some hull point of the shape at `pose` lies strictly inside the region box.
bool intrudes(const RegionInfo& region, const Shape& shape, const Pose3& pose) {
  const Pose3 to_region = region.pose.inverse() * pose;
  for (const auto& h : shape.hull_points()) {
    const Eigen::Vector3d p = to_region * h;
    if ((p.array().abs() < 0.5 * region.size.array() - 1e-6).all()) return true;
  }
  // A region box smaller than the object could still cut it: test the region centre too.
  const Eigen::Vector3d c = pose.inverse() * region.pose.translation();
  return shape.kind == Shape::Kind::kBox && (c.array().abs() < 0.5 * shape.size.array()).all();
}

double footprint_area(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: return s.size.x() * s.size.y();
    case Shape::Kind::kCylinder: return kPi * s.radius * s.radius;
    case Shape::Kind::kSphere: return 4 * s.radius * s.radius;
    case Shape::Kind::kMesh: return (s.mesh->max - s.mesh->min).head<2>().prod();  // its bounding box
  }
  return 0.0;
}

}  // namespace

std::vector<std::string> check_instance(const Scene& scene) {
  std::vector<std::string> problems;
  CollisionWorld world = scene.make_world(0.0);
  const auto& objects = scene.objects();
  std::vector<char> is_goal_region(scene.regions().size(), 0);
  std::map<int, double> goal_area;
  for (const auto& [o, r] : scene.goal()) is_goal_region[r] = 1, goal_area[r] += footprint_area(objects[o].shape);
  for (int o : scene.movable_objects()) {
    const auto& info = objects[o];
    ObstacleSet others = world.all_objects();
    others.remove(o);
    if (world.shape_collides(info.shape, info.pose, others))
      problems.push_back(info.name + " collides with another object");
    const int start = scene.initial_region(o);
    if (start < 0) problems.push_back(info.name + " lies in no region");
    for (std::size_t r = 0; r < scene.regions().size(); ++r)
      if (is_goal_region[r] && intrudes(scene.regions()[r], info.shape, info.pose))
        problems.push_back(info.name + " stands in goal region " + scene.regions()[r].name + " at the start");
  }
  for (std::size_t r = 0; r < scene.robots().size(); ++r) {
    const auto& robot = scene.robots()[r];
    if (world.robot_collides(static_cast<int>(r), robot.home, world.all_objects()))
      problems.push_back("robot " + robot.name + " collides at home");
    for (std::size_t s = r + 1; s < scene.robots().size(); ++s)
      if (world.robots_collide(static_cast<int>(r), robot.home, std::nullopt, static_cast<int>(s),
                               scene.robots()[s].home, std::nullopt))
        problems.push_back("robots " + robot.name + " and " + scene.robots()[s].name + " collide at home");
  }
  for (const auto& [r, area] : goal_area) {
    const auto& reg = scene.regions()[r];
    if (area > 0.4 * reg.size.x() * reg.size.y())
      problems.push_back("goal region " + reg.name + " is too small for its goal objects");
  }
  return problems;
}

std::string relative_urdf_dir(const std::string& robots_dir, const std::string& problem_file) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(problem_file)).parent_path();
  return fs::relative(fs::absolute(robots_dir), dir).generic_string();
}

std::string deterministic_json(const google::protobuf::Message& message) {
  // Protobuf's JSON printer walks maps in hash order; deterministic binary serialization sorts
  // map keys, and the binary-to-JSON converter keeps that order.
  std::string binary;
  {
    google::protobuf::io::StringOutputStream stream(&binary);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  const std::unique_ptr<google::protobuf::util::TypeResolver> resolver(
      google::protobuf::util::NewTypeResolverForDescriptorPool("type.googleapis.com",
                                                               google::protobuf::DescriptorPool::generated_pool()));
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::BinaryToJsonString(
      resolver.get(), "type.googleapis.com/" + message.GetDescriptor()->full_name(), binary, &json, options);
  if (!status.ok()) throw std::runtime_error("JSON conversion failed: " + status.ToString());
  return json;
}

void write_checked(const proto::Problem& problem, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  {
    std::ofstream out(path);
    out << deterministic_json(problem);
    if (!out) throw InputError(path, "", "cannot write the problem file");
  }
  const Scene scene = Scene::load(path);
  const auto problems = check_instance(scene);
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += "\n  " + p;
    throw std::runtime_error(path + ": generated instance is not valid:" + all);
  }
}

}  // namespace gtamp::instances
