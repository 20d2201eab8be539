#include "gtamp/navigation/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace gtamp::nav {

namespace {

// Okabe-Ito: distinguishable with the common colour-vision deficiencies.
const char* const kRobotColours[] = {"#E69F00", "#56B4E9", "#009E73", "#F0E442",
                                     "#0072B2", "#D55E00", "#CC79A7", "#000000"};
// Dash patterns cycle more slowly than colours so shared segments stay apart.
const char* const kDashes[] = {"", "9,3", "3,3", "12,3,3,3"};

std::string xml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string fmt(const char* f, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

}  // namespace

std::string render_svg(const proto::NavigationProblem& problem, const proto::NavigationPlan* plan,
                       const RenderOptions& options) {
  const auto& env = problem.environment();
  const double scale = 60, pad = 20, title_h = 34, legend_w = 200;
  const double map_w = (env.xmax() - env.xmin()) * scale, map_h = (env.ymax() - env.ymin()) * scale;
  const double legend_h = 40 + 16.0 * problem.robots_size() + 18.0 * 9;
  const double W = map_w + 2 * pad + legend_w, H = std::max(map_h + 2 * pad, legend_h) + title_h;
  auto X = [&](double x) { return pad + (x - env.xmin()) * scale; };
  auto Y = [&](double y) { return title_h + pad + (env.ymax() - y) * scale; };
  std::ostringstream o;
  o << fmt(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
      "font-family=\"DejaVu Sans, sans-serif\">\n",
      W, H, W, H);
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  std::string title = problem.name().empty() ? "navigation map" : problem.name();
  if (plan) title += fmt(": makespan %.2f s, sum of costs %.2f s", plan->makespan(), plan->sum_of_costs());
  o << fmt("<text class=\"title\" x=\"%.1f\" y=\"22\" font-size=\"16\" font-weight=\"bold\">", pad) << xml(title)
    << "</text>\n";
  o << fmt("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
           X(env.xmin()), Y(env.ymax()), map_w, map_h);
  auto polygon = [&](const proto::NavPolygon& p, const char* fill, const char* stroke) {
    o << "<polygon points=\"";
    for (const auto& c : p.corners()) o << fmt("%.1f,%.1f ", X(c.x()), Y(c.y()));
    o << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\"><title>" << xml(p.name()) << "</title></polygon>\n";
  };
  auto centre = [&](const proto::NavPolygon& p) {
    double x = 0, y = 0;
    const int n = p.corners_size();
    for (const auto& c : p.corners()) x += c.x(), y += c.y();
    return n ? std::pair{X(x / n), Y(y / n)} : std::pair{X(0), Y(0)};
  };
  auto text = [&](double x, double y, const std::string& s, const char* cls, const char* extra = "") {
    o << fmt("<text class=\"%s\" x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\" %s>", cls, x, y, extra)
      << xml(s) << "</text>\n";
  };
  for (const auto& ob : env.obstacles()) polygon(ob, "#7a8899", "#445566");
  for (const auto& g : problem.goals()) polygon(g.region(), "#8fd18f", "#2e7d32");

  if (plan && plan->has_roadmap() && options.roadmap) {
    const auto& rm = plan->roadmap();
    o << "<g class=\"roadmap\" stroke=\"#dddddd\" stroke-width=\"0.6\">\n";
    for (int k = 0; k + 1 < rm.edges_size(); k += 2) {
      const auto& a = rm.nodes(rm.edges(k));
      const auto& b = rm.nodes(rm.edges(k + 1));
      o << fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", X(a.x()), Y(a.y()), X(b.x()), Y(b.y()));
    }
    o << "</g>\n<g class=\"roadmap\" fill=\"#bbbbbb\">\n";
    for (const auto& n : rm.nodes()) o << fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.2\"/>\n", X(n.x()), Y(n.y()));
    o << "</g>\n";
  }
  if (plan) {
    for (int i = 0; i < plan->regions_size(); ++i) {
      const auto& r = plan->regions(i);
      double lx = 0, ly = -1e9;  // label above the region's highest sample
      for (const auto& s : r.samples()) {
        o << fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n", X(s.x()), Y(s.y()),
                 r.narrow() ? "#ff69b4" : "#f4b6d2");
        if (s.y() > ly) lx = s.x(), ly = s.y();
      }
      for (const auto& lane : r.lanes()) {  // a lane of a wide region: one token each
        o << "<polyline fill=\"none\" stroke=\"#c2185b\" stroke-width=\"2\" stroke-dasharray=\"6,3\" points=\"";
        for (const auto& s : lane.samples()) o << fmt("%.1f,%.1f ", X(s.x()), Y(s.y()));
        o << "\"/>\n";
      }
      for (const auto& s : r.col_waypoints())
        o << fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#ffd600\" stroke=\"black\"/>\n", X(s.x()), Y(s.y()));
      for (const auto& s : r.entry_waypoints())
        o << fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#00c853\" stroke=\"black\"/>\n", X(s.x()), Y(s.y()));
      if (r.samples_size())
        text(X(lx), Y(ly) - 7, fmt("region %d%s", i, r.narrow() ? " (narrow)" : ""), "region-label",
             "fill=\"#c2185b\"");
    }
  }
  for (const auto& g : problem.goals()) {
    std::string services;
    for (const auto& s : g.services()) services += (services.empty() ? "" : ", ") + s;
    const auto [cx, cy] = centre(g.region());
    text(cx, cy + 4, g.name() + ": " + services, "goal-label", "fill=\"#1b5e20\"");
  }

  // Trajectories: offset on a small circle per robot, own dash pattern, arrows every ~1.2 m.
  const int n = problem.robots_size();
  for (int r = 0; r < n; ++r) {
    const auto& robot = problem.robots(r);
    const char* colour = kRobotColours[r % 8];
    const double angle = 2 * M_PI * r / std::max(n, 1), off = n > 1 ? 2.5 : 0;
    const double dx = off * std::cos(angle), dy = off * std::sin(angle);
    const proto::NavTrajectory* traj = nullptr;
    if (plan)
      for (const auto& t : plan->trajectories())
        if (t.robot() == robot.name()) traj = &t;
    double end_x = robot.start().x(), end_y = robot.start().y();
    if (traj && traj->points_size() > 1) {
      o << "<polyline class=\"path\" fill=\"none\" stroke=\"" << colour
        << "\" stroke-width=\"2\" stroke-opacity=\"0.9\"";
      if (*kDashes[(r / 2) % 4]) o << " stroke-dasharray=\"" << kDashes[(r / 2) % 4] << "\"";
      o << " points=\"";
      for (const auto& p : traj->points()) o << fmt("%.1f,%.1f ", X(p.x()) + dx, Y(p.y()) + dy);
      o << "\"/>\n";
      double next = 0.6, run = 0;  // arc length of the next arrow (m)
      for (int k = 0; k + 1 < traj->points_size(); ++k) {
        const auto& a = traj->points(k);
        const auto& b = traj->points(k + 1);
        const double len = std::hypot(b.x() - a.x(), b.y() - a.y());
        while (len > 1e-9 && next <= run + len) {
          const double s = (next - run) / len;
          const double x = X(a.x() + s * (b.x() - a.x())) + dx, y = Y(a.y() + s * (b.y() - a.y())) + dy;
          const double ux = (b.x() - a.x()) / len, uy = -(b.y() - a.y()) / len;  // screen direction
          o << fmt("<polygon class=\"arrow\" points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\"/>\n", x + 6 * ux,
                   y + 6 * uy, x - 4 * ux - 4 * uy, y - 4 * uy + 4 * ux, x - 4 * ux + 4 * uy, y - 4 * uy - 4 * ux,
                   colour);
          next += 1.2;
        }
        run += len;
      }
      end_x = traj->points(traj->points_size() - 1).x();
      end_y = traj->points(traj->points_size() - 1).y();
    }
    const double rad = robot.radius() * scale;
    o << fmt(
        "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"%s\" fill-opacity=\"0.6\" "
        "stroke=\"black\"><title>%s</title></circle>\n",
        X(robot.start().x()), Y(robot.start().y()), rad, colour, xml(robot.name()).c_str());
    text(X(robot.start().x()), Y(robot.start().y()) - rad - 3, robot.name(), "robot-label", "font-weight=\"bold\"");
    if (traj && traj->points_size() > 1) {
      o << fmt(
          "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\" "
          "stroke-dasharray=\"4,2\"/>\n",
          X(end_x), Y(end_y), rad, colour);
      text(X(end_x), Y(end_y) + rad + 11, robot.name() + " end", "robot-label");
    }
  }

  // Legend: one row per robot, then the map symbols.
  const double lx = map_w + 2 * pad;
  double ly = title_h + pad + 4;
  o << "<g class=\"legend\" font-size=\"11\">\n";
  o << fmt("<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">legend</text>\n", lx, ly);
  for (int r = 0; r < n; ++r) {
    ly += 16;
    o << fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"3\"", lx, ly - 4,
             lx + 24, ly - 4, kRobotColours[r % 8]);
    if (*kDashes[(r / 2) % 4]) o << " stroke-dasharray=\"" << kDashes[(r / 2) % 4] << "\"";
    std::string services;
    for (const auto& s : problem.robots(r).services()) services += (services.empty() ? "" : ", ") + s;
    o << fmt("/>\n<text x=\"%.1f\" y=\"%.1f\">", lx + 30, ly) << xml(problem.robots(r).name())
      << (services.empty() ? "" : " (" + xml(services) + ")") << "</text>\n";
  }
  auto symbol = [&](const std::string& shape, const std::string& label) {
    ly += 18;
    o << shape << fmt("<text x=\"%.1f\" y=\"%.1f\">", lx + 30, ly) << xml(label) << "</text>\n";
  };
  auto rect = [&](const char* fill, const char* stroke) {
    return fmt("<rect x=\"%.1f\" y=\"%.1f\" width=\"24\" height=\"12\" fill=\"%s\" stroke=\"%s\"/>", lx, ly + 8, fill,
               stroke);
  };
  auto dot = [&](double r, const char* fill, const char* stroke) {
    return fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"%s\" stroke=\"%s\"/>", lx + 12, ly + 14, r, fill,
               stroke);
  };
  ly += 6;
  symbol(rect("#7a8899", "#445566"), "obstacle");
  symbol(rect("#8fd18f", "#2e7d32"), "goal (services)");
  if (plan) {
    symbol(dot(3, "#ff69b4", "none"), "narrow region sample");
    symbol(dot(3, "#f4b6d2", "none"), "wide region sample");
    symbol(dot(5, "#ffd600", "black"), "collision waypoint");
    symbol(dot(5, "#00c853", "black"), "entry waypoint");
    if (options.roadmap)
      symbol(fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbbbbb\"/>", lx, ly + 14, lx + 24,
                 ly + 14),
             "roadmap");
    symbol(fmt("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"none\" stroke=\"black\" stroke-dasharray=\"4,2\"/>",
               lx + 12, ly + 14),
           "robot at the end");
  }
  symbol(dot(6, "#999999", "black"), "robot at the start");
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace gtamp::nav
