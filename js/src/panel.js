// kin's panels, page side (an anywidget ES module). The kernel computes with kin and sends geometry (the
// `scene` trait: views of layers of points, binary where large); the page owns the controls, draws, turns
// and zooms the 3-D views without a message, and previews what it can compute itself: the arm's chain and
// the 3-RRR legs from functions printed by sympy from kin's own derivations (`fk_js`), curves linear in a
// slider (a min-snap trajectory's in its waypoint), samples the kernel sent ahead (a trajectory's every
// instant), or a sphere moved by its sliders. A move is sent as one message tagged with a sequence number;
// while one is unanswered (two, while the kernel answers a drag), later moves are coalesced into the latest,
// and an answer older than what is drawn is not drawn.

import { buildControls } from "./controls.js";
import { camera3d, draw2d, draw3d } from "./views.js";

const WAIT_MS = 400;  // an answer later than this shows the "waiting for the kernel" mark
const PLAY_MS = 50;
const PIPELINE_MS = 250;  // an answer this recent: a second move may be on its way (see canSend)

function floats(value) {
  if (value instanceof Float64Array) return value;
  if (value && value.buffer instanceof ArrayBuffer) {
    // a buffer of a comm message may start at any byte: copy where it is not aligned for float64
    const offset = value.byteOffset || 0, n = (value.byteLength || 0) / 8;
    return offset % 8 === 0 ? new Float64Array(value.buffer, offset, n) : new Float64Array(value.buffer.slice(offset, offset + 8 * n));
  }
  if (Array.isArray(value)) return Float64Array.from(value, (v) => (v === null ? NaN : v));
  return new Float64Array(0);
}

function layerOf(spec) {
  return {
    name: spec.name, kind: spec.kind || "line", pts: floats(spec.pts), colour: spec.colour || "#444",
    width: spec.width ?? 1.5, dash: spec.dash || [], alpha: spec.alpha ?? 1, marker: spec.marker || 0,
    symbol: spec.symbol || "o", label: spec.label || null, visible: spec.visible ?? true,
  };
}

/** The index of the sample nearest to time t: kin.trajectory.Trajectory.at, for scrubbing in the page. */
export function nearest(times, t) {
  const n = times.length;
  if (n <= 1) return 0;
  let lo = 0, hi = n;
  while (lo < hi) { const mid = (lo + hi) >> 1; if (times[mid] < t) lo = mid + 1; else hi = mid; }
  let i = Math.min(Math.max(lo, 1), n - 1);
  if (Math.abs(times[i - 1] - t) <= Math.abs(times[i] - t)) i -= 1;
  return i;
}

/** Chain points (6 x 3) and frame axes of the arm at joint angles q (rad), from the printed FK. */
export function fkChain(fk, q, dims, size) {
  return chainOf(fk(q[0], q[1], q[2], q[3], q[4], dims[0], dims[1], dims[2], dims[3]), 0, size);
}

/** The chain and frame axes from the printed FK's 60 numbers, found in e from index `at` on. */
function chainOf(e, at, size) {
  const chain = new Float64Array(18);
  const axes = [new Float64Array(45), new Float64Array(45), new Float64Array(45)];
  for (let f = 0; f < 5; f++) {
    const o = at + 12 * f;
    chain.set([e[o], e[o + 1], e[o + 2]], 3 * (f + 1));
    for (let k = 0; k < 3; k++) {
      const a = axes[k], j = 9 * f;
      a[j] = e[o]; a[j + 1] = e[o + 1]; a[j + 2] = e[o + 2];
      a[j + 3] = e[o] + size * e[o + 3 + 3 * k]; a[j + 4] = e[o + 1] + size * e[o + 4 + 3 * k]; a[j + 5] = e[o + 2] + size * e[o + 5 + 3 * k];
      a[j + 6] = NaN; a[j + 7] = NaN; a[j + 8] = NaN;
    }
  }
  return { chain, axes };
}

/** The arm reaching pose [x, y, z, psi, mu] (mm, rad) on one branch, from the IK composed with the FK printed by
 * sympy: whether the wrist centre is within reach, the joint angles, the chain and the frame axes. */
export function ikChain(ik, pose, front, sign, dims, size) {
  const e = ik(...pose, front, sign, ...dims);
  return { reaches: e[0] === 1, q: e.slice(1, 6), ...chainOf(e, 6, size) };
}

/** The 3-RRR legs of pose [x, y, alpha] (mm, rad) in one working mode, from the IK printed by sympy: the angles,
 * whether every leg reaches, and the points of the layers the kernel draws (platform closed, the links S_A and L
 * broken by NaN rows, the joints B, E, P, the centre). */
export function legsLayers(legs, pose, signs, dims) {
  const e = legs(pose[0], pose[1], pose[2], signs[0], signs[1], signs[2], ...dims);
  const B = [[dims[3], dims[6]], [dims[4], dims[7]], [dims[5], dims[8]]];
  const P = [0, 1, 2].map((i) => [e[6 + 2 * i], e[7 + 2 * i]]);
  const E = [0, 1, 2].map((i) => [e[12 + 2 * i], e[13 + 2 * i]]);
  const gap = [NaN, NaN];
  return {
    theta: e.slice(0, 3), reaches: e[3] === 1 && e[4] === 1 && e[5] === 1,
    layers: {
      platform: Float64Array.from([...P, P[0]].flat()),
      S_A: Float64Array.from([0, 1, 2].flatMap((i) => [B[i], E[i], gap]).flat()),
      L: Float64Array.from([0, 1, 2].flatMap((i) => [E[i], P[i], gap]).flat()),
      joints: Float64Array.from([...B, ...E, ...P].flat()),
      centre: Float64Array.from([pose[0], pose[1]]),
    },
  };
}

function render({ model, el }) {
  const root = document.createElement("div");
  root.className = "kin-panel-root";
  root.setAttribute("data-lm-suppress-shortcuts", "true");  // JupyterLab leaves the panel's keys to it
  const side = document.createElement("div");
  side.className = "kin-side";
  const mark = document.createElement("div");
  mark.className = "kin-waiting";
  const controlsBox = document.createElement("div");
  const buttons = document.createElement("div");
  buttons.className = "kin-buttons";
  const message = document.createElement("pre");
  message.className = "kin-message";
  const viewsBox = document.createElement("div");
  viewsBox.className = "kin-views";
  const caption = document.createElement("div");
  caption.className = "kin-caption";
  side.append(mark, controlsBox, buttons, message);
  const right = document.createElement("div");
  right.append(viewsBox, caption);
  root.append(side, right);
  el.append(root);

  let values = { ...model.get("values") };
  let scene = model.get("scene") || {};
  let layers = [];         // per view: the layers drawn
  let canvases = [];
  let cameras = [];
  let localSeq = scene.seq || 0;   // the latest change made in the page
  let shownSeq = scene.seq || 0;   // the change what is drawn shows
  let flight = [], pending = null, answeredAt = -Infinity, waitTimer = null;  // flight: the moves sent, unanswered
  let fk = null;
  let playTimer = null;
  const stats = { paints: 0, sent: 0, replies: 0, dropped: 0, hash: 0, times: [], hashes: [] };

  const compileFk = () => {
    const src = model.get("fk_js");
    try { fk = src ? new Function(`return (${src});`)() : null; } catch (err) { fk = null; }
  };
  compileFk();

  // ---------------------------------------------------------------- drawing
  const buildViews = () => {
    const views = scene.views || [];
    if (canvases.length !== views.length) {
      viewsBox.replaceChildren();
      canvases = views.map((view, i) => {
        const c = document.createElement("canvas");
        c.className = "kin-canvas";
        if (view.kind === "3d") orbit(c, i);
        viewsBox.append(c);
        return c;
      });
      cameras = views.map((view) => (view.kind === "3d" ? camera3d(view) : null));
    }
    layers = views.map((view) => (view.layers || []).map(layerOf));
  };

  const paint = () => {
    const views = scene.views || [];
    let hash = 0;
    views.forEach((view, i) => {
      if (view.kind === "3d") draw3d(canvases[i], view, layers[i], cameras[i]);
      else draw2d(canvases[i], view, layers[i]);
      for (const l of layers[i]) for (let k = 0; k < l.pts.length; k += 7) hash = (hash * 31 + (l.pts[k] * 1000 | 0)) | 0;
    });
    stats.paints += 1;
    stats.hash = hash;
    stats.times.push(performance.now());  // for the browser tests and benchmark: when, and what, was painted
    stats.hashes.push(hash);
    if (stats.times.length > 5000) { stats.times.splice(0, 1000); stats.hashes.splice(0, 1000); }
    message.textContent = scene.message || "";
    message.classList.toggle("kin-error", !!scene.error);
    caption.textContent = scene.caption || "";
  };

  const layer = (name) => {
    for (const group of layers) for (const l of group) if (l.name === name) return l;
    return null;
  };
  const sent = (name) => {  // a layer's points as the kernel sent them (a preview draws new arrays, not in them)
    for (const view of scene.views || []) for (const l of view.layers || []) if (l.name === name) return floats(l.pts);
    return null;
  };

  // ---------------------------------------------------------------- previews (the page computes)
  const preview = () => {
    const p = scene.preview;
    if (!p) return false;
    if (p.kind === "fk" && fk) {
      const q = p.sliders.map((name) => ((p.degrees ? Math.PI / 180 : 1) * values[name]));
      if (!q.every(Number.isFinite)) return false;
      const { chain, axes } = fkChain(fk, q, p.dims, p.frame_size);
      const links = layer(p.chain);
      if (links) links.pts = chain;
      p.frames.forEach((name, k) => { const l = layer(name); if (l) l.pts = axes[k]; });
      return true;
    }
    if (p.kind === "ik" && fk) {
      const pose = p.sliders.map((name, k) => ((p.degrees[k] ? Math.PI / 180 : 1) * values[name]));
      const branch = `${values[p.shoulder]} ${values[p.elbow]}`;
      if (!pose.every(Number.isFinite) || !(branch in p.signs)) return false;
      const got = ikChain(fk, pose, values[p.shoulder] === "front" ? 1 : -1, p.signs[branch], p.dims, p.frame_size);
      if (!got.reaches) return false;  // out of reach: the kernel says by how much
      const drawn = [[p.chain, got.chain], ...p.frames.map((name, k) => [name, got.axes[k]]), [p.target, pose.slice(0, 3)]];
      for (const [name, pts] of drawn) {
        const l = layer(name);
        if (l) { l.pts = Float64Array.from(pts); l.alpha = 1; }  // a pose within reach is drawn opaque
      }
      return true;
    }
    if (p.kind === "legs" && fk) {
      const pose = p.sliders.map((name, k) => ((p.degrees[k] ? Math.PI / 180 : 1) * values[name]));
      const mode = values[p.mode];
      if (!pose.every(Number.isFinite) || typeof mode !== "string" || mode.length !== 3) return false;
      const got = legsLayers(fk, pose, [...mode].map((c) => (c === "+" ? 1 : -1)), p.dims);
      if (!got.reaches) return false;  // out of reach: the kernel says which leg fails and by how much
      for (const [name, pts] of Object.entries(got.layers)) {
        const l = layer(name);
        if (l) { l.pts = pts; l.alpha = 1; }  // a pose the legs reach is drawn opaque (the kernel fades the others)
      }
      return true;
    }
    if (p.kind === "linear") {
      const moved = new Set(p.terms.map((t) => t[1]));
      for (const [name, v] of Object.entries(p.at)) if (!moved.has(name) && values[name] !== v) return false;
      const sums = new Map();
      for (const [name, slider, row] of p.terms) {
        const d = values[slider] - p.at[slider];
        if (!Number.isFinite(d)) return false;
        if (!sums.has(name)) sums.set(name, []);
        if (d !== 0) sums.get(name).push([d, floats(p.rows[row])]);
      }
      for (const [name, terms] of sums) {
        const l = layer(name), base = sent(name);
        if (!l || !base) continue;
        const out = Float64Array.from(base);
        for (const [d, b] of terms) for (let k = 0; k < b.length; k++) out[2 * k + 1] += d * b[k];
        l.pts = out;
      }
      return true;
    }
    if (p.kind === "samples") {
      const t = values[p.slider], data = model.get("samples") || {};
      if (!Number.isFinite(t) || data.key !== p.key) return false;
      const times = floats(data.times);
      const i = nearest(times, t);
      for (const [name, spec] of Object.entries(data.layers)) {
        const l = layer(name), data = floats(spec.pts), k = 3 * spec.count;
        if (l) l.pts = data.subarray(i * k, (i + 1) * k);
      }
      return true;
    }
    if (p.kind === "sphere") {
      const [cx, cy, cz, r] = p.sliders.map((name) => values[name]);
      if (![cx, cy, cz, r].every(Number.isFinite)) return false;
      const unit = floats(p.unit), out = new Float64Array(unit.length);
      for (let i = 0; i < unit.length; i += 3) { out[i] = cx + r * unit[i]; out[i + 1] = cy + r * unit[i + 1]; out[i + 2] = cz + r * unit[i + 2]; }
      const l = layer(p.layer);
      if (l) l.pts = out;
      for (const name of p.fade || []) { const f = layer(name); if (f) f.alpha = Math.min(f.alpha, 0.35); }
      return true;
    }
    return false;
  };

  // ---------------------------------------------------------------- the kernel link
  const setWaiting = (on) => {
    mark.textContent = on ? `waiting for the kernel: ${model.get("hint")}` : "";
    mark.style.display = on ? "block" : "none";
  };
  // A kernel that answered a moment ago is answering a drag: one more move may travel while it computes (on a
  // loaded machine the round trip, not the kernel, sets the paints per second). One that has been silent may be
  // busy: moves wait for its answer, coalesced into the latest.
  const canSend = () => flight.length === 0 || (flight.length < 2 && performance.now() - answeredAt < PIPELINE_MS);
  const send = (final) => {
    flight.push(localSeq);
    stats.sent += 1;
    try {
      model.send({ kind: "set", seq: localSeq, values: sanitized(values), final });
    } catch (err) {
      flight.pop();
      setWaiting(true);
      return;
    }
    clearTimeout(waitTimer);
    waitTimer = setTimeout(() => { if (flight.length) setWaiting(true); }, WAIT_MS);
  };
  const sanitized = (v) => Object.fromEntries(Object.entries(v).map(([k, x]) => [k, typeof x === "number" && !Number.isFinite(x) ? null : x]));

  const onChange = (name, value, final) => {
    values[name] = value;
    localSeq = Math.max(localSeq, shownSeq) + 1;
    if (preview()) { shownSeq = localSeq; paint(); }
    if (canSend()) send(final);
    else pending = { final: (pending && pending.final) || final };
  };

  const onScene = () => {
    const next = model.get("scene") || {};
    stats.replies += 1;
    if (flight.length && next.seq >= flight[0]) {
      flight = flight.filter((seq) => seq > next.seq);
      answeredAt = performance.now();
      if (!flight.length) { setWaiting(false); clearTimeout(waitTimer); }
    }
    localSeq = Math.max(localSeq, next.seq);
    if (next.seq >= shownSeq || next.from_code) {
      scene = next;
      shownSeq = next.seq;
      buildViews();
      if (next.seq >= localSeq || next.from_code) {
        values = { ...model.get("values") };
        showValues();
      }
      paint();
    } else {
      stats.dropped += 1;
    }
    if (pending && canSend()) { const p = pending; pending = null; send(p.final); }
  };

  // ---------------------------------------------------------------- controls
  let controls = {};
  const buildAll = () => {
    controlsBox.replaceChildren();
    controls = buildControls(controlsBox, model.get("controls") || [], onChange);
    showValues();
  };
  const showValues = () => {
    for (const [name, c] of Object.entries(controls)) if (name in values) c.show(values[name]);
  };
  const onControls = () => {
    const specs = model.get("controls") || [];
    for (const spec of specs) if (controls[spec.name]) controls[spec.name].limits(spec);
  };

  const reset = document.createElement("button");
  reset.type = "button";
  reset.className = "kin-button";
  reset.textContent = "reset";
  reset.title = "the first values and view again";
  reset.addEventListener("click", () => {
    cameras = (scene.views || []).map((view) => (view.kind === "3d" ? camera3d(view) : null));
    stopPlay();
    model.send({ kind: "reset" });
    paint();
  });
  buttons.append(reset);

  const play = document.createElement("button");
  play.type = "button";
  play.className = "kin-button";
  const stopPlay = () => { clearInterval(playTimer); playTimer = null; play.textContent = "play"; };
  play.textContent = "play";
  play.addEventListener("click", () => {
    const p = scene.preview;
    if (playTimer) { stopPlay(); onChange(p.slider, values[p.slider], true); return; }
    const spec = (model.get("controls") || []).find((s) => s.name === p.slider);
    if (values[p.slider] >= spec.max - 1e-9) values[p.slider] = spec.min;
    play.textContent = "pause";
    playTimer = setInterval(() => {
      const v = Math.min(values[p.slider] + spec.step, spec.max);
      controls[p.slider].show(v);
      const end = v >= spec.max - 1e-9;
      onChange(p.slider, v, end);
      if (end) stopPlay();
    }, PLAY_MS);
  });
  const showPlay = () => { play.style.display = scene.preview && scene.preview.kind === "samples" ? "" : "none"; };
  buttons.append(play);

  // ---------------------------------------------------------------- turning and zooming, in the page only
  function orbit(canvas, i) {
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const cam = cameras[i];
      cam.azim -= (e.clientX - drag.x) * 0.01;
      cam.elev = Math.min(Math.max(cam.elev + (e.clientY - drag.y) * 0.01, -Math.PI / 2), Math.PI / 2);
      drag = { x: e.clientX, y: e.clientY };
      paint();
    });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      cameras[i].zoom = Math.min(Math.max(cameras[i].zoom * Math.exp(-e.deltaY * 0.001), 0.3), 5);
      paint();
    }, { passive: false });
  }

  const onHello = (msg) => { if (msg && msg.kind === "hello") { setWaiting(false); clearTimeout(waitTimer); } };
  // every listener is taken off when the view goes (JupyterLab replaces a view when its output is redrawn)
  const listeners = [["change:scene", onScene], ["change:controls", onControls], ["change:fk_js", compileFk],
    ["msg:custom", onHello], ["change:scene", showPlay]];

  buildAll();
  buildViews();
  showPlay();
  for (const [name, callback] of listeners) model.on(name, callback);
  paint();
  // a saved notebook reopened without a kernel, or a kernel still busy: say so until it answers
  try { model.send({ kind: "hello" }); } catch (err) { /* no kernel */ }
  waitTimer = setTimeout(() => setWaiting(true), WAIT_MS);

  root.kin = {
    stats, model, values: () => values, scene: () => scene, layer: (name) => layer(name),
    paint, fkChain: (q) => (fk ? fkChain(fk, q, scene.preview.dims, scene.preview.frame_size) : null),
    legs: (pose, signs) => (fk ? legsLayers(fk, pose, signs, scene.preview.dims) : null),
    ikChain: (pose, front, sign) => (fk ? ikChain(fk, pose, front, sign, scene.preview.dims, scene.preview.frame_size) : null),
  };
  return () => {
    clearInterval(playTimer);
    clearTimeout(waitTimer);
    for (const [name, callback] of listeners) model.off(name, callback);
  };
}

export default { render };
