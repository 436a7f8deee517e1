// What a panel draws at once, before the kernel answers: the arm's chain and the 3-RRR legs from functions
// printed by sympy from kin's own derivations (`fk_js`), curves linear in a slider (a min-snap trajectory's in
// its waypoint), samples the kernel sent ahead (a trajectory's every instant), or a sphere moved by its sliders.
// One function per kind of `scene.preview`; each returns whether it drew (false: the page waits for the kernel).

/** Numbers of a trait as a Float64Array: a binary buffer as it came, or a list with null for NaN. */
export function floats(value) {
  if (value instanceof Float64Array) return value;
  if (value && value.buffer instanceof ArrayBuffer) {
    // a buffer of a comm message may start at any byte: copy where it is not aligned for float64
    const offset = value.byteOffset || 0, n = (value.byteLength || 0) / 8;
    return offset % 8 === 0 ? new Float64Array(value.buffer, offset, n) : new Float64Array(value.buffer.slice(offset, offset + 8 * n));
  }
  if (Array.isArray(value)) return Float64Array.from(value, (v) => (v === null ? NaN : v));
  return new Float64Array(0);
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

/** The drawn layer called `name` in any view (layers: per view, the layers drawn), or null. */
export function findLayer(layers, name) {
  for (const group of layers) for (const l of group) if (l.name === name) return l;
  return null;
}

/** A layer's points as the kernel sent them (a preview draws new arrays, not in them), or null. */
function sentPoints(scene, name) {
  for (const view of scene.views || []) for (const l of view.layers || []) if (l.name === name) return floats(l.pts);
  return null;
}

/** The preview's slider values in radians where it says a slider is in degrees (p.degrees: one flag for all,
 * or with perSlider one flag per slider). */
function pose(p, values, perSlider) {
  return p.sliders.map((name, k) => (((perSlider ? p.degrees[k] : p.degrees) ? Math.PI / 180 : 1) * values[name]));
}

function previewFk(p, { values, fk, layers }) {
  const q = pose(p, values, false);
  if (!q.every(Number.isFinite)) return false;
  const { chain, axes } = fkChain(fk, q, p.dims, p.frame_size);
  const links = findLayer(layers, p.chain);
  if (links) links.pts = chain;
  p.frames.forEach((name, k) => { const l = findLayer(layers, name); if (l) l.pts = axes[k]; });
  return true;
}

function previewIk(p, { values, fk, layers }) {
  const target = pose(p, values, true);
  const branch = `${values[p.shoulder]} ${values[p.elbow]}`;
  if (!target.every(Number.isFinite) || !(branch in p.signs)) return false;
  const got = ikChain(fk, target, values[p.shoulder] === "front" ? 1 : -1, p.signs[branch], p.dims, p.frame_size);
  if (!got.reaches) return false;  // out of reach: the kernel says by how much
  const drawn = [[p.chain, got.chain], ...p.frames.map((name, k) => [name, got.axes[k]]), [p.target, target.slice(0, 3)]];
  for (const [name, pts] of drawn) {
    const l = findLayer(layers, name);
    if (l) { l.pts = Float64Array.from(pts); l.alpha = 1; }  // a pose within reach is drawn opaque
  }
  return true;
}

function previewLegs(p, { values, fk, layers }) {
  const target = pose(p, values, true);
  const mode = values[p.mode];
  if (!target.every(Number.isFinite) || typeof mode !== "string" || mode.length !== 3) return false;
  const got = legsLayers(fk, target, [...mode].map((c) => (c === "+" ? 1 : -1)), p.dims);
  if (!got.reaches) return false;  // out of reach: the kernel says which leg fails and by how much
  for (const [name, pts] of Object.entries(got.layers)) {
    const l = findLayer(layers, name);
    if (l) { l.pts = pts; l.alpha = 1; }  // a pose the legs reach is drawn opaque (the kernel fades the others)
  }
  return true;
}

function previewLinear(p, { values, layers, scene }) {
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
    const l = findLayer(layers, name), base = sentPoints(scene, name);
    if (!l || !base) continue;
    const out = Float64Array.from(base);
    for (const [d, b] of terms) for (let k = 0; k < b.length; k++) out[2 * k + 1] += d * b[k];
    l.pts = out;
  }
  return true;
}

function previewSamples(p, { values, layers, model }) {
  const t = values[p.slider], data = model.get("samples") || {};
  if (!Number.isFinite(t) || data.key !== p.key) return false;
  const i = nearest(floats(data.times), t);
  for (const [name, spec] of Object.entries(data.layers)) {
    const l = findLayer(layers, name), pts = floats(spec.pts), k = 3 * spec.count;
    if (l) l.pts = pts.subarray(i * k, (i + 1) * k);
  }
  return true;
}

function previewSphere(p, { values, layers }) {
  const [cx, cy, cz, r] = p.sliders.map((name) => values[name]);
  if (![cx, cy, cz, r].every(Number.isFinite)) return false;
  const unit = floats(p.unit), out = new Float64Array(unit.length);
  for (let i = 0; i < unit.length; i += 3) { out[i] = cx + r * unit[i]; out[i + 1] = cy + r * unit[i + 1]; out[i + 2] = cz + r * unit[i + 2]; }
  const l = findLayer(layers, p.layer);
  if (l) l.pts = out;
  for (const name of p.fade || []) { const f = findLayer(layers, name); if (f) f.alpha = Math.min(f.alpha, 0.35); }
  return true;
}

// kind -> [the function, whether it needs the printed functions `fk_js`]
const PREVIEWS = new Map([
  ["fk", [previewFk, true]], ["ik", [previewIk, true]], ["legs", [previewLegs, true]],
  ["linear", [previewLinear, false]], ["samples", [previewSamples, false]], ["sphere", [previewSphere, false]],
]);

/** Draw the panel's preview into its layers; whether it drew. panel: {scene, values, layers, fk, model}. */
export function preview(panel) {
  const p = panel.scene.preview;
  if (!p || !PREVIEWS.has(p.kind)) return false;
  const [draw, needsFk] = PREVIEWS.get(p.kind);
  if (needsFk && !panel.fk) return false;
  return draw(p, panel);
}
