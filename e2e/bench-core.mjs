// The core's solve in the page's wasm (`cargo xtask bench-core`): the same
// trial-B solve at ode45's tolerances as `forcetrack bench --ode45 --dt 5`,
// through the page's own Model handle, in headless Chromium. Prints one line
// of key=value (µs per run, medians over batches).
import { loadAndWaitForFirstPlot, openPage, pageUrl } from "./browser.mjs";

const BATCHES = Number(process.env.BENCH_BATCHES ?? 30);
// The page's clock is coarsened to ~0.1 ms (no cross-origin isolation): 400
// runs a batch make its step 0.25 µs a run, under 1 % of one (at 40 a batch
// every figure came out a multiple of 2.5 µs).
const BATCH = Number(process.env.BENCH_BATCH ?? 400);

const url = pageUrl();
const { page, close } = await openPage(url);
try {
  await loadAndWaitForFirstPlot(page, url);
  const result = await page.evaluate(async ([batches, batch]) => {
    // The page's module instance (already initialised by app.js).
    const { Model } = await import("./pkg/forcetrack_web.js");
    const model = new Model();
    model.set_integrator("ode45");
    const figures = model.bench(batches, batch);
    model.free();
    return figures;
  }, [BATCHES, BATCH]);
  const words = Object.entries(result).map(([key, value]) => `${key}=${Number(value).toFixed(2)}`);
  console.log(`wasm ${words.join(" ")}`);
} finally {
  await close();
}
