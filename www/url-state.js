// The page's state in its URL: `?preset=trial-b&k=40&bt=3&integrator=ode45`,
// the Model's own `state_query()` (schema names, only what differs from the
// preset). Read once at load, hostile input made harmless: at most 2,000
// characters read, unknown keys ignored and listed, each bad value refused
// with the message a slider would get while the rest apply, nothing of the
// URL ever reaching innerHTML or a style. Written back with
// history.replaceState at most four times a second.

/** Characters of the query that are read at all. */
export const MAX_QUERY_LENGTH = 2000;
const WRITE_INTERVAL_MS = 250;

/** The selects the URL may set, by key. */
const SELECT_KEYS = ["integrator", "controller", "setpoint", "velocity"];

/**
 * Applies the URL's query to the Model and the selects. `refuse(name, message)`
 * records a refused parameter as a slider's refusal is recorded. Returns
 * notes for the page (unknown keys, repeated keys, a cut query).
 */
export function readUrlState(query, { model, schema, selects, refuse, label }) {
  const notes = [];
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
    return notes;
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
  for (const [key, value] of first) {
    if (key === "preset") continue;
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
  if (unknown.length > 0) notes.push(`ignored unknown keys: ${unknown.slice(0, 10).join(", ")}${unknown.length > 10 ? ", …" : ""}`);
  if (repeated.length > 0) notes.push(`given twice, the first used: ${repeated.slice(0, 10).join(", ")}`);
  return notes;
}

/** Writes the Model's state into the URL, at most every 250 ms. */
export class UrlWriter {
  constructor(model) {
    this.model = model;
    this.timer = 0;
    this.lastWritten = 0;
  }

  changed() {
    if (this.timer) return;
    const wait = Math.max(0, this.lastWritten + WRITE_INTERVAL_MS - performance.now());
    this.timer = setTimeout(() => {
      this.timer = 0;
      this.lastWritten = performance.now();
      const query = this.model.state_query();
      const next = query === "preset=trial-b" ? location.pathname : `${location.pathname}?${query}`;
      if (next !== `${location.pathname}${location.search}`) history.replaceState(null, "", next);
    }, wait);
  }
}
