// aerostat serve: the design map — the (D, L) plane from /api/map, the targets' isolines, the
// answer of a query, a design picked on the map (uses page.js's state and charts.js).
"use strict";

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
