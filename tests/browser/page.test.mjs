// The page at GET / in a real browser: upload the Sorel profile, wait for the summary and the
// charts, and keep screenshots (wide and narrow) under target/browser/ for a person to look at.
// Run by .ci/browser.sh with RIDESPEC_BASE (the server) and RIDESPEC_ROOT (the repository).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { chromium } from "playwright-core";

const base = process.env.RIDESPEC_BASE;
const root = process.env.RIDESPEC_ROOT;
const out = `${root}/target/browser`;
const profile = `${root}/examples/profiles/sorel_profile_1.txt`;
const flags = ["--no-sandbox", "--headless", "--disable-gpu", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run"];

// How far the page is wider than its viewport (0: no sideways scrolling).
const overflow = (page) => page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);

// `shown` (a table's text) is `exact` to the digits it shows: within half a unit of its last one.
function assertShown(shown, exact, what) {
  assert.match(shown, /^[0-9]+(\.[0-9]+)?$/, `${what}: ${shown}`);
  const decimals = (shown.split(".")[1] || "").length;
  assert.ok(Math.abs(Number(shown) - exact) <= 0.5 * 10 ** -decimals + 1e-12, `${what}: ${shown} shown, ${exact} exact`);
}

async function postJson(path, body) {
  const res = await fetch(base + path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  assert.equal(res.status, 200, `${path}: ${res.status}`);
  return res.json();
}

// The modes table as { label: [f_n, zeta] } (the page's text).
const modesOf = (page) => page.$$eval("#modes tbody tr", (rows) =>
  Object.fromEntries(rows.map((r) => [r.cells[0].textContent, [r.cells[1].textContent, r.cells[2].textContent]])));

// Analyse and wait until it is over (the submit handler says "Analysing…" and disables the
// button before its first await, so the click returns with the run under way).
async function run(page) {
  await page.click("#run");
  await page.waitForFunction(() => ["Done.", ""].includes(document.querySelector("#status").textContent)
    && !document.querySelector("#run").disabled, null, { timeout: 60000 });
}

test("the page analyses the Sorel profile and shows its IRI, class and charts", async () => {
  assert.ok(base && root, "RIDESPEC_BASE and RIDESPEC_ROOT are set");
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    for (const [name, viewport] of [["wide", { width: 1280, height: 900 }], ["narrow", { width: 390, height: 844 }]]) {
      const page = await browser.newPage({ viewport });
      const errors = [];
      page.on("pageerror", (e) => errors.push(String(e)));
      page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
      await page.goto(base + "/");
      await page.waitForSelector("#vehicle option", { state: "attached" });
      await page.setInputFiles("#file", profile);
      await page.click("#run");
      await page.waitForFunction(() => document.querySelector("#status").textContent === "Done.", null, { timeout: 60000 });
      assert.equal(await page.textContent("#iri td"), "3.34");
      assert.equal(await page.textContent("#class td"), "B");
      const charts = await page.$$eval("img.chart", (imgs) => imgs.filter((i) => i.complete && i.naturalWidth > 0).length);
      assert.equal(charts, 6, `${charts} charts shown`);
      assert.equal(await page.isHidden("#problem"), true);
      // Per speed: the RMS, a_wz, a_v, the comfort reaction and both DLCs.
      const speeds = await page.$$eval("#speeds-table tbody tr", (rows) => rows.map((r) => [...r.cells].map((c) => c.textContent)));
      assert.equal(speeds.length, 3);
      assert.equal(speeds[2][0], "120");
      assert.equal(speeds[2].length, 9);
      for (const i of [1, 2, 3, 4, 6, 7]) assert.match(speeds[2][i], /^[0-9.e-]+$/, `column ${i}: ${speeds[2][i]}`);
      // The half-car does not roll: its roll column is empty.
      assert.equal(speeds[2][8], "–");
      assert.match(speeds[2][5], /uncomfortable/);
      await page.screenshot({ path: `${out}/page-${name}.png`, fullPage: true });
      assert.equal(await overflow(page), 0, "nothing wider than the viewport");

      // Every CSV link downloads its table: a header row with units, then rows of numbers.
      const tables = await page.$$eval("#downloads a[data-table]", (as) => as.map((a) => a.dataset.table));
      assert.equal(tables.length, 7);
      for (const table of tables) {
        const [download] = await Promise.all([
          page.waitForEvent("download"),
          page.click(`#downloads a[data-table="${table}"]`),
        ]);
        assert.equal(download.suggestedFilename(), `sorel_profile_1-${table}.csv`);
        const lines = (await readFile(await download.path(), "utf8")).trim().split("\n");
        assert.ok(lines.length > 1, `${table}: ${lines.length} lines`);
        assert.match(lines[0], /^[a-z0-9_,]+$/, `${table} header: ${lines[0]}`);
        // Numbers, and the segments' condition last (23 CFR 490.313 categories).
        const row = table === "iri_segments" ? /^[-0-9.e,]+,(good|fair|poor)$/ : /^[-0-9.e,]+$/;
        assert.match(lines[1], row, `${table} first row: ${lines[1]}`);
      }
      assert.equal(await page.isHidden("#problem"), true);
      assert.deepEqual(errors, []);

      // A bad option is shown as the problem detail, naming the field.
      await page.fill("#speeds", "fast");
      await page.click("#run");
      await page.waitForSelector("#problem:not([hidden])");
      assert.match(await page.textContent("#problem-field"), /speeds_kmh/);
      assert.equal(await page.getAttribute("#speeds", "aria-invalid"), "true");
      await page.close();
    }
  } finally {
    await browser.close();
  }
});

test("custom vehicle parameters: the preset's give its modes, a doubled body mass the modes endpoint's, a negative one a problem", async () => {
  const [preset] = await (await fetch(base + "/v1/vehicle/presets")).json();
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    for (const [name, viewport] of [["wide", { width: 1280, height: 900 }], ["narrow", { width: 390, height: 844 }]]) {
      const page = await browser.newPage({ viewport });
      const pageErrors = [];
      const consoleErrors = [];
      page.on("pageerror", (e) => pageErrors.push(String(e)));
      page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
      // Every POST the page makes: its path, query and content type.
      const posts = [];
      page.on("request", (r) => {
        if (r.method() === "POST") posts.push({ url: new URL(r.url()), type: r.headers()["content-type"] || "" });
      });
      await page.goto(base + "/");
      await page.waitForSelector("#vehicle option", { state: "attached" });
      await page.setInputFiles("#file", profile);

      // The units the service reads, offered by the form.
      const values = (id) => page.$$eval(`#${id} option`, (os) => os.map((o) => o.value));
      assert.deepEqual(await values("units"), ["", "mm", "in"]);
      assert.deepEqual(await values("distance-units"), ["", "ft"]);
      assert.deepEqual(await values("iri-units"), ["", "in_per_mi"]);
      await page.selectOption("#distance-units", "ft");
      assert.equal(await page.textContent("#spacing-unit"), "ft");
      await page.selectOption("#distance-units", "");

      // The preset, with the IRI in in/mi beside m/km (1 m/km = 63.36 in/mi).
      await page.selectOption("#iri-units", "in_per_mi");
      await run(page);
      assert.equal(await page.textContent("#status"), "Done.");
      assert.equal(await page.textContent("#iri td"), "3.34");
      const report = JSON.parse(await page.evaluate(async () => (await fetch(document.querySelector("#downloads a").href)).text()));
      assertShown(await page.textContent("#iri-in td"), report.iri.in_per_mi, "IRI in/mi");
      assert.ok(Math.abs(report.iri.in_per_mi - report.iri.m_per_km * 63.36) < 1e-9);
      assert.ok(posts.every((p) => p.url.searchParams.get("iri_units") === "in_per_mi"));
      await page.selectOption("#iri-units", "");
      const presetModes = await modesOf(page);
      assert.equal(presetModes["body bounce"][0], "1.032");

      // Custom parameters, filled from the preset: the same modes as the preset's, and as the
      // modes endpoint's for that vehicle, sent as multipart for the analysis, charts and tables.
      assert.equal(await page.isHidden("#params"), true);
      await page.selectOption("#vehicle", "custom:");
      assert.equal(await page.isVisible("#params"), true);
      assert.equal(await page.inputValue("#p-body_mass_kg"), String(preset.vehicle.body_mass_kg));
      assert.equal(await page.inputValue("#p-rear-tyre_stiffness_n_m"), String(preset.vehicle.rear.tyre_stiffness_n_m));
      assert.equal(await page.$$eval("#params input", (is) => is.filter((i) => i.value !== "").length), 14);
      assert.equal(await overflow(page), 0, "the parameters fit the viewport");
      await page.screenshot({ path: `${out}/page-custom-${name}.png`, fullPage: true });
      posts.length = 0;
      await run(page);
      assert.equal(await page.textContent("#status"), "Done.");
      assert.deepEqual(await modesOf(page), presetModes);
      const same = await postJson("/v1/vehicle/modes", { vehicle: preset.vehicle });
      const shown = await modesOf(page);
      for (const m of same.modes) {
        assertShown(shown[m.label][0], m.natural_frequency_hz, `${m.label} f_n`);
        assertShown(shown[m.label][1], m.damping_ratio, `${m.label} zeta`);
      }
      assert.match(await page.textContent("#modes caption"), /custom parameters/);
      const charts = await page.$$eval("img.chart", (imgs) => imgs.filter((i) => i.complete && i.naturalWidth > 0).length);
      assert.equal(charts, 6, `${charts} charts shown`);
      const [download] = await Promise.all([
        page.waitForEvent("download"),
        page.click('#downloads a[data-table="responses"]'),
      ]);
      const lines = (await readFile(await download.path(), "utf8")).trim().split("\n");
      assert.match(lines[1], /^[-0-9.e,]+$/);
      assert.equal(posts.length, 1 + 6 + 1, posts.map((p) => p.url.pathname).join(" "));
      for (const p of posts) {
        assert.match(p.type, /^multipart\/form-data; boundary=/, p.url.pathname);
        assert.equal(p.url.searchParams.has("vehicle"), false, `${p.url}: vehicle in the query too`);
      }

      // Twice the body mass: the body bounce the modes endpoint answers for that vehicle.
      await page.fill("#p-body_mass_kg", String(2 * preset.vehicle.body_mass_kg));
      await run(page);
      assert.equal(await page.textContent("#status"), "Done.");
      const heavy = await postJson("/v1/vehicle/modes", { vehicle: { ...preset.vehicle, body_mass_kg: 2 * preset.vehicle.body_mass_kg } });
      const heavyShown = await modesOf(page);
      const bounce = heavy.modes.find((m) => m.label === "body bounce");
      assertShown(heavyShown["body bounce"][0], bounce.natural_frequency_hz, "heavy body bounce");
      assert.notEqual(heavyShown["body bounce"][0], presetModes["body bounce"][0]);
      for (const m of heavy.modes) assertShown(heavyShown[m.label][0], m.natural_frequency_hz, `heavy ${m.label}`);
      assert.deepEqual(pageErrors, []);
      assert.deepEqual(consoleErrors, []);

      // A negative mass: the service's problem, naming the field, and that input marked.
      await page.fill("#p-body_mass_kg", "-750");
      await run(page);
      assert.equal(await page.isVisible("#problem"), true);
      assert.equal(await page.textContent("#problem-title"), "Invalid input");
      assert.match(await page.textContent("#problem-detail"), /vehicle\.body_mass_kg: must be greater than zero/);
      assert.match(await page.textContent("#problem-field"), /vehicle\.body_mass_kg/);
      assert.equal(await page.getAttribute("#p-body_mass_kg", "aria-invalid"), "true");
      assert.equal(await page.isHidden("#results"), true);
      // Text that is no number is refused before anything is sent.
      await page.fill("#p-body_mass_kg", "heavy");
      posts.length = 0;
      await run(page);
      assert.match(await page.textContent("#problem-field"), /vehicle\.body_mass_kg/);
      assert.equal(posts.length, 0);
      await page.screenshot({ path: `${out}/page-problem-${name}.png`, fullPage: true });
      assert.deepEqual(pageErrors, []);
      assert.ok(consoleErrors.every((e) => /status of 422/.test(e)), consoleErrors.join("; "));

      // Back to the preset: the query names it again and the body is text.
      await page.selectOption("#vehicle", preset.name);
      assert.equal(await page.isHidden("#params"), true);
      posts.length = 0;
      await run(page);
      assert.equal(await page.textContent("#status"), "Done.");
      assert.deepEqual(await modesOf(page), presetModes);
      assert.equal(posts[0].url.searchParams.get("vehicle"), preset.name);
      assert.match(posts[0].type, /^text\/plain/);
      assert.deepEqual(pageErrors, []);
      await page.close();
    }
  } finally {
    await browser.close();
  }
});

test("a geo-referenced upload draws its route coloured by condition and offers the GeoJSON", async () => {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    await page.goto(base + "/");
    await page.waitForSelector("#vehicle option", { state: "attached" });
    await page.setInputFiles("#file", `${root}/examples/profiles/geo_route.csv`);
    await page.selectOption("#units", "mm");
    await run(page);
    assert.equal(await page.isHidden("#problem"), true);
    // The service's own segments and conditions, for the same upload.
    const text = await readFile(`${root}/examples/profiles/geo_route.csv`);
    const res = await fetch(base + "/v1/analyses?units=mm", { method: "POST", headers: { "Content-Type": "text/plain" }, body: text });
    const report = await res.json();
    const want = report.iri.segments.map((s) => s.condition);
    const drawn = await page.$$eval("#route polyline", (ls) => ls.map((l) => [l.dataset.condition, l.getAttribute("stroke"), l.getAttribute("points").split(" ").length]));
    assert.deepEqual(drawn.map((d) => d[0]), want);
    // Good, fair and poor each in its own colour (the charts' ramp), every segment at least its two ends.
    const colour = Object.fromEntries(drawn.map((d) => [d[0], d[1]]));
    assert.equal(colour.good, "rgb(0,158,115)");
    assert.equal(colour.fair, "rgb(230,159,0)");
    assert.equal(colour.poor, "rgb(213,94,0)");
    assert.ok(drawn.every((d) => d[2] >= 2));
    assert.match(await page.textContent("#conditions td"), /good [0-9.]+ %, fair [0-9.]+ %, poor [0-9.]+ %/);
    // The download is the service's GeoJSON.
    const href = await page.getAttribute("#geojson", "href");
    const geo = await page.evaluate(async (u) => (await fetch(u)).json(), href);
    assert.equal(geo.type, "FeatureCollection");
    assert.equal(geo.features.filter((f) => f.properties.kind === "iri_segment").length, want.length);
    await page.screenshot({ path: `${out}/page-geo.png`, fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test("a vehicle on axles: the full car's table filled from its preset, an axle added and removed, its roll on two tracks", async () => {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    await page.goto(base + "/");
    await page.waitForSelector("#vehicle option", { state: "attached" });
    await page.selectOption("#vehicle", "custom-axles:");
    assert.equal(await page.isVisible("#axles"), true);
    const rows = () => page.$$eval("#axles-table tbody tr", (r) => r.length);
    // Filled from eom-full-car, the presets' vehicle on axles.
    const presets = await (await fetch(base + "/v1/vehicle/presets")).json();
    const eom = presets.find((p) => p.name === "eom-full-car").vehicle;
    assert.equal(await rows(), eom.axles.length);
    assert.equal(Number(await page.inputValue("#a-axles-1-x_m")), eom.axles[1].x_m);
    assert.equal(Number(await page.inputValue("#a-roll_inertia_kg_m2")), eom.roll_inertia_kg_m2);
    // Two axles at least: their remove buttons are off; a third comes behind the last, and goes.
    assert.equal(await page.isDisabled("#axles-table tbody tr:nth-child(1) button"), true);
    await page.click("#axles-add");
    assert.equal(await rows(), 3);
    assert.equal(Number(await page.inputValue("#a-axles-2-x_m")), Number((eom.axles[1].x_m - 1.3).toFixed(3)));
    await page.click("#axles-table tbody tr:nth-child(3) button");
    assert.equal(await rows(), 2);
    // The two wheel paths of the class C CSV, in mm: seven modes with the body's roll, and a roll RMS.
    await page.selectOption("#units", "mm");
    await page.fill("#speeds", "80");
    await page.setInputFiles("#file", `${root}/examples/profiles/synthetic_class_c.csv`);
    await run(page);
    assert.equal(await page.textContent("#status"), "Done.", await page.textContent("#problem"));
    const modes = await modesOf(page);
    assert.equal(Object.keys(modes).length, 7, JSON.stringify(modes));
    assert.ok("body roll" in modes, JSON.stringify(modes));
    const res = await fetch(base + "/v1/analyses?units=mm&speeds_kmh=80&vehicle=eom-full-car", {
      method: "POST", headers: { "Content-Type": "text/csv" },
      body: await readFile(`${root}/examples/profiles/synthetic_class_c.csv`),
    });
    const report = await res.json();
    const roll = await page.$eval("#speeds-table tbody tr td:last-child", (td) => td.textContent);
    assertShown(roll, report.responses[0].roll_acceleration_rms_rad_s2, "roll RMS");
    // A bad value is the service's problem, shown on its input.
    await page.fill("#a-axles-1-x_m", "3");
    await run(page);
    assert.equal(await page.getAttribute("#a-axles-1-x_m", "aria-invalid"), "true");
    await page.fill("#a-axles-1-x_m", String(eom.axles[1].x_m));
    await run(page);
    await page.screenshot({ path: `${out}/page-axles.png`, fullPage: true });
    // The one console error is the browser's note of the refused request.
    assert.ok(errors.every((e) => /status of 422/.test(e)), errors.join("; "));
  } finally {
    await browser.close();
  }
});

test("the time domain: ticked, its figures per speed equal the API's and its chart is drawn", async () => {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    await page.goto(base + "/");
    await page.waitForSelector("#vehicle option", { state: "attached" });
    await page.selectOption("#vehicle", "eom-full-car");
    await page.selectOption("#units", "mm");
    await page.fill("#speeds", "80,120");
    await page.setInputFiles("#file", `${root}/examples/profiles/synthetic_class_c.csv`);
    // Not ticked: no time-domain table, and the chart says how to have it.
    await run(page);
    assert.equal(await page.textContent("#status"), "Done.", await page.textContent("#problem"));
    assert.equal(await page.isHidden("#time-domain-tables"), true);
    assert.match(await page.textContent("#charts"), /tick Time domain above/);
    await page.check("#time-domain");
    await page.fill("#time-step", "2");
    await run(page);
    assert.equal(await page.textContent("#status"), "Done.", await page.textContent("#problem"));
    const res = await fetch(base + "/v1/analyses?units=mm&speeds_kmh=80,120&vehicle=eom-full-car&time_domain=true", {
      method: "POST", headers: { "Content-Type": "text/csv" },
      body: await readFile(`${root}/examples/profiles/synthetic_class_c.csv`),
    });
    const report = await res.json();
    assert.equal(report.responses.length, 2);
    for (const [i, r] of report.responses.entries()) {
      const t = r.time_domain;
      for (const [id, v] of [["aw", t.seat.weighted_rms_m_s2], ["mtvv", t.seat.mtvv_m_s2], ["vdv", t.seat.vdv_m_s1_75],
        ["crest", t.seat.crest_factor], ["mtvv-ratio", t.seat.mtvv_ratio], ["vdv-ratio", t.seat.vdv_ratio]]) {
        assertShown(await page.textContent(`#td-${i}-${id}`), v, `${r.speed_kmh} km/h ${id}`);
      }
      assert.equal(await page.textContent(`#td-${i}-basic`), t.seat.basic_method_sufficient ? "sufficient" : "not sufficient");
      assert.equal(Object.keys(t.wheels).length, 4);
      for (const [name, w] of Object.entries(t.wheels)) {
        assertShown(await page.textContent(`#td-${i}-${name}-min`), w.min_force_n, `${name} min`);
        assertShown(await page.textContent(`#td-${i}-${name}-max`), w.max_force_n, `${name} max`);
        assert.equal(await page.textContent(`#td-${i}-${name}-lost`), String(w.contact_lost_count));
      }
    }
    // The chart, drawn from a request with the time domain's series.
    const drawn = await page.$$eval("img.chart", (imgs) => imgs.filter((i) => i.complete && i.naturalWidth > 0).map((i) => i.alt));
    assert.ok(drawn.some((a) => a.startsWith("Time domain")), drawn.join("; "));
    assert.equal(drawn.length, 7, drawn.join("; "));
    await page.screenshot({ path: `${out}/page-time-domain.png`, fullPage: true });
    assert.equal(await overflow(page), 0, "nothing wider than the viewport");
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

// The browser's own decoder on a report: Chromium asks for zstd, and the report comes as zstd
// frames (the kept texts' frames copied in, docs/compression.md); its text is the plain answer's,
// on the first request and on the ones that copy the kept frames.
test("the browser decodes a compressed report to the plain answer", async () => {
  const body = (await readFile(profile)).toString();
  const plain = await (await fetch(base + "/v1/analyses", {
    method: "POST", headers: { "Content-Type": "text/plain", "Accept-Encoding": "identity" }, body,
  })).text();
  assert.ok(plain.length >= 64 * 1024, `${plain.length} bytes`);
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: flags });
  try {
    const page = await browser.newPage();
    await page.goto(base + "/");
    for (let i = 0; i < 3; i++) {
      const [coding, text] = await page.evaluate(async (t) => {
        const r = await fetch("/v1/analyses", { method: "POST", headers: { "Content-Type": "text/plain" }, body: t });
        return [r.headers.get("content-encoding"), await r.text()];
      }, body);
      assert.equal(coding, "zstd");
      assert.ok(text === plain, `request ${i}: ${text.length} bytes decoded, ${plain.length} plain`);
    }
  } finally {
    await browser.close();
  }
});
