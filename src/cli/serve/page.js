// aerostat serve: the page. Plain JavaScript, no library: the parameter panel is built from
// /api/flags (the CLI's own flags), every answer comes from the JSON API (the CLI's documents),
// the charts are SVG drawn by charts.js; the design map is map.js, the downloads and the CLI
// commands exports.js (classic scripts sharing the page's globals; start() runs once all four
// have loaded).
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
