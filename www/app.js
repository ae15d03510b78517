// The page's only script: wires the controls to the wasm App and redraws at
// most once per animation frame. All state and all drawing live in wasm; this
// file only moves numbers and messages between the DOM and the App. The wasm
// module is ./pkg/forcetrack_web.js, built by `cargo xtask serve`.

const statusBox = document.getElementById("status");
const paramErrorBox = document.getElementById("param-error");
const frameStats = document.getElementById("frame-stats");
const ktMoved = document.getElementById("kt-moved");
const presetNote = document.getElementById("preset-note");


/** Sliders and number boxes by parameter name. */
const controls = new Map();
for (const input of document.querySelectorAll("input[data-param]")) {
  const name = input.dataset.param;
  const pair = controls.get(name) ?? {};
  if (input.type === "range") pair.range = input;
  else pair.number = input;
  controls.set(name, pair);
}

const isLog = (name) => controls.get(name)?.range?.dataset.scale === "log";

/** The label text of a parameter, for error messages ("F_d desired force (N)"). */
function labelOf(name) {
  const range = controls.get(name)?.range;
  const label = range ? document.querySelector(`label[for="${range.id}"]`) : null;
  return label ? label.textContent.replace(/\s+/g, " ").trim() : name;
}

function formatValue(name, value) {
  if (!Number.isFinite(value)) return "";
  if (isLog(name)) return Number(value.toPrecision(3)).toExponential();
  return String(Number(value.toPrecision(5)));
}

function fmt(value, digits, unit) {
  if (value === null || value === undefined || !Number.isFinite(value)) return "—";
  const text = Math.abs(value) !== 0 && Math.abs(value) < 10 ** -digits
    ? value.toExponential(1)
    : value.toFixed(digits);
  return unit ? `${text} ${unit}` : text;
}

const METRIC_FORMATS = {
  contact_time: (v) => (v === null ? "never" : fmt(v, 3, "s")),
  settling_time: (v) => (v === null ? "not within T" : fmt(v, 3, "s")),
  peak_force: (v) => fmt(v, 4, "N"),
  overshoot_pct: (v) => fmt(v, 2, "%"),
  final_force_error: (v) => fmt(v, 5, "N"),
  final_k_hat_error: (v) => fmt(v, 3, "N/mⁿ"),
  final_b_hat: (v) => fmt(v, 3, "N·s/mⁿ⁺¹"),
  baseline_final_force: (v) => (v === null ? "off" : fmt(v, 4, "N")),
};

function showMetrics(frame) {
  for (const cell of document.querySelectorAll("[data-metric]")) {
    const key = cell.dataset.metric;
    const format = METRIC_FORMATS[key];
    if (format) cell.textContent = format(frame[key] ?? null);
  }
  frameStats.dataset.simMs = frame.sim_ms.toFixed(3);
  frameStats.dataset.drawMs = frame.draw_ms.toFixed(3);
  frameStats.textContent =
    `simulated in ${frame.sim_ms.toFixed(1)} ms (${frame.steps} steps, ${frame.rhs_evals} evaluations, ` +
    `${frame.rows} rows) · drawn in ${frame.draw_ms.toFixed(1)} ms`;
}

/** Errors by parameter name, plus "run" for a failed simulation. */
const errors = new Map();

function showErrors() {
  const messages = [...errors.values()];
  paramErrorBox.textContent = messages.join("\n");
  paramErrorBox.hidden = messages.length === 0;
  for (const [name, pair] of controls) {
    const bad = errors.has(name);
    pair.number?.setAttribute("aria-invalid", String(bad));
  }
}

function messageOf(error) {
  return error instanceof Error ? error.message : String(error);
}

async function start() {
  // Imported here, not at the top, so that a missing or broken build shows a
  // readable message instead of a page stuck on "Loading…".
  let wasm;
  try {
    wasm = await import("./pkg/forcetrack_web.js");
    performance.mark("forcetrack:glue-loaded");
    await wasm.default();
    performance.mark("forcetrack:wasm-ready");
  } catch (error) {
    statusBox.textContent =
      `Could not load the simulation (WebAssembly): ${messageOf(error)}. ` +
      "Build and serve the page with `cargo xtask serve`.";
    statusBox.classList.add("failed");
    return;
  }
  const { App, init_panic_reporting, memory_bytes } = wasm;
  init_panic_reporting("crash");
  const app = new App("plot-position", "plot-stiffness", "plot-force", "plot-energy");

  /** Changes waiting for the next animation frame, coalesced by name. */
  const pendingParams = new Map();
  let settingsChanged = true;
  let frameRequested = false;
  let framesDrawn = 0;

  function redrawNow() {
    try {
      const frame = app.redraw();
      errors.delete("run");
      showMetrics(frame);
      framesDrawn += 1;
      window.forcetrack.frames = framesDrawn;
      if (framesDrawn === 1) window.forcetrack.firstPlotMs = performance.now();
      window.dispatchEvent(new CustomEvent("forcetrack:frame", { detail: frame }));
      return frame;
    } catch (error) {
      // The App kept the last good plots; say why this run was refused.
      errors.set("run", `This run failed, the plots show the last good one: ${messageOf(error)}`);
      return null;
    } finally {
      showErrors();
    }
  }

  /** Applies the queued changes and redraws if any took effect. */
  function applyChanges() {
    let changed = settingsChanged;
    settingsChanged = false;
    for (const [name, value] of pendingParams) {
      try {
        app.set_param(name, value);
        errors.delete(name);
        changed = true;
      } catch (error) {
        errors.set(name, `${labelOf(name)}: ${messageOf(error)}`);
        // The value in use did not change: the slider shows it, the box
        // keeps what was typed so it can be corrected.
        const range = controls.get(name)?.range;
        const current = app.get_param(name);
        if (range) range.value = String(isLog(name) ? Math.log10(current) : current);
      }
    }
    pendingParams.clear();
    if (changed) redrawNow();
    else showErrors();
  }

  // At most one redraw per display frame. The first change in a frame is
  // drawn at once (no wait for the next frame: that wait would be most of
  // the latency); later ones in the same frame are coalesced into one redraw
  // at the next animation frame.
  let drawnThisFrame = false;

  function onAnimationFrame() {
    frameRequested = false;
    drawnThisFrame = false;
    if (pendingParams.size > 0 || settingsChanged) {
      drawnThisFrame = true;
      applyChanges();
      requestFrame();
    }
  }

  function requestFrame() {
    if (!frameRequested) {
      frameRequested = true;
      requestAnimationFrame(onAnimationFrame);
    }
  }

  function schedule() {
    if (drawnThisFrame) {
      requestFrame();
      return;
    }
    drawnThisFrame = true;
    applyChanges();
    requestFrame();
  }

  function queueParam(name, value) {
    pendingParams.set(name, value);
    if (name === "kt") {
      ktMoved.hidden = false;
    }
    schedule();
  }

  /** Puts every control back in line with the App's values. */
  function syncControls() {
    for (const [name, pair] of controls) {
      const value = app.get_param(name);
      if (pair.range) pair.range.value = String(isLog(name) ? Math.log10(value) : value);
      if (pair.number) pair.number.value = formatValue(name, value);
    }
    for (const name of [...errors.keys()]) if (name !== "run") errors.delete(name);
    ktMoved.hidden = true;
  }

  for (const [name, pair] of controls) {
    pair.range?.addEventListener("input", () => {
      const position = Number(pair.range.value);
      const value = isLog(name) ? 10 ** position : position;
      if (pair.number) pair.number.value = formatValue(name, value);
      queueParam(name, value);
    });
    pair.number?.addEventListener("input", () => {
      const text = pair.number.value.trim();
      const value = Number(text);
      if (text === "" || !Number.isFinite(value)) {
        errors.set(name, `${labelOf(name)}: "${pair.number.value}" is not a number`);
        showErrors();
        return;
      }
      // The slider follows as far as it can; the App decides what is allowed.
      if (pair.range) pair.range.value = String(isLog(name) ? Math.log10(Math.max(value, 1e-300)) : value);
      queueParam(name, value);
    });
  }

  for (const button of document.querySelectorAll("button[data-preset]")) {
    button.addEventListener("click", () => {
      app.load_preset(button.dataset.preset);
      presetNote.hidden = button.dataset.preset !== "trial-a";
      pendingParams.clear();
      syncControls();
      settingsChanged = true;
      schedule();
    });
  }

  const integrator = document.getElementById("integrator");
  const controller = document.getElementById("controller");
  const baseline = document.getElementById("baseline");
  const applySettings = () => {
    app.set_integrator(integrator.value);
    app.set_controller(controller.value);
    app.set_show_baseline(baseline.checked);
    settingsChanged = true;
    schedule();
  };
  integrator.addEventListener("change", applySettings);
  controller.addEventListener("change", applySettings);
  baseline.addEventListener("change", applySettings);

  document.getElementById("reset").addEventListener("click", () => {
    app.load_preset("trial-b");
    app.set_param("t_end", 5);
    integrator.value = "accurate";
    controller.value = "adaptive";
    baseline.checked = true;
    presetNote.hidden = true;
    pendingParams.clear();
    syncControls();
    applySettings();
  });

  // Canvas sizes follow the layout: when the plots' box changes size (window
  // resize, zoom, phone rotation), the App re-reads the sizes on the next
  // redraw. Zoom also changes devicePixelRatio, which resizes the box.
  new ResizeObserver(() => {
    app.invalidate_layout();
    settingsChanged = true;
    schedule();
  }).observe(document.querySelector(".plots"));

  // For the end-to-end test and the page benchmark (see e2e/).
  window.forcetrack = { app, redrawNow, memoryBytes: memory_bytes, firstPlotMs: null, frames: 0 };

  app.set_show_baseline(baseline.checked);
  syncControls();
  performance.mark("forcetrack:app-ready");
  redrawNow();
  performance.mark("forcetrack:first-plot");
  statusBox.hidden = true;
}

start().catch((error) => {
  statusBox.hidden = false;
  statusBox.textContent = `The page failed to start: ${messageOf(error)}`;
  statusBox.classList.add("failed");
});
