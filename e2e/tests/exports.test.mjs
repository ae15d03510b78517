// End-to-end: the CSV, SVG and PNG files the page saves, and its CSV against the CLI's.
// One Chromium for the file; every test reloads the page first (tests/helpers.mjs)
// and runs alone: cargo xtask e2e e2e/tests/exports.test.mjs --name "<test name>"
import assert from "node:assert/strict";
import { clickAndRedraw, pageSuite, setNumber } from "./helpers.mjs";

let page;
const check = pageSuite((opened) => ({ page } = opened));

check("a pinned run's CSV button downloads forcetrack-trial-b-k40.csv: the CLI's header, the pin's rows", async () => {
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

check("the page's CSV equals its 'Run this in the CLI' command's output (1e-9 of each column's largest magnitude)", async () => {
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

check("Download SVG and PNG: the figure drawn by the panels' code, the PNG at 2×", async () => {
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
