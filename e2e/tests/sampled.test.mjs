// End-to-end: set-point shapes, the sampled controller, the actuator limit's lines, the notes over the plots.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/sampled.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { frames, loadAndWaitForFirstPlot, pageSuite, panelHashes, pixelsOf, setNumber, url, waitForFrameAfter } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

check("set-point shapes and the sampled controller change the plots", async () => {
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

check("F_in's panel draws ±f_max when set; V's panel marks where V rises (sampled), and neither otherwise", async () => {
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

check("the sampled loop's limit shows beside T_s, and a physically absurd run says so over the plots", async () => {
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

check("a run whose k̂_e ends held at its floor says so over the plots", async () => {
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
