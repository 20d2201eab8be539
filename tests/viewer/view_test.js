#!/usr/bin/env node
// Browser test of `gtamp view`: writes the page, loads it in headless Chromium, checks the page
// came up without errors (its DOM flags), and takes two screenshots at plan times that must be
// non-blank and differ inside the 3D view / map (something moved).
//   node view_test.js --gtamp BIN --work DIR --problem P [--plan PLAN | --plan-cmd manip|nav]
//                     [--budget S] [--times 0.3,0.6] [--expect TEXT]... [--predicates] [--check-fk] [--check-fragments]
//                     [--offline] [--robot-meshes R:N]... [--tool R:MOUNT:LINK,..]... [--check-tool R:X,Y,Z]
//                     [--object-size NAME:SX,SY,SZ]... [--check-base R]...
// --offline: Chromium with every network request refused; the page must log nothing to its console.
// --robot-meshes R:N: robot R's arm draws at least N meshes; --tool R:MOUNT:LINKS: R's tool URDF
// hangs under link MOUNT and has those links; --check-tool R:X,Y,Z: R's tool frame moves between
// two times of the plan and stays at X,Y,Z in the mount link's frame; --object-size: the object is
// drawn (with meshes) and its world bounding box has that size (m, 1 mm); --check-base R: robot
// R's base link sits at its base_pose (position, 0.1 mm).
'use strict';
const { spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');
const { PNG } = require('pngjs');

const args = { expect: [], times: '0.3,0.6', budget: '20', chromium: 'chromium' };
for (let i = 2; i < process.argv.length; i++) {
  const k = process.argv[i].replace(/^--/, '');
  if (['predicates', 'check-fk', 'check-fragments', 'offline'].includes(k)) args[k] = true;
  else if (['expect', 'robot-meshes', 'tool', 'check-tool', 'object-size', 'check-base'].includes(k)) (args[k] ||= []).push(process.argv[++i]);
  else args[k] = process.argv[++i];
}
function fail(msg) { console.error(`FAIL: ${msg}`); process.exit(1); }
function run(cmd, argv, timeoutS, withStderr = false) {
  const r = spawnSync(cmd, argv, { encoding: 'latin1', timeout: timeoutS * 1000, maxBuffer: 256 << 20 });
  if (r.error) fail(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) fail(`${cmd} ${argv.join(' ')} exited ${r.status}:\n${r.stderr}`);
  return withStderr ? r : r.stdout;
}

fs.mkdirSync(args.work, { recursive: true });
const W = 1000, H = 700;
const chromium = (extra, url, withStderr = false) => {
  const profile = fs.mkdtempSync(path.join(args.work, 'profile-'));
  try {
    return run(args.chromium, ['--headless=new', '--no-sandbox', '--disable-gpu', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
      `--user-data-dir=${profile}`, `--window-size=${W},${H}`, '--hide-scrollbars', '--virtual-time-budget=8000', ...extra, url], 90, withStderr);
  } finally { fs.rmSync(profile, { recursive: true, force: true }); }
};
// No network: every host resolves nowhere and every request goes to a closed proxy port.
const OFFLINE = ['--host-resolver-rules=MAP * ~NOTFOUND', '--proxy-server=http://127.0.0.1:9', '--proxy-bypass-list=<-loopback>',
  '--enable-logging=stderr', '--v=0'];

// 1. A plan: given, or made here with a bounded budget.
let plan = args.plan;
if (args['plan-cmd']) {
  plan = path.join(args.work, 'plan.json');
  if (args['plan-cmd'] === 'nav') run(args.gtamp, ['nav', 'plan', args.problem, '-q', '-o', plan], 120);
  else run(args.gtamp, ['plan', args.problem, '--in-process', '-q', '--first', '--budget', args.budget, '-o', plan], 180);
}
// 2. The page.
const page = path.join(args.work, 'page.html');
run(args.gtamp, ['view', args.problem, ...(plan ? [plan] : []), '-o', page, ...(args.predicates ? ['--predicates'] : [])], 120);
const url = `file://${path.resolve(page)}`;

// 3. DOM after load: ready, no errors, the expected labels.
let dom;
if (args.offline) {
  const r = chromium(['--dump-dom', ...OFFLINE], `${url}#t=0`, true);
  dom = r.stdout;
  // (SwiftShader's own "GL Driver Message" performance notes are the browser's, not the page's.)
  const lines = r.stderr.split('\n').filter((l) => /CONSOLE|Failed to load resource|net::ERR_/.test(l) && !/GL Driver Message/.test(l));
  if (lines.length) fail(`offline page logged to its console or asked the network:\n${lines.join('\n')}`);
  console.log('offline: no console messages, no network requests failed');
} else dom = chromium(['--dump-dom'], `${url}#t=0`);
if (!/<body[^>]*data-ready="1"/.test(dom)) fail(`page did not report ready; DOM starts:\n${dom.slice(0, 3000)}`);
const errors = dom.match(/<div id="errors"[^>]*>(.*?)<\/div><\/div>/s);
if (/data-errors=/.test(dom)) fail(`page reported errors: ${errors ? errors[1] : dom.slice(0, 2000)}`);
for (const e of args.expect) if (!dom.includes(e)) fail(`page has no "${e}"`);
const duration = Number((dom.match(/data-duration="([0-9.e+-]+)"/) || [])[1]);
if (plan && !(duration > 0)) fail(`plan duration is ${duration}`);
console.log(`page ${(fs.statSync(page).size / 1024).toFixed(0)} kB, ready, plan duration ${duration} s`);

// 3b. The scene graph: robots' meshes and tools, objects' meshes and sizes.
const unquote = (s) => JSON.parse(s.replace(/&quot;/g, '"').replace(/&amp;/g, '&'));
const sceneOf = () => { const m = dom.match(/data-scene="([^"]*)"/); if (!m) fail('page has no data-scene'); return unquote(m[1]); };
for (const spec of args['robot-meshes'] || []) {
  const [r, n] = spec.split(':');
  const got = (sceneOf().robots[r] || {}).meshes;
  console.log(`robot ${r}: ${got} meshes drawn`);
  if (!(got >= Number(n))) fail(`robot ${r} draws ${got} meshes, expected at least ${n}`);
}
for (const spec of args.tool || []) {
  const [r, mount, links] = spec.split(':');
  const s = sceneOf().robots[r] || {};
  console.log(`robot ${r}: tool under ${s.mount} with links ${(s.tool_links || []).join(', ')} (${s.tool_meshes} meshes)`);
  if (s.mount !== mount) fail(`robot ${r}: tool hangs under ${s.mount}, not ${mount}`);
  for (const l of links.split(',')) if (!(s.tool_links || []).includes(l)) fail(`robot ${r}: tool has no link ${l}`);
  if (!(s.tool_meshes > 0)) fail(`robot ${r}: tool draws no meshes`);
}
for (const spec of args['object-size'] || []) {
  const [o, size] = spec.split(':');
  const want = size.split(',').map(Number), got = sceneOf().objects[o];
  if (!got) fail(`object ${o} is not in the scene`);
  console.log(`object ${o}: ${got.meshes} meshes, bounding box ${got.size.join(' x ')} m`);
  if (!(got.meshes > 0)) fail(`object ${o} draws no meshes`);
  want.forEach((w, i) => { if (Math.abs(got.size[i] - w) > 1e-3) fail(`object ${o} is ${got.size.join(' x ')} m, expected ${want.join(' x ')} m`); });
}

for (const r of args['check-base'] || []) {
  const spec = JSON.parse(fs.readFileSync(args.problem, 'utf8')).robots.find((x) => x.name === r);
  const want = (spec.base_pose && spec.base_pose.xyz) || [0, 0, 0];
  const m = unquote(dom.match(/data-frames="([^"]*)"/)[1])[r].base;
  const got = [m[12], m[13], m[14]];
  console.log(`robot ${r}: base link at ${got.join(', ')}`);
  if (want.some((w, i) => Math.abs(got[i] - w) > 1e-4)) fail(`robot ${r}: base link at ${got}, base_pose is ${want}`);
}

// 4. URL fragments: a time past the end shows the end; #step=K opens at the start of step K (the last).
if (args['check-fragments']) {
  const shown = (frag) => Number(chromium(['--dump-dom'], `${url}#${frag}`).match(/data-time="([^"]*)"/)[1]);
  const starts = JSON.parse(dom.match(/data-step-starts="([^"]*)"/)[1].replace(/&quot;/g, '"'));
  const end = shown('t=1e6');
  if (Math.abs(end - duration) > 1e-9) fail(`#t=1e6 shows ${end} s, not the end ${duration} s`);
  const k = starts.length, at = shown(`step=${k}`);
  if (!k || Math.abs(at - starts[k - 1]) > 1e-9) fail(`#step=${k} shows ${at} s, step ${k} starts at ${starts[k - 1]} s`);
  console.log(`#t=1e6 shows ${end} s (the end), #step=${k} shows ${at} s`);
  // Playing at 4x from t=0 for the 8 s of virtual time the page gets: the clock moves on.
  // A loaded machine can spend the page's virtual time on its first frames: try once more with
  // more of it before calling the clock stuck.
  let played = shown('t=0&play=1&speed=4');
  if (!(played > 0.5)) {
    console.log(`#t=0&play=1&speed=4 reached ${played} s; again with 20 s of virtual time`);
    played = Number(chromium(['--dump-dom', '--virtual-time-budget=20000'], `${url}#t=0&play=1&speed=4`)
      .match(/data-time="([^"]*)"/)[1]);
  }
  if (!(played > 0.5)) fail(`#play=1&speed=4 did not advance the clock (${played} s)`);
  console.log(`#t=0&play=1&speed=4 reached ${played.toFixed(2)} s`);
}

// 5. Forward kinematics against the plan: just after pick_time the pick robot's tool holds the
// object where it rested, around a handover it is at the handover point in either robot's tool,
// and just before place_time the place robot's tool holds it at place_pose.
if (args['check-fk']) {
  const problem = JSON.parse(fs.readFileSync(args.problem, 'utf8'));
  const planJson = JSON.parse(fs.readFileSync(plan, 'utf8'));
  const starts = unquote(dom.match(/data-step-starts="([^"]*)"/)[1]);
  const checks = [];
  planJson.steps.forEach((s, k) => (s.actions || []).forEach((a) => {
    const t0 = starts[k], eps = 1e-3;
    const start = problem.movable_objects.find((o) => o.name === a.object).pose.xyz;
    checks.push({ t: t0 + (a.pick_time || 0) + eps, o: a.object, xyz: start, what: `picked by ${a.pick_robot}` });
    if (a.handover_point) {
      const h = problem.handover_points.find((p) => p.name === a.handover_point).object_pose.xyz;
      checks.push({ t: t0 + (a.handover_time || 0) - eps, o: a.object, xyz: h, what: `${a.pick_robot} at ${a.handover_point}` });
      checks.push({ t: t0 + (a.handover_time || 0) + eps, o: a.object, xyz: h, what: `${a.place_robot} at ${a.handover_point}` });
    }
    checks.push({ t: t0 + (a.place_time || 0) - eps, o: a.object, xyz: a.place_pose.xyz, what: `placed by ${a.place_robot}` });
  }));
  const d = chromium(['--dump-dom'], `${url}#probe=${checks.map((c) => c.t.toFixed(4)).join(',')}`);
  const got = unquote(d.match(/data-probe="([^"]*)"/)[1]);
  checks.forEach((c, i) => {
    const p = got[i][c.o];
    const err = Math.hypot(p[0] - c.xyz[0], p[1] - c.xyz[1], p[2] - c.xyz[2]);
    console.log(`t=${c.t.toFixed(3)} s ${c.o} ${c.what}: ${(err * 1000).toFixed(1)} mm off`);
    if (err > 0.01) fail(`${c.o} ${c.what} at t=${c.t.toFixed(3)} s is ${(err * 1000).toFixed(1)} mm off`);
  });
  if (!checks.length) fail('--check-fk: the plan has no actions');
}

// 5b. The tool moves with the arm: at the start of one of the robot's motions and at the waypoint
// of that motion farthest from it in joint space (the farthest over the plan), the tool frame sits at X,Y,Z in the mount link's frame, with the same orientation, and it moved.
for (const spec of args['check-tool'] || []) {
  const [r, offset] = spec.split(':');
  const want = offset.split(',').map(Number);
  const planJson = JSON.parse(fs.readFileSync(plan, 'utf8'));
  const starts = unquote(dom.match(/data-step-starts="([^"]*)"/)[1]);
  let best = null;
  planJson.steps.forEach((s, k) => (s.motions || []).filter((m) => m.robot === r).forEach((m) => {
    const w = m.trajectory.waypoints, a = w[0];
    for (const b of w) {
      const change = a.positions.reduce((sum, v, i) => sum + Math.abs(v - b.positions[i]), 0);
      if (!best || change > best.change) best = { change, t: [starts[k] + (a.time || 0), starts[k] + (b.time || 0)] };
    }
  }));
  if (!best) fail(`--check-tool: robot ${r} has no motion in the plan`);
  const d = chromium(['--dump-dom'], `${url}#probe=${best.t.map((t) => t.toFixed(4)).join(',')}`);
  const frames = unquote(d.match(/data-probe-frames="([^"]*)"/)[1]).map((f) => f[r]);
  // Tool frame in the mount frame, M^-1 T for rigid M, T (column-major 4x4).
  const rel = ({ tool: T, mount: M }) => {
    const R = (m, i, j) => m[j * 4 + i];
    const out = [];
    for (let i = 0; i < 3; i++) {
      for (let j = 0; j < 3; j++) out.push([0, 1, 2].reduce((s, k) => s + R(M, k, i) * R(T, k, j), 0));
      out.push([0, 1, 2].reduce((s, k) => s + R(M, k, i) * (T[12 + k] - M[12 + k]), 0));
    }
    return out; // rows of [R | t]
  };
  const [r0, r1] = frames.map(rel);
  const moved = Math.hypot(...[0, 1, 2].map((k) => frames[1].tool[12 + k] - frames[0].tool[12 + k]));
  console.log(`robot ${r}: tool frame moved ${(moved * 1000).toFixed(0)} mm between t=${best.t.map((t) => t.toFixed(2)).join(' and ')} s; ` +
    `in the mount frame at ${[3, 7, 11].map((i) => r0[i].toFixed(4)).join(', ')}`);
  if (!(moved > 0.01)) fail(`robot ${r}: the tool frame did not move with the arm (${moved} m)`);
  [3, 7, 11].forEach((i, k) => {
    if (Math.abs(r0[i] - want[k]) > 1e-4 || Math.abs(r1[i] - want[k]) > 1e-4) fail(`robot ${r}: tool frame not at ${want} in the mount frame`);
  });
  if (r0.some((v, i) => Math.abs(v - r1[i]) > 1e-4)) fail(`robot ${r}: the tool turned relative to its mount`);
}

// 6. Two screenshots; compare the view (left of the side panel, above the timeline).
const shots = args.times.split(',').map(Number).map((f, i) => {
  const file = path.join(args.work, `shot${i + 1}.png`);
  const t = (f * (duration || 0)).toFixed(3);
  chromium([`--screenshot=${file}`], `${url}#t=${t}`);
  console.log(`screenshot at t=${t} s: ${file}`);
  return PNG.sync.read(fs.readFileSync(file));
});
const x1 = Math.floor(W - 300) - 10, y1 = H - 110;
const px = (img, x, y) => { const i = (y * img.width + x) * 4; return [img.data[i], img.data[i + 1], img.data[i + 2]]; };
for (const [k, img] of shots.entries()) {
  const colours = new Set();
  let fg = 0;
  const bg = px(img, 5, 5);
  for (let y = 0; y < y1; y += 2) for (let x = 0; x < x1; x += 2) {
    const p = px(img, x, y);
    colours.add(p.join(','));
    if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 30) fg++;
  }
  if (fg < 0.02 * (x1 * y1) / 4 || colours.size < 20) fail(`screenshot ${k + 1} looks blank (${fg} foreground pixels, ${colours.size} colours)`);
}
let changed = 0;
for (let y = 0; y < y1; y++) for (let x = 0; x < x1; x++) {
  const a = px(shots[0], x, y), b = px(shots[1], x, y);
  if (Math.abs(a[0] - b[0]) + Math.abs(a[1] - b[1]) + Math.abs(a[2] - b[2]) > 40) changed++;
}
console.log(`${changed} pixels of the view changed between the screenshots`);
if (plan && changed < 150) fail('the two screenshots do not differ: nothing moved');
console.log('PASS');
