#!/usr/bin/env node
// Browser test of `gtamp view`: writes the page, loads it in headless Chromium, checks the page
// came up without errors (its DOM flags), and takes two screenshots at plan times that must be
// non-blank and differ inside the 3D view / map (something moved).
//   node view_test.js --gtamp BIN --work DIR --problem P [--plan PLAN | --plan-cmd manip|nav]
//                     [--budget S] [--times 0.3,0.6] [--expect TEXT]... [--predicates] [--check-fk] [--check-fragments]
'use strict';
const { spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');
const { PNG } = require('pngjs');

const args = { expect: [], times: '0.3,0.6', budget: '20', chromium: 'chromium' };
for (let i = 2; i < process.argv.length; i++) {
  const k = process.argv[i].replace(/^--/, '');
  if (['predicates', 'check-fk', 'check-fragments'].includes(k)) args[k] = true;
  else if (k === 'expect') args.expect.push(process.argv[++i]);
  else args[k] = process.argv[++i];
}
function fail(msg) { console.error(`FAIL: ${msg}`); process.exit(1); }
function run(cmd, argv, timeoutS) {
  const r = spawnSync(cmd, argv, { encoding: 'latin1', timeout: timeoutS * 1000, maxBuffer: 256 << 20 });
  if (r.error) fail(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) fail(`${cmd} ${argv.join(' ')} exited ${r.status}:\n${r.stderr}`);
  return r.stdout;
}

fs.mkdirSync(args.work, { recursive: true });
const W = 1000, H = 700;
const chromium = (extra, url) => {
  const profile = fs.mkdtempSync(path.join(args.work, 'profile-'));
  try {
    return run(args.chromium, ['--headless=new', '--no-sandbox', '--disable-gpu', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
      `--user-data-dir=${profile}`, `--window-size=${W},${H}`, '--hide-scrollbars', '--virtual-time-budget=8000', ...extra, url], 90);
  } finally { fs.rmSync(profile, { recursive: true, force: true }); }
};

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
const dom = chromium(['--dump-dom'], `${url}#t=0`);
if (!/<body[^>]*data-ready="1"/.test(dom)) fail(`page did not report ready; DOM starts:\n${dom.slice(0, 3000)}`);
const errors = dom.match(/<div id="errors"[^>]*>(.*?)<\/div><\/div>/s);
if (/data-errors=/.test(dom)) fail(`page reported errors: ${errors ? errors[1] : dom.slice(0, 2000)}`);
for (const e of args.expect) if (!dom.includes(e)) fail(`page has no "${e}"`);
const duration = Number((dom.match(/data-duration="([0-9.e+-]+)"/) || [])[1]);
if (plan && !(duration > 0)) fail(`plan duration is ${duration}`);
console.log(`page ${(fs.statSync(page).size / 1024).toFixed(0)} kB, ready, plan duration ${duration} s`);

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
  const unquote = (s) => JSON.parse(s.replace(/&quot;/g, '"'));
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
