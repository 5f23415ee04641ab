// Euler angles of a quaternion in the sequence the user picks: the six Tait-Bryan axis orders,
// intrinsic or extrinsic, with imud's definitions (README, "Euler angles"): intrinsic ABC is
// R = R_A(a1) R_B(a2) R_C(a3); extrinsic ABC is R = R_C(a3) R_B(a2) R_A(a1).
// three.js's Euler order "ABC" is the matrix R_A R_B R_C, i.e. intrinsic ABC; extrinsic ABC is then
// three's order "CBA". Either way the angle about each axis is the one three.js reports for it.

import { Euler, Quaternion } from "three";

const kOrders = ["ZYX", "XYZ", "YXZ", "YZX", "ZXY", "XZY"];
export const kSequences = [
  ...kOrders.map((o) => ({ id: `intrinsic ${o}`, order: o, frame: "intrinsic" })),
  ...kOrders.map((o) => ({ id: `extrinsic ${o}`, order: o, frame: "extrinsic" })),
];

const kDeg = 180 / Math.PI;
const euler = new Euler();
const quat = new Quaternion();

/// [w, x, y, z] → { axes: "ZYX", deg: [a1, a2, a3] }.
export function eulerDeg(sequenceId, qWxyz) {
  const seq = kSequences.find((s) => s.id === sequenceId) ?? kSequences[0];
  const threeOrder = seq.frame === "intrinsic" ? seq.order : [...seq.order].reverse().join("");
  quat.set(qWxyz[1], qWxyz[2], qWxyz[3], qWxyz[0]).normalize();
  euler.setFromQuaternion(quat, threeOrder);
  const byAxis = { X: euler.x, Y: euler.y, Z: euler.z };
  return { axes: seq.order, deg: [...seq.order].map((a) => byAxis[a] * kDeg) };
}
