// The particle view of 3D cases: a WebGL point cloud (three.js) with orbit controls, fluid
// coloured by the chosen field and walls in grey; drawn on demand (a new frame, a camera move).

import * as THREE from '../vendor/three/three.module.js';
import { OrbitControls } from '../vendor/three/OrbitControls.js';
import { LUT, index } from './colour.js';

export class View3D {
  constructor(canvas) {
    this.canvas = canvas;
    // preserveDrawingBuffer: screenshots and pixel checks read what was drawn.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    this.renderer.setClearColor(0x10131a);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 1e-3, 1e4);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', () => this.render());
    this.fluid = this.points(3);
    // Walls faint and drawn last without depth writes, so the fluid shows through them.
    this.walls = this.points(2);
    Object.assign(this.walls.material, { transparent: true, opacity: 0.18, depthWrite: false });
    this.walls.renderOrder = 1;
    this.fitted = false;
  }

  points(size) {
    const geometry = new THREE.BufferGeometry();
    const material = new THREE.PointsMaterial({ size, sizeAttenuation: false, vertexColors: true });
    const points = new THREE.Points(geometry, material);
    this.scene.add(points);
    return points;
  }

  static fill(points, frame, colourOf) {
    const { x, y, z } = frame.columns;
    const n = x.length;
    const position = new Float32Array(3 * n);
    const colour = new Float32Array(3 * n);
    for (let i = 0; i < n; i++) {
      position[3 * i] = x[i];
      position[3 * i + 1] = z[i]; // z up
      position[3 * i + 2] = -y[i];
      const [r, g, b] = colourOf(i);
      colour[3 * i] = r / 255;
      colour[3 * i + 1] = g / 255;
      colour[3 * i + 2] = b / 255;
    }
    const geometry = points.geometry;
    geometry.setAttribute('position', new THREE.BufferAttribute(position, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colour, 3));
    geometry.computeBoundingSphere();
  }

  draw(fluid, walls, field, min, max) {
    const values = fluid.columns[field];
    View3D.fill(this.fluid, fluid, (i) => LUT[index(values[i], min, max)]);
    if (walls) View3D.fill(this.walls, walls, () => [156, 163, 175]);
    this.walls.visible = Boolean(walls);
    const n = fluid.header.particles;
    this.fluid.material.size = n > 200000 ? 1.5 : n > 20000 ? 2.5 : 4;
    if (!this.fitted) this.fit(walls || fluid);
    this.render();
    return n;
  }

  fit(frame) {
    const f = Object.fromEntries(frame.header.fields.map((h) => [h.name, h]));
    const centre = new THREE.Vector3((f.x.min + f.x.max) / 2, (f.z.min + f.z.max) / 2, -(f.y.min + f.y.max) / 2);
    const size = Math.max(f.x.max - f.x.min, f.y.max - f.y.min, f.z.max - f.z.min, 1e-9);
    this.camera.position.set(centre.x + 0.9 * size, centre.y + 0.8 * size, centre.z + 1.6 * size);
    this.camera.near = size * 1e-3;
    this.camera.far = size * 100;
    this.controls.target.copy(centre);
    this.controls.update();
    this.fitted = true;
  }

  render() {
    const w = Math.max(1, this.canvas.clientWidth);
    const h = Math.max(1, this.canvas.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.renderer.render(this.scene, this.camera);
  }
}
