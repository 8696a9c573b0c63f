// The replay viewer: one page, three.js r111 (examples/js OrbitControls) inlined, the
// recording in a JSON script element. Also drives the browser tests: window.binpickReplay
// (see docs/replay.md).
#include "eval/report/replay_html.h"

namespace binpick::eval {
namespace {

constexpr const char* kHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>binpick replay</title>
<style>
html, body { margin: 0; height: 100%; font: 13px sans-serif; background: #20242a; color: #eee; }
#view { position: absolute; top: 0; left: 0; right: 0; bottom: 92px; }
#view canvas { display: block; width: 100%; height: 100%; }
#bar { position: absolute; left: 0; right: 0; bottom: 0; height: 92px; padding: 6px 10px;
       box-sizing: border-box; background: #2c323a; }
#bar button, #bar select { font: inherit; }
#timeline { position: relative; height: 26px; margin: 4px 0; }
#slider { position: absolute; left: 0; right: 0; top: 8px; width: 100%; margin: 0; }
.phase { position: absolute; top: 0; height: 6px; border-left: 1px solid #fff; font-size: 10px;
         padding-left: 2px; line-height: 6px; }
.phase span { position: relative; top: -1px; }
#info { position: absolute; top: 8px; left: 10px; background: rgba(0,0,0,0.55); padding: 6px 8px;
        border-radius: 4px; max-width: 60%; }
#info b { font-size: 14px; }
label { margin-left: 10px; }
</style>
</head>
<body>
<div id="view"></div>
<div id="info"></div>
<div id="bar">
  <button id="play">Play</button>
  <select id="speed" title="speed">
    <option value="0.25">0.25x</option><option value="0.5">0.5x</option>
    <option value="1" selected>1x</option><option value="2">2x</option>
    <option value="4">4x</option><option value="16">16x</option>
  </select>
  <select id="criterion" title="criterion"></select>
  <label><input type="checkbox" id="showLaser" checked> laser points</label>
  <label><input type="checkbox" id="showSilhouette" checked> silhouette</label>
  <label><input type="checkbox" id="showGrasps" checked> grasps</label>
  <span id="clock" style="margin-left: 12px"></span>
  <div id="timeline"><div id="marks"></div>
    <input type="range" id="slider" min="0" max="1000" value="0" step="1"></div>
</div>
<script>
)HTML";

constexpr const char* kMiddle = R"HTML(
</script>
<script>
)HTML";

constexpr const char* kDataOpen = R"HTML(
</script>
<script type="application/json" id="replay-data">)HTML";

// The viewer's script is one string on purpose: it is JavaScript, not C++ to split (its
// 200-line closure below reads as one long function to a C++ line counter).
constexpr const char* kViewer = R"HTML(</script>
<script>
"use strict";
(function () {
const data = JSON.parse(document.getElementById("replay-data").textContent);
function bytes(b64) {
  const s = atob(b64), out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out;
}
const f32 = (b64) => new Float32Array(bytes(b64).buffer);
const u32 = (b64) => new Uint32Array(bytes(b64).buffer);
const PHASE_COLOURS = { settle: "#8ab", sense: "#fd6", approach: "#9d9", close: "#f96",
                        lift: "#c9f", transport: "#6cf", place: "#fff" };
// Sensing takes minutes of sensor time on the paper's scanner: the replay shows it in
// a few seconds (the real time is printed).
const SENSE_SHOWN_S = 3.0;

// --- scene ---------------------------------------------------------------------------
const view = document.getElementById("view");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20242a);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);
camera.position.set(0.2, -1.6, 1.7);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
controls.target.set(0.25, 0, 0.15);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444455, 0.75));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(1, -2, 3);
scene.add(sun);

const meshes = data.scene.meshes.map((m) => {
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(f32(m.vertices), 3));
  g.setIndex(new THREE.BufferAttribute(u32(m.faces), 1));
  const flat = g.toNonIndexed();
  flat.computeVertexNormals();
  return flat;
});
function geomObject(g) {
  const [r, gr, b, a] = g.rgba;
  if (a <= 0) return null;
  const material = new THREE.MeshPhongMaterial({ color: new THREE.Color(r, gr, b),
    transparent: a < 1, opacity: a, flatShading: true, side: THREE.DoubleSide });
  const s = g.size;
  let o = null;
  const cylinder = (radius, half) => {
    const m = new THREE.Mesh(new THREE.CylinderBufferGeometry(radius, radius, 2 * half, 24), material);
    m.rotation.x = Math.PI / 2;
    return m;
  };
  switch (g.type) {
    case 0: o = new THREE.Mesh(new THREE.PlaneBufferGeometry(s[0] > 0 ? 2 * s[0] : 3, s[1] > 0 ? 2 * s[1] : 3), material); break;
    case 2: o = new THREE.Mesh(new THREE.SphereBufferGeometry(s[0], 16, 12), material); break;
    case 3: {
      o = new THREE.Group();
      o.add(cylinder(s[0], s[1]));
      for (const z of [-s[1], s[1]]) {
        const cap = new THREE.Mesh(new THREE.SphereBufferGeometry(s[0], 16, 12), material);
        cap.position.z = z;
        o.add(cap);
      }
      break;
    }
    case 4: o = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 16, 12), material); o.scale.set(s[0], s[1], s[2]); break;
    case 5: o = new THREE.Group(); o.add(cylinder(s[0], s[1])); break;
    case 6: o = new THREE.Mesh(new THREE.BoxBufferGeometry(2 * s[0], 2 * s[1], 2 * s[2]), material); break;
    case 7: o = new THREE.Mesh(meshes[g.mesh], material); break;
    default: return null;
  }
  const holder = new THREE.Group();
  holder.add(o);
  holder.position.set(g.pos[0], g.pos[1], g.pos[2]);
  holder.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
  return holder;
}
const bodies = data.scene.bodies.map(() => { const b = new THREE.Group(); scene.add(b); return b; });
for (const g of data.scene.geoms) {
  const o = geomObject(g);
  if (o) (g.body >= 0 ? bodies[g.body] : scene).add(o);
}
// The camera frames the cell: the static geoms but the ground (bin walls, table).
(function frameCell() {
  const box = new THREE.Box3();
  for (const g of data.scene.geoms) {
    if (g.body >= 0 || g.type === 0) continue;
    const r = Math.max(g.size[0], g.size[1], g.size[2]);
    box.expandByPoint(new THREE.Vector3(g.pos[0] - r, g.pos[1] - r, g.pos[2] - r));
    box.expandByPoint(new THREE.Vector3(g.pos[0] + r, g.pos[1] + r, g.pos[2] + r));
  }
  if (box.isEmpty()) return;
  const c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
  controls.target.copy(c);
  camera.position.set(c.x, c.y - 0.9 * size, c.z + 0.75 * size);
  controls.update();
})();

// --- overlays: laser points, silhouettes, grasps --------------------------------------
const laser = new THREE.Group(), silhouettes = new THREE.Group(), grasps = new THREE.Group();
scene.add(laser, silhouettes, grasps);
const partPoints = data.parts.map((p) => {
  const g = new THREE.BufferGeometry();
  const xyz = f32(p.points);
  g.setAttribute("position", new THREE.BufferAttribute(xyz, 3));
  const pts = new THREE.Points(g, new THREE.PointsMaterial({ color: p.k === 0 ? 0xff3030 : 0xff9030, size: 4, sizeAttenuation: false }));
  laser.add(pts);
  return { points: pts, count: xyz.length / 3 };
});
function polyline(xy, z, closed, colour) {
  const v = [];
  for (const q of xy) v.push(q[0], q[1], z);
  if (closed && xy.length) v.push(xy[0][0], xy[0][1], z);
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(v), 3));
  return new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour }));
}
for (const p of data.parts) {
  for (const c of p.silhouette) silhouettes.add(polyline(c.points, p.top_z + 0.004, c.closed, 0x30ff60));
}
function showGrasps(pick) {
  grasps.clear ? grasps.clear() : grasps.children.slice().forEach((c) => grasps.remove(c));
  const partOf = (g) => data.parts.find((p) => p.k === g.part);
  pick.grasps.forEach((g, i) => {
    const part = partOf(g);
    const z = (part ? part.top_z : 0) + 0.006;
    const colour = i === 0 ? 0x40a0ff : 0xb0b0b0;
    for (const c of g.contacts) grasps.add(polyline([[c[0], c[1]], [c[2], c[3]]], z, false, colour));
  });
}

// --- timeline ---------------------------------------------------------------------------
const pileTrack = { times: f32(data.pile.times), poses: f32(data.pile.poses), phases: data.pile.phases, frames: data.pile.frames };
const nb = data.scene.bodies.length;
const sensed = data.parts.length ? data.parts[0] : null;
let pick = null, frames = [], phases = [], duration = 0, t = 0, playing = false, speed = 1, current = -1;
function buildTimeline(p) {
  pick = p;
  frames = []; phases = [];
  const add = (track, offset) => {
    for (let i = 0; i < track.frames; ++i) frames.push({ track, i, t: offset + track.times[i] });
    for (const [name, f] of track.phases) {
      if (f < track.frames) phases.push({ name, t: offset + track.times[f] });
    }
  };
  add(pileTrack, 0);
  let end = frames.length ? frames[frames.length - 1].t : 0;
  phases.push({ name: "sense", t: end });
  const senseStart = end;
  end += SENSE_SHOWN_S;
  if (pileTrack.frames) frames.push({ track: pileTrack, i: pileTrack.frames - 1, t: end });
  const track = { times: f32(p.track.times), poses: f32(p.track.poses), phases: p.track.phases, frames: p.track.frames };
  add(track, end);
  duration = frames.length ? frames[frames.length - 1].t : end;
  buildTimeline.senseStart = senseStart;
  showGrasps(p);
  drawMarks();
  seek(Math.min(t, duration));
}
function frameAt(time) {
  let lo = 0, hi = frames.length - 1;
  if (hi < 0) return -1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (frames[mid].t <= time + 1e-6) lo = mid; else hi = mid - 1; }
  return lo;
}
function phaseAt(time) {
  let name = "";
  for (const ph of phases) if (ph.t <= time + 1e-6) name = ph.name;
  return name;
}
function apply(k) {
  current = k;
  if (k < 0) return;
  const f = frames[k], p = f.track.poses, base = f.i * nb * 7;
  for (let b = 0; b < nb; ++b) {
    const o = base + 7 * b;
    bodies[b].position.set(p[o], p[o + 1], p[o + 2]);
    bodies[b].quaternion.set(p[o + 4], p[o + 5], p[o + 6], p[o + 3]);
  }
}
function revealLaser(time) {
  const s = buildTimeline.senseStart;
  partPoints.forEach((pp, idx) => {
    let n = 0;
    if (idx === 0) n = time < s ? 0 : Math.min(pp.count, Math.floor(pp.count * (time - s) / SENSE_SHOWN_S));
    else n = time >= s + SENSE_SHOWN_S ? pp.count : 0;
    pp.points.geometry.setDrawRange(0, n);
  });
}

// --- page --------------------------------------------------------------------------------
const slider = document.getElementById("slider");
const info = document.getElementById("info");
const clock = document.getElementById("clock");
function drawMarks() {
  const marks = document.getElementById("marks");
  marks.innerHTML = "";
  for (const ph of phases) {
    const d = document.createElement("div");
    d.className = "phase";
    d.style.left = (duration > 0 ? 100 * ph.t / duration : 0) + "%";
    d.style.borderColor = PHASE_COLOURS[ph.name] || "#fff";
    d.style.color = PHASE_COLOURS[ph.name] || "#fff";
    d.innerHTML = "<span>" + ph.name + "</span>";
    d.title = ph.name + " at " + ph.t.toFixed(2) + " s";
    d.style.cursor = "pointer";
    d.onclick = () => seek(ph.t);
    marks.appendChild(d);
  }
}
function esc(s) { return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&quot;" })[c]); }
function describe(time) {
  const slip = pick.slip ? pick.slip.mm.toFixed(1) + " mm, " + pick.slip.deg.toFixed(1) + " deg (after " + pick.slip.at + ")" : "n/a";
  const senseTime = sensed ? sensed.sensor_time_s.toFixed(1) + " s of sensor time, " + partPoints[0].count + " points" : "no part sensed";
  info.innerHTML = "<b>trial " + data.index + ", " + esc(pick.criterion) + ": " + esc(pick.outcome) + "</b><br>" +
    esc(pick.detail) + "<br>slip " + slip + "<br>phase <b>" + esc(phaseAt(time)) + "</b>" +
    (phaseAt(time) === "sense" ? " (" + senseTime + ", shown in " + SENSE_SHOWN_S + " s)" : "");
  clock.textContent = time.toFixed(2) + " / " + duration.toFixed(2) + " s";
}
function render() { renderer.render(scene, camera); }
function seek(time) {
  t = Math.max(0, Math.min(duration, time));
  apply(frameAt(t));
  revealLaser(t);
  slider.value = duration > 0 ? Math.round(1000 * t / duration) : 0;
  if (pick) describe(t);
  render();
}
function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  render();
}
const playButton = document.getElementById("play");
function setPlaying(on) { playing = on; playButton.textContent = on ? "Pause" : "Play"; }
playButton.onclick = () => { if (!playing && t >= duration) seek(0); setPlaying(!playing); };
document.getElementById("speed").onchange = (e) => { speed = parseFloat(e.target.value); };
slider.oninput = () => seek(duration * slider.value / 1000);
for (const [id, group] of [["showLaser", laser], ["showSilhouette", silhouettes], ["showGrasps", grasps]]) {
  const box = document.getElementById(id);
  box.onchange = () => { group.visible = box.checked; render(); };
}
const select = document.getElementById("criterion");
data.picks.forEach((p, i) => { const o = document.createElement("option"); o.value = i; o.textContent = p.criterion + ": " + p.outcome; select.appendChild(o); });
select.onchange = () => buildTimeline(data.picks[parseInt(select.value, 10)]);
controls.addEventListener("change", render);
window.addEventListener("resize", resize);
let last = null;
function tick(now) {
  if (playing && last !== null) {
    seek(t + speed * (now - last) / 1000);
    if (t >= duration) setPlaying(false);
  }
  last = now;
  requestAnimationFrame(tick);
}
// #criterion=NAME selects a pick (the report's links).
const wanted = decodeURIComponent((location.hash.match(/criterion=([^&]*)/) || [])[1] || "");
const first = Math.max(0, data.picks.findIndex((p) => p.criterion === wanted));
select.value = first;
resize();
if (data.picks.length) buildTimeline(data.picks[first]);
requestAnimationFrame(tick);

// For tests and scripts: the state and a few actions.
window.binpickReplay = {
  get duration() { return duration; }, get time() { return t; }, get frame() { return current; },
  get frames() { return frames.length; }, get playing() { return playing; },
  phases: () => phases.map((p) => ({ name: p.name, t: p.t })),
  seek, play: (s) => { if (s) speed = s; if (t >= duration) seek(0); setPlaying(true); },
  // A digest of the canvas: how many pixels differ from the background, and a hash.
  pixels: () => {
    render();
    const gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let lit = 0, hash = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - 0x20) + Math.abs(px[i + 1] - 0x24) + Math.abs(px[i + 2] - 0x2a) > 12) ++lit;
      hash = (hash * 31 + px[i] + 7 * px[i + 1] + 13 * px[i + 2]) >>> 0;
    }
    return { width: w, height: h, lit, hash };
  },
};
})();
</script>
</body>
</html>
)HTML";

}  // namespace

std::string ReplayViewerPage(const std::string& three_js, const std::string& orbit_js,
                             const std::string& data_json) {
  return std::string(kHead) + three_js + kMiddle + orbit_js + kDataOpen + data_json + kViewer;
}

}  // namespace binpick::eval
