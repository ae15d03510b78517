// A seeded property test of the page's tick and scale routines, in headless
// Chromium (`cargo xtask test` runs it after monkey.mjs): www/ticks.js and
// what draws with it, the gain map's axes and colour bar (MapAxis,
// ColourScale in www/map-draw.js), the pole plot's reach and the
// schematic's force bar. TICK_PAIRS pairs lo, hi (4,000 by default) that
// are equal, a few ulps apart, reversed, ±0, subnormal, huge, NaN or ±∞:
// every routine returns at most 24 ticks, all finite, inside the range,
// ascending, in microseconds (under 50 µs on average over the quickest of
// three passes, no call over 5 ms). Then the gain map is painted from worker
// messages made here (every cell the same value, cells a few ulps apart,
// every cell failed, ±∞ cells, an axis a few ulps wide), through every
// metric and both colour scales: each paint is quick and the page still
// answers. A screenshot of the map with a constant metric is saved. Prints
// `N passed, M failed` (cargo xtask test reads that line).
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { loadAndWaitForFirstPlot, openPage, pageUrl, seededRandom, sliderLatencies } from "./browser.mjs";

const url = pageUrl();
const PAIRS = Number(process.env.TICK_PAIRS ?? 4000);
const SEED = Number(process.env.TICK_SEED ?? 20261225);
const artifacts = process.env.FORCETRACK_ARTIFACTS ?? join(import.meta.dirname, "..", "e2e-artifacts");
mkdirSync(artifacts, { recursive: true });
/** A routine that has not returned in this long is taken as hung (the page is then stuck in it). */
const HUNG_MS = 10_000;

const random = seededRandom(SEED);
const pick = (list) => list[Math.floor(random() * list.length)];

/** `value` moved by `k` units in the last place (toward +∞ for a positive value, −∞ for a negative one). */
function ulpsFrom(value, k) {
  const bits = new BigInt64Array(new Float64Array([value]).buffer);
  bits[0] += BigInt(k);
  return new Float64Array(bits.buffer)[0];
}

const SPECIAL = [0, -0, Number.MIN_VALUE, 1e-310, 2.2250738585072014e-308, 1e-300, 1e-12, 0.0700000000000001, 0.07, 1, -1, 7.5,
  1e5, 1e300, -1e300, Number.MAX_VALUE, -Number.MAX_VALUE, Number.NaN, Infinity, -Infinity];

/** A double of any size and sign (subnormal to 1.8e308), or a special one. */
function anyValue() {
  if (random() < 0.3) return pick(SPECIAL);
  const sign = random() < 0.3 ? -1 : 1;
  return sign * 10 ** (-325 + random() * 633.25);
}

/** A seeded pair lo, hi: special, a few ulps apart, relatively close, or unrelated; sometimes reversed. */
function pair() {
  const kind = random();
  const lo = anyValue();
  let hi;
  if (kind < 0.35) hi = ulpsFrom(lo, Math.floor(random() * 9));
  else if (kind < 0.5) hi = lo * (1 + 10 ** (-16 + random() * 10));
  else if (kind < 0.6) hi = lo;
  else hi = anyValue();
  return random() < 0.3 ? [hi, lo] : [lo, hi];
}

const results = [];
function report(name, ok, detail = "") {
  results.push(ok);
  console.log(`${ok ? "ok  " : "FAIL"}  ${name}${detail ? `\n      ${detail}` : ""}`);
}

/** `page.evaluate`, or an error once it has taken HUNG_MS (a routine that never returns). */
async function bounded(page, fn, arg) {
  let timer;
  const hung = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`no answer within ${HUNG_MS / 1000} s: the page is stuck`)), HUNG_MS);
  });
  try {
    return await Promise.race([page.evaluate(fn, arg), hung]);
  } finally {
    clearTimeout(timer);
  }
}

/**
 * In the page: runs routine `name` on every pair and checks its ticks.
 * Returns {checked, skipped, meanUs, maxMs, bad: [first few failures]}.
 */
function checkRoutine([name, pairs]) {
  return (async () => {
    const { ColourScale, MapAxis } = await import("./map-draw.js");
    const ticks = name.includes("Ticks(") ? await import("./ticks.js") : null;
    const LIMIT = 24;
    // The finite ends in order, as the map's colour range takes them from its cells.
    const ends = (lo, hi) => {
      const finite = [lo, hi].filter(Number.isFinite);
      return finite.length === 0 ? null : [Math.min(...finite), Math.max(...finite)];
    };
    /** Each routine: (lo, hi) → {ticks, range: [a, b] they must lie in, check(): extra failure or null}, or null (no such input). */
    const routines = {
      "map colour bar, linear": (lo, hi) => {
        const range = ends(lo, hi);
        if (!range) return null;
        const scale = new ColourScale(range[0], range[1], false, "");
        return { ticks: scale.ticks(), range, scale };
      },
      "map colour bar, log": (lo, hi) => {
        const range = ends(lo, hi);
        if (!range) return null;
        const scale = new ColourScale(range[0], range[1], true, "");
        return { ticks: scale.ticks(), range, scale };
      },
      "map axis, linear": (lo, hi) => {
        const range = ends(lo, hi);
        if (!range) return null;
        return { ticks: new MapAxis([range[0], (range[0] + range[1]) / 2, range[1]], false, "").ticks(), range };
      },
      "map axis, log": (lo, hi) => {
        const range = ends(lo, hi);
        if (!range || !(range[0] > 0)) return null; // the map's log axes are positive (GainMap.axis)
        return { ticks: new MapAxis([range[0], range[1]], true, "").ticks(), range };
      },
      "linearTicks(lo, hi, 5)": (lo, hi) => ({ ticks: ticks.linearTicks(lo, hi, 5), range: ends(lo, hi) }),
      "logTicks(lo, hi)": (lo, hi) => ({ ticks: ticks.logTicks(lo, hi), range: ends(lo, hi) }),
    };
    const routine = routines[name];
    const bad = [];
    let checked = 0;
    let skipped = 0;
    // The mean from the quickest of three passes over every pair (the
    // clock ticks in 0.1 ms: one call is too quick for it).
    let quickestPass = Infinity;
    for (let pass = 0; pass < 3; pass += 1) {
      const started = performance.now();
      for (const [lo, hi] of pairs) routine(lo, hi);
      quickestPass = Math.min(quickestPass, performance.now() - started);
    }
    let maxMs = 0;
    for (const [lo, hi] of pairs) {
      // The slowest call, each the quickest of three: the routine's own time, not a pause of the machine's.
      let out = null;
      let took = Infinity;
      for (let run = 0; run < 3; run += 1) {
        const started = performance.now();
        out = routine(lo, hi);
        took = Math.min(took, performance.now() - started);
      }
      maxMs = Math.max(maxMs, took);
      if (out === null) {
        skipped += 1;
        continue;
      }
      checked += 1;
      const { ticks: got, range, scale } = out;
      const problem = (() => {
        if (!Array.isArray(got)) return "not an array";
        if (got.length > LIMIT) return `${got.length} ticks`;
        if (range && got.length === 0) return "no tick for a range with a finite end";
        if (!range && got.length > 0) return "ticks for a range with no finite end";
        for (let i = 0; i < got.length; i += 1) {
          const v = got[i];
          if (!Number.isFinite(v)) return `tick ${v}`;
          if (v < range[0] || v > range[1]) return `tick ${v} outside [${range[0]}, ${range[1]}]`;
          if (i > 0 && !(v > got[i - 1])) return `ticks not ascending: ${got[i - 1]}, ${v}`;
        }
        if (scale) {
          for (const v of [...got, range[0], range[1], -Infinity, Infinity]) {
            const f = scale.fraction(v);
            if (!(f >= 0 && f <= 1)) return `fraction(${v}) = ${f}`;
            if (!Array.isArray(scale.rgb(v))) return `no colour for ${v}`;
          }
        }
        return null;
      })();
      if (problem && bad.length < 5) bad.push(`(${lo}, ${hi}): ${problem}; ticks ${JSON.stringify(got?.slice?.(0, 8))}`);
    }
    return { checked, skipped, meanUs: (1000 * quickestPass) / pairs.length, maxMs, bad };
  })();
}

/** In the page: the schematic's force bar and the pole plot's reach over every pair. */
function checkScales(pairs) {
  return (async () => {
    const { scaleBar, axisReach } = await import("./ticks.js");
    const bad = [];
    const started = performance.now();
    for (const [lo, hi] of pairs) {
      scaleBar(lo, Math.abs(hi));
      axisReach([lo, hi]);
    }
    const total = performance.now() - started;
    for (const [lo, hi] of pairs) {
      const bar = scaleBar(lo, Math.abs(hi));
      const reach = axisReach([lo, hi]);
      let problem = null;
      if (bar !== null && !(bar.pixels > 0 && bar.pixels <= Math.abs(hi) && bar.value > 0 && Number.isFinite(bar.value))) {
        problem = `scaleBar(${lo}, ${Math.abs(hi)}) = ${JSON.stringify(bar)}`;
      }
      const largest = Math.max(...[lo, hi].filter(Number.isFinite).map(Math.abs), 1);
      if (!(reach >= 1 && Number.isFinite(1.1 * reach) && reach >= Math.min(largest, Number.MAX_VALUE / 4))) {
        problem = `axisReach([${lo}, ${hi}]) = ${reach}`;
      }
      if (problem && bad.length < 5) bad.push(problem);
    }
    return { meanUs: (1000 * total) / pairs.length, bad };
  })();
}

const { page, problems, close } = await openPage(url);
let stuck = false;
try {
  await loadAndWaitForFirstPlot(page, url);
  const pairs = Array.from({ length: PAIRS }, pair);

  for (const name of ["map colour bar, linear", "map colour bar, log", "map axis, linear", "map axis, log",
    "linearTicks(lo, hi, 5)", "logTicks(lo, hi)"]) {
    try {
      const { checked, skipped, meanUs, maxMs, bad } = await bounded(page, checkRoutine, [name, pairs]);
      report(`${name}: ${checked} seeded pairs (seed ${SEED}${skipped ? `, ${skipped} not its input` : ""}) give ≤ 24 finite ticks inside the range, ` +
        `ascending, in ${meanUs.toFixed(2)} µs on average (${maxMs < 0.1 ? "every call within the clock's 0.1 ms tick" : `slowest ${maxMs.toFixed(1)} ms`})`,
      bad.length === 0 && meanUs < 50 && maxMs < 5, bad.join("\n      "));
    } catch (error) {
      report(`${name}: ${PAIRS} seeded pairs (seed ${SEED})`, false, error.message);
      stuck = true;
      break;
    }
  }
  if (!stuck) {
    const { meanUs, bad } = await bounded(page, checkScales, pairs);
    report(`the schematic's force bar and the pole plot's reach over ${PAIRS} pairs: finite, within their bounds, ${meanUs.toFixed(2)} µs on average`,
      bad.length === 0 && meanUs < 50, bad.join("\n      "));
  }

  if (!stuck) {
    // The map fed as its workers would feed it, with nothing else computing.
    await page.evaluate(() => {
      const map = window.forcetrack.map;
      for (const worker of map.workers) worker.terminate();
      map.workers = [];
      map.requestedOnce = true;
      document.getElementById("gain-map").scrollIntoView();
    });
    await page.waitForFunction(() => window.forcetrack.map.painter.width > 0, null, { timeout: 15_000 });
    const scenarios = [
      ["every cell the same value", "same"],
      ["cells a few ulps apart (0.0700000000000001 + 0 to 2 ulps)", "ulps"],
      ["every cell failed", "failed"],
      ["one cell +∞, one −∞, the rest 0 to 1", "infinite"],
      ["every cell +∞", "all-infinite"],
      ["cells from −1e300 to 1e300 and subnormals", "huge"],
      ["x axis a few ulps wide (K from its slider's low end to 2 ulps above)", "narrow-axis"],
      ["log y axis a few ulps wide", "narrow-log-axis"],
    ];
    for (const [what, kind] of scenarios) {
      try {
        const out = await bounded(page, async (kind) => {
          const map = window.forcetrack.map;
          const next = (value, k) => {
            const bits = new BigInt64Array(new Float64Array([value]).buffer);
            bits[0] += BigInt(k);
            return new Float64Array(bits.buffer)[0];
          };
          map.setAxis("x", "k");
          map.setAxis("y", "bt");
          if (kind === "narrow-axis") {
            const { lo } = map.GainMap.axis("k", 2);
            map.setAxis("x", `k:${lo}:${next(lo, 2)}:lin`);
          }
          if (kind === "narrow-log-axis") {
            const { lo, hi } = map.GainMap.axis("bt", 2);
            const positive = lo > 0 ? lo : hi / 2;
            map.setAxis("y", `bt:${positive}:${next(positive, 2)}:log`);
          }
          map.refresh();
          const n = map.points * map.points;
          const cells = Int32Array.from({ length: n }, (_, i) => i);
          const metrics = new Float64Array(n * 8);
          const value = (cell) => {
            switch (kind) {
              case "ulps": return next(0.0700000000000001, cell % 3);
              case "infinite": return cell === 5 ? Infinity : cell === 77 ? -Infinity : (cell % 64) / 63;
              case "all-infinite": return Infinity;
              case "huge": return [-1e300, 1e300, 5e-324, 0, 1e-310][cell % 5];
              default: return 0.0700000000000001;
            }
          };
          for (let cell = 0; cell < n; cell += 1) metrics.fill(value(cell), cell * 8, cell * 8 + 8);
          const failures = kind === "failed" ? [...cells].map((cell) => [cell, "refused here: every run failed"]) : [];
          const started = performance.now();
          map.receive({
            generation: map.generation, cells, x: new Float64Array(n).fill(1), y: new Float64Array(n).fill(1),
            metrics, failures, chunkDone: false,
          }, null);
          const times = [performance.now() - started];
          // Every metric, both colour scales: each only repaints.
          const metric = document.getElementById("map-metric");
          const scale = document.getElementById("map-scale");
          for (const option of [...metric.options]) {
            for (const colour of ["linear", "log"]) {
              metric.value = option.value;
              scale.value = colour;
              const at = performance.now();
              map.paint();
              times.push(performance.now() - at);
            }
          }
          metric.value = "contact_time";
          scale.value = "linear";
          map.paint();
          const answered = await new Promise((done) => {
            const at = performance.now();
            requestAnimationFrame(() => done(performance.now() - at));
          });
          const colour = map.colour;
          return {
            slowest: Math.max(...times),
            paints: times.length - 1,
            answered,
            ticks: colour ? colour.ticks() : null,
            constant: colour?.constant ?? null,
            xTicks: map.axes.x.ticks(),
            yTicks: map.axes.y.ticks(),
            message: map.colour ? null : (map.everyRunFailed ? "every run failed" : "no finite value"),
            level: map.paintedLevel,
          };
        }, kind);
        const expected = {
          same: () => out.constant === true && out.ticks.length === 1,
          ulps: () => out.constant === true && out.ticks.length === 1,
          failed: () => out.ticks === null && out.message === "every run failed",
          infinite: () => out.constant === false && out.ticks.length >= 2,
          "all-infinite": () => out.ticks === null && out.message === "no finite value",
          huge: () => out.ticks?.length >= 2,
          "narrow-axis": () => out.xTicks.length === 1,
          "narrow-log-axis": () => out.yTicks.length === 1,
        }[kind]();
        const ticksOk = [out.ticks ?? [], out.xTicks, out.yTicks].every((list) => list.length <= 24 && list.every(Number.isFinite));
        const ok = expected && ticksOk && out.level >= 0 && out.slowest < 100 && out.answered < 1000;
        report(`map, ${what}: painted in ${out.slowest.toFixed(1)} ms at most (${out.paints} metric × scale repaints), next frame in ${out.answered.toFixed(1)} ms; ` +
          `colour ticks ${JSON.stringify(out.ticks)}, x ticks ${JSON.stringify(out.xTicks)}, y ticks ${JSON.stringify(out.yTicks)}`,
        ok, ok ? "" : JSON.stringify(out));
        if (kind === "same") {
          await page.locator("#gain-map").screenshot({ path: join(artifacts, "map-constant-metric.png") });
        }
      } catch (error) {
        report(`map, ${what}`, false, error.message);
        stuck = true;
        break;
      }
    }
  }
  if (!stuck) {
    const latencies = await sliderLatencies(page);
    report(`after them a slider redraws in ${latencies[0].toFixed(1)} ms (5 inputs: ${latencies.map((ms) => ms.toFixed(1)).join(", ")} ms)`,
      latencies[0] < 1000 / 60);
  }
  report("no console errors, page errors or CSP violations", problems.length === 0, problems.slice(0, 5).join("\n      "));
} finally {
  // A page stuck in a loop may not close: then the browser ends with this process.
  if (stuck) await Promise.race([close(), new Promise((done) => setTimeout(done, 5000))]);
  else await close();
}
const failed = results.filter((ok) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
