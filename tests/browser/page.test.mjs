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
      assert.equal(speeds[2].length, 8);
      for (const i of [1, 2, 3, 4, 6, 7]) assert.match(speeds[2][i], /^[0-9.e-]+$/, `column ${i}: ${speeds[2][i]}`);
      assert.match(speeds[2][5], /uncomfortable/);
      await page.screenshot({ path: `${out}/page-${name}.png`, fullPage: true });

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
        assert.match(lines[1], /^[-0-9.e,]+$/, `${table} first row: ${lines[1]}`);
      }
      assert.equal(await page.isHidden("#problem"), true);
      assert.deepEqual(errors, []);

      // A bad option is shown as the problem detail, naming the field.
      await page.fill("#speeds", "fast");
      await page.click("#run");
      await page.waitForSelector("#problem:not([hidden])");
      assert.match(await page.textContent("#problem-field"), /speeds_kmh/);
      await page.close();
    }
  } finally {
    await browser.close();
  }
});
