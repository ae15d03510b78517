// End-to-end: the page's state in its link: applied, refused by name, written back, hostile links.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/url-state.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { frames, loadAndWaitForFirstPlot, pageSuite, url, waitForFrameAfter } from "./helpers.mjs";

let page;
let problems;
const check = pageSuite((opened) => ({ page, problems } = opened));

check("URL state: a link sets the page, bad values are refused by name, unknown keys listed; moving writes the URL", async () => {
  const link = new URL("?preset=trial-a&k=40&bt=3&integrator=ode45&setpoint=ramp&foo=1&ke=abc&fd=1e9&k=7", url);
  // Leaving a page while its workers still fetch the glue aborts those fetches.
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, link.href);
  const state = await page.evaluate(() => ({
    k: window.forcetrack.shown().param("k"),
    bt: window.forcetrack.shown().param("bt"),
    ke: window.forcetrack.shown().param("ke"),
    integrator: document.getElementById("integrator").value,
    setpoint: document.getElementById("setpoint").value,
    note: document.getElementById("url-note").textContent,
    error: document.getElementById("param-error").textContent,
  }));
  assert(state.k === 40 && state.bt === 3 && state.ke === 40, `applied ${JSON.stringify(state)}`);
  assert(state.integrator === "ode45" && state.setpoint === "ramp", `selects ${JSON.stringify(state)}`);
  assert(state.note.includes("foo") && state.note.includes("given twice, the first used: k"), `note: ${state.note}`);
  assert(state.error.includes("ke = 'abc' is not a number"), `error: ${state.error}`);
  assert(state.error.includes("fd = 1000000000") || state.error.includes("fd = 1e9"), `error: ${state.error}`);
  const before = await frames(page);
  await page.focus("#k-range");
  await page.keyboard.press("ArrowRight");
  await waitForFrameAfter(page, before);
  await page.waitForFunction(() => location.search.includes("k=41"), null, { timeout: 3_000 });
  const search = await page.evaluate(() => location.search);
  assert(search.includes("preset=trial-a") && search.includes("bt=3") && search.includes("integrator=ode45"), `URL ${search}`);
  // The URL it wrote reproduces the page.
  const shown = await page.evaluate(() => window.forcetrack.shown().metrics());
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, new URL(search, url).href);
  const again = await page.evaluate(() => window.forcetrack.shown().metrics());
  assert(JSON.stringify(again) === JSON.stringify(shown), `the written link gave ${JSON.stringify(again)}, not ${JSON.stringify(shown)}`);
});

check("hostile URLs are harmless: no error, no script, nothing of the URL in the page's markup", async () => {
  await page.waitForLoadState("networkidle");
  const hostile = [
    "?k=<script>alert(1)</script>", "?<img src=x onerror=alert(1)>=1", "?k=%E0%A4%A", "?k=%", "?preset=%00",
    `?k=${"9".repeat(10_000)}`, `?${"k=1&".repeat(2_000)}`, "?k=NaN&bt=-Infinity&fd=1e-400&ke=1e400", "?k=0x10&bt= 5",
    "?integrator=<b>x</b>&controller=%22onload=%22", "?setpoint=sine&fd_amplitude=5", "?ts=1e-9&seed=0.5", "?t_end=1e4&ts=1e-5",
    "?ключ=значение&k=二十", "?k=1e-3&bt=1e-3&alpha=1e-12",
  ];
  for (const query of hostile) {
    await page.goto(new URL(query, url).href);
    // A link whose run cannot be made shows why instead of a plot.
    await page.waitForFunction(
      () => window.forcetrack && (window.forcetrack.frames > 0 || !document.getElementById("param-error").hidden),
      null,
      { timeout: 15_000 },
    );
    const view = await page.evaluate(() => ({
      scripts: document.querySelectorAll("script").length,
      images: document.querySelectorAll("img").length,
      bold: document.querySelectorAll("b").length,
      alerted: window.__alerted === true,
      drawn: window.forcetrack.frames > 0,
      said: document.getElementById("param-error").textContent,
    }));
    assert(view.scripts === 1 && view.images === 0 && view.bold === 0 && !view.alerted, `${query}: ${JSON.stringify(view)}`);
    assert(view.drawn || view.said.length > 0, `${query}: nothing drawn and nothing said`);
    await page.waitForLoadState("networkidle");
  }
  assert(problems.length === 0, problems.join("\n"));
  await loadAndWaitForFirstPlot(page, url);
});

check("URL state: pinned runs, the map's axes and F_max from a link, written back and restored bit for bit", async () => {
  await page.waitForLoadState("networkidle");
  const link = "?k=30&f_max=3&pins=k:40,bt:3;;preset:trial-a,integrator:ode45"
    + "&map_x=alpha:1e-8:1e-6:log&map_y=k&map_points=32&map_metric=iae&map_colour=log";
  await loadAndWaitForFirstPlot(page, new URL(link, url).href);
  const read = () => page.evaluate(() => ({
    pins: window.forcetrack.pins().map((run) => run.pin_code("trial-b")),
    pinMetrics: window.forcetrack.pins().map((run) => JSON.stringify(run.metrics())),
    pinK: window.forcetrack.pins().map((run) => run.param("k")),
    fmax: window.forcetrack.shown().param("f_max"),
    limit: document.getElementById("f_max-limit").checked,
    map: window.forcetrack.map.linkState(),
    mapAxes: [document.getElementById("map-x").value, document.getElementById("map-y").value],
    note: document.getElementById("url-note").textContent,
  }));
  const state = await read();
  assert(state.pins.join(";") === "bt:3,k:40;;preset:trial-a,integrator:ode45", `pins ${JSON.stringify(state.pins)}`);
  assert(state.pinK.join() === "40,25,25", `pins' K ${state.pinK}`);
  assert(state.fmax === 3 && state.limit, `F_max ${state.fmax}, checkbox ${state.limit}`);
  assert(JSON.stringify(state.map) === JSON.stringify([["map_x", "alpha:1e-8:1e-6:log"], ["map_y", "k"], ["map_points", "32"],
    ["map_metric", "iae"], ["map_colour", "log"]]), `map ${JSON.stringify(state.map)}`);
  assert(state.note === "", `note: ${state.note}`);
  await page.waitForFunction(() => document.getElementById("map-stats").dataset.mapCells === "1024", null, { timeout: 30_000 });
  const cell = await page.evaluate(() => window.forcetrack.map.cell(31, 31));
  assert(cell.x === 1e-6 && cell.y === 100 && cell.state !== "pending", `last cell ${JSON.stringify(cell)}`);
  // Moving writes the whole state back; that link restores it.
  const before = await frames(page);
  await page.focus("#k-range");
  await page.keyboard.press("ArrowRight");
  await waitForFrameAfter(page, before);
  await page.waitForFunction(() => location.search.includes("k=31") && location.search.includes("pins="), null, { timeout: 3_000 });
  const written = await page.evaluate(() => location.search);
  assert(written.length <= 2000, `link of ${written.length} characters`);
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, new URL(written, url).href);
  const again = await read();
  for (const key of ["pins", "pinMetrics", "fmax", "limit", "map"]) {
    assert(JSON.stringify(again[key]) === JSON.stringify(state[key]), `${key}: ${JSON.stringify(again[key])} after ${written}`);
  }
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, url);
});

check("URL state: bad pins and map keys are refused by name, value and range in the note; the rest apply", async () => {
  await page.waitForLoadState("networkidle");
  const link = "?k=30&pins=k:abc;k:1e9;bt:3;q:1;k:1,k:2;a;b;c&map_x=k:5:1&map_y=b:0:2:log&map_points=100&map_metric=<b>x</b>&f_max=0";
  await loadAndWaitForFirstPlot(page, new URL(link, url).href);
  const view = await page.evaluate(() => ({
    note: document.getElementById("url-note").textContent,
    error: document.getElementById("param-error").textContent,
    pins: window.forcetrack.pins().map((run) => run.pin_code("trial-b")),
    k: window.forcetrack.shown().param("k"),
    fmax: window.forcetrack.shown().param("f_max"),
    map: window.forcetrack.map.linkState(),
    bold: document.querySelectorAll("b").length,
  }));
  for (const needle of ["pins: 8 given, only the first 5 are kept", "pinned run 1 left out: k = 'abc' is not a number",
    "pinned run 2 left out: k = 1e9 1/s is out of range: allowed 0.001 to 10000 1/s", "pinned run 4 left out: unknown parameter 'q'",
    "pinned run 5 left out: state: 'k' is given twice", "map_points: '100' is not one of 16, 32, 64, 128",
    "map_x: axis k: LO = 5 must be below HI = 1", "map_y: axis b: a log axis needs LO > 0, got 0", "map_metric: '<b>x</b>' is not one of"]) {
    assert(view.note.includes(needle), `note lacks "${needle}": ${view.note}`);
  }
  assert(view.error.includes("f_max = 0 N is out of range: allowed 0.001 to 1e6 N"), `error: ${view.error}`);
  assert(view.pins.join(";") === "bt:3" && view.k === 30 && view.fmax === Infinity, JSON.stringify(view));
  assert(view.map.length === 0 && view.bold === 0, JSON.stringify(view));
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, url);
});
