// Manipulation problems and plans in 3D: robots from their URDFs, objects, regions, handover points.
import * as THREE from 'three';
import URDFLoader from 'urdf-loader';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { View3D, ROBOT_COLOURS, poseMatrix, setMatrix, shapeGeometry, label } from './scene3d.js';
import { Timeline } from './timeline.js';
import { stepTimes, sample, actionLabel } from './plan.js';

const FIXED = '#a7a9ad', MOVABLE = '#c0504d', NOBODY = '#8d8d8d', SHARED = '#ffffff';

function decode(b64) {
  const s = atob(b64), out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

// Mesh files the URDF references come embedded as base64, keyed by the filename the URDF writes.
function meshLoader(meshes) {
  return (path, manager, material, done) => {
    const b64 = meshes[path];
    if (!b64) { console.warn(`mesh not embedded: ${path}`); done(null); return; }
    const bytes = decode(b64), ext = path.split('.').pop().toLowerCase();
    document.body.dataset.meshes = String(Number(document.body.dataset.meshes || 0) + 1); // for tests
    try {
      if (ext === 'stl') {
        const geometry = new STLLoader().parse(bytes.buffer);
        geometry.computeVertexNormals(); // many STL files carry zero facet normals
        done(new THREE.Mesh(geometry, material));
      }
      else if (ext === 'dae') done(new ColladaLoader().parse(new TextDecoder().decode(bytes), '').scene);
      else if (ext === 'obj') {
        const obj = new OBJLoader().parse(new TextDecoder().decode(bytes));
        obj.traverse((c) => { if (c.isMesh) c.material = material; });
        done(obj);
      } else { console.warn(`mesh format not supported: ${path}`); done(null); }
    } catch (e) { done(null, e); }
  };
}

// Grasp "name" or "name@k" of a robot for an object class: tool pose in the object frame.
function graspMatrix(robot, cls, name) {
  const set = (robot.grasp_sets || []).find((s) => s.object_class === cls);
  if (!set) throw new Error(`robot ${robot.name} has no grasp set for class ${cls}`);
  const [base, k] = name.split('@');
  const i = set.grasps.findIndex((g, j) => (g.name || `g${j}`) === base);
  if (i < 0) throw new Error(`robot ${robot.name} has no grasp ${name} for class ${cls}`);
  const m = poseMatrix(set.grasps[i].tool_in_object);
  const n = set.symmetric_about_z || 0;
  return k ? new THREE.Matrix4().makeRotationZ((Number(k) * 2 * Math.PI) / n).multiply(m) : m;
}

// Sets a robot's coordinates ({name: value}); planar "J/x", "J/y", "J/yaw" pose joint J as
// origin * Tx * Ty * Rz(yaw), as common/kinematics models it.
function applyConfig(urdf, config) {
  const planar = {};
  for (const [name, v] of Object.entries(config)) {
    const slash = name.lastIndexOf('/');
    if (slash > 0 && ['x', 'y', 'yaw'].includes(name.slice(slash + 1))) {
      (planar[name.slice(0, slash)] ||= {})[name.slice(slash + 1)] = v;
    } else if (urdf.joints[name]) urdf.joints[name].setJointValue(v);
  }
  for (const [name, p] of Object.entries(planar)) {
    const j = urdf.joints[name];
    if (!j) continue;
    if (!j.origPosition) [j.origPosition, j.origQuaternion] = [j.position.clone(), j.quaternion.clone()];
    const m = new THREE.Matrix4().compose(j.origPosition, j.origQuaternion, new THREE.Vector3(1, 1, 1));
    m.multiply(new THREE.Matrix4().makeTranslation(p.x || 0, p.y || 0, 0)).multiply(new THREE.Matrix4().makeRotationZ(p.yaw || 0));
    setMatrix(j, m);
  }
}

export function showManipulation(data, ui) {
  const problem = data.problem, plan = data.plan;
  const view = new View3D(ui.viewport);
  const scene = view.scene;

  // Robots.
  const loader = new URDFLoader();
  loader.packages = (pkg) => `package://${pkg}`; // keep package:// names: meshes are keyed by them
  loader.loadMeshCb = meshLoader(data.meshes || {});
  const robots = {};
  problem.robots.forEach((r, i) => {
    const urdf = loader.parse(r.urdf_xml, '');
    const colour = ROBOT_COLOURS[i % ROBOT_COLOURS.length];
    setMatrix(urdf, poseMatrix(r.base_pose));
    scene.add(urdf);
    const home = {};
    for (const c of (data.coordinates && data.coordinates[r.name]) || []) home[c] = 0;
    Object.assign(home, r.home || {});
    const tag = label(r.name, 'robot');
    tag.element.style.borderColor = colour;
    scene.add(tag);
    robots[r.name] = { spec: r, urdf, home, tag, colour, tool: urdf.frames[r.tool_link || 'tool0'] };
    if (!robots[r.name].tool) throw new Error(`robot ${r.name}: URDF has no link ${r.tool_link || 'tool0'}`);
  });

  // Fixed objects: walls and roofs well above the robot bases are see-through.
  const baseTop = Math.max(...problem.robots.map((r) => ((r.base_pose && r.base_pose.xyz) || [0, 0, 0])[2] || 0));
  const walls = [];
  for (const o of problem.fixed_objects || []) {
    const geo = shapeGeometry(o.shape);
    const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color: FIXED, roughness: 0.9 }));
    setMatrix(mesh, poseMatrix(o.pose));
    mesh.updateMatrixWorld();
    const top = new THREE.Box3().setFromObject(mesh).max.z;
    if (top > baseTop + 1.0) {
      Object.assign(mesh.material, { transparent: true, opacity: 0.12, depthWrite: false });
      walls.push(mesh);
    }
    scene.add(mesh);
  }

  // Movable objects, each with its name.
  const objects = {};
  for (const o of problem.movable_objects || []) {
    const mesh = new THREE.Mesh(shapeGeometry(o.shape), new THREE.MeshStandardMaterial({ color: MOVABLE, roughness: 0.6 }));
    const tag = label(o.name, 'object');
    mesh.add(tag);
    scene.add(mesh);
    objects[o.name] = { spec: o, mesh, start: poseMatrix(o.pose), cls: o.object_class || o.name };
  }

  // Regions: translucent boxes with labels; handover points: a small frame and a label.
  for (const r of problem.regions || []) {
    const g = new THREE.Group();
    setMatrix(g, poseMatrix(r.pose));
    const box = new THREE.BoxGeometry(...r.size);
    g.add(new THREE.Mesh(box, new THREE.MeshBasicMaterial({ color: '#3c8dde', transparent: true, opacity: 0.08, depthWrite: false })));
    g.add(new THREE.LineSegments(new THREE.EdgesGeometry(box), new THREE.LineBasicMaterial({ color: '#2466a8' })));
    const tag = label(r.name, 'region');
    tag.position.set(0, 0, r.size[2] / 2);
    g.add(tag);
    scene.add(g);
  }
  for (const h of problem.handover_points || []) {
    const g = new THREE.Group();
    setMatrix(g, poseMatrix(h.object_pose));
    g.add(new THREE.Mesh(new THREE.SphereGeometry(0.02, 16, 8), new THREE.MeshBasicMaterial({ color: '#7b1fa2' })));
    g.add(new THREE.AxesHelper(0.1));
    g.add(label(h.name, 'handover'));
    scene.add(g);
  }

  // Predicates: colour each movable object by who can pick it; list what blocks what.
  if (data.predicates) showPredicates(data.predicates, objects, robots, ui);

  // Timeline of the plan.
  const spans = stepTimes(plan);
  const steps = (plan && plan.steps) || [];
  const duration = spans.length ? Math.max(...spans.map((s) => s.end)) : 0;
  const markers = steps.map((s, k) => ({
    t: spans[k].start,
    label: `step ${k + 1}: ${(s.actions || []).map(actionLabel).join(', ') || 'motion only'}`,
  }));

  const tmp = new THREE.Matrix4();
  const box = new THREE.Box3();
  function setTime(t) {
    // Robots: home, then each started step's trajectory (clamped to its ends).
    const config = {};
    for (const [name, r] of Object.entries(robots)) config[name] = { ...r.home };
    steps.forEach((s, k) => {
      if (t < spans[k].start) return;
      for (const m of s.motions || []) {
        const q = m.trajectory && sample(m.trajectory, t - spans[k].start);
        if (!q || !config[m.robot]) continue;
        m.trajectory.joint_names.forEach((n, i) => (config[m.robot][n] = q[i]));
      }
    });
    for (const [name, r] of Object.entries(robots)) applyConfig(r.urdf, config[name]);
    scene.updateMatrixWorld(true);
    // Objects: at rest, with the pick robot's tool, the place robot's tool, then at place_pose.
    for (const o of Object.values(objects)) o.pose = o.start;
    steps.forEach((s, k) => {
      for (const a of s.actions || []) {
        const o = objects[a.object];
        const local = t - spans[k].start;
        if (!o || local < (a.pick_time || 0)) continue;
        const handover = a.pick_robot !== a.place_robot;
        let holder = null, grasp = null;
        if (local >= (a.place_time || 0)) o.pose = poseMatrix(a.place_pose);
        else if (handover && local >= (a.handover_time || 0)) [holder, grasp] = [a.place_robot, a.place_grasp];
        else [holder, grasp] = [a.pick_robot, a.pick_grasp];
        if (holder) {
          const r = robots[holder];
          tmp.copy(graspMatrix(r.spec, o.cls, grasp)).invert();
          o.pose = r.tool.matrixWorld.clone().multiply(tmp);
        }
      }
    });
    for (const o of Object.values(objects)) setMatrix(o.mesh, o.pose);
    // Object positions for tests and scripts: body[data-objects] = {"M1": [x, y, z], ...}.
    const where = {};
    for (const [name, o] of Object.entries(objects)) where[name] = o.mesh.position.toArray().map((v) => Math.round(v * 1e5) / 1e5);
    document.body.dataset.objects = JSON.stringify(where);
    // Robot names above each robot.
    for (const r of Object.values(robots)) {
      box.setFromObject(r.urdf);
      r.tag.position.set((box.min.x + box.max.x) / 2, (box.min.y + box.max.y) / 2, box.max.z + 0.08);
    }
    view.render();
  }

  document.body.dataset.stepStarts = JSON.stringify(spans.map((s) => s.start));
  const timeline = new Timeline(ui.timeline, duration, markers, setTime);
  timeline.onStep = ui.steps(markers, (t) => timeline.seek(t, true));
  ui.toggle('walls', walls.length > 0, (on) => { walls.forEach((w) => (w.visible = on)); view.render(); });
  // Frame the robots, objects and regions; walls and floors would only push the camera back.
  const frameBox = () => {
    const b = new THREE.Box3();
    for (const r of Object.values(robots)) b.expandByObject(r.urdf);
    for (const o of Object.values(objects)) b.expandByObject(o.mesh);
    for (const r of problem.regions || []) b.expandByPoint(new THREE.Vector3(...((r.pose && r.pose.xyz) || [0, 0, 0])));
    return b;
  };
  // #probe=T1,T2,..: body[data-probe] = [{"M1": [x, y, z], ..}, ..], the objects at those times.
  const probe = location.hash.match(/probe=([-0-9.,e]+)/);
  if (probe) {
    const out = probe[1].split(',').map((t) => { setTime(Number(t)); return JSON.parse(document.body.dataset.objects); });
    document.body.dataset.probe = JSON.stringify(out);
  }
  setTime(0);
  view.frame(frameBox());
  ui.onReset(() => view.frame(frameBox()));
  if (!timeline.applyFragment()) timeline.seek(0, true);
  return { tick: (now) => timeline.tick(now), duration };
}

function showPredicates(table, objects, robots, ui) {
  const pickers = {};
  for (const p of table.reachable_pick || []) (pickers[p.object] ||= new Set()).add(p.robot);
  const placers = {};
  for (const p of table.reachable_place || []) (placers[p.object] ||= new Set()).add(`${p.robot}@${p.region}`);
  const blocks = {};
  const add = (o, text) => (blocks[o] ||= new Set()).add(text);
  for (const p of table.occludes_pick || []) add(p.object, `${p.occluder} blocks pick by ${p.robot}`);
  for (const p of table.occludes_goal_place || []) add(p.object, `${p.occluder} blocks place in ${p.region} by ${p.robot}`);
  const rows = [];
  for (const [name, o] of Object.entries(objects)) {
    const who = [...(pickers[name] || [])];
    const colour = who.length === 0 ? NOBODY : who.length === 1 ? robots[who[0]].colour : SHARED;
    o.mesh.material.color.set(colour);
    rows.push(`<tr><td><span class="swatch" style="background:${colour}"></span>${name}</td><td>${who.join(', ') || '-'}</td>` +
      `<td>${[...(placers[name] || [])].join(', ') || '-'}</td><td>${[...(blocks[name] || [])].join('<br>') || '-'}</td></tr>`);
  }
  const handovers = (table.enable_goal_handover || []).map((h) => `${h.object}: ${h.pick_robot}->${h.place_robot} at ${h.handover_point}`);
  const legend = Object.entries(robots).map(([n, r]) => `<span class="swatch" style="background:${r.colour}"></span>${n} only`).join(' ');
  ui.panel('Predicates', `<p>Object colour: who can pick it. ${legend} <span class="swatch" style="background:${SHARED}"></span>several ` +
    `<span class="swatch" style="background:${NOBODY}"></span>nobody</p>` +
    `<table><tr><th>object</th><th>pick</th><th>place</th><th>blocked by</th></tr>${rows.join('')}</table>` +
    (handovers.length ? `<p>Handovers: ${[...new Set(handovers)].join('; ')}</p>` : ''));
}
