// Frame CPU time in headless Chromium with 60 s of history on screen:
// loads dist/ with ?speed=4&window=all, waits until 60 s are simulated,
// then reads the app's own frame statistics (eframe's CPU time per frame,
// median of 120 frames) and the frame rate over 3 s.
import { serve, launch } from './harness.mjs';

const server = await serve(process.argv[2] ?? 'dist');
const browser = await launch();
try {
  const page = await (await browser.newContext({ viewport: { width: Number(process.env.W ?? 1280), height: Number(process.env.H ?? 800) } })).newPage();
  const t0 = Date.now();
  await page.goto(`${server.url}?speed=4&window=all`);
  await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000 });
  console.log(`first frame: ${Date.now() - t0} ms after navigation`);
  await page.waitForFunction(() => window.__dipc.simT >= 60, null, { timeout: 120000, polling: 500 });
  const a = await page.evaluate(() => ({ ...window.__dipc, now: performance.now() }));
  await page.waitForTimeout(3000);
  const b = await page.evaluate(() => ({ ...window.__dipc, now: performance.now() }));
  const fps = (b.frames - a.frames) / ((b.now - a.now) / 1000);
  console.log(`history ${b.simT.toFixed(1)} s (${b.traceLen} samples): median frame CPU ${b.frameCpuMs.toFixed(2)} ms, ${fps.toFixed(1)} fps`);
} finally {
  await browser.close();
  server.close();
}
