// Gain-map benchmark of www/ in headless Chromium (`cargo xtask bench-page`
// runs it after bench.mjs): time from a map request to its first coarse
// (8 × 8) map and to the final 64 × 64 one (`#map-stats` data-map-first-ms,
// data-map-ms) at trial B's settings, accurate and ode45 integrators; and
// slider input → redrawn frame while a map computes, for a slider of an axis
// (K: the map goes on) and of another parameter (F_d: the first input of
// the drag cancels the map and starts a new one, the next ones hold it until
// the slider rests, www/map.js REST_MS). Prints a readable report and one
// JSON line.
import { loadAndWaitForFirstPlot, openPage, pageUrl } from "./browser.mjs";

const url = pageUrl();
const ROUNDS = Number(process.env.BENCH_MAP_ROUNDS ?? 3);
const INPUTS = Number(process.env.BENCH_INPUTS ?? 100);

const quantile = (values, q) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
};
const ms = (value) => `${value.toFixed(1)} ms`;

const { page, problems, close } = await openPage(url);
let report;
try {
  await loadAndWaitForFirstPlot(page, url);
  const workers = await page.evaluate(() => window.forcetrack.map.workers.length);

  /** One fresh map of the page's setting with `integrator`; its stats once final. */
  const oneMap = (integrator) => page.evaluate(async (integrator) => {
    const { model, map } = window.forcetrack;
    model.set_integrator(integrator);
    map.refresh();
    const stats = document.getElementById("map-stats").dataset;
    while (stats.mapMs === "") await new Promise((done) => setTimeout(done, 10));
    return { ms: Number(stats.mapMs), firstMs: Number(stats.mapFirstMs), cells: Number(stats.mapCells), failed: Number(stats.mapFailed) };
  }, integrator);

  // The page's own first map, requested at the first plot while the workers
  // are still instantiating their wasm.
  const atLoad = await page.evaluate(async () => {
    const stats = document.getElementById("map-stats").dataset;
    while (stats.mapMs === "") await new Promise((done) => setTimeout(done, 10));
    const mark = (name) => performance.getEntriesByName(`forcetrack:${name}`)[0]?.startTime ?? null;
    return {
      ms: Number(stats.mapMs), firstMs: Number(stats.mapFirstMs),
      requestAt: mark("map-first-request"), workerReadyAt: mark("map-worker-ready"),
    };
  });
  const maps = { accurate: [], ode45: [] };
  for (let round = 0; round < ROUNDS; round += 1) {
    for (const integrator of ["accurate", "ode45"]) maps[integrator].push(await oneMap(integrator));
  }
  await page.evaluate(() => window.forcetrack.model.set_integrator("accurate"));

  /** Slider inputs at random moments within a frame while a map computes. */
  const whileMapping = (sliderId, values) => page.evaluate(async ({ sliderId, values, count }) => {
    const slider = document.getElementById(sliderId);
    const stats = document.getElementById("map-stats").dataset;
    const latency = [];
    let skipped = 0;
    for (let i = 0; latency.length < count && i < 20 * count; i += 1) {
      if (stats.mapMs !== "") window.forcetrack.map.refresh(); // keep a map computing
      await new Promise((done) => setTimeout(done, Math.random() * 17));
      const drawn = new Promise((done) => window.addEventListener("forcetrack:frame", () => done(performance.now()), { once: true }));
      const start = performance.now();
      const computing = stats.mapMs === "";
      slider.value = values[i % 2];
      slider.dispatchEvent(new Event("input", { bubbles: true }));
      const drawnAt = await drawn;
      if (computing) latency.push(drawnAt - start);
      else skipped += 1;
    }
    return { latency, skipped };
  }, { sliderId, values, count: INPUTS });

  const axisSlider = await whileMapping("k-range", ["26", "25"]);
  const otherSlider = await whileMapping("fd-range", ["1.05", "1"]);

  const summary = (runs) => ({
    min_ms: Math.min(...runs.map((r) => r.ms)),
    median_ms: quantile(runs.map((r) => r.ms), 0.5),
    first_min_ms: Math.min(...runs.map((r) => r.firstMs)),
    first_median_ms: quantile(runs.map((r) => r.firstMs), 0.5),
    failed: runs[0].failed,
    cell_us_per_worker: (quantile(runs.map((r) => r.ms), 0.5) * 1000 * workers) / 4096,
  });
  report = {
    workers,
    at_load: atLoad,
    map_accurate: summary(maps.accurate),
    map_ode45: summary(maps.ode45),
    input_to_frame_axis_slider_median_ms: quantile(axisSlider.latency, 0.5),
    input_to_frame_axis_slider_p90_ms: quantile(axisSlider.latency, 0.9),
    input_to_frame_other_slider_median_ms: quantile(otherSlider.latency, 0.5),
    input_to_frame_other_slider_p90_ms: quantile(otherSlider.latency, 0.9),
  };
  console.log(`gain map, trial B's settings, K × B_t over the sliders' ranges, 64 × 64, ${workers} worker(s), ${ROUNDS} rounds:`);
  for (const integrator of ["accurate", "ode45"]) {
    const s = report[`map_${integrator}`];
    console.log(`  ${integrator.padEnd(8)} request -> 64 × 64: min ${ms(s.min_ms)}, median ${ms(s.median_ms)} (target < 1 s); ` +
      `-> first 8 × 8: min ${ms(s.first_min_ms)}, median ${ms(s.first_median_ms)} (target < 150 ms); ` +
      `${s.cell_us_per_worker.toFixed(0)} µs a cell per worker, ${s.failed} failed`);
  }
  console.log(`  at page load (requested at the first plot, ${Math.round(atLoad.requestAt)} ms; a worker ready at ${Math.round(atLoad.workerReadyAt)} ms): ` +
    `first 8 × 8 after ${ms(atLoad.firstMs)}, 64 × 64 after ${ms(atLoad.ms)}`);
  console.log(`slider input -> redrawn frame while a map computes (${INPUTS} inputs each, target < 16 ms median):`);
  console.log(`  K (an axis: the map goes on):  median ${ms(report.input_to_frame_axis_slider_median_ms)}, p90 ${ms(report.input_to_frame_axis_slider_p90_ms)}`);
  console.log(`  F_d (the drag holds the map):  median ${ms(report.input_to_frame_other_slider_median_ms)}, p90 ${ms(report.input_to_frame_other_slider_p90_ms)}`);
  if (problems.length > 0) console.log(`page problems:\n  ${problems.join("\n  ")}`);
  console.log(JSON.stringify(report));
} finally {
  await close();
}
process.exit(report && problems.length === 0 ? 0 : 1);
