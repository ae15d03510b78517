// @ts-check
// One gain-map worker: its own wasm instance, started once by map.js and
// kept alive. It runs the chunks of cells it is handed, in order, and posts
// their metrics in small batches; between batches it yields to its event
// loop so that a newer request gets through, and it drops its chunks as soon
// as a newer generation has arrived.
//
// In:  {wasmModule} first, then chunks
//      {generation, query, x, y, points, cells: Int32Array}
//      (`x`, `y`: the axes, `NAME` or `NAME:LO:HI:lin|log`, see GainMap.axis;
//      `query`: Model.state_query() of the page; the panel hands out a map's
//      cells a chunk at a time, never across a level's end), or
//      {generation, cancel: true}: stop the chunk running and forget any queued
// Out: {ready: true} once, then per batch
//      {generation, cells: Int32Array, x: Float64Array, y: Float64Array,
//       metrics: Float64Array (GainMap.metrics_per_cell() a cell, NaN = none), failures: [[cell, reason]],
//       chunkDone: true on a chunk's last batch}
//      or {generation, error} when the chunk could not start.
import init, { GainMap, Model } from "./pkg/forcetrack_web.js";

/**
 * A chunk of a map's cells to run (see "In:" above).
 * @typedef {{ generation: number, query: string, x: string, y: string, points: number, cells: Int32Array, cancel?: boolean }} Job
 */

/** A batch ends after this long (or at its chunk's end), ms. */
const BATCH_MS = 4;

let newest = -1;
/** The chunks of the newest generation not yet started, in order. */
/** @type {Job[]} */
let queued = [];
let running = false;
/** The Model and GainMap of the newest generation (one per map, not per chunk). */
/** @type {{ generation: number, model: Model, map: GainMap } | null} */
let current = null;

// A macrotask that is not clamped like a nested setTimeout (4 ms).
const channel = new MessageChannel();
/** @type {((value?: unknown) => void) | null} */
let resume = null;
channel.port1.onmessage = () => resume?.();
const yieldToEvents = () => new Promise((done) => {
  resume = done;
  channel.port2.postMessage(0);
});

/**
 * The GainMap of `job`'s generation, made at its first chunk; null (the error posted) if it cannot be.
 * @param {Job} job
 */
function mapOf(job) {
  if (current?.generation === job.generation) return current.map;
  current?.map.free();
  current?.model.free();
  current = null;
  const model = new Model();
  try {
    model.apply_state_query(job.query);
    current = { generation: job.generation, model, map: new GainMap(model, job.x, job.y, job.points) };
    return current.map;
  } catch (error) {
    postMessage({ generation: job.generation, error: error instanceof Error ? error.message : String(error) });
    model.free();
    return null;
  }
}

/** @param {Job} job */
async function run(job) {
  const map = mapOf(job);
  if (map === null) return;
  const out = new Float64Array(GainMap.metrics_per_cell());
  let next = 0;
  while (next < job.cells.length) {
    if (newest !== job.generation) return;
    const started = performance.now();
    const cells = [];
    const xs = [];
    const ys = [];
    const metrics = [];
    const failures = [];
    while (next < job.cells.length && (cells.length === 0 || performance.now() - started < BATCH_MS)) {
      const cell = job.cells[next];
      next += 1;
      const failure = map.run_cell(cell, out);
      if (failure !== undefined) failures.push([cell, failure]);
      cells.push(cell);
      xs.push(map.x_of(cell));
      ys.push(map.y_of(cell));
      metrics.push(...out);
    }
    const message = {
      generation: job.generation,
      cells: Int32Array.from(cells),
      x: Float64Array.from(xs),
      y: Float64Array.from(ys),
      metrics: Float64Array.from(metrics),
      failures,
      chunkDone: next === job.cells.length,
    };
    postMessage(message, [message.cells.buffer, message.x.buffer, message.y.buffer, message.metrics.buffer]);
    await yieldToEvents();
  }
}

async function drain() {
  if (running) return;
  running = true;
  for (let job = queued.shift(); job !== undefined; job = queued.shift()) await run(job);
  running = false;
}

// The first message is {wasmModule}: the page's compiled WebAssembly.Module
// (not fetched and compiled again here). Every later one is a chunk or a cancel.
/** @type {Promise<boolean> | null} */
let ready = null;

/**
 * Resolves true once the wasm is ready, false if it could not load.
 * @param {WebAssembly.Module} wasmModule
 */
function start(wasmModule) {
  return init({ module_or_path: wasmModule }).then(
    () => {
      postMessage({ ready: true });
      return true;
    },
    (error) => {
      postMessage({ fatal: `the map's worker could not load the simulation: ${error?.message ?? error}` });
      return false;
    },
  );
}

onmessage = (event) => {
  if (ready === null) {
    ready = start(event.data.wasmModule);
    return;
  }
  const job = event.data;
  // A newer generation drops what is queued; the running chunk stops at its next batch.
  if (job.generation !== newest || job.cancel) queued = [];
  newest = job.generation;
  if (job.cancel) return;
  queued.push(job);
  ready.then((ok) => {
    if (ok) drain();
  });
};
