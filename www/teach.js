// @ts-check
// The teaching layer: the paper's fig. 1 drawn from the run on screen (robot,
// tissue, references, forces), a time cursor that plays or scrubs through the
// run with a readout of every column, and the poles of the linearised closed
// loop. It reads the shown Run through small calls (`row`, `geometry`,
// `poles`) and never simulates or redraws the traces. No wasm import: the
// caller hands in the column list.

import { fillLabel, formatNumber } from "./map-draw.js";
import { axisReach, scaleBar } from "./ticks.js";
import { labelNodes, symbolNodes } from "./cursor.js";
import { offscreenFollower } from "./view.js";

/** @typedef {import("./pkg/forcetrack_web.js").Run} Run */
/** A row of Run.columns(). @typedef {import("./cursor.js").Column} Column */
/** Run.geometry(): what the schematic needs besides a row. @typedef {{ x_e: number, x_e_model: number, f_max: number | null, t_end: number, sampled: number }} Geometry */
/** Run.extent() and the run's geometry: the schematic's scale. @typedef {{ low: number, high: number, force: number, geometry: Geometry }} Extent */
/** Run.poles(): the linearised loop's poles (1/s) and its predicted settling time (s). @typedef {{ poles: [number, number][], predicted_settling_time?: number | null }} RunPoles */
/**
 * The poles shown, or why there are none, with the measured settling time
 * and the final F_e.
 * @typedef {RunPoles & { error: string | null, measured: number | null, finalForce: number }} ShownPoles
 */

const SPEEDS = [0.1, 0.25, 1];

/**
 * CSS box and text colour of each canvas, read when it is observed or
 * resized, or the view changes (`Teach.redraw`), not at every draw: reading
 * them after the page changed forces a layout (1.4 ms of each redraw).
 */
/** @type {WeakMap<HTMLCanvasElement, { width: number, height: number, ink: string }>} */
const boxes = new WeakMap();

/** @param {HTMLCanvasElement} canvas */
function measure(canvas) {
  const box = { width: canvas.clientWidth, height: canvas.clientHeight, ink: getComputedStyle(canvas).color || "#222" };
  boxes.set(canvas, box);
  return box;
}

/**
 * A canvas's 2D context sized to its CSS box × devicePixelRatio, and its ink.
 * @param {HTMLCanvasElement} canvas
 */
function fitted(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const box = boxes.get(canvas) ?? measure(canvas);
  const width = Math.max(1, Math.round(box.width * ratio));
  const height = Math.max(1, Math.round(box.height * ratio));
  if (canvas.width !== width || canvas.height !== height) {
    canvas.width = width;
    canvas.height = height;
  }
  const context = canvas.getContext("2d");
  if (!context) throw new Error(`no 2D context for #${canvas.id}`);
  context.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { context, width: width / ratio, height: height / ratio, ink: box.ink };
}

/**
 * A force's arrow from x0 to x1 at height y, labelled at its end.
 * @param {CanvasRenderingContext2D} context
 * @param {number} x0
 * @param {number} y
 * @param {number} x1
 * @param {string} colour
 * @param {string} label
 */
function arrow(context, x0, y, x1, colour, label) {
  const head = Math.sign(x1 - x0) * Math.min(8, Math.abs(x1 - x0));
  context.strokeStyle = context.fillStyle = colour;
  context.lineWidth = 2.5;
  context.beginPath();
  context.moveTo(x0, y);
  context.lineTo(x1, y);
  context.stroke();
  context.beginPath();
  context.moveTo(x1, y);
  context.lineTo(x1 - head, y - 5);
  context.lineTo(x1 - head, y + 5);
  context.closePath();
  context.fill();
  fillLabel(context, label, Math.max(x0, x1) + 6, y + 4);
}

export class Teach {
  /**
   * `columns`: `Run.columns()`, the names, symbols and units of a row.
   * @param {Column[]} columns
   */
  constructor(columns) {
    this.columns = columns;
    /** @type {Record<string, number>} */
    this.index = Object.fromEntries(columns.map((column, i) => [column.name, i]));
    this.schematic = /** @type {HTMLCanvasElement} */ (document.getElementById("schematic"));
    this.cursor = /** @type {HTMLInputElement} */ (document.getElementById("cursor-time"));
    this.readout = /** @type {HTMLElement} */ (document.getElementById("cursor-readout"));
    this.playButton = /** @type {HTMLButtonElement} */ (document.getElementById("play"));
    this.speed = /** @type {HTMLSelectElement} */ (document.getElementById("play-speed"));
    this.cursorLabel = /** @type {HTMLElement} */ (document.getElementById("cursor-t"));
    this.polePlot = /** @type {HTMLCanvasElement} */ (document.getElementById("pole-plot"));
    this.poleNote = /** @type {HTMLElement} */ (document.getElementById("pole-note"));
    /** @type {Run | null} */
    this.run = null;
    /** Called with the cursor's time whenever it moves (the panels' cursor line). @type {((t: number) => void) | null} */
    this.onTime = null;
    /** @type {number | null} */
    this.notifiedTime = null;
    /** @type {Extent | null} */
    this.extent = null;
    /** @type {ShownPoles | null} */
    this.poles = null;
    this.playing = false;
    this.lastFrame = 0;
    this.readoutCells = columns.map((column) => {
      const row = document.createElement("div");
      const term = document.createElement("dt");
      const value = document.createElement("dd");
      term.append(...symbolNodes(column.symbol));
      row.append(term, value);
      this.readout.append(row);
      return value;
    });

    this.cursor.addEventListener("input", () => this.show());
    this.cursor.addEventListener("keydown", (event) => this.key(event));
    this.playButton.addEventListener("click", () => this.toggle());
    this.playButton.addEventListener("keydown", (event) => this.key(event));
    // A canvas off screen is not drawn (the schematic costs about 2 ms, and
    // is below the plots while a slider moves them); it is drawn when it
    // comes into view. The numbers (readout, poles' data and note) follow a
    // new run at once while the section is on screen, a paint later when not
    // (setRun).
    // Made before the canvases' observer, so that coming into view it
    // catches up before they are drawn.
    this.follower = offscreenFollower(/** @type {HTMLElement} */ (document.querySelector(".teach")), () => this.refresh());
    /** @type {Set<Element>} */
    this.inView = new Set();
    /** @type {Set<Element>} */
    this.unpainted = new Set();
    const visibility = new IntersectionObserver((entries) => {
      for (const entry of entries) {
        if (!entry.isIntersecting) {
          this.inView.delete(entry.target);
          continue;
        }
        this.inView.add(entry.target);
        if (!this.unpainted.delete(entry.target)) continue;
        if (entry.target === this.schematic) this.redraw();
        else this.drawPoles();
      }
    });
    visibility.observe(this.schematic);
    visibility.observe(this.polePlot);
    new ResizeObserver(() => this.redraw()).observe(this.schematic); // re-measures
    new ResizeObserver(() => {
      measure(this.polePlot);
      this.drawPoles();
    }).observe(this.polePlot);
  }

  /**
   * The run on screen changed: re-read its extent and poles, keep the
   * cursor's time. At once while the section is on screen; else in a task
   * after the frame's paint (once for the latest run, however many came in
   * between), or sooner when something here is used or comes into view.
   * @param {Run} run
   */
  setRun(run) {
    this.run = run;
    this.follower.changed();
  }

  /** Whether the readout, poles and schematic show an older run than `this.run`. */
  get behind() {
    return this.follower.behind;
  }

  /** Brings the readout, poles and schematic to `this.run` if they are behind. */
  catchUp() {
    this.follower.catchUp();
  }

  /** Reads `this.run`'s extent and poles and shows it (the follower's update). */
  refresh() {
    const run = this.run;
    if (!run) return;
    const rows = run.rows();
    if (rows === 0) return;
    const geometry = /** @type {Geometry} */ (run.geometry());
    const { low, high, force } = /** @type {{ low: number, high: number, force: number }} */ (run.extent());
    this.extent = { low, high, force, geometry };
    this.cursor.max = String(geometry.t_end);
    this.cursor.step = "any";
    if (Number(this.cursor.value) > geometry.t_end) this.cursor.value = String(geometry.t_end);
    const measured = /** @type {{ settling_time: number | null }} */ (run.metrics()).settling_time;
    const { f_e: finalForce } = /** @type {{ f_e: number }} */ (run.finals());
    try {
      this.poles = { .../** @type {RunPoles} */ (run.poles()), error: null, measured, finalForce };
    } catch (error) {
      this.poles = { poles: [], error: error instanceof Error ? error.message : String(error), measured, finalForce };
    }
    this.show();
    this.drawPoles();
  }

  toggle() {
    this.catchUp();
    this.playing = !this.playing;
    this.playButton.textContent = this.playing ? "Pause" : "Play";
    this.playButton.setAttribute("aria-pressed", String(this.playing));
    if (!this.playing) return;
    if (Number(this.cursor.value) >= Number(this.cursor.max)) this.cursor.value = "0";
    this.lastFrame = performance.now();
    /** @param {number} now */
    const step = (now) => {
      if (!this.playing) return;
      const speed = SPEEDS.includes(Number(this.speed.value)) ? Number(this.speed.value) : 1;
      const t = Number(this.cursor.value) + ((now - this.lastFrame) / 1000) * speed;
      this.lastFrame = now;
      const end = Number(this.cursor.max);
      this.cursor.value = String(Math.min(t, end));
      this.show();
      if (t >= end) this.toggle();
      else requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  /**
   * Space plays or pauses; arrows step 1 % of the run (10 % with Shift).
   * @param {KeyboardEvent} event
   */
  key(event) {
    this.catchUp();
    if (event.key === " ") {
      event.preventDefault();
      this.toggle();
      return;
    }
    /** @type {Partial<Record<string, number>>} */
    const directions = { ArrowRight: 1, ArrowUp: 1, ArrowLeft: -1, ArrowDown: -1 };
    const direction = directions[event.key];
    if (!direction) return;
    event.preventDefault();
    const end = Number(this.cursor.max);
    const stride = end * (event.shiftKey ? 0.1 : 0.01);
    this.cursor.value = String(Math.min(end, Math.max(0, Number(this.cursor.value) + direction * stride)));
    this.show();
  }

  /** The row at the cursor's time, or null. */
  currentRow() {
    if (!this.run || this.run.rows() === 0) return null;
    return this.run.row(this.run.row_at(Number(this.cursor.value)));
  }

  show() {
    if (this.behind) {
      this.catchUp(); // which shows
      return;
    }
    const row = this.currentRow();
    if (!row) return;
    const t = row[this.index.t];
    this.cursorLabel.textContent = `t = ${formatNumber(t)} s`;
    this.cursor.setAttribute("aria-valuetext", `t = ${formatNumber(t)} s`);
    this.readout.dataset.t = String(t);
    // Only a moved cursor: a new run's layers are painted by its draw.
    if (t !== this.notifiedTime) {
      this.notifiedTime = t;
      this.onTime?.(t);
    }
    this.columns.forEach((column, i) => {
      this.readoutCells[i].textContent = `${formatNumber(row[i])} ${column.unit}`;
      this.readoutCells[i].dataset.value = String(row[i]);
    });
    this.drawSchematic(row);
  }

  /**
   * Whether `canvas` is on screen; if not, it is drawn when it comes into view.
   * @param {HTMLCanvasElement} canvas
   */
  paints(canvas) {
    if (this.inView.has(canvas)) return true;
    this.unpainted.add(canvas);
    return false;
  }

  /** The layout or the view changed: re-read the canvases' boxes and colours and draw. */
  redraw() {
    this.catchUp();
    measure(this.schematic);
    measure(this.polePlot);
    const row = this.currentRow();
    if (row) this.drawSchematic(row);
    this.drawPoles();
  }

  /**
   * Fig. 1 of the paper at one row: mass, tissue spring–damper, x_e, x_r, x*_r, F_in, F_e.
   * @param {Float64Array} row
   */
  drawSchematic(row) {
    if (!this.extent || !this.paints(this.schematic)) return;
    const { context, width, height, ink } = fitted(this.schematic);
    context.clearRect(0, 0, width, height);
    context.font = "13px system-ui, sans-serif";
    const { low, high, force, geometry } = this.extent;
    const span = Math.max(high - low, 1e-6);
    const left = 90;
    const right = width - 110;
    /** @param {number} x */
    const toX = (x) => left + ((x - (low - 0.1 * span)) / (1.3 * span)) * (right - left);
    const ground = height * 0.62;
    const x = row[this.index.x];
    const surface = Math.max(x, geometry.x_e);
    const wall = width - 20;

    // Tissue: a spring and a damper from its surface to a fixed wall.
    context.fillStyle = "rgba(214, 96, 77, 0.15)";
    context.fillRect(toX(surface), ground - 70, wall - toX(surface), 70);
    context.strokeStyle = ink;
    context.lineWidth = 1.5;
    context.beginPath();
    const springY = ground - 48;
    const x0 = toX(surface);
    const coils = 8;
    context.moveTo(x0, springY);
    for (let i = 1; i <= coils * 2; i += 1) {
      const along = x0 + ((wall - x0) * i) / (coils * 2 + 1);
      context.lineTo(along, springY + (i % 2 ? -9 : 9));
    }
    context.lineTo(wall, springY);
    const damperY = ground - 20;
    const middle = (x0 + wall) / 2;
    context.moveTo(x0, damperY);
    context.lineTo(middle, damperY);
    context.moveTo(middle - 12, damperY - 8);
    context.lineTo(middle + 12, damperY - 8);
    context.moveTo(middle - 12, damperY + 8);
    context.lineTo(middle + 12, damperY + 8);
    context.moveTo(middle + 12, damperY - 8);
    context.lineTo(middle + 12, damperY + 8);
    context.moveTo(middle + 4, damperY);
    context.lineTo(wall, damperY);
    context.moveTo(wall, ground - 75);
    context.lineTo(wall, ground);
    context.stroke();
    context.fillStyle = ink;
    fillLabel(context, "tissue: k_e δⁿ + b_e δⁿ δ̇", wall - 175, ground + 16);

    // Ground and the robot, a mass whose right face is at x.
    context.beginPath();
    context.moveTo(10, ground);
    context.lineTo(wall, ground);
    context.stroke();
    const face = toX(x);
    context.fillStyle = "rgba(33, 102, 172, 0.85)";
    context.fillRect(face - 60, ground - 60, 60, 60);
    context.fillStyle = "#fff";
    context.fillText("m", face - 36, ground - 26);

    // Positions: x_e, x_r, x*_r.
    /** @type {(at: number, label: string, dash: number[], level: number) => void} */
    const marker = (at, label, dash, level) => {
      context.strokeStyle = ink;
      context.setLineDash(dash);
      context.beginPath();
      context.moveTo(toX(at), ground + 4);
      context.lineTo(toX(at), ground + 18 + level * 14);
      context.stroke();
      context.setLineDash([]);
      context.fillStyle = ink;
      fillLabel(context, label, toX(at) + 3, ground + 16 + level * 14);
    };
    marker(geometry.x_e, "x_e", [], 0);
    marker(row[this.index.x_r], "x_r", [5, 3], 1);
    marker(row[this.index.x_r_star], "x*_r", [2, 3], 2);

    // Forces, length ∝ force, with the scale shown.
    const pixelsPerNewton = (0.3 * width) / force;
    const f_in = row[this.index.f_in];
    const f_e = row[this.index.f_e];
    // F_in pushes the mass (drawn from its back face), F_e pushes back (from its front face).
    arrow(context, face - 60, ground - 100, face - 60 + f_in * pixelsPerNewton, "rgb(33, 102, 172)", `F_in = ${formatNumber(f_in)} N`);
    if (f_e > 0) arrow(context, face, ground - 82, face - f_e * pixelsPerNewton, "rgb(178, 24, 43)", `F_e = ${formatNumber(f_e)} N`);
    const bar = scaleBar(pixelsPerNewton, 120);
    context.strokeStyle = context.fillStyle = ink;
    if (bar) {
      context.beginPath();
      context.moveTo(12, 20);
      context.lineTo(12 + bar.pixels, 20);
      context.stroke();
      context.fillText(`${formatNumber(bar.value)} N`, 14 + bar.pixels, 24);
    }
    context.fillText(`t = ${formatNumber(row[this.index.t])} s`, 12, 42);
  }

  /** The poles in the complex plane, with the predicted and measured settling times. */
  drawPoles() {
    this.catchUp();
    if (!this.poles) return;
    const measured = this.poles.measured;
    const poles = this.poles.poles;
    if (this.poles.error) {
      this.poleNote.textContent = this.poles.error;
      this.polePlot.dataset.poles = "0";
      if (this.paints(this.polePlot)) {
        const { context, width, height } = fitted(this.polePlot);
        context.clearRect(0, 0, width, height);
      }
      return;
    }
    this.polePlot.dataset.poles = String(poles.length);
    this.polePlot.dataset.values = JSON.stringify(poles);
    const predicted = this.poles.predicted_settling_time;
    // b̂_e's pole is 0 in exact arithmetic; the eigenvalue solver leaves
    // rounding (1e-59, of either sign), shown as the 0 the note speaks of.
    const largest = Math.max(...poles.map(([re, im]) => Math.hypot(re, im)));
    /** @param {number} value */
    const part = (value) => (Math.abs(value) <= 1e-9 * largest ? "0" : formatNumber(value).replace(/^-/, "−"));
    const list = poles.map(([re, im]) => (part(im) === "0" ? part(re) : `${part(re)} ${im > 0 ? "+" : "−"} ${part(Math.abs(im))}i`));
    // b̂_e with its subscript, as the controls write it.
    const note =
      `Poles at rest: ${list.join(", ")}. Predicted settling 4/|Re λ| of the slowest: ` +
      `${predicted == null ? "—" : `${formatNumber(predicted)} s`}; measured: ${measured == null ? `never within 2 % of F_d by T (F_e ends at ${formatNumber(this.poles.finalForce)} N)` : `${formatNumber(measured)} s`}. ` +
      (list.includes("0")
        ? "The pole at 0 is b̂_e's: at rest δ̇ = 0, so nothing drives its law, and b̂_e stays where it stopped."
        : poles.length === 2
          ? "The estimates are frozen: only x and ẋ move, and these are the robot's two poles."
          : "");
    this.poleNote.replaceChildren(...labelNodes(note));
    if (!this.paints(this.polePlot)) return;
    const { context, width, height, ink } = fitted(this.polePlot);
    context.clearRect(0, 0, width, height);
    context.font = "12px system-ui, sans-serif";
    // Each axis to its own extent (the ringing's imaginary part is 5× its
    // real part): both labelled at their ends.
    const reachRe = axisReach(poles.map(([re]) => re));
    const reachIm = axisReach(poles.map(([, im]) => im));
    const margin = 30;
    const originX = width - margin;
    const originY = height / 2;
    const scaleRe = (originX - margin) / (1.1 * reachRe);
    const scaleIm = (height / 2 - 16) / (1.1 * reachIm);
    context.strokeStyle = ink;
    context.lineWidth = 1;
    context.beginPath();
    context.moveTo(margin, originY);
    context.lineTo(width - 6, originY);
    context.moveTo(originX, 6);
    context.lineTo(originX, height - 6);
    context.stroke();
    context.fillStyle = ink;
    context.fillText("Re λ (1/s)", margin, originY - 6);
    context.fillText("Im λ (rad/s)", originX - 78, 14);
    context.fillText(formatNumber(-reachRe), originX - reachRe * scaleRe - 12, originY + 14);
    context.fillText(formatNumber(reachIm), originX + 4, originY - reachIm * scaleIm + 4);
    const scale = { re: scaleRe, im: scaleIm };
    context.strokeStyle = "rgb(178, 24, 43)";
    context.lineWidth = 2;
    // A pole beyond the reach (±∞) is drawn at the axis's end.
    /** @type {(value: number, reach: number) => number} */
    const within = (value, reach) => Math.min(reach, Math.max(-reach, value));
    for (const [re, im] of poles) {
      if (Number.isNaN(re) || Number.isNaN(im)) continue;
      const px = originX + within(re, reachRe) * scale.re;
      const py = originY - within(im, reachIm) * scale.im;
      context.beginPath();
      context.moveTo(px - 5, py - 5);
      context.lineTo(px + 5, py + 5);
      context.moveTo(px - 5, py + 5);
      context.lineTo(px + 5, py - 5);
      context.stroke();
    }
  }
}
