// Shared set-up of the end-to-end test and the page benchmark: Debian's
// Chromium (never a downloaded browser) driven by playwright-core, in a fresh
// profile, with every console error, page error, failed response and request
// to another origin recorded as a problem.
import { accessSync, constants, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { delimiter, join } from "node:path";
import { chromium } from "playwright-core";

/** Flags that keep Chromium quiet and offline apart from the page itself. */
/**
 * mulberry32, a small seeded generator of numbers in [0, 1): the random
 * tests (monkey.mjs, url-storm.mjs) name their seed, so a failure is a
 * reproducible run.
 */
export function seededRandom(seed) {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

/** Like `command -v name`. */
export function findOnPath(name) {
  for (const dir of (process.env.PATH ?? "").split(delimiter)) {
    if (!dir) continue;
    const candidate = join(dir, name);
    try {
      accessSync(candidate, constants.X_OK);
      return candidate;
    } catch {
      // not here
    }
  }
  return null;
}

/** The page under test: `FORCETRACK_URL` or the first argument. */
export function pageUrl() {
  const url = process.env.FORCETRACK_URL ?? process.argv[2];
  if (!url) {
    console.error("usage: FORCETRACK_URL=http://127.0.0.1:PORT/ node SCRIPT.mjs  (cargo xtask test does this)");
    process.exit(2);
  }
  return url;
}

/**
 * Launches Chromium with a fresh profile and opens a page that records
 * problems. `close()` removes the profile again.
 */
export async function openPage(url, { viewport = { width: 1366, height: 768 }, deviceScaleFactor = 1 } = {}) {
  const executablePath = process.env.CHROMIUM_PATH ?? findOnPath("chromium");
  if (!executablePath) throw new Error("`chromium` is not on PATH (apt-get install chromium)");
  const profile = mkdtempSync(join(tmpdir(), "forcetrack-e2e-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport,
    deviceScaleFactor,
  });
  const origin = new URL(url).origin;
  const problems = [];
  const page = context.pages()[0] ?? (await context.newPage());
  // Every Content-Security-Policy violation the page reports is a problem.
  await context.addInitScript(() => {
    document.addEventListener("securitypolicyviolation", (event) => {
      console.error(`CSP violation: ${event.violatedDirective} blocked ${event.blockedURI}`);
    });
  });
  page.on("console", (message) => {
    if (message.type() === "error") problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  page.on("request", (request) => {
    const requested = request.url();
    if (requested.startsWith("data:") || requested.startsWith("blob:")) return;
    if (new URL(requested).origin !== origin) problems.push(`request to another origin: ${requested}`);
  });
  page.on("response", (response) => {
    if (response.status() >= 400) problems.push(`HTTP ${response.status()} for ${response.url()}`);
  });
  page.on("requestfailed", (request) => {
    const error = request.failure()?.errorText;
    // Cut short by the test's own next navigation (the page's module
    // preloads and its map worker still loading): not a failure of the
    // page. Error responses and every other network error still count.
    if (error === "net::ERR_ABORTED") return;
    problems.push(`request failed: ${request.url()} (${error})`);
  });
  const close = async () => {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { context, page, problems, close };
}

/** Loads the page and waits for its first plot (or its crash/failure text). */
export async function loadAndWaitForFirstPlot(page, url) {
  await page.goto(url);
  await page.waitForFunction(
    () => window.forcetrack?.firstPlotMs != null || document.querySelector("#status.failed, #crash:not([hidden])"),
    null,
    { timeout: 15_000 },
  );
  const failure = await page.evaluate(
    () => document.querySelector("#status.failed, #crash:not([hidden])")?.textContent ?? null,
  );
  if (failure) throw new Error(`the page did not start: ${failure}`);
}

/**
 * Still alive: five inputs to the K slider a few frames apart, each timed
 * from the input to the frame it draws, sorted. The first input of a
 * display frame is drawn at once, so the quickest must be within one 60 Hz
 * frame (the quickest: a page left with a backlog of work fails all five,
 * while other work on a 2-core machine only delays some).
 */
export function sliderLatencies(page) {
  return page.evaluate(async () => {
    const el = document.getElementById("k-range");
    const frame = () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
    const out = [];
    for (let i = 0; i < 5; i += 1) {
      await frame();
      // An input between two frames, as a user's arrives; timed to the frame it draws.
      await new Promise((done) => setTimeout(done, 4));
      const drawn = new Promise((done) => window.addEventListener("forcetrack:frame", () => done(performance.now()), { once: true }));
      const startedAt = performance.now();
      el.value = String(Number(el.value) + 1);
      el.dispatchEvent(new Event("input", { bubbles: true }));
      out.push((await drawn) - startedAt);
    }
    return out.sort((a, b) => a - b);
  });
}
