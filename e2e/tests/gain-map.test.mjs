// End-to-end: the gain map (www/map.js): workers, levels, hover, click, keys, cancellation, failures, its CSV.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/gain-map.test.mjs --name "<test name>"
import { createHash } from "node:crypto";
import assert from "node:assert/strict";
import { frames, pageSuite, staleMarkerGone, waitForFrameAfter } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

/** Waits for the map of generation > `after` (or the current one) to reach 64 × 64; returns its stats. */
async function finalMap(after = 0) {
  await page.waitForFunction((gen) => {
    const stats = document.getElementById("map-stats").dataset;
    return Number(stats.mapGeneration) > gen && stats.mapMs !== "" && stats.mapCells === "4096";
  }, after, { timeout: 90_000 });
  return page.evaluate(() => ({ ...document.getElementById("map-stats").dataset }));
}
const mapGeneration = () => page.evaluate(() => window.forcetrack.map.generation);
/**
 * The map's generation once it has followed the last change: the page
 * hands changes to the map at the next display frame, and a change soon
 * after another one (a drag) is held until the controls rest.
 */
const mapFollowed = () => page.evaluate(async () => {
  await new Promise((done) => requestAnimationFrame(() => done()));
  while (window.forcetrack.map.held) await new Promise((done) => setTimeout(done, 10));
  return window.forcetrack.map.generation;
});
const mapCell = (ix, iy) => page.evaluate(([ix, iy]) => window.forcetrack.map.cell(ix, iy), [ix, iy]);
/** A cell's centre in viewport coordinates, the map scrolled into view first. */
const mapPoint = async (ix, iy) => {
  await page.locator("#gain-map").scrollIntoViewIfNeeded();
  return page.evaluate(([ix, iy]) => window.forcetrack.map.pagePointOf(ix, iy), [ix, iy]);
};
const mapHash = async () => createHash("sha256").update(await page.evaluate(() => document.getElementById("gain-map").toDataURL())).digest("hex");

/** The metrics of a fresh run of the page's setting with two values set (a new Model, not the map's workers). */
const freshMetrics = (pairs) => page.evaluate(async (pairs) => {
  const { Model } = await import("./pkg/forcetrack_web.js");
  const model = new Model();
  model.apply_state_query(window.forcetrack.model.state_query());
  for (const [name, value] of pairs) model.set_param(name, value);
  try {
    const run = model.simulate();
    const metrics = run.metrics();
    run.free();
    return { metrics };
  } catch (error) {
    return { failure: error.message };
  } finally {
    model.free();
  }
}, pairs);

check("gain map: K × B_t by default, refines to 64 × 64 (data-map-cells = 4096), coarse map first", async () => {
  const stats = await finalMap();
  const axes = await page.evaluate(() => [document.getElementById("map-x").value, document.getElementById("map-y").value, document.getElementById("map-metric").value]);
  assert(axes.join() === "k,bt,settling_time", `default axes and metric: ${axes}`);
  assert(Number(stats.mapFirstMs) > 0 && Number(stats.mapFirstMs) <= Number(stats.mapMs), `first ${stats.mapFirstMs} ms, final ${stats.mapMs} ms`);
  assert(stats.mapLevel === "64" && stats.mapFailed === "0", JSON.stringify(stats));
  const colours = await page.evaluate(() => {
    const canvas = document.getElementById("gain-map");
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    const seen = new Set();
    for (let i = 0; i < data.length; i += 4 * 7) seen.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    return seen.size;
  });
  assert(colours > 50, `only ${colours} colours on the map`);
  // The axes are exactly the slider ranges, the workers' values the panel's.
  const [first, last] = [await mapCell(0, 0), await mapCell(63, 63)];
  assert(first.x === 1 && first.y === 0.2 && last.x === 100 && last.y === 10, `axis ends ${JSON.stringify([first, last])}`);
  assert(first.reportedX === first.x && last.reportedY === last.y, "the workers' axis values differ from the panel's");
});

check("gain map: hover reads out the cell's two values, its metric and status", async () => {
  // The state the check starts from: the default map complete.
  await finalMap();
  const cell = await mapCell(40, 20);
  const point = await mapPoint(40, 20);
  await page.mouse.move(point.x, point.y);
  const text = await page.textContent("#map-readout");
  const html = await page.innerHTML("#map-readout");
  const formatNumber = (v) => String(Number(v.toPrecision(5)));
  assert(text.includes(`K = ${formatNumber(cell.x)} 1/s`) && html.includes(`B<sub>t</sub> = ${formatNumber(cell.y)} N·s/m`), `readout: ${html}`);
  assert(/→ settling time \(±2 %\) \d+\.?\d* s \(run ok\)/.test(text), `readout: ${text}`);
  assert(!text.includes("NaN"), `NaN in the readout: ${text}`);
});

check("gain map: a click loads exactly the cell's values into the sliders and the run", async () => {
  // The state the check starts from: the default map complete.
  await finalMap();
  const generation = await mapGeneration();
  const cell = await mapCell(40, 20);
  const point = await mapPoint(40, 20);
  const before = await frames(page);
  await page.mouse.click(point.x, point.y);
  await waitForFrameAfter(page, before);
  const loaded = await page.evaluate(() => {
    const { model, shown } = window.forcetrack;
    return {
      k: model.get_param("k"), bt: model.get_param("bt"), runK: shown().param("k"), runBt: shown().param("bt"),
      metrics: shown().metrics(),
      kBox: document.querySelector('input[type=number][data-param="k"]').value,
      btBox: document.querySelector('input[type=number][data-param="bt"]').value,
      kSlider: Number(document.getElementById("k-range").value),
      btSlider: Number(document.getElementById("bt-range").value),
    };
  });
  assert(loaded.k === cell.x && loaded.bt === cell.y && loaded.runK === cell.x && loaded.runBt === cell.y,
    `loaded K = ${loaded.k}, B_t = ${loaded.bt}; the cell's ${cell.x}, ${cell.y}`);
  assert(loaded.kBox === String(Number(cell.x.toPrecision(5))) && loaded.btBox === String(Number(cell.y.toPrecision(5))),
    `number boxes ${loaded.kBox}, ${loaded.btBox} for ${cell.x}, ${cell.y}`);
  assert(Math.abs(loaded.kSlider - cell.x) <= 0.5 && Math.abs(loaded.btSlider - cell.y) <= 0.05, `sliders at ${loaded.kSlider}, ${loaded.btSlider}`);
  for (const name of ["settling_time", "iae", "peak_force", "peak_abs_f_in"]) {
    assert(loaded.metrics[name] === cell.metrics[name], `${name}: the page's run ${loaded.metrics[name]}, the worker's cell ${cell.metrics[name]}`);
  }
  assert((await mapFollowed()) === generation, "loading a cell of the map recomputed the map");
  await staleMarkerGone(page);
});

check("gain map: focusable; arrow keys move the cell cursor, Enter loads it", async () => {
  // The state the check starts from: the default map complete, cell (40, 20) clicked.
  await finalMap();
  const clicked = await mapPoint(40, 20);
  const framesBeforeClick = await frames(page);
  await page.mouse.click(clicked.x, clicked.y);
  await waitForFrameAfter(page, framesBeforeClick);
  const tabindex = await page.getAttribute("#gain-map", "tabindex");
  assert(tabindex === "0", `tabindex ${tabindex}`);
  await page.mouse.move(0, 0); // leave the map: the keys alone move the cursor
  await page.focus("#gain-map");
  for (const key of ["ArrowRight", "ArrowRight", "ArrowUp"]) await page.keyboard.press(key);
  const text = await page.textContent("#map-readout");
  const cell = await mapCell(42, 21);
  assert(text.includes(`K = ${Number(cell.x.toPrecision(5))} 1/s`), `readout after the keys: ${text}`);
  const before = await frames(page);
  await page.keyboard.press("Enter");
  await waitForFrameAfter(page, before);
  const k = await page.evaluate(() => window.forcetrack.model.get_param("k"));
  const bt = await page.evaluate(() => window.forcetrack.model.get_param("bt"));
  assert(k === cell.x && bt === cell.y, `Enter loaded K = ${k}, B_t = ${bt}; the cell's ${cell.x}, ${cell.y}`);
});

check("gain map: an empty range box is said as such (not as the link's NAME:LO:HI), the map kept", async () => {
  // The state the check starts from: the default map complete.
  await finalMap();
  const generation = await mapGeneration();
  const before = await page.inputValue("#map-x-lo");
  await page.fill("#map-x-lo", "");
  await page.press("#map-x-lo", "Enter");
  await page.locator("#map-x-lo").blur();
  await page.waitForSelector("#map-axis-error:not([hidden])", { timeout: 5_000 });
  const message = await page.textContent("#map-axis-error");
  assert(message.startsWith("map x axis, k: its LO box holds no number") && message.includes("allowed") && !message.includes("k::"),
    `message: ${message}`);
  assert((await mapFollowed()) === generation, "an empty box restarted the map");
  await page.fill("#map-x-lo", before);
  await page.press("#map-x-lo", "Enter");
  await page.locator("#map-x-lo").blur();
  await page.waitForSelector("#map-axis-error", { state: "hidden", timeout: 5_000 });
  await finalMap(generation); // the same range given explicitly: a new map, the same cells
});

check("gain map: another metric or a log colour scale repaints without recomputing", async () => {
  // The state the check starts from: the default map complete.
  await finalMap();
  const generation = await mapGeneration();
  const hash = await mapHash();
  await page.selectOption("#map-metric", "iae");
  const iaeHash = await mapHash();
  assert(iaeHash !== hash, "the map did not change with the metric");
  await page.selectOption("#map-scale", "log");
  assert((await mapHash()) !== iaeHash, "the map did not change with the log scale");
  assert((await page.getAttribute("#gain-map", "data-scale")) === "log", "IAE is positive: the log scale should be used");
  assert((await mapFollowed()) === generation, "a metric change recomputed the map");
  await page.selectOption("#map-scale", "linear");
  await page.selectOption("#map-metric", "settling_time");
  assert((await mapHash()) === hash, "back to settling time, linear: not the same picture");
});

check("gain map: a slider moved mid-map cancels it; the final map is the new setting's (no stale cell)", async () => {
  // The state the check starts from: the default map complete.
  await finalMap();
  const start = await mapGeneration();
  await page.focus("#fd-range");
  await page.keyboard.press("ArrowRight"); // F_d 1 → 1.05: a new map
  await page.waitForFunction((gen) => {
    const stats = document.getElementById("map-stats").dataset;
    return Number(stats.mapGeneration) > gen && Number(stats.mapLevel) >= 16;
  }, start, { timeout: 30_000 });
  const mid = await page.evaluate(() => ({ ...document.getElementById("map-stats").dataset }));
  assert(mid.mapCells !== "4096", `the map was already complete (${mid.mapCells} cells): no cancellation tested`);
  await page.keyboard.press("ArrowRight"); // 1.05 → 1.1, mid-map
  const latest = await mapFollowed();
  const stats = await finalMap(latest - 1);
  assert(Number(stats.mapGeneration) === latest, `final generation ${stats.mapGeneration}, latest request ${latest}`);
  const fd = await page.evaluate(() => window.forcetrack.model.get_param("fd"));
  assert(fd === 1.1, `F_d = ${fd}`);
  // Coarse cells (known before the cancel in the stale map too) and fine ones.
  for (const [ix, iy] of [[0, 0], [8, 8], [24, 16], [40, 20], [63, 63], [13, 51], [5, 61]]) {
    const cell = await mapCell(ix, iy);
    const fresh = await freshMetrics([["k", cell.x], ["bt", cell.y]]);
    assert(!fresh.failure && cell.state === "ok", `cell (${ix}, ${iy}): ${fresh.failure ?? cell.failure}`);
    for (const name of Object.keys(fresh.metrics)) {
      assert(fresh.metrics[name] === cell.metrics[name], `cell (${ix}, ${iy}) ${name}: map ${cell.metrics[name]}, fresh run at F_d = 1.1: ${fresh.metrics[name]}`);
    }
  }
});

check("gain map: while a slider is dragged the map is held (no cell computed, nothing of the last map shown) and it follows once the slider rests", async () => {
  const during = await page.evaluate(async () => {
    const { map } = window.forcetrack;
    const slider = document.getElementById("fd-range");
    const seen = [];
    for (let i = 0; i < 12; i += 1) {
      slider.value = i % 2 === 0 ? "1.05" : "1.1";
      slider.dispatchEvent(new Event("input", { bubbles: true }));
      await new Promise((done) => setTimeout(done, 25));
      const stats = document.getElementById("map-stats");
      seen.push({ held: map.held, cells: stats.dataset.mapCells, level: stats.dataset.mapLevel, text: stats.textContent });
    }
    return seen;
  });
  // The first input of the drag starts a map; from the second on it is held.
  const held = during.slice(2);
  assert(held.every((s) => s.held && s.cells === "0" && s.level === "0"), `during the drag: ${JSON.stringify(held)}`);
  assert(held.every((s) => s.text.includes("waiting for the controls to rest")), `the map's line during the drag: ${held[0].text}`);
  const generation = await mapFollowed();
  const stats = await finalMap(generation - 1);
  assert(Number(stats.mapGeneration) === generation, `final generation ${stats.mapGeneration}, request ${generation}`);
  const cell = await mapCell(24, 16);
  const fresh = await freshMetrics([["k", cell.x], ["bt", cell.y]]);
  assert(fresh.metrics.settling_time === cell.metrics.settling_time && fresh.metrics.iae === cell.metrics.iae,
    `cell (24, 16) after the drag: map ${JSON.stringify(cell.metrics)}, a fresh run at the slider's F_d ${JSON.stringify(fresh.metrics)}`);
});

check("gain map: failed cells are marked (not a colour of the scale) and counted in data-map-failed", async () => {
  const saved = await page.evaluate(() => window.forcetrack.model.state_query());
  await page.selectOption("#map-x", "k_hat0_pct");
  await page.selectOption("#map-y", "k");
  // k̂_min = 20 N/mⁿ is above k̂_e(0) = pct % of k_e = 50 below 40 %: those runs are refused.
  const generation = await page.evaluate(() => {
    window.forcetrack.model.set_param("k_hat_min", 20);
    window.forcetrack.map.refresh();
    return window.forcetrack.map.generation;
  });
  const stats = await finalMap(generation - 1);
  const expected = await page.evaluate(async () => {
    const { GainMap } = await import("./pkg/forcetrack_web.js");
    return 64 * [...GainMap.axis_values("k_hat0_pct", 64)].filter((pct) => (pct / 100) * 50 < 20).length;
  });
  assert(expected > 0 && Number(stats.mapFailed) === expected, `data-map-failed = ${stats.mapFailed}, expected ${expected}`);
  const cell = await mapCell(0, 10);
  assert(cell.state === "failed" && cell.failure.includes("k_hat_min"), `cell (0, 10): ${JSON.stringify(cell)}`);
  const notOnTheScale = await page.evaluate(async () => {
    const { COLOURMAP } = await import("./map-draw.js");
    const canvas = document.getElementById("gain-map");
    const { x, y } = window.forcetrack.map.painter.centreOf(2, 30);
    const ratio = canvas.width / canvas.clientWidth;
    const { data } = canvas.getContext("2d").getImageData(Math.round((x - 4) * ratio), Math.round((y - 4) * ratio), 8, 8);
    let onScale = 0;
    for (let i = 0; i < data.length; i += 4) {
      const near = COLOURMAP.some(([r, g, b]) => Math.abs(r - data[i]) + Math.abs(g - data[i + 1]) + Math.abs(b - data[i + 2]) < 30);
      if (near) onScale += 1;
    }
    return onScale;
  });
  assert(notOnTheScale === 0, `${notOnTheScale} pixels of a failed cell look like colours of the scale`);
  const point = await mapPoint(0, 10);
  await page.mouse.move(point.x, point.y);
  const text = await page.textContent("#map-readout");
  assert(text.includes("run failed") && text.includes("k_hat_min"), `readout: ${text}`);
  // Back to the page's setting and the default axes.
  await page.evaluate((query) => window.forcetrack.model.apply_state_query(query), saved);
  await page.selectOption("#map-x", "k");
  await page.selectOption("#map-y", "bt");
  await page.mouse.move(0, 0);
  const restored = await mapFollowed();
  await finalMap(restored - 1);
});

check("the gain map's CSV has the sweep's columns and the cells the map shows", async () => {
  await page.waitForFunction(() => document.getElementById("map-stats").dataset.mapCells === "4096", null, { timeout: 30_000 });
  const csv = await page.evaluate(() => window.forcetrack.map.csv());
  const lines = csv.trim().split("\n");
  assert(lines[0] === "k,bt,status,contact_time,settling_time,peak_force,overshoot_pct,final_force_error,final_k_hat_error,iae,peak_abs_f_in,tracking_rms,tracking_max", `header ${lines[0]}`);
  assert(lines.length === 4097, `${lines.length - 1} rows`);
  // Row-major, y outer: the first 64 rows share B_t, and K runs over the slider's range.
  const first = lines[1].split(",");
  const row64 = lines[64].split(",");
  assert(first[1] === row64[1] && Number(first[0]) < Number(row64[0]), `rows 1 and 64: ${first.slice(0, 2)} ${row64.slice(0, 2)}`);
  assert(lines.slice(1).every((line) => line.split(",")[2] === "ok" || line.split(",")[2].startsWith('"')), "a status is neither ok nor a quoted reason");
});
