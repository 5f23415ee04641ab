// The 3D view: a world grid and world axes (ENU or NED), and one board per device with its body
// axes, turned by q_world_body. Scene coordinates are world coordinates of the chosen frame; only
// the camera's "up" changes between ENU (z up) and NED (z down), so the picture of the same motion
// is the same in both. The board follows its latest quaternion smoothly: every frame it moves
// part of the way there (time constant kFollowTauS), taking the short way round (slerp).

import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const kFollowTauS = 0.02;
const kBoardSpacing = 3.2;
const kAxisColors = [0xff5d5d, 0x5ddf6a, 0x5da8ff];

function textSprite(text, color, size = 0.32) {
  const font = "bold 40px system-ui, sans-serif";
  const canvas = document.createElement("canvas");
  const measure = canvas.getContext("2d");
  measure.font = font;
  canvas.width = Math.max(64, Math.ceil(measure.measureText(text).width) + 16);
  canvas.height = 64;
  const g = canvas.getContext("2d");  // resizing reset the context's state
  g.font = font;
  g.fillStyle = color;
  g.textAlign = "center";
  g.textBaseline = "middle";
  g.fillText(text, canvas.width / 2, 32);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthTest: false, transparent: true }));
  sprite.scale.set((size * canvas.width) / canvas.height, size, 1);
  return sprite;
}

function axes(length, labels, { headLength = 0.18, radius = 0.02 } = {}) {
  const group = new THREE.Group();
  const dirs = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  dirs.forEach((dir, i) => {
    const color = kAxisColors[i];
    const material = new THREE.MeshBasicMaterial({ color });
    const shaft = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, length - headLength, 12), material);
    const head = new THREE.Mesh(new THREE.ConeGeometry(radius * 3.5, headLength, 16), material);
    // Cylinders and cones point along +y; turn them onto the axis.
    const turn = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
    shaft.quaternion.copy(turn);
    head.quaternion.copy(turn);
    shaft.position.copy(dir).multiplyScalar((length - headLength) / 2);
    head.position.copy(dir).multiplyScalar(length - headLength / 2);
    group.add(shaft, head);
    if (labels) {
      const label = textSprite(labels[i], `#${color.toString(16).padStart(6, "0")}`);
      label.position.copy(dir).multiplyScalar(length + 0.25);
      group.add(label);
    }
  });
  return group;
}

function board(name) {
  const group = new THREE.Group();
  const pcb = new THREE.Mesh(new THREE.BoxGeometry(1.8, 1.1, 0.1),
                             new THREE.MeshStandardMaterial({ color: 0x1f7a4d, roughness: 0.6, metalness: 0.1 }));
  const chip = new THREE.Mesh(new THREE.BoxGeometry(0.45, 0.45, 0.08),
                              new THREE.MeshStandardMaterial({ color: 0x15181c, roughness: 0.4 }));
  chip.position.set(0.2, 0, 0.09);
  // A notch at the front edge (+x) so "forward" reads at a glance.
  const nose = new THREE.Mesh(new THREE.BoxGeometry(0.25, 0.4, 0.11),
                              new THREE.MeshStandardMaterial({ color: 0xe0c341, roughness: 0.5 }));
  nose.position.set(0.78, 0, 0.01);
  // The model is drawn as the device looks in FLU (chip up). In NED the body frame is FRD, turned
  // by π about x from FLU, so the model turns back by π: the same device looks the same in both.
  const model = new THREE.Group();
  model.add(pcb, chip, nose);
  group.add(model, axes(1.35, ["x", "y", "z"], { radius: 0.018 }));
  const label = textSprite(name, "#d8dee6", 0.22);
  label.position.set(0, 0, 1.0);
  const holder = new THREE.Group();  // label stays upright-ish: not turned with the board
  holder.add(group, label);
  return { holder, body: group, model, label, target: new THREE.Quaternion(), hasTarget: false };
}

export class OrientationView {
  constructor(canvas) {
    this.canvas = canvas;
    // preserveDrawingBuffer: the picture can be read back (screenshots, the test's blank check).
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x0f1318);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303840, 2.0));
    this.sun = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.sun);

    const grid = new THREE.GridHelper(12, 24, 0x3a4450, 0x252c35);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the world's horizontal plane is x-y
    this.scene.add(grid);
    this.worldAxes = null;
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
    this.boards = new Map();
    this.frame = "ENU";
    this.setFrame("ENU");
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  setFrame(frame) {
    this.frame = frame;
    if (this.worldAxes) this.scene.remove(this.worldAxes);
    this.worldAxes = axes(2.2, frame === "NED" ? ["N", "E", "D"] : ["E", "N", "U"], { radius: 0.012 });
    this.scene.add(this.worldAxes);
    this.sun.position.set(3, -4, frame === "NED" ? -8 : 8);  // from above either way
    for (const b of this.boards.values()) b.model.rotation.x = frame === "NED" ? Math.PI : 0;
    this.resetCamera();
  }

  resetCamera() {
    const up = this.frame === "NED" ? -1 : 1;
    this.camera.up.set(0, 0, up);
    // From behind-left and above the boards, as a person at a desk looks at them.
    this.camera.position.set(-4.5, -5.5, 3.8 * up);
    // OrbitControls takes "up" from the camera when made, so a frame change needs new controls.
    if (this.controls) this.controls.dispose();
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    this.controls.target.set(0, 0, 0);
    this.controls.update();
  }

  /// The devices shown, in order; boards are laid out along the world's x axis.
  setDevices(paths) {
    for (const [path, b] of this.boards) {
      if (!paths.includes(path)) {
        this.scene.remove(b.holder);
        this.boards.delete(path);
      }
    }
    paths.forEach((path, i) => {
      if (!this.boards.has(path)) {
        const b = board(path);
        this.boards.set(path, b);
        this.scene.add(b.holder);
      }
      const b = this.boards.get(path);
      b.model.rotation.x = this.frame === "NED" ? Math.PI : 0;
      b.holder.position.set((i - (paths.length - 1) / 2) * kBoardSpacing, 0, 0);
      b.label.position.set(0, 0, this.frame === "NED" ? -1.0 : 1.0);
    });
  }

  /// [w, x, y, z] of q_world_body in the current frame.
  setTarget(path, qWxyz) {
    const b = this.boards.get(path);
    if (!b) return;
    b.target.set(qWxyz[1], qWxyz[2], qWxyz[3], qWxyz[0]).normalize();
    if (!b.hasTarget) b.body.quaternion.copy(b.target);  // first sample: jump there
    b.hasTarget = true;
  }

  render(dtS) {
    const alpha = 1 - Math.exp(-Math.max(dtS, 0) / kFollowTauS);
    for (const b of this.boards.values())
      if (b.hasTarget) b.body.quaternion.slerp(b.target, alpha);  // three's slerp takes the short arc
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  resize() {
    const w = this.canvas.clientWidth || 1;
    const h = this.canvas.clientHeight || 1;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }
}
