// @ts-check
// The page's entry point: wires the controls to a wasm Model, keeps the Runs
// on screen and draws them with a Figure, at most once per animation frame.
// All state and all drawing live in wasm; this file only moves numbers and
// messages between the DOM and the handles. The wasm module is
// ./pkg/forcetrack_web.js, built by `cargo xtask serve`.
import { Controls } from "./controls.js";
import { MetricsStrip } from "./metrics.js";
import { PinnedRuns, overlaySwatch, recolourSwatches } from "./pins.js";
import { Teach } from "./teach.js";
import { GainMapPanel, startMapWorkers } from "./map.js";
import { readUrlState, UrlWriter } from "./url-state.js";
import { PanelCursors } from "./cursor.js";
import { afterNextPaint, offscreenFollower, wireFigureExport, wireView } from "./view.js";

/** Model.settings() and Run.settings(). @typedef {{ integrator: string, controller: string, setpoint: string, velocity: string, preset: string }} Settings */
/** Run.stats(). @typedef {{ steps: number, rejected_steps: number, rhs_evals: number, rows: number, sim_ms: number }} RunStats */
/** Run.ts_stability(). @typedef {{ limit: number | null, text: string, beyond: boolean }} TsStability */
/** Model.remedies(): each tried remedy that completes the run, and the page's step budget. @typedef {{ found: { kind: string, steps?: number }[], budget?: number }} Remedies */
/** A Run's metrics (Run.metrics()): `null` for one that does not exist. @typedef {import("./pins.js").Metrics} Metrics */
/**
 * What the page offers its tests and benchmarks (`window.forcetrack`), set once the page has started.
 * @typedef {{ model: unknown, figure: unknown, schema: unknown, redrawNow: unknown, memoryBytes: unknown, map: unknown, columns: unknown,
 *   shown: unknown, pins: unknown, firstPlotMs: number | null, frames: number, caughtUp: unknown, loadLink?: (query: string) => void }} PageHandle
 */
/** The page's window once `forcetrack` is set (through `unknown`: a Window has no such key until then). @typedef {Window & { forcetrack: PageHandle }} PageWindow */

/**
 * Shows `text` in `element`, hidden when empty; touches the DOM only for a
 * change (a write of the same value still makes Chromium recompute styles).
 */
/**
 * @param {HTMLElement} element
 * @param {string} text
 */
function setText(element, text) {
  if (element.textContent !== text) element.textContent = text;
  if (element.hidden !== (text === "")) element.hidden = text === "";
}

const statusBox = /** @type {HTMLElement} */ (document.getElementById("status"));
const paramErrorBox = /** @type {HTMLElement} */ (document.getElementById("param-error"));
const staleBox = /** @type {HTMLElement} */ (document.getElementById("stale"));
const absurdBox = /** @type {HTMLElement} */ (document.getElementById("absurd"));
const boundNote = /** @type {HTMLElement} */ (document.getElementById("bound-note"));
const tsLimit = /** @type {HTMLElement} */ (document.getElementById("ts-limit"));
const teachStale = /** @type {HTMLElement} */ (document.getElementById("teach-stale"));
const plotsBox = /** @type {HTMLElement} */ (document.querySelector(".plots"));
const frameStats = /** @type {HTMLElement} */ (document.getElementById("frame-stats"));
const ktMoved = /** @type {HTMLElement} */ (document.getElementById("kt-moved"));
const presetNote = /** @type {HTMLElement} */ (document.getElementById("preset-note"));
const integrator = /** @type {HTMLSelectElement} */ (document.getElementById("integrator"));
const controller = /** @type {HTMLSelectElement} */ (document.getElementById("controller"));
const baselineBox = /** @type {HTMLInputElement} */ (document.getElementById("baseline"));
const setpointShape = /** @type {HTMLSelectElement} */ (document.getElementById("setpoint"));
const velocitySource = /** @type {HTMLSelectElement} */ (document.getElementById("velocity"));
const urlNote = /** @type {HTMLElement} */ (document.getElementById("url-note"));
const cliCommand = /** @type {HTMLElement} */ (document.getElementById("cli-command"));
const cliNowRow = /** @type {HTMLElement} */ (document.getElementById("cli-now-row"));
const cliNowWhy = /** @type {HTMLElement} */ (document.getElementById("cli-now-why"));
const cliCommandNow = /** @type {HTMLElement} */ (document.getElementById("cli-command-now"));
/** What saves or pins the run on screen: off while there is none. */
const runButtons = ["pin", "export-csv", "export-svg", "export-png"].map((id) => /** @type {HTMLButtonElement} */ (document.getElementById(id)));
const exportStatus = /** @type {HTMLElement} */ (document.getElementById("export-status"));

/**
 * Offers `contents` (text of MIME `type`, or a Blob) as a file download named `name`.
 * @param {string} name
 * @param {string | Blob} contents
 * @param {string} [type]
 */
function download(name, contents, type) {
  const link = document.createElement("a");
  link.href = URL.createObjectURL(contents instanceof Blob ? contents : new Blob([contents], { type }));
  link.download = name;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

const controls = new Controls(document);

/** Errors by parameter name, plus "run" for a failed simulation. @type {Map<string, string>} */
const errors = new Map();

/** @param {unknown} error */
function messageOf(error) {
  return error instanceof Error ? error.message : String(error);
}

async function start() {
  // Imported here, not at the top, so that a missing or broken build shows a
  // readable message instead of a page stuck on "Loading…".
  let wasm;
  let wasmModule;
  try {
    // Compiled once here (beside the glue's loading) and handed to the gain
    // map's workers too.
    const compiling = WebAssembly.compileStreaming(fetch(new URL("./pkg/forcetrack_web_bg.wasm", import.meta.url)));
    compiling.catch(() => {}); // awaited below, where a failure is reported
    wasm = await import("./pkg/forcetrack_web.js");
    performance.mark("forcetrack:glue-loaded");
    wasmModule = await compiling;
    await wasm.default({ module_or_path: wasmModule });
    performance.mark("forcetrack:wasm-ready");
  } catch (error) {
    statusBox.textContent =
      `Could not load the simulation (WebAssembly): ${messageOf(error)}. ` +
      "Build and serve the page with `cargo xtask serve`.";
    statusBox.classList.add("failed");
    return;
  }
  const { Model, Run, Figure, GainMap, init_panic_reporting, memory_bytes } = wasm;
  /** True until the first plot: nothing is scheduled while the link is read. */
  let starting = true;
  init_panic_reporting("crash");
  const schema = Model.schema();
  const model = new Model();
  const figure = new Figure("plot-position", "plot-stiffness", "plot-force", "plot-actuator", "plot-energy");
  const cursors = new PanelCursors(figure, Run.columns());
  const metrics = new MetricsStrip(/** @type {HTMLElement} */ (document.getElementById("metrics")), Run.metric_specs(), schema);
  controls.describe(schema);
  const teach = new Teach(Run.columns());
  teach.onTime = (t) => cursors.setTime(t);
  // The link: the Model's state, the map's axes and the pinned runs (url-state.js).
  const urlWriter = new UrlWriter(model, {
    extras: () => map.linkState(),
    pinCodes: () => pins.runs().map((run) => run.pin_code(/** @type {Settings} */ (model.settings()).preset)),
  });
  /** @type {HTMLButtonElement} */ (document.getElementById("export-csv")).addEventListener("click", () => {
    if (shown.is_empty()) return;
    const name = `${shown.file_stem()}.csv`;
    download(name, shown.csv(), "text/csv");
    exportStatus.textContent = `saved ${name}${savedNote()}`;
  });
  /** @type {HTMLButtonElement} */ (document.getElementById("export-map")).addEventListener("click", () => {
    const csv = map.csv();
    if (csv === null) {
      exportStatus.textContent = "the map is not finished yet";
      return;
    }
    const name = `forcetrack-map-${/** @type {HTMLSelectElement} */ (document.getElementById("map-x")).value}-${/** @type {HTMLSelectElement} */ (document.getElementById("map-y")).value}.csv`;
    download(name, csv, "text/csv");
    exportStatus.textContent = `saved ${name}`;
  });
  wireFigureExport({ figure, shown: () => shown, download, status: exportStatus, note: () => savedNote() });
  /** @type {HTMLButtonElement} */ (document.getElementById("copy-cli")).addEventListener("click", async () => {
    try {
      cli.catchUp(); // the latest run's, even before its paint
      await navigator.clipboard.writeText(cliCommand.textContent);
      exportStatus.textContent = "command copied";
    } catch {
      exportStatus.textContent = "select the command below to copy it";
    }
  });
  /** @type {HTMLButtonElement} */ (document.getElementById("copy-link")).addEventListener("click", async () => {
    const status = /** @type {HTMLElement} */ (document.getElementById("copy-link-status"));
    try {
      await navigator.clipboard.writeText(location.href);
      status.textContent = "link copied";
    } catch {
      status.textContent = `copy this link: ${location.href}`;
    }
  });
  // The gain map: a click loads a cell through the controls, as a slider does.
  const map = new GainMapPanel(document, {
    startWorkers: startMapWorkers, GainMap, wasmModule, model, schema, metricSpecs: Run.metric_specs(),
    onLoad: (pairs) => {
      for (const [name, value] of pairs) {
        controls.show(name, value);
        onParamInput(name, value);
      }
    },
    onStateChange: () => urlWriter.changed(),
  });


  // Two Runs for the adaptive result, swapped when a run succeeds (a failed
  // run leaves `shown` as it was), and one for the frozen-estimate overlay,
  // which always belongs to `shown`. Their buffers are reused: no allocation
  // once warm.
  let shown = new Run();
  let next = new Run();
  const baseline = new Run();
  let baselineShown = false;
  let lastSimMs = 0;

  // Overlay slots: the pinned runs take all but the last, the frozen-estimate baseline the last.
  const overlayStyles = Figure.overlay_styles();
  const baselineSlot = Figure.overlay_slots() - 1;
  const baselineKey = /** @type {HTMLElement} */ (document.getElementById("baseline-key"));
  baselineKey.prepend(overlaySwatch(overlayStyles[baselineSlot]));
  // Its chip does what a pin's does: × takes the overlay away (the checkbox
  // in the controls brings it back).
  const hideBaseline = document.createElement("button");
  hideBaseline.type = "button";
  hideBaseline.className = "unpin";
  hideBaseline.textContent = "×";
  hideBaseline.setAttribute("aria-label", "hide the frozen-estimate overlay");
  hideBaseline.addEventListener("click", () => {
    baselineBox.checked = false;
    baselineBox.dispatchEvent(new Event("change"));
  });
  baselineKey.append(hideBaseline);
  const pins = new PinnedRuns({
    list: /** @type {HTMLElement} */ (document.getElementById("pinned")),
    pinButton: /** @type {HTMLButtonElement} */ (document.getElementById("pin")),
    unpinAllButton: /** @type {HTMLButtonElement} */ (document.getElementById("unpin-all")),
    table: /** @type {HTMLTableElement} */ (document.getElementById("pin-table")),
    figure,
    slots: baselineSlot,
    styles: overlayStyles,
    metricSpecs: Run.metric_specs(),
    labelOf: (name) => [...(document.querySelector(`#metrics [data-metric="${name}"]`)
      ?.previousElementSibling?.childNodes ?? [])].map((node) => node.cloneNode(true)),
    shown: () => shown,
    onChange: () => {
      if (starting) return; // the link's pins: the first plot draws them
      layoutChanged = true; // a redraw without simulating, as after a resize
      urlWriter.changed();
      schedule();
    },
    onDownload: (run) => {
      const name = `${run.file_stem()}.csv`;
      download(name, run.csv(), "text/csv");
      exportStatus.textContent = `saved ${name}`;
    },
  });

  // The actuator limit: a checkbox chooses between an ideal actuator
  // (f_max unbounded, the Model's default) and the number box's limit.
  const limitBox = /** @type {HTMLInputElement} */ (document.getElementById("f_max-limit"));
  const limitNumber = /** @type {HTMLInputElement} */ (document.querySelector('input[type="number"][data-param="f_max"]'));
  /** The checkbox and the box as the Model has f_max (after a preset, Reset, the link). */
  function showLimit() {
    limitBox.checked = Number.isFinite(model.get_param("f_max"));
    limitNumber.disabled = !limitBox.checked;
  }
  limitBox.addEventListener("change", () => {
    if (limitBox.checked) {
      limitNumber.disabled = false;
      // What the box holds, else half the shown run's peak |F_in| (so the limit binds).
      let value = Number(limitNumber.value);
      if (limitNumber.value.trim() === "" || !Number.isFinite(value)) {
        const peak = shown.is_empty() ? null : /** @type {Metrics} */ (shown.metrics()).peak_abs_f_in;
        value = peak !== null && peak > 0 ? Math.max(0.001, Number((peak / 2).toPrecision(2))) : 1;
      }
      controls.show("f_max", value);
      onParamInput("f_max", value);
    } else {
      pendingParams.delete("f_max");
      errors.delete("f_max");
      model.unset_param("f_max");
      limitNumber.disabled = true;
      settingsChanged = true;
      schedule();
    }
  });

  /** Simulates the Model's inputs; true when `shown` changed. */
  function simulateNow() {
    const started = performance.now();
    try {
      model.simulate_into(next);
    } catch (error) {
      const why = messageOf(error) + remedyAdvice();
      errors.set("run", shown.is_empty()
        ? `This run failed, and no run has succeeded yet, so nothing is plotted: ${why}`
        : `This run failed, the plots show the last good one: ${why}`);
      return false;
    }
    [shown, next] = [next, shown];
    errors.delete("run");
    baselineShown = baselineBox.checked && /** @type {Settings} */ (model.settings()).controller === "adaptive";
    if (baselineShown) {
      try {
        model.simulate_baseline_into(baseline);
        figure.set_overlay(baselineSlot, baseline);
      } catch {
        baselineShown = false; // the overlay is left out; the run itself is fine
      }
    }
    if (!baselineShown) figure.clear_overlay(baselineSlot);
    lastSimMs = performance.now() - started;
    return true;
  }

  /** What was tried and completes a failed run, in the page's words (the core tries each). */
  function remedyAdvice() {
    const { found, budget } = /** @type {Remedies} */ (model.remedies());
    const more = (/** @type {number | undefined} */ steps) => `${steps} steps, more than the page's ${budget}: run the command below with`;
    const words = found.map((remedy) => remedy.kind === "ode45"
      ? "choosing the ode45 integrator"
      : remedy.kind === "ode45_max_steps"
        ? `ode45 and ${more(remedy.steps)} --ode45 --max-steps ${remedy.steps}`
        : `${more(remedy.steps)} --max-steps ${remedy.steps}`);
    return words.length > 0 ? `; tried, it completes with ${words.join(", or with ")}` : "";
  }

  let framesDrawn = 0;

  // The CLI command (below the plots) follows a new run a paint later while
  // off screen, as the step-by-step section does (Teach.setRun): off screen,
  // the two cost 0.3–0.4 ms of a slider input's ~4 ms before its frame.
  const cliRow = /** @type {HTMLElement} */ (document.querySelector(".cli-row"));
  const cli = offscreenFollower(cliRow, () => {
    cliCommand.textContent = shown.is_empty() ? "" : shown.cli_command();
  });
  function followBelow() {
    teach.setRun(shown);
    cli.changed();
  }

  /** The sampled loop's limit beside T_s, and what makes the run on screen physically absurd over the plots. */
  function showAbsurd() {
    const stability = /** @type {TsStability} */ (shown.ts_stability());
    setText(tsLimit, stability.beyond ? `${stability.text}: T_s is past it, the loop is unstable` : stability.text);
    if (tsLimit.classList.contains("beyond") !== stability.beyond) tsLimit.classList.toggle("beyond", stability.beyond);
    const warnings = shown.warnings();
    setText(absurdBox, warnings.length === 0 ? "" : `About this run: ${warnings.join("; ")}.`);
    const held = shown.bound_note();
    setText(boundNote, held ? `Note: ${held}.` : "");
  }

  /**
   * Draws `shown` (never simulates); returns what the frame showed.
   * @param {boolean} simulated
   */
  function drawNow(simulated) {
    if (shown.is_empty()) return null;
    // The overlays' key first: its height places the plots.
    if (baselineKey.hidden === baselineShown) baselineKey.hidden = !baselineShown;
    const values = MetricsStrip.values(shown, baselineShown ? baseline : null);
    const first = framesDrawn === 0;
    if (first) {
      // The first plot at its final size (below the strip), not at the
      // default and again.
      metrics.show(values);
      placePlots();
      plotsSize = plotsSizeNow();
    }
    const drawMs = figure.draw(shown);
    showAbsurd();
    // Later, the strip's new text after the canvases: changed text makes
    // Chromium recompute styles at the first font a canvas is given.
    if (!first) metrics.show(values);
    pins.update(shown);
    const followRun = () => {
      cursors.drawn(shown);
      if (simulated) followBelow();
    };
    // The first plot is painted before what it does not need: the
    // step-by-step section (below the fold: its schematic and poles, ~25 ms)
    // and the cursor layers (blank until that section sets a time; their
    // five canvases cost 4–6 ms).
    if (first) afterNextPaint(followRun);
    else followRun();
    const stats = /** @type {RunStats} */ (shown.stats());
    const simMs = simulated ? lastSimMs : 0;
    frameStats.dataset.simMs = lastSimMs.toFixed(3);
    frameStats.dataset.drawMs = drawMs.toFixed(3);
    frameStats.textContent =
      `simulated in ${lastSimMs.toFixed(1)} ms (${stats.steps} steps, ${stats.rhs_evals} evaluations, ` +
      `${stats.rows} rows) · drawn in ${drawMs.toFixed(1)} ms`;
    framesDrawn += 1;
    /** @type {PageWindow} */ (/** @type {unknown} */ (window)).forcetrack.frames = framesDrawn;
    if (framesDrawn === 1) /** @type {PageWindow} */ (/** @type {unknown} */ (window)).forcetrack.firstPlotMs = performance.now();
    const frame = { ...values, ...stats, sim_ms: simMs, draw_ms: drawMs, simulated };
    window.dispatchEvent(new CustomEvent("forcetrack:frame", { detail: frame }));
    return frame;
  }

  /**
   * The inputs of the run on screen that differ from the controls': the
   * Model's values that did not make a run (it failed; also `difference`),
   * and the values in use where a control shows a refused one. Empty when
   * they agree.
   */
  function staleParts() {
    /** @type {string[]} */
    const parts = [];
    if (shown.is_empty()) return { parts, difference: "" };
    const difference = shown.describe_difference(model);
    if (difference) parts.push(difference);
    // A refused value left the Model as it was: the control shows what
    // was typed, the plots the value in use.
    for (const name of errors.keys()) {
      if (controls.has(name) && shown.param(name) === model.get_param(name)) {
        parts.push(shown.describe_param(name));
      }
    }
    return { parts, difference };
  }

  /** Said after a saved file's name: whether it holds other inputs than the controls'. */
  function savedNote() {
    const { parts } = staleParts();
    return parts.length === 0 ? "" : ` (the last good run, made with ${parts.join(", ")}: not the values set now)`;
  }

  /** Says so over the plots (and by the CLI command) whenever they show other inputs than the controls'. */
  function showStale() {
    const { parts, difference } = staleParts();
    const nothing = shown.is_empty();
    setText(staleBox, nothing
      ? "Nothing is plotted: no run has succeeded yet with the values set now (the message by the controls says why)."
      : parts.length === 0
        ? ""
        : `The plots show the last good run, made with ${parts.join(", ")}: not the values set now.`);
    plotsBox.classList.toggle("stale", nothing || parts.length > 0);
    // The schematic, the readout and the poles show the same run: said there too.
    setText(teachStale, nothing
      ? "Nothing is shown: no run has succeeded yet."
      : parts.length === 0 ? "" : `This shows the last good run, made with ${parts.join(", ")}.`);
    for (const button of runButtons) if (button.disabled !== nothing) button.disabled = nothing;
    if (cliRow.hidden !== nothing) cliRow.hidden = nothing;
    // The Model's own command where its inputs did not make the run on
    // screen, so that the failure can be run in the CLI too.
    const failed = errors.has("run") && (nothing || difference !== "");
    if (cliNowRow.hidden === failed) cliNowRow.hidden = !failed;
    if (failed) {
      // A run out of the page's step budget may finish in the CLI, whose budget is larger.
      const budget = model.exhausted_step_budget();
      const how = budget === undefined
        ? "whose run failed"
        : `whose run stopped at the page's budget of ${budget.toLocaleString("en")} steps ` +
          `(without --max-steps the CLI's is ${model.cli_step_budget().toLocaleString("en")}: there it may finish)`;
      setText(cliNowWhy, `The values set now, ${how}${nothing ? "" : "; the command above is the plots' run"}:`);
      // With the page's budget, the CLI fails as the page did; another
      // failure (a divergence) does not depend on the budget.
      setText(cliCommandNow, `${model.cli_command()}${budget === undefined ? "" : ` --max-steps ${budget}`}`);
    }
  }

  // Controls that do nothing with the set-point's shape or while the
  // controller is continuous (T_s = 0) are dimmed, their notes shown.
  const actsWith = [...document.querySelectorAll(/** @type {"div"} */ ("[data-acts-with]"))].map((element) => ({
    element, needs: /** @type {string} */ (element.dataset.actsWith).split(" "),
  }));
  const shapeNote = /** @type {HTMLElement} */ (document.getElementById("shape-note"));
  const sampledNote = /** @type {HTMLElement} */ (document.getElementById("sampled-note"));
  function showInert() {
    const sampled = model.get_param("ts") > 0;
    const shape = setpointShape.value;
    let shapeInert = false;
    let sampledInert = false;
    for (const { element, needs } of actsWith) {
      const inert = needs.includes("sampled") ? !sampled : !needs.includes(shape);
      if (inert && needs.includes("sampled")) sampledInert = true;
      else if (inert) shapeInert = true;
      if (element.classList.contains("inert") !== inert) element.classList.toggle("inert", inert);
    }
    if (shapeNote.hidden === shapeInert) shapeNote.hidden = !shapeInert;
    if (sampledNote.hidden === sampledInert) sampledNote.hidden = !sampledInert;
  }

  function showErrors() {
    setText(paramErrorBox, [...errors.values()].join("\n"));
    controls.markInvalid(errors);
    showStale();
    showInert();
  }

  /** Changes waiting for the next animation frame, coalesced by name. @type {Map<string, number>} */
  const pendingParams = new Map();
  let settingsChanged = true;
  let layoutChanged = false;

  /** Applies the queued changes; simulates if any took effect, draws if needed. */
  function applyChanges() {
    let changed = settingsChanged;
    settingsChanged = false;
    for (const [name, value] of pendingParams) {
      try {
        model.set_param(name, value);
        // Moving this slider asks for estimates in % of the truth: an
        // explicit k̂_e(0) or b̂_e(0) (from a link) would beat it.
        if (name === "k_hat0_pct") for (const estimate of ["k_hat0", "b_hat0"]) model.unset_param(estimate);
        errors.delete(name);
        changed = true;
      } catch (error) {
        errors.set(name, `${controls.label(name)}: ${messageOf(error)}`);
        // The value in use did not change: the slider shows it, the box
        // keeps what was typed so it can be corrected.
        controls.show(name, model.get_param(name), { sliderOnly: true });
      }
    }
    pendingParams.clear();
    if (changed) urlWriter.changed();
    const simulated = changed && simulateNow();
    if (simulated || layoutChanged) {
      layoutChanged = false;
      try {
        drawNow(simulated);
        errors.delete("draw");
      } catch (error) {
        errors.set("draw", `Drawing failed: ${messageOf(error)}`);
      }
    }
    showErrors();
    mapDue = true;
    return simulated;
  }

  // A change is drawn at once (no wait for the next display frame: that
  // wait would be most of the latency) while this frame's redraws, with
  // the next one's expected cost (the last one's), stay within
  // FRAME_BUDGET_SHARE of the display's frame interval; past that, changes
  // are coalesced into one redraw at the next animation frame. The rest of
  // the frame is left to the browser to paint and commit it. At 60 Hz that
  // is 11 ms: a 4 ms redraw is drawn at once up to twice a frame, a 60 s
  // horizon's 15 ms one once. (With a fixed 8 ms instead, a second
  // redraw in a frame often waited for the next one, which made most of the
  // input → frame p95; inputs sent back to back rendered about as many
  // frames a second with either, e2e/bench.mjs "input storm".)
  const FRAME_BUDGET_SHARE = 2 / 3;
  let frameRequested = false;
  let frameWorkMs = 0;
  let lastWorkMs = 0;
  /** The last animation frame's time (its callback's timestamp), and the display's frame interval (the shortest seen). */
  let frameStart = -Infinity;
  let frameInterval = 1000 / 60;
  // The gain map follows the Model once a display frame, before that frame
  // is rendered (so it never shows a map of other inputs), not at each
  // input: its restart (the state, a message to each worker, its axes
  // drawn) is about 1 ms, twice per frame while a slider is dragged.
  let mapDue = false;

  function applyTimed() {
    const started = performance.now();
    applyChanges();
    lastWorkMs = performance.now() - started;
    frameWorkMs += lastWorkMs;
  }

  /** @param {DOMHighResTimeStamp} timestamp */
  function onAnimationFrame(timestamp) {
    frameRequested = false;
    const interval = timestamp - frameStart;
    if (interval >= 4 && interval < frameInterval) frameInterval = interval;
    frameStart = timestamp;
    frameWorkMs = 0;
    if (pendingParams.size > 0 || settingsChanged || layoutChanged) {
      applyTimed();
      requestFrame();
    }
    if (mapDue) {
      mapDue = false;
      const started = performance.now();
      map.update();
      frameWorkMs += performance.now() - started;
    }
  }

  function requestFrame() {
    if (!frameRequested) {
      frameRequested = true;
      requestAnimationFrame(onAnimationFrame);
    }
  }

  function schedule() {
    if (frameWorkMs > 0 && frameWorkMs + lastWorkMs > FRAME_BUDGET_SHARE * frameInterval) {
      requestFrame();
      return;
    }
    applyTimed();
    requestFrame();
  }

  /**
   * A new value from a slider or number box (or a map cell loaded into them).
   * @param {string} name
   * @param {number} value
   */
  function onParamInput(name, value) {
    pendingParams.set(name, value);
    if (name === "kt") ktMoved.hidden = false;
    schedule();
  }

  controls.listen(
    onParamInput,
    (name, why) => {
      errors.set(name, `${controls.label(name)}: ${why}`);
      showErrors();
    },
  );

  /** Puts every control in line with the Model and forgets their errors. */
  function syncControls() {
    pendingParams.clear();
    controls.syncWith(model);
    for (const name of [...errors.keys()]) if (controls.has(name)) errors.delete(name);
    ktMoved.hidden = true;
    showLimit();
  }

  for (const button of document.querySelectorAll(/** @type {"button"} */ ("button[data-preset]"))) {
    button.addEventListener("click", () => {
      model.load_preset(/** @type {string} */ (button.dataset.preset));
      // A preset sets the paper's parameters; the chosen shapes stay.
      model.set_setpoint(setpointShape.value);
      model.set_velocity(velocitySource.value);
      presetNote.hidden = button.dataset.preset !== "trial-a";
      syncControls();
      settingsChanged = true;
      schedule();
    });
  }

  const applySettings = () => {
    model.set_integrator(integrator.value);
    model.set_controller(controller.value);
    model.set_setpoint(setpointShape.value);
    model.set_velocity(velocitySource.value);
    settingsChanged = true;
    schedule();
  };
  integrator.addEventListener("change", applySettings);
  controller.addEventListener("change", applySettings);
  setpointShape.addEventListener("change", applySettings);
  velocitySource.addEventListener("change", applySettings);
  baselineBox.addEventListener("change", applySettings);

  /** Trial B, its horizon and the default selects, in the Model and the controls' selects. */
  function loadDefaults() {
    model.load_preset("trial-b");
    model.set_param("t_end", schema.find((spec) => spec.name === "t_end").default);
    integrator.value = "accurate";
    controller.value = "adaptive";
    setpointShape.value = "constant";
    velocitySource.value = "measured";
  }

  /** @type {HTMLButtonElement} */ (document.getElementById("reset")).addEventListener("click", () => {
    loadDefaults();
    baselineBox.checked = true;
    presetNote.hidden = true;
    syncControls();
    applySettings();
  });

  // Canvas sizes follow the layout: when the plots' box changes size (window
  // resize, zoom, phone rotation), the Figure re-reads the sizes and redraws
  // the Run on screen; nothing is re-simulated. Zoom also changes
  // devicePixelRatio, which resizes the box.
  // The size the canvases were last fitted to: an observation of the same
  // size (the first one always comes) redraws nothing.
  let plotsSize = "";
  const plotsSizeNow = () => `${plotsBox.clientWidth}×${plotsBox.clientHeight}@${window.devicePixelRatio}`;
  new ResizeObserver(() => {
    const size = plotsSizeNow();
    if (size === plotsSize) return;
    plotsSize = size;
    figure.invalidate_layout();
    cursors.invalidateLayout();
    layoutChanged = true;
    schedule();
  }).observe(plotsBox);

  wireView({
    select: /** @type {HTMLSelectElement} */ (document.getElementById("view")),
    figure,
    onChange: () => {
      figure.invalidate_layout(); // the projector's text changes the layout
      cursors.invalidateLayout(); // and the cursor's colour
      recolourSwatches();
      layoutChanged = true;
      schedule();
      teach.redraw();
    },
  });

  // Beside the controls (above 900 px) the plots share what the screen has
  // below the header, the metrics and the overlays' row (style.css reads
  // --plots-top), so the force plot and its axes stay in view by any slider.
  // (The stale banner is left out: the plots do not change size while it shows.)
  const main = /** @type {HTMLElement} */ (document.querySelector("main"));
  const placePlots = () => {
    // offsetTop: of the plots in the results pane (sticky, so their offset parent), unscrolled.
    // Set on the plots' box, not the root: a custom property on the root
    // restyles the whole page (measured: 4–5 ms more at the first plot).
    const top = `${main.offsetTop + plotsBox.offsetTop}px`;
    if (plotsBox.style.getPropertyValue("--plots-top") !== top) plotsBox.style.setProperty("--plots-top", top);
  };
  const plotsTop = new ResizeObserver(placePlots);
  for (const element of [/** @type {HTMLElement} */ (document.querySelector("body > header")), /** @type {HTMLElement} */ (document.getElementById("metrics")),
    /** @type {HTMLElement} */ (document.querySelector(".overlays"))]) plotsTop.observe(element);

  /** Simulates and draws at once (for the page benchmark); null if the run failed. */
  function redrawNow() {
    if (!simulateNow()) {
      showErrors();
      return null;
    }
    const frame = drawNow(true);
    showErrors();
    return frame;
  }

  // For the end-to-end test and the page benchmark (see e2e/). firstPlotMs:
  // when the first plot's draw returned (ms after navigation start); the
  // benchmark finds when its frame was painted (e2e/bench.mjs).
  /** @type {PageWindow} */ (/** @type {unknown} */ (window)).forcetrack = {
    model, figure, schema, redrawNow, memoryBytes: memory_bytes, map, columns: Run.columns(),
    shown: () => shown, pins: () => pins.runs(), firstPlotMs: null, frames: 0,
    caughtUp: () => !cli.behind && !teach.behind,
  };

  /**
   * Puts the page in the state a link's query describes, from the state a
   * fresh page has (trial B, default selects, no pin, the default map):
   * hostile input made harmless (url-state.js). At load with the page's
   * own query; `window.forcetrack.loadLink(query)` does it again without a
   * reload (the hostile-URL test, e2e/url-storm.mjs).
   */
  /** @param {string} query */
  function applyLink(query) {
    starting = true;
    pins.clear();
    map.resetLinkState();
    loadDefaults();
    pendingParams.clear();
    for (const name of [...errors.keys()]) if (controls.has(name)) errors.delete(name);
    const { notes, pinCodes } = readUrlState(query, {
      model, map,
      refuse: (name, message) => errors.set(name, message),
      label: (name) => controls.label(name),
    });
    const chosen = /** @type {Settings} */ (model.settings());
    integrator.value = chosen.integrator;
    controller.value = chosen.controller;
    setpointShape.value = chosen.setpoint;
    velocitySource.value = chosen.velocity;
    // The link's pinned runs, each made again from its code (over the link's preset).
    const pinModel = new Model();
    pinCodes.forEach((code, i) => {
      let run = null;
      try {
        pinModel.apply_pin_code(code, /** @type {Settings} */ (model.settings()).preset);
        run = pinModel.simulate();
        pins.pin(run);
      } catch (error) {
        notes.push(`pinned run ${i + 1} left out: ${messageOf(error)}`);
      } finally {
        run?.free();
      }
    });
    pinModel.free();
    setText(urlNote, notes.length > 0 ? `From the link: ${notes.join("; ")}.` : "");
    presetNote.hidden = /** @type {Settings} */ (model.settings()).preset !== "trial-a";
    ktMoved.hidden = true;
    controls.syncWith(model);
    showLimit();
    starting = false;
  }

  /** @type {PageWindow} */ (/** @type {unknown} */ (window)).forcetrack.loadLink = (query) => {
    applyLink(query);
    layoutChanged = true; // the pins' overlays
    settingsChanged = true;
    schedule();
  };

  applyLink(location.search);
  performance.mark("forcetrack:app-ready");
  settingsChanged = false;
  // The controls and plots laid out, the loading line gone: the first plot
  // is drawn at its final size.
  document.documentElement.classList.add("started");
  statusBox.hidden = true;
  redrawNow();
  performance.mark("forcetrack:first-plot");
  afterNextPaint(() => {
    document.documentElement.classList.add("settled"); // the map and the step-by-step section
    map.update();
  });
}

start().catch((error) => {
  statusBox.hidden = false;
  statusBox.textContent = `The page failed to start: ${messageOf(error)}`;
  statusBox.classList.add("failed");
});
