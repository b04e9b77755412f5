// signcast browser viewer: loads an avatar glb with three.js, streams a SiGML animation over
// the service's WebSocket session endpoint (JSON messages), and plays it locally with
// play / pause / speed / seek / loop and gloss captions. No build step: plain ES modules.
//
// Query parameters: ?server=http://host:port (HTTP base, default: this page's origin),
// ?ws=ws://host:port/v1/stream (default: derived from the HTTP base).
import * as THREE from 'three';
import { GLTFLoader } from './vendor/three/examples/jsm/loaders/GLTFLoader.js';

const params = new URLSearchParams(location.search);
const httpBase = (params.get('server') || location.origin).replace(/\/$/, '');
const wsUrl = params.get('ws') || httpBase.replace(/^http/, 'ws') + '/v1/stream';

const $ = (id) => document.getElementById(id);
const ui = {
  avatar: $('avatar'), file: $('file'), sigml: $('sigml'), play: $('play'), pause: $('pause'),
  speed: $('speed'), loop: $('loop'), seek: $('seek'), time: $('time'), status: $('status'),
  caption: $('caption'), canvas: $('view'),
};

// State the page exposes for tests and debugging (window.signcastViewer.state).
const state = {
  avatarLoaded: false, avatar: null, connected: false, ended: false, error: null, warnings: [],
  framesReceived: 0, framesShown: 0, playing: false, time: 0, duration: 0, caption: '',
  signEvents: [], boundBones: 0, boundMorphs: 0,
};

// ---- rendering -------------------------------------------------------------------------
const renderer = new THREE.WebGLRenderer({ canvas: ui.canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x3a4150);
const camera = new THREE.PerspectiveCamera(30, 1, 0.05, 50);
scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(1, 2, 3);
scene.add(sun);

let model = null;       // the loaded glTF scene
let boneNodes = [];     // header bone index → THREE.Object3D
let morphSlots = [];    // header morph index → [[mesh, influence index], ...]

function resize() {
  const w = ui.canvas.clientWidth, h = ui.canvas.clientHeight;
  if (ui.canvas.width !== w || ui.canvas.height !== h) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
}

function frameAvatar(root) {
  const box = new THREE.Box3().setFromObject(root);
  const size = box.getSize(new THREE.Vector3());
  const center = box.getCenter(new THREE.Vector3());
  // Signing space: head to hips, seen from the front (+Z).
  const target = new THREE.Vector3(center.x, box.max.y - size.y * 0.3, center.z);
  const dist = (size.y * 0.75) / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.position.set(target.x, target.y, target.z + Math.max(dist, 0.5));
  camera.near = 0.01; camera.far = dist * 10 + 10;
  camera.lookAt(target);
  camera.updateProjectionMatrix();
}

async function loadAvatar(name) {
  state.avatarLoaded = false;
  setStatus(`loading avatar ${name}…`);
  const gltf = await new GLTFLoader().loadAsync(`${httpBase}/v1/avatars/${encodeURIComponent(name)}.glb`);
  if (model) scene.remove(model);
  model = gltf.scene;
  model.traverse((o) => { if (o.isMesh) o.frustumCulled = false; });
  scene.add(model);
  frameAvatar(model);
  state.avatar = name;
  state.avatarLoaded = true;
  if (header) bind(header);
  setStatus(`avatar ${name} loaded`);
}

// ---- stream decoding -------------------------------------------------------------------
// "smallest-three-16" (see signcast.proto): three 16-bit components and a 2-bit index of the
// dropped largest one. Values stay below 2^50, so plain JS numbers hold them exactly.
const INV_SQRT2 = Math.SQRT1_2;
function decodeRotation(packed, out, at) {
  const lo = packed % 4294967296, hi = Math.floor(packed / 4294967296);
  const raw = [lo & 0xffff, lo >>> 16, hi & 0xffff];
  const largest = (hi >>> 16) & 3;
  let k = 0, sum = 0;
  for (let i = 0; i < 4; i++) {
    if (i === largest) continue;
    const v = (raw[k++] / 65534 * 2 - 1) * INV_SQRT2;
    out[at + i] = v; sum += v * v;
  }
  out[at + largest] = Math.sqrt(Math.max(0, 1 - sum));
}

let header = null, clip = null, clipOffset = 0;
let rot = null, weights = null;   // current full pose while decoding
let frames = [];                  // { t, rot: Float32Array, w: Float32Array }
let spans = [];                   // { gloss, start, end } on the timeline
let fps = 25;

function bind(h) {
  boneNodes = h.bones.map((n) => (model ? model.getObjectByName(n) : null) || null);
  morphSlots = h.morphs.map(() => []);
  if (model) {
    model.traverse((o) => {
      if (!o.isMesh || !o.morphTargetDictionary) return;
      h.morphs.forEach((m, i) => {
        const idx = o.morphTargetDictionary[m];
        if (idx !== undefined) morphSlots[i].push([o, idx]);
      });
    });
  }
  state.boundBones = boneNodes.filter(Boolean).length;
  state.boundMorphs = morphSlots.filter((s) => s.length).length;
}

function onEvent(ev) {
  if (ev.header) {
    header = ev.header; fps = header.fps || 25;
    rot = new Float32Array(header.bones.length * 4);
    for (let i = 0; i < header.bones.length; i++) rot[i * 4 + 3] = 1;
    weights = new Float32Array((header.morphs || []).length);
    header.morphs = header.morphs || [];
    bind(header);
  } else if (ev.clip_start) {
    if (clip) clipOffset += clip.duration || 0;
    clip = ev.clip_start;
    for (const s of clip.signs || []) spans.push({ gloss: s.gloss, start: clipOffset + (s.start || 0), end: clipOffset + (s.end || 0) });
    state.duration = clipOffset + (clip.duration || 0);
    ui.seek.max = String(state.duration);
    // Performed in part (e.g. a nonmanual this avatar lacks): say so rather than stay silent.
    state.warnings.push(...(clip.warnings || []));
    if (state.warnings.length) setStatus(`performed in part: ${state.warnings.join('; ')}`);
  } else if (ev.frames) {
    for (const f of ev.frames.frames || []) {
      const rots = f.rotations || [], ws = f.morph_weights || [];
      if (f.key) {
        rots.forEach((r, i) => decodeRotation(r, rot, i * 4));
        ws.forEach((w, i) => { weights[i] = w; });
      } else {
        (clip.moving_bones || []).forEach((b, i) => decodeRotation(rots[i], rot, b * 4));
        (clip.moving_morphs || []).forEach((m, i) => { weights[m] = ws[i]; });
      }
      frames.push({ t: clipOffset + (f.time || 0), rot: rot.slice(), w: weights.slice() });
      state.framesReceived++;
    }
    if (!state.playing && state.framesShown === 0 && autoplay) setPlaying(true);
  } else if (ev.sign) {
    state.signEvents.push({ kind: ev.sign.kind || 0, gloss: ev.sign.gloss, time: clipOffset + (ev.sign.time || 0) });
  } else if (ev.end) {
    state.ended = true;
    const partly = state.warnings.length ? `; performed in part: ${state.warnings.join('; ')}` : '';
    setStatus(`stream complete: ${state.framesReceived} frames, ${spans.length} signs${partly}`);
  } else if (ev.error) {
    state.error = ev.error;
    setStatus(`server error ${ev.error.code}: ${ev.error.message}`);
  }
}

// ---- playback --------------------------------------------------------------------------
let socket = null, autoplay = false;

function start() {
  if (socket) socket.close();
  header = null; clip = null; clipOffset = 0; frames = []; spans = [];
  Object.assign(state, { connected: false, ended: false, error: null, framesReceived: 0, framesShown: 0, time: 0, duration: 0, signEvents: [], caption: '', warnings: [] });
  autoplay = true;
  setPlaying(false);
  socket = new WebSocket(wsUrl);
  socket.onopen = () => {
    state.connected = true;
    setStatus('connected; synthesizing…');
    // Burst mode: the whole clip arrives as fast as it is made; the page keeps every frame,
    // so pause, speed, seek and loop are local and instant.
    socket.send(JSON.stringify({ start: {
      avatar: ui.avatar.value, sigml: ui.sigml.value, close_when_idle: true,
      options: { mode: 1, fps: 25, batch: 25 },
    } }));
  };
  socket.onmessage = (m) => { try { onEvent(JSON.parse(m.data)); } catch (e) { setStatus(`bad message: ${e}`); } };
  socket.onerror = () => setStatus(`WebSocket error (${wsUrl})`);
  socket.onclose = () => { state.connected = false; };
}

function setPlaying(on) {
  state.playing = on;
  ui.pause.disabled = !on && frames.length === 0;
  ui.pause.textContent = on ? 'Pause' : 'Resume';
}

function frameAt(t) {
  if (!frames.length) return null;
  const i = Math.min(frames.length - 1, Math.max(0, Math.floor(t * fps + 1e-6)));
  return frames[i];
}

function applyFrame(f) {
  for (let i = 0; i < boneNodes.length; i++) {
    const n = boneNodes[i];
    if (n) n.quaternion.set(f.rot[i * 4], f.rot[i * 4 + 1], f.rot[i * 4 + 2], f.rot[i * 4 + 3]);
  }
  for (let i = 0; i < morphSlots.length; i++) {
    for (const [mesh, idx] of morphSlots[i]) mesh.morphTargetInfluences[idx] = f.w[i];
  }
}

let last = performance.now();
function tick(now) {
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  if (state.playing && frames.length) {
    const speed = Number(ui.speed.value) || 1;
    const available = frames[frames.length - 1].t;
    let t = state.time + dt * speed;
    if (t > available && !state.ended) t = available;   // buffering: hold at the newest frame
    if (state.ended && t >= state.duration) {
      if (ui.loop.checked) t = 0; else { t = state.duration; setPlaying(false); }
    }
    state.time = t;
    ui.seek.value = String(t);
  }
  const f = frameAt(state.time);
  if (f) { applyFrame(f); state.framesShown++; }
  const span = spans.find((s) => state.time >= s.start && state.time < s.end);
  state.caption = span ? span.gloss : '';
  ui.caption.textContent = state.caption;
  ui.time.textContent = `${state.time.toFixed(2)} / ${state.duration.toFixed(2)} s`;
  resize();
  renderer.render(scene, camera);
  requestAnimationFrame(tick);
}

function setStatus(text) { ui.status.textContent = text; }

// ---- controls --------------------------------------------------------------------------
ui.play.onclick = () => start();
ui.pause.onclick = () => setPlaying(!state.playing);
ui.seek.oninput = () => { state.time = Number(ui.seek.value); };
ui.avatar.onchange = () => loadAvatar(ui.avatar.value).catch((e) => setStatus(`avatar: ${e}`));
ui.file.onchange = async () => { const f = ui.file.files[0]; if (f) ui.sigml.value = await f.text(); };

async function init() {
  try {
    const res = await fetch(`${httpBase}/v1/avatars`);
    const { avatars } = await res.json();
    for (const a of avatars) ui.avatar.add(new Option(a.name, a.name));
    const wanted = params.get('avatar');
    if (wanted) ui.avatar.value = wanted;
    if (ui.avatar.value) await loadAvatar(ui.avatar.value);
    else setStatus('the server has no avatars');
  } catch (e) {
    state.error = String(e);
    setStatus(`cannot reach ${httpBase}: ${e}`);
  }
}

window.signcastViewer = {
  state,
  play: start,
  pause: () => setPlaying(false),
  resume: () => setPlaying(true),
  seek: (t) => { state.time = t; ui.seek.value = String(t); },
  setSpeed: (s) => { ui.speed.value = String(s); },
};
requestAnimationFrame(tick);
init();
