// Shared three.js set-up: z-up scene, lights, orbit camera, HTML labels, framing.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';

// Okabe-Ito colours (colour-blind safe), one per robot.
export const ROBOT_COLOURS = ['#E69F00', '#56B4E9', '#009E73', '#F0E442', '#0072B2', '#D55E00', '#CC79A7', '#000000'];

// Pose {xyz, rpy} -> Matrix4, R = Rz(yaw) Ry(pitch) Rx(roll) (the URDF convention).
export function poseMatrix(p) {
  const xyz = (p && p.xyz) || [0, 0, 0], rpy = (p && p.rpy) || [0, 0, 0];
  const q = new THREE.Quaternion().setFromEuler(new THREE.Euler(rpy[0] || 0, rpy[1] || 0, rpy[2] || 0, 'ZYX'));
  return new THREE.Matrix4().compose(new THREE.Vector3(xyz[0] || 0, xyz[1] || 0, xyz[2] || 0), q, new THREE.Vector3(1, 1, 1));
}

export function setMatrix(obj, m) {
  m.decompose(obj.position, obj.quaternion, obj.scale);
}

// Geometry of a problem Shape ({box}, {cylinder}, {sphere}); cylinders along local z.
export function shapeGeometry(shape) {
  if (shape.box) return new THREE.BoxGeometry(...shape.box.size);
  if (shape.cylinder) {
    const g = new THREE.CylinderGeometry(shape.cylinder.radius, shape.cylinder.radius, shape.cylinder.length, 32);
    return g.rotateX(Math.PI / 2);
  }
  if (shape.sphere) return new THREE.SphereGeometry(shape.sphere.radius, 24, 16);
  throw new Error('shape has no box, cylinder or sphere');
}

export function label(text, cls) {
  const div = document.createElement('div');
  div.className = `label ${cls || ''}`;
  div.textContent = text;
  return new CSS2DObject(div);
}

export class View3D {
  constructor(container, { topDown = false } = {}) {
    this.container = container;
    this.topDown = topDown;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#f4f5f7');
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 500);
    this.camera.up.set(0, 0, 1);
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    this.labels.domElement.className = 'labels';
    container.appendChild(this.labels.domElement);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.screenSpacePanning = true;
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#777788', 2.0));
    const sun = new THREE.DirectionalLight('#ffffff', 1.6);
    sun.position.set(3, -4, 6);
    this.scene.add(sun);
    this.resize();
    window.addEventListener('resize', () => { this.resize(); this.render(); });
    this.controls.addEventListener('change', () => this.render());
  }

  resize() {
    const w = this.container.clientWidth || 800, h = this.container.clientHeight || 600;
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(w, h);
    this.labels.setSize(w, h);
  }

  // Frames the box: from the side and above (3D) or straight down (top-down maps).
  frame(box) {
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const r = Math.max(size.length() / 2, 0.1);
    const dist = r / Math.sin((this.camera.fov * Math.PI) / 360);
    const dir = this.topDown ? new THREE.Vector3(0, -0.001, 1) : new THREE.Vector3(0.55, -1, 0.75);
    this.camera.position.copy(centre).addScaledVector(dir.normalize(), dist * 0.85); // the sphere bound is loose
    this.camera.near = dist / 100;
    this.camera.far = dist * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.labels.render(this.scene, this.camera);
  }
}
