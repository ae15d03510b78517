// Pinned runs: copies of the current Run kept to compare with it. Each is a
// Run handle (its data stays in wasm; unpinning frees it), drawn by the
// Figure over the current run in its own overlay slot (colour and dash), and
// listed in `#pinned` (the overlays' legend: what differs from the current
// run) and in a table of metrics beside the current run's. The oldest pin
// goes when a new one does not fit.
import { formatMetric } from "./metrics.js";

const SVG = "http://www.w3.org/2000/svg";

/** A short line drawn as an overlay slot's curves are (colour and dash), for a legend. */
export function overlaySwatch(style) {
  const svg = document.createElementNS(SVG, "svg");
  svg.setAttribute("class", "swatch");
  svg.setAttribute("width", "32");
  svg.setAttribute("height", "10");
  svg.setAttribute("aria-hidden", "true");
  const line = document.createElementNS(SVG, "line");
  for (const [name, value] of [["x1", 0], ["y1", 5], ["x2", 32], ["y2", 5]]) line.setAttribute(name, String(value));
  line.setAttribute("stroke", style.colour);
  line.setAttribute("stroke-width", "2");
  line.setAttribute("stroke-dasharray", style.dash.join(" "));
  svg.append(line);
  return svg;
}

export class PinnedRuns {
  /**
   * `figure`: the page's Figure; pins use its overlay slots 0 to `slots` − 1
   * (`styles`: Figure.overlay_styles()). `metricSpecs`: Run.metric_specs().
   * `labelOf(name)`: the nodes naming a metric (cloned from the metrics
   * strip). `onChange()`: the figure needs a redraw (nothing to simulate).
   */
  constructor({ list, pinButton, unpinAllButton, table, figure, slots, styles, metricSpecs, labelOf, onChange }) {
    Object.assign(this, { list, table, figure, slots, styles, metricSpecs, labelOf, onChange });
    /** Oldest first: `{ run, slot, metrics, label, title }`. */
    this.pins = [];
    this.current = null;
    this.currentCells = [];
    pinButton.addEventListener("click", () => {
      if (this.current && !this.current.is_empty()) this.pin(this.current);
    });
    this.unpinAllButton = unpinAllButton;
    unpinAllButton.addEventListener("click", () => this.unpinAll());
    this.render();
  }

  /** The pinned Run handles, oldest first (for the end-to-end test). */
  runs() {
    return this.pins.map((pin) => pin.run);
  }

  /** Keeps a copy of `run`; when all slots are taken, the oldest pin goes first. */
  pin(run) {
    if (this.pins.length >= this.slots) this.remove(this.pins[0]);
    const taken = new Set(this.pins.map((pin) => pin.slot));
    const slot = [...Array(this.slots).keys()].find((s) => !taken.has(s));
    const copy = run.copy();
    this.figure.set_overlay(slot, copy);
    this.pins.push({ run: copy, slot, metrics: copy.metrics(), label: null, title: "" });
    this.changed();
  }

  unpin(pin) {
    this.remove(pin);
    this.changed();
  }

  unpinAll() {
    for (const pin of [...this.pins]) this.remove(pin);
    this.changed();
  }

  /**
   * The current run changed (a new frame): re-label the pins by what differs
   * from it and refresh its column of the table.
   */
  update(current) {
    this.current = current;
    if (this.relabel()) this.render();
    else this.fillCurrent();
  }

  /** Names each pin by what differs from the current run; true if a name changed. */
  relabel() {
    let relabelled = false;
    for (const pin of this.pins) {
      const label = this.current ? pin.run.difference_label(this.current) : "";
      if (label !== pin.label) {
        pin.label = label;
        const description = this.current ? pin.run.describe_difference_from(this.current) : "";
        pin.title = description
          ? `pinned run, made with ${description}`
          : "pinned run, made with the same inputs as the current run";
        relabelled = true;
      }
    }
    return relabelled;
  }

  remove(pin) {
    this.pins.splice(this.pins.indexOf(pin), 1);
    this.figure.clear_overlay(pin.slot);
    pin.run.free();
  }

  changed() {
    this.relabel();
    this.render();
    this.onChange();
  }

  /** Rebuilds the list and the table from the pins (a pin or unpin, or new labels). */
  render() {
    this.unpinAllButton.hidden = this.pins.length === 0;
    this.list.replaceChildren(...this.pins.map((pin) => this.item(pin)));
    this.table.hidden = this.pins.length === 0;
    this.currentCells = [];
    if (this.pins.length === 0) return;
    const head = document.createElement("tr");
    head.append(this.cell("th", "metric"), this.cell("th", "current run"));
    for (const pin of this.pins) {
      const th = this.cell("th", "");
      th.append(overlaySwatch(this.styles[pin.slot]), document.createTextNode(pin.label ?? ""));
      th.title = pin.title;
      head.append(th);
    }
    for (const th of head.children) th.scope = "col";
    const rows = this.metricSpecs.map((spec) => {
      const row = document.createElement("tr");
      const name = this.cell("th", "");
      name.scope = "row";
      name.title = spec.meaning;
      name.append(...this.labelOf(spec.name));
      if (spec.unit) name.append(document.createTextNode(` (${spec.unit})`));
      row.append(name, this.valueCell(spec, "current", null));
      for (const pin of this.pins) row.append(this.valueCell(spec, `slot-${pin.slot}`, pin.metrics[spec.name]));
      return row;
    });
    this.table.tHead.replaceChildren(head);
    this.table.tBodies[0].replaceChildren(...rows);
    this.currentCells = [...this.table.querySelectorAll('td[data-run="current"]')];
    this.fillCurrent();
  }

  item(pin) {
    const li = document.createElement("li");
    li.className = "overlay-key";
    li.dataset.slot = String(pin.slot);
    const label = document.createElement("span");
    label.className = "pin-label";
    label.textContent = pin.label ?? "";
    li.title = pin.title;
    const unpin = document.createElement("button");
    unpin.type = "button";
    unpin.className = "unpin";
    unpin.textContent = "×";
    unpin.setAttribute("aria-label", `unpin the run with ${pin.label ?? ""}`);
    unpin.addEventListener("click", () => this.unpin(pin));
    li.append(overlaySwatch(this.styles[pin.slot]), label, unpin);
    return li;
  }

  cell(tag, text) {
    const cell = document.createElement(tag);
    cell.textContent = text;
    return cell;
  }

  valueCell(spec, column, value) {
    const td = document.createElement("td");
    td.dataset.metric = spec.name;
    td.dataset.run = column;
    this.fill(td, spec, value ?? null);
    return td;
  }

  fill(td, spec, value) {
    // The exact number, for the test's comparison with Run.metrics().
    td.dataset.value = value === null ? "" : String(value);
    td.textContent = formatMetric(spec.name, value, ""); // the unit is in the row's name
  }

  /** The current run's column (the only one that changes from frame to frame). */
  fillCurrent() {
    if (!this.current || this.currentCells.length === 0) return;
    const metrics = this.current.metrics();
    this.metricSpecs.forEach((spec, i) => this.fill(this.currentCells[i], spec, metrics[spec.name] ?? null));
  }
}
