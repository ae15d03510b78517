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

const PANELS = ["plot-position", "plot-stiffness", "plot-force", "plot-actuator", "plot-energy"];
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

/**
 * Waits until the page has drawn more frames than `before`, and what follows
 * the run below the plots (a paint later while off screen) has caught up.
 */
async function waitForFrameAfter(page, before) {
  await page.waitForFunction((count) => window.forcetrack.frames > count && window.forcetrack.caughtUp(), before, { timeout: 5_000 });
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
  const teach = await page.textContent("#teach-stale");
  assert(teach.includes(`last good run, made with ${inputs}`), `marker over the run step by step: ${teach}`);
  const marked = await page.evaluate(() => document.querySelector(".plots").classList.contains("stale"));
  assert(marked, "plots not marked stale");
}

async function staleMarkerGone(page) {
  await page.waitForSelector("#stale", { state: "hidden", timeout: 5_000 });
  await page.waitForSelector("#teach-stale", { state: "hidden", timeout: 5_000 });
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
  return page.$$eval("#pinned li .pin-label", (labels) => labels.map((label) => label.dataset.label));
}

/** Types `value` into a parameter's number box and waits for the redraw. */
async function setNumber(page, param, value) {
  await page.fill(`input[type=number][data-param="${param}"]`, String(value));
  // The run made with the value on screen: any frame after the fill is not
  // enough, a redraw for another cause (the plots resized after a pin) can
  // come first. (Simulated and drawn in the same task, so it is drawn.)
  await page.waitForFunction(([param, value]) => window.forcetrack.shown().param(param) === value, [param, value], { timeout: 5_000 });
}

/** Clicks a control that only redraws (pin, unpin) and waits for that frame. */
async function clickAndRedraw(page, selector) {
  const before = await frames(page);
  await page.click(selector);
  await waitForFrameAfter(page, before);
}

/** Pixels of a canvas (by id, or a selector) within `tolerance` of a `#rrggbb` colour in each channel. */
async function pixelsOf(page, id, colour, tolerance = 2) {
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
async function cursorLine(page, panel) {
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

  await check("the panels' canvases are opaque and painted edge to edge (no corner left black)", async () => {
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

  await check("all five panels are drawn (canvas pixels not blank)", async () => {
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

  await check("a number box applies only a complete value: typing 1e400 never runs its prefix 1e4", async () => {
    const box = 'input[type=number][data-param="ke"]';
    const keBefore = await page.evaluate(() => window.forcetrack.shown().param("ke"));
    const runsBefore = await simulations(page);
    const hashesBefore = await panelHashes(page);
    await page.click(box, { clickCount: 3 });
    await page.keyboard.type("1e400", { delay: 60 });
    assert(await simulations(page) === runsBefore, "a keystroke ran a simulation");
    await page.keyboard.press("Enter");
    await page.waitForSelector("#param-error:not([hidden])", { timeout: 5_000 });
    const message = await page.textContent("#param-error");
    // The box cannot hold 1e400 (beyond a double) and reads as empty: the
    // message says both, with the range, and quotes no empty text.
    assert(message.includes("beyond what a double holds") && message.includes("allowed 0.01 to 100000"), `error text: ${message}`);
    assert(!message.includes('""'), `the message quotes an empty text: ${message}`);
    assert(message.startsWith("k_e stiffness"), `the label's subscript lost: ${message}`);
    assert(await simulations(page) === runsBefore, "the refused value (or a prefix of it) was simulated");
    const hashesAfter = await panelHashes(page);
    assert(hashesAfter.every((hash, i) => hash === hashesBefore[i]), "plots changed after a refused value");
    await staleMarkerSays(page, `k_e = ${keBefore}`);
    // A pause in typing applies a complete value without Enter.
    await page.click(box, { clickCount: 3 });
    await page.keyboard.type("60", { delay: 60 });
    await page.waitForFunction((runs) => window.forcetrack.model.simulations() > runs, runsBefore, { timeout: 5_000 });
    assert(await page.evaluate(() => window.forcetrack.shown().param("ke")) === 60, "k_e = 60 was not applied after a pause");
    await page.click("#reset");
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
    // The CLI command is the plots' run; the values set now are offered
    // beside it, so that the failure can be run in the CLI too.
    await page.evaluate(() => document.querySelector(".cli-row").scrollIntoView());
    await page.waitForFunction(() => window.forcetrack.caughtUp());
    const cli = await page.evaluate(() => ({
      shown: document.getElementById("cli-command").textContent,
      nowHidden: document.getElementById("cli-now-row").hidden,
      now: document.getElementById("cli-command-now").textContent,
      why: document.getElementById("cli-now-why").textContent,
      expected: window.forcetrack.model.cli_command(),
    }));
    assert(!cli.shown.includes("alpha"), `the plots' command names the failed α: ${cli.shown}`);
    assert(!cli.nowHidden && cli.now.startsWith(cli.expected) && cli.now.includes("--set alpha=1e-12"), `the values set now: ${JSON.stringify(cli)}`);
    assert(cli.why.startsWith("The values set now, whose run") && cli.why.includes("the command above is the plots' run"), `its note: ${cli.why}`);
    // A saved file of the plots says it is the last good run.
    const [saved] = await Promise.all([page.waitForEvent("download"), page.click("#export-csv")]);
    const status = await page.textContent("#export-status");
    assert(status === `saved ${saved.suggestedFilename()} (the last good run, made with α = 1e-7 s²·m²ⁿ: not the values set now)`, `status: ${status}`);
    const framesBefore = await frames(page);
    await page.fill('input[type=number][data-param="alpha"]', "1e-7");
    await waitForFrameAfter(page, framesBefore);
    await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
    await staleMarkerGone(page);
    assert(await page.evaluate(() => document.getElementById("cli-now-row").hidden), "the failed run's command still shown");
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
    // F_in's panel is scaled by K = 90's initial spike (25 N): there the five
    // settled curves lie within a pixel of each other and hide one another,
    // so it is checked in the SVG the same code draws (a path per pin).
    const actuator = (await page.evaluate(() =>
      window.forcetrack.figure.svg(window.forcetrack.shown(), "actuator", 600, 300))).toLowerCase();
    for (const { colour } of styles.slice(0, 5)) {
      for (const id of PANELS.filter((id) => id !== "plot-actuator")) {
        assert((await pixelsOf(page, id, colour)) > 20, `${id}: no pixels of the pinned run's colour ${colour}`);
      }
      assert(actuator.includes(`stroke="${colour}"`), `actuator panel: no path in the pinned run's colour ${colour}`);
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
    const current = { "plot-position": "#0072b2", "plot-stiffness": "#d55e00", "plot-force": "#0072b2", "plot-actuator": "#0072b2", "plot-energy": "#0072b2" };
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

  // ---- The gain map (www/map.js): workers, levels, hover, click, keys, cancellation, failures.

  /** Waits for the map of generation > `after` (or the current one) to reach 64 × 64; returns its stats. */
  async function finalMap(after = 0) {
    await page.waitForFunction((gen) => {
      const stats = document.getElementById("map-stats").dataset;
      return Number(stats.mapGeneration) > gen && stats.mapMs !== "" && stats.mapCells === "4096";
    }, after, { timeout: 90_000 });
    return page.evaluate(() => ({ ...document.getElementById("map-stats").dataset }));
  }
  const mapGeneration = () => page.evaluate(() => window.forcetrack.map.generation);
  /**
   * The map's generation once it has followed the last change: the page
   * hands changes to the map at the next display frame, and a change soon
   * after another one (a drag) is held until the controls rest.
   */
  const mapFollowed = () => page.evaluate(async () => {
    await new Promise((done) => requestAnimationFrame(() => done()));
    while (window.forcetrack.map.held) await new Promise((done) => setTimeout(done, 10));
    return window.forcetrack.map.generation;
  });
  const mapCell = (ix, iy) => page.evaluate(([ix, iy]) => window.forcetrack.map.cell(ix, iy), [ix, iy]);
  /** A cell's centre in viewport coordinates, the map scrolled into view first. */
  const mapPoint = async (ix, iy) => {
    await page.locator("#gain-map").scrollIntoViewIfNeeded();
    return page.evaluate(([ix, iy]) => window.forcetrack.map.pagePointOf(ix, iy), [ix, iy]);
  };
  const mapHash = async () => createHash("sha256").update(await page.evaluate(() => document.getElementById("gain-map").toDataURL())).digest("hex");

  /** The metrics of a fresh run of the page's setting with two values set (a new Model, not the map's workers). */
  const freshMetrics = (pairs) => page.evaluate(async (pairs) => {
    const { Model } = await import("./pkg/forcetrack_web.js");
    const model = new Model();
    model.apply_state_query(window.forcetrack.model.state_query());
    for (const [name, value] of pairs) model.set_param(name, value);
    try {
      const run = model.simulate();
      const metrics = run.metrics();
      run.free();
      return { metrics };
    } catch (error) {
      return { failure: error.message };
    } finally {
      model.free();
    }
  }, pairs);

  await check("gain map: K × B_t by default, refines to 64 × 64 (data-map-cells = 4096), coarse map first", async () => {
    const stats = await finalMap();
    const axes = await page.evaluate(() => [document.getElementById("map-x").value, document.getElementById("map-y").value, document.getElementById("map-metric").value]);
    assert(axes.join() === "k,bt,settling_time", `default axes and metric: ${axes}`);
    assert(Number(stats.mapFirstMs) > 0 && Number(stats.mapFirstMs) <= Number(stats.mapMs), `first ${stats.mapFirstMs} ms, final ${stats.mapMs} ms`);
    assert(stats.mapLevel === "64" && stats.mapFailed === "0", JSON.stringify(stats));
    const colours = await page.evaluate(() => {
      const canvas = document.getElementById("gain-map");
      const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
      const seen = new Set();
      for (let i = 0; i < data.length; i += 4 * 7) seen.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
      return seen.size;
    });
    assert(colours > 50, `only ${colours} colours on the map`);
    // The axes are exactly the slider ranges, the workers' values the panel's.
    const [first, last] = [await mapCell(0, 0), await mapCell(63, 63)];
    assert(first.x === 1 && first.y === 0.2 && last.x === 100 && last.y === 10, `axis ends ${JSON.stringify([first, last])}`);
    assert(first.reportedX === first.x && last.reportedY === last.y, "the workers' axis values differ from the panel's");
  });

  await check("gain map: hover reads out the cell's two values, its metric and status", async () => {
    const cell = await mapCell(40, 20);
    const point = await mapPoint(40, 20);
    await page.mouse.move(point.x, point.y);
    const text = await page.textContent("#map-readout");
    const html = await page.innerHTML("#map-readout");
    const formatNumber = (v) => String(Number(v.toPrecision(5)));
    assert(text.includes(`K = ${formatNumber(cell.x)} 1/s`) && html.includes(`B<sub>t</sub> = ${formatNumber(cell.y)} N·s/m`), `readout: ${html}`);
    assert(/→ settling time \(±2 %\) \d+\.?\d* s \(run ok\)/.test(text), `readout: ${text}`);
    assert(!text.includes("NaN"), `NaN in the readout: ${text}`);
  });

  await check("gain map: a click loads exactly the cell's values into the sliders and the run", async () => {
    const generation = await mapGeneration();
    const cell = await mapCell(40, 20);
    const point = await mapPoint(40, 20);
    const before = await frames(page);
    await page.mouse.click(point.x, point.y);
    await waitForFrameAfter(page, before);
    const loaded = await page.evaluate(() => {
      const { model, shown } = window.forcetrack;
      return {
        k: model.get_param("k"), bt: model.get_param("bt"), runK: shown().param("k"), runBt: shown().param("bt"),
        metrics: shown().metrics(),
        kBox: document.querySelector('input[type=number][data-param="k"]').value,
        btBox: document.querySelector('input[type=number][data-param="bt"]').value,
        kSlider: Number(document.getElementById("k-range").value),
        btSlider: Number(document.getElementById("bt-range").value),
      };
    });
    assert(loaded.k === cell.x && loaded.bt === cell.y && loaded.runK === cell.x && loaded.runBt === cell.y,
      `loaded K = ${loaded.k}, B_t = ${loaded.bt}; the cell's ${cell.x}, ${cell.y}`);
    assert(loaded.kBox === String(Number(cell.x.toPrecision(5))) && loaded.btBox === String(Number(cell.y.toPrecision(5))),
      `number boxes ${loaded.kBox}, ${loaded.btBox} for ${cell.x}, ${cell.y}`);
    assert(Math.abs(loaded.kSlider - cell.x) <= 0.5 && Math.abs(loaded.btSlider - cell.y) <= 0.05, `sliders at ${loaded.kSlider}, ${loaded.btSlider}`);
    for (const name of ["settling_time", "iae", "peak_force", "peak_abs_f_in"]) {
      assert(loaded.metrics[name] === cell.metrics[name], `${name}: the page's run ${loaded.metrics[name]}, the worker's cell ${cell.metrics[name]}`);
    }
    assert((await mapFollowed()) === generation, "loading a cell of the map recomputed the map");
    await staleMarkerGone(page);
  });

  await check("gain map: focusable; arrow keys move the cell cursor, Enter loads it", async () => {
    const tabindex = await page.getAttribute("#gain-map", "tabindex");
    assert(tabindex === "0", `tabindex ${tabindex}`);
    await page.mouse.move(0, 0); // leave the map: the keys alone move the cursor
    await page.focus("#gain-map");
    for (const key of ["ArrowRight", "ArrowRight", "ArrowUp"]) await page.keyboard.press(key);
    const text = await page.textContent("#map-readout");
    const cell = await mapCell(42, 21);
    assert(text.includes(`K = ${Number(cell.x.toPrecision(5))} 1/s`), `readout after the keys: ${text}`);
    const before = await frames(page);
    await page.keyboard.press("Enter");
    await waitForFrameAfter(page, before);
    const k = await page.evaluate(() => window.forcetrack.model.get_param("k"));
    const bt = await page.evaluate(() => window.forcetrack.model.get_param("bt"));
    assert(k === cell.x && bt === cell.y, `Enter loaded K = ${k}, B_t = ${bt}; the cell's ${cell.x}, ${cell.y}`);
  });

  await check("gain map: an empty range box is said as such (not as the link's NAME:LO:HI), the map kept", async () => {
    const generation = await mapGeneration();
    const before = await page.inputValue("#map-x-lo");
    await page.fill("#map-x-lo", "");
    await page.press("#map-x-lo", "Enter");
    await page.locator("#map-x-lo").blur();
    await page.waitForSelector("#map-axis-error:not([hidden])", { timeout: 5_000 });
    const message = await page.textContent("#map-axis-error");
    assert(message.startsWith("map x axis, k: its LO box holds no number") && message.includes("allowed") && !message.includes("k::"),
      `message: ${message}`);
    assert((await mapFollowed()) === generation, "an empty box restarted the map");
    await page.fill("#map-x-lo", before);
    await page.press("#map-x-lo", "Enter");
    await page.locator("#map-x-lo").blur();
    await page.waitForSelector("#map-axis-error", { state: "hidden", timeout: 5_000 });
    await finalMap(generation); // the same range given explicitly: a new map, the same cells
  });

  await check("gain map: another metric or a log colour scale repaints without recomputing", async () => {
    const generation = await mapGeneration();
    const hash = await mapHash();
    await page.selectOption("#map-metric", "iae");
    const iaeHash = await mapHash();
    assert(iaeHash !== hash, "the map did not change with the metric");
    await page.selectOption("#map-scale", "log");
    assert((await mapHash()) !== iaeHash, "the map did not change with the log scale");
    assert((await page.getAttribute("#gain-map", "data-scale")) === "log", "IAE is positive: the log scale should be used");
    assert((await mapFollowed()) === generation, "a metric change recomputed the map");
    await page.selectOption("#map-scale", "linear");
    await page.selectOption("#map-metric", "settling_time");
    assert((await mapHash()) === hash, "back to settling time, linear: not the same picture");
  });

  await check("gain map: a slider moved mid-map cancels it; the final map is the new setting's (no stale cell)", async () => {
    const start = await mapGeneration();
    await page.focus("#fd-range");
    await page.keyboard.press("ArrowRight"); // F_d 1 → 1.05: a new map
    await page.waitForFunction((gen) => {
      const stats = document.getElementById("map-stats").dataset;
      return Number(stats.mapGeneration) > gen && Number(stats.mapLevel) >= 16;
    }, start, { timeout: 30_000 });
    const mid = await page.evaluate(() => ({ ...document.getElementById("map-stats").dataset }));
    assert(mid.mapCells !== "4096", `the map was already complete (${mid.mapCells} cells): no cancellation tested`);
    await page.keyboard.press("ArrowRight"); // 1.05 → 1.1, mid-map
    const latest = await mapFollowed();
    const stats = await finalMap(latest - 1);
    assert(Number(stats.mapGeneration) === latest, `final generation ${stats.mapGeneration}, latest request ${latest}`);
    const fd = await page.evaluate(() => window.forcetrack.model.get_param("fd"));
    assert(fd === 1.1, `F_d = ${fd}`);
    // Coarse cells (known before the cancel in the stale map too) and fine ones.
    for (const [ix, iy] of [[0, 0], [8, 8], [24, 16], [40, 20], [63, 63], [13, 51], [5, 61]]) {
      const cell = await mapCell(ix, iy);
      const fresh = await freshMetrics([["k", cell.x], ["bt", cell.y]]);
      assert(!fresh.failure && cell.state === "ok", `cell (${ix}, ${iy}): ${fresh.failure ?? cell.failure}`);
      for (const name of Object.keys(fresh.metrics)) {
        assert(fresh.metrics[name] === cell.metrics[name], `cell (${ix}, ${iy}) ${name}: map ${cell.metrics[name]}, fresh run at F_d = 1.1: ${fresh.metrics[name]}`);
      }
    }
  });

  await check("gain map: while a slider is dragged the map is held (no cell computed, nothing of the last map shown) and it follows once the slider rests", async () => {
    const during = await page.evaluate(async () => {
      const { map } = window.forcetrack;
      const slider = document.getElementById("fd-range");
      const seen = [];
      for (let i = 0; i < 12; i += 1) {
        slider.value = i % 2 === 0 ? "1.05" : "1.1";
        slider.dispatchEvent(new Event("input", { bubbles: true }));
        await new Promise((done) => setTimeout(done, 25));
        const stats = document.getElementById("map-stats");
        seen.push({ held: map.held, cells: stats.dataset.mapCells, level: stats.dataset.mapLevel, text: stats.textContent });
      }
      return seen;
    });
    // The first input of the drag starts a map; from the second on it is held.
    const held = during.slice(2);
    assert(held.every((s) => s.held && s.cells === "0" && s.level === "0"), `during the drag: ${JSON.stringify(held)}`);
    assert(held.every((s) => s.text.includes("waiting for the controls to rest")), `the map's line during the drag: ${held[0].text}`);
    const generation = await mapFollowed();
    const stats = await finalMap(generation - 1);
    assert(Number(stats.mapGeneration) === generation, `final generation ${stats.mapGeneration}, request ${generation}`);
    const cell = await mapCell(24, 16);
    const fresh = await freshMetrics([["k", cell.x], ["bt", cell.y]]);
    assert(fresh.metrics.settling_time === cell.metrics.settling_time && fresh.metrics.iae === cell.metrics.iae,
      `cell (24, 16) after the drag: map ${JSON.stringify(cell.metrics)}, a fresh run at the slider's F_d ${JSON.stringify(fresh.metrics)}`);
  });

  await check("gain map: failed cells are marked (not a colour of the scale) and counted in data-map-failed", async () => {
    const saved = await page.evaluate(() => window.forcetrack.model.state_query());
    await page.selectOption("#map-x", "k_hat0_pct");
    await page.selectOption("#map-y", "k");
    // k̂_min = 20 N/mⁿ is above k̂_e(0) = pct % of k_e = 50 below 40 %: those runs are refused.
    const generation = await page.evaluate(() => {
      window.forcetrack.model.set_param("k_hat_min", 20);
      window.forcetrack.map.refresh();
      return window.forcetrack.map.generation;
    });
    const stats = await finalMap(generation - 1);
    const expected = await page.evaluate(async () => {
      const { GainMap } = await import("./pkg/forcetrack_web.js");
      return 64 * [...GainMap.axis_values("k_hat0_pct", 64)].filter((pct) => (pct / 100) * 50 < 20).length;
    });
    assert(expected > 0 && Number(stats.mapFailed) === expected, `data-map-failed = ${stats.mapFailed}, expected ${expected}`);
    const cell = await mapCell(0, 10);
    assert(cell.state === "failed" && cell.failure.includes("k_hat_min"), `cell (0, 10): ${JSON.stringify(cell)}`);
    const notOnTheScale = await page.evaluate(async () => {
      const { COLOURMAP } = await import("./map-draw.js");
      const canvas = document.getElementById("gain-map");
      const { x, y } = window.forcetrack.map.painter.centreOf(2, 30);
      const ratio = canvas.width / canvas.clientWidth;
      const { data } = canvas.getContext("2d").getImageData(Math.round((x - 4) * ratio), Math.round((y - 4) * ratio), 8, 8);
      let onScale = 0;
      for (let i = 0; i < data.length; i += 4) {
        const near = COLOURMAP.some(([r, g, b]) => Math.abs(r - data[i]) + Math.abs(g - data[i + 1]) + Math.abs(b - data[i + 2]) < 30);
        if (near) onScale += 1;
      }
      return onScale;
    });
    assert(notOnTheScale === 0, `${notOnTheScale} pixels of a failed cell look like colours of the scale`);
    const point = await mapPoint(0, 10);
    await page.mouse.move(point.x, point.y);
    const text = await page.textContent("#map-readout");
    assert(text.includes("run failed") && text.includes("k_hat_min"), `readout: ${text}`);
    // Back to the page's setting and the default axes.
    await page.evaluate((query) => window.forcetrack.model.apply_state_query(query), saved);
    await page.selectOption("#map-x", "k");
    await page.selectOption("#map-y", "bt");
    await page.mouse.move(0, 0);
    const restored = await mapFollowed();
    await finalMap(restored - 1);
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

  await check("a Model runs in a Web Worker (the map's, same origin under the CSP): a cell equals the page's", async () => {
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
    assert(answer.perCell === 10 && answer.cell.length === answer.perCell, `the worker sent ${JSON.stringify(answer.cell)}`);
    assert(answer.cell.every((v, i) => Object.is(v, answer.here[i])), `worker ${answer.cell} vs page ${answer.here}`);
  });

  await check("the time cursor reads out the trace at t (trial B at 1 s as docs/model.md) and the keyboard steps it", async () => {
    await page.click("#reset");
    await page.locator("#cursor-time").evaluate((el) => { el.value = "1"; el.dispatchEvent(new Event("input")); });
    const read = () => page.evaluate(() => Object.fromEntries(
      [...document.querySelectorAll("#cursor-readout dd")].map((dd, i) => [window.forcetrack.columns[i].name, Number(dd.dataset.value)])));
    const at1 = await read();
    assert(Math.abs(at1.t - 1) < 1e-9, `t = ${at1.t}`);
    assert(Math.abs(at1.x - 0.196896) < 1e-5, `x(1) = ${at1.x}`);
    assert(Math.abs(at1.f_e - 0.753757) < 1e-5, `F_e(1) = ${at1.f_e}`);
    assert(Math.abs(at1.k_hat - 50.0849) < 1e-3, `k̂_e(1) = ${at1.k_hat}`);
    await page.focus("#cursor-time");
    await page.keyboard.press("ArrowRight");
    const stepped = await read();
    assert(Math.abs(stepped.t - 1.05) < 1e-9, `ArrowRight moved the cursor to ${stepped.t}, not 1.05`);
  });

  await check("Play animates the schematic (two frames differ) without re-simulating", async () => {
    const before = await simulations(page);
    const schematic = () => page.evaluate(() => document.getElementById("schematic").toDataURL());
    const first = await schematic();
    await page.focus("#cursor-time");
    await page.keyboard.press(" ");
    await page.waitForTimeout(400);
    const second = await schematic();
    await page.keyboard.press(" ");
    assert(first !== second, "the schematic did not change while playing");
    assert(await page.getAttribute("#play", "aria-pressed") === "false", "Space did not pause");
    assert(await simulations(page) === before, "playing re-simulated");
  });

  await check("the poles of trial B are docs/model.md's and move with K", async () => {
    const poles = () => page.evaluate(() => JSON.parse(document.getElementById("pole-plot").dataset.values ?? "[]"));
    const trialB = await poles();
    // b̂_e's pole is 0 up to the eigenvalue solver's rounding: the note says 0, with real minus signs.
    const note = await page.textContent("#pole-note");
    assert(/^Poles at rest: (0|−1\.987), (0|−1\.987), −12\.53 \+ 62\.2i, −12\.53 − 62\.2i\./.test(note) && !/e-\d/.test(note), `pole note: ${note}`);
    const ringing = trialB.find(([, im]) => im > 0);
    assert(ringing && Math.abs(ringing[0] + 12.531) < 1e-3 && Math.abs(ringing[1] - 62.195) < 1e-3, `poles ${JSON.stringify(trialB)}`);
    assert(trialB.some(([re, im]) => im === 0 && Math.abs(re + 1.9874) < 1e-4), `no −1.9874 in ${JSON.stringify(trialB)}`);
    const before = await frames(page);
    await page.fill('input[type="number"][data-param="k"]', "60");
    await waitForFrameAfter(page, before);
    const moved = (await poles()).find(([, im]) => im > 0);
    assert(moved && moved[0] < ringing[0] - 1, `K = 60 left the ringing pole at ${JSON.stringify(moved)}`);
    await page.click("#reset");
  });

  await check("set-point shapes and the sampled controller change the plots", async () => {
    /** Which controls are dimmed (they act only with another shape, or a sampled controller), and the notes. */
    const inert = () => page.evaluate(() => ({
      dimmed: [...document.querySelectorAll("[data-acts-with].inert")].map((element) =>
        element.querySelector("[data-param]")?.dataset.param ?? element.querySelector("select")?.id).sort().join(" "),
      shapeNote: !document.getElementById("shape-note").hidden,
      sampledNote: !document.getElementById("sampled-note").hidden,
    }));
    let dimmed = await inert();
    assert(dimmed.dimmed === "delay_samples fd2 fd_amplitude fd_frequency fd_rise fd_t1 noise_v noise_x seed velocity" &&
      dimmed.shapeNote && dimmed.sampledNote, `at the defaults: ${JSON.stringify(dimmed)}`);
    // Dimmed text keeps a contrast of at least 4.5:1 (WCAG AA) against what is behind it.
    const contrasts = await page.evaluate(() => {
      const rgba = (text) => text.match(/[\d.]+/g).map(Number);
      const luminance = ([r, g, b]) => {
        const channel = (c) => ((c /= 255) <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
        return 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b);
      };
      const backdrop = (element) => {
        for (let node = element; node; node = node.parentElement) {
          const colour = rgba(getComputedStyle(node).backgroundColor);
          if (colour.length < 4 || colour[3] > 0) return colour.slice(0, 3);
        }
        return [255, 255, 255];
      };
      const opacity = (element) => {
        let product = 1;
        for (let node = element; node; node = node.parentElement) product *= Number(getComputedStyle(node).opacity);
        return product;
      };
      const texts = [...document.querySelectorAll("[data-acts-with].inert")].flatMap((control) =>
        [...control.querySelectorAll("label, span, p, var, sub, input[type=number], select")]);
      return texts.map((element) => {
        const back = backdrop(element);
        const alpha = opacity(element);
        const ink = rgba(getComputedStyle(element).color).slice(0, 3).map((c, i) => alpha * c + (1 - alpha) * back[i]);
        const [a, b] = [luminance(ink), luminance(back)].sort((x, y) => y - x);
        return { text: (element.textContent || element.value || "").trim().slice(0, 30), ratio: (a + 0.05) / (b + 0.05) };
      });
    });
    const low = contrasts.filter(({ ratio }) => ratio < 4.5);
    assert(contrasts.length > 20 && low.length === 0, `dimmed text below 4.5:1: ${JSON.stringify(low.slice(0, 5))}`);
    let before = await frames(page);
    const plain = await panelHashes(page);
    await page.selectOption("#setpoint", "step");
    await waitForFrameAfter(page, before);
    dimmed = await inert();
    assert(dimmed.dimmed === "delay_samples fd_amplitude fd_frequency noise_v noise_x seed velocity", `with a step: ${JSON.stringify(dimmed)}`);
    const stepped = await panelHashes(page);
    assert(stepped[2] !== plain[2], "the force panel did not change with a step set-point");
    const f_d = await page.evaluate(() => {
      const run = window.forcetrack.shown();
      return run.row(run.row_at(3))[12];
    });
    assert(f_d === 2, `F_d(3 s) = ${f_d} with a step to the default F_d2 = 2 F_d`);
    before = await frames(page);
    await page.fill('input[type="number"][data-param="ts"]', "0.002");
    await waitForFrameAfter(page, before);
    const sampled = await panelHashes(page);
    assert(sampled[2] !== stepped[2], "the force panel did not change with ts = 2 ms");
    const geometry = await page.evaluate(() => window.forcetrack.shown().geometry());
    assert(geometry.sampled === 0.002, `the shown run was made with ts = ${geometry.sampled}`);
    dimmed = await inert();
    assert(dimmed.dimmed === "fd_amplitude fd_frequency" && dimmed.shapeNote && !dimmed.sampledNote, `step, sampled: ${JSON.stringify(dimmed)}`);
    await page.click("#reset");
    await page.selectOption("#setpoint", "constant");
  });

  await check("URL state: a link sets the page, bad values are refused by name, unknown keys listed; moving writes the URL", async () => {
    const link = new URL("?preset=trial-a&k=40&bt=3&integrator=ode45&setpoint=ramp&foo=1&ke=abc&fd=1e9&k=7", url);
    // Leaving a page while its workers still fetch the glue aborts those fetches.
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, link.href);
    const state = await page.evaluate(() => ({
      k: window.forcetrack.shown().param("k"),
      bt: window.forcetrack.shown().param("bt"),
      ke: window.forcetrack.shown().param("ke"),
      integrator: document.getElementById("integrator").value,
      setpoint: document.getElementById("setpoint").value,
      note: document.getElementById("url-note").textContent,
      error: document.getElementById("param-error").textContent,
    }));
    assert(state.k === 40 && state.bt === 3 && state.ke === 40, `applied ${JSON.stringify(state)}`);
    assert(state.integrator === "ode45" && state.setpoint === "ramp", `selects ${JSON.stringify(state)}`);
    assert(state.note.includes("foo") && state.note.includes("given twice, the first used: k"), `note: ${state.note}`);
    assert(state.error.includes("ke = 'abc' is not a number"), `error: ${state.error}`);
    assert(state.error.includes("fd = 1000000000") || state.error.includes("fd = 1e9"), `error: ${state.error}`);
    const before = await frames(page);
    await page.focus("#k-range");
    await page.keyboard.press("ArrowRight");
    await waitForFrameAfter(page, before);
    await page.waitForFunction(() => location.search.includes("k=41"), null, { timeout: 3_000 });
    const search = await page.evaluate(() => location.search);
    assert(search.includes("preset=trial-a") && search.includes("bt=3") && search.includes("integrator=ode45"), `URL ${search}`);
    // The URL it wrote reproduces the page.
    const shown = await page.evaluate(() => window.forcetrack.shown().metrics());
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, new URL(search, url).href);
    const again = await page.evaluate(() => window.forcetrack.shown().metrics());
    assert(JSON.stringify(again) === JSON.stringify(shown), `the written link gave ${JSON.stringify(again)}, not ${JSON.stringify(shown)}`);
  });

  await check("hostile URLs are harmless: no error, no script, nothing of the URL in the page's markup", async () => {
    await page.waitForLoadState("networkidle");
    const hostile = [
      "?k=<script>alert(1)</script>", "?<img src=x onerror=alert(1)>=1", "?k=%E0%A4%A", "?k=%", "?preset=%00",
      `?k=${"9".repeat(10_000)}`, `?${"k=1&".repeat(2_000)}`, "?k=NaN&bt=-Infinity&fd=1e-400&ke=1e400", "?k=0x10&bt= 5",
      "?integrator=<b>x</b>&controller=%22onload=%22", "?setpoint=sine&fd_amplitude=5", "?ts=1e-9&seed=0.5", "?t_end=1e4&ts=1e-5",
      "?ключ=значение&k=二十", "?k=1e-3&bt=1e-3&alpha=1e-12",
    ];
    for (const query of hostile) {
      await page.goto(new URL(query, url).href);
      // A link whose run cannot be made shows why instead of a plot.
      await page.waitForFunction(
        () => window.forcetrack && (window.forcetrack.frames > 0 || !document.getElementById("param-error").hidden),
        null,
        { timeout: 15_000 },
      );
      const view = await page.evaluate(() => ({
        scripts: document.querySelectorAll("script").length,
        images: document.querySelectorAll("img").length,
        bold: document.querySelectorAll("b").length,
        alerted: window.__alerted === true,
        drawn: window.forcetrack.frames > 0,
        said: document.getElementById("param-error").textContent,
      }));
      assert(view.scripts === 1 && view.images === 0 && view.bold === 0 && !view.alerted, `${query}: ${JSON.stringify(view)}`);
      assert(view.drawn || view.said.length > 0, `${query}: nothing drawn and nothing said`);
      await page.waitForLoadState("networkidle");
    }
    assert(problems.length === 0, problems.join("\n"));
    await loadAndWaitForFirstPlot(page, url);
  });

  await check("URL state: pinned runs, the map's axes and F_max from a link, written back and restored bit for bit", async () => {
    await page.waitForLoadState("networkidle");
    const link = "?k=30&f_max=3&pins=k:40,bt:3;;preset:trial-a,integrator:ode45"
      + "&map_x=alpha:1e-8:1e-6:log&map_y=k&map_points=32&map_metric=iae&map_colour=log";
    await loadAndWaitForFirstPlot(page, new URL(link, url).href);
    const read = () => page.evaluate(() => ({
      pins: window.forcetrack.pins().map((run) => run.pin_code("trial-b")),
      pinMetrics: window.forcetrack.pins().map((run) => JSON.stringify(run.metrics())),
      pinK: window.forcetrack.pins().map((run) => run.param("k")),
      fmax: window.forcetrack.shown().param("f_max"),
      limit: document.getElementById("f_max-limit").checked,
      map: window.forcetrack.map.linkState(),
      mapAxes: [document.getElementById("map-x").value, document.getElementById("map-y").value],
      note: document.getElementById("url-note").textContent,
    }));
    const state = await read();
    assert(state.pins.join(";") === "bt:3,k:40;;preset:trial-a,integrator:ode45", `pins ${JSON.stringify(state.pins)}`);
    assert(state.pinK.join() === "40,25,25", `pins' K ${state.pinK}`);
    assert(state.fmax === 3 && state.limit, `F_max ${state.fmax}, checkbox ${state.limit}`);
    assert(JSON.stringify(state.map) === JSON.stringify([["map_x", "alpha:1e-8:1e-6:log"], ["map_y", "k"], ["map_points", "32"],
      ["map_metric", "iae"], ["map_colour", "log"]]), `map ${JSON.stringify(state.map)}`);
    assert(state.note === "", `note: ${state.note}`);
    await page.waitForFunction(() => document.getElementById("map-stats").dataset.mapCells === "1024", null, { timeout: 30_000 });
    const cell = await page.evaluate(() => window.forcetrack.map.cell(31, 31));
    assert(cell.x === 1e-6 && cell.y === 100 && cell.state !== "pending", `last cell ${JSON.stringify(cell)}`);
    // Moving writes the whole state back; that link restores it.
    const before = await frames(page);
    await page.focus("#k-range");
    await page.keyboard.press("ArrowRight");
    await waitForFrameAfter(page, before);
    await page.waitForFunction(() => location.search.includes("k=31") && location.search.includes("pins="), null, { timeout: 3_000 });
    const written = await page.evaluate(() => location.search);
    assert(written.length <= 2000, `link of ${written.length} characters`);
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, new URL(written, url).href);
    const again = await read();
    for (const key of ["pins", "pinMetrics", "fmax", "limit", "map"]) {
      assert(JSON.stringify(again[key]) === JSON.stringify(state[key]), `${key}: ${JSON.stringify(again[key])} after ${written}`);
    }
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, url);
  });

  await check("URL state: bad pins and map keys are refused by name, value and range in the note; the rest apply", async () => {
    await page.waitForLoadState("networkidle");
    const link = "?k=30&pins=k:abc;k:1e9;bt:3;q:1;k:1,k:2;a;b;c&map_x=k:5:1&map_y=b:0:2:log&map_points=100&map_metric=<b>x</b>&f_max=0";
    await loadAndWaitForFirstPlot(page, new URL(link, url).href);
    const view = await page.evaluate(() => ({
      note: document.getElementById("url-note").textContent,
      error: document.getElementById("param-error").textContent,
      pins: window.forcetrack.pins().map((run) => run.pin_code("trial-b")),
      k: window.forcetrack.shown().param("k"),
      fmax: window.forcetrack.shown().param("f_max"),
      map: window.forcetrack.map.linkState(),
      bold: document.querySelectorAll("b").length,
    }));
    for (const needle of ["pins: 8 given, only the first 5 are kept", "pinned run 1 left out: k = 'abc' is not a number",
      "pinned run 2 left out: k = 1e9 1/s is out of range: allowed 0.001 to 10000 1/s", "pinned run 4 left out: unknown parameter 'q'",
      "pinned run 5 left out: state: 'k' is given twice", "map_points: '100' is not one of 16, 32, 64, 128",
      "map_x: axis k: LO = 5 must be below HI = 1", "map_y: axis b: a log axis needs LO > 0, got 0", "map_metric: '<b>x</b>' is not one of"]) {
      assert(view.note.includes(needle), `note lacks "${needle}": ${view.note}`);
    }
    assert(view.error.includes("f_max = 0 N is out of range: allowed 0.001 to 1e6 N"), `error: ${view.error}`);
    assert(view.pins.join(";") === "bt:3" && view.k === 30 && view.fmax === Infinity, JSON.stringify(view));
    assert(view.map.length === 0 && view.bold === 0, JSON.stringify(view));
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, url);
  });

  await check("a pinned run's CSV button downloads forcetrack-trial-b-k40.csv: the CLI's header, the pin's rows", async () => {
    await setNumber(page, "k", 40);
    await clickAndRedraw(page, "#pin");
    await setNumber(page, "k", 25);
    const downloaded = page.waitForEvent("download");
    await page.click("#pinned li button.pin-csv");
    const download = await downloaded;
    assert(download.suggestedFilename() === "forcetrack-trial-b-k40.csv", `file ${download.suggestedFilename()}`);
    const { readFileSync } = await import("node:fs");
    const text = readFileSync(await download.path(), "utf8");
    const expected = await page.evaluate(() => window.forcetrack.pins()[0].csv());
    assert(text === expected, "the file is not the pinned run's CSV");
    const lines = text.trim().split("\n");
    assert(lines[0] === "t,x,v,x_r,x_r_star,k_hat,b_hat,f_e,f_e_hat,f_in,sigma,lyapunov,f_d", `header ${lines[0]}`);
    assert(lines.length === 5002, `${lines.length - 1} rows`);
    const label = await page.getAttribute("#pinned li button.pin-csv", "aria-label");
    assert(label === "download the CSV of the run with K = 40", `aria-label ${label}`);
    await clickAndRedraw(page, "#unpin-all");
  });

  await check("actuator limit: checked, F_max = half the peak |F_in| binds; a bad box value is refused; unchecked, unbounded again", async () => {
    const peak = await page.evaluate(() => window.forcetrack.shown().metrics().peak_abs_f_in);
    let before = await frames(page);
    await page.check("#f_max-limit");
    await waitForFrameAfter(page, before);
    const limited = await page.evaluate(() => ({
      fmax: window.forcetrack.shown().param("f_max"),
      peak: window.forcetrack.shown().metrics().peak_abs_f_in,
      box: document.querySelector('input[type="number"][data-param="f_max"]').value,
      disabled: document.querySelector('input[type="number"][data-param="f_max"]').disabled,
    }));
    const half = Number((peak / 2).toPrecision(2));
    assert(limited.fmax === half && Number(limited.box) === half && !limited.disabled, `${JSON.stringify(limited)} (peak was ${peak})`);
    assert(limited.peak <= half * (1 + 1e-12) && limited.peak > 0.99 * half, `peak |F_in| ${limited.peak} against F_max ${half}`);
    await page.waitForFunction((value) => location.search.includes(`f_max=${value}`), half, { timeout: 3_000 });
    await page.fill('input[type="number"][data-param="f_max"]', "-2");
    await page.keyboard.press("Enter");
    await page.waitForSelector("#param-error:not([hidden])");
    const error = await page.textContent("#param-error");
    assert(error.includes("f_max = -2 N is out of range: allowed 0.001 to 1e6 N"), `error: ${error}`);
    before = await frames(page);
    await page.uncheck("#f_max-limit");
    await waitForFrameAfter(page, before);
    const free = await page.evaluate(() => ({
      fmax: window.forcetrack.shown().param("f_max"),
      peak: window.forcetrack.shown().metrics().peak_abs_f_in,
      error: document.getElementById("param-error").hidden,
    }));
    assert(free.fmax === Infinity && free.peak === peak && free.error, JSON.stringify(free));
    await page.waitForFunction(() => !location.search.includes("f_max"), null, { timeout: 3_000 });
  });

  await check("the page's CSV equals its 'Run this in the CLI' command's output (1e-9 of each column's largest magnitude)", async () => {
    const cli = process.env.FORCETRACK_CLI;
    assert(cli, "FORCETRACK_CLI (the forcetrack binary) is not set: cargo xtask test sets it");
    await page.fill('input[type="number"][data-param="k"]', "40");
    await page.keyboard.press("Enter");
    await page.selectOption("#setpoint", "ramp");
    await page.waitForFunction(() => document.getElementById("cli-command").textContent.includes("--setpoint ramp")
      && document.getElementById("cli-command").textContent.includes("k=40"), null, { timeout: 5_000 });
    const { command, csv, stem } = await page.evaluate(() => ({
      command: document.getElementById("cli-command").textContent,
      csv: window.forcetrack.shown().csv(),
      stem: window.forcetrack.shown().file_stem(),
    }));
    assert(stem === "forcetrack-trial-b-k40-ramp", `file name ${stem}`);
    const args = command.split(" ").slice(1);
    assert(command.startsWith("forcetrack simulate ") && args.every((a) => !a.includes("'")), `command: ${command}`);
    const { execFileSync } = await import("node:child_process");
    const fromCli = execFileSync(cli, args, { encoding: "utf8", maxBuffer: 64 * 1024 * 1024 });
    const parse = (text) => text.trim().split("\n").map((line) => line.split(","));
    const [pageRows, cliRows] = [parse(csv), parse(fromCli)];
    assert(pageRows[0].join(",") === cliRows[0].join(","), `headers ${pageRows[0]} vs ${cliRows[0]}`);
    assert(pageRows.length === cliRows.length, `${pageRows.length} rows in the page, ${cliRows.length} from the CLI`);
    for (let j = 0; j < pageRows[0].length; j += 1) {
      let largest = 0;
      let worst = 0;
      for (let i = 1; i < cliRows.length; i += 1) {
        largest = Math.max(largest, Math.abs(Number(cliRows[i][j])));
        worst = Math.max(worst, Math.abs(Number(pageRows[i][j]) - Number(cliRows[i][j])));
      }
      assert(worst <= 1e-9 * Math.max(largest, 1e-300), `column ${pageRows[0][j]}: ${worst} apart, largest ${largest}`);
    }
    await page.click("#reset");
  });

  await check("the gain map's CSV has the sweep's columns and the cells the map shows", async () => {
    await page.waitForFunction(() => document.getElementById("map-stats").dataset.mapCells === "4096", null, { timeout: 30_000 });
    const csv = await page.evaluate(() => window.forcetrack.map.csv());
    const lines = csv.trim().split("\n");
    assert(lines[0] === "k,bt,status,contact_time,settling_time,peak_force,overshoot_pct,final_force_error,final_k_hat_error,iae,peak_abs_f_in,tracking_rms,tracking_max", `header ${lines[0]}`);
    assert(lines.length === 4097, `${lines.length - 1} rows`);
    // Row-major, y outer: the first 64 rows share B_t, and K runs over the slider's range.
    const first = lines[1].split(",");
    const row64 = lines[64].split(",");
    assert(first[1] === row64[1] && Number(first[0]) < Number(row64[0]), `rows 1 and 64: ${first.slice(0, 2)} ${row64.slice(0, 2)}`);
    assert(lines.slice(1).every((line) => line.split(",")[2] === "ok" || line.split(",")[2].startsWith('"')), "a status is neither ok nor a quoted reason");
  });

  await check("a control's meaning from the schema shows on focus (α: how slowly k̂_e adapts)", async () => {
    await page.focus("#alpha-range");
    const meaning = await page.evaluate(() => {
      const el = document.getElementById("meaning-alpha");
      return { text: el?.textContent ?? "", visible: el ? getComputedStyle(el).display !== "none" : false,
        described: document.getElementById("alpha-range").getAttribute("aria-describedby") };
    });
    assert(meaning.visible && meaning.text.includes("how slowly k̂_e adapts") && meaning.described === "meaning-alpha", JSON.stringify(meaning));
    await page.focus("#beta-range");
    const beta = await page.evaluate(() => document.getElementById("meaning-beta")?.textContent ?? "");
    assert(beta.includes("how slowly b̂_e adapts"), beta);
  });

  await check("the time cursor's line crosses every panel at the same t, moved alone: no panel redrawn, no layer shown", async () => {
    await page.click("#reset");
    await settle(page);
    const hashes = await panelHashes(page);
    const before = await simulations(page);
    await page.locator("#cursor-time").evaluate((el) => { el.value = "2"; el.dispatchEvent(new Event("input")); });
    await settle(page);
    const areas = await page.evaluate(() => Array.from(window.forcetrack.figure.plot_areas()));
    assert(areas.length === 5, `${areas.length} plot areas`);
    for (const area of areas) {
      const expected = area.left + ((2 - area.t0) / (area.t1 - area.t0)) * area.width;
      const line = await cursorLine(page, area.panel);
      assert(line.shown, `${area.panel}: no cursor line`);
      assert(Math.abs(line.x - expected) <= 0.5, `${area.panel}: cursor at ${line.x}, t = 2 s is at ${expected.toFixed(1)}`);
      assert(Math.abs(line.top - area.top) <= 0.5 && Math.abs(line.height - area.height) <= 0.5, `${area.panel}: line from ${line.top} over ${line.height} px, the plot area from ${area.top} over ${area.height}`);
      // The cursor's red (#d00000 in the light view), 1.5 px wide.
      assert(line.red > 150 && line.green < 60 && line.blue < 60 && Math.abs(line.width - 1.5) < 0.01, `${area.panel}: line ${JSON.stringify(line)}`);
      // No crosshair: the layer is hidden, so it is not composited.
      assert(!line.layerShown, `${area.panel}: the crosshair layer is shown with no pointer over it`);
    }
    assert(JSON.stringify(await panelHashes(page)) === JSON.stringify(hashes), "moving the cursor redrew a panel");
    assert(await simulations(page) === before, "moving the cursor re-simulated");
  });

  await check("hovering a panel shows a crosshair and its values at the nearest sample, without redrawing it", async () => {
    const hashes = await panelHashes(page);
    const box = await page.locator("#plot-force").boundingBox();
    const area = await page.evaluate(() => Array.from(window.forcetrack.figure.plot_areas()).find((a) => a.panel === "force"));
    const t = 1.2345;
    const x = box.x + area.left + (t / area.t1) * area.width;
    await page.mouse.move(x, box.y + area.top + area.height / 2);
    await page.waitForSelector('.panel[data-panel="force"] .panel-tip:not([hidden])', { timeout: 2_000 });
    const shown = await page.evaluate(() => {
      const tip = document.querySelector('.panel[data-panel="force"] .panel-tip');
      const run = window.forcetrack.shown();
      const row = run.row(run.row_at(Number(tip.dataset.t)));
      return { text: tip.textContent, t: Number(tip.dataset.t), f_e: row[7], f_d: row[12] };
    });
    // The nearest output row to the pointer (1 ms rows; a pixel is ~8 ms here).
    assert(Math.abs(shown.t - t) < 0.02, `tip at t = ${shown.t}, pointer at ${t}`);
    // Symbols as the page writes them: F<sub>e</sub> reads "Fe".
    assert(shown.text.includes("Fe = ") && shown.text.includes("Fd = 1 N") && !shown.text.includes("_"), shown.text);
    const f_e = Number.parseFloat(shown.text.split("Fe = ")[1]);
    assert(Math.abs(f_e - shown.f_e) <= 1e-3 * Math.abs(shown.f_e), `tip F_e ${f_e} vs the row's ${shown.f_e}`);
    const crosshair = await pixelsOf(page, '.panel[data-panel="force"] .panel-layer', "#222222", 40);
    assert(crosshair > 50, `only ${crosshair} crosshair pixels`);
    assert(JSON.stringify(await panelHashes(page)) === JSON.stringify(hashes), "hovering redrew a panel");
    await page.mouse.move(box.x - 20, box.y - 20);
    await page.waitForSelector('.panel[data-panel="force"] .panel-tip', { state: "hidden", timeout: 2_000 });
    assert(!(await cursorLine(page, "force")).layerShown, "the crosshair layer stays shown after the pointer left");
  });

  await check("F_in's panel draws ±f_max when set; V's panel marks where V rises (sampled), and neither otherwise", async () => {
    // The limit lines and V's band are the warning colour, Okabe–Ito
    // vermilion (213, 94, 0): the dashed 1 px lines anti-aliased, so any
    // pixel of its hue; the band at 16 % over white.
    const limits = () => page.evaluate(() => {
      const canvas = document.getElementById("plot-actuator");
      const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
      let count = 0;
      for (let i = 0; i < data.length; i += 4) {
        const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
        if (r - b > 80 && r - g > 40) count += 1;
      }
      return count;
    });
    const band = () => pixelsOf(page, "plot-energy", "#f8e5d6", 3);
    assert(await limits() === 0 && await band() === 0, "limit or band drawn for the continuous, unbounded controller");
    await loadAndWaitForFirstPlot(page, `${url}?ts=0.004&f_max=3`);
    assert(await limits() > 200, `±f_max lines: ${await limits()} pixels`);
    assert(await band() > 2_000, `V-rise band: ${await band()} pixels`);
    const keys = await page.evaluate(() => window.forcetrack.figure.svg(window.forcetrack.shown(), "energy", 800, 300));
    assert(keys.includes("V rising"), "V's legend does not name the band");
    await loadAndWaitForFirstPlot(page, url);
  });

  await check("the sampled loop's limit shows beside T_s, and a physically absurd run says so over the plots", async () => {
    const shown = () => page.evaluate(() => ({
      limit: document.getElementById("ts-limit").textContent,
      beyond: document.getElementById("ts-limit").classList.contains("beyond"),
      absurd: document.getElementById("absurd").hidden ? null : document.getElementById("absurd").textContent,
    }));
    let now = await shown();
    assert(now.limit === "stable up to T_s ≈ 2.8 ms" && !now.beyond && now.absurd === null, JSON.stringify(now));
    // By the box, not a link: leaving the page would abort its workers' fetches.
    await setNumber(page, "ts", 0.05);
    now = await shown();
    assert(now.beyond && now.limit.startsWith("stable up to T_s ≈ 2.8 ms"), JSON.stringify(now));
    assert(now.absurd?.includes("past the sampled loop's stability limit") && now.absurd.includes("|F_in| reaches"), JSON.stringify(now));
    await setNumber(page, "ts", 0);
    now = await shown();
    assert(now.absurd === null && !now.beyond, `back at T_s = 0: ${JSON.stringify(now)}`);
  });

  await check("a run whose k̂_e ends held at its floor says so over the plots", async () => {
    const note = () => page.evaluate(() =>
      document.getElementById("bound-note").hidden ? null : document.getElementById("bound-note").textContent);
    assert(await note() === null, `trial B: ${await note()}`);
    // k̂_e(0) = 1000: the default floor is 100, above k_e = 50, and k̂_e stays there.
    await page.evaluate(() => window.forcetrack.loadLink("?k_hat0=1000&t_end=20"));
    await page.waitForFunction(() => !document.getElementById("bound-note").hidden, null, { timeout: 10_000 });
    const text = await note();
    assert(text.includes("floor k_hat_min = 100") && text.includes("cannot settle at F_d"), text);
    await page.evaluate(() => window.forcetrack.loadLink(""));
    await page.waitForFunction(() => document.getElementById("bound-note").hidden, null, { timeout: 10_000 });
  });

  await check("dark and projector views render (panels, page colours, text ≥ 16 px)", async () => {
    const light = await panelHashes(page);
    let before = await frames(page);
    await page.selectOption("#view", "dark");
    await waitForFrameAfter(page, before);
    assert(await page.evaluate(() => document.documentElement.dataset.view) === "dark", "data-view not dark");
    for (const id of PANELS) {
      const dark = await pixelsOf(page, id, "#181a1e", 2);
      const total = await page.evaluate((id) => document.getElementById(id).width * document.getElementById(id).height, id);
      assert(dark > 0.5 * total, `${id}: ${dark} of ${total} pixels on the dark background`);
    }
    const background = await page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor);
    assert(background === "rgb(18, 19, 22)", `page background ${background}`);
    // The overlays' legend swatches follow the lighter colours the dark panels draw them in.
    const swatch = await page.evaluate(() => document.querySelector("#baseline-key .overlay-swatch line").getAttribute("stroke"));
    const baselineDark = await page.evaluate(() => window.forcetrack.figure.constructor.overlay_styles().at(-1).colour_on_dark);
    assert(swatch === baselineDark, `baseline swatch ${swatch} in the dark view, drawn ${baselineDark}`);
    before = await frames(page);
    await page.selectOption("#view", "projector");
    await waitForFrameAfter(page, before);
    const projector = await panelHashes(page);
    assert(projector.every((hash, i) => hash !== light[i]), "the projector view drew a panel as the light one");
    const smallest = await page.evaluate(() => Math.min(...[...document.querySelectorAll(
      "body .note, body label, body dt, body dd, body button, body .frame-stats, body .explainer")]
      .filter((el) => el.offsetParent !== null)
      .map((el) => Number.parseFloat(getComputedStyle(el).fontSize))));
    assert(smallest >= 16, `projector text at ${smallest} px`);
    before = await frames(page);
    await page.selectOption("#view", "light");
    await waitForFrameAfter(page, before);
    assert(JSON.stringify(await panelHashes(page)) === JSON.stringify(light), "back to light did not draw the light panels");
    await page.selectOption("#view", "auto");
  });

  await check("Download SVG and PNG: the figure drawn by the panels' code, the PNG at 2×", async () => {
    const downloaded = async (button) => {
      const [download] = await Promise.all([page.waitForEvent("download"), page.click(button)]);
      const path = await download.path();
      const { readFileSync } = await import("node:fs");
      return { name: download.suggestedFilename(), bytes: readFileSync(path) };
    };
    await page.selectOption("#export-panel", "all");
    const svg = await downloaded("#export-svg");
    assert(svg.name === "forcetrack-trial-b.svg", `SVG named ${svg.name}`);
    const text = svg.bytes.toString("utf8");
    assert(text.startsWith("<svg"), text.slice(0, 80));
    for (const caption of ["Position", "Stiffness estimate", "Contact force", "Actuator force", "Lyapunov function"]) {
      assert(text.includes(caption), `${caption} missing from the SVG`);
    }
    // Above the panels: the command that makes the run, and the overlays' key
    // (here the frozen-estimate baseline), which on screen is the page's legend.
    const command = await page.textContent("#cli-command");
    for (const entry of ["forcetrack simulate", ...command.replace("forcetrack simulate ", "").split(/ (?=--)/), "frozen estimates"]) {
      assert(text.includes(`>\n${entry}\n<`), `"${entry}" missing from the SVG's header (${command})`);
    }
    await page.selectOption("#export-panel", "force");
    const png = await downloaded("#export-png");
    assert(png.name === "forcetrack-trial-b-force.png", `PNG named ${png.name}`);
    assert(png.bytes.subarray(1, 4).toString() === "PNG", "not a PNG");
    const [width, height] = [png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)];
    const css = await page.evaluate(() => [document.getElementById("plot-force").clientWidth, document.getElementById("plot-force").clientHeight]);
    assert(width === 2 * Math.max(320, css[0]) && height === 2 * Math.max(200, css[1]), `PNG ${width}×${height} for a ${css} panel`);
  });

  /** The metrics strip at this width: columns, and every label and value on one line, nothing cut. */
  async function metricsStripReads() {
    return page.evaluate(() => {
      const strip = document.getElementById("metrics");
      // The settling time and overshoot, or the tracking metrics when F_d moves: the others hidden.
      const cells = [...strip.querySelectorAll(":scope > div")].filter((cell) => !cell.hidden);
      const lefts = new Set(cells.map((cell) => Math.round(cell.getBoundingClientRect().left)));
      const tracks = getComputedStyle(strip).gridTemplateColumns.split(" ").length;
      const bad = [];
      for (const element of strip.querySelectorAll("dt, dd")) {
        const lineHeight = Number.parseFloat(getComputedStyle(element).lineHeight) || 18;
        if (element.scrollWidth > element.clientWidth + 0.5) bad.push(`cut: ${element.textContent}`);
        if (element.getBoundingClientRect().height > 1.5 * lineHeight) bad.push(`wrapped: ${element.textContent}`);
      }
      return { items: cells.length, columns: lefts.size, tracks, bad };
    });
  }

  /** Resizes and waits for the resize redraw. */
  async function resizeTo(width, height) {
    const before = await frames(page);
    await page.setViewportSize({ width, height });
    await waitForFrameAfter(page, before);
  }

  await check("the metrics strip reads at 1920, 1366, 1280, 1024 and 390 px: 10, 5 or 2 full columns, no label or unit wrapped or cut", async () => {
    for (const [width, height, columns] of [[1920, 1080, 10], [1366, 768, 5], [1280, 720, 5], [1024, 768, 5], [390, 844, 2]]) {
      await resizeTo(width, height);
      const strip = await metricsStripReads();
      assert(strip.columns === columns && strip.tracks === columns, `${width} px: ${JSON.stringify(strip)}, expected ${columns} columns`);
      assert(strip.items % columns === 0, `${width} px: ${strip.items} items in ${columns} columns leave a row short`);
      assert(strip.bad.length === 0, `${width} px: ${strip.bad.join("; ")}`);
      await page.screenshot({ path: join(artifacts, `metrics-${width}.png`), clip: { x: 0, y: 0, width, height: Math.min(height, 500) } });
    }
    await resizeTo(1366, 768);
  });

  /**
   * Focuses each slider by keyboard focus, presses ArrowRight and checks that
   * the run was redrawn and that the force plot (all of its canvas: no axis
   * cut off) and the slider are both inside the viewport, apart.
   */
  async function forcePlotInViewWith(sliders) {
    const problems = [];
    // From the top of the results pane (earlier checks scrolled it to the map or the exports).
    await page.evaluate(() => { document.querySelector(".results").scrollTop = 0; });
    for (const param of sliders) {
      await page.focus(`#${param}-range`);
      const before = await frames(page);
      await page.keyboard.press("ArrowRight");
      await waitForFrameAfter(page, before);
      await settle(page);
      const view = await page.evaluate((param) => {
        const box = (element) => {
          const r = element.getBoundingClientRect();
          return { top: r.top, bottom: r.bottom, left: r.left, right: r.right };
        };
        return {
          force: box(document.getElementById("plot-force")),
          slider: box(document.getElementById(`${param}-range`)),
          width: document.documentElement.clientWidth,
          height: window.innerHeight,
        };
      }, param);
      const inside = (b) => b.top >= -0.5 && b.left >= -0.5 && b.bottom <= view.height + 0.5 && b.right <= view.width + 0.5;
      const apart = view.slider.bottom <= view.force.top || view.slider.top >= view.force.bottom
        || view.slider.right <= view.force.left || view.slider.left >= view.force.right;
      if (!inside(view.force)) problems.push(`${param}: force plot at ${JSON.stringify(view.force)} not inside ${view.width}×${view.height}`);
      if (!inside(view.slider)) problems.push(`${param}: slider at ${JSON.stringify(view.slider)} not inside`);
      if (!apart) problems.push(`${param}: the slider lies under the force plot`);
      await page.keyboard.press("ArrowLeft");
    }
    return problems;
  }

  const SLIDERS_TOP_TO_BOTTOM = ["fd", "ke", "k", "alpha", "m", "fd_frequency", "ts", "noise_v"];

  for (const [width, height] of [[1024, 768], [1280, 720], [1366, 768]]) {
    await check(`${width}×${height}: the force plot, whole, stays in view beside every slider moved (top to bottom of the controls)`, async () => {
      await resizeTo(width, height);
      const problems = await forcePlotInViewWith(SLIDERS_TOP_TO_BOTTOM);
      await page.screenshot({ path: join(artifacts, `slider-ts-${width}x${height}.png`) });
      assert(problems.length === 0, problems.join("\n"));
    });
  }

  await check("phone (390×844): one column, the plots a sticky strip with the force plot first; it stays in view beside every slider moved", async () => {
    await resizeTo(390, 844);
    const layout = await page.evaluate(() => {
      const boxes = ["plot-force", "plot-position"].map((id) => document.getElementById(id).getBoundingClientRect());
      const strip = document.querySelector(".plots");
      return { lefts: boxes.map((b) => b.left), widths: boxes.map((b) => b.width), scroll: document.documentElement.scrollWidth,
        position: getComputedStyle(strip).position, overflow: getComputedStyle(strip).overflowX };
    });
    assert(layout.position === "sticky" && layout.overflow === "auto", `strip ${JSON.stringify(layout)}`);
    assert(layout.lefts[0] < layout.lefts[1] && layout.widths.every((w) => w > 300), `force plot not first, or plots narrow: ${JSON.stringify(layout)}`);
    assert(layout.scroll <= 390, `page scrolls sideways: ${layout.scroll}px`);
    const problems = await forcePlotInViewWith(SLIDERS_TOP_TO_BOTTOM);
    // A refused value's message sticks below the strip, not under it.
    const nBox = 'input[type=number][data-param="n"]';
    await page.evaluate((box) => document.querySelector(box).scrollIntoView({ block: "center" }), nBox);
    await page.fill(nBox, "7");
    await page.press(nBox, "Enter");
    await page.waitForSelector("#param-error:not([hidden])", { timeout: 5_000 });
    const message = await page.evaluate(() => {
      const box = document.getElementById("param-error").getBoundingClientRect();
      const strip = document.querySelector(".plots").getBoundingClientRect();
      const top = document.elementFromPoint(box.left + box.width / 2, box.top + box.height / 2);
      return { onTop: top?.closest("#param-error") !== null, below: box.top >= strip.bottom - 1, inView: box.bottom <= innerHeight };
    });
    if (!(message.onTop && message.below && message.inView)) problems.push(`the message of n = 7 is hidden: ${JSON.stringify(message)}`);
    await page.fill(nBox, "1.8");
    await page.press(nBox, "Enter");
    await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
    await page.screenshot({ path: join(artifacts, "phone-390-slider.png") });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: join(artifacts, "phone-390.png"), fullPage: true });
    assert(problems.length === 0, problems.join("\n"));
    await resizeTo(1366, 768);
  });

  await check("keyboard only: Tab reaches a slider, arrows change the run, Enter applies a number box, Space plays and pauses", async () => {
    // A fresh page, then Tab from its top until a parameter's slider has focus.
    await page.waitForLoadState("networkidle");
    await loadAndWaitForFirstPlot(page, url);
    let focused = null;
    for (let i = 0; i < 40 && !(focused?.type === "range" && focused.param); i += 1) {
      await page.keyboard.press("Tab");
      focused = await page.evaluate(() => ({ type: document.activeElement?.type, param: document.activeElement?.dataset.param }));
    }
    assert(focused?.type === "range", `no slider reached by Tab: ${JSON.stringify(focused)}`);
    const param = focused.param;
    const value = await page.evaluate((name) => window.forcetrack.shown().param(name), param);
    let before = await frames(page);
    await page.keyboard.press("ArrowRight");
    await page.keyboard.press("ArrowRight");
    await waitForFrameAfter(page, before);
    await settle(page);
    const moved = await page.evaluate((name) => window.forcetrack.shown().param(name), param);
    assert(moved > value, `${param}: ${value} → ${moved} after two ArrowRight`);
    // The next Tab is the slider's number box: type, Enter.
    await page.keyboard.press("Tab");
    const box = await page.evaluate(() => ({ type: document.activeElement?.type, param: document.activeElement?.dataset.param }));
    assert(box.type === "number" && box.param === param, `after the slider, Tab went to ${JSON.stringify(box)}`);
    await page.keyboard.press("Control+A");
    await page.keyboard.type("2");
    before = await frames(page);
    await page.keyboard.press("Enter");
    await waitForFrameAfter(page, before);
    const typed = await page.evaluate((name) => window.forcetrack.shown().param(name), param);
    assert(typed === 2, `${param} = ${typed} after typing 2 and Enter`);
    // Tab on to the play button; Space plays, Space pauses.
    let onPlay = false;
    for (let i = 0; i < 400 && !onPlay; i += 1) {
      await page.keyboard.press("Tab");
      onPlay = await page.evaluate(() => document.activeElement?.id === "play");
    }
    assert(onPlay, "Tab never reached #play");
    const t0 = Number(await page.inputValue("#cursor-time"));
    await page.keyboard.press("Space");
    await page.waitForFunction((t) => Number(document.getElementById("cursor-time").value) > t + 0.05, t0, { timeout: 5_000 });
    assert(await page.getAttribute("#play", "aria-pressed") === "true", "Space did not press Play");
    await page.keyboard.press("Space");
    assert(await page.getAttribute("#play", "aria-pressed") === "false", "Space did not pause");
    await page.click("#reset");
  });

  await check("a Content-Security-Policy is in force (an inline script is refused)", async () => {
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

  await check("no console errors, page errors, failed or foreign requests", async () => {
    assert(problems.length === 0, problems.join("\n"));
  });
} finally {
  await close();
}

// A link whose first run fails: nothing plotted, and the page says so (not
// "the last good run"); nothing to save or pin; the CLI line is the link's.
const failing = await openPage(url);
try {
  await check("a link whose first run fails: 'nothing is plotted', nothing to save, the link's CLI command; a good value recovers", async () => {
    const { page: first } = failing;
    await first.goto(new URL("?ke=0.5", url).href);
    await first.waitForSelector("#param-error:not([hidden])", { timeout: 20_000 });
    const state = await first.evaluate(() => ({
      error: document.getElementById("param-error").textContent,
      stale: document.getElementById("stale").hidden ? null : document.getElementById("stale").textContent,
      marked: document.querySelector(".plots").classList.contains("stale"),
      disabled: ["pin", "export-csv", "export-svg", "export-png"].map((id) => document.getElementById(id).disabled),
      cliHidden: document.querySelector(".cli-row").hidden,
      now: document.getElementById("cli-now-row").hidden ? null : document.getElementById("cli-now-row").textContent,
      empty: window.forcetrack.shown().is_empty(),
    }));
    assert(state.empty, "a run is shown");
    assert(state.error.startsWith("This run failed, and no run has succeeded yet, so nothing is plotted:") && !state.error.includes("last good"), `message: ${state.error}`);
    // Only remedies that were tried and complete the run: a larger budget
    // (ode45 fails too here), in the page's words.
    const budgetAdvice = state.error.match(/tried, it completes with (\d+) steps, more than the page's 50000: run the command below with --max-steps (\d+)$/);
    assert(budgetAdvice && budgetAdvice[1] === budgetAdvice[2] && !state.error.includes("ode45") && !state.error.includes("raise rtol"), `advice: ${state.error}`);
    assert(state.stale?.startsWith("Nothing is plotted") && state.marked, `banner: ${state.stale}, marked ${state.marked}`);
    assert(state.disabled.every(Boolean), `buttons enabled: ${state.disabled}`);
    assert(state.cliHidden, "the plots' CLI line shown without a run");
    assert(state.now?.includes("budget of 50,000 steps") && state.now.includes("without --max-steps the CLI's is 200,000") &&
      state.now.endsWith("forcetrack simulate --preset trial-b --set ke=0.5 --dt 1e-3 --max-steps 50000"), `the link's command: ${state.now}`);
    // That command fails in the CLI as in the page, with the same message.
    const cli = process.env.FORCETRACK_CLI;
    assert(cli, "FORCETRACK_CLI (the forcetrack binary) is not set: cargo xtask test sets it");
    const { spawnSync } = await import("node:child_process");
    const command = state.now.slice(state.now.indexOf("forcetrack simulate"));
    const ran = spawnSync(cli, command.split(" ").slice(1), { encoding: "utf8", maxBuffer: 1 << 26 });
    const pageWhy = state.error.replace("This run failed, and no run has succeeded yet, so nothing is plotted: ", "")
      .replace(/tried, it completes with .*$/, `tried, it completes with --max-steps ${budgetAdvice[1]}`);
    assert(ran.status === 1 && ran.stderr.trim() === `error: ${pageWhy}`, `the CLI: exit ${ran.status}, ${ran.stderr.trim()}; the page: ${pageWhy}`);
    const box = 'input[type=number][data-param="ke"]';
    await first.fill(box, "50");
    await first.press(box, "Enter");
    await first.waitForFunction(() => window.forcetrack.firstPlotMs !== null, null, { timeout: 10_000 });
    await first.waitForSelector("#stale", { state: "hidden", timeout: 5_000 });
    const after = await first.evaluate(() => ({
      disabled: ["pin", "export-csv", "export-svg", "export-png"].map((id) => document.getElementById(id).disabled),
      cliHidden: document.querySelector(".cli-row").hidden,
      nowHidden: document.getElementById("cli-now-row").hidden,
    }));
    assert(after.disabled.every((d) => !d) && !after.cliHidden && after.nowHidden, `after a good value: ${JSON.stringify(after)}`);
    assert(failing.problems.length === 0, failing.problems.join("\n"));
  });
} finally {
  await failing.close();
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
