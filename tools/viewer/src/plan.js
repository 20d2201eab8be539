// Plan clock: where each step sits on the plan's time line, and joint-space interpolation.

// Last waypoint time of a step's longest trajectory (and its action times, for steps without motions).
function stepLength(step) {
  let d = 0;
  for (const m of step.motions || []) {
    const w = (m.trajectory && m.trajectory.waypoints) || [];
    if (w.length) d = Math.max(d, w[w.length - 1].time || 0);
  }
  for (const a of step.actions || []) d = Math.max(d, a.place_time || 0);
  return d;
}

// [{start, end}] per step. Plans from older code leave start/end at 0: then steps run back to back.
export function stepTimes(plan) {
  const steps = (plan && plan.steps) || [];
  const explicit = steps.some((s) => (s.end_time || 0) > 0);
  let clock = 0;
  return steps.map((s) => {
    if (explicit) return { start: s.start_time || 0, end: Math.max(s.end_time || 0, s.start_time || 0) };
    const span = { start: clock, end: clock + stepLength(s) };
    clock = span.end;
    return span;
  });
}

// Positions of a trajectory at time t (s from its step's start); clamps outside the waypoints.
// Cubic Hermite when every waypoint has velocities, linear otherwise.
export function sample(traj, t) {
  const w = traj.waypoints || [];
  if (!w.length) return null;
  const at = (i) => w[i].positions || [];
  if (t <= (w[0].time || 0)) return at(0).slice();
  const last = w.length - 1;
  if (t >= (w[last].time || 0)) return at(last).slice();
  let i = 0;
  while (i + 1 < last && t >= (w[i + 1].time || 0)) i++;
  const t0 = w[i].time || 0, t1 = w[i + 1].time || 0, h = t1 - t0;
  if (h <= 0) return at(i + 1).slice();
  const s = (t - t0) / h;
  const p0 = at(i), p1 = at(i + 1);
  const n = traj.joint_names.length;
  const hermite = w.every((p) => (p.velocities || []).length === n);
  return p0.map((a, k) => {
    const b = p1[k];
    if (!hermite) return a + (b - a) * s;
    const v0 = w[i].velocities[k], v1 = w[i + 1].velocities[k];
    const s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * b + (s3 - s2) * h * v1;
  });
}

// One label per action: "M3 R1->R2 (floor_rack)", handover point first when there is one.
export function actionLabel(a) {
  const where = a.handover_point ? `${a.handover_point}, ${a.region}` : a.region;
  return `${a.object} ${a.pick_robot}->${a.place_robot} (${where})`;
}
