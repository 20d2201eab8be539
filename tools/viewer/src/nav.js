// Navigation maps and plans top-down (SVG): obstacles, goals, collision regions and their token
// holders, waypoints, robots as discs moving along their timed trajectories.
import { ROBOT_COLOURS } from './scene3d.js';
import { Timeline } from './timeline.js';

const NS = 'http://www.w3.org/2000/svg';
function el(parent, tag, attrs, text) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  parent.appendChild(e);
  return e;
}
const P = (p) => [p.x || 0, -(p.y || 0)]; // SVG y points down

// Position of a timed piecewise-linear trajectory at t (holds its ends).
function at(points, t) {
  if (!points.length) return null;
  if (t <= (points[0].t || 0)) return points[0];
  for (let i = 0; i + 1 < points.length; i++) {
    const a = points[i], b = points[i + 1], ta = a.t || 0, tb = b.t || 0;
    if (t <= tb) {
      const s = tb > ta ? (t - ta) / (tb - ta) : 1;
      return { x: (a.x || 0) + ((b.x || 0) - (a.x || 0)) * s, y: (a.y || 0) + ((b.y || 0) - (a.y || 0)) * s };
    }
  }
  return points[points.length - 1];
}

// Token intervals [{token, robot, from, to}] from the plan's entry/col moves.
function tokenIntervals(plan) {
  const region = {};
  for (const w of (plan.abstraction && plan.abstraction.waypoints) || []) if (w.kind === 'col_way') region[w.name] = w.region ?? 0;
  const late = plan.domain_variant === 'late';
  const open = {}, out = [];
  const actions = [...(plan.actions || [])].sort((a, b) => (a.start || 0) - (b.start || 0));
  for (const a of actions) {
    const [robot, from, to] = a.args || [];
    if (a.name === 'entry_to_col_navigate' && to in region) open[`${robot}/${region[to]}`] = { token: region[to], robot, from: a.start || 0 };
    if (a.name === 'col_to_entry_navigate' && from in region) {
      const o = open[`${robot}/${region[from]}`];
      if (o) { o.to = (a.start || 0) + (late ? a.duration || 0 : 0); out.push(o); delete open[`${robot}/${region[from]}`]; }
    }
  }
  for (const o of Object.values(open)) out.push({ ...o, to: Infinity });
  return out;
}

export function showNavigation(data, ui) {
  const problem = data.problem, plan = data.plan || {};
  const env = problem.environment || {};
  const svg = el(ui.viewport, 'svg', { class: 'map', width: '100%', height: '100%' });
  const home = [env.xmin || 0, -(env.ymax || 0), (env.xmax || 0) - (env.xmin || 0), (env.ymax || 0) - (env.ymin || 0)];
  const pad = 0.05 * Math.max(home[2], home[3]);
  const homeBox = [home[0] - pad, home[1] - pad, home[2] + 2 * pad, home[3] + 2 * pad];
  let vb = homeBox.slice();
  const setView = () => svg.setAttribute('viewBox', vb.join(' '));
  setView();
  const unit = Math.max(home[2], home[3]) / 100; // stroke and font scale
  svg.style.setProperty('--u', unit);
  el(svg, 'rect', { x: home[0], y: home[1], width: home[2], height: home[3], fill: '#ffffff', stroke: '#333', 'stroke-width': unit * 0.3 });
  const poly = (p, attrs) => el(svg, 'polygon', { points: (p.corners || []).map((c) => P(c).join(',')).join(' '), ...attrs });
  const centre = (p) => {
    const c = p.corners || [];
    const n = Math.max(c.length, 1);
    return [c.reduce((s, q) => s + (q.x || 0), 0) / n, -c.reduce((s, q) => s + (q.y || 0), 0) / n];
  };
  const text = (xy, s, attrs) => el(svg, 'text', { x: xy[0], y: xy[1], 'font-size': unit * 2.4, 'text-anchor': 'middle', ...attrs }, s);

  for (const o of env.obstacles || []) poly(o, { fill: '#7a8899', stroke: '#445566', 'stroke-width': unit * 0.2 });
  // Roadmap (faint) and collision regions with their waypoints.
  const rm = plan.roadmap;
  if (rm && rm.nodes) {
    const g = el(svg, 'g', { stroke: '#e3e3e3', 'stroke-width': unit * 0.15 });
    for (let k = 0; k + 1 < (rm.edges || []).length; k += 2) {
      const a = P(rm.nodes[rm.edges[k]] || {}), b = P(rm.nodes[rm.edges[k + 1]] || {});
      el(g, 'line', { x1: a[0], y1: a[1], x2: b[0], y2: b[1] });
    }
  }
  const regionDots = {}; // token -> circles of its samples
  const tokens = (plan.abstraction && plan.abstraction.token_region) || [];
  (plan.regions || []).forEach((r, i) => {
    const lanes = (r.lanes || []).length ? r.lanes : [{ samples: r.samples || [], token: tokens.indexOf(i) >= 0 ? tokens.indexOf(i) : i }];
    for (const lane of lanes) {
      const dots = (lane.samples || []).map((s) => el(svg, 'circle', { cx: P(s)[0], cy: P(s)[1], r: unit * 0.7, fill: r.narrow ? '#ff69b4' : '#f4b6d2' }));
      regionDots[lane.token || 0] = { dots, base: r.narrow ? '#ff69b4' : '#f4b6d2' };
      if (lane.samples && lane.samples.length) text(P(lane.samples[0]), `c${lane.token || 0}`, { fill: '#c2185b', dy: -unit * 1.5 });
    }
    for (const s of r.col_waypoints || []) el(svg, 'circle', { cx: P(s)[0], cy: P(s)[1], r: unit * 1.0, fill: '#ffd600', stroke: '#000', 'stroke-width': unit * 0.15 });
    for (const s of r.entry_waypoints || []) el(svg, 'circle', { cx: P(s)[0], cy: P(s)[1], r: unit * 1.0, fill: '#00c853', stroke: '#000', 'stroke-width': unit * 0.15 });
  });
  // Goals with their services.
  for (const g of problem.goals || []) {
    poly(g.region || {}, { fill: '#8fd18f', 'fill-opacity': 0.6, stroke: '#2e7d32', 'stroke-width': unit * 0.2 });
    text(centre(g.region || {}), `${g.name} (${(g.services || []).join(', ')})`, { fill: '#1b5e20' });
  }
  // Waypoints of the abstraction (small squares) with names on hover.
  for (const w of (plan.abstraction && plan.abstraction.waypoints) || []) {
    const node = rm && rm.nodes && rm.nodes[w.node];
    if (!node || w.kind !== 'normal_way') continue;
    const [x, y] = P(node);
    el(svg, 'rect', { x: x - unit * 0.6, y: y - unit * 0.6, width: unit * 1.2, height: unit * 1.2, fill: 'none', stroke: '#555', 'stroke-width': unit * 0.15 })
      .appendChild(document.createElementNS(NS, 'title')).textContent = w.name;
  }
  // Robots: path, start marker, disc with name.
  const trajectories = {};
  for (const t of plan.trajectories || []) trajectories[t.robot] = t.points || [];
  const robots = (problem.robots || []).map((r, i) => {
    const colour = ROBOT_COLOURS[i % ROBOT_COLOURS.length];
    const pts = trajectories[r.name] || [];
    if (pts.length) el(svg, 'polyline', { points: pts.map((p) => P(p).join(',')).join(' '), fill: 'none', stroke: colour, 'stroke-width': unit * 0.35, 'stroke-opacity': 0.7 });
    // Direction arrows every 1.2 m along the path.
    let next = 0.6, run = 0;
    for (let k = 0; k + 1 < pts.length; k++) {
      const [ax, ay] = P(pts[k]), [bx, by] = P(pts[k + 1]), len = Math.hypot(bx - ax, by - ay);
      for (; len > 1e-9 && next <= run + len; next += 1.2) {
        const s = (next - run) / len, x = ax + s * (bx - ax), y = ay + s * (by - ay);
        const ux = (bx - ax) / len, uy = (by - ay) / len, a = unit * 1.2;
        el(svg, 'polygon', { points: `${x + a * ux},${y + a * uy} ${x - a * ux - a * uy},${y - a * uy + a * ux} ${x - a * ux + a * uy},${y - a * uy - a * ux}`, fill: colour });
      }
      run += len;
    }
    const s = P(r.start || {});
    el(svg, 'circle', { cx: s[0], cy: s[1], r: r.radius || 0.3, fill: 'none', stroke: colour, 'stroke-dasharray': `${unit} ${unit}`, 'stroke-width': unit * 0.3 });
    const g = el(svg, 'g', {});
    el(g, 'circle', { r: r.radius || 0.3, fill: colour, 'fill-opacity': 0.85, stroke: '#000', 'stroke-width': unit * 0.25 });
    el(g, 'text', { y: -(r.radius || 0.3) - unit, 'font-size': unit * 2.6, 'text-anchor': 'middle', 'font-weight': 'bold', fill: '#000' }, r.name);
    return { spec: r, g, pts, colour };
  });
  const holders = tokenIntervals(plan);
  const holderText = ui.panel('Tokens', '<div id="tokens"></div>').querySelector('#tokens');
  const tasks = (plan.tasks || []).map((k) => ({ t: k.start || 0, label: `${k.goal} ${k.service} by ${(k.robots || []).join('+')}` }));
  tasks.sort((a, b) => a.t - b.t);
  const duration = Math.max(plan.makespan || 0, ...robots.map((r) => (r.pts.length ? r.pts[r.pts.length - 1].t || 0 : 0)));

  function setTime(t) {
    for (const r of robots) {
      const p = r.pts.length ? at(r.pts, t) : r.spec.start || {};
      const [x, y] = P(p);
      r.g.setAttribute('transform', `translate(${x},${y})`);
    }
    const now = holders.filter((h) => h.from <= t && t < h.to);
    for (const [token, d] of Object.entries(regionDots)) {
      const h = now.find((x) => String(x.token) === token);
      const colour = h ? robots.find((r) => r.spec.name === h.robot)?.colour || d.base : d.base;
      d.dots.forEach((c) => c.setAttribute('fill', colour));
    }
    holderText.textContent = now.length ? now.map((h) => `c${h.token}: ${h.robot}`).join(', ') : 'no token held';
  }

  // Pan (drag) and zoom (wheel) on the viewBox.
  let drag = null;
  svg.addEventListener('pointerdown', (e) => (drag = { x: e.clientX, y: e.clientY, vb: vb.slice() }));
  window.addEventListener('pointerup', () => (drag = null));
  svg.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const s = vb[2] / svg.clientWidth;
    vb = [drag.vb[0] - (e.clientX - drag.x) * s, drag.vb[1] - (e.clientY - drag.y) * s, vb[2], vb[3]];
    setView();
  });
  svg.addEventListener('wheel', (e) => {
    e.preventDefault();
    const f = e.deltaY > 0 ? 1.15 : 1 / 1.15;
    vb = [vb[0] + (vb[2] * (1 - f)) / 2, vb[1] + (vb[3] * (1 - f)) / 2, vb[2] * f, vb[3] * f];
    setView();
  }, { passive: false });

  const timeline = new Timeline(ui.timeline, duration, tasks, setTime);
  timeline.markerName = 'task';
  timeline.onStep = ui.steps(tasks, (t) => timeline.seek(t, true), 'Tasks');
  ui.onReset(() => { vb = homeBox.slice(); setView(); });
  if (!timeline.applyFragment()) timeline.seek(0, true);
  return { tick: (now) => timeline.tick(now), duration };
}
