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
  ["time_domain", "Time domain: weighted seat acceleration and tyre force along the road"],
];
// The half-car's parameters as the API names them (`vehicle` in a JSON body or a multipart
// `options` part), with the labels and units the custom-parameter form shows.
const BODY_PARAMS = [
  ["body_mass_kg", "Body mass", "kg"],
  ["pitch_inertia_kg_m2", "Pitch inertia", "kg·m²"],
  ["cg_to_front_axle_m", "CG to front axle", "m"],
  ["cg_to_rear_axle_m", "CG to rear axle", "m"],
];
const AXLE_PARAMS = [
  ["suspension_stiffness_n_m", "Suspension stiffness", "N/m"],
  ["suspension_damping_n_s_m", "Suspension damping", "N·s/m"],
  ["unsprung_mass_kg", "Unsprung mass", "kg"],
  ["tyre_stiffness_n_m", "Tyre stiffness", "N/m"],
  ["tyre_damping_n_s_m", "Tyre damping", "N·s/m"],
];
const AXLES = ["front", "rear"];
// A vehicle on axles (`vehicle.axles`): the body's three, then per axle its position, track and
// each wheel's parameters, as the API names them, with the labels and units of the axles table.
const AXLE_BODY_PARAMS = [
  ["body_mass_kg", "Body mass", "kg"],
  ["pitch_inertia_kg_m2", "Pitch inertia", "kg·m²"],
  ["roll_inertia_kg_m2", "Roll inertia", "kg·m²"],
];
const AXLE_ROW_PARAMS = [
  ["x_m", "Ahead of CG", "m"],
  ["track_width_m", "Track width", "m"],
  ["suspension_stiffness_n_m", "Spring", "N/m"],
  ["suspension_damping_n_s_m", "Damper", "N·s/m"],
  ["unsprung_mass_kg", "Unsprung", "kg"],
  ["tyre_stiffness_n_m", "Tyre", "N/m"],
  ["tyre_damping_n_s_m", "Tyre damping", "N·s/m"],
  ["anti_roll_stiffness_n_m_per_rad", "Anti-roll", "N·m/rad"],
];
const MIN_AXLES = 2;
const MAX_AXLES = 5;
// The vehicle select's value for "Custom vehicle on axles".
const CUSTOM_AXLES = "custom-axles:";
// The vehicle select's value for "Custom parameters": never a preset name (those are lower-case
// words and hyphens).
const CUSTOM = "custom:";
// Which form control a problem's `field` names (the query's parameter, or a vehicle parameter).
const FIELD_CONTROLS = {
  spacing_m: "spacing", units: "units", distance_units: "distance-units", speeds_kmh: "speeds",
  speeds: "sweep", vehicle: "vehicle", iri_segment_m: "segment", roughness_threshold_m_per_km: "threshold",
  iri_units: "iri-units", profile: "file", time_domain: "time-domain", time_step_m: "time-step",
  "time_domain.step_m": "time-step",
};
let file = null;
const urls = [];
const presets = new Map();
// The preset the custom parameters were filled from.
let basePreset = null;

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

function clearProblem() {
  $("problem").hidden = true;
  document.querySelectorAll("[aria-invalid]").forEach((el) => el.removeAttribute("aria-invalid"));
}

// The form control a problem's field names, if any: `vehicle.front.unsprung_mass_kg` is that
// input of the custom parameters.
function controlOf(field) {
  if (!field) return null;
  const axle = document.querySelector('#axles input[data-field="' + CSS.escape(field) + '"]');
  if (axle && !$("axles").hidden) return axle;
  const param = document.querySelector('#params input[data-field="' + CSS.escape(field) + '"]');
  if (param && !$("params").hidden) return param;
  const id = FIELD_CONTROLS[field] || FIELD_CONTROLS[field.split(/[.[]/)[0]];
  return id ? $(id) : null;
}

function showProblem(p) {
  $("problem").hidden = false;
  $("problem-title").textContent = p.title || "Error";
  $("problem-detail").textContent = p.detail || "";
  let field = p.field ? "Field: " + p.field : "";
  if (p.field && p.value !== undefined) field += " (value: " + p.value + ")";
  $("problem-field").textContent = field;
  const control = controlOf(p.field);
  if (control) control.setAttribute("aria-invalid", "true");
  $("problem").scrollIntoView({ block: "nearest" });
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
  for (const id of ["spacing", "units", "distance-units", "speeds", "vehicle", "segment", "threshold", "iri-units"]) {
    const el = $(id);
    const v = el.value.trim();
    // Custom parameters go in the body (an option is given once: the query or the body).
    if (id === "vehicle" && (v === CUSTOM || v === CUSTOM_AXLES)) continue;
    if (v !== "") q.set(el.name, v);
  }
  // The time domain (SPEC §1.15), when ticked: its figures in every request, and its series
  // every "Time series step" metres (for the chart, and in the JSON download).
  if ($("time-domain").checked) {
    q.set("time_domain", "true");
    const step = $("time-step").value.trim();
    if (step !== "") q.set("time_step_m", step);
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
  if (name === "time_domain") return $("time-domain").checked ? {} : null;
  return {};
}

// Why a chart or table of `name` is off (needs(name) is null): the field to fill.
function offWhy(name) {
  return name === "time_domain" ? "tick Time domain above to draw it" : "give a speed sweep (from:to:step) above to draw it";
}

// The custom parameters as the API's `vehicle` object, or null when a preset is chosen. A blank
// field is left out (the service names what is missing; tyre damping defaults to 0); text that is
// not a number is refused here, naming the field as the service would.
function customVehicle() {
  if ($("vehicle").value === CUSTOM_AXLES) return axlesVehicle();
  if ($("vehicle").value !== CUSTOM) return null;
  const vehicle = { front: {}, rear: {} };
  for (const input of document.querySelectorAll("#params input[data-field]")) {
    const text = input.value.trim();
    if (text === "") continue;
    const v = Number(text);
    if (!Number.isFinite(v)) {
      throw { title: "Invalid input", detail: input.dataset.field + ": is not a number", field: input.dataset.field, value: text };
    }
    const [target, key] = slot(vehicle, input);
    target[key] = v;
  }
  return vehicle;
}

// The axles table as the API's `vehicle` object: the body's values and one object per row. A
// blank field is left out (the service names what is missing); text that is not a number is
// refused here, naming the field as the service would.
function axlesVehicle() {
  const vehicle = { axles: [] };
  for (const input of document.querySelectorAll("#axles input[data-field]")) {
    const text = input.value.trim();
    const m = input.dataset.field.match(/^vehicle\.(?:axles\[(\d+)\]\.)?(.+)$/);
    if (m[1] !== undefined) vehicle.axles[Number(m[1])] ??= {};
    if (text === "") continue;
    const v = Number(text);
    if (!Number.isFinite(v)) {
      throw { title: "Invalid input", detail: input.dataset.field + ": is not a number", field: input.dataset.field, value: text };
    }
    (m[1] === undefined ? vehicle : vehicle.axles[Number(m[1])])[m[2]] = v;
  }
  return vehicle;
}

function axleInput(field, label) {
  const el = document.createElement("input");
  el.id = "a-" + field.replace(/^vehicle\./, "").replace(/[.[\]]+/g, "-").replace(/-$/, "");
  el.dataset.field = field;
  el.inputMode = "decimal";
  el.autocomplete = "off";
  el.setAttribute("aria-label", label);
  return el;
}

// The axles form, made once: the body's three inputs and the table's header.
function buildAxles() {
  const body = $("axles-body");
  for (const [name, label, unit] of AXLE_BODY_PARAMS) {
    const l = document.createElement("label");
    l.append(label + " (" + unit + ")", axleInput("vehicle." + name, label + " (" + unit + ")"));
    body.appendChild(l);
  }
  const head = $("axles-table").tHead.rows[0];
  for (const text of ["Axle", ...AXLE_ROW_PARAMS.map(([, label, unit]) => label + " (" + unit + ")"), ""]) {
    const th = document.createElement("th");
    th.scope = "col";
    th.textContent = text;
    head.appendChild(th);
  }
}

// The table's rows renumbered after an axle is added or removed: each row's inputs name their
// axle's index (`vehicle.axles[1].x_m`), and the add and remove buttons follow the bounds.
function renumberAxles() {
  const rows = [...$("axles-table").tBodies[0].rows];
  rows.forEach((tr, i) => {
    tr.cells[0].textContent = String(i + 1);
    tr.querySelectorAll("input").forEach((input) => {
      const key = input.dataset.field.replace(/^vehicle\.axles\[\d+\]\./, "");
      const label = input.getAttribute("aria-label").replace(/^Axle \d+/, "Axle " + (i + 1));
      const fresh = axleInput("vehicle.axles[" + i + "]." + key, label);
      input.id = fresh.id;
      input.dataset.field = fresh.dataset.field;
      input.setAttribute("aria-label", label);
    });
    tr.querySelector("button").disabled = rows.length <= MIN_AXLES;
  });
  $("axles-add").disabled = rows.length >= MAX_AXLES;
}

// One row of the axles table, filled from `axle` (an object of the API's names) when given.
function addAxle(axle) {
  const tbody = $("axles-table").tBodies[0];
  if (tbody.rows.length >= MAX_AXLES) return;
  const i = tbody.rows.length;
  const tr = document.createElement("tr");
  const th = document.createElement("th");
  th.scope = "row";
  tr.appendChild(th);
  for (const [name, label, unit] of AXLE_ROW_PARAMS) {
    const td = document.createElement("td");
    const input = axleInput("vehicle.axles[" + i + "]." + name, "Axle " + (i + 1) + " " + label + " (" + unit + ")");
    const v = axle ? axle[name] : undefined;
    input.value = v === undefined ? "" : String(v);
    td.appendChild(input);
    tr.appendChild(td);
  }
  const td = document.createElement("td");
  const remove = document.createElement("button");
  remove.type = "button";
  remove.className = "link";
  remove.textContent = "Remove";
  remove.addEventListener("click", () => { tr.remove(); renumberAxles(); });
  td.appendChild(remove);
  tr.appendChild(td);
  tbody.appendChild(tr);
  renumberAxles();
}

// The axles form filled from the preset `name` (a vehicle on axles).
function fillAxles(name) {
  const v = presets.get(name);
  if (!v || !v.axles) return;
  for (const [key] of AXLE_BODY_PARAMS) $("a-" + key).value = String(v[key]);
  $("axles-table").tBodies[0].replaceChildren();
  v.axles.forEach((a) => addAxle(a));
  $("axles-from").textContent = "Filled from the preset " + name + "; edit any value.";
}

// Where a parameter input's value sits in a `vehicle` object: the object (the vehicle or one of
// its axles) and the key, from the input's field name (`vehicle.front.tyre_stiffness_n_m`).
function slot(vehicle, input) {
  const [, axle, key] = input.dataset.field.match(/^vehicle\.(?:(front|rear)\.)?(.+)$/);
  return [axle ? vehicle[axle] : vehicle, key];
}

// POST the file with the form's options: as text/plain with everything in the query, or, with
// custom vehicle parameters (which the query cannot carry), as multipart/form-data: the file as
// the `profile` part and `{"vehicle": {...}}` as the `options` part, the rest still in the query.
// The analysis, the charts and the CSV tables all go through here, so they describe one vehicle.
function post(path, extra, accept) {
  const headers = {};
  if (accept) headers.Accept = accept;
  const vehicle = customVehicle();
  let body = file;
  if (vehicle) {
    body = new FormData();
    body.append("profile", file, file.name);
    body.append("options", new Blob([JSON.stringify({ vehicle })], { type: "application/json" }));
  } else {
    headers["Content-Type"] = "text/plain";
  }
  return fetch(path + "?" + query(extra), { method: "POST", headers, body });
}

// The custom-parameter inputs, made once: the body's four, then a row per axle parameter with
// its front and rear inputs.
function buildParams() {
  const input = (field, label) => {
    const el = document.createElement("input");
    el.id = "p-" + field.replace(/^vehicle\./, "").replace(/\./g, "-");
    el.dataset.field = field;
    el.inputMode = "decimal";
    el.autocomplete = "off";
    el.setAttribute("aria-label", label);
    return el;
  };
  const body = $("params-body");
  for (const [name, label, unit] of BODY_PARAMS) {
    const l = document.createElement("label");
    l.append(label + " (" + unit + ")", input("vehicle." + name, label + " (" + unit + ")"));
    body.appendChild(l);
  }
  const tbody = $("params-axles").tBodies[0];
  for (const [name, label, unit] of AXLE_PARAMS) {
    const tr = document.createElement("tr");
    const th = document.createElement("th");
    th.scope = "row";
    th.textContent = label + " (" + unit + ")";
    tr.appendChild(th);
    for (const axle of AXLES) {
      const td = document.createElement("td");
      td.appendChild(input("vehicle." + axle + "." + name, label + ", " + axle + " (" + unit + ")"));
      tr.appendChild(td);
    }
    tbody.appendChild(tr);
  }
}

function fillParams(name) {
  const v = presets.get(name);
  // The half-car's form: a vehicle on axles fills the axles form instead.
  if (!v || v.axles) return;
  basePreset = name;
  for (const input of document.querySelectorAll("#params input[data-field]")) {
    const [target, key] = slot(v, input);
    const value = target[key];
    input.value = value === undefined ? "" : String(value);
    input.removeAttribute("aria-invalid");
  }
  $("params-from").textContent = "Filled from the preset " + name + "; edit any value.";
  $("params-reset").textContent = "Refill from " + name;
}

// Choosing "Custom parameters" shows them, filled from the preset chosen before (or the last one
// they were filled from, so that switching back and forth keeps the edits).
let lastPreset = null;
let axlesFilled = false;
function vehicleChanged() {
  const value = $("vehicle").value;
  const custom = value === CUSTOM;
  const axles = value === CUSTOM_AXLES;
  // Each form is filled from the preset chosen before when it is of its model, else from the
  // first preset that is.
  const of = (onAxles) => (!!presets.get(lastPreset)?.axles === onAxles
    ? lastPreset
    : [...presets].find(([, v]) => !!v.axles === onAxles)?.[0]);
  if (custom && lastPreset !== basePreset) fillParams(of(false));
  if (axles && !axlesFilled) {
    const chosen = of(true);
    if (chosen) fillAxles(chosen);
    axlesFilled = true;
  }
  if (!custom && !axles) lastPreset = value;
  $("params").hidden = !custom;
  $("axles").hidden = !axles;
}

function distanceUnitsChanged() {
  $("spacing-unit").textContent = $("distance-units").value || "m";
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
      presets.set(p.name, p.vehicle);
    }
    if (presets.size) {
      const o = document.createElement("option");
      o.value = CUSTOM;
      o.textContent = "Custom parameters…";
      sel.appendChild(o);
      if ([...presets.values()].some((v) => v.axles)) {
        const a = document.createElement("option");
        a.value = CUSTOM_AXLES;
        a.textContent = "Custom vehicle on axles…";
        sel.appendChild(a);
      }
      lastPreset = sel.options[0].value;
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

function summary(report, vehicleName) {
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
  // With iri_units=in_per_mi the report has in/mi beside m/km.
  if (iri.in_per_mi !== undefined) {
    if (iri.tracks.length > 1) {
      row(road, ["MRI (in/mi)", fmt(iri.mri_in_per_mi)]).id = "iri-in";
      if (iri.hri) row(road, ["HRI (in/mi)", fmt(iri.hri.in_per_mi)]);
    } else {
      row(road, ["IRI (in/mi)", fmt(iri.in_per_mi)]).id = "iri-in";
    }
  }
  // The condition categories of the segments (23 CFR 490.313(b)(1) unless the request gave its own).
  if (iri.conditions) {
    const shares = iri.conditions.categories.map((c) => c.name + " " + c.percent.toFixed(1) + " %").join(", ");
    row(road, ["Condition (" + iri.conditions.scheme.source + ")", shares]).id = "conditions";
  }
  const iso = report.iso8608;
  if (iso) {
    row(road, ["ISO 8608 class", iso.class]).id = "class";
    row(road, ["G_d(n0) (m³)", fmt(iso.gd_n0_m3)]);
  } else {
    row(road, ["ISO 8608 class", "none (see warnings)"]).id = "class";
  }
  $("modes").caption.textContent = "Modes — " + (vehicleName || "vehicle");
  const modes = $("modes").tBodies[0];
  modes.replaceChildren();
  for (const m of report.modes) row(modes, [m.label, fmt(m.natural_frequency_hz), fmt(m.damping_ratio)]);
  const speeds = $("speeds-table").tBodies[0];
  speeds.replaceChildren();
  for (const r of report.responses) {
    const c = r.comfort || {};
    const reaction = (c.reactions || []).map((x) => x.replace(/_/g, " ")).join(" / ") || "–";
    // The front and rear axle's DLC: the half-car's wheels, or on axles the larger of the first
    // and of the last axle's two wheels.
    const wheels = Object.values(r.tyre_load || {});
    const worst = (ws) => (ws.length ? Math.max(...ws.map((w) => w.dlc)) : null);
    const [front, rear] = wheels.length > 2
      ? [worst(wheels.slice(0, 2)), worst(wheels.slice(-2))]
      : [wheels.length ? wheels[0].dlc : null, wheels.length ? wheels[wheels.length - 1].dlc : null];
    row(speeds, [String(r.speed_kmh), fmt(r.vertical_acceleration_rms_m_s2), fmt(r.pitch_acceleration_rms_rad_s2),
      fmt(c.weighted_vertical_rms_m_s2), fmt(c.vibration_total_value_m_s2), reaction,
      fmt(front), fmt(rear), fmt(r.roll_acceleration_rms_rad_s2)]).cells[5].className = "";
  }
  timeDomain(report);
  $("warnings").textContent = report.warnings.length ? "Warnings: " + report.warnings.join("; ") : "";
}

// Per speed with a time domain: the seat's ISO 2631-1 figures in time and per wheel the least
// and greatest tyre force and how often it leaves the road. Cells carry ids `td-<speed
// index>-<figure>` and `td-<speed index>-<wheel>-<figure>`.
function timeDomain(report) {
  const box = $("time-domain-tables");
  box.replaceChildren();
  const runs = report.responses.map((r, i) => [r, i]).filter(([r]) => r.time_domain);
  box.hidden = runs.length === 0;
  for (const [r, i] of runs) {
    const t = r.time_domain;
    const s = t.seat;
    const table = document.createElement("table");
    table.id = "td-" + i;
    table.createCaption().textContent = "Time domain at " + r.speed_kmh + " km/h (" + fmt(t.duration_s, 4) + " s)";
    const body = table.createTBody();
    const cell = (tr, id) => { tr.cells[1].id = "td-" + i + "-" + id; };
    cell(row(body, ["Seat a_w, Wk (m/s²)", fmt(s.weighted_rms_m_s2)]), "aw");
    cell(row(body, ["MTVV (m/s²)", fmt(s.mtvv_m_s2)]), "mtvv");
    cell(row(body, ["VDV (m/s¹·⁷⁵)", fmt(s.vdv_m_s1_75)]), "vdv");
    cell(row(body, ["Crest factor", fmt(s.crest_factor)]), "crest");
    cell(row(body, ["MTVV / a_w (limit 1.5)", fmt(s.mtvv_ratio)]), "mtvv-ratio");
    cell(row(body, ["VDV / (a_w T¼) (limit 1.75)", fmt(s.vdv_ratio)]), "vdv-ratio");
    cell(row(body, ["Basic method (ISO 2631-1 6.2.2)", s.basic_method_sufficient ? "sufficient" : "not sufficient"]), "basic");
    const wheels = document.createElement("table");
    wheels.id = "td-" + i + "-wheels";
    wheels.createCaption().textContent = "Tyre force at " + r.speed_kmh + " km/h";
    const head = wheels.createTHead().insertRow();
    for (const h of ["Wheel", "Min (N)", "Max (N)", "Off the road"]) {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = h;
      head.appendChild(th);
    }
    const wb = wheels.createTBody();
    for (const [name, w] of Object.entries(t.wheels)) {
      const tr = row(wb, [name.replace(/_/g, " "), fmt(w.min_force_n, 4), fmt(w.max_force_n, 4),
        w.contact_lost_count + (w.contact_lost_count ? " × (" + fmt(w.contact_lost_length_m) + " m)" : "")]);
      ["min", "max", "lost"].forEach((k, j) => { tr.cells[j + 1].id = "td-" + i + "-" + name + "-" + k; });
    }
    const pair = document.createElement("div");
    pair.append(table, wheels);
    box.appendChild(pair);
  }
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
      a.title = offWhy(t).replace(/^./, (c) => c.toUpperCase()).replace("draw it", "download this table");
      a.addEventListener("click", (ev) => ev.preventDefault());
      box.appendChild(a);
      continue;
    }
    a.addEventListener("click", async (ev) => {
      ev.preventDefault();
      clearProblem();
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
        showProblem(e && e.title ? e : { title: "Download failed", detail: String(e) });
      }
    });
    box.appendChild(a);
  }
}

// The condition colours, lowest IRI first, as the charts take them (src/charts/mod.rs,
// condition_colour): Okabe-Ito bluish green, orange, vermillion; evenly along that ramp for
// another count of categories.
const CONDITION_STOPS = [[0, 158, 115], [230, 159, 0], [213, 94, 0]];
function conditionColour(i, n) {
  if (n < 2) return "rgb(" + CONDITION_STOPS[0].join(",") + ")";
  const t = (Math.min(i, n - 1) / (n - 1)) * (CONDITION_STOPS.length - 1);
  const k = Math.min(Math.floor(t), CONDITION_STOPS.length - 2);
  const f = t - k;
  const c = CONDITION_STOPS[k].map((a, j) => Math.round(a + f * (CONDITION_STOPS[k + 1][j] - a)));
  return "rgb(" + c.join(",") + ")";
}

const SVG = "http://www.w3.org/2000/svg";
function svgEl(name, attrs) {
  const el = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  return el;
}

// The route of a geo-referenced profile as an inline SVG sketch: the GeoJSON's segments drawn
// in an equirectangular projection about the route's mean latitude (no tiles, nothing from the
// network), each coloured by its condition, with a legend and a 1 km-or-so scale bar.
function routeSketch(geo, scheme) {
  const W = 880, H = 440, PAD = 28;
  const segs = geo.features.filter((f) => f.properties.kind === "iri_segment");
  const pts = segs.flatMap((f) => f.geometry.coordinates);
  const lat0 = pts.reduce((a, p) => a + p[1], 0) / pts.length;
  const kx = Math.cos((lat0 * Math.PI) / 180);
  const xs = pts.map((p) => p[0] * kx), ys = pts.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const scale = Math.min((W - 2 * PAD) / (x1 - x0 || 1e-9), (H - 2 * PAD - 40) / (y1 - y0 || 1e-9));
  const px = (p) => [PAD + (p[0] * kx - x0) * scale, H - PAD - (p[1] - y0) * scale];
  const svg = svgEl("svg", { viewBox: "0 0 " + W + " " + H, id: "route", role: "img", class: "chart route" });
  svg.appendChild(svgEl("rect", { x: 0, y: 0, width: W, height: H, fill: "#fff" }));
  const title = svgEl("title", {});
  title.textContent = "Route coloured by condition";
  svg.appendChild(title);
  const n = scheme.names.length;
  for (const f of segs) {
    const i = Math.max(0, scheme.names.indexOf(f.properties.condition));
    const line = svgEl("polyline", {
      points: f.geometry.coordinates.map((p) => px(p).map((v) => v.toFixed(1)).join(",")).join(" "),
      fill: "none", stroke: conditionColour(i, n), "stroke-width": 6, "stroke-linecap": "round",
      "data-condition": f.properties.condition,
    });
    const tip = svgEl("title", {});
    tip.textContent = f.properties.start_m + "–" + f.properties.end_m + " m: " + fmt(f.properties.m_per_km) + " m/km, " + f.properties.condition;
    line.appendChild(tip);
    svg.appendChild(line);
  }
  scheme.names.forEach((name, i) => {
    const y = 20 + 20 * i;
    svg.appendChild(svgEl("rect", { x: W - 150, y: y - 10, width: 24, height: 10, fill: conditionColour(i, n) }));
    const t = svgEl("text", { x: W - 118, y, "font-size": 14, "font-family": "sans-serif", fill: "#222" });
    t.textContent = name;
    svg.appendChild(t);
  });
  // A scale bar: metres per degree of latitude on a 6371 km sphere.
  const mPerPx = (Math.PI / 180) * 6371000 / scale;
  const bar = [10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000].find((m) => m / mPerPx > 80) || 10000;
  const len = bar / mPerPx;
  svg.appendChild(svgEl("line", { x1: PAD, y1: H - 10, x2: PAD + len, y2: H - 10, stroke: "#222", "stroke-width": 2 }));
  const t = svgEl("text", { x: PAD + len + 6, y: H - 6, "font-size": 13, "font-family": "sans-serif", fill: "#222" });
  t.textContent = bar >= 1000 ? bar / 1000 + " km" : bar + " m";
  svg.appendChild(t);
  return svg;
}

// For a profile with coordinates: the route sketch first among the charts, and the GeoJSON
// download beside the JSON's.
async function route(report, base) {
  const cols = report.profile.columns;
  if (!cols || !cols.lat) return;
  const res = await post("/v1/analyses", { format: "geojson" }, "application/geo+json");
  if (!res.ok) return;
  const text = await res.text();
  const fig = document.createElement("figure");
  const cap = document.createElement("figcaption");
  cap.textContent = "Route by condition (" + report.iri.conditions.scheme.source + ")";
  fig.append(routeSketch(JSON.parse(text), report.iri.conditions.scheme), cap);
  $("charts").prepend(fig);
  const a = document.createElement("a");
  const url = URL.createObjectURL(new Blob([text], { type: "application/geo+json" }));
  urls.push(url);
  a.href = url;
  a.id = "geojson";
  a.download = base.replace(/\.[^.]*$/, "") + ".geojson";
  a.textContent = "Segments on the map (GeoJSON)";
  $("downloads").insertBefore(a, $("downloads").children[1] || null);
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
      cap.textContent = caption + ": " + offWhy(kind) + ".";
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
  clearProblem();
  if (!file) return showProblem({ title: "No profile", detail: "Choose or drop a profile file first.", field: "profile" });
  try {
    customVehicle();
  } catch (p) {
    $("results").hidden = true;
    $("status").textContent = "";
    return showProblem(p);
  }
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
    const sel = $("vehicle");
    summary(report, sel.value === CUSTOM ? "custom parameters" : sel.value === CUSTOM_AXLES ? "custom vehicle on axles" : sel.value);
    downloads(text, base.replace(/\.[^.]*$/, ""));
    $("results").hidden = false;
    $("status").textContent = "Drawing the charts…";
    await charts(base);
    await route(report, base);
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
$("vehicle").addEventListener("change", vehicleChanged);
$("distance-units").addEventListener("change", distanceUnitsChanged);
$("params-reset").addEventListener("click", () => fillParams(basePreset));
$("axles-add").addEventListener("click", () => {
  const rows = $("axles-table").tBodies[0].rows;
  // A new axle behind the last, alike but 1.3 m further back (edit any value).
  const last = axlesVehicle().axles[rows.length - 1] || {};
  addAxle({ ...last, x_m: last.x_m !== undefined ? Number((last.x_m - 1.3).toFixed(3)) : undefined });
});
buildParams();
buildAxles();
distanceUnitsChanged();
loadPresets();
