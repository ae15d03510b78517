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

/** The pinned runs' legend entries (`#pinned` li labels), oldest first. */
async function pinnedLabels(page) {
  return page.$$eval("#pinned li .pin-label", (labels) => labels.map((label) => label.textContent));
}

/** Types `value` into a parameter's number box and waits for the redraw. */
async function setNumber(page, param, value) {
  const before = await frames(page);
  await page.fill(`input[type=number][data-param="${param}"]`, String(value));
  await waitForFrameAfter(page, before);
}

/** Clicks a control that only redraws (pin, unpin) and waits for that frame. */
async function clickAndRedraw(page, selector) {
  const before = await frames(page);
  await page.click(selector);
  await waitForFrameAfter(page, before);
}

/** Pixels of a panel within 2 of a `#rrggbb` colour in each channel. */
async function pixelsOf(page, id, colour) {
  return page.evaluate(([id, colour]) => {
    const wanted = [1, 3, 5].map((at) => Number.parseInt(colour.slice(at, at + 2), 16));
    const canvas = document.getElementById(id);
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let count = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (wanted.every((value, c) => Math.abs(data[i + c] - value) <= 2)) count += 1;
    }
    return count;
  }, [id, colour]);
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

  await check("all four panels are drawn (canvas pixels not blank)", async () => {
    assert(loaded, "page did not load");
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

  await check("trial B metrics are shown (F_e reaches F_d = 1 N)", async () => {
    const finalError = await page.textContent('[data-metric="final_force_error"]');
    const value = Number.parseFloat(finalError);
    assert(Math.abs(value) < 1e-3, `final F_e − F_d = ${finalError}`);
    const stats = await page.getAttribute("#frame-stats", "data-sim-ms");
    assert(Number(stats) > 0, `frame-stats data-sim-ms = ${stats}`);
  });

  await check("the metrics strip shows IAE and peak |F_in| with their units", async () => {
    const iae = await page.textContent('[data-metric="iae"]');
    assert(/^\d+\.\d+ N·s$/.test(iae), `IAE cell: ${iae}`);
    const peak = await page.textContent('[data-metric="peak_abs_f_in"]');
    assert(/^\d+\.\d+ N$/.test(peak) && Number.parseFloat(peak) > 0, `peak |F_in| cell: ${peak}`);
  });

  await check("F_d slider: ArrowRight redraws the plots and changes the metrics", async () => {
    await nudgeSlider(page, "fd", 1.05);
  });

  await check("k_e slider: ArrowRight redraws the plots and changes the metrics", async () => {
    await nudgeSlider(page, "ke", 51);
  });

  await check("n = 5 typed in its box: error names it and the plots stay", async () => {
    const hashesBefore = await panelHashes(page);
    await page.fill('input[type=number][data-param="n"]', "5");
    await page.waitForSelector("#param-error:not([hidden])", { timeout: 5_000 });
    await settle(page);
    const message = await page.textContent("#param-error");
    assert(message.includes("n = 5") && message.includes("allowed 1 to 2"), `error text: ${message}`);
    const hashesAfter = await panelHashes(page);
    assert(hashesAfter.every((hash, i) => hash === hashesBefore[i]), "plots changed after a refused value");
    const invalid = await page.getAttribute('input[type=number][data-param="n"]', "aria-invalid");
    assert(invalid === "true", `aria-invalid = ${invalid}`);
    await staleMarkerSays(page, "n = 1.8");
    // A good value clears the message and the marker.
    await page.fill('input[type=number][data-param="n"]', "1.8");
    await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
    await staleMarkerGone(page);
  });

  await check("a run that cannot be integrated (α = 1e-12) says why and keeps the last good plots", async () => {
    await settle(page);
    const hashesBefore = await panelHashes(page);
    const metricsBefore = await metricsText(page);
    await page.fill('input[type=number][data-param="alpha"]', "1e-12");
    await page.waitForSelector("#param-error:not([hidden])", { timeout: 10_000 });
    const message = await page.textContent("#param-error");
    assert(message.includes("last good") && message.includes("t ="), `error text: ${message}`);
    assert((await panelHashes(page)).every((hash, i) => hash === hashesBefore[i]), "plots changed after a failed run");
    assert((await metricsText(page)) === metricsBefore, "metrics changed after a failed run");
    await staleMarkerSays(page, "α = 1e-7 s²·m²ⁿ");
    const framesBefore = await frames(page);
    await page.fill('input[type=number][data-param="alpha"]', "1e-7");
    await waitForFrameAfter(page, framesBefore);
    await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
    await staleMarkerGone(page);
  });

  await check("K_t slider: the cancellation note appears and the plots do not change", async () => {
    await settle(page);
    const hashesBefore = await panelHashes(page);
    const framesBefore = await frames(page);
    await page.focus("#kt-range");
    await page.keyboard.press("ArrowRight");
    await waitForFrameAfter(page, framesBefore);
    assert(await page.isVisible("#kt-moved"), "K_t note not shown");
    const hashesAfter = await panelHashes(page);
    assert(hashesAfter.every((hash, i) => hash === hashesBefore[i]), "plots changed with K_t (it should cancel)");
  });

  await check("Trial A preset loads k_e = 40, F_d = 0.25 and says it is reconstructed", async () => {
    const framesBefore = await frames(page);
    await page.click('button[data-preset="trial-a"]');
    await waitForFrameAfter(page, framesBefore);
    assert((await page.inputValue('input[type=number][data-param="ke"]')) === "40", "k_e box");
    assert((await page.inputValue('input[type=number][data-param="fd"]')) === "0.25", "F_d box");
    assert(await page.isVisible("#preset-note"), "reconstruction note hidden");
    const finalError = Number.parseFloat(await page.textContent('[data-metric="final_force_error"]'));
    assert(Math.abs(finalError) < 1e-3, `trial A final force error ${finalError}`);
  });

  await check("ode45 integrator and frozen controller redraw; Reset restores trial B", async () => {
    let before = await frames(page);
    await page.selectOption("#integrator", "ode45");
    await waitForFrameAfter(page, before);
    before = await frames(page);
    await page.selectOption("#controller", "frozen");
    await waitForFrameAfter(page, before);
    const frozenError = Number.parseFloat(await page.textContent('[data-metric="final_force_error"]'));
    assert(frozenError > 0.01, `frozen estimates should miss F_d, final error ${frozenError}`);
    before = await frames(page);
    await page.click("#reset");
    await waitForFrameAfter(page, before);
    assert((await page.inputValue("#integrator")) === "accurate", "integrator not reset");
    assert((await page.inputValue('input[type=number][data-param="ke"]')) === "50", "k_e not reset");
  });

  // Pinned runs (issue 7). Trial B after the Reset above.
  let hashesWithoutPins = [];
  await check("Pin this run: one li in #pinned named \"same inputs\", drawn over every panel, nothing simulated", async () => {
    await settle(page);
    hashesWithoutPins = await panelHashes(page);
    const simulationsBefore = await simulations(page);
    await clickAndRedraw(page, "#pin");
    assert((await page.$$("#pinned li")).length === 1, "no li for the pinned run");
    const labels = await pinnedLabels(page);
    assert(labels[0] === "same inputs", `legend entry of a pin equal to the current run: ${labels}`);
    const hashes = await panelHashes(page);
    assert(hashes.every((hash, i) => hash !== hashesWithoutPins[i]), "a panel does not show the (coincident) pinned run");
    assert((await simulations(page)) === simulationsBefore, "pinning re-simulated");
  });

  await check("a pin's legend entry names what differs from the current run, and follows it", async () => {
    await nudgeSlider(page, "k", 26);
    assert((await pinnedLabels(page))[0] === "K = 25", `after K → 26: ${await pinnedLabels(page)}`);
    await setNumber(page, "bt", 3);
    assert((await pinnedLabels(page))[0] === "B_t = 2, K = 25", `after B_t → 3: ${await pinnedLabels(page)}`);
    const title = await page.getAttribute("#pinned li", "title");
    assert(title.includes("B_t = 2 N·s/m, K = 25 1/s"), `the entry's title names the units: ${title}`);
    await setNumber(page, "bt", 2);
    await setNumber(page, "k", 25);
    assert((await pinnedLabels(page))[0] === "same inputs", `back at the pin's inputs: ${await pinnedLabels(page)}`);
  });

  await check("six pins leave five, the oldest gone; each in its own colour and dash", async () => {
    await clickAndRedraw(page, "#unpin-all");
    for (const k of [5, 10, 20, 40, 60, 90]) {
      await setNumber(page, "k", k);
      await clickAndRedraw(page, "#pin");
    }
    await setNumber(page, "k", 30);
    const labels = await pinnedLabels(page);
    assert(JSON.stringify(labels) === JSON.stringify(["K = 10", "K = 20", "K = 40", "K = 60", "K = 90"]), `pins: ${labels}`);
    const pinned = await page.evaluate(() => window.forcetrack.pins().map((run) => run.param("k")));
    assert(JSON.stringify(pinned) === "[10,20,40,60,90]", `pinned Runs' K: ${pinned}`);
    const swatches = await page.$$eval("#pinned li line", (lines) => lines.map((line) =>
      `${line.getAttribute("stroke")} ${line.getAttribute("stroke-dasharray")}`));
    assert(new Set(swatches).size === 5, `swatches not all different: ${swatches}`);
    const styles = await page.evaluate(() => window.forcetrack.figure.constructor.overlay_styles());
    for (const { colour } of styles.slice(0, 5)) {
      for (const id of PANELS) {
        assert((await pixelsOf(page, id, colour)) > 20, `${id}: no pixels of the pinned run's colour ${colour}`);
      }
    }
  });

  await check("the comparison table has a column per pinned run beside the current run, values = Run.metrics()", async () => {
    const table = await page.evaluate(() => {
      const runs = [window.forcetrack.shown(), ...window.forcetrack.pins()];
      const element = document.getElementById("pin-table");
      const header = [...element.tHead.rows[0].cells].map((cell) => cell.textContent);
      const mismatches = [];
      const rows = [...element.tBodies[0].rows];
      for (const row of rows) {
        const cells = [...row.querySelectorAll("td")];
        if (cells.length !== runs.length) mismatches.push(`${cells.length} value cells for ${runs.length} runs`);
        cells.forEach((cell, i) => {
          const expected = runs[i]?.metrics()[cell.dataset.metric];
          const shown = cell.dataset.value === "" ? null : Number(cell.dataset.value);
          if (shown !== expected) mismatches.push(`${cell.dataset.metric} of run ${i}: ${shown} != ${expected}`);
        });
      }
      const metrics = rows.map((row) => row.querySelector("td").dataset.metric);
      const specs = runs[0].constructor.metric_specs().map((spec) => spec.name);
      return { hidden: element.hidden, header, mismatches, metrics, specs, runs: runs.length };
    });
    assert(!table.hidden, "table hidden");
    assert(table.header.length === table.runs + 1, `header: ${table.header}`);
    assert(table.header[1] === "current run" && table.header[2] === "K = 10", `header: ${table.header}`);
    assert(JSON.stringify(table.metrics) === JSON.stringify(table.specs), `rows ${table.metrics} != metrics ${table.specs}`);
    assert(table.mismatches.length === 0, table.mismatches.join("; "));
    const settling = await page.textContent('#pin-table td[data-run="current"][data-metric="settling_time"]');
    assert(/^\d+\.\d{3}$/.test(settling), `settling time shown as ${settling}`);
  });

  await check("unpin one: its li, column and curves go and its Run is freed", async () => {
    const colour = await page.evaluate(() => {
      window.oldestPin = window.forcetrack.pins()[0];
      const slot = Number(document.querySelector("#pinned li").dataset.slot);
      return window.forcetrack.figure.constructor.overlay_styles()[slot].colour;
    });
    await clickAndRedraw(page, "#pinned li:first-child button.unpin");
    const labels = await pinnedLabels(page);
    assert(JSON.stringify(labels) === JSON.stringify(["K = 20", "K = 40", "K = 60", "K = 90"]), `pins: ${labels}`);
    const columns = await page.$$eval("#pin-table thead th", (cells) => cells.length);
    assert(columns === 6, `${columns} header cells for 4 pins`);
    assert(await page.evaluate(() => window.oldestPin.__wbg_ptr === 0), "the unpinned Run was not freed");
    for (const id of PANELS) assert((await pixelsOf(page, id, colour)) === 0, `${id} still shows the unpinned run`);
    // A new pin takes the free slot (its colour).
    await clickAndRedraw(page, "#pin");
    assert((await pinnedLabels(page)).at(-1) === "same inputs", `newest pin: ${await pinnedLabels(page)}`);
    assert((await pixelsOf(page, "plot-force", colour)) > 20, "the new pin is not drawn in the free slot's colour");
  });

  await check("a refused value still raises the stale banner with pins, and the pins keep their names", async () => {
    const labelsBefore = await pinnedLabels(page);
    await page.fill('input[type=number][data-param="n"]', "5");
    await page.waitForSelector("#param-error:not([hidden])", { timeout: 5_000 });
    await staleMarkerSays(page, "n = 1.8");
    assert(JSON.stringify(await pinnedLabels(page)) === JSON.stringify(labelsBefore), "pins renamed by a refused value");
    await page.fill('input[type=number][data-param="n"]', "1.8");
    await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
    await staleMarkerGone(page);
  });

  await check("identical pinned runs (K_t apart: it cancels) all stay visible over the current run", async () => {
    await clickAndRedraw(page, "#unpin-all");
    for (const kt of [2, 3, 4]) {
      await setNumber(page, "kt", kt);
      await clickAndRedraw(page, "#pin");
    }
    await setNumber(page, "kt", 5);
    const labels = await pinnedLabels(page);
    assert(JSON.stringify(labels) === JSON.stringify(["K_t = 2", "K_t = 3", "K_t = 4"]), `pins: ${labels}`);
    const colours = await page.evaluate(() => {
      const styles = window.forcetrack.figure.constructor.overlay_styles();
      return [...document.querySelectorAll("#pinned li")].map((li) => styles[Number(li.dataset.slot)].colour);
    });
    // The current run's main curve: blue, and vermilion for k̂_e.
    const current = { "plot-position": "#0072b2", "plot-stiffness": "#d55e00", "plot-force": "#0072b2", "plot-energy": "#0072b2" };
    for (const id of PANELS) {
      for (const colour of [...colours, current[id]]) {
        const count = await pixelsOf(page, id, colour);
        assert(count > 10, `${id}: ${count} pixels of ${colour} where the curves coincide`);
      }
    }
    await setNumber(page, "kt", 1);
  });

  await check("screenshots with 3 pins at 1366×768 and 390×844 saved", async () => {
    await clickAndRedraw(page, "#unpin-all");
    for (const [param, value] of [["k", 25], ["k", 40], ["bt", 3]]) {
      await setNumber(page, param, value);
      await clickAndRedraw(page, "#pin");
    }
    await setNumber(page, "k", 10);
    await page.evaluate(() => {
      document.activeElement?.blur();
      window.scrollTo(0, 0);
    });
    await settle(page);
    await page.screenshot({ path: join(artifacts, "pins-1366x768.png") });
    await page.screenshot({ path: join(artifacts, "pins-1366x768-full.png"), fullPage: true });
    let before = await frames(page);
    await page.setViewportSize({ width: 390, height: 844 });
    await waitForFrameAfter(page, before);
    const scroll = await page.evaluate(() => document.documentElement.scrollWidth);
    assert(scroll <= 390, `page scrolls sideways with pins: ${scroll}px`);
    await page.screenshot({ path: join(artifacts, "pins-390x844.png"), fullPage: true });
    before = await frames(page);
    await page.setViewportSize({ width: 1366, height: 768 });
    await waitForFrameAfter(page, before);
  });

  await check("unpin all: the list and the table empty, the plots as before any pin", async () => {
    await clickAndRedraw(page, "#unpin-all");
    assert((await page.$$("#pinned li")).length === 0, "li left after unpin all");
    assert(await page.isHidden("#pin-table"), "table still shown");
    assert(await page.isHidden("#unpin-all"), "unpin-all shown without pins");
    await setNumber(page, "bt", 2);
    await setNumber(page, "k", 25);
    await settle(page);
    const hashes = await panelHashes(page);
    assert(hashes.every((hash, i) => hash === hashesWithoutPins[i]), "the plots differ from before the first pin");
  });

  await check("pinning and unpinning 50 × 6 runs does not grow wasm memory", async () => {
    const memory = await page.evaluate(() => {
      const cycle = () => {
        for (let i = 0; i < 6; i += 1) document.getElementById("pin").click();
        document.getElementById("unpin-all").click();
      };
      for (let i = 0; i < 5; i += 1) cycle(); // warm: the allocator has seen five pins
      const before = window.forcetrack.memoryBytes();
      for (let i = 0; i < 50; i += 1) cycle();
      return { before, after: window.forcetrack.memoryBytes(), left: window.forcetrack.pins().length };
    });
    assert(memory.left === 0, `${memory.left} pins left`);
    assert(memory.after === memory.before, `wasm memory grew from ${memory.before} to ${memory.after} bytes`);
    await settle(page);
  });

  await check("the baseline checkbox: on, the frozen-estimate overlay and its key; off, neither", async () => {
    await settle(page);
    const baselineColour = await page.evaluate(() => window.forcetrack.figure.constructor.overlay_styles().at(-1).colour);
    assert(await page.isVisible("#baseline-key"), "baseline key hidden while the box is checked");
    const greyOn = await pixelsOf(page, "plot-force", baselineColour);
    const hashesOn = await panelHashes(page);
    let before = await frames(page);
    await page.uncheck("#baseline");
    await waitForFrameAfter(page, before);
    assert(await page.isHidden("#baseline-key"), "baseline key shown while the box is unchecked");
    assert((await page.textContent('[data-metric="baseline_final_force"]')) === "off", "baseline metric not off");
    const greyOff = await pixelsOf(page, "plot-force", baselineColour);
    assert(greyOn > greyOff + 50, `baseline colour in the force panel: ${greyOn} on, ${greyOff} off`);
    const hashesOff = await panelHashes(page);
    assert(hashesOff.every((hash, i) => hash !== hashesOn[i]), "a panel did not drop the baseline");
    before = await frames(page);
    await page.check("#baseline");
    await waitForFrameAfter(page, before);
    assert((await panelHashes(page)).every((hash, i) => hash === hashesOn[i]), "checking it again does not restore the plots");
    const frozen = Number.parseFloat(await page.textContent('[data-metric="baseline_final_force"]'));
    assert(frozen > 1.1, `frozen-estimate F_e = ${frozen} (it settles at 1.2252 N, off F_d = 1 N)`);
  });

  await check("screenshot at 1366×768 saved", async () => {
    await settle(page);
    await page.screenshot({ path: join(artifacts, "page-1366x768.png"), fullPage: true });
    await page.screenshot({ path: join(artifacts, "viewport-1366x768.png") });
  });

  await check("a resize redraws the run on screen without re-simulating it", async () => {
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

  await check("a Model runs in a Web Worker: the page's glue simulates trial B there", async () => {
    const answer = await page.evaluate(async () => {
      const glue = new URL("pkg/forcetrack_web.js", document.baseURI).href;
      const source = `
        try {
          const { default: init, Model } = await import(${JSON.stringify(glue)});
          await init();
          const model = new Model();
          model.load_preset("trial-b");
          const run = model.simulate();
          postMessage({ f_e: run.finals().f_e, hasWindow: typeof window !== "undefined", hasDocument: typeof document !== "undefined" });
        } catch (error) {
          postMessage({ error: String(error?.message ?? error) });
        }`;
      const url = URL.createObjectURL(new Blob([source], { type: "text/javascript" }));
      const worker = new Worker(url, { type: "module" });
      try {
        return await new Promise((resolve, reject) => {
          worker.onmessage = (event) => resolve(event.data);
          worker.onerror = (event) => reject(new Error(`worker error: ${event.message}`));
          setTimeout(() => reject(new Error("no answer from the worker within 10 s")), 10_000);
        });
      } finally {
        worker.terminate();
        URL.revokeObjectURL(url);
      }
    });
    assert(!answer.error, `the worker failed: ${answer.error}`);
    assert(!answer.hasWindow && !answer.hasDocument, `not a worker scope: ${JSON.stringify(answer)}`);
    assert(Math.abs(answer.f_e - 0.999908) < 1e-4, `F_e(5) in the worker = ${answer.f_e}`);
  });

  await check("phone width: one column, plots full width", async () => {
    const before = await frames(page);
    await page.setViewportSize({ width: 390, height: 844 });
    await waitForFrameAfter(page, before); // the resize redraw
    const layout = await page.evaluate(() => {
      const boxes = ["plot-position", "plot-force"].map((id) => document.getElementById(id).getBoundingClientRect());
      return { lefts: boxes.map((b) => b.left), widths: boxes.map((b) => b.width), scroll: document.documentElement.scrollWidth };
    });
    assert(layout.lefts[0] === layout.lefts[1], `plots side by side at phone width: ${JSON.stringify(layout)}`);
    assert(layout.widths[0] > 300, `plot too narrow: ${layout.widths[0]}`);
    assert(layout.scroll <= 390, `page scrolls sideways: ${layout.scroll}px`);
    await page.screenshot({ path: join(artifacts, "phone-390.png"), fullPage: true });
  });

  await check("no console errors, page errors, failed or foreign requests", async () => {
    assert(problems.length === 0, problems.join("\n"));
  });
} finally {
  await close();
}

const hiDpi = await openPage(url, { deviceScaleFactor: 2 });
try {
  await check("hi-DPI (ratio 2): canvases backed at twice their CSS size", async () => {
    await loadAndWaitForFirstPlot(hiDpi.page, url);
    const sizes = await hiDpi.page.evaluate((ids) => ids.map((id) => {
      const canvas = document.getElementById(id);
      return [canvas.width, canvas.clientWidth, canvas.height, canvas.clientHeight];
    }), PANELS);
    for (const [width, cssWidth, height, cssHeight] of sizes) {
      assert(width === 2 * cssWidth && height === 2 * cssHeight, `backing ${width}×${height} for CSS ${cssWidth}×${cssHeight}`);
    }
    assert(hiDpi.problems.length === 0, hiDpi.problems.join("\n"));
  });
} finally {
  await hiDpi.close();
}

const failed = results.filter((r) => !r.ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
