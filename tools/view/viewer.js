// The viewer of the page `pagc view` writes (docs/VIEWER.md): 2D panels (panorama, depth preview,
// layout overlay), a three.js scene with the point cloud and the room mesh (orbit, zoom, toggles),
// and #status, which says when the first frame is drawn (the page test reads it).
//
// Scene data (#pagc-data, format "pagc-view/1") is in the camera frame of docs/spec/GEOMETRY.md §1.2:
// x right, y DOWN, z forward, metres. Everything is put in one group turned 180° about x, a
// rotation (no mirror), so the display has three.js's y up and the ceiling on top.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('pagc-data').textContent);
const status = document.getElementById('status');

function decodeBase64(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

function fmt(v, unit = '', digits = 3) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) + unit : '—';
}

function element(tag, props = {}, text = '') {
  const e = document.createElement(tag);
  Object.assign(e, props);
  if (text) e.textContent = text;
  return e;
}

// --- 2D panels ---------------------------------------------------------------------------------

function buildPanels() {
  const box = document.getElementById('panels');
  for (const p of data.panels) {
    const fig = element('figure', { id: 'panel-' + p.id });
    if (p.src) {
      fig.appendChild(element('img', { src: p.src, alt: p.title }));
    }
    fig.appendChild(element('figcaption', {}, p.src ? p.title : p.title + ': ' + p.missing));
    box.appendChild(fig);
  }
}

function buildInfo() {
  const info = document.getElementById('info');
  const s = data.summary;
  const rows = [
    ['image', data.image.path + (data.image.found ? '' : ' (not found)')],
    ['model', s.model],
    ['camera height h_c', fmt(s.camera_height_m, ' m') + (s.camera_height_source ? ' (' + s.camera_height_source + ')' : '')],
    ['ceiling distance h_u', fmt(s.ceiling_distance_m, ' m') + (s.ceiling_source ? ' (' + s.ceiling_source + ')' : '')],
    ['layout', data.layout_decoder ? (s.layout_valid ? 'valid, ' + s.layout_corners + ' corners' : 'not valid') : 'no layout decoder'],
    ['points', data.points.count + ' (' + (data.points.stride === 1 ? 'every pixel' : 'every ' + data.points.stride + '-th pixel in x and y') + ' of the ' +
      data.points.grid[0] + '×' + data.points.grid[1] + ' depth, coloured by the ' + data.points.color_source + ')'],
    ['device', s.device],
  ];
  const table = element('table');
  for (const [k, v] of rows) {
    const tr = element('tr');
    tr.appendChild(element('td', {}, k));
    tr.appendChild(element('td', {}, v === undefined || v === null ? '—' : String(v)));
    table.appendChild(tr);
  }
  info.appendChild(table);
  for (const n of data.notes) info.appendChild(element('p', { className: 'note warn' }, n));
}

// --- 3D scene ----------------------------------------------------------------------------------

// sRGB bytes → linear floats: three.js treats vertex colours as linear and encodes the output to
// sRGB, so the panorama's colours come out unchanged.
function linearColors(bytes) {
  const table = new Float32Array(256);
  const c = new THREE.Color();
  for (let i = 0; i < 256; ++i) table[i] = c.setRGB(i / 255, i / 255, i / 255, THREE.SRGBColorSpace).r;
  const out = new Float32Array(bytes.length);
  for (let i = 0; i < bytes.length; ++i) out[i] = table[bytes[i]];
  return out;
}

function makePoints() {
  const positions = new Float32Array(decodeBase64(data.points.positions).buffer);
  const colors = linearColors(decodeBase64(data.points.colors));
  if (positions.length !== 3 * data.points.count || colors.length !== 3 * data.points.count)
    throw new Error('point data does not match its count ' + data.points.count);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  g.computeBoundingSphere();
  const m = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: true });
  let sumRange = 0;
  for (let i = 0; i < positions.length; i += 3)
    sumRange += Math.hypot(positions[i], positions[i + 1], positions[i + 2]);
  return { object: new THREE.Points(g, m), meanRange: data.points.count ? sumRange / data.points.count : 0 };
}

// Floor (y = +h_c) and ceiling (y = −h_u) polygons, triangulated by three's ShapeUtils (the plan
// may be non-convex), and one quad per wall; the edges drawn as lines on top.
function makeRoom(room) {
  const plan = room.floor_plan_m.map(([x, z]) => new THREE.Vector2(x, z));
  const n = plan.length;
  const yf = room.floor_y_m, yc = room.ceiling_y_m;
  const triangles = THREE.ShapeUtils.triangulateShape(plan, []);
  const pos = [];
  const push = (x, y, z) => pos.push(x, y, z);
  for (const y of [yf, yc])
    for (const [a, b, c] of triangles)
      for (const k of [a, b, c]) push(plan[k].x, y, plan[k].y);
  for (let i = 0; i < n; ++i) {
    const p = plan[i], q = plan[(i + 1) % n];
    push(p.x, yf, p.y); push(q.x, yf, q.y); push(q.x, yc, q.y);
    push(p.x, yf, p.y); push(q.x, yc, q.y); push(p.x, yc, p.y);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  const surfaces = new THREE.Mesh(g, new THREE.MeshBasicMaterial({
    color: 0x4da3ff, transparent: true, opacity: 0.14, side: THREE.DoubleSide, depthWrite: false }));
  const edges = [];
  for (let i = 0; i < n; ++i) {
    const p = plan[i], q = plan[(i + 1) % n];
    edges.push(p.x, yf, p.y, q.x, yf, q.y, p.x, yc, p.y, q.x, yc, q.y, p.x, yf, p.y, p.x, yc, p.y);
  }
  const eg = new THREE.BufferGeometry();
  eg.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
  const lines = new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ color: 0xffcc33 }));
  const group = new THREE.Group();
  group.add(surfaces, lines);
  group.userData = { walls: n, triangles: triangles.length };
  return group;
}

function countDrawnPixels(gl, width, height, clear) {
  const px = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let drawn = 0;
  for (let i = 0; i < px.length; i += 4)
    if (px[i] !== clear[0] || px[i + 1] !== clear[1] || px[i + 2] !== clear[2]) ++drawn;
  return drawn;
}

function buildScene() {
  const box = document.getElementById('canvas-box');
  // preserveDrawingBuffer: the pixel count below and screenshots read the finished frame.
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(box.clientWidth, box.clientHeight);
  const clear = [13, 15, 18];
  renderer.setClearColor(new THREE.Color().setRGB(clear[0] / 255, clear[1] / 255, clear[2] / 255, THREE.SRGBColorSpace));
  box.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  const frame = new THREE.Group();  // camera frame (y down) → display (y up)
  frame.rotation.x = Math.PI;
  scene.add(frame);

  const points = makePoints();
  frame.add(points.object);
  let room = null;
  const roomNote = document.getElementById('room-note');
  if (data.room) {
    room = makeRoom(data.room);
    frame.add(room);
    roomNote.textContent = 'Room mesh: floor at y = +' + fmt(data.room.floor_y_m, ' m') + ' (h_c), ceiling at y = ' +
      fmt(data.room.ceiling_y_m, ' m') + ' (−h_u), ' + room.userData.walls + ' walls from the decoded corners.';
  } else {
    roomNote.textContent = 'No room mesh: ' + data.room_missing;
    roomNote.classList.add('warn');
    document.getElementById('show-room').disabled = true;
    document.getElementById('show-room').checked = false;
    document.getElementById('room-label').classList.add('disabled');
  }
  const axes = new THREE.AxesHelper(1.0);
  frame.add(axes);
  let grid = null;
  const floorY = data.room ? data.room.floor_y_m : data.summary.camera_height_m;
  if (typeof floorY === 'number' && Number.isFinite(floorY)) {
    grid = new THREE.GridHelper(10, 20, 0x555555, 0x333333);
    grid.position.y = -floorY;  // in display coordinates (outside the flipped group)
    scene.add(grid);
  } else {
    document.getElementById('show-floor-grid').disabled = true;
    document.getElementById('show-floor-grid').checked = false;
  }

  const sphere = points.object.geometry.boundingSphere;
  const radius = Math.max(1.0, Math.min(sphere ? sphere.radius : 5, 30));
  const camera = new THREE.PerspectiveCamera(60, box.clientWidth / box.clientHeight, 0.01, 1000);
  camera.position.set(0.9 * radius, 1.1 * radius, 1.6 * radius);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 0);
  controls.enableDamping = true;
  controls.update();

  const toggle = (id, obj) => {
    const box = document.getElementById(id);
    if (obj) obj.visible = box.checked;
    box.addEventListener('change', () => { if (obj) obj.visible = box.checked; });
  };
  toggle('show-points', points.object);
  toggle('show-room', room);
  toggle('show-axes', axes);
  toggle('show-floor-grid', grid);

  window.addEventListener('resize', () => {
    renderer.setSize(box.clientWidth, box.clientHeight);
    camera.aspect = box.clientWidth / box.clientHeight;
    camera.updateProjectionMatrix();
  });

  // Render on demand (orbit, zoom, damping, toggles, resize), not in a loop: an idle page costs
  // nothing, and headless Chromium's virtual time is not spent drawing identical frames.
  let frames = 0, pending = false;
  const frameOnce = () => {
    pending = false;
    controls.update();  // while damping settles this emits 'change', which asks for another frame
    renderer.render(scene, camera);
    if (++frames === 1) reportRendered(renderer, clear, points, room);
  };
  const requestFrame = () => {
    if (!pending) {
      pending = true;
      requestAnimationFrame(frameOnce);
    }
  };
  controls.addEventListener('change', requestFrame);
  for (const id of ['show-points', 'show-room', 'show-axes', 'show-floor-grid'])
    document.getElementById(id).addEventListener('change', requestFrame);
  window.addEventListener('resize', requestFrame);
  requestFrame();
}

function reportRendered(renderer, clear, points, room) {
  const canvas = renderer.domElement;
  const drawn = countDrawnPixels(renderer.getContext(), canvas.width, canvas.height, clear);
  const r = canvas.getBoundingClientRect();
  Object.assign(status.dataset, {
    points: String(data.points.count),
    meanRange: points.meanRange.toPrecision(9),
    roomWalls: room ? String(room.userData.walls) : '0',
    drawnPixels: String(drawn),
    canvas: [r.left, r.top, r.width, r.height].map(Math.round).join(','),
  });
  if (!window.pagcProblems.errors.length) {
    status.dataset.state = 'rendered';
    status.textContent = 'rendered: ' + data.points.count + ' points, ' +
      (room ? 'room mesh with ' + room.userData.walls + ' walls' : 'no room mesh') + ', ' + drawn + ' pixels drawn';
  }
  window.pagcShowProblems();
}

try {
  buildPanels();
  buildInfo();
  buildScene();
} catch (e) {
  window.pagcFail(e && e.message ? e.message : String(e));
}
