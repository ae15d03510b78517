// Page benchmark of www/ in headless Chromium (`cargo xtask bench-page`):
// time to first plot, slider input → redrawn frame, wasm memory over 1000
// redraws, and the size of the wasm the page loads. BENCH_PINS=N (0 to 5)
// pins N runs first (K = 20, 30, …), drawn over every redraw measured. Prints a readable report
// and one JSON line; exits non-zero if wasm memory grew over the redraws.
import { statSync, readFileSync } from "node:fs";
import { gzipSync } from "node:zlib";
import { join } from "node:path";
import { loadAndWaitForFirstPlot, openPage, pageUrl } from "./browser.mjs";

const url = pageUrl();
const wasmPath = process.env.FORCETRACK_WASM ?? join(import.meta.dirname, "..", "www", "pkg", "forcetrack_web_bg.wasm");
const INPUTS = Number(process.env.BENCH_INPUTS ?? 100);
const REDRAWS = Number(process.env.BENCH_REDRAWS ?? 1000);
const PINS = Number(process.env.BENCH_PINS ?? 0);
const WARM_LOADS = Number(process.env.BENCH_WARM_LOADS ?? 7);
// The window: BENCH_SIZE=1920x1080 BENCH_DPR=2 for issue 9's second size.
const [WIDTH, HEIGHT] = (process.env.BENCH_SIZE ?? "1366x768").split("x").map(Number);
const DPR = Number(process.env.BENCH_DPR ?? 1);

const quantile = (values, q) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
};
const ms = (value) => (value == null ? "not found" : `${value.toFixed(2)} ms`);

// When the first plot's frame was painted (ms after navigation start): the
// end of the long animation frame (its task alone is over 50 ms) that holds
// the draw (window.forcetrack.firstPlotMs, when the draw returned). Found by
// the browser's long-animation-frame timing, not by a task queued after the
// paint, which a task of the test harness can delay. Null if none holds it
// (a frame under 50 ms, which a much faster machine could give).
const paintedFirstPlot = (page) => page.evaluate(async () => {
  const drawnAt = window.forcetrack.firstPlotMs;
  const holding = () => performance.getEntriesByType("long-animation-frame")
    .find((frame) => frame.startTime <= drawnAt && drawnAt <= frame.startTime + frame.duration);
  // The entry is reported a little after its frame.
  for (let wait = 0; wait < 40 && !holding(); wait += 1) await new Promise((done) => setTimeout(done, 25));
  const frame = holding();
  return frame ? frame.startTime + frame.duration : null;
});

const { page: firstPage, problems, close } = await openPage(url, {
  viewport: { width: WIDTH, height: HEIGHT },
  deviceScaleFactor: DPR,
});
let report;
try {
  // The first load of a just-launched browser (its renderer process is
  // started by this navigation), then warm loads: each in a new tab of the
  // same browser (no HTTP cache: the server sends `no-store`), the one before
  // closed.
  await loadAndWaitForFirstPlot(firstPage, url);
  const coldFirstPlotMs = await paintedFirstPlot(firstPage);
  let page = firstPage;
  const warmFirstPlots = [];
  const warmFirstDraws = [];
  for (let i = 0; i < WARM_LOADS; i += 1) {
    const next = await page.context().newPage();
    await page.close();
    page = next;
    await loadAndWaitForFirstPlot(page, url);
    warmFirstDraws.push(await page.evaluate(() => window.forcetrack.firstPlotMs));
    warmFirstPlots.push(await paintedFirstPlot(page));
  }
  // A load whose frame was not a long one is timed at its draw, and counted.
  const timedAtDraw = warmFirstPlots.filter((value) => value === null).length;
  warmFirstPlots.forEach((value, i) => { if (value === null) warmFirstPlots[i] = warmFirstDraws[i]; });
  const firstPlotMs = WARM_LOADS > 0 ? quantile(warmFirstPlots, 0.5) : coldFirstPlotMs;
  const firstDrawMs = WARM_LOADS > 0 ? quantile(warmFirstDraws, 0.5) : null;
  // Where start-up time goes: app.js sets these marks (ms after navigation start).
  const startup = await page.evaluate(() => {
    const phases = { dom_content_loaded: performance.getEntriesByType("navigation")[0]?.domContentLoadedEventEnd };
    for (const mark of performance.getEntriesByType("mark")) {
      if (mark.name.startsWith("forcetrack:")) phases[mark.name.slice("forcetrack:".length)] = mark.startTime;
    }
    return phases;
  });

  const pinned = await page.evaluate((count) => {
    const { model, redrawNow } = window.forcetrack;
    for (let i = 0; i < count; i += 1) {
      model.set_param("k", 20 + 10 * i);
      redrawNow();
      document.getElementById("pin").click();
    }
    model.set_param("k", 25);
    redrawNow();
    return window.forcetrack.pins().length;
  }, PINS);

  // Inputs arrive at random moments relative to the display's frames, as a
  // user's do; each waits for the redraw it caused.
  const measureInputs = (count) => page.evaluate(async (count) => {
    const slider = document.getElementById("fd-range");
    const latency = [];
    const painted = [];
    const sim = [];
    const draw = [];
    for (let i = 0; i < count; i += 1) {
      await new Promise((done) => setTimeout(done, Math.random() * 17));
      // Drawn: the redraw returned. Painted: a task queued from the redraw
      // runs only after the browser has rendered that frame.
      const drawn = new Promise((done) => window.addEventListener("forcetrack:frame", (e) => {
        const drawnAt = performance.now();
        setTimeout(() => done({ frame: e.detail, drawnAt, paintedAt: performance.now() }), 0);
      }, { once: true }));
      const start = performance.now();
      slider.value = i % 2 === 0 ? "1.05" : "1";
      slider.dispatchEvent(new Event("input", { bubbles: true }));
      const { frame, drawnAt, paintedAt } = await drawn;
      latency.push(drawnAt - start);
      painted.push(paintedAt - start);
      sim.push(frame.sim_ms);
      draw.push(frame.draw_ms);
    }
    return { latency, painted, sim, draw };
  }, count);
  const inputs = await measureInputs(INPUTS);
  // The step-by-step section (schematic, poles) is drawn only while in view:
  // the same inputs with it scrolled into view, and the cursor measured so.
  await page.evaluate(async () => {
    document.getElementById("schematic").scrollIntoView({ block: "center" });
    await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
  });
  const inputsTeachInView = await measureInputs(INPUTS);

  // An input storm: inputs sent back to back for 2 s (each one a message
  // after the last one's handler, no timer's clamp), far faster than any
  // drag: the redraws coalesce, and the frames rendered (animation frames)
  // must stay at the display's rate.
  const storm = await page.evaluate(async () => {
    const slider = document.getElementById("fd-range");
    let redraws = 0;
    const counted = () => { redraws += 1; };
    window.addEventListener("forcetrack:frame", counted);
    const frames = [];
    let running = true;
    const onFrame = (t) => { frames.push(t); if (running) requestAnimationFrame(onFrame); };
    requestAnimationFrame(onFrame);
    const channel = new MessageChannel();
    const nextTask = () => new Promise((done) => { channel.port1.onmessage = () => done(); channel.port2.postMessage(0); });
    const start = performance.now();
    let inputs = 0;
    while (performance.now() - start < 2000) {
      slider.value = String(1 + (inputs % 20) * 0.01);
      slider.dispatchEvent(new Event("input", { bubbles: true }));
      inputs += 1;
      await nextTask();
    }
    const seconds = (performance.now() - start) / 1000;
    running = false;
    window.removeEventListener("forcetrack:frame", counted);
    const intervals = frames.slice(1).map((t, i) => t - frames[i]);
    // Back to F_d = 1: what is measured next runs the configuration it did before the storm.
    const settled = new Promise((done) => window.addEventListener("forcetrack:frame", done, { once: true }));
    slider.value = "1";
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    await settled;
    return { inputs, redraws, framesPerSecond: frames.length / seconds, longestFrameMs: Math.max(...intervals) };
  });

  const memory = await page.evaluate((count) => {
    const { model, redrawNow, memoryBytes } = window.forcetrack;
    redrawNow(); // warm: buffers at full size
    const before = memoryBytes();
    const start = performance.now();
    for (let i = 0; i < count; i += 1) {
      model.set_param("ke", i % 2 === 0 ? 51 : 50);
      if (redrawNow() === null) throw new Error(`redraw ${i} failed`);
    }
    const elapsed = performance.now() - start;
    return { before, after: memoryBytes(), perRedrawMs: elapsed / count };
  }, REDRAWS);

  // The time cursor: schematic (in view, as scrolled above), readout and the
  // five panels' lines, per move of the scrub slider (its input handler
  // runs synchronously).
  const cursor = await page.evaluate(() => {
    const slider = document.getElementById("cursor-time");
    const times = [];
    for (let i = 0; i < 400; i += 1) {
      slider.value = String((i % 100) * 0.05);
      const start = performance.now();
      slider.dispatchEvent(new Event("input"));
      times.push(performance.now() - start);
    }
    return times;
  });

  // A 60 s horizon at α = 1e-9 (about 22,000 steps): simulation and drawing
  // per update (the controls' k_e moved between 50 and 51).
  const long = await page.evaluate(() => {
    const { model, redrawNow } = window.forcetrack;
    model.set_param("t_end", 60);
    model.set_param("alpha", 1e-9);
    const updates = [];
    for (let i = 0; i < 16; i += 1) {
      model.set_param("ke", i % 2 === 0 ? 51 : 50);
      const frame = redrawNow();
      if (frame === null) throw new Error("the 60 s run failed");
      updates.push({ sim: frame.sim_ms, draw: frame.draw_ms, steps: frame.steps });
    }
    return updates;
  });

  const wasmBytes = statSync(wasmPath).size;
  const wasmGzipBytes = gzipSync(readFileSync(wasmPath)).length;
  const work = inputs.sim.map((s, i) => s + inputs.draw[i]);
  report = {
    pins: pinned,
    first_plot_ms: firstPlotMs,
    first_plot_cold_ms: coldFirstPlotMs,
    first_plot_warm_ms: warmFirstPlots,
    first_plot_drawn_ms: firstDrawMs,
    first_plot_drawn_warm_ms: warmFirstDraws,
    first_plot_timed_at_draw: timedAtDraw,
    startup_ms: startup,
    input_to_frame_median_ms: quantile(inputs.latency, 0.5),
    input_to_frame_p90_ms: quantile(inputs.latency, 0.9),
    input_to_frame_p95_ms: quantile(inputs.latency, 0.95),
    input_to_paint_median_ms: quantile(inputs.painted, 0.5),
    teach_in_view_input_to_frame_median_ms: quantile(inputsTeachInView.latency, 0.5),
    teach_in_view_input_to_frame_p95_ms: quantile(inputsTeachInView.latency, 0.95),
    sim_median_ms: quantile(inputs.sim, 0.5),
    draw_median_ms: quantile(inputs.draw, 0.5),
    work_median_ms: quantile(work, 0.5),
    redraw_mean_ms: memory.perRedrawMs,
    long_horizon_steps: long[0].steps,
    long_horizon_sim_median_ms: quantile(long.map((u) => u.sim), 0.5),
    long_horizon_draw_median_ms: quantile(long.map((u) => u.draw), 0.5),
    long_horizon_update_median_ms: quantile(long.map((u) => u.sim + u.draw), 0.5),
    long_horizon_update_p90_ms: quantile(long.map((u) => u.sim + u.draw), 0.9),
    storm_inputs: storm.inputs,
    storm_redraws: storm.redraws,
    storm_frames_per_s: storm.framesPerSecond,
    storm_longest_frame_ms: storm.longestFrameMs,
    cursor_median_ms: quantile(cursor, 0.5),
    cursor_p95_ms: quantile(cursor, 0.95),
    memory_before_bytes: memory.before,
    memory_after_bytes: memory.after,
    wasm_bytes: wasmBytes,
    wasm_gzip_bytes: wasmGzipBytes,
  };
  console.log(`window ${WIDTH}×${HEIGHT} at ${DPR}×`);
  console.log(`first plot painted, after navigation start, warm (median of ${WARM_LOADS} loads in new tabs): ${ms(firstPlotMs)} (${warmFirstPlots.map((v) => Math.round(v)).join(", ")})`);
  console.log(`  its draw returned at ${ms(firstDrawMs)} (${warmFirstDraws.map((v) => Math.round(v)).join(", ")})`);
  if (timedAtDraw > 0) console.log(`  ${timedAtDraw} of ${WARM_LOADS} loads timed at the draw: their frame was under 50 ms, so not in the long-animation-frame timing`);
  console.log(`  the browser's first load (its renderer started by it), painted: ${ms(coldFirstPlotMs)}`);
  console.log(`  start-up phases of the last load (ms after navigation start): ${Object.entries(startup).map(([k, v]) => `${k} ${Math.round(v)}`).join(", ")}`);
  console.log(`pinned runs drawn over each redraw: ${pinned}`);
  console.log(`slider input -> redrawn frame (${INPUTS} inputs): median ${ms(report.input_to_frame_median_ms)}, p90 ${ms(report.input_to_frame_p90_ms)}, p95 ${ms(report.input_to_frame_p95_ms)}`);
  console.log(`slider input -> frame rendered by the browser: median ${ms(report.input_to_paint_median_ms)}`);
  console.log(`  of which simulation ${ms(report.sim_median_ms)}, drawing ${ms(report.draw_median_ms)} (medians); the rest is the page's other updates and, for an input coalesced into the next animation frame, the wait for it`);
  console.log(`  the same with the step-by-step section (schematic, poles) in view: median ${ms(report.teach_in_view_input_to_frame_median_ms)}, p95 ${ms(report.teach_in_view_input_to_frame_p95_ms)}`);
  console.log(`input storm (inputs back to back for 2 s): ${storm.inputs} inputs, ${storm.redraws} redraws, ${storm.framesPerSecond.toFixed(1)} frames rendered a second, the longest ${ms(storm.longestFrameMs)}`);
  console.log(`${REDRAWS} back-to-back redraws: ${ms(memory.perRedrawMs)} each`);
  console.log(`time cursor moved (schematic, readout, five lines; 400 moves): median ${ms(report.cursor_median_ms)}, p95 ${ms(report.cursor_p95_ms)}`);
  console.log(`60 s horizon at α = 1e-9 (${report.long_horizon_steps} steps), per update: simulation ${ms(report.long_horizon_sim_median_ms)} + drawing ${ms(report.long_horizon_draw_median_ms)}; the sum's median ${ms(report.long_horizon_update_median_ms)}, p90 ${ms(report.long_horizon_update_p90_ms)} (16 updates)`);
  console.log(`wasm memory: ${memory.before} bytes before, ${memory.after} bytes after ${REDRAWS} redraws (${memory.after === memory.before ? "no growth" : `grew ${memory.after - memory.before} bytes`})`);
  console.log(`wasm size: ${(wasmBytes / 1024).toFixed(1)} KB (${(wasmGzipBytes / 1024).toFixed(1)} KB gzipped)`);
  if (problems.length > 0) console.log(`page problems:\n  ${problems.join("\n  ")}`);
  console.log(JSON.stringify(report));
} finally {
  await close();
}
process.exit(report && report.memory_after_bytes === report.memory_before_bytes && problems.length === 0 ? 0 : 1);
