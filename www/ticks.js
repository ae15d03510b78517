// @ts-check
// Ticks and scales of the page's own canvases: the gain map's axes and
// colour bar (map-draw.js), the pole plot's axes and the schematic's force
// bar (teach.js). Pure functions of numbers, with no DOM, so that a test can
// call them directly. Each gives a bounded set of finite values inside its
// range for any `lo`, `hi`: equal, a few ulps apart, reversed, ±0,
// subnormal, huge, NaN or ±∞. A tick loop that adds a step below the spacing
// of doubles at `lo` never ends (`v += step` leaves `v` as it was), so ticks
// here are whole multiples of a step that is known to resolve.

/** Most ticks any routine here returns. */
export const MAX_TICKS = 24;

/**
 * Below this span relative to its largest end a range is one value (a
 * metric that barely varies across cells): its ticks could not be told
 * apart at the 3 to 4 significant digits they are written with.
 */
const RESOLVED_SPAN = 1e-9;

/**
 * The finite ends of [lo, hi] in order (`{lo, hi}`), one end if only one is finite, or null if neither is.
 * @param {number} lo
 * @param {number} hi
 * @returns {{ lo: number, hi: number } | null}
 */
export function finiteRange(lo, hi) {
  const ends = [lo, hi].filter(Number.isFinite);
  if (ends.length === 0) return null;
  // -0 and 0 are the same tick.
  const a = Math.min(...ends) + 0;
  const b = Math.max(...ends) + 0;
  return { lo: a, hi: b };
}

/**
 * Whether [lo, hi] (finite, lo ≤ hi) spans more than one value worth a tick.
 * @param {number} lo
 * @param {number} hi
 */
export function resolves(lo, hi) {
  const span = hi - lo;
  // hi − lo overflows for ends of opposite signs near ±1.8e308: then it is wide.
  return span === Infinity || (span > 0 && span > RESOLVED_SPAN * Math.max(Math.abs(lo), Math.abs(hi)));
}

/**
 * The round step (1, 2 or 5 × 10ⁿ) at or above `raw`, or NaN if there is none in doubles.
 * @param {number} raw
 */
function roundStep(raw) {
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  // A subnormal `raw` has no normal power of ten below it; one near 1.8e308 none above.
  if (!(magnitude >= Number.MIN_VALUE && Number.isFinite(magnitude))) return Number.NaN;
  const norm = raw / magnitude;
  const step = (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * magnitude;
  return Number.isFinite(step) ? step : Number.NaN;
}

/**
 * A tick written to 12 significant digits (0.30000000000000004 is 0.3), never −0.
 * @param {number} value
 */
function tidy(value) {
  return Number(value.toPrecision(12)) + 0;
}

/**
 * About `count` round ticks (multiples of 1, 2 or 5 × 10ⁿ) inside [lo, hi],
 * ascending; one tick, `lo`, when the range is one value (equal ends or a
 * few ulps apart); none when neither end is finite.
 * @param {number} lo
 * @param {number} hi
 * @param {number} count
 * @returns {number[]}
 */
export function linearTicks(lo, hi, count) {
  const range = finiteRange(lo, hi);
  if (!range) return [];
  if (!resolves(range.lo, range.hi)) return [range.lo];
  const wanted = Math.min(Math.max(2, Math.round(count) || 2), MAX_TICKS - 1);
  // Halves first, so that the span of ±1.8e308 does not overflow.
  const step = roundStep(range.hi / wanted - range.lo / wanted);
  const first = Math.ceil(range.lo / step - 1e-9);
  const last = Math.floor(range.hi / step + 1e-9);
  if (!(last - first + 1 <= MAX_TICKS)) return [range.lo, range.hi];
  /** @type {number[]} */
  const ticks = [];
  for (let k = first; k <= last; k += 1) {
    const value = tidy(k * step);
    if (value >= range.lo && value <= range.hi && value !== ticks.at(-1)) ticks.push(value);
  }
  return ticks.length > 0 ? ticks : [range.lo, range.hi];
}

/**
 * Ticks of a log scale over [lo, hi]: decades (every few when there are
 * many), with 2 and 5 between them when there are few, ascending; one tick
 * when the range is one value. A range with fewer than two of those inside
 * it, or not all positive, gets linear ticks.
 * @param {number} lo
 * @param {number} hi
 * @returns {number[]}
 */
export function logTicks(lo, hi) {
  const range = finiteRange(lo, hi);
  if (!range) return [];
  if (!(range.lo > 0)) return linearTicks(range.lo, range.hi, 5);
  if (!resolves(range.lo, range.hi)) return [range.lo];
  const bottom = Math.floor(Math.log10(range.lo));
  const top = Math.ceil(Math.log10(range.hi));
  const few = Math.log10(range.hi / range.lo) < 2.5;
  const every = Math.max(1, Math.ceil((top - bottom + 1) / 10));
  /** @type {number[]} */
  const ticks = [];
  for (let e = Math.ceil(bottom / every) * every; e <= top; e += every) {
    for (const m of few ? [1, 2, 5] : [1]) {
      const value = tidy(m * 10 ** e);
      if (value >= range.lo && value <= range.hi) ticks.push(value);
    }
  }
  return ticks.length >= 2 ? ticks : linearTicks(range.lo, range.hi, 4);
}

/**
 * The colour range of the map's cells: `values` are the cells' values
 * (null for none or failed). Returns `{lo, hi, constant, below, above}`
 * over the finite values (`constant`: they are one value, as `resolves`
 * says; `below`, `above`: how many are −∞, +∞), or null when no value is
 * finite.
 * @param {Iterable<number | null>} values
 */
export function colourRange(values) {
  let lo = Infinity;
  let hi = -Infinity;
  let below = 0;
  let above = 0;
  for (const value of values) {
    if (value === null || Number.isNaN(value)) continue;
    if (value === -Infinity) below += 1;
    else if (value === Infinity) above += 1;
    else {
      lo = Math.min(lo, value);
      hi = Math.max(hi, value);
    }
  }
  if (!(lo <= hi)) return null;
  return { lo: lo + 0, hi: hi + 0, constant: !resolves(lo, hi), below, above };
}

/**
 * A scale bar of at most `longest` px for a drawing at `pixelsPerUnit`:
 * `{pixels, value}`, the longest power of ten of the unit that fits, or
 * null when there is none to draw (a scale of 0, NaN or ∞ px per unit, or
 * one at which a power of ten of doubles fits nowhere).
 * @param {number} pixelsPerUnit
 * @param {number} longest
 */
export function scaleBar(pixelsPerUnit, longest) {
  if (!(pixelsPerUnit > 0 && Number.isFinite(pixelsPerUnit) && longest > 0 && Number.isFinite(longest))) return null;
  const value = 10 ** Math.floor(Math.log10(longest / pixelsPerUnit));
  const pixels = value * pixelsPerUnit;
  if (!(value > 0 && Number.isFinite(value) && pixels > 0 && pixels <= longest)) return null;
  return { pixels, value };
}

/**
 * The reach of a plot's axis over `values` (its largest magnitude, at
 * least `least`): what the pole plot scales its two axes to. NaN values
 * are left out; a reach is at most a quarter of the largest double, so
 * that a margin around it stays finite (an infinite value is drawn at the
 * axis's end).
 * @param {Iterable<number>} values
 * @param {number} [least]
 */
export function axisReach(values, least = 1) {
  let reach = least;
  for (const value of values) {
    const magnitude = Math.abs(value);
    if (magnitude > reach) reach = Math.min(magnitude, Number.MAX_VALUE / 4);
  }
  return reach;
}
