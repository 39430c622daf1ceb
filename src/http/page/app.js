// ridespec's page: upload a profile, show the summary, the charts and the downloads.
// Plain JavaScript; it talks to this service only.
"use strict";

const $ = (id) => document.getElementById(id);
// The continuous IRI is computed only when asked (every CONTINUOUS_STEP_M metres), the speed
// sweep only for a range of speeds (the "Speed sweep" field, which replaces the listed speeds in
// the requests that draw or tabulate it): what each table and chart adds to the form's query.
const CONTINUOUS_STEP_M = "1";
const TABLES = ["psd", "bands", "iri_segments", "continuous_iri", "localized_roughness", "responses", "speed_sweep"];
const CHARTS = [
  ["psd", "Road PSD and ISO 8608 classes"],
  ["iri", "Segment IRI"],
  ["continuous_iri", "Continuous IRI and localized roughness"],
  ["inertance", "Inertance per speed"],
  ["acceleration", "Acceleration PSD per speed"],
  ["speed_sweep", "Comfort and DLC against speed"],
];
let file = null;
const urls = [];

function fmt(v, digits = 3) {
  if (v === null || v === undefined) return "–";
  if (v !== 0 && (Math.abs(v) < 1e-3 || Math.abs(v) >= 1e5)) return v.toExponential(2);
  return Number(v.toPrecision(digits + 1)).toString();
}

function row(tbody, cells) {
  const tr = document.createElement("tr");
  cells.forEach((c, i) => {
    const el = document.createElement(i === 0 ? "th" : "td");
    el.textContent = c;
    if (i > 0) el.className = "num";
    tr.appendChild(el);
  });
  tbody.appendChild(tr);
  return tr;
}

function showProblem(p) {
  $("problem").hidden = false;
  $("problem-title").textContent = p.title || "Error";
  $("problem-detail").textContent = p.detail || "";
  $("problem-field").textContent = p.field ? "Field: " + p.field : "";
}

async function problemOf(res) {
  try {
    return await res.json();
  } catch (_) {
    return { title: res.status + " " + res.statusText, detail: "The server answered without a problem detail." };
  }
}

// The form's options as a query; `extra` adds or, with null, removes parameters.
function query(extra) {
  const q = new URLSearchParams();
  for (const id of ["spacing", "units", "speeds", "vehicle", "segment", "threshold"]) {
    const el = $(id);
    const v = el.value.trim();
    if (v !== "") q.set(el.name, v);
  }
  for (const [k, v] of Object.entries(extra || {})) {
    if (v === null) q.delete(k);
    else q.set(k, v);
  }
  return q.toString();
}

// What a table or chart of `name` adds to the query; null when the form does not allow it.
function needs(name) {
  if (name === "continuous_iri") return { iri_continuous_m: CONTINUOUS_STEP_M };
  if (name === "speed_sweep") {
    const range = $("sweep").value.trim();
    return range === "" ? null : { speeds: range, speeds_kmh: null };
  }
  return {};
}

function post(path, extra, accept) {
  const headers = { "Content-Type": "text/plain" };
  if (accept) headers.Accept = accept;
  return fetch(path + "?" + query(extra), { method: "POST", headers, body: file });
}

async function loadPresets() {
  const sel = $("vehicle");
  try {
    const res = await fetch("/v1/vehicle/presets");
    if (!res.ok) throw new Error(res.status);
    for (const p of await res.json()) {
      const o = document.createElement("option");
      o.value = p.name;
      o.textContent = p.name;
      o.title = p.description;
      sel.appendChild(o);
    }
  } catch (e) {
    const o = document.createElement("option");
    o.value = "";
    o.textContent = "default";
    sel.appendChild(o);
  }
}

function setFile(f) {
  file = f;
  $("drop-text").textContent = f ? f.name + " (" + Math.ceil(f.size / 1024) + " KiB)" : "Choose or drop a profile file";
}

function summary(report) {
  const road = $("road").tBodies[0];
  road.replaceChildren();
  const p = report.profile;
  row(road, ["Profile", p.samples + " samples, " + fmt(p.length_m, 4) + " m at " + p.spacing_m + " m"]);
  const iri = report.iri;
  if (iri.tracks.length > 1) {
    iri.tracks.forEach((t, i) => row(road, ["IRI track " + (i + 1) + " (m/km)", fmt(t.m_per_km)]));
    row(road, ["MRI (m/km)", fmt(iri.mri_m_per_km)]).id = "iri";
    if (iri.hri) row(road, ["HRI (m/km)", fmt(iri.hri.m_per_km)]);
  } else {
    row(road, ["IRI (m/km)", iri.m_per_km.toFixed(2)]).id = "iri";
  }
  const iso = report.iso8608;
  if (iso) {
    row(road, ["ISO 8608 class", iso.class]).id = "class";
    row(road, ["G_d(n0) (m³)", fmt(iso.gd_n0_m3)]);
  } else {
    row(road, ["ISO 8608 class", "none (see warnings)"]).id = "class";
  }
  const modes = $("modes").tBodies[0];
  modes.replaceChildren();
  for (const m of report.modes) row(modes, [m.label, fmt(m.natural_frequency_hz), fmt(m.damping_ratio)]);
  const speeds = $("speeds-table").tBodies[0];
  speeds.replaceChildren();
  for (const r of report.responses) {
    const c = r.comfort || {};
    const load = r.tyre_load || { front: {}, rear: {} };
    const reaction = (c.reactions || []).map((x) => x.replace(/_/g, " ")).join(" / ") || "–";
    row(speeds, [String(r.speed_kmh), fmt(r.vertical_acceleration_rms_m_s2), fmt(r.pitch_acceleration_rms_rad_s2),
      fmt(c.weighted_vertical_rms_m_s2), fmt(c.vibration_total_value_m_s2), reaction,
      fmt(load.front.dlc), fmt(load.rear.dlc)]).cells[5].className = "";
  }
  $("warnings").textContent = report.warnings.length ? "Warnings: " + report.warnings.join("; ") : "";
}

function downloads(jsonText, base) {
  const box = $("downloads");
  box.replaceChildren();
  const json = document.createElement("a");
  const url = URL.createObjectURL(new Blob([jsonText], { type: "application/json" }));
  urls.push(url);
  json.href = url;
  json.download = base + ".json";
  json.textContent = "Report (JSON)";
  box.appendChild(json);
  for (const t of TABLES) {
    const a = document.createElement("a");
    a.href = "#";
    a.textContent = t + ".csv";
    a.dataset.table = t;
    const extra = needs(t);
    if (extra === null) {
      a.className = "off";
      a.title = "Give a speed sweep (from:to:step) above for this table";
      a.addEventListener("click", (ev) => ev.preventDefault());
      box.appendChild(a);
      continue;
    }
    a.addEventListener("click", async (ev) => {
      ev.preventDefault();
      $("problem").hidden = true;
      try {
        const res = await post("/v1/analyses", { ...extra, table: t }, "text/csv");
        if (!res.ok) return showProblem(await problemOf(res));
        const link = document.createElement("a");
        const url = URL.createObjectURL(await res.blob());
        urls.push(url);
        link.href = url;
        link.download = base + "-" + t + ".csv";
        link.click();
      } catch (e) {
        showProblem({ title: "Download failed", detail: String(e) });
      }
    });
    box.appendChild(a);
  }
}

async function charts(base) {
  const box = $("charts");
  box.replaceChildren();
  await Promise.all(CHARTS.map(async ([kind, caption]) => {
    const fig = document.createElement("figure");
    const cap = document.createElement("figcaption");
    cap.textContent = caption;
    fig.appendChild(cap);
    box.appendChild(fig);
    const extra = needs(kind);
    if (extra === null) {
      cap.textContent = caption + ": give a speed sweep (from:to:step) above to draw it.";
      return;
    }
    const res = await post("/v1/charts/" + kind, { ...extra, name: base });
    if (!res.ok) {
      const p = await problemOf(res);
      cap.textContent = caption + ": " + (p.detail || p.title);
      return;
    }
    const img = document.createElement("img");
    const url = URL.createObjectURL(await res.blob());
    urls.push(url);
    img.src = url;
    img.alt = caption;
    img.className = "chart";
    // A narrow screen shows the chart small: a tap opens it at full size.
    const full = document.createElement("a");
    full.href = url;
    full.target = "_blank";
    full.appendChild(img);
    fig.insertBefore(full, cap);
  }));
}

async function analyse(ev) {
  ev.preventDefault();
  $("problem").hidden = true;
  if (!file) return showProblem({ title: "No profile", detail: "Choose or drop a profile file first.", field: "profile" });
  urls.splice(0).forEach((u) => URL.revokeObjectURL(u));
  $("run").disabled = true;
  $("status").textContent = "Analysing " + file.name + "…";
  try {
    const res = await post("/v1/analyses");
    if (!res.ok) {
      $("results").hidden = true;
      showProblem(await problemOf(res));
      $("status").textContent = "";
      return;
    }
    const text = await res.text();
    const report = JSON.parse(text);
    const base = file.name;
    $("results-title").textContent = "Summary — " + base;
    summary(report);
    downloads(text, base.replace(/\.[^.]*$/, ""));
    $("results").hidden = false;
    $("status").textContent = "Drawing the charts…";
    await charts(base);
    $("status").textContent = "Done.";
  } catch (e) {
    showProblem({ title: "Request failed", detail: String(e) });
    $("status").textContent = "";
  } finally {
    $("run").disabled = false;
  }
}

const drop = $("drop");
drop.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
drop.addEventListener("dragleave", () => drop.classList.remove("over"));
drop.addEventListener("drop", (e) => {
  e.preventDefault();
  drop.classList.remove("over");
  if (e.dataTransfer.files.length) setFile(e.dataTransfer.files[0]);
});
$("file").addEventListener("change", (e) => setFile(e.target.files[0] || null));
$("form").addEventListener("submit", analyse);
loadPresets();
