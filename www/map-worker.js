// One gain-map worker: its own wasm instance, started once by map.js and
// kept alive. It runs the cells it is handed, in order, and posts their
// metrics in small batches; between batches it yields to its event loop so
// that a newer request gets through, and it drops a job as soon as a newer
// generation has arrived.
//
// In:  {wasmModule} first, then jobs
//      {generation, query, x, y, points, cells: Int32Array, levelEnds: number[]}
//      (`x`, `y`: the axes, `NAME` or `NAME:LO:HI:lin|log`, see GainMap.axis)
//      (`query`: Model.state_query() of the page; `levelEnds`: positions in
//      `cells` where a refinement level ends, so each level's last batch is
//      posted at once), or {generation, cancel: true}: stop the job running
//      and forget any queued
// Out: {ready: true} once, then per batch
//      {generation, cells: Int32Array, x: Float64Array, y: Float64Array,
//       metrics: Float64Array (8 per cell, NaN = none), failures: [[cell, reason]]}
//      or {generation, error} when the job could not start.
import init, { GainMap, Model } from "./pkg/forcetrack_web.js";

/** A batch ends after this long (or at a level's end), ms. */
const BATCH_MS = 4;
const METRICS_PER_CELL = 8;

let newest = -1;
let queued = null;
let running = false;

// A macrotask that is not clamped like a nested setTimeout (4 ms).
const channel = new MessageChannel();
let resume = null;
channel.port1.onmessage = () => resume?.();
const yieldToEvents = () => new Promise((done) => {
  resume = done;
  channel.port2.postMessage(0);
});

async function run(job) {
  const model = new Model();
  let map;
  try {
    model.apply_state_query(job.query);
    map = new GainMap(model, job.x, job.y, job.points);
  } catch (error) {
    postMessage({ generation: job.generation, error: String(error?.message ?? error) });
    model.free();
    return;
  }
  const out = new Float64Array(METRICS_PER_CELL);
  const ends = [...job.levelEnds, job.cells.length];
  let next = 0;
  try {
    while (next < job.cells.length) {
      if (newest !== job.generation) return;
      const levelEnd = ends.find((end) => end > next);
      const started = performance.now();
      const cells = [];
      const xs = [];
      const ys = [];
      const metrics = [];
      const failures = [];
      while (next < levelEnd && (cells.length === 0 || performance.now() - started < BATCH_MS)) {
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
      };
      postMessage(message, [message.cells.buffer, message.x.buffer, message.y.buffer, message.metrics.buffer]);
      await yieldToEvents();
    }
  } finally {
    map.free();
    model.free();
  }
}

async function drain() {
  if (running) return;
  running = true;
  while (queued) {
    const job = queued;
    queued = null;
    await run(job);
  }
  running = false;
}

// The first message is {wasmModule}: the page's compiled WebAssembly.Module
// (not fetched and compiled again here). Every later one is a job.
let ready = null;

/** Resolves true once the wasm is ready, false if it could not load. */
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
  newest = job.generation;
  if (job.cancel) {
    queued = null; // the running job, if any, stops at its next batch
    return;
  }
  queued = job;
  ready.then((ok) => ok && drain());
};
