// Drawing a panel's views on canvases: a 3-D view (orthographic, turned and zoomed in the page) and a 2-D
// view (a plane with equal axes, or a time chart). The kernel sends the geometry; nothing here computes kin's
// maths. Units come with the geometry (axis labels), so the page never converts them.

const FONT = "12px sans-serif";
const SMALL = "11px sans-serif";
const GRID = "#e3e3e3";
const EDGE = "#999";
const TEXT = "#333";

/** Nice tick positions covering [lo, hi] (about n of them). */
export function ticks(lo, hi, n = 5) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-9 * step ? 0 : v);
  return out;
}

function label(v) {
  return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(1) : String(+v.toPrecision(4));
}

function setup(canvas, view) {
  const ratio = window.devicePixelRatio || 1;
  const w = view.width, h = view.height;
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, w, h);
  return ctx;
}

/** Stroke a polyline given as screen points [x0, y0, x1, y1, ...]; NaN breaks it. Markers at the vertices. */
function stroke(ctx, xy, layer) {
  ctx.globalAlpha = layer.alpha;
  ctx.strokeStyle = layer.colour;
  ctx.fillStyle = layer.colour;
  ctx.lineWidth = layer.width;
  ctx.setLineDash(layer.dash || []);
  if (layer.kind === "line") {
    ctx.beginPath();
    let open = false;
    for (let i = 0; i < xy.length; i += 2) {
      const x = xy[i], y = xy[i + 1];
      if (!(Number.isFinite(x) && Number.isFinite(y))) { open = false; continue; }
      if (open) ctx.lineTo(x, y); else { ctx.moveTo(x, y); open = true; }
    }
    ctx.stroke();
  }
  ctx.setLineDash([]);
  if (layer.marker > 0) {
    for (let i = 0; i < xy.length; i += 2) {
      const x = xy[i], y = xy[i + 1];
      if (!(Number.isFinite(x) && Number.isFinite(y))) continue;
      ctx.beginPath();
      if (layer.symbol === "x") {
        const m = layer.marker;
        ctx.moveTo(x - m, y - m); ctx.lineTo(x + m, y + m); ctx.moveTo(x - m, y + m); ctx.lineTo(x + m, y - m);
        ctx.lineWidth = 2; ctx.stroke(); ctx.lineWidth = layer.width;
      } else if (layer.symbol === "s") {
        ctx.fillRect(x - layer.marker, y - layer.marker, 2 * layer.marker, 2 * layer.marker);
      } else {
        ctx.arc(x, y, layer.marker, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
  }
  ctx.globalAlpha = 1;
}

function legend(ctx, layers, x0, y0) {
  const named = layers.filter((l) => l.label && l.visible && l.pts.length > 0);
  ctx.font = SMALL;
  let y = y0;
  for (const l of named) {
    ctx.globalAlpha = Math.max(l.alpha, 0.5);
    ctx.strokeStyle = l.colour;
    ctx.fillStyle = l.colour;
    ctx.lineWidth = Math.min(l.width, 3);
    ctx.setLineDash(l.dash || []);
    if (l.kind === "line") {
      ctx.beginPath(); ctx.moveTo(x0, y); ctx.lineTo(x0 + 22, y); ctx.stroke();
    } else {
      ctx.beginPath(); ctx.arc(x0 + 11, y, Math.max(l.marker, 2), 0, 2 * Math.PI); ctx.fill();
    }
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
    ctx.fillStyle = TEXT;
    ctx.fillText(l.label, x0 + 28, y + 4);
    y += 15;
  }
}

// ------------------------------------------------------------------------------------------------ 3-D
/** The orthographic camera of a 3-D view: screen x and y of a point, in box-centred units. */
export function project(cam, x, y, z) {
  const ca = Math.cos(cam.azim), sa = Math.sin(cam.azim), ce = Math.cos(cam.elev), se = Math.sin(cam.elev);
  return [-sa * x + ca * y, -se * ca * x - se * sa * y + ce * z];
}

export function camera3d(view) {
  const [elev, azim] = view.camera || [25, -60];
  return { elev: (elev * Math.PI) / 180, azim: (azim * Math.PI) / 180, zoom: 1 };
}

function screen3d(view, cam) {
  const b = view.box;
  const c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2];
  const half = Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) / 2;
  const size = Math.min(view.width, view.height - 16);
  const s = (cam.zoom * 0.62 * size) / half;  // the box's corners may leave the view a little
  const ox = view.width / 2, oy = 16 + (view.height - 16) / 2;
  return (x, y, z) => {
    const [u, v] = project(cam, x - c[0], y - c[1], z - c[2]);
    return [ox + s * u, oy - s * v];
  };
}

function box3d(ctx, view, to) {
  const b = view.box;
  const corners = [];
  for (const x of [b[0], b[1]]) for (const y of [b[2], b[3]]) for (const z of [b[4], b[5]]) corners.push([x, y, z]);
  ctx.strokeStyle = GRID;
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let i = 0; i < 8; i++) for (let j = i + 1; j < 8; j++) {
    const d = [0, 1, 2].filter((k) => corners[i][k] !== corners[j][k]).length;
    if (d !== 1) continue;
    const [x0, y0] = to(...corners[i]);
    const [x1, y1] = to(...corners[j]);
    ctx.moveTo(x0, y0); ctx.lineTo(x1, y1);
  }
  ctx.stroke();
  // the floor grid (z = 0 where it is in the box), and ticks along three edges of the floor
  const z0 = b[4] <= 0 && b[5] >= 0 ? 0 : b[4];
  ctx.beginPath();
  for (const x of ticks(b[0], b[1], 4)) { const p = to(x, b[2], z0), q = to(x, b[3], z0); ctx.moveTo(...p); ctx.lineTo(...q); }
  for (const y of ticks(b[2], b[3], 4)) { const p = to(b[0], y, z0), q = to(b[1], y, z0); ctx.moveTo(...p); ctx.lineTo(...q); }
  ctx.stroke();
  ctx.fillStyle = "#666";
  ctx.font = SMALL;
  for (const x of ticks(b[0], b[1], 4)) { const [u, v] = to(x, b[2], b[4]); ctx.fillText(label(x), u - 8, v + 12); }
  for (const y of ticks(b[2], b[3], 4)) { const [u, v] = to(b[1], y, b[4]); ctx.fillText(label(y), u + 4, v + 10); }
  for (const z of ticks(b[4], b[5], 4)) { const [u, v] = to(b[0], b[3], z); ctx.fillText(label(z), u - 30, v + 4); }
  ctx.fillStyle = TEXT;
  ctx.font = FONT;
  const axis = (p, text) => { const [u, v] = to(...p); ctx.fillText(text, u, v); };
  const names = view.axes || ["x [mm]", "y [mm]", "z [mm]"];
  axis([(b[0] + b[1]) / 2, b[2] - 0.12 * (b[3] - b[2]), b[4]], names[0]);
  axis([b[1] + 0.12 * (b[1] - b[0]), (b[2] + b[3]) / 2, b[4]], names[1]);
  axis([b[0], b[3], b[5] + 0.05 * (b[5] - b[4])], names[2]);
}

export function draw3d(canvas, view, layers, cam) {
  const ctx = setup(canvas, view);
  const to = screen3d(view, cam);
  box3d(ctx, view, to);
  for (const layer of layers) {
    if (!layer.visible || layer.pts.length === 0) continue;
    const p = layer.pts;
    const xy = new Float64Array((p.length / 3) * 2);
    for (let i = 0, j = 0; i < p.length; i += 3, j += 2) {
      const [u, v] = to(p[i], p[i + 1], p[i + 2]);
      xy[j] = u; xy[j + 1] = v;
    }
    stroke(ctx, xy, layer);
  }
  title(ctx, view);
  legend(ctx, layers, 8, 30);
}

function title(ctx, view) {
  if (!view.title) return;
  ctx.fillStyle = TEXT;
  ctx.font = FONT;
  ctx.fillText(view.title, 8, 12);
}

// ------------------------------------------------------------------------------------------------ 2-D
export function draw2d(canvas, view, layers) {
  const ctx = setup(canvas, view);
  const m = { left: 58, right: 10, top: view.title ? 20 : 8, bottom: view.xlabel ? 36 : 18 };
  let [x0, x1] = view.xlim, [y0, y1] = view.ylim;
  let w = view.width - m.left - m.right, h = view.height - m.top - m.bottom;
  if (view.equal) {  // one mm is as long across as up: widen the shorter range
    const sx = w / (x1 - x0), sy = h / (y1 - y0);
    if (sx > sy) { const c = (x0 + x1) / 2, r = (w / sy) / 2; x0 = c - r; x1 = c + r; }
    else { const c = (y0 + y1) / 2, r = (h / sx) / 2; y0 = c - r; y1 = c + r; }
  }
  const X = (x) => m.left + ((x - x0) / (x1 - x0)) * w;
  const Y = (y) => m.top + h - ((y - y0) / (y1 - y0)) * h;
  ctx.strokeStyle = GRID;
  ctx.lineWidth = 1;
  ctx.font = SMALL;
  ctx.fillStyle = "#666";
  ctx.beginPath();
  for (const x of ticks(x0, x1, 5)) { ctx.moveTo(X(x), m.top); ctx.lineTo(X(x), m.top + h); ctx.fillText(label(x), X(x) - 10, m.top + h + 13); }
  ctx.textAlign = "right";
  for (const y of ticks(y0, y1, 4)) { ctx.moveTo(m.left, Y(y)); ctx.lineTo(m.left + w, Y(y)); ctx.fillText(label(y), m.left - 4, Y(y) + 4); }
  ctx.textAlign = "left";
  ctx.stroke();
  ctx.strokeStyle = EDGE;
  ctx.strokeRect(m.left, m.top, w, h);
  ctx.save();
  ctx.beginPath();
  ctx.rect(m.left, m.top, w, h);
  ctx.clip();
  for (const layer of layers) {
    if (!layer.visible || layer.pts.length === 0) continue;
    const p = layer.pts;
    const xy = new Float64Array(p.length);
    for (let i = 0; i < p.length; i += 2) { xy[i] = X(p[i]); xy[i + 1] = Y(p[i + 1]); }
    stroke(ctx, xy, layer);
  }
  ctx.restore();
  ctx.fillStyle = TEXT;
  ctx.font = FONT;
  if (view.xlabel) ctx.fillText(view.xlabel, m.left + w / 2 - 20, view.height - 6);
  if (view.ylabel) {
    ctx.save(); ctx.translate(12, m.top + h / 2); ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center"; ctx.font = SMALL;
    ctx.fillText(view.ylabel, 0, 0); ctx.restore();
  }
  title(ctx, view);
  legend(ctx, layers, m.left + 8, m.top + 12);
}
