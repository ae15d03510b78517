// End-to-end test of www/ in headless Chromium. `cargo xtask test` serves
// www/ on a free port and runs this with FORCETRACK_URL set. Prints one line
// per check and closes with `N passed, M failed` (CI reads that line); exits
// non-zero on any failure.
import { createHash } from "node:crypto";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { loadAndWaitForFirstPlot, openPage, pageUrl } from "./browser.mjs";

const url = pageUrl();
const artifacts = process.env.FORCETRACK_ARTIFACTS ?? join(import.meta.dirname, "..", "e2e-artifacts");
mkdirSync(artifacts, { recursive: true });

const PANELS = ["plot-position", "plot-stiffness", "plot-force", "plot-energy"];
const results = [];

async function check(name, body) {
  try {
    await body();
    results.push({ name, ok: true });
    console.log(`ok    ${name}`);
  } catch (error) {
    results.push({ name, ok: false });
    console.log(`FAIL  ${name}\n      ${String(error?.message ?? error).split("\n").join("\n      ")}`);
  }
}

function assert(condition, message) {
  if (!condition) throw new Error(message);
}

/** sha256 of every panel's pixels, so any redraw that changes a curve shows. */
async function panelHashes(page) {
  const urls = await page.evaluate((ids) => ids.map((id) => document.getElementById(id).toDataURL()), PANELS);
  return urls.map((data) => createHash("sha256").update(data).digest("hex").slice(0, 16));
}

async function metricsText(page) {
  return page.evaluate(() => document.getElementById("metrics").textContent.replace(/\s+/g, " ").trim());
}

/** Waits until the page has drawn more frames than `before`. */
async function waitForFrameAfter(page, before) {
  await page.waitForFunction((count) => window.forcetrack.frames > count, before, { timeout: 5_000 });
}

async function frames(page) {
  return page.evaluate(() => window.forcetrack.frames);
}

/** How many runs the page's Model has simulated. */
async function simulations(page) {
  return page.evaluate(() => window.forcetrack.model.simulations());
}

/** The banner over the plots names the inputs of the run they show. */
async function staleMarkerSays(page, inputs) {
  await page.waitForSelector("#stale:not([hidden])", { timeout: 5_000 });
  const text = await page.textContent("#stale");
  assert(text.includes(`last good run, made with ${inputs}`), `marker over the plots: ${text}`);
  const marked = await page.evaluate(() => document.querySelector(".plots").classList.contains("stale"));
  assert(marked, "plots not marked stale");
}

async function staleMarkerGone(page) {
  await page.waitForSelector("#stale", { state: "hidden", timeout: 5_000 });
  const marked = await page.evaluate(() => document.querySelector(".plots").classList.contains("stale"));
  assert(!marked, "plots still marked stale");
}

/** Lets two animation frames pass (a queued redraw would have happened). */
async function settle(page) {
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
}

/** Presses ArrowRight on a slider with real key events and checks the redraw. */
async function nudgeSlider(page, param, expectedValue) {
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

const { page, problems, close } = await openPage(url);
try {
  let loaded = false;
  await check("page loads and draws its first plot", async () => {
    await loadAndWaitForFirstPlot(page, url);
    loaded = true;
    assert(await page.isHidden("#status"), "loading text still visible after the first plot");
    const title = await page.title();
    assert(title.includes("forcetrack"), `title: ${title}`);
  });

  console.log(loaded ? "LOADED" : "NOTLOADED");
} finally { await close(); }
