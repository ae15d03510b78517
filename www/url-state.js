// The page's state in its URL: `?preset=trial-b&k=40&bt=3&integrator=ode45`,
// the Model's own `state_query()` (schema names, only what differs from the
// preset), then the pinned runs and the gain map's axes when they are not
// the defaults:
//   pins=k:40,bt:3;f_max:2;   each pinned run's Run.pin_code(preset), oldest
//                              first, `;` between them: the parameters that
//                              differ from the link's preset (`name:value`,
//                              `,` between), its integrator, controller and
//                              shapes likewise, its own preset only when
//                              another; an empty code is the preset itself
//   map_x=k:5:100:log          an axis: NAME (its slider's range) or
//   map_y=bt                   NAME:LO:HI:lin|log
//   map_points=32              cells per axis (16, 32, 64, 128)
//   map_metric=iae             the metric in colour; map_colour=log its scale
// Every number is printed in its shortest round-trip form, so the link is
// lossless. Read once at load, hostile input made harmless: at most 2,000
// characters read, unknown keys ignored and listed, each bad value refused
// with the message a slider would get while the rest apply, nothing of the
// URL ever reaching innerHTML or a style. Written back with
// history.replaceState at most four times a second.

/** Characters of the query that are read at all. */
export const MAX_QUERY_LENGTH = 2000;
const WRITE_INTERVAL_MS = 250;

/** The selects the URL may set, by key. */
const SELECT_KEYS = ["integrator", "controller", "setpoint", "velocity"];
/** The gain map's keys (handed to its panel). */
const MAP_KEYS = ["map_x", "map_y", "map_points", "map_metric", "map_colour"];
/** Most pinned runs (the page's overlay slots for pins). */
export const MAX_PINS = 5;

/**
 * Applies the URL's query to the Model, the selects and the gain map
 * (`map.applyLinkState`). `refuse(name, message)` records a refused
 * parameter as a slider's refusal is recorded. Returns `{notes, pinCodes}`:
 * notes for the page (unknown keys, repeated keys, a cut query, refused
 * selects and map keys) and the pinned runs' codes, for the caller to run
 * once the Model is set.
 */
export function readUrlState(query, { model, schema, selects, map, refuse, label }) {
  const notes = [];
  const result = { notes, pinCodes: [] };
  let text = query.startsWith("?") ? query.slice(1) : query;
  if (text.length > MAX_QUERY_LENGTH) {
    notes.push(`the link's query was cut to its first ${MAX_QUERY_LENGTH} characters`);
    text = text.slice(0, MAX_QUERY_LENGTH);
  }
  let pairs;
  try {
    pairs = [...new URLSearchParams(text)];
  } catch {
    notes.push("the link's query could not be read");
    return result;
  }
  const names = new Set(schema.map((spec) => spec.name));
  const seen = new Set();
  const unknown = [];
  const repeated = [];
  const first = new Map();
  for (const [key, value] of pairs) {
    if (seen.has(key)) {
      if (!repeated.includes(key)) repeated.push(key);
      continue;
    }
    seen.add(key);
    first.set(key, value);
  }
  if (first.has("preset")) {
    try {
      model.load_preset(first.get("preset"));
    } catch (error) {
      notes.push(`preset: ${error instanceof Error ? error.message : String(error)}`);
    }
  }
  const mapKeys = new Map();
  for (const [key, value] of first) {
    if (key === "preset") continue;
    if (key === "pins") {
      const codes = value.split(";");
      if (codes.length > MAX_PINS) notes.push(`pins: ${codes.length} given, only the first ${MAX_PINS} are kept`);
      result.pinCodes = codes.slice(0, MAX_PINS);
      continue;
    }
    if (MAP_KEYS.includes(key)) {
      mapKeys.set(key, value);
      continue;
    }
    if (SELECT_KEYS.includes(key)) {
      const select = selects[key];
      if ([...select.options].some((option) => option.value === value)) select.value = value;
      else notes.push(`${key}: '${value.slice(0, 40)}' is not one of ${[...select.options].map((o) => o.value).join(", ")}`);
      continue;
    }
    if (!names.has(key)) {
      unknown.push(key.slice(0, 40));
      continue;
    }
    // Only plain decimal numbers: Number() alone would take "0x10", " 5 ", "Infinity".
    const decimal = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(value);
    const number = decimal ? Number(value) : NaN;
    if (!decimal) {
      refuse(key, `${label(key)}: '${value.slice(0, 40)}' from the link is not a number`);
      continue;
    }
    try {
      model.set_param(key, number);
    } catch (error) {
      refuse(key, `${label(key)}: ${error instanceof Error ? error.message : String(error)}`);
    }
  }
  if (mapKeys.size > 0) notes.push(...map.applyLinkState(mapKeys));
  if (unknown.length > 0) notes.push(`ignored unknown keys: ${unknown.slice(0, 10).join(", ")}${unknown.length > 10 ? ", …" : ""}`);
  if (repeated.length > 0) notes.push(`given twice, the first used: ${repeated.slice(0, 10).join(", ")}`);
  return result;
}

/**
 * The query of the page's state: the Model's, then `extras()` (`[[key,
 * value], …]` for the map), then the pins' codes. Pins are left out, the
 * oldest first, while the query would be longer than a link is read.
 */
export function pageQuery(model, extras, pinCodes) {
  const base = [model.state_query(), ...extras.map(([key, value]) => `${key}=${value}`)].join("&");
  for (let first = 0; first <= pinCodes.length; first += 1) {
    const kept = pinCodes.slice(first);
    const query = kept.length > 0 ? `${base}&pins=${kept.join(";")}` : base;
    if (query.length <= MAX_QUERY_LENGTH || kept.length === 0) return query;
  }
  return base;
}

/** Writes the page's state into the URL, at most every 250 ms. */
export class UrlWriter {
  /** `extras()`: the map's `[[key, value], …]`; `pinCodes()`: the pins' codes, oldest first. */
  constructor(model, { extras = () => [], pinCodes = () => [] } = {}) {
    this.model = model;
    this.extras = extras;
    this.pinCodes = pinCodes;
    this.timer = 0;
    this.lastWritten = 0;
  }

  changed() {
    if (this.timer) return;
    const wait = Math.max(0, this.lastWritten + WRITE_INTERVAL_MS - performance.now());
    this.timer = setTimeout(() => {
      this.timer = 0;
      this.lastWritten = performance.now();
      const query = pageQuery(this.model, this.extras(), this.pinCodes());
      const next = query === "preset=trial-b" ? location.pathname : `${location.pathname}?${query}`;
      if (next !== `${location.pathname}${location.search}`) history.replaceState(null, "", next);
    }, wait);
  }
}
