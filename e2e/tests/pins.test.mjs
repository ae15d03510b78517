// End-to-end: pinned runs (legend, colours, the comparison table, unpinning, memory).
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/pins.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { join } from "node:path";
import { PANELS, artifacts, clickAndRedraw, frames, nudgeSlider, pageSuite, panelHashes, pinnedLabels, pixelsOf, setNumber, settle, simulations, staleMarkerGone, staleMarkerSays, waitForFrameAfter } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

let hashesWithoutPins = [];

check("Pin this run: one li in #pinned named \"same inputs\", drawn over every panel, nothing simulated", async () => {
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

check("a pin's legend entry names what differs from the current run, and follows it", async () => {
  // The state the check starts from: trial B pinned once.
  await settle(page);
  await clickAndRedraw(page, "#pin");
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

check("six pins leave five, the oldest gone; each in its own colour and dash", async () => {
  // The state the check starts from: a run pinned, which "Unpin all" clears.
  await clickAndRedraw(page, "#pin");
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

check("the comparison table has a column per pinned run beside the current run, values = Run.metrics()", async () => {
  // The state the check starts from: five pins (K = 10 … 90) and K = 30.
  for (const k of [5, 10, 20, 40, 60, 90]) {
    await setNumber(page, "k", k);
    await clickAndRedraw(page, "#pin");
  }
  await setNumber(page, "k", 30);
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

check("unpin one: its li, column and curves go and its Run is freed", async () => {
  // The state the check starts from: five pins (K = 10 … 90) and K = 30.
  for (const k of [5, 10, 20, 40, 60, 90]) {
    await setNumber(page, "k", k);
    await clickAndRedraw(page, "#pin");
  }
  await setNumber(page, "k", 30);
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

check("a refused value still raises the stale banner with pins, and the pins keep their names", async () => {
  // The state the check starts from: five pins (K = 10 … 90) and K = 30.
  for (const k of [5, 10, 20, 40, 60, 90]) {
    await setNumber(page, "k", k);
    await clickAndRedraw(page, "#pin");
  }
  await setNumber(page, "k", 30);
  const labelsBefore = await pinnedLabels(page);
  await page.fill('input[type=number][data-param="n"]', "5");
  await page.waitForSelector("#param-error:not([hidden])", { timeout: 5_000 });
  await staleMarkerSays(page, "n = 1.8");
  assert(JSON.stringify(await pinnedLabels(page)) === JSON.stringify(labelsBefore), "pins renamed by a refused value");
  await page.fill('input[type=number][data-param="n"]', "1.8");
  await page.waitForSelector("#param-error", { state: "hidden", timeout: 5_000 });
  await staleMarkerGone(page);
});

check("identical pinned runs (K_t apart: it cancels) all stay visible over the current run", async () => {
  // The state the check starts from: a run pinned, which "Unpin all" clears.
  await clickAndRedraw(page, "#pin");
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

check("screenshots with 3 pins at 1366×768 and 390×844 saved", async () => {
  // The state the check starts from: a run pinned, which "Unpin all" clears.
  await clickAndRedraw(page, "#pin");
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

check("unpin all: the list and the table empty, the plots as before any pin", async () => {
  // The state the check starts from: trial B's plots before any pin, then pins.
  await settle(page);
  hashesWithoutPins = await panelHashes(page);
  for (const k of [10, 40]) {
    await setNumber(page, "k", k);
    await clickAndRedraw(page, "#pin");
  }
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

check("pinning and unpinning 50 × 6 runs does not grow wasm memory", async () => {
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
