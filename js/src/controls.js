// The panel's controls, drawn and owned by the page: sliders (a track and a box to type into), choices,
// toggles and buttons. A control reports every change with onChange(name, value, final): `final` is false
// while a track is being dragged and true when the hand lets go (or a key, a click, a typed value).

const KEYS = { ArrowRight: 1, ArrowUp: 1, ArrowLeft: -1, ArrowDown: -1, PageUp: 10, PageDown: -10 };

function row(labelText) {
  const div = document.createElement("div");
  div.className = "kin-row";
  const label = document.createElement("span");
  label.className = "kin-label";
  label.textContent = labelText;
  div.append(label);
  return div;
}

function digits(step) {
  return Math.max(0, -Math.floor(Math.log10(step))) + 2;
}

function slider(spec, onChange) {
  const div = row(`${spec.label} [${spec.unit}]`);
  const track = document.createElement("input");
  track.type = "range";
  track.className = "kin-track";
  const box = document.createElement("input");
  box.type = "number";
  box.className = "kin-box";
  const limits = (s) => {
    for (const el of [track, box]) { el.min = s.min; el.max = s.max; el.step = s.step; }
    spec = s;
  };
  limits(spec);
  const clamp = (v) => Math.min(Math.max(v, spec.min), spec.max);
  const show = (v) => {
    if (!Number.isFinite(v)) return;  // NaN (a typed non-number) stays for the kernel to explain
    track.value = v;
    if (document.activeElement !== box) box.value = +v.toFixed(digits(spec.step));
  };
  const fromTrack = (final) => {
    const v = +track.value;
    box.value = +v.toFixed(digits(spec.step));
    onChange(spec.name, v, final);
  };
  track.addEventListener("input", () => fromTrack(false));
  track.addEventListener("change", () => fromTrack(true));
  track.addEventListener("keydown", (event) => {
    // the page handles the keys itself (JupyterLab's shortcuts would take the arrows otherwise)
    let v = +track.value;
    if (event.key in KEYS) v = clamp(v + KEYS[event.key] * spec.step);
    else if (event.key === "Home") v = spec.min;
    else if (event.key === "End") v = spec.max;
    else return;
    event.preventDefault();
    event.stopPropagation();
    v = +(spec.min + Math.round((v - spec.min) / spec.step) * spec.step).toFixed(digits(spec.step));
    show(v);
    onChange(spec.name, v, true);
  });
  box.addEventListener("change", () => {
    const v = box.value === "" ? NaN : +box.value;
    const sent = Number.isFinite(v) ? clamp(v) : NaN;
    if (Number.isFinite(sent)) show(sent);
    onChange(spec.name, sent, true);
  });
  box.addEventListener("keydown", (event) => event.stopPropagation());
  div.append(track, box);
  return { el: div, show, limits, track };
}

function toggles(spec, onChange) {
  const div = row(spec.label);
  const group = document.createElement("span");
  group.className = "kin-toggles";
  const buttons = spec.options.map((option) => {
    const b = document.createElement("button");
    b.type = "button";
    b.textContent = option;
    b.addEventListener("click", () => { show(option); onChange(spec.name, option, true); });
    group.append(b);
    return b;
  });
  const show = (v) => buttons.forEach((b, i) => b.classList.toggle("kin-on", spec.options[i] === v));
  div.append(group);
  return { el: div, show, limits: () => {} };
}

function toggle(spec, onChange, parent) {
  const b = document.createElement("button");
  b.type = "button";
  b.className = "kin-toggle";
  b.textContent = spec.label;
  b.title = spec.tooltip || "";
  b.disabled = !!spec.disabled;
  let value = false;
  const show = (v) => { value = !!v; b.classList.toggle("kin-on", value); b.setAttribute("aria-pressed", String(value)); };
  b.addEventListener("click", () => { show(!value); onChange(spec.name, value, true); });
  parent.append(b);
  return { el: b, show, limits: () => {} };
}

function dropdown(spec, onChange) {
  const div = row(spec.label);
  const select = document.createElement("select");
  select.className = "kin-select";
  for (const option of spec.options) {
    const o = document.createElement("option");
    o.value = o.textContent = option;
    select.append(o);
  }
  select.addEventListener("change", () => onChange(spec.name, select.value, true));
  select.addEventListener("keydown", (event) => event.stopPropagation());
  div.append(select);
  return { el: div, show: (v) => { select.value = v; }, limits: () => {} };
}

/** Build the controls of `specs` into `parent`; returns name -> {show(value), limits(spec)}. */
export function buildControls(parent, specs, onChange) {
  const made = {};
  let toggleRow = null;
  for (const spec of specs) {
    if (spec.kind === "toggle") {
      if (!toggleRow) { toggleRow = row("show"); parent.append(toggleRow); }
      made[spec.name] = toggle(spec, onChange, toggleRow);
      continue;
    }
    const make = { slider, toggles, dropdown }[spec.kind];
    if (!make) continue;
    made[spec.name] = make(spec, onChange);
    parent.append(made[spec.name].el);
  }
  // on every control itself, not only on the panel's root: Notebook 7's shortcut matcher stops at the first
  // element its selector matches (the focused control, ":focus" in command mode) before it looks further up
  for (const el of parent.querySelectorAll("input, select, button")) el.setAttribute("data-lm-suppress-shortcuts", "true");
  return made;
}
