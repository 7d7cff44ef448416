// aerostat serve: the page. Plain JavaScript, no library: the parameter panel is built from
// /api/flags (the CLI's own flags), every answer comes from the JSON API (the CLI's documents),
// the charts are SVG drawn here.
"use strict";

// ---------------------------------------------------------------- the parameter panel

/** Panel groups by the configuration table a flag sets (/api/flags "table"); the rest go to "Numerics". */
const GROUPS = [
  ["Balloon", ["balloon"]],
  ["Tether", ["tether"]],
  ["Wind (power law) and site", ["wind", "site"]],
  ["Model", ["model"]],
];
/** The flags of the database: everything but the diameter (the database sweeps it). */
const SWEPT = new Set(["diameter_m"]);
/** Flags that are not design parameters of the map and queries. */
const NOT_DESIGN = new Set(["method"]);

const page = {
  flags: [],                 // from /api/flags
  windProfile: null,         // {name, text} of an uploaded profile table
  bodyTable: null,           // {name, text} of an uploaded body coefficient table
  tables: {},                // name → {columns, rows} for the CSV downloads
  ascent: null,              // the last ascent document
  answer: null,              // the last query answer
  map: null,                 // the last map document
  lastChange: null,          // performance.now() of the last parameter change
  timers: {},
  generation: 0,             // the latest parameter state: older answers are dropped
  mapGeneration: 0,          // the same for the design map and its answer
};

const $ = (id) => document.getElementById(id);

function status(text, bad = false) {
  const s = $("status");
  s.textContent = text;
  s.classList.toggle("bad", bad);
}

/** "Balloon diameter D [m] (Table 1: 5)." → {label: "Balloon diameter D", unit: "m"} */
function describe(flag) {
  let help = flag.help.replace(/\s*\((Table 1: )?[^()]*\)\.?$/, "").replace(/\s*\[default:[^\]]*\]\.?$/, "");
  const unit = (help.match(/\[([^\]]+)\]/) || [])[1] || "";
  const label = help.replace(/\s*\[[^\]]+\].*$/, "").replace(/\.$/, "");
  return { label, unit, table1: /Table 1/.test(flag.help) };
}

function buildPanel(flags) {
  const box = $("fields");
  box.textContent = "";
  const placed = new Set();
  const groups = GROUPS.map(([title, tables]) => [title, flags.filter((f) => tables.includes(f.table))]);
  groups.forEach(([, fs]) => fs.forEach((f) => placed.add(f.name)));
  groups.push(["Numerics", flags.filter((f) => !placed.has(f.name))]);
  for (const [title, fs] of groups) {
    if (!fs.length) continue;
    const set = document.createElement("fieldset");
    const legend = document.createElement("legend");
    legend.textContent = title;
    set.append(legend);
    let parent = set;
    if (title === "Numerics") {
      const details = document.createElement("details");
      const summary = document.createElement("summary");
      summary.textContent = "solver steps and tolerances";
      details.append(summary);
      set.append(details);
      parent = details;
    }
    for (const f of fs) parent.append(field(f));
    box.append(set);
  }
}

function field(f) {
  const { label, unit, table1 } = describe(f);
  const div = document.createElement("div");
  div.className = "field";
  const id = "p-" + f.name;
  const l = document.createElement("label");
  l.htmlFor = id;
  l.textContent = label + (unit ? ` [${unit}]` : "");
  let input;
  if (f.choices.length) {
    input = document.createElement("select");
    if (f.default == null) {
      // no default (e.g. --wind-format: detected from the file): not sent unless chosen
      const o = document.createElement("option");
      o.value = "";
      o.textContent = "(default)";
      input.append(o);
    }
    for (const c of f.choices) {
      const o = document.createElement("option");
      o.value = o.textContent = c;
      input.append(o);
    }
    input.value = f.default ?? "";
  } else {
    input = document.createElement("input");
    input.type = "text";
    input.inputMode = "decimal";
    input.autocomplete = "off";
    input.value = f.default ?? "";
    input.placeholder = f.default ?? "";
  }
  input.id = id;
  input.name = f.name;
  input.dataset.default = f.default ?? "";
  const hint = document.createElement("div");
  hint.className = "unit";
  hint.id = id + "-hint";
  hint.textContent = `${f.flag}` + (f.default != null ? ` · ${table1 ? "Table 1" : "default"}: ${f.default}` : "");
  const err = document.createElement("div");
  err.className = "err";
  err.id = id + "-err";
  err.setAttribute("role", "alert");
  input.setAttribute("aria-describedby", `${hint.id} ${err.id}`);
  input.addEventListener("input", changed);
  input.addEventListener("change", changed);
  div.append(l, input, hint, err);
  return div;
}

/** A number as the CLI reads it (Rust's f64 syntax, finite): "95e9", "-1.5", ".5". */
function isNumber(text) {
  return /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(text.trim()) && Number.isFinite(Number(text));
}

/** The panel's values that differ from their defaults, as query parameters; a field that is
 *  not a number is marked and null is returned. */
function designParams({ swept = false } = {}) {
  const params = [];
  let ok = true;
  for (const f of page.flags) {
    const input = $("p-" + f.name);
    const v = input.value.trim();
    const errBox = $("p-" + f.name + "-err");
    if (!f.choices.length && v !== "" && !isNumber(v)) {
      input.setAttribute("aria-invalid", "true");
      errBox.textContent = `${f.flag} = ${JSON.stringify(v)} is not a number`;
      ok = false;
      continue;
    }
    if (swept && (SWEPT.has(f.name) || NOT_DESIGN.has(f.name))) continue;
    if (v !== "" && v !== input.dataset.default) params.push([f.name, v]);
  }
  return ok ? params : null;
}

function clearFieldErrors() {
  for (const f of page.flags) {
    $("p-" + f.name).removeAttribute("aria-invalid");
    $("p-" + f.name + "-err").textContent = "";
  }
}

/** Put a server message on the field it is about — it names the flag (`--diameter-m`) or the
 *  configuration field (`balloon.diameter_m = -1 is invalid: …`); true if one was found. */
function showOnField(message) {
  const flag = message.match(/--([a-z0-9-]+)/);
  const field = message.match(/^([a-z]+\.[a-z0-9_]+) = /);
  const f = page.flags.find((f) => (flag && f.flag === "--" + flag[1]) || (field && f.config_field === field[1]));
  if (!f) return false;
  $("p-" + f.name).setAttribute("aria-invalid", "true");
  $("p-" + f.name + "-err").textContent = message;
  return true;
}

function value(name) {
  const input = $("p-" + name);
  return input ? input.value.trim() || input.dataset.default : undefined;
}

// ---------------------------------------------------------------- the API

class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

/** The endpoints a body table applies to (the model's sections; the map is the sphere's). */
const BODY_ENDPOINTS = new Set(["ascent", "profile", "envelope", "plot/ascent", "plot/envelope"]);

function query(params) {
  return params.map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v)}`).join("&");
}

/** GET (or POST with the wind profile as the body) /api/NAME?params → the JSON document. */
async function api(name, params, { body, wind = true } = {}) {
  const profile = wind && $("wind-kind-profile")?.checked && page.windProfile;
  let payload = body ?? (profile ? page.windProfile.text : undefined);
  // a lifting body's table goes to the model's own sections, never to the sphere's database:
  // as a part of a multipart body (a table of any length; the URL holds 8 KiB), with the wind
  // profile beside it
  if (page.bodyTable && BODY_ENDPOINTS.has(name)) {
    const form = new FormData();
    form.append("body_table", new Blob([page.bodyTable.text], { type: "text/csv" }), "body.csv");
    if (payload !== undefined) form.append("wind_profile", new Blob([payload], { type: "text/csv" }), "wind.csv");
    payload = form;
  }
  const started = performance.now();
  // same-origin only: the browser then marks every call Sec-Fetch-Site: same-origin (and a POST
  // with this server's Origin), which is what the server accepts (README, "Security")
  const init = { mode: "same-origin", credentials: "omit" };
  const r = await fetch(`/api/${name}?${query(params)}`, payload === undefined ? init : { ...init, method: "POST", body: payload });
  const text = await r.text();
  const doc = JSON.parse(text);
  if (!r.ok) throw new ApiError(r.status, doc.error || text);
  doc.__ms = performance.now() - started;
  return doc;
}

// ---------------------------------------------------------------- numbers

function fmt(v, digits = 4) {
  if (v === null || v === undefined) return "—";
  if (typeof v !== "number") return String(v);
  if (!Number.isFinite(v)) return "—";
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) return v.toExponential(3);
  if (a >= 1000) return v.toFixed(1);
  return Number(v.toPrecision(digits)).toString();
}

function summaryList(el, items) {
  el.textContent = "";
  for (const [label, v, unit, id] of items) {
    const div = document.createElement("div");
    const dt = document.createElement("dt");
    dt.textContent = label;
    const dd = document.createElement("dd");
    if (id) dd.id = id;
    dd.textContent = `${fmt(v)}${unit ? " " + unit : ""}`;
    if (typeof v === "number") dd.dataset.value = String(v);
    div.append(dt, dd);
    el.append(div);
  }
}

function table(el, columns, rows, { max = 200 } = {}) {
  el.textContent = "";
  const wrap = document.createElement("div");
  wrap.className = "table-wrap";
  const t = document.createElement("table");
  const head = t.createTHead().insertRow();
  for (const c of columns) {
    const th = document.createElement("th");
    th.scope = "col";
    th.textContent = c;
    head.append(th);
  }
  const body = t.createTBody();
  for (const row of rows.slice(0, max)) {
    const tr = body.insertRow();
    for (const c of columns) {
      const td = tr.insertCell();
      const v = row[c];
      td.textContent = typeof v === "number" ? fmt(v, 6) : v ?? "";
      if (typeof v !== "number") td.className = "text";
      if (c === "status") td.classList.add("status-" + v);
    }
  }
  wrap.append(t);
  el.append(wrap);
  if (rows.length > max) {
    const p = document.createElement("p");
    p.className = "hint";
    p.textContent = `${max} of ${rows.length} rows shown; the CSV download has them all.`;
    el.append(p);
  }
}

// ---------------------------------------------------------------- charts (SVG)

const SVG = "http://www.w3.org/2000/svg";
function el(name, attrs = {}, text) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function ticks(lo, hi, n = 6) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push(Number(t.toPrecision(12)));
  return out;
}

function extent(values, zero = false) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!Number.isFinite(lo)) return [0, 1];
  if (zero) lo = Math.min(lo, 0);
  if (hi === lo) hi = lo + 1;
  return [lo, hi];
}

/** A light outline behind a label, so it reads over lines and colour. */
const HALO = { stroke: "#fff", "stroke-width": 3, "stroke-linejoin": "round", "paint-order": "stroke" };

const COLOURS = ["#0b5cad", "#c0392b", "#1b7a1b", "#8e44ad", "#d35400"];

/**
 * A line chart in `figure`: series [{name, points: [[x, y]], colour, dash}], markers
 * [{x, y, label}]. Returns the scales, so callers can draw more.
 */
function lineChart(figure, { title, xLabel, yLabel, series, markers = [], equal = false, xRange, yRange, desc, size = [560, 360] }) {
  const [W, H] = size, m = { l: 68, r: 14, t: 30, b: 46 };
  const xs = series.flatMap((s) => s.points.map((p) => p[0]));
  const ys = series.flatMap((s) => s.points.map((p) => p[1]));
  let [x0, x1] = xRange || extent(xs, true);
  let [y0, y1] = yRange || extent(ys, true);
  y1 += (y1 - y0) * 0.04;
  if (equal) {
    const sx = (x1 - x0) / (W - m.l - m.r), sy = (y1 - y0) / (H - m.t - m.b);
    if (sx > sy) y1 = y0 + sx * (H - m.t - m.b); else x1 = x0 + sy * (W - m.l - m.r);
  }
  const X = (x) => m.l + ((x - x0) / (x1 - x0)) * (W - m.l - m.r);
  const Y = (y) => H - m.b - ((y - y0) / (y1 - y0)) * (H - m.t - m.b);
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "font-family": "sans-serif", "font-size": "12" });
  svg.append(el("title", {}, title), el("desc", {}, desc || `${yLabel} against ${xLabel}`));
  svg.append(el("rect", { x: 0, y: 0, width: W, height: H, fill: "#fff" }));
  svg.append(el("text", { x: m.l, y: 18, "font-size": "14", "font-weight": "bold" }, title));
  for (const t of ticks(x0, x1)) {
    svg.append(el("line", { x1: X(t), x2: X(t), y1: m.t, y2: H - m.b, stroke: "#eee" }));
    svg.append(el("text", { x: X(t), y: H - m.b + 16, "text-anchor": "middle" }, fmtTick(t)));
  }
  for (const t of ticks(y0, y1)) {
    svg.append(el("line", { x1: m.l, x2: W - m.r, y1: Y(t), y2: Y(t), stroke: "#eee" }));
    svg.append(el("text", { x: m.l - 6, y: Y(t) + 4, "text-anchor": "end" }, fmtTick(t)));
  }
  svg.append(el("rect", { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b, fill: "none", stroke: "#888" }));
  svg.append(el("text", { x: (m.l + W - m.r) / 2, y: H - 8, "text-anchor": "middle" }, xLabel));
  svg.append(el("text", { transform: `translate(16 ${(m.t + H - m.b) / 2}) rotate(-90)`, "text-anchor": "middle" }, yLabel));
  const clip = "clip-" + figure.id;
  const defs = el("defs");
  const cp = el("clipPath", { id: clip });
  cp.append(el("rect", { x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b }));
  defs.append(cp);
  svg.append(defs);
  const plot = el("g", { "clip-path": `url(#${clip})` });
  series.forEach((s, k) => {
    const d = s.points.filter((p) => Number.isFinite(p[0]) && Number.isFinite(p[1]))
      .map((p, i) => `${i ? "L" : "M"}${X(p[0]).toFixed(1)},${Y(p[1]).toFixed(1)}`).join("");
    plot.append(el("path", { d, fill: "none", stroke: s.colour || COLOURS[k % COLOURS.length], "stroke-width": s.width || 2, "stroke-dasharray": s.dash || "" }));
  });
  for (const mk of markers) {
    plot.append(el("circle", { cx: X(mk.x), cy: Y(mk.y), r: 5, fill: mk.colour || "#1b7a1b", stroke: "#fff" }));
    const right = X(mk.x) > 0.6 * W; // label to the left of a marker on the right
    if (mk.label) plot.append(el("text", { x: X(mk.x) + (right ? -8 : 8), y: Y(mk.y) - 8, "text-anchor": right ? "end" : "start", fill: mk.text || mk.colour || "#1b7a1b", "font-weight": "bold", ...HALO }, mk.label));
  }
  svg.append(plot);
  // legend, on a light box over the lines
  const longest = Math.max(0, ...series.map((s) => s.name.length));
  if (series.length) svg.append(el("rect", { x: m.l + 4, y: m.t + 3, width: 44 + 6.5 * longest, height: 16 * series.length + 4, fill: "#fff", "fill-opacity": 0.85, stroke: "#ccc" }));
  series.forEach((s, k) => {
    const y = m.t + 14 + 16 * k;
    svg.append(el("line", { x1: m.l + 10, x2: m.l + 34, y1: y - 4, y2: y - 4, stroke: s.colour || COLOURS[k % COLOURS.length], "stroke-width": 2, "stroke-dasharray": s.dash || "" }));
    svg.append(el("text", { x: m.l + 40, y }, s.name));
  });
  figure.replaceChildren(svg);
  return { X, Y, svg, x0, x1, y0, y1, margin: m, W, H };
}

function fmtTick(t) {
  const a = Math.abs(t);
  if (a >= 1e5 || (a < 1e-2 && a !== 0)) return t.toExponential(1);
  return String(Number(t.toPrecision(6)));
}

// ---------------------------------------------------------------- the ascent and the tether

function changed(event) {
  page.lastChange = performance.now();
  clearFieldErrors();
  const params = designParams();
  updateCli();
  if (!params) {
    status("A field is not a number: see the field marked in red.", true);
    return;
  }
  debounce("model", 200, refreshModel);
  if (event?.target?.name && !SWEPT.has(event.target.name) && !NOT_DESIGN.has(event.target.name)) debounce("map", 400, refreshMap);
}

function debounce(key, ms, f) {
  clearTimeout(page.timers[key]);
  page.timers[key] = setTimeout(f, ms);
}

async function refreshModel() {
  const params = designParams();
  if (!params) return;
  const generation = ++page.generation;
  const fired = performance.now();
  const started = page.lastChange ?? fired;
  try {
    const doc = await api("ascent", params);
    if (generation !== page.generation) return;
    clearFieldErrors();
    drawAscent(doc);
    await nextFrame();
    const ms = performance.now() - started;
    const t = $("ascent-timing");
    // after the change: the debounce (200 ms), the request, the drawing; after the request left
    t.dataset.ms = ms.toFixed(1);
    t.dataset.requestToRedrawMs = (performance.now() - fired).toFixed(1);
    t.dataset.serverMs = doc.__ms.toFixed(1);
    t.dataset.generation = String(generation);
    t.textContent = `redrawn ${ms.toFixed(0)} ms after the change: ${(performance.now() - fired).toFixed(0)} ms for the request and the drawing, ${doc.__ms.toFixed(0)} ms of it the server's answer`;
    status(`H_max = ${fmt(doc.summary.max_altitude_m)} m at L_max = ${fmt(doc.summary.max_length_m)} m (${doc.summary.method}, model ${doc.summary.model})`);
    await Promise.all([refreshTether(generation), refreshEnvelope(generation)]);
  } catch (e) {
    if (generation !== page.generation) return;
    report(e);
  }
}

function nextFrame() {
  return new Promise((r) => requestAnimationFrame(() => r()));
}

function report(e, box) {
  const message = e instanceof ApiError ? e.message : `the server did not answer (${e.message})`;
  if (!showOnField(message) && box) box.textContent = message;
  status(message, true);
}

function drawAscent(doc) {
  page.ascent = doc;
  const s = doc.summary, path = doc.path;
  summaryList($("ascent-summary"), [
    ["maximum altitude H_max", s.max_altitude_m, "m", "h-max"],
    ["at released length L_max", s.max_length_m, "m", "l-max"],
    ["drift there", s.drift_at_max_length_m, "m"],
    ["largest tension", s.max_tension_n, "N"],
    ["largest stress", s.max_stress_pa / 1e6, "MPa"],
    ["smallest safety factor", s.min_safety_factor, ""],
    ["no-wind H_max", s.no_wind_max_altitude_m, "m"],
    ["limited by", s.limit.replaceAll("_", " "), ""],
  ]);
  page.tables.ascent = { name: "ascent.csv", rows: path };
  lineChart($("fig-ascent-hx"), {
    title: "Altitude and drift", xLabel: "released tether length L [m]", yLabel: "[m]",
    series: [
      { name: "altitude H", points: path.map((r) => [r.tether_length_m, r.altitude_m]) },
      { name: "drift X", points: path.map((r) => [r.tether_length_m, r.drift_m]), dash: "6 3" },
    ],
    markers: [{ x: s.max_length_m, y: s.max_altitude_m, label: "H_max" }],
  });
  lineChart($("fig-ascent-tension"), {
    title: "Tether tension", xLabel: "released tether length L [m]", yLabel: "tension [N]",
    series: [
      { name: "at the balloon", points: path.map((r) => [r.tether_length_m, r.tension_top_n]) },
      { name: "at the winch", points: path.map((r) => [r.tether_length_m, r.tension_ground_n]), dash: "6 3" },
    ],
  });
  lineChart($("fig-ascent-stress"), {
    title: "Largest tether stress", xLabel: "released tether length L [m]", yLabel: "stress [MPa]",
    series: [{ name: "max stress", points: path.map((r) => [r.tether_length_m, r.stress_max_pa / 1e6]) }],
  });
  // plan view, north up: where the balloon goes as tether is paid out
  const last = path[path.length - 1] || { east_m: 0, north_m: 0 };
  lineChart($("fig-ascent-plan"), {
    title: "Ground track (plan view, north up)", xLabel: "east of the winch [m]", yLabel: "north of the winch [m]",
    series: [{ name: "balloon", points: path.map((r) => [r.east_m, r.north_m]) }],
    markers: [{ x: 0, y: 0, label: "winch" }, { x: last.east_m, y: last.north_m, label: "at L_max" }],
    equal: true, desc: "The balloon's position east and north of the winch as tether is paid out",
    ...planRanges(path.map((r) => [r.east_m, r.north_m])),
  });
  // the length slider runs to L_max
  const slider = $("length-slider");
  slider.max = String(Math.floor(s.max_length_m));
  slider.value = String(Math.min(Number($("length").value) || 0, s.max_length_m));
}

function tetherLength() {
  const v = $("length").value.trim();
  return isNumber(v) ? v : null;
}

async function refreshTether(generation) {
  const L = tetherLength();
  const err = $("length-err");
  err.textContent = "";
  $("length").removeAttribute("aria-invalid");
  if (L === null) {
    err.textContent = "The released length must be a number [m].";
    $("length").setAttribute("aria-invalid", "true");
    return;
  }
  const params = designParams();
  try {
    const doc = await api("profile", [["length_m", L], ...params]);
    if (generation !== undefined && generation !== page.generation) return;
    drawTether(doc);
  } catch (e) {
    if (e instanceof ApiError && e.message.includes("--length-m")) {
      err.textContent = e.message;
      $("length").setAttribute("aria-invalid", "true");
    } else report(e, err);
  }
}

function drawTether(doc) {
  const s = doc.summary, nodes = doc.nodes;
  summaryList($("tether-summary"), [
    ["altitude H", s.altitude_m, "m", "tether-h"],
    ["drift X", s.drift_m, "m", "tether-x"],
    ["east of the winch", s.east_m, "m", "tether-east"],
    ["north of the winch", s.north_m, "m", "tether-north"],
    ["bearing from the winch", s.bearing_deg, "° from north", "tether-bearing"],
    ["tension at the balloon", s.tension_top_n, "N"],
    ["tension at the winch", s.tension_ground_n, "N"],
    ["largest stress", s.stress_max_pa / 1e6, "MPa"],
    ["safety factor", s.safety_factor, ""],
    ["angle at the winch", (s.angle_ground_rad * 180) / Math.PI, "° from vertical"],
    ["stretched length", s.deformed_length_m, "m"],
  ]);
  page.tables.tether = { name: `tether-L${fmt(s.tether_length_m)}.csv`, rows: nodes };
  lineChart($("fig-tether-shape"), {
    title: `Tether at L = ${fmt(s.tether_length_m)} m`, xLabel: "drift downwind of the winch [m]", yLabel: "altitude [m]",
    series: [{ name: "tether", points: nodes.map((n) => [n.drift_m, n.altitude_m]) }],
    markers: [{ x: s.drift_m, y: s.altitude_m, label: "balloon" }], equal: true,
  });
  lineChart($("fig-tether-tension"), {
    title: "Tension along the tether", xLabel: "unstretched arc length from the balloon [m]", yLabel: "tension [N]",
    series: [{ name: "tension", points: nodes.map((n) => [n.arc_length_m, n.tension_n]) }],
  });
  const ground = nodes.map((n) => [n.east_m, n.north_m]);
  lineChart($("fig-tether-plan"), {
    title: "Tether seen from above (north up)", xLabel: "east of the winch [m]", yLabel: "north of the winch [m]",
    series: [{ name: "tether's ground projection", points: ground }],
    markers: [{ x: 0, y: 0, label: "winch" }, { x: s.east_m, y: s.north_m, label: "balloon" }],
    equal: true, desc: "The tether's ground projection from the balloon to the winch",
    ...planRanges(ground),
  });
}

/** Axis ranges for a plan view: both axes round the points and the winch, at least ±10 m. */
function planRanges(points) {
  const reach = Math.max(10, ...points.map(([e, n]) => Math.max(Math.abs(e), Math.abs(n)))) * 1.1;
  return { xRange: [-reach, reach], yRange: [-reach, reach] };
}

// ---------------------------------------------------------------- the design map

function targets() {
  const x = $("target-x").value.trim(), h = $("target-h").value.trim();
  return isNumber(x) && isNumber(h) ? [x, h] : null;
}

async function refreshMap() {
  const params = designParams({ swept: true });
  if (!params) return;
  const t = targets();
  const err = $("map-err");
  err.textContent = "";
  const generation = ++page.mapGeneration; // a later request's answer wins
  try {
    const map = await api("map", t ? [["x_m", t[0]], ["h_m", t[1]], ...params] : params);
    let answer = null;
    if (t) {
      try {
        answer = await api("query", [["x_m", t[0]], ["h_m", t[1]], ...params]);
      } catch (e) {
        if (!(e instanceof ApiError && e.status === 422)) throw e;
        err.textContent = e.message;
      }
    }
    if (generation !== page.mapGeneration) return;
    page.map = map;
    page.answer = answer;
    drawMap(map, answer);
    drawAnswer(answer);
  } catch (e) {
    if (generation === page.mapGeneration) err.textContent = e.message;
  }
}

/** A colour for v in [0, 1]: a blue-green-yellow ramp. */
function ramp(v) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.min(Math.max(v, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2), w = x - i;
  const c = stops[i].map((a, k) => Math.round(a + (stops[i + 1][k] - a) * w));
  return `rgb(${c})`;
}

function drawMap(map, answer) {
  const D = map.diameters_m, L = map.tether_length_m, Hg = map.altitude_m;
  const lTop = Math.max(...map.max_length_m.filter(Number.isFinite));
  const hTop = Math.max(...Hg.flat().filter(Number.isFinite));
  const target = map.target;
  const series = [{ name: "L_max(D): feasible below", points: D.map((d, i) => [d, map.max_length_m[i]]), colour: "#000" }];
  if (target) {
    series.push({ name: `X = ${target.drift_m} m`, points: [], colour: "#e8412c", width: 3 });
    series.push({ name: `H = ${target.altitude_m} m`, points: [], colour: "#00b7ff", width: 3 });
  }
  const markers = (answer?.solutions || []).map((s, k) => ({
    x: s.diameter_m, y: s.tether_length_m, colour: "#fff", text: "#000",
    label: `${k ? "also" : answer.status === "exact" ? "exact" : "nearest"}: D ${fmt(s.diameter_m)} m, L ${fmt(s.tether_length_m)} m`,
  }));
  const c = lineChart($("fig-map"), {
    title: `Design map (v_ref ${map.wind_speed_m_per_s} m/s, model ${map.model})`,
    xLabel: "balloon diameter D [m]", yLabel: "released tether length L [m]",
    series, markers, xRange: [D[0], D[D.length - 1]], yRange: [0, lTop], size: [860, 540],
    desc: "Altitude over diameter and tether length, with isolines of drift and altitude and the designs that meet the targets",
  });
  const g = el("g", { "clip-path": `url(#clip-fig-map)` });
  for (let i = 0; i + 1 < D.length; i++) {
    for (let j = 0; j + 1 < L[i].length; j++) {
      const v = [Hg[i][j], Hg[i + 1][j], Hg[i][j + 1], Hg[i + 1][j + 1]];
      if (!v.every(Number.isFinite)) continue;
      const p = [[D[i], L[i][j]], [D[i + 1], L[i + 1][j]], [D[i + 1], L[i + 1][j + 1]], [D[i], L[i][j + 1]]];
      g.append(el("polygon", { points: p.map(([d, l]) => `${c.X(d).toFixed(1)},${c.Y(l).toFixed(1)}`).join(" "), fill: ramp((v[0] + v[1] + v[2] + v[3]) / 4 / hTop), "stroke-width": 0.6 }));
      g.lastChild.setAttribute("stroke", g.lastChild.getAttribute("fill")); // no seams between cells
    }
  }
  const poly = (line) => line.map(([d, l], k) => `${k ? "L" : "M"}${c.X(d).toFixed(1)},${c.Y(l).toFixed(1)}`).join("");
  const iso = (set, stroke, dash, width, halo) => {
    for (const { level, lines } of set) for (const line of lines) {
      g.append(el("path", { d: poly(line), fill: "none", stroke, "stroke-width": width, "stroke-dasharray": dash }));
      if (line.length > 4) {
        const [d, l] = line[Math.floor(line.length / 2)];
        g.append(el("text", { x: c.X(d), y: c.Y(l) - 3, fill: stroke, "font-size": "11", "text-anchor": "middle", ...HALO, stroke: halo }, `${Number(level.toPrecision(6))} m`));
      }
    }
  };
  iso(map.isolines.altitude_m, "#fff", "", 1, "rgba(0,0,0,0.55)");
  iso(map.isolines.drift_m, "#111", "5 3", 1, "rgba(255,255,255,0.8)");
  if (target) {
    for (const line of target.drift_isolines) g.append(el("path", { d: poly(line), fill: "none", stroke: "#e8412c", "stroke-width": 3 }));
    for (const line of target.altitude_isolines) g.append(el("path", { d: poly(line), fill: "none", stroke: "#00b7ff", "stroke-width": 3 }));
  }
  // under the axes' lines and markers: after the background rect, before the plot group
  const plotGroup = c.svg.querySelector("g[clip-path]");
  c.svg.insertBefore(g, plotGroup);
  for (const mk of c.svg.querySelectorAll("circle")) { mk.setAttribute("stroke", "#000"); mk.setAttribute("stroke-width", "2"); }
  // a click (or Enter on the focused map: its centre, or the last click) picks targets
  const svg = c.svg;
  svg.setAttribute("tabindex", "0");
  svg.setAttribute("aria-label", "Design map: click a design, or press Enter, to take its drift and altitude as the targets");
  svg.style.cursor = "crosshair";
  svg.addEventListener("click", (e) => {
    const box = svg.getBoundingClientRect();
    const px = ((e.clientX - box.left) / box.width) * c.W, py = ((e.clientY - box.top) / box.height) * c.H;
    const d = c.x0 + ((px - c.margin.l) / (c.W - c.margin.l - c.margin.r)) * (c.x1 - c.x0);
    const l = c.y0 + ((c.H - c.margin.b - py) / (c.H - c.margin.t - c.margin.b)) * (c.y1 - c.y0);
    pick(d, l);
  });
  svg.addEventListener("keydown", (e) => {
    if (e.key !== "Enter" && e.key !== " ") return;
    e.preventDefault();
    const s = page.answer?.solutions?.[0];
    pick(s ? s.diameter_m : (c.x0 + c.x1) / 2, s ? s.tether_length_m : lTop / 3);
  });
}

/** The targets of the design (D, L): its drift and altitude on the model. */
async function pick(d, l) {
  const err = $("map-err");
  err.textContent = "";
  const params = designParams({ swept: true });
  if (!params || !(d > 0 && l >= 0)) return;
  try {
    const doc = await api("query", [["d_m", d.toFixed(4)], ["l_m", l.toFixed(2)], ...params]);
    const s = doc.solutions[0];
    $("target-x").value = s.drift_m.toFixed(1);
    $("target-h").value = s.altitude_m.toFixed(1);
    updateCli();
    await refreshMap();
  } catch (e) {
    err.textContent = `D = ${d.toFixed(3)} m, L = ${l.toFixed(0)} m: ${e.message}`;
  }
}

function drawAnswer(answer) {
  const box = $("answer");
  box.textContent = "";
  if (!answer) { page.tables.answer = null; return; }
  const s = answer.solutions[0];
  const p = document.createElement("p");
  p.innerHTML = "";
  const b = document.createElement("strong");
  b.className = "status-" + answer.status;
  b.textContent = answer.status === "exact" ? "Exact design" : `No exact design: the nearest feasible one, ${fmt(s.distance_m)} m from the targets`;
  p.append(b);
  box.append(p);
  const dl = document.createElement("dl");
  dl.className = "summary";
  summaryList(dl, [
    ["balloon diameter D", s.diameter_m, "m", "answer-d"],
    ["released length L", s.tether_length_m, "m", "answer-l"],
    ["drift X", s.drift_m, "m"],
    ["altitude H", s.altitude_m, "m"],
    ["tension at the balloon", s.tension_top_n, "N"],
    ["largest stress", s.stress_max_pa / 1e6, "MPa"],
    ["safety factor", s.safety_factor, ""],
  ]);
  box.append(dl);
  if (answer.solutions.length > 1) {
    const t = document.createElement("div");
    table(t, ["diameter_m", "tether_length_m", "drift_m", "east_m", "north_m", "altitude_m", "distance_m", "tension_top_n", "stress_max_pa", "safety_factor"], answer.solutions);
    box.append(t);
  }
  const use = document.createElement("button");
  use.type = "button";
  use.textContent = "Use this design above";
  use.addEventListener("click", () => {
    $("p-diameter_m").value = String(Number(s.diameter_m.toFixed(4)));
    $("length").value = String(Number(s.tether_length_m.toFixed(2)));
    changed({});
  });
  box.append(use);
  page.tables.answer = { name: "query.csv", rows: answer.solutions.map((r) => ({ status: answer.status, ...r })) };
}

// ---------------------------------------------------------------- the wind envelope and robust design

async function refreshEnvelope(generation) {
  const err = $("envelope-err");
  err.textContent = "";
  const L = tetherLength();
  const params = designParams();
  if (L === null || !params) return;
  const d = value("diameter_m");
  const rest = params.filter(([k]) => k !== "diameter_m" && k !== "wind_speed_m_per_s" && k !== "method");
  const wind = $("env-wind").value.trim(), samples = $("env-samples").value.trim();
  try {
    const doc = await api("envelope", [["d_m", d], ["l_m", L], ["wind_m_per_s", wind], ["samples", samples], ...rest]);
    if (generation !== undefined && generation !== page.generation) return;
    drawEnvelope(doc);
  } catch (e) {
    err.textContent = e.message;
  }
}

function drawEnvelope(doc) {
  const rows = doc.rows, w = doc.worst;
  summaryList($("envelope-summary"), [
    ["lowest altitude", w.min_altitude_m?.value, `m at ${fmt(w.min_altitude_m?.wind_speed_m_per_s)} m/s`, "env-min-h"],
    ["largest drift", w.max_drift_m?.value, `m at ${fmt(w.max_drift_m?.wind_speed_m_per_s)} m/s`],
    ["largest stress", w.max_stress_pa ? w.max_stress_pa.value / 1e6 : null, `MPa at ${fmt(w.max_stress_pa?.wind_speed_m_per_s)} m/s`],
    ["smallest safety factor", w.min_safety_factor?.value, `at ${fmt(w.min_safety_factor?.wind_speed_m_per_s)} m/s`],
    ["grounded at", rows.filter((r) => r.status === "grounded").length ? rows.filter((r) => r.status === "grounded").map((r) => fmt(r.wind_speed_m_per_s)).join(", ") : "no speed", rows.some((r) => r.status === "grounded") ? "m/s" : ""],
  ]);
  page.tables.envelope = { name: "envelope.csv", rows };
  lineChart($("fig-envelope-hx"), {
    title: `D = ${fmt(doc.design.diameter_m)} m, L = ${fmt(doc.design.tether_length_m)} m over the wind`,
    xLabel: "reference wind speed [m/s]", yLabel: "[m]",
    series: [
      { name: "altitude H", points: rows.map((r) => [r.wind_speed_m_per_s, r.altitude_m]) },
      { name: "drift X", points: rows.map((r) => [r.wind_speed_m_per_s, r.drift_m]), dash: "6 3" },
      { name: "H_max in that wind", points: rows.map((r) => [r.wind_speed_m_per_s, r.max_altitude_m]), colour: "#888", dash: "2 3" },
    ],
    markers: rows.filter((r) => r.status === "grounded").map((r) => ({ x: r.wind_speed_m_per_s, y: r.altitude_m, colour: "#b00020", label: "" })),
  });
  lineChart($("fig-envelope-tension"), {
    title: "Tension over the wind", xLabel: "reference wind speed [m/s]", yLabel: "tension [N]",
    series: [
      { name: "at the balloon", points: rows.map((r) => [r.wind_speed_m_per_s, r.tension_top_n]) },
      { name: "at the winch", points: rows.map((r) => [r.wind_speed_m_per_s, r.tension_ground_n]), dash: "6 3" },
    ],
  });
}

function robustParams() {
  const out = [];
  for (const input of $("robust-form").querySelectorAll("input, select")) {
    if (input.type === "checkbox") { if (input.checked) out.push([input.name, "true"]); continue; }
    const v = input.value.trim();
    if (v !== "" && !(input.name === "objective" && v === "diameter")) out.push([input.name, v]);
  }
  const params = designParams({ swept: true }) || [];
  return [...out, ...params.filter(([k]) => k !== "wind_speed_m_per_s")];
}

async function runRobust(event) {
  event.preventDefault();
  const err = $("robust-err"), box = $("robust-answer");
  err.textContent = "";
  box.textContent = "Searching (the first search over a new wind range builds its database: a few seconds)…";
  $("robust-run").disabled = true;
  try {
    const doc = await api("design", robustParams(), { wind: false });
    drawRobust(doc);
  } catch (e) {
    box.textContent = "";
    err.textContent = e.message;
  } finally {
    $("robust-run").disabled = false;
  }
  updateCli();
}

function drawRobust(doc) {
  const box = $("robust-answer");
  box.textContent = "";
  const p = document.createElement("p");
  const b = document.createElement("strong");
  b.className = "status-" + doc.status;
  b.textContent = doc.status === "feasible"
    ? `Every requirement holds at every wind of ${doc.winds_m_per_s[0]}–${doc.winds_m_per_s[doc.winds_m_per_s.length - 1]} m/s`
    : "No design meets every requirement: the least-violating one";
  p.append(b);
  box.append(p);
  const dl = document.createElement("dl");
  dl.className = "summary";
  summaryList(dl, [
    ["balloon diameter D", doc.design.diameter_m, "m", "robust-d"],
    ["released length L", doc.design.tether_length_m, "m", "robust-l"],
    ["binding", doc.binding.map((r) => `${r.requirement} at ${fmt(r.wind_speed_m_per_s)} m/s`).join("; ") || "none", ""],
  ]);
  box.append(dl);
  const t = document.createElement("div");
  table(t, ["requirement", "wind_speed_m_per_s", "value", "limit", "margin"], doc.worst);
  box.append(t);
  const use = document.createElement("button");
  use.type = "button";
  use.textContent = "Use this design above";
  use.addEventListener("click", () => {
    $("p-diameter_m").value = String(Number(doc.design.diameter_m.toFixed(4)));
    $("length").value = String(Number(doc.design.tether_length_m.toFixed(2)));
    const w = doc.winds_m_per_s;
    $("env-wind").value = `${w[0]}:${w[w.length - 1]}`;
    changed({});
  });
  box.append(use);
  page.tables.robust = { name: "design-worst.csv", rows: doc.worst.map((r) => ({ diameter_m: doc.design.diameter_m, tether_length_m: doc.design.tether_length_m, status: doc.status, ...r })) };
}

// ---------------------------------------------------------------- a site's climate

/** The climate form's parameters: the requirements and filters given (never the target, which
 *  only the design takes). */
function climateParams() {
  const out = [];
  for (const input of $("climate-form").querySelectorAll("input[name]")) {
    const v = input.value.trim();
    if (v !== "" && input.name !== "availability") out.push([input.name, v]);
  }
  return out;
}

/** POST the profiles to a figure endpoint; the SVG into `figure`. */
async function climateFigure(figure, name, params, body) {
  const r = await fetch(`/api/plot/${name}?${query(params)}`, { mode: "same-origin", credentials: "omit", method: "POST", body });
  figure.textContent = "";
  if (!r.ok) return;
  const img = document.createElement("img");
  img.alt = name === "climate" ? "the balloon's place in every profile, and histograms of altitude and drift" : "wind rose of the profiles";
  img.src = URL.createObjectURL(new Blob([await r.arrayBuffer()], { type: "image/svg+xml" }));
  img.style.maxWidth = "100%";
  figure.append(img);
}

async function runClimate(event, { design = false } = {}) {
  event?.preventDefault();
  const file = $("cl-file").files[0];
  const err = $("climate-err");
  err.textContent = "";
  if (!file) { err.textContent = "Choose the site's profiles first."; return; }
  const params = designParams({ swept: true });
  if (!params) return;
  const bytes = await file.arrayBuffer();
  // NOAA's station list, when chosen, goes beside the profiles as a part of a multipart body
  const stations = $("cl-stations").files[0];
  const list = stations ? await stations.arrayBuffer() : null;
  const body = () => {
    if (!list) return bytes;
    const form = new FormData();
    form.append("profiles", new Blob([bytes]), file.name);
    form.append("stations", new Blob([list], { type: "text/plain" }), stations.name);
    return form;
  };
  const design0 = params.filter(([k]) => !["wind_speed_m_per_s", "wind_profile", "veer_deg_per_km"].includes(k));
  $("climate-run").disabled = $("climate-design").disabled = true;
  try {
    let d = Number($("p-diameter_m").value || 5), l = Number($("length").value);
    if (design) {
      const target = $("cl-target").value.trim();
      const doc = await api("design", [["availability", target], ...climateParams(), ...design0], { body: body(), wind: false });
      d = doc.design.diameter_m; l = doc.design.tether_length_m;
      $("p-diameter_m").value = String(Number(d.toFixed(4)));
      $("length").value = String(Number(l.toFixed(2)));
    }
    const doc = await api("climate", [["d_m", String(d)], ["l_m", String(l)], ...climateParams(), ...design0], { body: body(), wind: false });
    const s = doc.summary;
    summaryList($("climate-summary"), [
      ["balloon diameter D", d, "m", "climate-d"],
      ["released length L", l, "m", "climate-l"],
      ["availability", s.availability === null ? null : 100 * s.availability, "%", "climate-availability"],
      ["profiles used / skipped", `${s.profiles - s.skipped} / ${s.skipped}`, ""],
      ["altitude p5 / p50 / p95", s.altitude_m ? `${fmt(s.altitude_m.p5)} / ${fmt(s.altitude_m.p50)} / ${fmt(s.altitude_m.p95)}` : "—", "m"],
      ["drift p5 / p50 / p95", s.drift_m ? `${fmt(s.drift_m.p5)} / ${fmt(s.drift_m.p50)} / ${fmt(s.drift_m.p95)}` : "—", "m"],
      ["lost to", s.lost_to.map((x) => `${x.requirement} ${fmt(100 * x.share, 3)} %`).join("; ") || "nothing", ""],
    ]);
    page.tables.climate = { name: file.name.replace(/\.[a-z]+$/i, "") + "-climate.csv", rows: doc.rows };
    await Promise.all([
      climateFigure($("fig-climate"), "climate", [["d_m", String(d)], ["l_m", String(l)], ...climateParams(), ...design0], body()),
      climateFigure($("fig-windrose"), "windrose", [["height_m", String(Math.max(10, Math.round(s.altitude_m ? s.altitude_m.p50 : 500)))], ...climateParams().filter(([k]) => k === "months" || k === "hours")], body()),
    ]);
    if (design) changed({});
  } catch (e) {
    err.textContent = e.message;
  } finally {
    $("climate-run").disabled = $("climate-design").disabled = !$("cl-file").files.length;
  }
  updateCli();
}

// ---------------------------------------------------------------- the batch

async function runBatch() {
  const file = $("batch-file").files[0];
  const err = $("batch-err");
  err.textContent = "";
  if (!file) { err.textContent = "Choose a CSV target list first."; return; }
  const params = designParams({ swept: true });
  if (!params) return;
  $("batch-run").disabled = true;
  try {
    const rows = await api("batch", params, { body: await file.text(), wind: false });
    const list = Array.isArray(rows) ? rows : [];
    const columns = list.length ? Object.keys(list[0]) : [];
    table($("batch-result"), columns, list);
    const bad = list.filter((r) => r.status === "error").length;
    const p = document.createElement("p");
    p.id = "batch-count";
    p.dataset.rows = String(list.length);
    p.textContent = `${list.length} rows: ${list.filter((r) => r.status === "exact").length} exact, ${list.filter((r) => r.status === "nearest").length} nearest, ${list.filter((r) => r.status === "infeasible").length} infeasible, ${bad} in error.`;
    $("batch-result").prepend(p);
    page.tables.batch = { name: file.name.replace(/\.csv$/i, "") + "-results.csv", rows: list };
  } catch (e) {
    err.textContent = e.message;
  } finally {
    $("batch-run").disabled = false;
  }
  updateCli();
}

// ---------------------------------------------------------------- downloads

function csv(rows) {
  if (!rows.length) return "";
  const columns = Object.keys(rows[0]);
  const cell = (v) => {
    if (v === null || v === undefined) return "";
    const s = String(v);
    return /[",\n]/.test(s) ? `"${s.replaceAll('"', '""')}"` : s;
  };
  return [columns.join(","), ...rows.map((r) => columns.map((c) => cell(r[c])).join(","))].join("\n") + "\n";
}

function save(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

function svgText(figure) {
  const svg = figure.querySelector("svg");
  if (!svg) return null;
  const copy = svg.cloneNode(true);
  copy.setAttribute("xmlns", SVG);
  copy.setAttribute("width", svg.viewBox.baseVal.width);
  copy.setAttribute("height", svg.viewBox.baseVal.height);
  return new XMLSerializer().serializeToString(copy);
}

async function savePng(figure, name) {
  const text = svgText(figure);
  if (!text) return;
  const img = new Image();
  const url = URL.createObjectURL(new Blob([text], { type: "image/svg+xml" }));
  await new Promise((ok, fail) => { img.onload = ok; img.onerror = fail; img.src = url; });
  const svg = figure.querySelector("svg");
  const scale = 2, canvas = document.createElement("canvas");
  canvas.width = svg.viewBox.baseVal.width * scale;
  canvas.height = svg.viewBox.baseVal.height * scale;
  const ctx = canvas.getContext("2d");
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  URL.revokeObjectURL(url);
  canvas.toBlob((blob) => save(name, blob), "image/png");
}

function buildDownloads() {
  for (const box of document.querySelectorAll(".downloads")) {
    const name = box.dataset.table;
    if (name) {
      const b = document.createElement("button");
      b.type = "button";
      b.id = `download-${name}-csv`;
      b.textContent = `Download the ${name === "answer" ? "answer" : name} table (CSV)`;
      b.addEventListener("click", () => {
        const t = page.tables[name];
        if (!t || !t.rows.length) { status(`No ${name} table yet.`, true); return; }
        save(t.name, new Blob([csv(t.rows)], { type: "text/csv" }));
      });
      box.append(b);
    }
    for (const id of (box.dataset.figures || "").split(" ").filter(Boolean)) {
      for (const kind of ["svg", "png"]) {
        const b = document.createElement("button");
        b.type = "button";
        b.textContent = `${id.replace("fig-", "")}.${kind}`;
        b.setAttribute("aria-label", `Download the figure ${id.replace("fig-", "")} as ${kind.toUpperCase()}`);
        b.addEventListener("click", () => {
          const figure = $(id);
          if (kind === "svg") {
            const text = svgText(figure);
            if (text) save(`${id.replace("fig-", "")}.svg`, new Blob([text], { type: "image/svg+xml" }));
          } else savePng(figure, `${id.replace("fig-", "")}.png`);
        });
        box.append(b);
      }
    }
  }
}

// ---------------------------------------------------------------- the page as CLI commands

function shellWord(v) {
  return /^[A-Za-z0-9_.:,+\-\/=]+$/.test(v) ? v : `'${v.replaceAll("'", "'\\''")}'`;
}

function flags(params) {
  return params.map(([k, v]) => (v === "true" ? `--${k.replaceAll("_", "-")}` : `--${k.replaceAll("_", "-")} ${shellWord(v)}`)).join(" ");
}

function updateCli() {
  const params = designParams() || [];
  const swept = params.filter(([k]) => !SWEPT.has(k) && !NOT_DESIGN.has(k));
  const wind = $("wind-kind-profile")?.checked && page.windProfile ? [["wind_profile", page.windProfile.name]] : [];
  const L = tetherLength() ?? "1000";
  const body = page.bodyTable ? [["body", page.bodyTable.name]] : [];
  const lines = [
    `aerostat ascent ${flags([...params, ...wind, ...body])} --out ascent.csv`,
    `aerostat plot ascent ${flags([...params, ...wind, ...body])} -o ascent.svg`,
    `aerostat profile --length-m ${L} ${flags([...params, ...wind, ...body])} --out tether.csv`,
  ];
  if (page.bodyTable) lines.push(`aerostat plot trim ${flags([...params, ...body])} -o trim.svg`);
  const t = targets();
  if (t) {
    lines.push(`aerostat query --x-m ${t[0]} --h-m ${t[1]} ${flags([...swept, ...wind])}`);
    lines.push(`aerostat plot query --x-m ${t[0]} --h-m ${t[1]} ${flags([...swept, ...wind])} -o query.svg`);
  }
  const envRest = params.filter(([k]) => k !== "diameter_m" && k !== "wind_speed_m_per_s" && k !== "method");
  lines.push(`aerostat envelope --d-m ${value("diameter_m")} --l-m ${L} --wind-m-per-s ${shellWord($("env-wind").value.trim())} --samples ${$("env-samples").value.trim()} ${flags([...envRest, ...wind, ...body])} -o envelope.csv`);
  lines.push(`aerostat design ${flags(robustParams())}`);
  if (page.tables.climate) {
    const list = $("cl-stations").files[0];
    const set = shellWord($("cl-file").files[0]?.name ?? "profiles.txt") + (list ? ` --stations ${shellWord(list.name)}` : "");
    const rest = swept.filter(([k]) => !["wind_speed_m_per_s", "veer_deg_per_km"].includes(k));
    lines.push(`aerostat climate --profiles ${set} --d-m ${value("diameter_m")} --l-m ${L} ${flags([...climateParams(), ...rest])} -o ${page.tables.climate.name}`);
    lines.push(`aerostat design --profiles ${set} --availability ${shellWord($("cl-target").value.trim())} ${flags([...climateParams(), ...rest])}`);
  }
  if (page.tables.batch) lines.push(`aerostat batch ${page.tables.batch.name.replace("-results", "")} ${flags([...swept])} -o ${page.tables.batch.name}`);
  $("cli-commands").textContent = lines.map((l) => l.replace(/\s+/g, " ").trim()).join("\n");
}

async function copyCli() {
  const text = $("cli-commands").textContent;
  try {
    await navigator.clipboard.writeText(text);
    status("The commands are on the clipboard.");
  } catch {
    const range = document.createRange();
    range.selectNodeContents($("cli-commands"));
    const sel = getSelection();
    sel.removeAllRanges();
    sel.addRange(range);
    status("Selected: press Ctrl+C to copy.");
  }
}

// ---------------------------------------------------------------- start

async function start() {
  try {
    page.flags = await (await fetch("/api/flags", { mode: "same-origin", credentials: "omit" })).json();
  } catch (e) {
    status(`Cannot reach the server: ${e.message}`, true);
    return;
  }
  buildPanel(page.flags);
  document.querySelector('input[name="wind-kind"][value="profile"]').id = "wind-kind-profile";
  for (const r of document.querySelectorAll('input[name="wind-kind"]')) {
    r.addEventListener("change", () => {
      $("wind-upload").hidden = !$("wind-kind-profile").checked;
      changed({ target: { name: "wind_profile" } });
    });
  }
  $("wind-file").addEventListener("change", async () => {
    const f = $("wind-file").files[0];
    page.windProfile = f ? { name: f.name, text: await f.text() } : null;
    $("wind-file-info").textContent = f ? `${f.name}: ${page.windProfile.text.trim().split("\n").length - 1} rows` : "No file chosen: the power law is used.";
    changed({ target: { name: "wind_profile" } });
  });
  $("body-file").addEventListener("change", async () => {
    const f = $("body-file").files[0];
    page.bodyTable = f ? { name: f.name, text: await f.text() } : null;
    $("body-file-info").textContent = f
      ? `${f.name}: a lifting body (the diameter is its equivalent-sphere diameter); the design map stays the sphere's database.`
      : "No file chosen: the sphere.";
    changed({ target: { name: "body" } });
  });
  $("reset").addEventListener("click", () => {
    for (const f of page.flags) $("p-" + f.name).value = f.default ?? "";
    changed({ target: { name: "all" } });
  });
  let lengthTimer;
  $("length").addEventListener("input", () => { updateCli(); clearTimeout(lengthTimer); lengthTimer = setTimeout(() => { refreshTether(); refreshEnvelope(); }, 200); });
  $("length-slider").addEventListener("input", () => { $("length").value = $("length-slider").value; updateCli(); clearTimeout(lengthTimer); lengthTimer = setTimeout(() => { refreshTether(); refreshEnvelope(); }, 60); });
  for (const id of ["env-wind", "env-samples"]) $(id).addEventListener("input", () => { updateCli(); debounce("env", 300, () => refreshEnvelope()); });
  for (const id of ["target-x", "target-h"]) {
    $(id).addEventListener("input", updateCli);
    $(id).addEventListener("keydown", (e) => { if (e.key === "Enter") refreshMap(); });
  }
  $("find").addEventListener("click", refreshMap);
  $("robust-form").addEventListener("submit", runRobust);
  $("robust-form").addEventListener("input", updateCli);
  $("cl-file").addEventListener("change", () => { $("climate-run").disabled = $("climate-design").disabled = !$("cl-file").files.length; });
  $("climate-form").addEventListener("submit", runClimate);
  $("climate-design").addEventListener("click", (e) => runClimate(e, { design: true }));
  $("batch-file").addEventListener("change", () => { $("batch-run").disabled = !$("batch-file").files.length; });
  $("batch-run").addEventListener("click", runBatch);
  $("batch-example").addEventListener("click", () => save("targets.csv", new Blob(["id,drift_m,altitude_m,diameter_m,tether_length_m\npaper-a,4000,4000,,\npaper-b,2000,1500,,\npaper-c,150,,,267\npaper-d,,4000,8,\n"], { type: "text/csv" })));
  $("cli-copy").addEventListener("click", copyCli);
  buildDownloads();
  updateCli();
  status("Computing the ascent…");
  page.lastChange = performance.now();
  await refreshModel();
  await refreshMap();
}

document.addEventListener("DOMContentLoaded", start);
