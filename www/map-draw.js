// @ts-check
// Drawing of the gain map on its canvas: the cells as one image (built by
// the caller as a points × points RGBA array, put once per refinement on a
// small canvas and scaled up with smoothing off), patterns over the cells
// without a colour (failed, no value), axes with ticks, symbols and units and
// a colour bar, all into a base layer redrawn only when they change; over it,
// the marker of the current setting and the cell cursor. No wasm.

import { linearTicks, logTicks, resolves } from "./ticks.js";

/** Blocks of cells `[ix, iy, size]` (a size × size square from its lowest corner). @typedef {[number, number, number]} Block */
/**
 * What the base layer shows (drawBase).
 * @typedef {{ x: MapAxis, y: MapAxis, colour: ColourScale | null, failed: Block[], noValue: Block[], message?: string | null }} MapView
 */
/** The plot's rectangle in CSS px. @typedef {{ left: number, top: number, width: number, height: number }} PlotRect */

/** Viridis (matplotlib), 9 samples from 0 to 1, interpolated linearly. */
const VIRIDIS = [
  [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
];

/** 256 entries of [r, g, b]. */
export const COLOURMAP = Array.from({ length: 256 }, (_, i) => {
  const t = (i / 255) * (VIRIDIS.length - 1);
  const k = Math.min(Math.floor(t), VIRIDIS.length - 2);
  const f = t - k;
  return VIRIDIS[k].map((c, j) => Math.round(c + (VIRIDIS[k + 1][j] - c) * f));
});

/** Colours of the cells without a value on the scale (no hue of viridis). */
export const FAILED_RGB = [255, 255, 255];
export const NO_VALUE_RGB = [190, 190, 190];
export const PENDING_RGB = [240, 240, 240];

const INK = "#222";
const MUTED = "#5a5a5a";

/** Subscripts' size relative to the text and drop (of the text's size), as the plots' (plot/src/text.rs). */
const SUBSCRIPT_SIZE = 0.72;
const SUBSCRIPT_DROP = 0.28;

/**
 * `label`'s runs of text, `{text, subscript}`: `_` and the letters and digits after it are a subscript.
 * @param {string} label
 * @returns {{ text: string, subscript: boolean }[]}
 */
export function labelRuns(label) {
  return label.split(/_([\p{L}\p{N}\p{M}]+)/u).map((text, i) => ({ text, subscript: i % 2 === 1 })).filter((run) => run.text);
}

/**
 * Fills `label` at (x, y) on a canvas as fillText does (its font, alignment
 * and baseline), with the page's symbols: `_` and the letters and digits
 * after it are a subscript, smaller and lowered (`B_t (N·s/m)`,
 * `F_in = 7.2 N`, `x*_r`), as the controls write them with <sub>.
 * @param {CanvasRenderingContext2D} context
 * @param {string} label
 * @param {number} x
 * @param {number} y
 */
export function fillLabel(context, label, x, y) {
  const runs = labelRuns(label);
  if (!runs.some((run) => run.subscript)) {
    context.fillText(label, x, y);
    return;
  }
  const font = context.font;
  const size = Number(/(\d+(?:\.\d+)?)px/.exec(font)?.[1] ?? 12);
  const small = font.replace(/(\d+(?:\.\d+)?)px/, `${(size * SUBSCRIPT_SIZE).toFixed(1)}px`);
  const widths = runs.map((run) => {
    context.font = run.subscript ? small : font;
    return context.measureText(run.text).width;
  });
  const total = widths.reduce((a, b) => a + b, 0);
  const align = context.textAlign;
  let at = x - (align === "center" ? total / 2 : align === "right" || align === "end" ? total : 0);
  context.textAlign = "left";
  runs.forEach((run, i) => {
    context.font = run.subscript ? small : font;
    context.fillText(run.text, at, run.subscript ? y + SUBSCRIPT_DROP * size : y);
    at += widths[i];
  });
  context.font = font;
  context.textAlign = align;
}

/**
 * A number for a tick or a readout: up to 4 significant digits, no exponent between 1e-3 and 1e5.
 * @param {number} value
 * @param {number} [digits]
 */
export function formatNumber(value, digits = 4) {
  if (!Number.isFinite(value)) return "—";
  if (value === 0) return "0";
  const magnitude = Math.abs(value);
  if (magnitude < 1e-3 || magnitude >= 1e5) {
    const [mantissa, exponent] = value.toExponential(digits - 1).split("e");
    return `${Number(mantissa)}e${Number(exponent)}`;
  }
  return String(Number(value.toPrecision(digits)));
}

/** An axis: `values` (the cells' values, ascending), log or linear, a label. */
export class MapAxis {
  /**
   * @param {ArrayLike<number>} values
   * @param {boolean} log
   * @param {string} label
   */
  constructor(values, log, label) {
    this.values = values;
    this.log = log;
    this.label = label;
    this.points = values.length;
    this.p0 = this.position(values[0]);
    this.p1 = this.position(values[values.length - 1]);
  }

  /** @param {number} value */
  position(value) {
    return this.log ? Math.log10(value) : value;
  }

  /**
   * Where `value` lies, 0 to 1 across the cells (cell centres at (i + ½)/points); ½ on an axis of one value.
   * @param {number} value
   */
  fraction(value) {
    if (!(this.p1 > this.p0)) return 0.5;
    const t = (this.position(value) - this.p0) / (this.p1 - this.p0);
    return (t * (this.points - 1) + 0.5) / this.points;
  }

  ticks() {
    const lo = this.values[0];
    const hi = this.values[this.points - 1];
    return this.log ? logTicks(lo, hi) : linearTicks(lo, hi, 5);
  }
}

/**
 * A colour scale over [lo, hi] (finite, lo ≤ hi: ticks.js colourRange), log
 * when asked and possible (lo > 0). `constant`: the values are one value
 * (equal, or a few ulps apart), all painted in the scale's middle colour.
 */
export class ColourScale {
  /**
   * @param {number} lo
   * @param {number} hi
   * @param {boolean} wantLog
   * @param {string} label
   */
  constructor(lo, hi, wantLog, label) {
    this.lo = lo;
    this.hi = hi;
    this.constant = !resolves(lo, hi);
    this.log = wantLog && lo > 0;
    this.refusedLog = wantLog && !this.log;
    this.label = label;
  }

  /**
   * 0 to 1 for a value (½ when every value is the same; −∞ and +∞ at the ends).
   * @param {number} value
   */
  fraction(value) {
    if (this.constant) return 0.5;
    // Differences of logs, and of halves: neither hi / lo nor hi − lo may overflow.
    const t = this.log
      ? (Math.log10(value) - Math.log10(this.lo)) / (Math.log10(this.hi) - Math.log10(this.lo))
      : (value / 2 - this.lo / 2) / (this.hi / 2 - this.lo / 2);
    if (Number.isNaN(t)) return value > this.lo ? 1 : 0;
    return Math.min(1, Math.max(0, t));
  }

  /** @param {number} value */
  rgb(value) {
    return COLOURMAP[Math.round(this.fraction(value) * 255)];
  }

  ticks() {
    if (this.constant) return [this.lo];
    return this.log ? logTicks(this.lo, this.hi) : linearTicks(this.lo, this.hi, 4);
  }
}

/**
 * A canvas's 2D context (a canvas with no other context always has one).
 * @param {HTMLCanvasElement} canvas
 */
function context2d(canvas) {
  const context = canvas.getContext("2d");
  if (!context) throw new Error("a canvas gave no 2D context");
  return context;
}

/**
 * A small tile of a pattern, for `createPattern`.
 * @param {number} size
 * @param {(context: CanvasRenderingContext2D, size: number) => void} paint
 */
function tile(size, paint) {
  const canvas = document.createElement("canvas");
  canvas.width = size;
  canvas.height = size;
  paint(context2d(canvas), size);
  return canvas;
}

export class MapPainter {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {number} points
   */
  constructor(canvas, points) {
    this.canvas = canvas;
    this.context = context2d(canvas);
    this.cells = document.createElement("canvas");
    this.cellsContext = context2d(this.cells);
    // Both set by setPoints; given first so that their types are known.
    this.points = points;
    this.image = this.cellsContext.createImageData(1, 1);
    this.setPoints(points);
    this.base = document.createElement("canvas");
    this.baseContext = context2d(this.base);
    /** @type {CanvasPattern | null} */
    this.failedPattern = null;
    /** @type {CanvasPattern | null} */
    this.noValuePattern = null;
    /** The axes of the base layer drawn last. @type {{ x: MapAxis, y: MapAxis } | null} */
    this.axes = null;
    this.ratio = 1;
    this.width = 0;
    this.height = 0;
    this.makePatterns();
  }

  /**
   * Cells per axis (the image of the cells is that many pixels square).
   * @param {number} points
   */
  setPoints(points) {
    this.points = points;
    this.cells.width = points;
    this.cells.height = points;
    this.image = this.cellsContext.createImageData(points, points);
  }

  makePatterns() {
    const r = this.ratio;
    const hatch = tile(Math.round(6 * r), (c, s) => {
      c.fillStyle = `rgb(${FAILED_RGB})`;
      c.fillRect(0, 0, s, s);
      c.strokeStyle = "#333";
      c.lineWidth = Math.max(1, 1.2 * r);
      c.beginPath();
      c.moveTo(0, s);
      c.lineTo(s, 0);
      c.moveTo(-s / 2, s / 2);
      c.lineTo(s / 2, -s / 2);
      c.moveTo(s / 2, s * 1.5);
      c.lineTo(s * 1.5, s / 2);
      c.stroke();
    });
    const dots = tile(Math.round(4 * r), (c, s) => {
      c.fillStyle = `rgb(${NO_VALUE_RGB})`;
      c.fillRect(0, 0, s, s);
      c.fillStyle = "#fff";
      c.fillRect(0, 0, Math.max(1, r), Math.max(1, r));
    });
    this.failedPattern = this.baseContext.createPattern(hatch, "repeat");
    this.noValuePattern = this.baseContext.createPattern(dots, "repeat");
  }

  /** Reads the canvas's CSS size (after a resize only: it forces a layout). */
  resize() {
    const ratio = window.devicePixelRatio || 1;
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    if (width === this.width && height === this.height && ratio === this.ratio) return;
    this.width = width;
    this.height = height;
    this.canvas.width = Math.round(width * ratio);
    this.canvas.height = Math.round(height * ratio);
    if (ratio !== this.ratio) {
      this.ratio = ratio;
      this.makePatterns();
    }
  }

  /** The plot's rectangle in CSS px (cells, without axes and colour bar). */
  plot() {
    const left = 62;
    const right = 96;
    const top = 10;
    const bottom = 42;
    return { left, top, width: Math.max(10, this.width - left - right), height: Math.max(10, this.height - top - bottom) };
  }

  /**
   * The cell under a point in CSS px of the canvas, or null.
   * @param {number} x
   * @param {number} y
   */
  cellAt(x, y) {
    const p = this.plot();
    const ix = Math.floor(((x - p.left) / p.width) * this.points);
    const row = Math.floor(((y - p.top) / p.height) * this.points);
    if (ix < 0 || ix >= this.points || row < 0 || row >= this.points) return null;
    return { ix, iy: this.points - 1 - row };
  }

  /**
   * The centre of a cell in CSS px of the canvas.
   * @param {number} ix
   * @param {number} iy
   */
  centreOf(ix, iy) {
    const p = this.plot();
    return {
      x: p.left + ((ix + 0.5) / this.points) * p.width,
      y: p.top + ((this.points - 1 - iy + 0.5) / this.points) * p.height,
    };
  }

  /**
   * Puts new cell colours (RGBA, row 0 = the highest y) on the small canvas: once per refinement.
   * @param {ArrayLike<number>} rgba
   */
  setCells(rgba) {
    this.image.data.set(rgba);
    this.cellsContext.putImageData(this.image, 0, 0);
  }

  /**
   * Draws what changes only with a refinement, a metric, a scale or a resize
   * into the base layer: the cells, their patterns, axes, colour bar and a
   * message. `view`: {x: MapAxis, y: MapAxis, colour: ColourScale or null,
   * failed: [[ix, iy, size]], noValue: [[ix, iy, size]], message}.
   * @param {MapView} view
   */
  drawBase(view) {
    this.base.width = this.canvas.width;
    this.base.height = this.canvas.height;
    const c = this.baseContext;
    const r = this.ratio;
    c.setTransform(r, 0, 0, r, 0, 0);
    const p = this.plot();
    c.imageSmoothingEnabled = false;
    c.drawImage(this.cells, p.left, p.top, p.width, p.height);
    this.fillBlocks(view.failed, this.failedPattern);
    this.fillBlocks(view.noValue, this.noValuePattern);
    c.strokeStyle = MUTED;
    c.lineWidth = 1;
    c.strokeRect(p.left - 0.5, p.top - 0.5, p.width + 1, p.height + 1);
    this.drawAxes(view.x, view.y, p);
    if (view.colour) this.drawColourBar(view.colour, p);
    if (view.message) {
      c.fillStyle = MUTED;
      c.font = "13px system-ui, sans-serif";
      c.textAlign = "center";
      c.textBaseline = "middle";
      c.fillText(view.message, p.left + p.width / 2, p.top + p.height / 2);
    }
    this.axes = { x: view.x, y: view.y };
  }

  /**
   * The base layer, then the marker at `marker` ({x, y} values) and the `cursor` block ({ix, iy, size} or null).
   * @param {{ x: number, y: number } | null} marker
   * @param {{ ix: number, iy: number, size: number } | null} cursor
   */
  draw(marker, cursor) {
    const c = this.context;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.clearRect(0, 0, this.canvas.width, this.canvas.height);
    c.drawImage(this.base, 0, 0);
    c.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    if (cursor) this.drawCursor(cursor);
    if (marker && this.axes) this.drawMarker(this.axes.x, this.axes.y, marker, this.plot());
  }

  /**
   * One fill of a pattern over blocks [ix, iy, size] of cells.
   * @param {Block[]} blocks
   * @param {CanvasPattern | null} pattern
   */
  fillBlocks(blocks, pattern) {
    if (blocks.length === 0) return;
    const p = this.plot();
    const cw = p.width / this.points;
    const ch = p.height / this.points;
    const path = new Path2D();
    for (const [ix, iy, size] of blocks) {
      const row = this.points - iy - size;
      path.rect(p.left + ix * cw, p.top + row * ch, size * cw, size * ch);
    }
    // Pattern tiles are in backing pixels: draw them untransformed.
    const c = this.baseContext;
    c.save();
    if (pattern) c.fillStyle = pattern;
    c.setTransform(1, 0, 0, 1, 0, 0);
    const scaled = new Path2D();
    scaled.addPath(path, new DOMMatrix([this.ratio, 0, 0, this.ratio, 0, 0]));
    c.fill(scaled);
    c.restore();
  }

  /**
   * @param {MapAxis} x
   * @param {MapAxis} y
   * @param {PlotRect} p
   */
  drawAxes(x, y, p) {
    const c = this.baseContext;
    c.fillStyle = INK;
    c.strokeStyle = MUTED;
    c.font = "11px system-ui, sans-serif";
    c.textAlign = "center";
    c.textBaseline = "top";
    c.beginPath();
    for (const v of x.ticks()) {
      const px = p.left + x.fraction(v) * p.width;
      c.moveTo(px, p.top + p.height);
      c.lineTo(px, p.top + p.height + 4);
      c.fillText(formatNumber(v, 3), px, p.top + p.height + 6);
    }
    c.textAlign = "right";
    c.textBaseline = "middle";
    for (const v of y.ticks()) {
      const py = p.top + (1 - y.fraction(v)) * p.height;
      c.moveTo(p.left - 4, py);
      c.lineTo(p.left, py);
      c.fillText(formatNumber(v, 3), p.left - 6, py);
    }
    c.stroke();
    c.font = "12px system-ui, sans-serif";
    c.textAlign = "center";
    c.textBaseline = "bottom";
    fillLabel(c, x.label, p.left + p.width / 2, this.height - 2);
    c.save();
    c.translate(12, p.top + p.height / 2);
    c.rotate(-Math.PI / 2);
    c.textBaseline = "middle";
    fillLabel(c, y.label, 0, 0);
    c.restore();
  }

  /**
   * @param {ColourScale} colour
   * @param {PlotRect} p
   */
  drawColourBar(colour, p) {
    const c = this.baseContext;
    const left = p.left + p.width + 12;
    const width = 12;
    if (colour.constant) {
      c.fillStyle = `rgb(${colour.rgb(colour.lo)})`;
    } else {
      const gradient = c.createLinearGradient(0, p.top + p.height, 0, p.top);
      for (let i = 0; i < VIRIDIS.length; i += 1) {
        gradient.addColorStop(i / (VIRIDIS.length - 1), `rgb(${VIRIDIS[i]})`);
      }
      c.fillStyle = gradient;
    }
    c.fillRect(left, p.top, width, p.height);
    c.strokeStyle = MUTED;
    c.strokeRect(left - 0.5, p.top - 0.5, width + 1, p.height + 1);
    c.fillStyle = INK;
    c.font = "11px system-ui, sans-serif";
    c.textAlign = "left";
    c.textBaseline = "middle";
    c.beginPath();
    for (const v of colour.ticks()) {
      const py = p.top + (1 - colour.fraction(v)) * p.height;
      c.moveTo(left + width, py);
      c.lineTo(left + width + 4, py);
      if (colour.constant) {
        // One value: the bar says so (two lines, to fit the margin).
        c.fillText("all cells", left + width + 6, py - 7);
        c.fillText(`≈ ${formatNumber(v, 4)}`, left + width + 6, py + 7);
      } else {
        c.fillText(formatNumber(v, 3), left + width + 6, py);
      }
    }
    c.stroke();
    c.save();
    c.translate(this.width - 8, p.top + p.height / 2);
    c.rotate(-Math.PI / 2);
    c.font = "12px system-ui, sans-serif";
    c.textAlign = "center";
    fillLabel(c, colour.label, 0, 0);
    c.restore();
  }

  /** @param {{ ix: number, iy: number, size: number }} cursor */
  drawCursor({ ix, iy, size }) {
    const p = this.plot();
    const cw = p.width / this.points;
    const ch = p.height / this.points;
    const row = this.points - iy - size;
    const c = this.context;
    const x = p.left + ix * cw;
    const y = p.top + row * ch;
    c.lineWidth = 2;
    c.strokeStyle = "#fff";
    c.strokeRect(x - 1, y - 1, size * cw + 2, size * ch + 2);
    c.lineWidth = 1;
    c.strokeStyle = "#000";
    c.strokeRect(x - 2.5, y - 2.5, size * cw + 5, size * ch + 5);
  }

  /**
   * A ring at the current setting (dashed, at the plot's edge, when outside the sliders' ranges).
   * @param {MapAxis} x
   * @param {MapAxis} y
   * @param {{ x: number, y: number }} marker
   * @param {PlotRect} p
   */
  drawMarker(x, y, marker, p) {
    const [rx, ry] = [x.fraction(marker.x), y.fraction(marker.y)];
    const fx = Math.min(1, Math.max(0, rx));
    const fy = Math.min(1, Math.max(0, ry));
    const outside = fx !== rx || fy !== ry || !Number.isFinite(rx) || !Number.isFinite(ry);
    const px = p.left + fx * p.width;
    const py = p.top + (1 - fy) * p.height;
    const c = this.context;
    c.beginPath();
    c.arc(px, py, 5.5, 0, 2 * Math.PI);
    c.lineWidth = 3;
    c.strokeStyle = "#fff";
    c.stroke();
    c.lineWidth = 1.5;
    c.strokeStyle = "#d00000";
    // Dashed at the plot's edge when the setting lies outside the sliders' ranges.
    if (outside) c.setLineDash([2.5, 2]);
    c.stroke();
    c.setLineDash([]);
  }
}
