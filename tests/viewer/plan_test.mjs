// The viewer's plan clock (tools/viewer/src/plan.js): step spans, interpolation, labels.
import assert from 'node:assert/strict';
import test from 'node:test';
import { stepTimes, sample, actionLabel } from '../../tools/viewer/src/plan.js';

const traj = (times, vel) => ({
  joint_names: ['a'],
  waypoints: times.map((t, i) => ({ time: t, positions: [i], ...(vel ? { velocities: [vel[i]] } : {}) })),
});

test('steps without start/end run back to back, each as long as its longest trajectory', () => {
  const plan = { steps: [{ motions: [{ trajectory: traj([0, 2]) }, { trajectory: traj([0, 3]) }] }, { motions: [{ trajectory: traj([0, 1]) }] }] };
  assert.deepEqual(stepTimes(plan), [{ start: 0, end: 3 }, { start: 3, end: 4 }]);
});

test('explicit start/end times are used as given', () => {
  const plan = { steps: [{ start_time: 0, end_time: 5 }, { start_time: 2, end_time: 6 }] };
  assert.deepEqual(stepTimes(plan), [{ start: 0, end: 5 }, { start: 2, end: 6 }]);
});

test('linear between waypoints, clamped outside', () => {
  const t = traj([1, 3]);
  assert.deepEqual(sample(t, 0), [0]);
  assert.deepEqual(sample(t, 2), [0.5]);
  assert.deepEqual(sample(t, 9), [1]);
});

test('cubic Hermite when every waypoint has velocities', () => {
  const t = traj([0, 1], [0, 0]);
  assert.ok(Math.abs(sample(t, 0.5)[0] - 0.5) < 1e-12);
  assert.ok(Math.abs(sample(t, 0.25)[0] - 0.15625) < 1e-12); // 3s^2 - 2s^3
});

test('action labels name object, robots and place', () => {
  assert.equal(actionLabel({ object: 'M3', pick_robot: 'R1', place_robot: 'R1', region: 'floor_rack' }), 'M3 R1->R1 (floor_rack)');
  assert.equal(actionLabel({ object: 'M1', pick_robot: 'R1', place_robot: 'R2', region: 'hole', handover_point: 'H1' }), 'M1 R1->R2 (H1, hole)');
});
