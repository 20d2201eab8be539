#include "gtamp/navigation/render.hpp"

#include <cstdio>
#include <sstream>

namespace gtamp::nav {

std::string render_svg(const proto::NavigationProblem& problem, const proto::NavigationPlan* plan) {
  const auto& env = problem.environment();
  const double scale = 60, pad = 20;
  const double W = (env.xmax() - env.xmin()) * scale + 2 * pad, H = (env.ymax() - env.ymin()) * scale + 2 * pad;
  auto X = [&](double x) { return pad + (x - env.xmin()) * scale; };
  auto Y = [&](double y) { return pad + (env.ymax() - y) * scale; };
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n", W,
                H, W, H);
  o << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  std::snprintf(buf, sizeof buf, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
                X(env.xmin()), Y(env.ymax()), W - 2 * pad, H - 2 * pad);
  o << buf;
  auto polygon = [&](const proto::NavPolygon& p, const char* fill, const char* stroke) {
    o << "<polygon points=\"";
    for (const auto& c : p.corners()) {
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(c.x()), Y(c.y()));
      o << buf;
    }
    o << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\"><title>" << p.name() << "</title></polygon>\n";
  };
  for (const auto& ob : env.obstacles()) polygon(ob, "#4a6fa5", "#2b4570");
  for (const auto& g : problem.goals()) {
    polygon(g.region(), "#8fd18f", "#2e7d32");
  }
  if (plan && plan->has_roadmap()) {
    const auto& rm = plan->roadmap();
    o << "<g stroke=\"#dddddd\" stroke-width=\"0.6\">\n";
    for (int k = 0; k + 1 < rm.edges_size(); k += 2) {
      const auto& a = rm.nodes(rm.edges(k));
      const auto& b = rm.nodes(rm.edges(k + 1));
      std::snprintf(buf, sizeof buf, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", X(a.x()), Y(a.y()), X(b.x()), Y(b.y()));
      o << buf;
    }
    o << "</g>\n<g fill=\"#bbbbbb\">\n";
    for (const auto& n : rm.nodes()) {
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.2\"/>\n", X(n.x()), Y(n.y()));
      o << buf;
    }
    o << "</g>\n";
  }
  if (plan) {
    for (const auto& r : plan->regions()) {
      for (const auto& s : r.samples()) {
        std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n", X(s.x()), Y(s.y()),
                      r.narrow() ? "#ff69b4" : "#f4b6d2");
        o << buf;
      }
      for (const auto& lane : r.lanes()) {  // a lane of a wide region: one token each
        o << "<polyline fill=\"none\" stroke=\"#c2185b\" stroke-width=\"2\" stroke-dasharray=\"6,3\" points=\"";
        for (const auto& s : lane.samples()) {
          std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(s.x()), Y(s.y()));
          o << buf;
        }
        o << "\"/>\n";
      }
      for (const auto& s : r.col_waypoints()) {
        std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#ffd600\" stroke=\"black\"/>\n", X(s.x()), Y(s.y()));
        o << buf;
      }
      for (const auto& s : r.entry_waypoints()) {
        std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#00c853\" stroke=\"black\"/>\n", X(s.x()), Y(s.y()));
        o << buf;
      }
    }
  }
  static const char* colours[] = {"#d32f2f", "#1976d2", "#7b1fa2", "#f57c00", "#00897b", "#5d4037", "#c2185b", "#455a64"};
  for (int r = 0; r < problem.robots_size(); ++r) {
    const auto& robot = problem.robots(r);
    const char* colour = colours[r % 8];
    if (plan)
      for (const auto& t : plan->trajectories()) {
        if (t.robot() != robot.name()) continue;
        o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" stroke-opacity=\"0.8\" points=\"";
        for (const auto& p : t.points()) {
          std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(p.x()), Y(p.y()));
          o << buf;
        }
        o << "\"/>\n";
      }
    std::snprintf(buf, sizeof buf,
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"%s\" fill-opacity=\"0.6\" stroke=\"black\"><title>%s</title></circle>\n",
                  X(robot.start().x()), Y(robot.start().y()), robot.radius() * scale, colour, robot.name().c_str());
    o << buf;
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace gtamp::nav
