// @ts-check
// Over every panel: the time cursor's vertical line, the same t in every
// panel (an element moved by a transform), and the hover crosshair with the
// panel's values at the nearest sample (on a canvas layer, shown only while
// the pointer is over the panel). Neither simulates nor redraws a panel.
// Where the data sits comes from `Figure.plot_areas()` after each draw.
//
// The line is not drawn on the layer: a full-size transparent canvas over
// each panel is composited in every frame the panels change, and without a
// GPU that blending was about a third of the compositor's frame at 1920 ×
// 1080 at 2× (docs/design.md,
// "A redraw at once").

import { formatNumber, labelRuns } from "./map-draw.js";

/** @typedef {import("./pkg/forcetrack_web.js").Figure} Figure */
/** @typedef {import("./pkg/forcetrack_web.js").Run} Run */
/** A row of Figure.plot_areas(): where a panel's data sits, CSS px, and its time span. @typedef {{ panel: string, left: number, top: number, width: number, height: number, t0: number, t1: number }} PlotArea */
/** A row of Run.columns(). @typedef {{ name: string, symbol: string, unit: string }} Column */
/**
 * One panel's elements and state: its canvas, crosshair layer, tip and
 * cursor line; where its data sits; the pointer (CSS px) while over it;
 * where the line was placed.
 * @typedef {{ name: string, plot: HTMLCanvasElement, layer: HTMLCanvasElement, tip: HTMLElement, line: HTMLDivElement,
 *   area: PlotArea | null, hover: { x: number, y: number } | null, placed: { cursorX: number | null, areaKey: string | null } | null,
 *   cssWidth?: number }} Panel
 */

/** The columns each panel's hover readout lists (names of `Run.columns()`). */
/** @type {Partial<Record<string, string[]>>} */
const PANEL_COLUMNS = {
  position: ["x", "x_r", "x_r_star"],
  stiffness: ["k_hat"],
  force: ["f_e", "f_e_hat", "f_d"],
  actuator: ["f_in"],
  energy: ["lyapunov", "sigma"],
};

/**
 * A column's symbol as the page writes it: `F_e` → F<sub>e</sub>, as DOM
 * nodes (never markup: the symbols come from wasm, but text nodes need no
 * trust).
 * @param {string} symbol
 */
export function symbolNodes(symbol) {
  const [base, ...subscripts] = symbol.split("_");
  return runNodes([{ text: base, subscript: false }, ...subscripts.map((text) => ({ text, subscript: true }))]);
}

/**
 * A label as DOM nodes, its subscripts (see labelRuns) as <sub>: `peak |F_in|`.
 * @param {string} label
 */
export function labelNodes(label) {
  return runNodes(labelRuns(label));
}

/**
 * Runs of text `{text, subscript}` as text nodes and <sub> elements.
 * @param {{ text: string, subscript: boolean }[]} runs
 * @returns {Node[]}
 */
function runNodes(runs) {
  return runs.map(({ text, subscript }) => {
    if (!subscript) return document.createTextNode(text);
    const sub = document.createElement("sub");
    sub.textContent = text;
    return sub;
  });
}

/**
 * A panel's `.panel-cursor` line, made once, hidden until placed.
 * @param {HTMLElement} panel
 */
function cursorLine(panel) {
  const line = document.createElement("div");
  line.className = "panel-cursor";
  line.setAttribute("aria-hidden", "true");
  line.hidden = true;
  panel.append(line);
  return line;
}

export class PanelCursors {
  /**
   * `figure`: the page's Figure; `columns`: `Run.columns()`. Binds to every
   * `.panel` of the page (its `.plot` canvas, `.panel-layer` and `.panel-tip`)
   * and gives each a `.panel-cursor` line.
   * @param {Figure} figure
   * @param {Column[]} columns
   */
  constructor(figure, columns) {
    this.figure = figure;
    this.columns = columns;
    /** @type {Record<string, number>} */
    this.index = Object.fromEntries(columns.map((column, i) => [column.name, i]));
    const elements = /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll(".plots .panel"));
    /** @type {Panel[]} */
    this.panels = [...elements].map((element) => ({
      name: element.dataset.panel ?? "",
      plot: /** @type {HTMLCanvasElement} */ (element.querySelector(".plot")),
      layer: /** @type {HTMLCanvasElement} */ (element.querySelector(".panel-layer")),
      tip: /** @type {HTMLElement} */ (element.querySelector(".panel-tip")),
      line: cursorLine(element),
      area: null,
      hover: null,
      placed: null, // where the line is: {cursorX, areaKey}
    }));
    /** @type {Run | null} */
    this.run = null;
    /** @type {number | null} */
    this.time = null;
    // Layers are sized only after a layout or view change: reading their
    // boxes on every frame forced a style and layout pass.
    this.layoutDirty = true;
    for (const panel of this.panels) {
      panel.plot.addEventListener("pointermove", (event) => this.hover(panel, event));
      panel.plot.addEventListener("pointerleave", () => this.leave(panel));
    }
  }

  /** The page's layout or view changed: re-read sizes at the next draw. */
  invalidateLayout() {
    this.layoutDirty = true;
  }

  /**
   * After each Figure.draw: the run drawn and where its data went.
   * @param {Run} run
   */
  drawn(run) {
    this.run = run;
    const fit = this.layoutDirty;
    this.layoutDirty = false;
    /** @type {Map<string, PlotArea>} */
    const areas = new Map(Array.from(this.figure.plot_areas(), (/** @type {PlotArea} */ area) => [area.panel, area]));
    for (const panel of this.panels) {
      panel.area = areas.get(panel.name) ?? null;
      if (fit) this.fit(panel);
      if (panel.hover) this.showHover(panel, panel.hover.x, panel.hover.y);
      else this.paint(panel);
    }
  }

  /**
   * The time cursor moved (null hides it).
   * @param {number | null} t
   */
  setTime(t) {
    this.time = t !== null && Number.isFinite(t) ? t : null;
    for (const panel of this.panels) {
      if (panel.hover) this.showHover(panel, panel.hover.x, panel.hover.y);
      else this.paint(panel);
    }
  }

  /** @param {Panel} panel */
  fit(panel) {
    const ratio = window.devicePixelRatio || 1;
    panel.cssWidth = Math.max(1, panel.plot.clientWidth);
    const width = Math.max(1, Math.round(panel.cssWidth * ratio));
    const height = Math.max(1, Math.round(panel.plot.clientHeight * ratio));
    if (panel.layer.width !== width || panel.layer.height !== height) {
      panel.layer.width = width;
      panel.layer.height = height;
    }
  }

  /**
   * x in CSS px of time t in `panel`, or null outside its time span.
   * @param {Panel} panel
   * @param {number} t
   */
  xOf(panel, t) {
    const area = panel.area;
    if (!area || !(area.t1 > area.t0) || !(t >= area.t0 && t <= area.t1)) return null;
    return area.left + ((t - area.t0) / (area.t1 - area.t0)) * area.width;
  }

  /**
   * Places the cursor's line (hidden outside the time span) and shows the
   * layer with a crosshair, if given; without one the layer is hidden, so
   * that it is not composited.
   * @param {Panel} panel
   * @param {{ x: number, y: number } | null} [crosshair]
   */
  paint(panel, crosshair = null) {
    const area = panel.area;
    const cursorX = !area || this.time === null ? null : this.xOf(panel, this.time);
    const areaKey = area ? `${area.top} ${area.height}` : null;
    const placed = panel.placed;
    if (!placed || placed.cursorX !== cursorX || placed.areaKey !== areaKey) {
      panel.placed = { cursorX, areaKey };
      panel.line.hidden = cursorX === null;
      if (cursorX !== null && area) {
        panel.line.style.height = `${area.height}px`;
        // Its middle at cursorX: style.css centres it by its left.
        panel.line.style.transform = `translate(${cursorX}px, ${area.top}px)`;
      }
    }
    const shown = Boolean(crosshair && area);
    if (panel.layer.hidden !== !shown) panel.layer.hidden = !shown;
    if (!crosshair || !area) return;
    const context = panel.layer.getContext("2d");
    if (!context) return;
    const ratio = panel.layer.width / (panel.cssWidth ?? Math.max(1, panel.plot.clientWidth));
    context.setTransform(1, 0, 0, 1, 0, 0);
    context.clearRect(0, 0, panel.layer.width, panel.layer.height);
    context.setTransform(ratio, 0, 0, ratio, 0, 0);
    /** @type {(x0: number, y0: number, x1: number, y1: number) => void} */
    const line = (x0, y0, x1, y1) => {
      context.beginPath();
      context.moveTo(x0, y0);
      context.lineTo(x1, y1);
      context.stroke();
    };
    context.strokeStyle = getComputedStyle(panel.plot).color || "#444";
    context.lineWidth = 1;
    context.setLineDash([4, 3]);
    line(crosshair.x, area.top, crosshair.x, area.top + area.height);
    line(area.left, crosshair.y, area.left + area.width, crosshair.y);
    context.setLineDash([]);
  }

  /**
   * @param {Panel} panel
   * @param {PointerEvent} event
   */
  hover(panel, event) {
    const box = panel.plot.getBoundingClientRect();
    this.showHover(panel, event.clientX - box.left, event.clientY - box.top);
  }

  /**
   * Crosshair at (x, y) CSS px, and the panel's values at the nearest sample.
   * @param {Panel} panel
   * @param {number} x
   * @param {number} y
   */
  showHover(panel, x, y) {
    const area = panel.area;
    const run = this.run;
    const inside = area && run && !run.is_empty() &&
      x >= area.left && x <= area.left + area.width && y >= area.top && y <= area.top + area.height;
    if (!inside || !area || !run) {
      this.leave(panel);
      return;
    }
    panel.hover = { x, y };
    const t = area.t0 + ((x - area.left) / area.width) * (area.t1 - area.t0);
    const row = run.row(run.row_at(t));
    const sampleX = this.xOf(panel, row[this.index.t]) ?? x;
    this.paint(panel, { x: sampleX, y });
    /** @type {(symbol: string, value: number, unit: string) => HTMLDivElement} */
    const line = (symbol, value, unit) => {
      const div = document.createElement("div");
      div.append(...symbolNodes(symbol), ` = ${formatNumber(value)} ${unit}`);
      return div;
    };
    panel.tip.replaceChildren(
      line("t", row[this.index.t], "s"),
      ...(PANEL_COLUMNS[panel.name] ?? []).map((name) => {
        const column = this.columns[this.index[name]];
        return line(column.symbol, row[this.index[name]], column.unit);
      }),
    );
    panel.tip.dataset.t = String(row[this.index.t]);
    panel.tip.hidden = false;
    // Beside the pointer, on the side with room.
    const left = x > area.left + area.width / 2;
    panel.tip.style.left = left ? "" : `${Math.round(x + 12)}px`;
    panel.tip.style.right = left ? `${Math.round(panel.plot.clientWidth - x + 12)}px` : "";
    panel.tip.style.top = `${Math.round(Math.max(area.top, y - 10))}px`;
  }

  /** @param {Panel} panel */
  leave(panel) {
    panel.hover = null;
    panel.tip.hidden = true;
    this.paint(panel);
  }
}
