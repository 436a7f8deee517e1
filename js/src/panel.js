// kin's panels, page side (an anywidget ES module). The kernel computes with kin and sends geometry (the
// `scene` trait: views of layers of points, binary where large); the page owns the controls, draws, turns
// and zooms the 3-D views without a message, and previews what it can compute itself (previews.js). A move is
// sent to the kernel as one message tagged with a sequence number (link.js).
//
// A panel's state is one record, `panel`: its model, its elements, the values shown, the scene drawn (its
// layers, canvases and cameras per view), the printed functions `fk` and the link to the kernel.

import { buildControls } from "./controls.js";
import { camera3d, draw2d, draw3d } from "./views.js";
import { findLayer, fkChain, floats, ikChain, legsLayers, preview } from "./previews.js";
import { answered, closeLink, drawn, flush, greet, newLink, nextSeq, offer, onHello } from "./link.js";

export { fkChain, ikChain, legsLayers, nearest } from "./previews.js";

const PLAY_MS = 50;

function layerOf(spec) {
  return {
    name: spec.name, kind: spec.kind || "line", pts: floats(spec.pts), colour: spec.colour || "#444",
    width: spec.width ?? 1.5, dash: spec.dash || [], alpha: spec.alpha ?? 1, marker: spec.marker || 0,
    symbol: spec.symbol || "o", label: spec.label || null, visible: spec.visible ?? true,
  };
}

function div(className) {
  const d = document.createElement("div");
  if (className) d.className = className;
  return d;
}

/** The panel's elements: on the side the waiting mark, the controls, the buttons and the message; on the
 * right the views and the caption. */
function layout(el) {
  const root = div("kin-panel-root");
  root.setAttribute("data-lm-suppress-shortcuts", "true");  // JupyterLab leaves the panel's keys to it
  const side = div("kin-side"), mark = div("kin-waiting"), controlsBox = div(), buttons = div("kin-buttons");
  const message = document.createElement("pre");
  message.className = "kin-message";
  const viewsBox = div("kin-views"), caption = div("kin-caption");
  side.append(mark, controlsBox, buttons, message);
  const right = div();
  right.append(viewsBox, caption);
  root.append(side, right);
  el.append(root);
  return { root, mark, controlsBox, buttons, message, viewsBox, caption };
}

function compileFk(panel) {
  const src = panel.model.get("fk_js");
  try { panel.fk = src ? new Function(`return (${src});`)() : null; } catch (err) { panel.fk = null; }
}

// ---------------------------------------------------------------- drawing
const cameras = (scene) => (scene.views || []).map((view) => (view.kind === "3d" ? camera3d(view) : null));

/** A canvas per view of the scene (made anew when their number changes) and the layers to draw. */
function buildViews(panel) {
  const views = panel.scene.views || [];
  if (panel.canvases.length !== views.length) {
    panel.dom.viewsBox.replaceChildren();
    panel.canvases = views.map((view, i) => {
      const c = document.createElement("canvas");
      c.className = "kin-canvas";
      if (view.kind === "3d") orbit(panel, c, i);
      panel.dom.viewsBox.append(c);
      return c;
    });
    panel.cameras = cameras(panel.scene);
  }
  panel.layers = views.map((view) => (view.layers || []).map(layerOf));
}

/** Draw every view, the message and the caption; note for the browser tests and benchmark when, and what
 * (a hash of the points), was painted. */
function paint(panel) {
  const { stats, scene, dom } = panel;
  let hash = 0;
  (scene.views || []).forEach((view, i) => {
    if (view.kind === "3d") draw3d(panel.canvases[i], view, panel.layers[i], panel.cameras[i]);
    else draw2d(panel.canvases[i], view, panel.layers[i]);
    for (const l of panel.layers[i]) for (let k = 0; k < l.pts.length; k += 7) hash = (hash * 31 + (l.pts[k] * 1000 | 0)) | 0;
  });
  stats.paints += 1;
  stats.hash = hash;
  stats.times.push(performance.now());
  stats.hashes.push(hash);
  if (stats.times.length > 5000) { stats.times.splice(0, 1000); stats.hashes.splice(0, 1000); }
  dom.message.textContent = scene.message || "";
  dom.message.classList.toggle("kin-error", !!scene.error);
  dom.caption.textContent = scene.caption || "";
}

/** Turning and zooming a 3-D view, in the page only. */
function orbit(panel, canvas, i) {
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const cam = panel.cameras[i];
    cam.azim -= (e.clientX - drag.x) * 0.01;
    cam.elev = Math.min(Math.max(cam.elev + (e.clientY - drag.y) * 0.01, -Math.PI / 2), Math.PI / 2);
    drag = { x: e.clientX, y: e.clientY };
    paint(panel);
  });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const cam = panel.cameras[i];
    cam.zoom = Math.min(Math.max(cam.zoom * Math.exp(-e.deltaY * 0.001), 0.3), 5);
    paint(panel);
  }, { passive: false });
}

// ---------------------------------------------------------------- changes from the page and from the kernel
/** A control moved: draw the preview at once where the page can, and send the move to the kernel. */
function onChange(panel, name, value, final) {
  panel.values[name] = value;
  nextSeq(panel.link);
  if (preview(panel)) { drawn(panel.link); paint(panel); }
  offer(panel.link, panel.values, final);
}

/** The kernel's scene came: draw it unless it is stale, take its values if it answers the latest change. */
function onScene(panel) {
  const next = panel.model.get("scene") || {};
  const take = answered(panel.link, next);
  if (take.draw) {
    panel.scene = next;
    buildViews(panel);
    if (take.values) {
      panel.values = { ...panel.model.get("values") };
      showValues(panel);
    }
    paint(panel);
  }
  flush(panel.link, panel.values);
}

// ---------------------------------------------------------------- controls and buttons
function buildAll(panel) {
  panel.dom.controlsBox.replaceChildren();
  panel.controls = buildControls(panel.dom.controlsBox, panel.model.get("controls") || [], (name, value, final) => onChange(panel, name, value, final));
  showValues(panel);
}

function showValues(panel) {
  for (const [name, c] of Object.entries(panel.controls)) if (name in panel.values) c.show(panel.values[name]);
}

function onControls(panel) {
  for (const spec of panel.model.get("controls") || []) if (panel.controls[spec.name]) panel.controls[spec.name].limits(spec);
}

function button(panel, text, title) {
  const b = document.createElement("button");
  b.type = "button";
  b.className = "kin-button";
  b.textContent = text;
  if (title) b.title = title;
  panel.dom.buttons.append(b);
  return b;
}

function resetButton(panel) {
  button(panel, "reset", "the first values and view again").addEventListener("click", () => {
    panel.cameras = cameras(panel.scene);
    stopPlay(panel);
    panel.model.send({ kind: "reset" });
    paint(panel);
  });
}

function stopPlay(panel) {
  clearInterval(panel.playTimer);
  panel.playTimer = null;
  panel.dom.play.textContent = "play";
}

/** Play a trajectory's samples: the time slider steps to its end, every step previewed in the page. */
function playButton(panel) {
  const play = (panel.dom.play = button(panel, "play"));
  play.addEventListener("click", () => {
    const p = panel.scene.preview, values = panel.values;
    if (panel.playTimer) { stopPlay(panel); onChange(panel, p.slider, values[p.slider], true); return; }
    const spec = (panel.model.get("controls") || []).find((s) => s.name === p.slider);
    if (values[p.slider] >= spec.max - 1e-9) values[p.slider] = spec.min;
    play.textContent = "pause";
    panel.playTimer = setInterval(() => {
      const v = Math.min(panel.values[p.slider] + spec.step, spec.max);
      panel.controls[p.slider].show(v);
      const end = v >= spec.max - 1e-9;
      onChange(panel, p.slider, v, end);
      if (end) stopPlay(panel);
    }, PLAY_MS);
  });
}

function showPlay(panel) {
  const p = panel.scene.preview;
  panel.dom.play.style.display = p && p.kind === "samples" ? "" : "none";
}

// ---------------------------------------------------------------- the view's life
/** The test hooks on the panel's root (root.kin): counters, what is shown, and the page's printed functions. */
function testHooks(panel) {
  return {
    stats: panel.stats, model: panel.model, values: () => panel.values, scene: () => panel.scene,
    layer: (name) => findLayer(panel.layers, name), paint: () => paint(panel),
    fkChain: (q) => (panel.fk ? fkChain(panel.fk, q, panel.scene.preview.dims, panel.scene.preview.frame_size) : null),
    legs: (pose, signs) => (panel.fk ? legsLayers(panel.fk, pose, signs, panel.scene.preview.dims) : null),
    ikChain: (pose, front, sign) => (panel.fk ? ikChain(panel.fk, pose, front, sign, panel.scene.preview.dims, panel.scene.preview.frame_size) : null),
  };
}

/** Listen to the model; returns the clean-up, which takes every listener off when the view goes (JupyterLab
 * replaces a view when its output is redrawn). */
function listen(panel) {
  const listeners = [["change:scene", () => onScene(panel)], ["change:controls", () => onControls(panel)],
    ["change:fk_js", () => compileFk(panel)], ["msg:custom", onHello(panel.link)], ["change:scene", () => showPlay(panel)]];
  for (const [name, callback] of listeners) panel.model.on(name, callback);
  return () => {
    clearInterval(panel.playTimer);
    closeLink(panel.link);
    for (const [name, callback] of listeners) panel.model.off(name, callback);
  };
}

function render({ model, el }) {
  const dom = layout(el);
  const scene = model.get("scene") || {};
  const stats = { paints: 0, sent: 0, replies: 0, dropped: 0, hash: 0, times: [], hashes: [] };
  const panel = {
    model, dom, stats, scene, values: { ...model.get("values") }, layers: [], canvases: [], cameras: [],
    controls: {}, fk: null, playTimer: null, link: newLink(model, dom.mark, stats, scene.seq || 0),
  };
  compileFk(panel);
  resetButton(panel);
  playButton(panel);
  buildAll(panel);
  buildViews(panel);
  showPlay(panel);
  const stop = listen(panel);
  paint(panel);
  greet(panel.link);
  dom.root.kin = testHooks(panel);
  return stop;
}

export default { render };
