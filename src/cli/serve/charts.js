// aerostat serve: numbers, tables and the SVG charts every section draws with (loaded before
// page.js; plain functions, no state).
"use strict";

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
