// The studio's page: the surface and tiling controls, the live preview (3-D and the uv
// domain), runs with their progress, and the list of runs. Talks to tools/studio/studio_server.
import * as THREE from 'three';
import {OrbitControls} from '/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const state = {surfaceUpload: null, tilingUpload: null, preview: null, job: null, pending: false,
               again: false};
document.body.dataset.previews = '0';

function showError(message) { $('error').textContent = message || ''; }

async function api(path, body, method, headers) {
  const init = body === undefined ? {method: method || 'GET'}
                                  : {method: method || 'POST', body: typeof body === 'string' ? body : JSON.stringify(body)};
  const res = await fetch(path, init);
  const data = await res.json();
  if (!res.ok) throw new Error(data.error || `HTTP ${res.status}`);
  if (headers) headers.seconds = Number(res.headers.get('X-Voussoir-Seconds'));
  return data;
}

// --- the request the controls describe ----------------------------------------------------

function surfaceRequest() {
  if (state.baseMeshUpload) return {base_mesh: state.baseMeshUpload};
  if (state.surfaceUpload) return {upload: state.surfaceUpload};
  const parameters = {};
  for (const input of $('surface-params').querySelectorAll('input'))
    parameters[input.dataset.name] = Number(input.value);
  return {kind: $('surface').value, parameters};
}

function tilingRequest() {
  if (state.tilingUpload) return {upload: state.tilingUpload, repeat: $('repeat').checked};
  return {name: $('tiling').value};
}

function placement() {
  return {scale: Math.pow(10, Number($('scale').value)), rotation: Number($('rotation').value),
          offset: [Number($('offset-u').value), Number($('offset-v').value)]};
}

// --- the 3-D view -----------------------------------------------------------------------

// The drawing buffer is kept so that the browser test can read the view's colours.
const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
$('view3d').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.5));
let meshObject = null, framed = null;  // the bounding sphere the camera was pointed at

function resize() {
  const box = $('view3d').getBoundingClientRect();
  renderer.setSize(box.width, box.height);
  camera.aspect = box.width / Math.max(1, box.height);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);

function polygonGeometry(mesh) {
  const v = mesh.vertices, positions = [], lines = [];
  for (const face of mesh.faces) {
    for (let k = 1; k + 1 < face.length; ++k)
      for (const i of [face[0], face[k], face[k + 1]]) positions.push(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    for (let k = 0; k < face.length; ++k) {
      const a = face[k], b = face[(k + 1) % face.length];
      lines.push(v[3 * a], v[3 * a + 1], v[3 * a + 2], v[3 * b], v[3 * b + 1], v[3 * b + 2]);
    }
  }
  const faces = new THREE.BufferGeometry();
  faces.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  faces.computeVertexNormals();
  const edges = new THREE.BufferGeometry();
  edges.setAttribute('position', new THREE.Float32BufferAttribute(lines, 3));
  return {faces, edges};
}

function replaceObject(object) {
  if (meshObject) scene.remove(meshObject);
  meshObject = object;
  scene.add(meshObject);
}

// The preview in grey (colours are for results), its polygons outlined.
function showMesh(mesh) {
  const {faces, edges} = polygonGeometry(mesh);
  const group = new THREE.Group();
  group.add(new THREE.Mesh(faces, new THREE.MeshStandardMaterial(
      {color: 0xbbbbbb, side: THREE.DoubleSide, flatShading: true})));
  group.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({color: 0x333333})));
  replaceObject(group);
  state.shown = null;
  $('view-mode').textContent = 'preview';
  delete document.body.dataset.shown;
  if (!framed && faces.attributes.position.count > 0) frame(group);
}

function boundingSphere(object) {
  return new THREE.Box3().setFromObject(object).getBoundingSphere(new THREE.Sphere());
}

// Points the camera at the object from above and to the side; remembers what it framed.
function frame(object) {
  const s = boundingSphere(object);
  controls.target.copy(s.center);
  camera.position.set(s.center.x + 1.6 * s.radius, s.center.y - 1.6 * s.radius, s.center.z + 1.4 * s.radius);
  framed = s;
}

// Whether the object lies far from what the camera framed (a run of another surface).
function outOfFrame(object) {
  const s = boundingSphere(object);
  return !framed || s.center.distanceTo(framed.center) > 0.5 * framed.radius ||
         s.radius > 2 * framed.radius || s.radius < 0.5 * framed.radius;
}

// --- a run's shell in the 3-D view, coloured as its report colours it ----------------------

// Each template one InstancedMesh, an instance per element at its transform (row-major).
function shellObject(data) {
  const group = new THREE.Group();
  for (const t of data.templates) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(t.positions, 3));
    g.setAttribute('normal', new THREE.Float32BufferAttribute(t.normals, 3));
    const members = data.elements.filter((e) => e.template === t.id);
    const mesh = new THREE.InstancedMesh(g, new THREE.MeshLambertMaterial(), members.length);
    members.forEach((e, i) => mesh.setMatrixAt(i, new THREE.Matrix4().fromArray(e.transform).transpose()));
    mesh.userData.members = members;
    group.add(mesh);
  }
  return group;
}

function colourRun(by) {
  for (const mesh of state.shown.object.children) {
    mesh.userData.members.forEach((e, i) => mesh.setColorAt(i, new THREE.Color(e[`${by}_colour`])));
    mesh.instanceColor.needsUpdate = true;
  }
  for (const legend of $('view-legend').querySelectorAll('[data-legend]')) legend.hidden = legend.dataset.legend !== by;
  document.body.dataset.colouring = by;
}

async function showRun(id) {
  const data = await api(`/api/runs/${id}/view`);
  const object = shellObject(data);
  replaceObject(object);
  if (outOfFrame(object)) frame(object);
  state.shown = {id, object};
  // The colourings the run has, as its report offers them.
  $('view-mode').innerHTML = `run ${id} by ` + data.colourings.map(([key, label], k) =>
      `<label><input type="radio" name="colouring" value="${key}" ${k ? '' : 'checked'}> ${label}</label>`).join('');
  $('view-mode').insertAdjacentHTML('beforeend', '<div id="view-legend"></div>');
  $('view-legend').innerHTML = data.legends;  // the report's, from the server's own numbers
  for (const input of $('view-mode').querySelectorAll('input'))
    input.addEventListener('change', () => colourRun(input.value));
  colourRun('template');
  document.body.dataset.shown = String(id);
}

function animate() {
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(animate);
}

// --- the uv view: the surface's domain and the placed tiling; drag to move it --------------

const FATE_COLOURS = ['#cc6677', '#cccccc', '#88ccee', '#ddcc77', '#ddcc77'];

function uvTransform(p) {
  const uv = p.surface_uv.uv;
  let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
  for (let i = 0; i < uv.length; i += 2)
    for (const k of [0, 1]) { lo[k] = Math.min(lo[k], uv[i + k]); hi[k] = Math.max(hi[k], uv[i + k]); }
  const size = 1.15 * Math.max(hi[0] - lo[0], hi[1] - lo[1]);
  const cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), w = $('uv').width;
  return {scale: w / size, x: (u) => w / 2 + (u - cx) * w / size, y: (v) => w / 2 - (v - cy) * w / size};
}

function drawUv() {
  const p = state.preview, c = $('uv').getContext('2d');
  c.clearRect(0, 0, $('uv').width, $('uv').height);
  if (!p || !p.surface_uv) return;
  const t = uvTransform(p), uv = p.surface_uv.uv;
  c.fillStyle = '#e8e8e8';
  for (const f of p.surface_uv.faces) {
    c.beginPath();
    f.forEach((i, k) => (k ? c.lineTo : c.moveTo).call(c, t.x(uv[2 * i]), t.y(uv[2 * i + 1])));
    c.fill();
  }
  const v = p.tiling_uv.vertices;
  p.tiling_uv.faces.forEach((f, n) => {
    c.beginPath();
    f.forEach((i, k) => (k ? c.lineTo : c.moveTo).call(c, t.x(v[3 * i]), t.y(v[3 * i + 1])));
    c.closePath();
    c.strokeStyle = FATE_COLOURS[p.tiling_fate[n]] || '#999';
    c.stroke();
  });
}

let drag = null;
$('uv').addEventListener('pointerdown', (e) => {
  if (!state.preview || !state.preview.surface_uv) return;
  drag = {x: e.clientX, y: e.clientY, u: Number($('offset-u').value), v: Number($('offset-v').value),
          scale: uvTransform(state.preview).scale};
  $('uv').setPointerCapture(e.pointerId);
});
$('uv').addEventListener('pointermove', (e) => {
  if (!drag) return;
  $('offset-u').value = drag.u + (e.clientX - drag.x) / drag.scale;
  $('offset-v').value = drag.v - (e.clientY - drag.y) / drag.scale;
  requestPreview();
});
$('uv').addEventListener('pointerup', () => { drag = null; });

// --- the preview: one request at a time, the latest state wins -----------------------------

async function requestPreview() {
  $('scale-value').textContent = placement().scale.toPrecision(3);
  $('rotation-value').textContent = $('rotation').value;
  if (state.pending) { state.again = true; return; }
  state.pending = true;
  try {
    const timing = {};
    const p = await api('/api/preview', {surface: surfaceRequest(), tiling: tilingRequest(), ...placement()},
                        'POST', timing);
    state.preview = p;
    showMesh(p.base_mesh);
    drawUv();
    const d = p.dropped;
    if (p.given_base_mesh) {
      $('preview-stats').textContent = `the base mesh as given: ${p.kept} polygons (remeshing skipped)`;
    } else $('preview-stats').textContent =
        `${p.kept} polygons kept; dropped ${d.outside} outside, ${d.holes} over holes, ` +
        `${d.disconnected + d.pinched} disconnected or pinched; ` +
        `${(100 * p.uncovered_fraction).toFixed(1)}% of the surface uncovered; ` +
        `ARAP σ ${p.distortion.sigma_min.toFixed(3)}..${p.distortion.sigma_max.toFixed(3)}` +
        `${p.distortion.flipped ? `, ${p.distortion.flipped} flipped` : ''} (${(1000 * timing.seconds).toFixed(0)} ms)`;
    document.body.dataset.previews = String(Number(document.body.dataset.previews) + 1);
    document.body.dataset.kept = String(p.kept);
    showError('');
  } catch (e) {
    showError(e.message);
  } finally {
    state.pending = false;
    if (state.again) { state.again = false; requestPreview(); }
  }
}

// --- runs ------------------------------------------------------------------------------

function log(line) {
  $('log').textContent += line + '\n';
  $('log').scrollTop = $('log').scrollHeight;
}

function mergeRequest() {
  return {merge: $('merge').checked, modify_candidates: Number($('modify-candidates').value),
          target_candidates: Number($('target-candidates').value),
          target_templates: Number($('target-templates').value),
          fixed_boundary: $('fixed-boundary').checked, merge_polygons: $('merge-polygons').checked,
          join_shapes: $('join-shapes').checked};
}

async function startRun() {
  $('log').textContent = '';
  try {
    const request = {surface: surfaceRequest(), tiling: tilingRequest(), ...placement(),
                     thickness: Number($('thickness').value), ke: Number($('ke').value),
                     kd: Number($('kd').value), require_stand: $('require-stand').checked,
                     ...mergeRequest()};
    const {id} = await api('/api/runs', request);
    state.job = id;
    $('cancel').disabled = false;
    document.body.dataset.run = String(id);
    log(`run ${id} queued`);
    const events = new EventSource(`/api/runs/${id}/events`);
    events.onmessage = (m) => {
      const e = JSON.parse(m.data);
      log(`${e.stage}: ${e.message}`);
    };
    events.addEventListener('end', (m) => {
      events.close();
      const s = JSON.parse(m.data);
      log(`run ${id} ${s.status}${s.error ? ': ' + s.error : ''}`);
      if (s.summary) log(s.summary);
      $('cancel').disabled = true;
      refreshRuns();
      if (s.status === 'done') showRun(id).catch((e) => showError(e.message));
      document.body.dataset.runStatus = s.status;
    });
    refreshRuns();
  } catch (e) {
    showError(e.message);
  }
}

async function refreshRuns() {
  const runs = await api('/api/runs');
  const head = '<tr><th></th><th>run</th><th>status</th><th>N</th><th>K_S</th><th>N/K_S</th>' +
      '<th>C max</th><th>G max</th><th>O max</th><th>Eq. 3</th><th>distance / planarity (h)</th>' +
      '<th>stands</th><th></th></tr>';
  const rows = runs.map((r) => {
    const link = r.status === 'done'
        ? `<button data-view="${r.id}">view</button> ` +
          `<a href="/runs/${r.id}/report.html" target="_blank">report</a> ` +
          `<a href="/runs/${r.id}/shell.glb">glTF</a> <a href="/runs/${r.id}/run.json">run.json</a> ` +
          `<a href="/runs/${r.id}/fabrication/fabrication_sheet.md">fabrication sheet</a> ` +
          `<a href="/api/runs/${r.id}/zip">zip</a>`
        : '';
    const x = r.row && r.row.result, e = r.row && r.row.equilibrium;
    const cells = x
        ? [x.N, x.K_S, x.N_over_K_S.toFixed(1), x.C_max_deg.toFixed(3), x.G_max.toFixed(4), x.O_max.toFixed(4),
           x.eq3 ? 'met' : 'NOT met',
           x.fidelity ? `${x.fidelity.max_distance_h.toFixed(2)} / ${x.fidelity.worst_planarity_h.toFixed(3)}` : '–',
           e ? (e.stands ? `yes (GSF ${e.geometric_safety_factor.toFixed(2)})` : 'no') : '–']
        : [(r.summary || r.error || '').replace(/</g, '&lt;'), '', '', '', '', '', '', '', ''];
    return `<tr><td><input type="checkbox" data-run="${r.id}" ${r.status === 'done' ? '' : 'disabled'}></td>` +
           `<td>${r.id}</td><td>${r.status}</td>${cells.map((c) => `<td>${c}</td>`).join('')}<td>${link}</td></tr>`;
  });
  $('run-table').innerHTML = head + rows.join('');
}

function compare() {
  const ticked = [...document.querySelectorAll('#run-table input:checked')].map((i) => i.dataset.run);
  const box = $('compare');
  if (box.style.display === 'grid' || ticked.length !== 2) { box.style.display = 'none'; box.innerHTML = ''; return; }
  box.innerHTML = ticked.map((id) => `<iframe src="/runs/${id}/report.html"></iframe>`).join('');
  box.style.display = 'grid';
}

// --- the controls ----------------------------------------------------------------------

async function upload(file, kind) {
  const name = file.name.replace(/[^A-Za-z0-9_.-]/g, '_').replace(/\.(?=.*\.)/g, '_');
  const text = await file.text();
  return (await api(`/api/upload?kind=${kind}&name=${encodeURIComponent(name)}`, text)).upload;
}

function showSurfaceParameters(kinds) {
  const kind = kinds.find((k) => k.name === $('surface').value);
  $('surface-params').innerHTML = Object.entries(kind.parameters).map(([name, value]) =>
      `<label>${name} <input type="number" step="any" data-name="${name}" value="${value}"></label>`).join('');
  for (const input of $('surface-params').querySelectorAll('input'))
    input.addEventListener('change', () => { framed = null; requestPreview(); });
}

async function init() {
  resize();
  animate();
  const options = await api('/api/options');
  $('surface').innerHTML = options.surfaces.map((s) => `<option>${s.name}</option>`).join('');
  $('tiling').innerHTML = options.tilings.map((t) => `<option>${t}</option>`).join('');
  $('tiling').value = '4^4';  // the demo's
  showSurfaceParameters(options.surfaces);
  $('surface').addEventListener('change', () => {
    state.surfaceUpload = null; state.baseMeshUpload = null; framed = null; showSurfaceParameters(options.surfaces); requestPreview();
  });
  $('tiling').addEventListener('change', () => { state.tilingUpload = null; requestPreview(); });
  for (const id of ['scale', 'rotation', 'offset-u', 'offset-v', 'repeat'])
    $(id).addEventListener('input', requestPreview);
  $('surface-file').addEventListener('change', async (e) => {
    try {
      state.surfaceUpload = await upload(e.target.files[0], 'surface');
      state.baseMeshUpload = null; framed = null; requestPreview();
    } catch (err) { showError(err.message); }
  });
  $('base-mesh-file').addEventListener('change', async (e) => {
    try { state.baseMeshUpload = await upload(e.target.files[0], 'base-mesh'); framed = null; requestPreview(); }
    catch (err) { showError(err.message); }
  });
  $('tiling-file').addEventListener('change', async (e) => {
    try { state.tilingUpload = await upload(e.target.files[0], 'tiling'); requestPreview(); }
    catch (err) { showError(err.message); }
  });
  $('run').addEventListener('click', startRun);
  $('cancel').addEventListener('click', () => state.job && api(`/api/runs/${state.job}/cancel`, {}));
  $('compare-button').addEventListener('click', compare);
  $('run-table').addEventListener('click', (e) => {
    if (e.target.dataset.view) showRun(Number(e.target.dataset.view)).catch((err) => showError(err.message));
  });
  await requestPreview();
  refreshRuns();
}

init().catch((e) => showError(e.message));
