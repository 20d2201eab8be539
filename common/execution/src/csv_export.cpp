#include <cmath>

#include "gtamp/core/error.hpp"
#include "gtamp/execution/export.hpp"
#include "gtamp/execution/text.hpp"

namespace gtamp::execution {

std::string robot_csv(const Scene& scene, const PlanClock& clock, int robot, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw InputError("export", "--rate", "must be a positive number of Hz");
  std::string out = "time";
  for (const auto& j : scene.robots()[robot].model->joints()) out += "," + text::csv_field(j.name);
  out += "\n";
  // The small slack keeps e.g. 80 s * 100 Hz from rounding down to 7999 rows.
  const long rows = static_cast<long>(std::floor(clock.duration() * rate_hz + 1e-9)) + 1;
  Eigen::VectorXd q, v;
  for (long i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    clock.state(robot, t, q, v);
    out += text::fixed(t, 6);
    for (Eigen::Index k = 0; k < q.size(); ++k) out += "," + text::fixed(q[k], 6);
    out += "\n";
  }
  return out;
}

std::string events_csv(const Scene& scene, const PlanClock& clock) {
  std::string out = "time,robot,event,object\n";
  for (const auto& e : clock.events())
    out += text::fixed(e.time, 6) + "," + text::csv_field(scene.robots()[e.robot].name) + "," + event_name(e.kind) +
           "," + text::csv_field(e.object) + "\n";
  return out;
}

}  // namespace gtamp::execution
