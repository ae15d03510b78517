// End-to-end: the run step by step: the time cursor, Play and the schematic, the poles, the panels' crosshair.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/teach.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { cursorLine, frames, pageSuite, panelHashes, pixelsOf, settle, simulations, waitForFrameAfter } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

check("the time cursor reads out the trace at t (trial B at 1 s as docs/model.md) and the keyboard steps it", async () => {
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

check("Play animates the schematic (two frames differ) without re-simulating", async () => {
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

check("the poles of trial B are docs/model.md's and move with K", async () => {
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

check("the time cursor's line crosses every panel at the same t, moved alone: no panel redrawn, no layer shown", async () => {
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

check("hovering a panel shows a crosshair and its values at the nearest sample, without redrawing it", async () => {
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
