// End-to-end: a link whose first run fails, from a page that has shown no run.
// Runs alone: cargo xtask e2e e2e/tests/failures.test.mjs
import assert from "node:assert/strict";
import { test } from "node:test";
import { openPage, url } from "./helpers.mjs";

// A link whose first run fails: nothing plotted, and the page says so (not
// "the last good run"); nothing to save or pin; the CLI line is the link's.
// Its own browser: the check is of the page's very first run.
test("a link whose first run fails: 'nothing is plotted', nothing to save, the link's CLI command; a good value recovers", async () => {
  const failing = await openPage(url);
  try {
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
  } finally {
    await failing.close();
  }
});
