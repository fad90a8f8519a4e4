// Frame CPU time in headless Chromium: the app with 60 s of history on
// screen (dist/ with ?speed=4&window=all, waiting until 60 s are simulated),
// then, given a second directory, the one-label baseline built from
// web/bare.html, in the same browser and minute, and the same page's
// reference (`?reference`: 30 sliders, 20 labels and a moving plot of four
// 1200-point lines, egui's stock widgets). Each reads eframe's CPU time per
// frame (the median of 120 frames) and the frame rate over 3 s; with the
// baseline it prints the ratios (frame CPU, first frame) to it, and the
// reference's. The baselines are timed just before and just after the app
// and the ratios are taken against the mean of the two: on a shared
// machine the load drifts within the minute, and one baseline run alone
// was seen anywhere from 0.8 to 5 ms.
import { serve, launch } from './harness.mjs';

const [appDir = 'dist', bareDir] = process.argv.slice(2);
const W = Number(process.env.W ?? 1280);
const H = Number(process.env.H ?? 800);

// Loads `dir`, waits for `ready` (a predicate on window.__dipc), then
// measures; returns { first, cpu, fps, stats }.
async function measure(browser, dir, query, ready) {
  const server = await serve(dir);
  try {
    const page = await (await browser.newContext({ viewport: { width: W, height: H } })).newPage();
    const t0 = Date.now();
    await page.goto(`${server.url}${query}`);
    await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000 });
    const first = Date.now() - t0;
    await page.waitForFunction(ready, null, { timeout: 120000, polling: 500 });
    const a = await page.evaluate(() => ({ ...window.__dipc, now: performance.now() }));
    await page.waitForTimeout(3000);
    const b = await page.evaluate(() => ({ ...window.__dipc, now: performance.now() }));
    const fps = (b.frames - a.frames) / ((b.now - a.now) / 1000);
    await page.close();
    return { first, cpu: b.frameCpuMs, fps, stats: b };
  } finally {
    server.close();
  }
}

// The one-label baseline, or the reference: 150 frames, so the median is
// over the last 120.
async function baseline(browser, when, reference = false) {
  const what = reference ? 'reference (30 sliders, 20 labels, 4×1200-point plot' : 'baseline (one label';
  const bare = await measure(browser, bareDir, reference ? '?reference' : '', () => window.__dipc.frames >= 150);
  console.log(`${what}, ${when}): first frame ${bare.first} ms, median frame CPU ${bare.cpu.toFixed(2)} ms, ${bare.fps.toFixed(1)} fps`);
  return bare;
}

const browser = await launch();
try {
  const before = bareDir && (await baseline(browser, 'before the app'));
  const refBefore = bareDir && (await baseline(browser, 'before the app', true));
  const app = await measure(browser, appDir, '?speed=4&window=all', () => window.__dipc.simT >= 60);
  console.log(`first frame: ${app.first} ms after navigation`);
  console.log(`history ${app.stats.simT.toFixed(1)} s (${app.stats.traceLen} samples): median frame CPU ${app.cpu.toFixed(2)} ms, ${app.fps.toFixed(1)} fps`);
  if (bareDir) {
    const refAfter = await baseline(browser, 'after the app', true);
    const after = await baseline(browser, 'after the app');
    const cpu = (before.cpu + after.cpu) / 2;
    const first = (before.first + after.first) / 2;
    const ref = (refBefore.cpu + refAfter.cpu) / 2;
    console.log(`ratio app/baseline (mean of both): frame CPU ${(app.cpu / cpu).toFixed(2)}x, first frame ${(app.first / first).toFixed(2)}x`);
    console.log(`ratio reference/baseline: frame CPU ${(ref / cpu).toFixed(2)}x; app/reference ${(app.cpu / ref).toFixed(2)}x`);
  }
} finally {
  await browser.close();
}
