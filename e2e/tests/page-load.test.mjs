// End-to-end: the page loads and draws, its panels, the trial B metrics, resizes, workers, CSP, a hi-DPI screen.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/page-load.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { test } from "node:test";
import { join } from "node:path";
import { PANELS, artifacts, frames, loadAndWaitForFirstPlot, openPage, pageSuite, panelHashes, settle, simulations, url, waitForFrameAfter } from "./helpers.mjs";

let page;
let problems;
const check = pageSuite((opened) => ({ page, problems } = opened));

check("page loads and draws its first plot", async () => {
  await loadAndWaitForFirstPlot(page, url);
  assert(await page.isHidden("#status"), "loading text still visible after the first plot");
  const title = await page.title();
  assert(title.includes("forcetrack"), `title: ${title}`);
});

check("the panels' canvases are opaque and painted edge to edge (no corner left black)", async () => {
  const corners = await page.evaluate((ids) => ids.map((id) => {
    const canvas = document.getElementById(id);
    const context = canvas.getContext("2d");
    const at = (x, y) => [...context.getImageData(x, y, 1, 1).data].join(",");
    const [w, h] = [canvas.width - 1, canvas.height - 1];
    return { id, alpha: context.getContextAttributes().alpha, corners: [at(0, 0), at(w, 0), at(0, h), at(w, h)] };
  }), PANELS);
  for (const { id, alpha, corners: seen } of corners) {
    assert(alpha === false, `${id}: its context has alpha ${alpha}`);
    // The light view's background, white (an opaque canvas starts black).
    assert(seen.every((pixel) => pixel === "255,255,255,255"), `${id}: corners ${seen.join(" / ")}`);
  }
});

check("all five panels are drawn (canvas pixels not blank)", async () => {
  const coverage = await page.evaluate((ids) => ids.map((id) => {
    const canvas = document.getElementById(id);
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let ink = 0;
    const colours = new Set();
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] < 200 || data[i + 1] < 200 || data[i + 2] < 200) ink += 1;
      if (i % 64 === 0) colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    }
    return { id, ink: ink / (data.length / 4), colours: colours.size, width: canvas.width, css: canvas.clientWidth };
  }), PANELS);
  for (const panel of coverage) {
    assert(panel.width === panel.css, `${panel.id}: backing width ${panel.width} != CSS width ${panel.css} at ratio 1`);
    assert(panel.ink > 0.01, `${panel.id}: only ${(panel.ink * 100).toFixed(2)} % of pixels drawn`);
    assert(panel.colours > 5, `${panel.id}: only ${panel.colours} colours (no curves?)`);
  }
});

check("trial B metrics are shown (F_e reaches F_d = 1 N)", async () => {
  const finalError = await page.textContent('[data-metric="final_force_error"]');
  const value = Number.parseFloat(finalError);
  assert(Math.abs(value) < 1e-3, `final F_e − F_d = ${finalError}`);
  const stats = await page.getAttribute("#frame-stats", "data-sim-ms");
  assert(Number(stats) > 0, `frame-stats data-sim-ms = ${stats}`);
});

check("the metrics strip shows IAE and peak |F_in| with their units", async () => {
  const iae = await page.textContent('[data-metric="iae"]');
  assert(/^\d+\.\d+ N·s$/.test(iae), `IAE cell: ${iae}`);
  const peak = await page.textContent('[data-metric="peak_abs_f_in"]');
  assert(/^\d+\.\d+ N$/.test(peak) && Number.parseFloat(peak) > 0, `peak |F_in| cell: ${peak}`);
});

check("screenshot at 1366×768 saved", async () => {
  await settle(page);
  await page.screenshot({ path: join(artifacts, "page-1366x768.png"), fullPage: true });
  await page.screenshot({ path: join(artifacts, "viewport-1366x768.png") });
});

check("a resize redraws the run on screen without re-simulating it", async () => {
  await settle(page);
  const simulationsBefore = await simulations(page);
  const hashesBefore = await panelHashes(page);
  const before = await frames(page);
  await page.setViewportSize({ width: 1000, height: 768 }); // one column of plots
  await waitForFrameAfter(page, before);
  await settle(page);
  assert((await simulations(page)) === simulationsBefore, "the resize re-simulated");
  const sizes = await page.evaluate((ids) => ids.map((id) => {
    const canvas = document.getElementById(id);
    return [canvas.width, canvas.clientWidth];
  }), PANELS);
  assert(sizes.every(([width, css]) => width === css), `backing widths after the resize: ${JSON.stringify(sizes)}`);
  assert((await panelHashes(page)).some((hash, i) => hash !== hashesBefore[i]), "no panel redrawn at its new size");
  const restored = await frames(page);
  await page.setViewportSize({ width: 1366, height: 768 });
  await waitForFrameAfter(page, restored);
  assert((await simulations(page)) === simulationsBefore, "the second resize re-simulated");
});

check("a Model runs in a Web Worker (the map's, same origin under the CSP): a cell equals the page's", async () => {
  const answer = await page.evaluate(async () => {
    const glue = await import(new URL("pkg/forcetrack_web.js", document.baseURI).href);
    const wasmModule = await WebAssembly.compileStreaming(fetch("pkg/forcetrack_web_bg.wasm"));
    const worker = new Worker("map-worker.js", { type: "module" });
    try {
      const cell = await new Promise((resolve, reject) => {
        worker.onmessage = (event) => {
          if (event.data.ready) return;
          if (event.data.error) reject(new Error(event.data.error));
          else resolve(Array.from(event.data.metrics));
        };
        worker.onerror = (event) => reject(new Error(`worker error: ${event.message}`));
        worker.postMessage({ wasmModule });
        worker.postMessage({ generation: 1, query: "preset=trial-b", x: "k", y: "bt", points: 2, cells: Int32Array.of(0) });
        setTimeout(() => reject(new Error("no answer from the worker within 10 s")), 10_000);
      });
      const model = new glue.Model();
      const here = new Float64Array(glue.GainMap.metrics_per_cell());
      new glue.GainMap(model, "k", "bt", 2).run_cell(0, here);
      return { cell, here: Array.from(here), perCell: glue.GainMap.metrics_per_cell() };
    } finally {
      worker.terminate();
    }
  });
  assert(answer.perCell > 0 && answer.cell.length === answer.perCell, `the worker sent ${JSON.stringify(answer.cell)} (${answer.perCell} metrics a cell)`);
  assert(answer.cell.every((v, i) => Object.is(v, answer.here[i])), `worker ${answer.cell} vs page ${answer.here}`);
});

check("a Content-Security-Policy is in force (an inline script is refused)", async () => {
  const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', "content");
  assert(csp?.includes("default-src 'self'") && csp.includes("script-src 'self' 'wasm-unsafe-eval'"), `CSP: ${csp}`);
  const ran = await page.evaluate(() => new Promise((resolve) => {
    window.__inlineRan = false;
    const script = document.createElement("script");
    script.textContent = "window.__inlineRan = true";
    const refused = (event) => {
      document.removeEventListener("securitypolicyviolation", refused);
      event.stopImmediatePropagation();
      resolve(window.__inlineRan);
    };
    document.addEventListener("securitypolicyviolation", refused, { capture: true });
    document.body.append(script);
    setTimeout(() => resolve(window.__inlineRan), 500);
  }));
  assert(ran === false, "an inline script ran despite the CSP");
  // The probe's own violation was reported to the console: forget it.
  const probe = (text) => text.includes("CSP violation: script-src") || text.includes("inline script");
  for (let i = problems.length - 1; i >= 0; i -= 1) if (probe(problems[i])) problems.splice(i, 1);
});

check("no console errors, page errors, failed or foreign requests", async () => {
  assert(problems.length === 0, problems.join("\n"));
});

test("hi-DPI (ratio 2): canvases backed at twice their CSS size", async () => {
  const hiDpi = await openPage(url, { deviceScaleFactor: 2 });
  try {
    await loadAndWaitForFirstPlot(hiDpi.page, url);
    const sizes = await hiDpi.page.evaluate((ids) => ids.map((id) => {
      const canvas = document.getElementById(id);
      return [canvas.width, canvas.clientWidth, canvas.height, canvas.clientHeight];
    }), PANELS);
    for (const [width, cssWidth, height, cssHeight] of sizes) {
      assert(width === 2 * cssWidth && height === 2 * cssHeight, `backing ${width}×${height} for CSS ${cssWidth}×${cssHeight}`);
    }
    assert(hiDpi.problems.length === 0, hiDpi.problems.join("\n"));
  } finally {
    await hiDpi.close();
  }
});
