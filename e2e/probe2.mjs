import { openPage, loadAndWaitForFirstPlot } from "./browser.mjs";
const url = process.argv[2];
const { page, problems, close } = await openPage(url);
const t0 = Date.now();
page.on("request", r => console.log(Date.now()-t0, "req", r.url()));
page.on("requestfinished", r => console.log(Date.now()-t0, "done", r.url()));
try { await page.goto(url, { timeout: 10000 }); console.log("loaded", Date.now()-t0); } catch (e) { console.log("goto error", e.message.split("\n")[0]); }
console.log(problems);
await close();
