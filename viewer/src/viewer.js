// graspq's browser viewer: shows the glTF scene that graspq embeds in the page (base64 in the JSON
// data block), one glTF scene per grasp, with orbit/pan/zoom, a grasp selector and a panel of the
// grasp's numbers. Every text taken from the data goes through textContent (never innerHTML), so names
// from input files are shown, never run. The page reports what it drew in #graspq-stats (data-*).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const errors = [];
function reportError(message) {
  errors.push(String(message));
  const box = document.getElementById('graspq-errors');
  box.textContent = errors.join('\n');
  document.getElementById('graspq-stats').dataset.errors = String(errors.length);
}
window.addEventListener('error', (e) => reportError(e.message));
window.addEventListener('unhandledrejection', (e) => reportError(e.reason));

function el(tag, text, attrs) {
  const e = document.createElement(tag);
  if (text !== undefined && text !== null) e.textContent = String(text);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  return e;
}

function formatValue(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
  if (Array.isArray(v) && v.every((x) => typeof x === 'number')) return '[' + v.map(formatValue).join(', ') + ']';
  if (v === null) return 'null';
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

/// A two-column table of an object's scalar entries; nested objects become nested details.
function objectTable(obj) {
  const wrap = document.createElement('div');
  const table = el('table');
  for (const [k, v] of Object.entries(obj)) {
    if (v && typeof v === 'object' && !Array.isArray(v)) {
      const d = el('details');
      d.appendChild(el('summary', k));
      d.appendChild(objectTable(v));
      wrap.appendChild(d);
      continue;
    }
    const tr = el('tr');
    tr.appendChild(el('th', k));
    tr.appendChild(el('td', formatValue(v)));
    table.appendChild(tr);
  }
  wrap.prepend(table);
  return wrap;
}

function kindOf(o) { return (o.userData && o.userData.graspq_kind) || ''; }

function colourOf(mesh) {
  const c = mesh.material && mesh.material.color;
  return c ? '#' + c.getHexString(THREE.SRGBColorSpace) : '#888';
}

function main() {
  const data = JSON.parse(document.getElementById('graspq-data').textContent);
  document.getElementById('graspq-title').textContent = data.title || 'graspq';
  document.getElementById('graspq-source').textContent = data.source ? 'from ' + data.source : '';

  const viewport = document.getElementById('graspq-viewport');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const size = () => [viewport.clientWidth || window.innerWidth, viewport.clientHeight || window.innerHeight];
  renderer.setSize(...size());
  viewport.appendChild(renderer.domElement);
  const camera = new THREE.PerspectiveCamera(35, size()[0] / Math.max(size()[1], 1), 0.001, 100);
  const controls = new OrbitControls(camera, renderer.domElement);  // orbit: left, pan: right, zoom: wheel
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xffffff);
  world.add(new THREE.HemisphereLight(0xffffff, 0x777777, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  world.add(sun);
  const render = () => {
    sun.position.copy(camera.position);
    renderer.render(world, camera);
  };
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    const [w, h] = size();
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    renderer.setSize(w, h);
    render();
  });

  const bytes = Uint8Array.from(atob(data.glb), (c) => c.charCodeAt(0));
  new GLTFLoader().parse(bytes.buffer, '', (gltf) => {
    const scenes = gltf.scenes;
    const conventions = (gltf.parser.json.asset && gltf.parser.json.asset.extras) || {};
    let current = null;
    const show = (index) => {
      if (current) world.remove(current);
      current = scenes[index];
      world.add(current);
      current.updateMatrixWorld(true);
      const counts = { meshes: 0, contacts: 0, cones: 0, normals: 0, links: 0, link_meshes: 0, objects: 0 };
      const contacts = [];
      const links = [];
      current.traverse((o) => {
        if (o.isMesh || o.isLineSegments || o.isLine) counts.meshes += 1;
        const k = kindOf(o);
        if (k === 'contact') { counts.contacts += 1; contacts.push(o); }
        if (k === 'cone') counts.cones += 1;
        if (k === 'normal') counts.normals += 1;
        if (k === 'object') counts.objects += 1;
        if (k === 'link') {
          counts.links += 1;
          links.push(o.userData.link);
          o.traverse((m) => { if (m.isMesh) counts.link_meshes += 1; });
        }
      });
      // Frame the object and hand (contacts and cones included).
      const box = new THREE.Box3();  // the table is large: frame everything but obstacles
      current.traverse((o) => { if ((o.isMesh || o.isLineSegments) && kindOf(o) !== 'obstacle') box.expandByObject(o); });
      if (box.isEmpty()) box.setFromObject(current);
      const centre = box.getCenter(new THREE.Vector3());
      const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-3);
      const dist = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
      camera.position.copy(centre).add(new THREE.Vector3(0.9, 0.55, 1.0).normalize().multiplyScalar(dist * 1.05));
      camera.near = dist / 100;
      camera.far = dist * 10;
      camera.updateProjectionMatrix();
      controls.target.copy(centre);
      controls.update();
      render();
      fillPanel(index, scenes[index].userData || {}, conventions, contacts, links);
      const stats = document.getElementById('graspq-stats');
      for (const [k, v] of Object.entries(counts)) stats.dataset[k] = String(v);
      stats.dataset.grasp = String(index);
      stats.dataset.grasps = String(scenes.length);
      stats.dataset.errors = String(errors.length);
      stats.textContent = `grasp ${index + 1}/${scenes.length}: ${counts.meshes} meshes, ${counts.contacts} contacts, ` +
        `${counts.cones} cones, ${counts.links} links`;
      stats.dataset.ready = '1';
    };
    const selector = document.getElementById('graspq-selector');
    if (scenes.length > 1) {
      const select = el('select', null, { id: 'graspq-grasp' });
      scenes.forEach((s, i) => select.appendChild(el('option', (s.userData && s.userData.label) || `grasp ${i}`, { value: String(i) })));
      select.addEventListener('change', () => show(Number(select.value)));
      selector.appendChild(el('label', 'grasp: ', { for: 'graspq-grasp' }));
      selector.appendChild(select);
    }
    const first = Math.min(Math.max(Number(data.initial_grasp || 0), 0), scenes.length - 1);
    if (scenes.length > 1) document.getElementById('graspq-grasp').value = String(first);
    show(first);
  }, (err) => reportError('could not read the embedded glTF: ' + (err && err.message ? err.message : err)));
}

function fillPanel(index, numbers, conventions, contacts, links) {
  const details = document.getElementById('graspq-details');
  details.replaceChildren();
  details.appendChild(el('h2', 'measures'));
  const top = {};
  for (const [k, v] of Object.entries(numbers)) if (k !== 'conventions') top[k] = v;
  details.appendChild(objectTable(top));
  details.appendChild(el('h2', `contacts (${contacts.length})`));
  const table = el('table', null, { id: 'graspq-contacts' });
  const head = el('tr');
  for (const h of ['', '#', 'finger', 'link', 'actuator', 'f_max [N]', 'μ']) head.appendChild(el('th', h));
  table.appendChild(head);
  for (const c of contacts) {
    const u = c.userData;
    const tr = el('tr');
    const sw = el('td');
    sw.appendChild(el('span', null, { class: 'swatch', style: `background:${colourOf(c)}` }));
    tr.appendChild(sw);
    for (const v of [u.index, u.finger, u.link, u.actuator, u.max_force_N, u.friction]) tr.appendChild(el('td', formatValue(v)));
    table.appendChild(tr);
  }
  details.appendChild(table);
  if (links.length) {
    const d = el('details');
    d.appendChild(el('summary', `hand links (${links.length})`));
    const ul = el('ul', null, { id: 'graspq-links' });
    for (const l of links) ul.appendChild(el('li', l));
    d.appendChild(ul);
    details.appendChild(d);
  }
  const conv = el('details');
  conv.appendChild(el('summary', 'conventions'));
  if (numbers.conventions) conv.appendChild(objectTable(numbers.conventions));
  conv.appendChild(objectTable(conventions));
  details.appendChild(conv);
}

try {
  main();
} catch (e) {
  reportError(e && e.message ? e.message : e);
}
