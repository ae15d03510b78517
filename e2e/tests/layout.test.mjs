// End-to-end: views (dark, projector), the metrics strip and the force plot at each screen size, the keyboard alone.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/layout.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { join } from "node:path";
import { PANELS, artifacts, frames, loadAndWaitForFirstPlot, pageSuite, panelHashes, pixelsOf, settle, url, waitForFrameAfter } from "./helpers.mjs";

let page;
let problems;
const check = pageSuite((opened) => ({ page, problems } = opened));

check("dark and projector views render (panels, page colours, text ≥ 16 px)", async () => {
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

/** The metrics strip at this width: columns, and every label and value on one line, nothing cut. */
async function metricsStripReads() {
  return page.evaluate(() => {
    const strip = document.getElementById("metrics");
    // The cells shown (a fixed F_d hides the two tracking metrics).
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

/** Resizes and waits for the resize redraw (none when already at that size: a fresh page is at 1366×768). */
async function resizeTo(width, height) {
  const size = page.viewportSize();
  if (size?.width === width && size?.height === height) return;
  const before = await frames(page);
  await page.setViewportSize({ width, height });
  await waitForFrameAfter(page, before);
}

check("the metrics strip reads at 1920, 1366, 1280, 1024 and 390 px: 10, 5 or 2 full columns, no label or unit wrapped or cut", async () => {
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
  check(`${width}×${height}: the force plot, whole, stays in view beside every slider moved (top to bottom of the controls)`, async () => {
    await resizeTo(width, height);
    const problems = await forcePlotInViewWith(SLIDERS_TOP_TO_BOTTOM);
    await page.screenshot({ path: join(artifacts, `slider-ts-${width}x${height}.png`) });
    assert(problems.length === 0, problems.join("\n"));
  });
}

check("phone (390×844): one column, the plots a sticky strip with the force plot first; it stays in view beside every slider moved", async () => {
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

check("keyboard only: Tab reaches a slider, arrows change the run, Enter applies a number box, Space plays and pauses", async () => {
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
