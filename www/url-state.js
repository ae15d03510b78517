// @ts-check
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
// URL ever reaching innerHTML or a style. The Model's part is read and
// written by the core's one codec (`read_link`, `state_query`). Written back with
// history.replaceState at most four times a second.

/** @typedef {import("./pkg/forcetrack_web.js").Model} Model */
/**
 * What `Model.read_link` returns: refused parameters (`[name, message]`),
 * the page's own keys (`[key, value]`) and notes on the rest.
 * @typedef {{ refused: [string, string][], page: [string, string][], notes: string[] }} LinkReading
 */
/** The gain map's side of a link (map.js's panel). @typedef {{ applyLinkState(keys: Map<string, string>): string[] }} LinkMap */

/** Characters of the query that are read at all. */
export const MAX_QUERY_LENGTH = 2000;
const WRITE_INTERVAL_MS = 250;

/** The gain map's keys (handed to its panel). */
const MAP_KEYS = ["map_x", "map_y", "map_points", "map_metric", "map_colour"];
/** Most pinned runs (the page's overlay slots for pins). */
export const MAX_PINS = 5;

/**
 * Applies the URL's query to the Model (the core's codec,
 * `Model.read_link`: the same one `state_query` writes), then the page's
 * own keys to the gain map (`map.applyLinkState`). `refuse(name, message)`
 * records a refused parameter as a slider's refusal is recorded. Returns
 * `{notes, pinCodes}`: notes for the page (unknown and repeated keys, a cut
 * query, refused selections and map keys) and the pinned runs' codes, for
 * the caller to run once the Model is set. The selects are the caller's to
 * set from `model.settings()`.
 * @param {string} query
 * @param {{ model: Model, map: LinkMap, refuse: (name: string, message: string) => void, label: (name: string) => string }} page
 * @returns {{ notes: string[], pinCodes: string[] }}
 */
export function readUrlState(query, { model, map, refuse, label }) {
  /** @type {string[]} */
  const notes = [];
  /** @type {{ notes: string[], pinCodes: string[] }} */
  const result = { notes, pinCodes: [] };
  let text = query.startsWith("?") ? query.slice(1) : query;
  if (text.length > MAX_QUERY_LENGTH) {
    notes.push(`the link's query was cut to its first ${MAX_QUERY_LENGTH} characters`);
    text = text.slice(0, MAX_QUERY_LENGTH);
  }
  const reading = /** @type {LinkReading} */ (model.read_link(text, ["pins", ...MAP_KEYS]));
  for (const [name, message] of reading.refused) refuse(name, `${label(name)}: ${message}`);
  /** @type {Map<string, string>} */
  const mapKeys = new Map();
  for (const [key, value] of reading.page) {
    if (key !== "pins") {
      mapKeys.set(key, value);
      continue;
    }
    const codes = value.split(";");
    if (codes.length > MAX_PINS) notes.push(`pins: ${codes.length} given, only the first ${MAX_PINS} are kept`);
    result.pinCodes = codes.slice(0, MAX_PINS);
  }
  if (mapKeys.size > 0) notes.push(...map.applyLinkState(mapKeys));
  notes.push(...reading.notes);
  return result;
}

/**
 * The query of the page's state: the Model's, then `extras()` (`[[key,
 * value], …]` for the map), then the pins' codes. Pins are left out, the
 * oldest first, while the query would be longer than a link is read.
 * @param {Model} model
 * @param {[string, string][]} extras
 * @param {string[]} pinCodes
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
  /**
   * `extras()`: the map's `[[key, value], …]`; `pinCodes()`: the pins' codes, oldest first.
   * @param {Model} model
   * @param {{ extras?: () => [string, string][], pinCodes?: () => string[] }} [sources]
   */
  constructor(model, { extras = () => [], pinCodes = () => [] } = {}) {
    this.model = model;
    this.extras = extras;
    this.pinCodes = pinCodes;
    /** @type {ReturnType<typeof setTimeout> | 0} */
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
