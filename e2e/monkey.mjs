// A seeded monkey test of the page in headless Chromium (`cargo xtask test`
// runs it after the e2e tests): MONKEY_ACTIONS random actions (10,000 by default)
// on sliders, number boxes (random text), selects (the view among them),
// presets, pins, the gain map (clicks; its axes, their ranges, down to a few
// ulps wide or reversed, its metric and colour scale), the time cursor,
// hovering the panels and the viewport, plus a hostile URL now and then. Fails
// on any console error, uncaught exception or CSP violation, on "NaN" in any
// number the page shows, on wasm memory growth after warm-up, and if after
// the storm a slider no longer redraws within a frame. Prints one line per
// phase and `N passed, M failed` (cargo xtask test reads that line).
import { loadAndWaitForFirstPlot, openPage, pageUrl, seededRandom, sliderLatencies } from "./browser.mjs";

const url = pageUrl();
const ACTIONS = Number(process.env.MONKEY_ACTIONS ?? 10_000);
const SEED = Number(process.env.MONKEY_SEED ?? 20261215);

const random = seededRandom(SEED);
const pick = (list) => list[Math.floor(random() * list.length)];

const TEXTS = ["", "-", "1e", "1e400", "-1e400", "NaN", "0", "-0", "1e-400", "abc", "0x10", "  7 ", "9".repeat(300),
  "1.5", "25", "0.001", "1e9", "-5", "<b>x</b>", "٣", "1,5", "Infinity"];
const QUERIES = ["?k=<script>x</script>", "?k=%", "?ke=1e400&bt=-1", `?k=${"9".repeat(5000)}`, "?setpoint=sine&fd_amplitude=3",
  "?ts=0.01&noise_x=0.01&delay_samples=1", "?preset=trial-a&t_end=0.001", "?%E0%A4%A=1", "?integrator=ode45&controller=frozen"];

/** `value` moved by `k` units in the last place (a few ulps: a range of almost one value). */
function ulpsFrom(value, k) {
  const bits = new BigInt64Array(new Float64Array([value]).buffer);
  bits[0] += BigInt(k);
  return new Float64Array(bits.buffer)[0];
}

/**
 * One change of the gain map as a user makes it: an axis's parameter, its
 * range (often degenerate: equal ends, a few ulps apart, reversed, huge,
 * empty, or a random part of the slider's range) and spacing, the metric or
 * the colour scale.
 */
async function changeMap(page) {
  const choice = random();
  if (choice < 0.5) {
    const which = pick(["x", "y"]);
    // Inside the slider's range of the axis's parameter (most of the time), so that the map takes it.
    const [lo, hi] = await page.evaluate((which) => {
      const map = window.forcetrack.map;
      const { lo, hi } = map.GainMap.axis(which === "x" ? map.x : map.y, 2);
      return [lo, hi];
    }, which);
    const a = lo + random() * (hi - lo);
    const b = pick([a, ulpsFrom(a, 1), ulpsFrom(a, 3), a * (1 + 1e-15), lo, hi, lo + random() * (hi - lo), 1e300, -a, Number.NaN]);
    const [first, second] = random() < 0.8 ? [Math.min(a, b), Math.max(a, b)] : [Math.max(a, b), Math.min(a, b)];
    const texts = [String(first), String(second)].map((text) => (random() < 0.05 ? pick(TEXTS) : text));
    const spacing = random() < 0.3 ? "log" : "lin";
    await page.evaluate(([which, texts, spacing]) => {
      const boxes = [`map-${which}-lo`, `map-${which}-hi`].map((id) => document.getElementById(id));
      boxes.forEach((box, i) => {
        box.value = texts[i];
      });
      document.getElementById(`map-${which}-spacing`).value = spacing;
      // One change event: the range is applied as a whole (each box's change applies both).
      boxes[1].dispatchEvent(new Event("change", { bubbles: true }));
    }, [which, texts, spacing]);
  } else {
    const id = choice < 0.7 ? "map-metric" : choice < 0.85 ? "map-scale" : pick(["map-x", "map-y"]);
    await page.evaluate(([id, at]) => {
      const el = document.getElementById(id);
      el.value = el.options[Math.floor(at * el.options.length)].value;
      el.dispatchEvent(new Event("change", { bubbles: true }));
    }, [id, random()]);
  }
}

const results = [];
function report(name, ok, detail = "") {
  results.push(ok);
  console.log(`${ok ? "ok  " : "FAIL"}  ${name}${detail ? `\n      ${detail}` : ""}`);
}

const { page, problems, close } = await openPage(url);
let failure = null;
try {
  await loadAndWaitForFirstPlot(page, url);
  const sliders = await page.evaluate(() => [...document.querySelectorAll('input[type="range"]')].map((el) => el.id).filter(Boolean));
  const boxes = await page.evaluate(() => [...document.querySelectorAll('input[type="number"][data-param]')].map((el) => el.dataset.param));
  const selects = await page.evaluate(() => [...document.querySelectorAll("select")].map((el) => ({ id: el.id, values: [...el.options].map((o) => o.value) })));
  let memoryAfterWarmUp = null;
  let warmUpMemory = 0;
  let largestMemory = 0;
  const started = Date.now();
  for (let i = 0; i < ACTIONS && !failure; i += 1) {
    const kind = random();
    try {
      if (kind < 0.34) {
        const id = pick(sliders);
        const position = random();
        await page.evaluate(([id, position]) => {
          const el = document.getElementById(id);
          const min = Number(el.min);
          const max = Number(el.max);
          el.value = String(min + position * (max - min));
          el.dispatchEvent(new Event("input", { bubbles: true }));
        }, [id, position]);
      } else if (kind < 0.4) {
        await changeMap(page);
      } else if (kind < 0.6) {
        const name = pick(boxes);
        const text = pick(TEXTS);
        await page.evaluate(([name, text]) => {
          const el = document.querySelector(`input[type="number"][data-param="${name}"]`);
          el.value = text;
          el.dispatchEvent(new Event("input", { bubbles: true }));
          el.dispatchEvent(new Event("change", { bubbles: true }));
        }, [name, text]);
      } else if (kind < 0.72) {
        const select = pick(selects);
        const value = pick(select.values);
        await page.evaluate(([id, value]) => {
          const el = document.getElementById(id);
          el.value = value;
          el.dispatchEvent(new Event("change", { bubbles: true }));
        }, [select.id, value]);
      } else if (kind < 0.78) {
        await page.evaluate((which) => document.querySelectorAll("button[data-preset], #reset")[which]?.click(), Math.floor(random() * 3));
      } else if (kind < 0.82) {
        // Pin, unpin one, or unpin all.
        await page.evaluate((which) => {
          const unpins = document.querySelectorAll("#pinned button.unpin");
          if (which < 0.6) document.getElementById("pin").click();
          else if (which < 0.9 && unpins.length > 0) unpins[Math.floor(which * 10) % unpins.length].click();
          else document.getElementById("unpin-all")?.click();
        }, random());
      } else if (kind < 0.88) {
        const box = await page.locator("#gain-map").boundingBox();
        if (box) await page.mouse.click(box.x + random() * box.width, box.y + random() * box.height);
      } else if (kind < 0.92) {
        // Hover a panel: the crosshair and its tip of values.
        const panel = pick(["position", "stiffness", "force", "actuator", "energy"]);
        const box = await page.locator(`#plot-${panel}`).boundingBox();
        if (box) await page.mouse.move(box.x + random() * box.width, box.y + random() * box.height);
      } else if (kind < 0.95) {
        await page.evaluate((position) => {
          const el = document.getElementById("cursor-time");
          el.value = String(position * Number(el.max));
          el.dispatchEvent(new Event("input", { bubbles: true }));
        }, random());
      } else if (kind < 0.995) {
        await page.setViewportSize({ width: 360 + Math.floor(random() * 1600), height: 480 + Math.floor(random() * 700) });
      } else {
        await page.waitForLoadState("networkidle");
        await page.goto(new URL(pick(QUERIES), url).href);
        await page.waitForFunction(() => window.forcetrack, null, { timeout: 15_000 });
      }
    } catch (error) {
      failure = `action ${i}: ${error.message}`;
      break;
    }
    if (i % 250 === 249) {
      const view = await page.evaluate(() => ({
        memory: window.forcetrack.memoryBytes(),
        shownText: [document.getElementById("metrics").textContent, document.getElementById("cursor-readout").textContent,
          document.getElementById("frame-stats").textContent, document.getElementById("map-stats")?.textContent ?? "",
          ...[...document.querySelectorAll(".panel-tip")].map((tip) => tip.textContent)].join(" "),
      }));
      if (/\bNaN\b/.test(view.shownText)) failure = `action ${i}: NaN shown: ${view.shownText.slice(0, 300)}`;
      // Growth after warm-up: the largest reading from action 2,000 on
      // against the largest before it. A hostile link reloads the page (one
      // action in 200), so the reading at action 2,000 alone may be a fresh
      // instance's, below the size every instance reaches when warm.
      if (i < 1999) warmUpMemory = Math.max(warmUpMemory, view.memory);
      else largestMemory = Math.max(largestMemory, view.memory);
      if (i === 1999) memoryAfterWarmUp = Math.max(warmUpMemory, view.memory);
    }
    if (problems.length > 0) failure = `action ${i}: ${problems.join("; ")}`;
  }
  report(`${ACTIONS} seeded actions (seed ${SEED}) in ${((Date.now() - started) / 1000).toFixed(0)} s: no console error, exception or NaN`, failure === null, failure ?? "");

  // Memory: the page's buffers are reused, so after warm-up only what is
  // held may grow it: up to five pinned Runs (5,001 rows × 13 columns, 0.5
  // MiB each) and the Figure's six overlay slots (1.2 MiB), so 4 MiB is the
  // bound; a leak over 8,000 actions would pass it. Measured: +256 KiB
  // without pins, +1.4 MiB with them. A hostile URL reloads the page and
  // starts a new instance.
  const finalMemory = await page.evaluate(() => window.forcetrack.memoryBytes());
  const grown = memoryAfterWarmUp === null ? 0 : largestMemory - memoryAfterWarmUp;
  report(`wasm memory when warm (the largest by action 2,000) ${memoryAfterWarmUp} bytes, largest after ${largestMemory}, final ${finalMemory}`,
    memoryAfterWarmUp !== null && grown <= 4 * 1024 * 1024, `grew by ${grown} bytes`);

  // Still alive: a slider answers within a frame.
  await page.waitForLoadState("networkidle");
  await loadAndWaitForFirstPlot(page, url);
  await page.setViewportSize({ width: 1366, height: 768 });
  const latencies = await sliderLatencies(page);
  report(`after the storm a slider redraws in ${latencies[0].toFixed(1)} ms (5 inputs: ${latencies.map((ms) => ms.toFixed(1)).join(", ")} ms)`,
    latencies[0] < 1000 / 60, "");
  report("no console errors, page errors or CSP violations", problems.length === 0, problems.slice(0, 5).join("\n      "));
} finally {
  await close();
}
const failed = results.filter((ok) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
