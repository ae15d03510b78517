// @ts-check
// Pinned runs: copies of the current Run kept to compare with it. Each is a
// Run handle (its data stays in wasm; unpinning frees it), drawn by the
// Figure over the current run in its own overlay slot (colour and dash), and
// listed in `#pinned` (the overlays' legend: what differs from the current
// run) and in a table of metrics beside the current run's. The oldest pin
// goes when a new one does not fit.
import { formatMetric, noiseFloors } from "./metrics.js";
import { labelNodes } from "./cursor.js";

/** @typedef {import("./pkg/forcetrack_web.js").Run} Run */
/** @typedef {import("./pkg/forcetrack_web.js").Figure} Figure */
/** @typedef {import("./metrics.js").Floors} Floors */
/** A row of Figure.overlay_styles(). @typedef {{ colour: string, colour_on_dark?: string, dash: number[] }} OverlayStyle */
/** A row of Run.metric_specs(). @typedef {{ name: string, unit: string, meaning: string }} MetricSpec */
/** A Run's metrics (Run.metrics()): `null` for one that does not exist. @typedef {Record<string, number | null>} Metrics */
/**
 * A pin's legend entry and table heading (nodesOf).
 * @typedef {{ item: HTMLLIElement, name: HTMLSpanElement, unpin: HTMLButtonElement, csv: HTMLButtonElement, heading: HTMLTableCellElement, headingName: HTMLSpanElement }} PinNodes
 */
/**
 * A pinned run: its Run handle, overlay slot, metrics, name and nodes.
 * @typedef {{ run: Run, slot: number, metrics: Metrics, floors: Floors, label: string | null, title: string, nodes: PinNodes | null }} Pin
 */

const SVG = "http://www.w3.org/2000/svg";

/**
 * A short line drawn as an overlay slot's curves are (colour and dash), for
 * a legend: one whole period of its dash.
 * @param {SVGElement} line
 */
function recolour(line) {
  const dark = document.documentElement.dataset.view === "dark";
  line.setAttribute("stroke", (dark ? line.dataset.onDark : line.dataset.onLight) ?? "");
}

/** After a change of view: every swatch in the colour its overlay is drawn in. */
export function recolourSwatches() {
  for (const line of document.querySelectorAll(/** @type {"line"} */ (".overlay-swatch line"))) recolour(line);
}

/**
 * A legend's swatch of an overlay slot: `style`, a row of Figure.overlay_styles().
 * @param {OverlayStyle} style
 */
export function overlaySwatch(style) {
  // Two periods of the dash in a fixed width, so that a long dash (slot 0's
  // 21 on, 18 off) does not read as a solid line; the pattern's proportions
  // are kept, its length scaled.
  const period = style.dash.reduce((sum, length) => sum + length, 0);
  const width = "36";
  const scale = period > 0 ? 36 / (2 * period) : 1;
  const svg = document.createElementNS(SVG, "svg");
  svg.setAttribute("class", "overlay-swatch");
  svg.setAttribute("width", width);
  svg.setAttribute("height", "10");
  svg.setAttribute("aria-hidden", "true");
  const line = document.createElementNS(SVG, "line");
  for (const [name, value] of /** @type {[string, string | number][]} */ ([["x1", 0], ["y1", 5], ["x2", width], ["y2", 5]])) line.setAttribute(name, String(value));
  // The dark view draws overlays lighter (Figure.overlay_styles' colour_on_dark).
  line.dataset.onLight = style.colour;
  line.dataset.onDark = style.colour_on_dark ?? style.colour;
  recolour(line);
  line.setAttribute("stroke-width", "2");
  line.setAttribute("stroke-dasharray", style.dash.map((length) => (length * scale).toFixed(2)).join(" "));
  svg.append(line);
  return svg;
}

export class PinnedRuns {
  /**
   * `figure`: the page's Figure; pins use its overlay slots 0 to `slots` − 1
   * (`styles`: Figure.overlay_styles()). `metricSpecs`: Run.metric_specs().
   * `labelOf(name)`: the nodes naming a metric (cloned from the metrics
   * strip). `shown()`: the Run on screen, the one "Pin this run" copies.
   * `onChange()`: the figure needs a redraw (nothing to simulate).
   * `onDownload(run)`: offers a pinned run's CSV (its button in the legend).
   * @param {{ list: HTMLElement, pinButton: HTMLButtonElement, unpinAllButton: HTMLButtonElement, table: HTMLTableElement,
   *   figure: Figure, slots: number, styles: OverlayStyle[], metricSpecs: MetricSpec[], labelOf: (name: string) => Node[],
   *   shown: () => Run, onChange: () => void, onDownload: (run: Run) => void }} parts
   */
  constructor({ list, pinButton, unpinAllButton, table, figure, slots, styles, metricSpecs, labelOf, shown, onChange, onDownload }) {
    this.list = list;
    this.pinButton = pinButton;
    this.unpinAllButton = unpinAllButton;
    this.table = table;
    this.figure = figure;
    this.slots = slots;
    this.styles = styles;
    this.metricSpecs = metricSpecs;
    this.labelOf = labelOf;
    this.onChange = onChange;
    this.onDownload = onDownload;
    /** Oldest first (`floors`: noiseFloors of the run). @type {Pin[]} */
    this.pins = [];
    /** The Run the pins are drawn over and named against (the one on screen). @type {Run | null} */
    this.current = null;
    /** @type {HTMLTableCellElement[]} */
    this.currentCells = [];
    pinButton.addEventListener("click", () => {
      const run = shown();
      if (!run.is_empty()) this.pin(run);
    });
    unpinAllButton.addEventListener("click", () => this.unpinAll());
    this.render();
  }

  /** The pinned Run handles, oldest first (for the end-to-end test). */
  runs() {
    return this.pins.map((pin) => pin.run);
  }

  /**
   * Keeps a copy of `run`; when all slots are taken, the oldest pin goes first.
   * @param {Run} run
   */
  pin(run) {
    if (this.pins.length >= this.slots) this.remove(this.pins[0]);
    const taken = new Set(this.pins.map((pin) => pin.slot));
    const slot = [...Array(this.slots).keys()].find((s) => !taken.has(s)) ?? 0;
    const copy = run.copy();
    this.figure.set_overlay(slot, copy);
    this.pins.push({ run: copy, slot, metrics: /** @type {Metrics} */ (copy.metrics()), floors: noiseFloors(copy), label: "", title: "", nodes: null });
    this.changed();
  }

  /** @param {Pin} pin */
  unpin(pin) {
    const next = this.pins[this.pins.indexOf(pin) + 1] ?? this.pins.at(-2);
    this.remove(pin);
    this.changed();
    // The focused button is gone: keyboard users go on from the next one.
    (next?.nodes?.unpin ?? this.pinButton).focus();
  }

  unpinAll() {
    this.clear();
    this.pinButton.focus();
  }

  /** Unpins every run (focus stays where it is). */
  clear() {
    for (const pin of [...this.pins]) this.remove(pin);
    this.changed();
  }

  /**
   * A new frame shows `current`: name the pins by what differs from it and
   * refresh its column of the table (the pins' columns never change).
   * @param {Run} current
   */
  update(current) {
    this.current = current;
    this.relabel();
    this.fillCurrent();
  }

  /** @param {Pin} pin */
  remove(pin) {
    this.pins.splice(this.pins.indexOf(pin), 1);
    this.figure.clear_overlay(pin.slot);
    pin.run.free();
  }

  changed() {
    this.render();
    this.onChange();
  }

  /** Names each pin (its legend entry and column) by what differs from the current run. */
  relabel() {
    for (const pin of this.pins) {
      const label = this.current ? pin.run.difference_label(this.current) : "";
      if (label === pin.label) continue;
      const description = this.current ? pin.run.describe_difference_from(this.current) : "";
      pin.label = label;
      // The key of an exported figure names it too (the legend is not in the canvas).
      this.figure.set_overlay_label(pin.slot, `pinned: ${label}`);
      pin.title = description
        ? `pinned run, made with ${description}`
        : "pinned run, made with the same inputs as the current run";
      if (!pin.nodes) continue;
      const { item, name, unpin, csv, heading, headingName } = pin.nodes;
      // The symbols as the page writes them (B<sub>t</sub>); the plain label in data-label.
      name.replaceChildren(...labelNodes(label));
      name.dataset.label = label;
      item.title = pin.title;
      unpin.setAttribute("aria-label", `unpin the run with ${label}`);
      csv.setAttribute("aria-label", `download the CSV of the run with ${label}`);
      headingName.replaceChildren(...labelNodes(label));
      heading.title = pin.title;
    }
  }

  /** Rebuilds the list and the table from the pins (after a pin or an unpin). */
  render() {
    const nodes = this.pins.map((pin) => (pin.nodes = this.nodesOf(pin)));
    this.relabel();
    this.unpinAllButton.hidden = this.pins.length === 0;
    this.list.replaceChildren(...nodes.map((pinNodes) => pinNodes.item));
    this.table.hidden = this.pins.length === 0;
    const head = document.createElement("tr");
    head.append(this.cell("th", "metric"), this.cell("th", "current run"), ...nodes.map((pinNodes) => pinNodes.heading));
    for (const th of /** @type {HTMLCollectionOf<HTMLTableCellElement>} */ (head.children)) th.scope = "col";
    const rows = this.metricSpecs.map((spec) => {
      const row = document.createElement("tr");
      const name = this.cell("th", "");
      name.scope = "row";
      name.title = spec.meaning;
      name.append(...this.labelOf(spec.name));
      if (spec.unit) name.append(document.createTextNode(` (${spec.unit})`));
      row.append(name, this.valueCell(spec, "current", null));
      for (const pin of this.pins) row.append(this.valueCell(spec, `slot-${pin.slot}`, pin.metrics[spec.name], pin.floors));
      return row;
    });
    /** @type {HTMLTableSectionElement} */ (this.table.tHead).replaceChildren(head);
    this.table.tBodies[0].replaceChildren(...rows);
    this.currentCells = [...this.table.querySelectorAll(/** @type {"td"} */ ('td[data-run="current"]'))];
    this.fillCurrent();
  }

  /**
   * A pin's legend entry (`li`, with its unpin button) and table heading, named by `relabel`.
   * @param {Pin} pin
   * @returns {PinNodes}
   */
  nodesOf(pin) {
    const item = document.createElement("li");
    item.className = "overlay-key";
    item.dataset.slot = String(pin.slot);
    const name = this.cell("span", pin.label);
    name.className = "pin-label";
    const unpin = this.cell("button", "×");
    unpin.type = "button";
    unpin.className = "unpin";
    unpin.addEventListener("click", () => this.unpin(pin));
    // The pinned run's trace as `forcetrack simulate` writes it.
    const csv = this.cell("button", "CSV");
    csv.type = "button";
    csv.className = "pin-csv";
    csv.title = "Download this pinned run as CSV (the CLI's columns)";
    csv.addEventListener("click", () => this.onDownload(pin.run));
    item.append(overlaySwatch(this.styles[pin.slot]), name, csv, unpin);
    const heading = this.cell("th", "");
    const headingName = this.cell("span", pin.label);
    heading.append(overlaySwatch(this.styles[pin.slot]), headingName);
    // Named afresh by `relabel`.
    pin.label = null;
    return { item, name, unpin, csv, heading, headingName };
  }

  /**
   * @template {keyof HTMLElementTagNameMap} K
   * @param {K} tag
   * @param {string | null} text
   * @returns {HTMLElementTagNameMap[K]}
   */
  cell(tag, text) {
    const cell = document.createElement(tag);
    cell.textContent = text;
    return cell;
  }

  /**
   * @param {MetricSpec} spec
   * @param {string} column
   * @param {number | null | undefined} value
   * @param {Floors} [floors]
   */
  valueCell(spec, column, value, floors) {
    const td = document.createElement("td");
    td.dataset.metric = spec.name;
    td.dataset.run = column;
    this.fill(td, spec, value ?? null, floors);
    return td;
  }

  /**
   * `floors`: noiseFloors of the cell's run.
   * @param {HTMLTableCellElement} td
   * @param {MetricSpec} spec
   * @param {number | null} value
   * @param {Floors} [floors]
   */
  fill(td, spec, value, floors) {
    // The exact number, for the test's comparison with Run.metrics().
    td.dataset.value = value === null ? "" : String(value);
    td.textContent = formatMetric(spec.name, value, "", floors); // the unit is in the row's name
  }

  /** The current run's column (the only one that changes from frame to frame). */
  fillCurrent() {
    if (!this.current || this.currentCells.length === 0) return;
    const metrics = /** @type {Metrics} */ (this.current.metrics());
    const floors = noiseFloors(this.current);
    this.metricSpecs.forEach((spec, i) => this.fill(this.currentCells[i], spec, metrics[spec.name] ?? null, floors));
  }
}
