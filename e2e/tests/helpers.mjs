// Shared set-up of the end-to-end tests (e2e/tests/*.test.mjs, run by
// node:test): one Chromium per file, the page reloaded before each test so
// that every test runs alone, and the page helpers the tests share.
import assert from "node:assert/strict";
import { createHash } from "node:crypto";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { loadAndWaitForFirstPlot, openPage, pageUrl } from "../browser.mjs";

export { loadAndWaitForFirstPlot, openPage };

export const url = pageUrl();
export const artifacts = process.env.FORCETRACK_ARTIFACTS ?? join(import.meta.dirname, "..", "..", "e2e-artifacts");
mkdirSync(artifacts, { recursive: true });

export const PANELS = ["plot-position", "plot-stiffness", "plot-force", "plot-actuator", "plot-energy"];
export const VIEWPORT = { width: 1366, height: 768 };

/**
 * One browser for this file's tests. `bind` receives `{ page, problems }`
 * once it is open. Returns `check(name, body)`: a test that starts from a
 * fresh load of the page at 1366×768 (trial B, no pins, the pointer away)
 * and fails on any console error, page error, failed or foreign request
 * recorded while it ran.
 */
export function pageSuite(bind, options = {}) {
  let opened = null;
  before(async () => {
    opened = await openPage(url, options);
    bind(opened);
  });
  after(async () => {
    await opened?.close();
  });
  return (name, body) => test(name, async () => {
    const { page, problems } = opened;
    await freshPage(page, options.viewport ?? VIEWPORT);
    problems.length = 0;
    await body();
    assert(problems.length === 0, problems.join("\n"));
  });
}

/** Reloads the page at its plain URL in the given viewport. */
async function freshPage(page, viewport) {
  const size = page.viewportSize();
  if (size?.width !== viewport.width || size?.height !== viewport.height) await page.setViewportSize(viewport);
  await page.mouse.move(0, 0);
  // Leaving a page while its workers still fetch the glue aborts those fetches.
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, url);
}

/** sha256 of every panel's pixels, so any redraw that changes a curve shows. */
export async function panelHashes(page) {
  const urls = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).toDataURL()), PANELS);
  return urls.map((data) => createHash("sha256").update(data).digest("hex").slice(0, 16));
}

export async function metricsText(page) {
  return page.evaluate(() => document.getElementById("metrics").textContent.replace(/\s+/g, " ").trim());
}

/**
 * Waits until the page has drawn more frames than `before`, and what follows
 * the run below the plots (a paint later while off screen) has caught up.
 */
export async function waitForFrameAfter(page, before) {
  await page.waitForFunction((count) => window.forcetrack.frames > count && window.forcetrack.caughtUp(), before, { timeout: 5_000 });
}

export async function frames(page) {
  return page.evaluate(() => window.forcetrack.frames);
}

/** How many runs the page's Model has simulated. */
export async function simulations(page) {
  return page.evaluate(() => window.forcetrack.model.simulations());
}

/** The banner over the plots names the inputs of the run they show. */
export async function staleMarkerSays(page, inputs) {
  await page.waitForSelector("#stale:not([hidden])", { timeout: 5_000 });
  const text = await page.textContent("#stale");
  assert(text.includes(`last good run, made with ${inputs}`), `marker over the plots: ${text}`);
  const teach = await page.textContent("#teach-stale");
  assert(teach.includes(`last good run, made with ${inputs}`), `marker over the run step by step: ${teach}`);
  const marked = await page.evaluate(() => document.querySelector(".plots").classList.contains("stale"));
  assert(marked, "plots not marked stale");
}

export async function staleMarkerGone(page) {
  await page.waitForSelector("#stale", { state: "hidden", timeout: 5_000 });
  await page.waitForSelector("#teach-stale", { state: "hidden", timeout: 5_000 });
  const marked = await page.evaluate(() => document.querySelector(".plots").classList.contains("stale"));
  assert(!marked, "plots still marked stale");
}

/** Lets two animation frames pass (a queued redraw would have happened). */
export async function settle(page) {
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
}

/** Presses ArrowRight on a slider with real key events and checks the redraw. */
export async function nudgeSlider(page, param, expectedValue) {
  const hashesBefore = await panelHashes(page);
  const metricsBefore = await metricsText(page);
  const framesBefore = await frames(page);
  await page.focus(`#${param}-range`);
  await page.keyboard.press("ArrowRight");
  await waitForFrameAfter(page, framesBefore);
  const hashesAfter = await panelHashes(page);
  const metricsAfter = await metricsText(page);
  const numberBox = await page.inputValue(`input[type=number][data-param="${param}"]`);
  assert(Number(numberBox) === expectedValue, `${param} number box shows ${numberBox}, expected ${expectedValue}`);
  assert(hashesAfter.some((hash, i) => hash !== hashesBefore[i]), `no panel changed after ${param} ArrowRight`);
  assert(metricsAfter !== metricsBefore, `metrics unchanged after ${param} ArrowRight: ${metricsAfter}`);
  return { hashesBefore, hashesAfter };
}

/** The pinned runs' legend entries (`#pinned` li labels), oldest first. */
export async function pinnedLabels(page) {
  return page.$$eval("#pinned li .pin-label", (labels) => labels.map((label) => label.dataset.label));
}

/** Types `value` into a parameter's number box and waits for the redraw. */
export async function setNumber(page, param, value) {
  await page.fill(`input[type=number][data-param="${param}"]`, String(value));
  // The run made with the value on screen: any frame after the fill is not
  // enough, a redraw for another cause (the plots resized after a pin) can
  // come first. (Simulated and drawn in the same task, so it is drawn.)
  await page.waitForFunction(([param, value]) => window.forcetrack.shown().param(param) === value, [param, value], { timeout: 5_000 });
}

/** Clicks a control that only redraws (pin, unpin) and waits for that frame. */
export async function clickAndRedraw(page, selector) {
  const before = await frames(page);
  await page.click(selector);
  await waitForFrameAfter(page, before);
}

/** Pixels of a canvas (by id, or a selector) within `tolerance` of a `#rrggbb` colour in each channel. */
export async function pixelsOf(page, id, colour, tolerance = 2) {
  return page.evaluate(([id, colour, tolerance]) => {
    const wanted = [1, 3, 5].map((at) => Number.parseInt(colour.slice(at, at + 2), 16));
    const canvas = document.getElementById(id) ?? document.querySelector(id);
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let count = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (wanted.every((value, c) => Math.abs(data[i + c] - value) <= tolerance)) count += 1;
    }
    return count;
  }, [id, colour, tolerance]);
}

/**
 * Where a panel's time cursor line is, in the panel's CSS px: its middle x,
 * its top, height and width, its colour (`shown: false` if it is hidden);
 * and whether the panel's crosshair layer is shown.
 */
export async function cursorLine(page, panel) {
  return page.evaluate((panel) => {
    const element = document.querySelector(`.panel[data-panel="${panel}"]`);
    const line = element.querySelector(".panel-cursor");
    const layerShown = !element.querySelector(".panel-layer").hidden;
    if (!line || line.hidden) return { shown: false, layerShown };
    const box = line.getBoundingClientRect();
    const at = element.getBoundingClientRect();
    const [red, green, blue] = getComputedStyle(line).backgroundColor.match(/\d+/g).map(Number);
    return { shown: true, layerShown, x: box.left + box.width / 2 - at.left, top: box.top - at.top, height: box.height, width: box.width, red, green, blue };
  }, panel);
}
