// aerostat serve: what leaves the page — CSV and figure downloads, and the page's state as the
// CLI commands that compute the same (uses page.js's state).
"use strict";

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
