// @ts-check
// The gain map panel: a 64 × 64 map of the plane of two slider parameters
// (#map-x, #map-y) coloured by a metric (#map-metric), computed by Web
// Workers (map-worker.js, one wasm instance each, started once) from the
// page's current setting, coarse to fine (8 × 8, 16 × 16, 32 × 32, 64 × 64:
// a coarse cell is the fine cell at its block's lower-left corner, painted
// over its block, and each level computes only the cells not known yet).
//
// Every request has a generation number; workers drop a job as soon as a
// newer one arrives and this panel drops every result of another
// generation, so two maps never race and a stale cell is never painted.
// A metric or colour-scale change only repaints. Hover or the arrow keys
// read a cell out; a click or Enter loads it into the sliders (`onLoad`).
import { ColourScale, FAILED_RGB, MapAxis, MapPainter, NO_VALUE_RGB, PENDING_RGB, formatNumber } from "./map-draw.js";
import { colourRange } from "./ticks.js";
import { labelNodes, symbolNodes } from "./cursor.js";

/** @typedef {import("./pkg/forcetrack_web.js").Model} Model */
/** @typedef {typeof import("./pkg/forcetrack_web.js").GainMap} GainMapClass */
/** @typedef {import("./map-draw.js").Block} Block */
/** A row of Model.schema(): what the map uses of it. @typedef {{ name: string, symbol: string, meaning: string, unit: string, slider: boolean, min: number, max: number }} ParamSpec */
/** A row of Run.metric_specs(). @typedef {{ name: string, unit: string, meaning: string }} MetricSpec */
/** GainMap.axis(): an axis checked, `values` those of its cells. @typedef {{ name: string, lo: number, hi: number, log: boolean, values: Float64Array }} CheckedAxis */
/** A chosen range of an axis (null: the slider's). @typedef {{ lo: number, hi: number, log: boolean } | null} AxisRange */
/** The map's two axes. @typedef {"x" | "y"} Which */
/** The axes of the map requested (set by each request, before any cell is read). @typedef {{ x: MapAxis, y: MapAxis }} MapAxes */
/** A cell by its indices. @typedef {{ ix: number, iy: number }} Cell */
/**
 * A message of a map worker (map-worker.js): ready, a fatal error, or a chunk's results.
 * @typedef {{ ready?: boolean, fatal?: string, generation?: number, error?: string, failures: [number, string][], cells: Int32Array,
 *   metrics: Float64Array, x: Float64Array, y: Float64Array, chunkDone?: boolean }} WorkerMessage
 */

/** Cells per axis the map offers (a power of two: its levels nest); 64 by default. */
export const MAP_POINTS = [16, 32, 64, 128];
const DEFAULT_POINTS = 64;
/** What the link leaves out: the map as it first appears. */
const DEFAULTS = { x: "k", y: "bt", metric: "settling_time", colour: "linear" };

/**
 * The levels of a map of `points` cells per axis: 8, 16, … up to `points`.
 * @param {number} points
 */
function levelsOf(points) {
  const levels = [];
  for (let size = 8; size <= points; size *= 2) levels.push(size);
  return levels;
}
/**
 * A change of the map's inputs within this long of the one before (a slider
 * being dragged) holds the map until they have rested this long, ms: a map
 * restarted at every input of a drag never gets past its first cells, and
 * its worker takes the core the drawing needs (on two cores, 200 slider
 * inputs' 95th percentile read 9.7–14.6 ms with it running, 6.5–9.0 ms with
 * it stopped). A lone change starts the map at once.
 */
const REST_MS = 150;

/** Cell states. */
const PENDING = 0;
const DONE = 1;
const FAILED = 2;

/**
 * Names people read for the core's metric names (units come from Run.metric_specs()).
 * @type {Record<string, string | undefined>}
 */
const METRIC_LABELS = {
  contact_time: "contact time",
  settling_time: "settling time (±2 %)",
  peak_force: "peak force F_e",
  overshoot_pct: "overshoot",
  final_force_error: "final F_e − F_d",
  final_k_hat_error: "final k̂_e − k_e",
  iae: "IAE ∫|F_e − F_d| dt",
  peak_abs_f_in: "peak |F_in|",
  tracking_rms: "tracking RMS F_e − F_d",
  tracking_max: "largest |F_e − F_d| tracking",
};

/** What a missing value means, per metric. @type {Record<string, string | undefined>} */
const NO_VALUE = {
  contact_time: "no contact",
  settling_time: "not settled within T",
  final_k_hat_error: "no identifiable stiffness",
  tracking_rms: "F_d does not move, or T ends first",
  tracking_max: "F_d does not move, or T ends first",
};

/**
 * The cell indices of each level, coarse first, each cell once; `queue`
 * all of them in that order and `levelEnds` where each level ends in it.
 * @param {number} points
 */
function levelOrder(points) {
  const levelOf = new Int8Array(points * points).fill(-1);
  const cellsOf = levelsOf(points).map((size, level) => {
    const step = points / size;
    const cells = [];
    for (let iy = 0; iy < points; iy += step) {
      for (let ix = 0; ix < points; ix += step) {
        const cell = iy * points + ix;
        if (levelOf[cell] < 0) {
          levelOf[cell] = level;
          cells.push(cell);
        }
      }
    }
    return cells;
  });
  /** @type {number[]} */
  const levelEnds = [];
  for (const cells of cellsOf) levelEnds.push((levelEnds.at(-1) ?? 0) + cells.length);
  return { levelOf, cellsOf, queue: Int32Array.from(cellsOf.flat()), levelEnds };
}

/**
 * Chunks of cells a worker holds at once: one running, one waiting, so that
 * it never idles while the next chunk is on its way.
 */
const CHUNKS_IN_FLIGHT = 2;
/** Most cells in a chunk; fewer as the map nears its end (see sendChunk). */
const CHUNK_CELLS = 32;

/**
 * The map's workers, `max(2, hardwareConcurrency − 1)` (one on one core), started once (by
 * the panel, at its first request); each instantiates the page's compiled
 * wasm module (handed over by the panel). Two on two cores: the map is
 * computed while the controls rest (a drag of another slider holds it), so
 * the core the page's own drawing needs is free then (measured on two
 * cores, 64 × 64 at rtol 1e-9: one worker 2.04–2.41 s, two with the cells
 * split evenly 1.53–1.96 s, two taking chunks on demand 1.22–1.33 s).
 */
export function startMapWorkers() {
  const cores = navigator.hardwareConcurrency || 2;
  const count = cores < 2 ? 1 : Math.max(2, cores - 1);
  return Array.from({ length: count }, () => new Worker(new URL("./map-worker.js", import.meta.url), { type: "module" }));
}

export class GainMapPanel {
  /**
   * `startWorkers()`: startMapWorkers, called at the first request (after
   * the first plot: started before it, the workers' start-up took the
   * second core from the first plot's draw); `GainMap`: the wasm class (for its
   * axes); `wasmModule`: the compiled WebAssembly.Module the workers
   * instantiate; `model`: the page's Model;
   * `schema`: Model.schema(); `metricSpecs`: Run.metric_specs();
   * `onLoad(pairs)`: sets `[[name, value], …]` as a slider would;
   * `onStateChange()`: the map's part of the link changed (axes, ranges,
   * points, metric, colour scale).
   * @param {Document} root
   * @param {{ startWorkers: () => Worker[], GainMap: GainMapClass, wasmModule: WebAssembly.Module, model: Model, schema: ParamSpec[],
   *   metricSpecs: MetricSpec[], onLoad: (pairs: [string, number][]) => void, onStateChange?: () => void }} options
   */
  constructor(root, { startWorkers, GainMap, wasmModule, model, schema, metricSpecs, onLoad, onStateChange = () => {} }) {
    this.GainMap = GainMap;
    /** Values per cell in `this.metrics`, one per metric (the core's count). */
    this.perCell = GainMap.metrics_per_cell();
    this.model = model;
    this.onLoad = onLoad;
    this.onStateChange = onStateChange;
    this.specs = new Map(schema.map((spec) => [spec.name, spec]));
    this.metricSpecs = metricSpecs;
    this.canvas = /** @type {HTMLCanvasElement} */ (root.getElementById("gain-map"));
    this.xSelect = /** @type {HTMLSelectElement} */ (root.getElementById("map-x"));
    this.ySelect = /** @type {HTMLSelectElement} */ (root.getElementById("map-y"));
    this.metricSelect = /** @type {HTMLSelectElement} */ (root.getElementById("map-metric"));
    this.scaleSelect = /** @type {HTMLSelectElement} */ (root.getElementById("map-scale"));
    this.stats = /** @type {HTMLElement} */ (root.getElementById("map-stats"));
    this.progress = /** @type {HTMLProgressElement} */ (root.getElementById("map-progress"));
    this.readout = /** @type {HTMLElement} */ (root.getElementById("map-readout"));
    this.axisError = /** @type {HTMLElement} */ (root.getElementById("map-axis-error"));
    this.pointsSelect = /** @type {HTMLSelectElement} */ (root.getElementById("map-points"));
    /** @type {Record<Which, { lo: HTMLInputElement, hi: HTMLInputElement, spacing: HTMLSelectElement }>} */
    this.rangeInputs = /** @type {Record<Which, { lo: HTMLInputElement, hi: HTMLInputElement, spacing: HTMLSelectElement }>} */ (Object.fromEntries(["x", "y"].map((which) => [which, {
      lo: root.getElementById(`map-${which}-lo`),
      hi: root.getElementById(`map-${which}-hi`),
      spacing: root.getElementById(`map-${which}-spacing`),
    }])));
    /** Per axis: null (the slider's range and spacing) or `{lo, hi, log}` chosen in the range boxes or the link. */
    /** @type {Record<Which, AxisRange>} */
    this.ranges = { x: null, y: null };
    /** The axes' parameters of the map last requested (a select's value before it changed). */
    this.requestedAxes = { x: DEFAULTS.x, y: DEFAULTS.y };
    // All set by setPoints; given first so that their types are known.
    this.points = DEFAULT_POINTS;
    this.done = 0;
    /** @type {number[]} */
    this.levels = [];
    /** @type {ReturnType<typeof levelOrder> | null} */
    this.cellOrder = null;
    /** @type {MapPainter | undefined} */
    this.mapPainter = undefined;
    this.metrics = new Float64Array(0);
    this.state = new Uint8Array(0);
    this.reported = new Float64Array(0);
    this.setPoints(DEFAULT_POINTS);

    this.fillSelects(schema);
    this.generation = 0;
    this.key = null;
    /** The reason of each failed cell. @type {Map<number, string>} */
    this.failures = new Map();
    /** @type {Cell | null} */
    this.cursor = null; // {ix, iy}: hovered or moved to by the keys
    this.paintedLevel = -1;
    this.dropped = 0; // results of stale generations, dropped
    this.lastChangeAt = -Infinity; // when the map's inputs last changed
    /** @type {ReturnType<typeof setTimeout> | number} */
    this.restTimer = 0;
    this.held = false; // a map is held until the controls rest

    /** @type {Worker[]} */
    this.workers = [];
    // Set by each request (clear); given first so that their types are known.
    /** @type {MapAxes | undefined} */
    this.axes = undefined;
    /** @type {number | null} */
    this.firstMs = null;
    /** @type {number | null} */
    this.mapMs = null;
    /** @type {number[]} */
    this.doneByLevel = [];
    this.requestedAt = 0;
    this.requestedOnce = false;
    /** @type {{ generation: number, query: string, x: string, y: string, points: number } | undefined} */
    this.job = undefined;
    this.queued = 0;
    // Set by each paint; given first so that their types are known.
    /** @type {ColourScale | null} */
    this.colour = null;
    /** @type {Block[]} */
    this.failedBlocks = [];
    /** @type {Block[]} */
    this.noValueBlocks = [];
    this.everyRunFailed = false;
    this.startWorkers = () => {
      this.workers = startWorkers();
      for (const worker of this.workers) {
        worker.onmessage = (event) => this.receive(event.data, worker);
        worker.onerror = (event) => this.showProblem(`The map's worker failed: ${event.message}`);
        worker.postMessage({ wasmModule });
      }
    };

    this.listen();
    new ResizeObserver(([entry]) => {
      // Not shown yet (the panel appears after the first plot is painted): nothing to fit.
      if (entry.contentRect.width === 0 && !this.mapPainter) return;
      this.painter.resize();
      this.drawBase();
    }).observe(this.canvas);
  }

  /** @param {ParamSpec[]} schema */
  fillSelects(schema) {
    for (const spec of schema.filter((s) => s.slider)) {
      const what = `${spec.symbol} ${spec.meaning.split(/[,:]/)[0]}`;
      const text = spec.unit ? `${what} (${spec.unit})` : what;
      for (const select of [this.xSelect, this.ySelect]) {
        const option = new Option(text, spec.name);
        option.title = spec.meaning;
        select.add(option);
      }
    }
    this.xSelect.value = "k";
    this.ySelect.value = "bt";
    for (const spec of this.metricSpecs) {
      const option = new Option(`${METRIC_LABELS[spec.name] ?? spec.name} (${spec.unit})`, spec.name);
      option.title = spec.meaning;
      this.metricSelect.add(option);
    }
    this.metricSelect.value = DEFAULTS.metric;
    for (const points of MAP_POINTS) this.pointsSelect.add(new Option(`${points} × ${points}`, String(points)));
    this.pointsSelect.value = String(DEFAULT_POINTS);
    this.showRanges();
  }

  // The order and the painter are made at first use: the panel is built
  // before the first plot (the link sets its state), drawn after it.
  /** The cell indices of each level, coarse first (levelOrder). */
  get order() {
    this.cellOrder ??= levelOrder(this.points);
    return this.cellOrder;
  }

  get painter() {
    this.mapPainter ??= new MapPainter(this.canvas, this.points);
    return this.mapPainter;
  }

  /**
   * Cells per axis: the buffers, levels and image follow.
   * @param {number} points
   */
  setPoints(points) {
    // Every result on its way is of the old grid: dropped (a newer generation), and nothing painted.
    this.generation = (this.generation ?? 0) + 1;
    this.key = null;
    this.paintedLevel = -1;
    this.done = 0;
    this.points = points;
    this.levels = levelsOf(points);
    this.cellOrder = null;
    this.mapPainter?.setPoints(points);
    this.metrics = new Float64Array(points * points * this.perCell);
    this.state = new Uint8Array(points * points);
    this.reported = new Float64Array(points * points * 2); // the workers' x, y of each cell
    this.cursor = null;
    if (this.pointsSelect.options.length > 0) this.pointsSelect.value = String(points);
  }

  /** An axis as the workers and the link get it: `NAME`, or `NAME:LO:HI:lin|log` for a chosen range. */
  /** @param {Which} which */
  axisText(which) {
    const name = which === "x" ? this.x : this.y;
    const range = this.ranges[which];
    // The shorter of two spellings that both read back to the same double (1e-6, not 0.000001).
    const shortest = (/** @type {number} */ value) => [String(value), value.toExponential().replace("e+", "e")].reduce((a, b) => (b.length < a.length ? b : a));
    return range ? `${name}:${shortest(range.lo)}:${shortest(range.hi)}:${range.log ? "log" : "lin"}` : name;
  }

  /** The range boxes show each axis's range and spacing (the slider's unless one was chosen). */
  showRanges() {
    for (const which of /** @type {Which[]} */ (["x", "y"])) {
      const axis = /** @type {CheckedAxis} */ (this.GainMap.axis(this.axisText(which), 2));
      const inputs = this.rangeInputs[which];
      inputs.lo.value = String(axis.lo);
      inputs.hi.value = String(axis.hi);
      inputs.spacing.value = axis.log ? "log" : "lin";
    }
  }

  /**
   * Sets an axis's range from `text` (`NAME` or `NAME:LO:HI:lin|log`);
   * returns null, or what is wrong (the value and the allowed range), and
   * then changes nothing.
   * @param {Which} which
   * @param {string} text
   */
  setAxis(which, text) {
    let axis;
    try {
      axis = /** @type {CheckedAxis} */ (this.GainMap.axis(text, this.points));
    } catch (error) {
      return error instanceof Error ? error.message : String(error);
    }
    const select = which === "x" ? this.xSelect : this.ySelect;
    const other = which === "x" ? this.ySelect : this.xSelect;
    if (![...select.options].some((option) => option.value === axis.name)) return `map axis: ${axis.name} is not offered`;
    if (other.value === axis.name) return `map axis: ${axis.name} is already the other axis`;
    select.value = axis.name;
    this.ranges[which] = text.includes(":") ? { lo: axis.lo, hi: axis.hi, log: axis.log } : null;
    return null;
  }

  /** The map's part of the link: only what differs from the map as it first appears. */
  linkState() {
    /** @type {[string, string][]} */
    const state = [];
    for (const which of /** @type {Which[]} */ (["x", "y"])) {
      const text = this.axisText(which);
      if (text !== DEFAULTS[which]) state.push([`map_${which}`, text]);
    }
    if (this.points !== DEFAULT_POINTS) state.push(["map_points", String(this.points)]);
    if (this.metricSelect.value !== DEFAULTS.metric) state.push(["map_metric", this.metricSelect.value]);
    if (this.scaleSelect.value !== DEFAULTS.colour) state.push(["map_colour", this.scaleSelect.value]);
    return state;
  }

  /** The map as it first appears: K × B_t over the sliders' ranges, 64 × 64, settling time, linear colours. */
  resetLinkState() {
    this.xSelect.value = DEFAULTS.x;
    this.ySelect.value = DEFAULTS.y;
    this.ranges = { x: null, y: null };
    if (this.points !== DEFAULT_POINTS) this.setPoints(DEFAULT_POINTS);
    this.metricSelect.value = DEFAULTS.metric;
    this.scaleSelect.value = DEFAULTS.colour;
    this.showAxisError(null);
    this.showRanges();
  }

  /**
   * Applies the link's map keys (`map_x`, `map_y`, `map_points`,
   * `map_metric`, `map_colour`; a Map of key → text); returns a message for
   * each refused value (the rest apply).
   * @param {Map<string, string>} keys
   */
  applyLinkState(keys) {
    const refused = [];
    const clip = (/** @type {string} */ text) => (text.length > 40 ? `${text.slice(0, 40)}…` : text);
    if (keys.has("map_points")) {
      const text = /** @type {string} */ (keys.get("map_points"));
      if (MAP_POINTS.map(String).includes(text)) this.setPoints(Number(text));
      else refused.push(`map_points: '${clip(text)}' is not one of ${MAP_POINTS.join(", ")}`);
    }
    // y first when x would take y's parameter (a swap).
    /** @type {Which[]} */
    const order = keys.get("map_x")?.split(":")[0] === this.y ? ["y", "x"] : ["x", "y"];
    for (const which of order) {
      if (!keys.has(`map_${which}`)) continue;
      const why = this.setAxis(which, /** @type {string} */ (keys.get(`map_${which}`)));
      if (why) refused.push(`map_${which}: ${why}`);
    }
    for (const [key, select] of /** @type {[string, HTMLSelectElement][]} */ ([["map_metric", this.metricSelect], ["map_colour", this.scaleSelect]])) {
      if (!keys.has(key)) continue;
      const text = /** @type {string} */ (keys.get(key));
      if ([...select.options].some((option) => option.value === text)) select.value = text;
      else refused.push(`${key}: '${clip(text)}' is not one of ${[...select.options].map((o) => o.value).join(", ")}`);
    }
    this.showRanges();
    return refused;
  }

  listen() {
    /**
     * @param {HTMLSelectElement} changed
     * @param {HTMLSelectElement} other
     * @param {string} previous
     */
    const axisChanged = (changed, other, previous) => {
      // The same parameter on both axes: swap them. A new parameter is
      // mapped over its slider's range.
      if (changed.value === other.value) other.value = previous;
      this.ranges = { x: null, y: null };
      this.showRanges();
      this.showAxisError(null);
      this.update();
      this.onStateChange();
    };
    for (const which of /** @type {Which[]} */ (["x", "y"])) {
      const inputs = this.rangeInputs[which];
      const apply = () => {
        const name = which === "x" ? this.x : this.y;
        // An empty box (or one holding no number a double can: 1e400) is
        // said as such, not as the link's NAME:LO:HI syntax it would make.
        const empty = /** @type {[string, HTMLInputElement][]} */ ([["LO", inputs.lo], ["HI", inputs.hi]]).find(([, box]) => box.value.trim() === "");
        if (empty) {
          const spec = this.specs.get(name);
          const unit = spec?.unit ? ` ${spec.unit}` : "";
          this.showAxisError(`map ${which} axis, ${name}: its ${empty[0]} box holds no number ` +
            `(empty, or beyond what a double holds); allowed ${spec?.min} to ${spec?.max}${unit}`);
          return;
        }
        const text = `${name}:${inputs.lo.value.trim()}:${inputs.hi.value.trim()}:${inputs.spacing.value}`;
        const why = this.setAxis(which, text);
        this.showAxisError(why);
        if (why) return;
        this.update();
        this.onStateChange();
      };
      inputs.lo.addEventListener("change", apply);
      inputs.hi.addEventListener("change", apply);
      inputs.spacing.addEventListener("change", apply);
    }
    this.pointsSelect.addEventListener("change", () => {
      this.setPoints(Number(this.pointsSelect.value));
      this.update();
      this.onStateChange();
    });
    // The axes before a select changed: those of the map last requested.
    this.xSelect.addEventListener("change", () => axisChanged(this.xSelect, this.ySelect, this.requestedAxes.x));
    this.ySelect.addEventListener("change", () => axisChanged(this.ySelect, this.xSelect, this.requestedAxes.y));
    this.metricSelect.addEventListener("change", () => {
      this.paint();
      this.onStateChange();
    });
    this.scaleSelect.addEventListener("change", () => {
      this.paint();
      this.onStateChange();
    });

    const cellOfEvent = (/** @type {MouseEvent} */ event) => {
      const box = this.canvas.getBoundingClientRect();
      return this.painter.cellAt(event.clientX - box.left, event.clientY - box.top);
    };
    this.canvas.addEventListener("mousemove", (event) => this.moveCursor(cellOfEvent(event)));
    this.canvas.addEventListener("mouseleave", () => this.moveCursor(null));
    this.canvas.addEventListener("click", (event) => {
      const cell = cellOfEvent(event);
      if (cell) this.load(cell);
    });
    this.canvas.addEventListener("keydown", (event) => {
      /** @type {Record<string, [number, number] | undefined>} */
      const moves = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
      if (moves[event.key]) {
        event.preventDefault();
        const [dx, dy] = /** @type {[number, number]} */ (moves[event.key]);
        const step = event.shiftKey ? 8 : 1;
        const from = this.cursor ?? this.markerCell();
        const clamp = (/** @type {number} */ i) => Math.min(this.points - 1, Math.max(0, i));
        this.moveCursor({ ix: clamp(from.ix + dx * step), iy: clamp(from.iy + dy * step) });
      } else if ((event.key === "Enter" || event.key === " ") && this.cursor) {
        event.preventDefault();
        this.load(this.cursor);
      }
    });
    this.canvas.addEventListener("focus", () => {
      if (!this.cursor) this.moveCursor(this.markerCell());
    });
  }

  get x() {
    return this.xSelect.value;
  }

  get y() {
    return this.ySelect.value;
  }

  /** Call after any change of the Model: starts a new map if its inputs changed, else moves the marker. */
  update() {
    const base = new URLSearchParams(this.model.state_query());
    base.delete(this.x);
    base.delete(this.y);
    const key = `${this.axisText("x")}|${this.axisText("y")}|${this.points}|${base}`;
    if (key === this.key) {
      this.redraw();
      return;
    }
    const now = performance.now();
    const dragged = now - this.lastChangeAt < REST_MS;
    this.lastChangeAt = now;
    if (dragged) this.hold(key);
    else this.request(key);
  }

  /** Starts a new map at once (for the test and benchmark: also with unchanged inputs). */
  refresh() {
    this.key = null;
    this.lastChangeAt = -Infinity;
    this.update();
  }

  /**
   * A change during a drag: the map of the inputs before is taken off the
   * screen and its work stopped at once; the map of `key` is requested once
   * the inputs have not changed for REST_MS.
   * @param {string} key
   */
  hold(key) {
    if (!this.held) {
      this.clear(key);
      this.held = true;
      for (const worker of this.workers) worker.postMessage({ generation: this.generation, cancel: true });
      this.stats.textContent = "waiting for the controls to rest…";
    }
    this.key = key;
    clearTimeout(this.restTimer);
    this.restTimer = setTimeout(() => this.request(key), REST_MS);
  }

  /** @param {string} key */
  request(key) {
    this.clear(key);
    if (!this.requestedOnce) {
      performance.mark("forcetrack:map-first-request");
      this.startWorkers();
    }
    this.requestedOnce = true;
    this.requestedAt = performance.now();
    // One queue of the cells, coarse level first; each worker takes chunks
    // of it as it finishes the ones it has (a cell of the slow wedge costs
    // ten times another, so an even split left one worker running alone).
    this.job = {
      generation: this.generation, query: this.model.state_query(),
      x: this.axisText("x"), y: this.axisText("y"), points: this.points,
    };
    this.queued = 0;
    for (let i = 0; i < CHUNKS_IN_FLIGHT; i += 1) for (const worker of this.workers) this.sendChunk(worker);
    this.showProgress();
  }

  /**
   * Hands `worker` the next chunk of the queue, if any is left: at most
   * CHUNK_CELLS cells, fewer near the end (an eighth of what is left per
   * worker, at least 4) so that the workers finish together; never across
   * a level's end, so that a level is painted as soon as its last cell is in.
   * @param {Worker} worker
   */
  sendChunk(worker) {
    const { queue, levelEnds } = this.order;
    const left = queue.length - this.queued;
    if (left <= 0) return;
    // Some level ends after the cells sent: `left` > 0.
    const levelEnd = /** @type {number} */ (levelEnds.find((end) => end > this.queued));
    const size = Math.min(CHUNK_CELLS, Math.max(4, Math.ceil(left / (8 * this.workers.length))), levelEnd - this.queued);
    const cells = queue.slice(this.queued, this.queued + size);
    this.queued += size;
    worker.postMessage({ ...this.job, cells });
  }

  /**
   * A new generation for `key`, nothing of the previous map left on screen.
   * @param {string} key
   */
  clear(key) {
    clearTimeout(this.restTimer);
    this.held = false;
    this.stats.classList.remove("failed");
    this.key = key;
    this.requestedAxes = { x: this.x, y: this.y };
    this.generation += 1;
    this.firstMs = null;
    this.mapMs = null;
    this.state.fill(PENDING);
    this.metrics.fill(Number.NaN);
    this.failures.clear();
    this.done = 0;
    this.doneByLevel = this.levels.map(() => 0);
    this.paintedLevel = -1;
    this.axes = {
      x: this.axis(this.axisText("x")),
      y: this.axis(this.axisText("y")),
    };
    this.painter.setCells(new Uint8ClampedArray(this.points * this.points * 4).fill(PENDING_RGB[0]));
    this.stats.dataset.mapMs = "";
    this.stats.dataset.mapFirstMs = "";
    this.stats.dataset.mapLevel = "0";
    this.stats.dataset.mapCells = "0";
    this.stats.dataset.mapFailed = "0";
    this.stats.dataset.mapGeneration = String(this.generation);
    this.progress.value = 0;
    this.showReadout(); // nothing painted yet: not the cell of the map before
    this.drawBase();
  }

  /**
   * The finished map as CSV with the columns of `forcetrack sweep`
   * (`<x>,<y>,status,` then the metric names; rows y outer, x inner; a
   * failed cell's reason quoted, its metrics empty; `none` for no value),
   * or null while it is not complete.
   */
  csv() {
    if (!this.axes || this.done < this.points * this.points) return null;
    const lines = [[this.xSelect.value, this.ySelect.value, "status", ...this.metricSpecs.map((m) => m.name)].join(",")];
    for (let cell = 0; cell < this.points * this.points; cell += 1) {
      const values = [String(this.reported[2 * cell]), String(this.reported[2 * cell + 1])];
      if (this.state[cell] === FAILED) {
        values.push(`"${String(this.failures.get(cell)).replaceAll('"', '""')}"`, ...this.metricSpecs.map(() => ""));
      } else {
        values.push("ok");
        for (let m = 0; m < this.perCell; m += 1) {
          const value = this.metrics[cell * this.perCell + m];
          values.push(Number.isNaN(value) ? "none" : String(value));
        }
      }
      lines.push(values.join(","));
    }
    return `${lines.join("\n")}\n`;
  }

  /** @param {string} text */
  axis(text) {
    const axis = /** @type {CheckedAxis} */ (this.GainMap.axis(text, this.points));
    // The axis is checked: a parameter with a slider.
    const spec = /** @type {ParamSpec} */ (this.specs.get(axis.name));
    const label = spec.unit ? `${spec.symbol} (${spec.unit})` : spec.symbol;
    return new MapAxis([...axis.values], axis.log, label);
  }

  /** @param {string | null} why */
  showAxisError(why) {
    this.axisError.textContent = why ?? "";
    this.axisError.hidden = !why;
  }

  /**
   * @param {WorkerMessage} message
   * @param {Worker} worker
   */
  receive(message, worker) {
    if (message.ready) {
      performance.mark("forcetrack:map-worker-ready");
      return;
    }
    if (message.fatal) {
      this.showProblem(message.fatal);
      return;
    }
    if (message.generation !== this.generation) {
      this.dropped += 1;
      return;
    }
    if (message.error) {
      this.showProblem(`The map could not be computed: ${message.error}`);
      return;
    }
    const failed = new Map(message.failures);
    message.cells.forEach((cell, /** @type {number} */ k) => {
      this.metrics.set(message.metrics.subarray(k * this.perCell, (k + 1) * this.perCell), cell * this.perCell);
      this.reported[2 * cell] = message.x[k];
      this.reported[2 * cell + 1] = message.y[k];
      if (failed.has(cell)) {
        this.state[cell] = FAILED;
        this.failures.set(cell, /** @type {string} */ (failed.get(cell)));
      } else {
        this.state[cell] = DONE;
      }
      this.doneByLevel[this.order.levelOf[cell]] += 1;
    });
    this.done += message.cells.length;
    if (message.chunkDone) this.sendChunk(worker);
    let level = this.paintedLevel;
    while (level + 1 < this.levels.length && this.doneByLevel[level + 1] === this.order.cellsOf[level + 1].length) level += 1;
    if (level > this.paintedLevel) {
      this.paintedLevel = level;
      const elapsed = performance.now() - this.requestedAt;
      if (this.firstMs === null) this.firstMs = elapsed;
      if (level === this.levels.length - 1) this.mapMs = elapsed;
      this.stats.dataset.mapLevel = String(this.levels[level]);
      this.paint();
    }
    this.showProgress();
  }

  showProgress() {
    const total = this.points * this.points;
    this.progress.max = total;
    this.progress.value = this.done;
    const failed = this.failures.size;
    this.stats.dataset.mapCells = String(this.done);
    this.stats.dataset.mapFailed = String(failed);
    if (this.firstMs !== null) this.stats.dataset.mapFirstMs = this.firstMs.toFixed(1);
    if (this.mapMs !== null) this.stats.dataset.mapMs = this.mapMs.toFixed(1);
    const level = this.paintedLevel >= 0 ? `${this.levels[this.paintedLevel]} × ${this.levels[this.paintedLevel]}` : "nothing yet";
    const timing = this.mapMs !== null
      ? `done in ${this.mapMs.toFixed(0)} ms (first coarse map ${/** @type {number} */ (this.firstMs).toFixed(0)} ms)`
      : `computing… showing ${level}`;
    this.stats.textContent = `${this.done} of ${total} cells, ${failed} failed · ${timing} · ${this.workers.length} worker${this.workers.length > 1 ? "s" : ""}`;
  }

  /** @param {string} text */
  showProblem(text) {
    this.stats.textContent = text;
    this.stats.classList.add("failed");
  }

  /** The metric shown, and its index among a cell's values. */
  metric() {
    const name = this.metricSelect.value;
    const index = this.metricSpecs.findIndex((spec) => spec.name === name);
    return { name, index, unit: this.metricSpecs[index].unit };
  }

  /**
   * The block of cells painted with the value of `cell` at the level shown: its lower-left cell and size.
   * @param {Cell} cell
   */
  blockOf({ ix, iy }) {
    const size = this.paintedLevel >= 0 ? this.points / this.levels[this.paintedLevel] : 1;
    return { ix: ix - (ix % size), iy: iy - (iy % size), size };
  }

  /**
   * A cell's value of the shown metric: a number, or null (none or failed).
   * @param {number} cell
   * @param {number} index
   */
  valueOf(cell, index) {
    const value = this.metrics[cell * this.perCell + index];
    return Number.isFinite(value) ? value : null;
  }

  /** Builds the image of the level shown (once per refinement or metric/scale change), then redraws. */
  paint() {
    // The readout follows what is painted (new values, another metric), not the map before.
    this.showReadout();
    if (this.paintedLevel < 0) {
      this.drawBase();
      return;
    }
    const size = this.points / this.levels[this.paintedLevel];
    const { name, index, unit } = this.metric();
    const shown = [];
    for (let iy = 0; iy < this.points; iy += size) {
      for (let ix = 0; ix < this.points; ix += size) {
        const cell = iy * this.points + ix;
        shown.push(this.state[cell] === DONE ? this.metrics[cell * this.perCell + index] : null);
      }
    }
    // Over the finite values; ±∞ cells are painted at the scale's ends, and
    // one value (all cells equal, or a few ulps apart) is a scale of its own.
    const range = colourRange(shown);
    const label = `${METRIC_LABELS[name] ?? name} (${unit})`;
    const colour = range ? new ColourScale(range.lo, range.hi, this.scaleSelect.value === "log", label) : null;
    const rgba = new Uint8ClampedArray(this.points * this.points * 4);
    this.failedBlocks = [];
    this.noValueBlocks = [];
    for (let iy = 0; iy < this.points; iy += size) {
      for (let ix = 0; ix < this.points; ix += size) {
        const cell = iy * this.points + ix;
        const value = this.metrics[cell * this.perCell + index];
        let rgb = PENDING_RGB;
        if (this.state[cell] === FAILED) {
          rgb = FAILED_RGB;
          this.failedBlocks.push([ix, iy, size]);
        } else if (Number.isNaN(value) || !colour) {
          rgb = NO_VALUE_RGB;
          this.noValueBlocks.push([ix, iy, size]);
        } else {
          rgb = colour.rgb(value);
        }
        for (let dy = 0; dy < size; dy += 1) {
          const row = this.points - 1 - (iy + dy);
          for (let dx = 0; dx < size; dx += 1) {
            const p = 4 * (row * this.points + ix + dx);
            rgba[p] = rgb[0];
            rgba[p + 1] = rgb[1];
            rgba[p + 2] = rgb[2];
            rgba[p + 3] = 255;
          }
        }
      }
    }
    this.colour = colour;
    this.everyRunFailed = shown.every((value) => value === null) && this.failedBlocks.length > 0;
    this.painter.setCells(rgba);
    this.canvas.dataset.scale = colour?.log ? "log" : "linear";
    this.scaleSelect.title = colour?.refusedLog ? "log scale needs positive values: shown linear" : "";
    this.drawBase();
  }

  /** The cell nearest to the current setting. */
  markerCell() {
    /**
     * @param {number[]} values
     * @param {number} value
     */
    const nearest = (values, value) => {
      let best = 0;
      values.forEach((v, i) => {
        if (Math.abs(v - value) < Math.abs(values[best] - value)) best = i;
      });
      return best;
    };
    return {
      // The axes' values are arrays (axis).
      ix: nearest(/** @type {number[]} */ (/** @type {MapAxes} */ (this.axes).x.values), this.model.get_param(this.x)),
      iy: nearest(/** @type {number[]} */ (/** @type {MapAxes} */ (this.axes).y.values), this.model.get_param(this.y)),
    };
  }

  /** Redraws the base layer (cells, patterns, axes, colour bar), then the marker and cursor. */
  drawBase() {
    if (!this.axes || this.painter.width === 0) return;
    const painted = this.paintedLevel >= 0;
    this.painter.drawBase({
      x: this.axes.x,
      y: this.axes.y,
      colour: painted ? this.colour : null,
      failed: painted ? this.failedBlocks : [],
      noValue: painted ? this.noValueBlocks : [],
      message: !painted ? "computing…"
        : this.colour ? null
          : this.everyRunFailed ? "every run failed: hover a cell for why" : "no cell has a finite value of this metric",
    });
    this.redraw();
  }

  /** Draws the base layer with the marker and cursor over it (nothing else redrawn). */
  redraw() {
    if (!this.axes || this.painter.width === 0) return;
    const marker = { x: this.model.get_param(this.x), y: this.model.get_param(this.y) };
    this.painter.draw(marker, this.cursor && this.paintedLevel >= 0 ? this.blockOf(this.cursor) : null);
  }

  /** @param {Cell | null} cell */
  moveCursor(cell) {
    this.cursor = cell;
    this.showReadout();
    this.redraw();
  }

  /** The readout of the cell under the cursor: its two values, the metric, its status. */
  showReadout() {
    if (!this.cursor || this.paintedLevel < 0) {
      const hint = "Hover over the map (or focus it and use the arrow keys) to read a cell; click or Enter loads it.";
      if (this.readout.textContent !== hint) this.readout.textContent = hint;
      return;
    }
    const block = this.blockOf(this.cursor);
    const cell = block.iy * this.points + block.ix;
    const { name, index, unit } = this.metric();
    // The symbols as the controls write them (<sub>); a failure's reason as it is.
    /**
     * @param {string} param
     * @param {number} value
     */
    const describe = (param, value) => {
      const spec = /** @type {ParamSpec} */ (this.specs.get(param));
      return [...symbolNodes(spec.symbol), ` = ${formatNumber(value, 5)}${spec.unit ? ` ${spec.unit}` : ""}`];
    };
    const label = labelNodes(METRIC_LABELS[name] ?? name);
    let status;
    if (this.state[cell] === FAILED) status = [`run failed: ${this.failures.get(cell)}`];
    else {
      const value = this.metrics[cell * this.perCell + index];
      const written = value === Infinity ? "+∞" : value === -Infinity ? "−∞" : formatNumber(value, 4);
      status = Number.isNaN(value)
        ? [...label, `: none (${NO_VALUE[name] ?? "no value"})`]
        : [...label, ` ${written} ${unit}`];
      status.push(" (run ok)");
    }
    const coarse = block.size > 1 ? ` (coarse: this value covers ${block.size} × ${block.size} cells)` : "";
    this.readout.replaceChildren(
      ...describe(this.x, /** @type {MapAxes} */ (this.axes).x.values[block.ix]), ", ", ...describe(this.y, /** @type {MapAxes} */ (this.axes).y.values[block.iy]),
      " → ", ...status, coarse,
    );
  }

  /** Loads a cell's two values into the sliders (the value its block is painted with). */
  /** @param {Cell} cell */
  load(cell) {
    if (this.paintedLevel < 0) return;
    const block = this.blockOf(cell);
    this.moveCursor(cell);
    this.onLoad([
      [this.x, /** @type {MapAxes} */ (this.axes).x.values[block.ix]],
      [this.y, /** @type {MapAxes} */ (this.axes).y.values[block.iy]],
    ]);
  }

  /**
   * For the tests: what is known of cell (ix, iy).
   * @param {number} ix
   * @param {number} iy
   */
  cell(ix, iy) {
    const cell = iy * this.points + ix;
    /** @type {Record<string, number | null>} */
    const metrics = {};
    this.metricSpecs.forEach((spec, i) => {
      metrics[spec.name] = this.valueOf(cell, i);
    });
    return {
      x: /** @type {MapAxes} */ (this.axes).x.values[ix],
      y: /** @type {MapAxes} */ (this.axes).y.values[iy],
      reportedX: this.reported[2 * cell],
      reportedY: this.reported[2 * cell + 1],
      state: ["pending", "ok", "failed"][this.state[cell]],
      failure: this.failures.get(cell) ?? null,
      metrics,
    };
  }

  /**
   * For the tests: a cell's centre in page coordinates.
   * @param {number} ix
   * @param {number} iy
   */
  pagePointOf(ix, iy) {
    const box = this.canvas.getBoundingClientRect();
    const { x, y } = this.painter.centreOf(ix, iy);
    return { x: box.left + x, y: box.top + y };
  }
}
