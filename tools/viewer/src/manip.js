// Manipulation problems and plans in 3D: robots from their URDFs, objects, regions, handover points.
import * as THREE from 'three';
import URDFLoader from 'urdf-loader';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';
import { View3D, ROBOT_COLOURS, poseMatrix, setMatrix, shapeGeometry, label } from './scene3d.js';
import { Timeline } from './timeline.js';
import { stepTimes, sample, actionLabel } from './plan.js';

const FIXED = '#a7a9ad', MOVABLE = '#c0504d', NOBODY = '#8d8d8d', SHARED = '#ffffff';

function decode(b64) {
  const s = atob(b64), out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

// A mesh file's bytes as a three.js object (STL, PLY, OBJ, COLLADA). `material` goes on every
// mesh, except that a COLLADA file keeps its own materials when `ownMaterials` is set. As in
// common/kinematics, a COLLADA file keeps its <unit> scale but not its up-axis turn (z stays up).
export function meshObject(bytes, ext, material, ownMaterials = false) {
  const text = () => new TextDecoder().decode(bytes);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  if (ext === 'stl' || ext === 'ply') {
    let geometry = ext === 'stl' ? new STLLoader().parse(buffer) : new PLYLoader().parse(buffer);
    if (ext === 'stl' || !geometry.getAttribute('normal')) { // many STL files carry zero normals; PLY often none
      if (geometry.index) geometry = geometry.toNonIndexed(); // facet normals, not smoothed across edges
      geometry.computeVertexNormals();
    }
    return new THREE.Mesh(geometry, material);
  }
  let obj;
  if (ext === 'dae') {
    obj = new ColladaLoader().parse(text(), '').scene;
    obj.quaternion.identity();
    if (ownMaterials) return obj;
  } else if (ext === 'obj') obj = new OBJLoader().parse(text());
  else throw new Error(`mesh format not supported: .${ext}`);
  obj.traverse((c) => { if (c.isMesh) c.material = material; });
  return obj;
}

const extension = (path) => path.split(/[?#]/)[0].split('.').pop().toLowerCase();

// Mesh files a URDF references come embedded as base64: `keys` maps each URI as the URDF
// writes it to a key of `meshes` (robots of one model share their files).
function meshLoader(meshes, keys) {
  return (path, manager, material, done) => {
    const b64 = meshes[keys[path]];
    if (!b64) { console.warn(`mesh not embedded: ${path}`); done(null); return; }
    document.body.dataset.meshes = String(Number(document.body.dataset.meshes || 0) + 1); // for tests
    try { done(meshObject(decode(b64), extension(path), material, true)); } catch (e) { done(null, e); }
  };
}

// URDF text for the browser's XML parser. Vendor URDFs may use element prefixes they never
// declare (`<xacro:include>` left in a generated file); urdfdom ignores them, while DOMParser
// stops at the first one. Each undeclared prefix gets a placeholder namespace on <robot>.
function declarePrefixes(xml) {
  const used = new Set([...xml.matchAll(/<\/?([A-Za-z_][\w.-]*):[A-Za-z_]/g)].map((m) => m[1]));
  const missing = [...used].filter((p) => p !== 'xml' && !new RegExp(`xmlns:${p}\\s*=`).test(xml));
  if (!missing.length) return xml;
  return xml.replace(/<robot\b/, `<robot ${missing.map((p) => `xmlns:${p}="urn:gtamp:undeclared:${p}"`).join(' ')}`);
}

function parseUrdf(xml, meshes, keys) {
  const loader = new URDFLoader();
  loader.packages = (pkg) => `package://${pkg}`; // keep package:// URIs as written: the keys use them
  loader.loadMeshCb = meshLoader(meshes, keys || {});
  const doc = new DOMParser().parseFromString(declarePrefixes(xml), 'text/xml');
  const bad = doc.querySelector('parsererror');
  if (bad) throw new Error(`URDF does not parse: ${bad.textContent}`);
  return loader.parse(doc, '');
}

// Joints the plan does not move stay at 0, clamped into their limits; mimic joints follow.
function restJoints(urdf) {
  const joints = Object.values(urdf.joints);
  for (const j of joints) {
    if (j.isURDFMimicJoint || !['revolute', 'prismatic'].includes(j.jointType)) continue;
    const v = Math.min(Math.max(0, j.limit.lower), j.limit.upper);
    if (v !== 0) j.setJointValue(v);
  }
  for (const j of joints) {
    const leader = j.isURDFMimicJoint && urdf.joints[j.mimicJoint];
    if (leader) j.updateFromMimickedJoint(...leader.jointValue);
  }
}

// An object's shape: a primitive, or its mesh file (shape.mesh.data, base64) at its scale.
function shapeObject(shape, material) {
  if (!shape.mesh) return new THREE.Mesh(shapeGeometry(shape), material);
  const m = shape.mesh;
  if (!m.data) throw new Error(`mesh ${m.path} is not embedded`);
  const inner = meshObject(decode(m.data), extension(m.path), material);
  const scale = m.scale && m.scale.length === 3 ? m.scale : [1, 1, 1];
  inner.scale.multiply(new THREE.Vector3(...scale));
  const outer = new THREE.Group();
  outer.add(inner);
  return outer;
}

const countMeshes = (obj) => { let n = 0; obj.traverse((c) => { if (c.isMesh) n++; }); return n; };
const rounded = (m) => m.elements.map((v) => Math.round(v * 1e6) / 1e6);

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

  // Robots: the arm's URDF, its tool's URDF under the mount link, base_link at base_pose.
  const meshes = data.meshes || {}, meshKeys = data.mesh_keys || {};
  const robots = {};
  problem.robots.forEach((r, i) => {
    const keys = meshKeys[r.name] || {};
    const urdf = parseUrdf(r.urdf_xml, meshes, keys.arm);
    restJoints(urdf);
    let tool = null;
    if (r.tool && r.tool.urdf_xml) {
      const mount = urdf.links[r.tool.mount_link];
      if (!mount) throw new Error(`robot ${r.name}: no link ${r.tool.mount_link} to mount the tool on`);
      tool = parseUrdf(r.tool.urdf_xml, meshes, keys.tool);
      restJoints(tool);
      setMatrix(tool, poseMatrix(r.tool.pose));
      mount.add(tool);
    }
    // The URDF's root such that base_link (default: "base_link" if there is one) sits at base_pose.
    const baseName = r.base_link || (urdf.links.base_link ? 'base_link' : '');
    const baseLink = baseName ? urdf.links[baseName] : urdf;
    if (!baseLink) throw new Error(`robot ${r.name}: URDF has no link ${baseName}`);
    urdf.updateMatrixWorld(true);
    const baseInRoot = urdf.matrixWorld.clone().invert().multiply(baseLink.matrixWorld);
    setMatrix(urdf, poseMatrix(r.base_pose).multiply(baseInRoot.invert()));
    const colour = ROBOT_COLOURS[i % ROBOT_COLOURS.length];
    scene.add(urdf);
    const home = {};
    for (const c of (data.coordinates && data.coordinates[r.name]) || []) home[c] = 0;
    Object.assign(home, r.home || {});
    const tag = label(r.name, 'robot');
    tag.element.style.borderColor = colour;
    scene.add(tag);
    const toolName = r.tool_link || 'tool0';
    const frame = urdf.frames[toolName] || (tool && tool.frames[toolName]);
    if (!frame) throw new Error(`robot ${r.name}: URDF has no link ${toolName}`);
    robots[r.name] = { spec: r, urdf, toolUrdf: tool, home, tag, colour, tool: frame, mount: tool && tool.parent, base: baseLink };
  });

  // Fixed objects: walls and roofs well above the robot bases are see-through.
  const baseTop = Math.max(...problem.robots.map((r) => ((r.base_pose && r.base_pose.xyz) || [0, 0, 0])[2] || 0));
  const walls = [], fixed = {};
  for (const o of problem.fixed_objects || []) {
    const material = new THREE.MeshStandardMaterial({ color: FIXED, roughness: 0.9 });
    const mesh = shapeObject(o.shape, material);
    setMatrix(mesh, poseMatrix(o.pose));
    mesh.updateMatrixWorld(true);
    const top = new THREE.Box3().setFromObject(mesh).max.z;
    if (top > baseTop + 1.0) {
      Object.assign(material, { transparent: true, opacity: 0.12, depthWrite: false });
      walls.push(mesh);
    }
    scene.add(mesh);
    fixed[o.name] = mesh;
  }

  // Movable objects, each with its name.
  const objects = {};
  for (const o of problem.movable_objects || []) {
    const material = new THREE.MeshStandardMaterial({ color: MOVABLE, roughness: 0.6 });
    const mesh = shapeObject(o.shape, material);
    const tag = label(o.name, 'object');
    mesh.add(tag);
    scene.add(mesh);
    objects[o.name] = { spec: o, mesh, material, start: poseMatrix(o.pose), cls: o.object_class || o.name };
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
    for (const [name, r] of Object.entries(robots)) {
      applyConfig(r.urdf, config[name]);
      if (r.toolUrdf) applyConfig(r.toolUrdf, config[name]);
    }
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
    // Frames for tests and scripts: body[data-frames] = {"R1": {"base": [16], "tool": [16], "mount": [16]}}
    // (world matrices, column-major; "mount" only for a robot with a mounted tool).
    const frames = {};
    for (const [name, r] of Object.entries(robots)) {
      frames[name] = { base: rounded(r.base.matrixWorld), tool: rounded(r.tool.matrixWorld) };
      if (r.mount) frames[name].mount = rounded(r.mount.matrixWorld);
    }
    document.body.dataset.frames = JSON.stringify(frames);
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
    const out = [], frames = [];
    for (const t of probe[1].split(',')) {
      setTime(Number(t));
      out.push(JSON.parse(document.body.dataset.objects));
      frames.push(JSON.parse(document.body.dataset.frames));
    }
    document.body.dataset.probe = JSON.stringify(out);
    document.body.dataset.probeFrames = JSON.stringify(frames);
  }
  // What the scene holds, for tests: per robot its links, its tool's links and mount, the
  // drawn meshes (arm and tool); per object its drawn meshes.
  const summary = { robots: {}, objects: {} };
  for (const [name, r] of Object.entries(robots)) {
    const toolMeshes = r.toolUrdf ? countMeshes(r.toolUrdf) : 0;
    summary.robots[name] = { links: Object.keys(r.urdf.links), meshes: countMeshes(r.urdf) - toolMeshes };
    if (r.toolUrdf) Object.assign(summary.robots[name], { tool_links: Object.keys(r.toolUrdf.links), tool_meshes: toolMeshes, mount: r.mount.name });
  }
  for (const [name, o] of [...Object.entries(fixed), ...Object.entries(objects).map(([n, o]) => [n, o.mesh])]) {
    const size = new THREE.Box3().setFromObject(o).getSize(new THREE.Vector3());
    summary.objects[name] = { meshes: countMeshes(o), size: size.toArray().map((v) => Math.round(v * 1e6) / 1e6) };
  }
  document.body.dataset.scene = JSON.stringify(summary);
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
    o.material.color.set(colour);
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
