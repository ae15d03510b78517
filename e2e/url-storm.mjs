// 1,000 hostile or random links in headless Chromium (`cargo xtask test`
// runs it after monkey.mjs): a seeded generator of queries with huge and
// tiny numbers, NaN and ∞, `<script>` and markup, 10 kB values, repeated
// keys, Unicode, percent-encoding errors and random pin and map encodings.
// STORM_IN_PAGE of them (970 by default) are applied to the running page
// through `window.forcetrack.loadLink` (the code path of a load, without
// the reload), the rest (STORM_LOADS, 30; a load takes ~1 s) by navigating to them. Fails on
// any console error, uncaught exception or CSP violation, on "NaN" in any
// number the page shows or a non-finite value in the run drawn, on markup
// or a style from the link, on wasm memory growth after warm-up, and if
// after the storm a slider no longer redraws within a frame. Prints one
// line per phase and `N passed, M failed` (cargo xtask test reads that line).
import { loadAndWaitForFirstPlot, openPage, pageUrl, seededRandom, sliderLatencies } from "./browser.mjs";

const url = pageUrl();
const IN_PAGE = Number(process.env.STORM_IN_PAGE ?? 970);
const LOADS = Number(process.env.STORM_LOADS ?? 30);
const SEED = Number(process.env.STORM_SEED ?? 20261216);
const WARM_UP = 200;

const random = seededRandom(SEED);
const pick = (list) => list[Math.floor(random() * list.length)];
const chance = (p) => random() < p;

const { page, problems, close } = await openPage(url);
await loadAndWaitForFirstPlot(page, url);
const schema = await page.evaluate(() => window.forcetrack.schema.map((spec) => ({
  name: spec.name, min: spec.min, max: spec.max, slider: spec.slider,
})));
const NAMES = schema.map((spec) => spec.name);
const SLIDERS = schema.filter((spec) => spec.slider).map((spec) => spec.name);
const SELECTS = {
  preset: ["trial-a", "trial-b"], integrator: ["accurate", "ode45"], controller: ["adaptive", "frozen"],
  setpoint: ["constant", "step", "ramp", "sine"], velocity: ["measured", "difference"],
  map_metric: ["settling_time", "iae", "peak_force", "overshoot_pct"], map_colour: ["linear", "log"], map_points: ["16", "32", "64"],
};

/** A value a slider could have (most random links should also run). */
function plausible(name) {
  const spec = schema.find((s) => s.name === name);
  const lo = spec.slider ? spec.slider.min : Math.max(spec.min, 0);
  const hi = spec.slider ? spec.slider.max : Math.min(spec.max, lo + 10);
  const value = spec.slider?.scale === "log" ? 10 ** (Math.log10(lo) + random() * (Math.log10(hi) - Math.log10(lo))) : lo + random() * (hi - lo);
  return String(Number(value.toPrecision(1 + Math.floor(random() * 6))));
}

const HOSTILE_NUMBERS = ["1e308", "1e400", "-1e400", "1e-320", "5e-324", "-0", "0", "NaN", "nan", "Infinity", "-Infinity", "∞",
  "9".repeat(310), `0.${"0".repeat(400)}1`, "1e", "e5", "--1", "+5", "0x10", "0b1", "1_000", "1,5", " 5", "5 ", "١٢", "二十", "1e-7",
  "-5", "4294967296", "0.5", "1e9", "", "."];
const HOSTILE_TEXT = ["<script>alert(1)</script>", "<img src=x onerror=alert(1)>", "<b>x</b>", "\"onload=\"alert(1)", "javascript:alert(1)",
  "</style><style>*{color:red}</style>", "url(javascript:alert(1))", "${alert(1)}", "\u202e\u0644\u0627", "\u200b\u200d", "🦀🧪",
  "Ω≈ç√∫", "\u0000", "%", "%E0%A4%A", "%ZZ", "%00", "%FF%FE", "%C0%AF", "%2", "%%%", "%u0041", "&&&", "===", ";;;", ":::", ",,,"];

function hostileValue() {
  const roll = random();
  if (roll < 0.45) return pick(HOSTILE_NUMBERS);
  if (roll < 0.75) return pick(HOSTILE_TEXT);
  if (roll < 0.85) return pick(["9", "a", "<", "%", "é"]).repeat(10_240 / (1 + Math.floor(random() * 4)));
  return String((random() - 0.5) * 10 ** Math.floor(random() * 40 - 20));
}

/** A random pin code: mostly real `name:value` pairs, some garbage. */
function pinCode() {
  const items = [];
  const count = Math.floor(random() * 5);
  for (let i = 0; i < count; i += 1) {
    const roll = random();
    if (roll < 0.55) items.push(`${pick(SLIDERS)}:${plausible(pick(SLIDERS))}`);
    else if (roll < 0.7) items.push(`${pick(NAMES)}:${hostileValue()}`);
    else if (roll < 0.8) items.push(`${pick(Object.keys(SELECTS).slice(0, 5))}:${pick(pick(Object.values(SELECTS)))}`);
    else if (roll < 0.9) items.push(pick(HOSTILE_TEXT));
    else items.push(`${pick(NAMES)}=${plausible(pick(SLIDERS))}`);
  }
  return items.join(chance(0.9) ? "," : pick([";", "&", ":", ",,"]));
}

/** A random map axis: a slider's name, a range (valid or not), or garbage. */
function mapAxis() {
  const roll = random();
  const name = chance(0.9) ? pick(SLIDERS) : pick(NAMES.concat(["q", "<b>"]));
  if (roll < 0.3) return name;
  if (roll < 0.75) {
    const [a, b] = [plausible(name), plausible(name)].map(Number).sort((x, y) => x - y);
    return `${name}:${a}:${b}${chance(0.5) ? `:${pick(["lin", "log", "cubic", ""])}` : ""}`;
  }
  return `${name}:${hostileValue()}:${hostileValue()}${chance(0.3) ? ":log" : ""}`;
}

/** One random link's query (raw: the page reads it as a browser would). */
function randomQuery() {
  const pairs = [];
  const count = 1 + Math.floor(random() * 8);
  for (let i = 0; i < count; i += 1) {
    const roll = random();
    let key;
    let value;
    if (roll < 0.35) {
      key = pick(NAMES);
      value = chance(0.5) ? plausible(pick(SLIDERS.includes(key) ? [key] : SLIDERS)) : hostileValue();
    } else if (roll < 0.5) {
      key = pick(Object.keys(SELECTS));
      value = chance(0.7) ? pick(SELECTS[key]) : hostileValue();
    } else if (roll < 0.65) {
      key = "pins";
      const pins = Array.from({ length: Math.floor(random() * 8) }, pinCode);
      value = pins.join(";");
    } else if (roll < 0.78) {
      key = pick(["map_x", "map_y"]);
      value = mapAxis();
    } else if (roll < 0.84) {
      key = "map_points";
      value = pick(["8", "16", "32", "100", "1e3", "-64", "64.0", hostileValue()]);
    } else if (roll < 0.92) {
      key = pick(HOSTILE_TEXT.concat(["q", "K", "k ", "__proto__", "constructor", "ключ", "键"]));
      value = hostileValue();
    } else {
      key = pick(NAMES);
      value = plausible(key);
      // Repeated keys: the first is used, the rest listed.
      for (let r = Math.floor(random() * 20); r > 0; r -= 1) pairs.push(`${key}=${hostileValue().slice(0, 30)}`);
    }
    pairs.push(chance(0.97) ? `${key}=${value}` : key);
  }
  let query = `?${pairs.join("&")}`;
  if (chance(0.05)) query += `&${"k=1&".repeat(600)}`; // over 2,000 characters: cut
  return query;
}

/** What the page shows after a link (run in the page; checked by `inspect`). */
function pageView() {
  const shownText = ["metrics", "cursor-readout", "frame-stats", "map-stats", "pin-table", "pinned", "stale", "pole-note"]
    .map((id) => document.getElementById(id)?.textContent ?? "").join(" ");
  const run = window.forcetrack.shown();
  const finals = run.is_empty() ? {} : run.finals();
  const pinFinals = window.forcetrack.pins().map((pin) => pin.finals());
  const styled = [...document.querySelectorAll("[style]")].map((element) =>
    `${element.tagName}${element.classList.contains("panel-cursor") ? ".panel-cursor" : ""}: ${element.getAttribute("style")}`);
  // The page's own styles, numbers it computed: the plots' top (the phone's
  // sticky strip) and each time cursor line's height and place.
  const number = "-?\\d+(?:\\.\\d+)?(?:e-?\\d+)?";
  const own = [
    /^DIV: --plots-top: \d+px;$/,
    new RegExp(`^DIV\\.panel-cursor: height: ${number}px; transform: translate\\(${number}px, ${number}px\\);$`),
  ];
  const handlers = [...document.querySelectorAll("*")].filter((element) => [...element.attributes].some((a) => a.name.startsWith("on"))).length;
  return {
    memory: window.forcetrack.memoryBytes(),
    nan: /\bNaN\b/.test(shownText) ? shownText.slice(0, 200) : null,
    finite: [finals, ...pinFinals].every((values) => Object.values(values).every((v) => v === null || Number.isFinite(v))),
    markup: document.querySelectorAll("script").length === 1 && document.querySelectorAll("img, b, iframe, object, embed, style").length === 0 && handlers === 0,
    styled: styled.filter((text) => !own.some((pattern) => pattern.test(text))),
    alerted: window.__alerted === true,
    frames: window.forcetrack.frames,
  };
}

function inspect(state) {
  if (state.nan) return `NaN shown: ${state.nan}`;
  if (!state.finite) return "a drawn run has a non-finite final value";
  if (!state.markup || state.alerted) return "markup or a handler from the link";
  if (state.styled.length > 0) return `a style from the link: ${state.styled.join("; ").slice(0, 200)}`;
  if (problems.length > 0) return problems.map((problem) => problem.slice(0, 300)).join("; ");
  return null;
}

const results = [];
function report(name, ok, detail = "") {
  results.push(ok);
  console.log(`${ok ? "ok  " : "FAIL"}  ${name}${detail ? `\n      ${detail}` : ""}`);
}

let failure = null;
/** The three slowest links, [ms, query]. */
const slowest = [];
let memoryAfterWarmUp = null;
let largestMemory = 0;
try {
  await page.evaluate(() => {
    window.alert = () => {
      window.__alerted = true;
    };
  });
  // pageView installed in the page (through the debugger protocol: the CSP forbids eval to the page itself).
  await page.evaluate(`window.stormView = ${pageView.toString()}`);
  let started = Date.now();
  for (let i = 0; i < IN_PAGE && !failure; i += 1) {
    const query = randomQuery();
    try {
      // The link applied, then one animation frame (its run is drawn at once,
      // or in the page's own frame callback, registered before this one), then
      // what the page shows: one round trip.
      const linkStarted = Date.now();
      const state = await page.evaluate((query) => new Promise((done) => {
        window.forcetrack.loadLink(query);
        requestAnimationFrame(() => done(window.stormView()));
        setTimeout(() => done({ timedOut: true }), 30_000);
      }), query);
      if (state.timedOut) throw new Error("no frame within 30 s");
      slowest.push([Date.now() - linkStarted, query.slice(0, 120)]);
      slowest.sort((a, b) => b[0] - a[0]).splice(3);
      const why = inspect(state);
      if (why) failure = `link ${i} ${JSON.stringify(query.slice(0, 300))}: ${why}`;
      largestMemory = Math.max(largestMemory, state.memory);
      if (i === WARM_UP - 1) {
        memoryAfterWarmUp = state.memory;
        largestMemory = state.memory;
      }
    } catch (error) {
      failure = `link ${i} ${JSON.stringify(query.slice(0, 300))}: ${error.message}`;
    }
  }
  report(`${IN_PAGE} random links (seed ${SEED}) applied in the page in ${((Date.now() - started) / 1000).toFixed(0)} s: no console error, exception, NaN, markup or style`,
    failure === null, failure ?? `slowest: ${slowest.map(([ms, q]) => `${ms} ms ${JSON.stringify(q)}`).join("; ")}`);

  // Memory: after warm-up only what is held may grow it: up to five pinned
  // Runs and the overlay slots, as in monkey.mjs: 4 MiB is the bound.
  const grown = memoryAfterWarmUp === null ? 0 : largestMemory - memoryAfterWarmUp;
  report(`wasm memory after warm-up (link ${WARM_UP}) ${memoryAfterWarmUp} bytes, largest seen ${largestMemory}`,
    memoryAfterWarmUp !== null && grown <= 4 * 1024 * 1024, `grew by ${grown} bytes`);

  // The rest as real navigations: the load path itself.
  started = Date.now();
  let loadFailure = null;
  for (let i = 0; i < LOADS && !loadFailure; i += 1) {
    // A request line of at most 8 kB, as servers take (the xtask server answers 400 beyond).
    let query = randomQuery();
    while (new URL(query, url).href.length > 8_000) query = randomQuery();
    try {
      await page.waitForLoadState("networkidle");
      await page.goto(new URL(query, url).href);
      await page.waitForFunction(
        () => window.forcetrack && (window.forcetrack.frames > 0 || !document.getElementById("param-error").hidden),
        null,
        { timeout: 15_000 },
      );
      await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      const why = inspect(await page.evaluate(pageView));
      if (why) loadFailure = `load ${i} ${JSON.stringify(query.slice(0, 300))}: ${why}`;
    } catch (error) {
      loadFailure = `load ${i} ${JSON.stringify(query.slice(0, 300))}: ${error.message}`;
    }
  }
  report(`${LOADS} random links loaded by navigation in ${((Date.now() - started) / 1000).toFixed(0)} s: the same`, loadFailure === null, loadFailure ?? "");

  // Still alive: a slider answers within a frame.
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, url);
  const latencies = await sliderLatencies(page);
  report(`after the storm a slider redraws in ${latencies[0].toFixed(1)} ms (5 inputs: ${latencies.map((ms) => ms.toFixed(1)).join(", ")} ms)`,
    latencies[0] < 1000 / 60, "");
  report("no console errors, page errors or CSP violations", problems.length === 0,
    problems.slice(0, 5).map((problem) => problem.slice(0, 300)).join("\n      "));
} finally {
  await close();
}
const failed = results.filter((ok) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
