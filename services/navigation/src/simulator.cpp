// The timed simulator: durative moves along waypoint routes with region tokens (early or
// late release), holding waypoints, workstation exclusivity and task ordering.
#include <algorithm>

#include "detail.hpp"
#include "gtamp/navigation/problem.hpp"
#include "planner_detail.hpp"

namespace gtamp::nav::detail {

namespace {

// Earliest t' >= t with [t', t'+occ] (occ < 0: [t', inf)) free of the region's token: its
// `busy` intervals (kept sorted) and, for good, the robots other than `r` parked inside.
double earliest_fit(const RegionState& region, int r, double t, double occ) {
  double c = t;
  for (const auto& [s0, e0] : region.busy) {
    const bool overlap = occ < 0 ? (e0 > c) : (c < e0 && c + occ > s0);
    if (overlap) c = e0;
    if (c == kInf) return kInf;
  }
  // One pass in start order is exact: an interval passed without overlap lies after the
  // window, and so do all later ones.
  for (const auto& [h, s0] : region.open)
    if (h != r && (occ < 0 || c + occ > s0)) return kInf;
  return c;
}

void add_busy(RegionState& region, double t0, double t1) {
  const std::pair<double, double> iv{t0, t1};
  region.busy.insert(std::upper_bound(region.busy.begin(), region.busy.end(), iv), iv);
}

}  // namespace

double Simulator::move(State& st, int r, const Route& route, double depart, std::vector<Event>* log) const {
  auto& rs = st.robots[r];
  const double speed = robot_speed(setup.problem.robots(r));
  // A late release waits until the leaving robot is a robot diameter past the entry waypoint.
  const double clear_time = (2 * setup.radius + 0.05) / speed;
  double t = depart;
  if (log && depart > rs.ready)
    log->push_back({Event::kWait, rs.ready, depart, route.wps.front(), route.wps.front(), nullptr});
  const int L = static_cast<int>(route.legs.size());
  auto dur = [&](int k) { return route.legs[k]->length / speed; };
  auto wp = [&](int k) -> const Waypoint& { return abs.wps[route.wps[k]]; };
  auto enters = [&](int k) {
    const auto& wa = wp(k);
    const auto& wb = wp(k + 1);
    return wb.kind == kCol && !(wa.kind == kCol && wa.region == wb.region);
  };
  auto release_after_exit = [&](int j) {  // time from the start of exit leg j to the release
    if (!late) return 0.0;
    return dur(j) + (j + 1 < L ? std::min(dur(j + 1), clear_time) : 0.0);
  };
  // Token interval needed when entering at leg k: from its start to the release (or for good).
  auto occupancy = [&](int k, int* stop) {
    const int R = wp(k + 1).region;
    double occ = dur(k);
    int j = k + 1;
    for (; j < L; ++j) {
      if (wp(j + 1).kind == kCol && wp(j + 1).region == R)
        occ += dur(j);
      else
        break;
    }
    if (j >= L) {
      *stop = L;
      return -1.0;  // ends inside: held until a later move leaves
    }
    *stop = j + 1;
    return occ + release_after_exit(j);
  };
  auto traverse = [&](int from_leg, int to_leg) {
    for (int m = from_leg; m < to_leg; ++m) {
      if (log) log->push_back({Event::kLeg, t, t + dur(m), route.wps[m], route.wps[m + 1], route.legs[m]});
      t += dur(m);
    }
  };
  auto reserve = [&](int R, double t_in, double occ) {
    if (occ < 0)
      st.regions[R].open.emplace_back(r, t_in);
    else
      add_busy(st.regions[R], t_in, t_in + occ);
  };
  int i = 0;
  while (i < L) {
    const int a = route.wps[i];
    if (enters(i)) {
      // Wait at the entry waypoint for the token.
      int stop = 0;
      const double occ = occupancy(i, &stop);
      const int R = wp(i + 1).region;
      const double t_in = earliest_fit(st.regions[R], r, t, occ);
      if (t_in == kInf) return kInf;
      if (log && t_in > t) log->push_back({Event::kWait, t, t_in, a, a, nullptr});
      t = t_in;
      reserve(R, t_in, occ);
      traverse(i, stop);
      i = stop;
      continue;
    }
    if (i + 1 < L && enters(i + 1) && wp(i).kind != kCol) {
      int stop = 0;
      const double occ = occupancy(i + 1, &stop);
      const int R = wp(i + 2).region;
      const double t_direct = earliest_fit(st.regions[R], r, t + dur(i), occ);
      if (t_direct == kInf) return kInf;
      const Gate* gate = nullptr;
      for (const auto& g : abs.gates)
        if (g.entry == route.wps[i + 1] && g.col == route.wps[i + 2]) gate = &g;
      const Leg* to_hold = gate && gate->hold >= 0 && gate->hold != a ? abs.leg(a, gate->hold) : nullptr;
      const Leg* from_hold = to_hold ? abs.leg(gate->hold, gate->entry) : nullptr;
      if (t_direct > t + dur(i) + 1e-9 && to_hold && from_hold) {
        // The token is taken: go to the holding waypoint beside the gate and wait there; the
        // token is held from leaving it.
        const double d1 = to_hold->length / speed, d2 = from_hold->length / speed;
        // The holding waypoint takes one robot: arrive after the one waiting there has left
        // (and is a robot diameter on its way), waiting at `a` until then.
        double t_arrive = t + d1, t_leave = kInf;
        for (int attempt = 0; attempt < 50; ++attempt) {
          t_leave = earliest_fit(st.regions[R], r, t_arrive, occ + d2);
          if (t_leave == kInf) return kInf;
          double next = t_arrive;
          for (const auto& h : st.holds)
            if (h.wp == gate->hold && t_arrive < h.t1 + clear_time && t_leave + clear_time > h.t0)
              next = std::max(next, h.t1 + clear_time);
          if (next == t_arrive) break;
          t_arrive = next;
        }
        if (log && t_arrive - d1 > t) log->push_back({Event::kWait, t, t_arrive - d1, a, a, nullptr});
        t = t_arrive - d1;
        st.holds.push_back({gate->hold, t_arrive, t_leave});
        if (log) log->push_back({Event::kLeg, t, t + d1, a, gate->hold, to_hold});
        t += d1;
        if (log && t_leave > t) log->push_back({Event::kWait, t, t_leave, gate->hold, gate->hold, nullptr});
        t = t_leave;
        reserve(R, t_leave, occ < 0 ? occ : occ + d2);
        if (log) log->push_back({Event::kLeg, t, t + d2, gate->hold, gate->entry, from_hold});
        t += d2;
      } else {
        // Wait one waypoint back, off the entry, so that the entry is passed without stopping.
        if (log && t_direct - dur(i) > t) log->push_back({Event::kWait, t, t_direct - dur(i), a, a, nullptr});
        t = t_direct - dur(i);
        traverse(i, i + 1);
        reserve(R, t_direct, occ);
      }
      traverse(i + 1, stop);
      i = stop;
      continue;
    }
    const auto& wa = wp(i);
    if (wa.kind == kCol && wa.region >= 0 && !(wp(i + 1).kind == kCol && wp(i + 1).region == wa.region)) {
      // Leaving a region held since an earlier move (parked inside).
      auto& open = st.regions[wa.region].open;
      for (std::size_t h = 0; h < open.size(); ++h)
        if (open[h].first == r) {
          add_busy(st.regions[wa.region], open[h].second, t + release_after_exit(i));
          open.erase(open.begin() + static_cast<long>(h));
          break;
        }
    }
    traverse(i, i + 1);
    ++i;
  }
  rs.wp = route.wps.back();
  rs.ready = t;
  return t;
}

State Simulator::initial() const {
  State st;
  st.regions.assign(abs.num_regions, {});
  for (int r = 0; r < setup.problem.robots_size(); ++r) {
    RobotState rs;
    rs.wp = abs.robot_wp[r];
    st.robots.push_back(rs);
    if (abs.wps[rs.wp].kind == kCol) st.regions[abs.wps[rs.wp].region].open.emplace_back(r, 0.0);
  }
  st.station_free.assign(setup.problem.goals_size(), 0.0);
  st.task_end.assign(setup.tasks.size(), -1.0);
  st.robot_end.assign(setup.problem.robots_size(), 0.0);
  return st;
}

// Moves robot r to waypoint `target` so that it arrives no earlier than `not_before` (the
// workstation is taken until then and its waypoint is occupied); the route with the earliest
// arrival wins. Returns the arrival or inf.
double Simulator::go(State& st, int r, int target, double not_before, std::vector<Event>* log) const {
  const int from = st.robots[r].wp;
  if (from == target) return st.robots[r].ready;
  const auto& routes = abs.routes(from, target);
  double best = kInf;
  int best_k = -1;
  double best_depart = 0;
  // Trial moves on a scratch copy: assigning into it reuses its buffers (no allocation).
  thread_local State trial;
  for (int k = 0; k < static_cast<int>(routes.size()); ++k) {
    double depart = st.robots[r].ready;
    double arrival = kInf;
    for (int attempt = 0; attempt < 30; ++attempt) {
      trial = st;
      arrival = move(trial, r, routes[k], depart, nullptr);
      if (arrival == kInf || arrival >= not_before - 1e-9) break;
      depart += not_before - arrival;
    }
    if (arrival < best - 1e-9) best = arrival, best_k = k, best_depart = depart;
  }
  if (best_k < 0) return kInf;
  return move(st, r, routes[best_k], best_depart, log);
}

bool Simulator::apply(State& st, const Decision& d, std::vector<Event>* log, double* start_out) const {
  const Task& task = setup.tasks[d.task];
  const auto& gw = abs.goal_wps[task.goal];
  double pred_end = 0;
  for (int p : task.preds) pred_end = std::max(pred_end, st.task_end[p]);
  double free_at = st.station_free[task.goal];
  // A robot still standing on a goal waypoint this task needs moves aside to the parking
  // waypoint first (the waypoint is exclusive); the newcomer arrives after it has left.
  for (int k = 0; k < (task.dbl ? 2 : 1); ++k) {
    const int target = gw[k];
    const int mover = k == 0 ? d.r1 : d.r2;
    for (int q = 0; q < static_cast<int>(st.robots.size()); ++q) {
      if (q == mover || q == d.r1 || q == d.r2 || st.robots[q].wp != target) continue;
      const int park = abs.park_wps[task.goal];
      if (park < 0) return false;
      const double away = go(st, q, park, 0.0, log ? &log[q] : nullptr);
      if (away == kInf) return false;
      st.robot_end[q] = std::max(st.robot_end[q], away);
      free_at = std::max(free_at, away);
    }
  }
  std::vector<Event>* l1 = log ? &log[d.r1] : nullptr;
  const double a1 = go(st, d.r1, gw[0], free_at, l1);
  if (a1 == kInf) return false;
  double start = std::max({a1, free_at, pred_end});
  double duration = task.cost[d.r1];
  if (task.dbl) {
    std::vector<Event>* l2 = log ? &log[d.r2] : nullptr;
    const double a2 = go(st, d.r2, gw[1], free_at, l2);
    if (a2 == kInf) return false;
    start = std::max(start, a2);
    duration = 0.5 * (task.cost[d.r1] + task.cost[d.r2]);
  }
  const double end = start + duration;
  for (int r : {d.r1, d.r2}) {
    if (r < 0) continue;
    auto& rs = st.robots[r];
    if (log) {
      if (start > rs.ready) log[r].push_back({Event::kWait, rs.ready, start, rs.wp, rs.wp, nullptr});
      log[r].push_back({Event::kTask, start, end, rs.wp, rs.wp, nullptr, d.task});
    }
    rs.ready = end;
    st.robot_end[r] = end;
  }
  st.station_free[task.goal] = end;
  st.task_end[d.task] = end;
  st.makespan = std::max(st.makespan, end);
  st.last_start = start;
  ++st.done;
  if (start_out) *start_out = start;
  return true;
}

double Simulator::lower_bound(const State& st) const {
  double lb = st.makespan;
  std::vector<double> station(setup.problem.goals_size());
  for (int g = 0; g < setup.problem.goals_size(); ++g) station[g] = st.station_free[g];
  for (int t = 0; t < static_cast<int>(setup.tasks.size()); ++t) {
    if (st.task_end[t] >= 0) continue;
    const Task& task = setup.tasks[t];
    const Vec2 goal = setup.goal_points[task.goal][0];
    double best = kInf, cmin = kInf;
    for (int r = 0; r < setup.problem.robots_size(); ++r) {
      if (task.cost[r] < 0) continue;
      const double travel =
          dist(setup.roadmap.nodes[abs.wps[st.robots[r].wp].node], goal) / robot_speed(setup.problem.robots(r));
      best = std::min(best, st.robots[r].ready + travel + task.cost[r]);
      cmin = std::min(cmin, task.cost[r]);
    }
    if (task.dbl) {
      // the mean of two costs is at least the smallest cost
    }
    lb = std::max(lb, best);
    station[task.goal] += cmin;
  }
  for (double s : station) lb = std::max(lb, s);
  return lb;
}

}  // namespace gtamp::nav::detail
