// End-to-end: sliders, number boxes, refused values and failed runs, presets, selects, the baseline and F_max boxes.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/controls.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { frames, metricsText, nudgeSlider, pageSuite, panelHashes, pixelsOf, settle, simulations, staleMarkerGone, staleMarkerSays, waitForFrameAfter } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

check("F_d slider: ArrowRight redraws the plots and changes the metrics", async () => {
  await nudgeSlider(page, "fd", 1.05);
});

check("k_e slider: ArrowRight redraws the plots and changes the metrics", async () => {
  await nudgeSlider(page, "ke", 51);
});

check("n = 5 typed in its box: error names it and the plots stay", async () => {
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

check("a number box applies only a complete value: typing 1e400 never runs its prefix 1e4", async () => {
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

check("a run that cannot be integrated (α = 1e-12) says why and keeps the last good plots", async () => {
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

check("K_t slider: the cancellation note appears and the plots do not change", async () => {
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

check("Trial A preset loads k_e = 40, F_d = 0.25 and says it is reconstructed", async () => {
  const framesBefore = await frames(page);
  await page.click('button[data-preset="trial-a"]');
  await waitForFrameAfter(page, framesBefore);
  assert((await page.inputValue('input[type=number][data-param="ke"]')) === "40", "k_e box");
  assert((await page.inputValue('input[type=number][data-param="fd"]')) === "0.25", "F_d box");
  assert(await page.isVisible("#preset-note"), "reconstruction note hidden");
  const finalError = Number.parseFloat(await page.textContent('[data-metric="final_force_error"]'));
  assert(Math.abs(finalError) < 1e-3, `trial A final force error ${finalError}`);
});

check("ode45 integrator and frozen controller redraw; Reset restores trial B", async () => {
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

check("the baseline checkbox: on, the frozen-estimate overlay and its key; off, neither", async () => {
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

check("a control's meaning from the schema shows on focus (α: how slowly k̂_e adapts)", async () => {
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

check("actuator limit: checked, F_max = half the peak |F_in| binds; a bad box value is refused; unchecked, unbounded again", async () => {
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
