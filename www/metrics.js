// @ts-check
// The metrics strip: every `[data-metric]` cell, filled from a Run. Units
// come from the core's tables (Run.metric_specs(), Model.schema()), not from
// this file.

/** @typedef {import("./pkg/forcetrack_web.js").Run} Run */
/** A row of Run.metric_specs() or Model.schema(): what the strip uses of it. @typedef {{ name: string, unit: string, meaning?: string }} Spec */
/** Per metric, below what its value is rounding (noiseFloors). @typedef {Partial<Record<string, number>>} Floors */

/**
 * `value` to `digits` decimals; a smaller one in exponent form (1.2e-7), or
 * as 0 when it is within `floor` of 0 (rounding, not a result).
 * @param {number | null | undefined} value
 * @param {number} digits
 * @param {string | undefined} unit
 * @param {number} [floor]
 */
function fmt(value, digits, unit, floor = 0) {
  if (value === null || value === undefined || !Number.isFinite(value)) return "—";
  const magnitude = Math.abs(value);
  const text = magnitude <= floor
    ? (0).toFixed(digits)
    : magnitude < 10 ** -digits ? value.toExponential(1) : value.toFixed(digits);
  return unit ? `${text} ${unit}` : text;
}

/**
 * Below what a metric of `run` is rounding rather than a result: 1e-8 of its
 * scale (F_d, k_e; the overshoot is relative already), ten times the
 * accurate integrator's rtol. Without it a settled run read "overshoot
 * 5.5e-12 %" and "final F_e − F_d -4.4e-14 N".
 * @param {Run} run
 * @returns {Floors}
 */
export function noiseFloors(run) {
  const relative = 1e-8;
  return {
    overshoot_pct: 100 * relative,
    final_force_error: relative * Math.abs(run.param("fd")),
    final_k_hat_error: relative * Math.abs(run.param("ke")),
  };
}

/** Decimals shown per metric, and what a missing value means. */
/** @type {Partial<Record<string, number>>} */
const DIGITS = {
  contact_time: 3,
  settling_time: 3,
  peak_force: 4,
  overshoot_pct: 2,
  final_force_error: 5,
  final_k_hat_error: 3,
  iae: 4,
  peak_abs_f_in: 3,
  tracking_rms: 4,
  tracking_max: 4,
  final_b_hat: 3,
  baseline_final_force: 4,
};
/** @type {Partial<Record<string, string>>} */
const MISSING = {
  contact_time: "never",
  settling_time: "not within T",
  final_k_hat_error: "none identifiable",
  tracking_rms: "T ends first",
  tracking_max: "T ends first",
  baseline_final_force: "off",
};

/**
 * A metric's value as the page shows it (`null`: what its absence means);
 * `floors`: the run's noiseFloors.
 * @param {string} key
 * @param {number | null | undefined} value
 * @param {string | undefined} unit
 * @param {Floors} [floors]
 */
export function formatMetric(key, value, unit, floors = {}) {
  const missing = MISSING[key];
  return (value === null || value === undefined) && missing
    ? missing
    : fmt(value, DIGITS[key] ?? 4, unit, floors[key] ?? 0);
}

/**
 * A run's final values (Run.finals()) that the strip shows.
 * @param {Run} run
 * @returns {{ b_hat: number, f_e: number }}
 */
function finals(run) {
  return /** @type {{ b_hat: number, f_e: number }} */ (run.finals());
}

/**
 * What the strip shows: the metrics by name, whether F_d moves, and the
 * run's noise floors.
 * @typedef {{ [metric: string]: number | null | boolean | Floors, moving: boolean, floors: Floors }} StripValues
 */

export class MetricsStrip {
  /**
   * `metricSpecs`: Run.metric_specs(); `schema`: Model.schema() (for the
   * units of the two cells that are final values, b̂_e and the baseline F_e).
   * @param {HTMLElement} root
   * @param {Spec[]} metricSpecs
   * @param {Spec[]} schema
   */
  constructor(root, metricSpecs, schema) {
    this.cells = [...root.querySelectorAll(/** @type {"td"} */ ("[data-metric]"))];
    /** @param {string} name */
    const unitOf = (name) => schema.find((spec) => spec.name === name)?.unit ?? "";
    /** @type {Record<string, string>} */
    this.units = Object.fromEntries(metricSpecs.map((spec) => [spec.name, spec.unit]));
    this.units.final_b_hat = unitOf("be");
    this.units.baseline_final_force = unitOf("fd");
    const meanings = Object.fromEntries(metricSpecs.map((spec) => [spec.name, spec.meaning]));
    for (const cell of this.cells) {
      const meaning = meanings[cell.dataset.metric ?? ""];
      if (meaning) cell.title = meaning;
    }
    // 10, 5 or 2 equal columns by the strip's own width, so every row is
    // full (style.css, "Layout at every width"); its width does not depend
    // on its columns, so this never loops.
    new ResizeObserver(([entry]) => {
      const width = entry.contentBoxSize[0].inlineSize;
      const columns = String(width >= 1400 ? 10 : width >= 560 ? 5 : 2);
      if (root.dataset.columns !== columns) root.dataset.columns = columns;
    }).observe(root);
  }

  /**
   * The values the strip shows for `run` (and the baseline's F_e, or null).
   * @param {Run} run
   * @param {Run | null | undefined} baseline
   * @returns {StripValues}
   */
  static values(run, baseline) {
    return {
      ...run.metrics(),
      // Against a moving F_d(t) the overshoot and the settling time measure
      // the lag: the tracking metrics are shown instead.
      moving: ["sine", "ramp"].includes(/** @type {{ setpoint: string }} */ (run.settings()).setpoint),
      final_b_hat: finals(run).b_hat,
      baseline_final_force: baseline ? finals(baseline).f_e : null,
      floors: noiseFloors(run),
    };
  }

  /** @param {StripValues} values */
  show(values) {
    for (const cell of this.cells) {
      const row = /** @type {HTMLElement} */ (cell.parentElement);
      const shownFor = row.dataset.shownFor;
      if (shownFor) row.hidden = shownFor !== (values.moving ? "moving" : "fixed");
      const key = cell.dataset.metric ?? "";
      const value = values[key];
      const text = formatMetric(key, typeof value === "number" ? value : null, this.units[key], values.floors);
      if (cell.textContent !== text) cell.textContent = text;
    }
  }
}
