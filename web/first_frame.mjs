// Time to first frame in headless Chromium on localhost: loads dist/ five
// times in fresh contexts (no cache) and prints each time and the median.
import { serve, launch } from './harness.mjs';

const server = await serve(process.argv[2] ?? 'dist');
const browser = await launch();
const times = [];
try {
  for (let i = 0; i < 5; i++) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await ctx.newPage();
    const t0 = Date.now();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000, polling: 10 });
    times.push(Date.now() - t0);
    await ctx.close();
  }
} finally {
  await browser.close();
  server.close();
}
const sorted = [...times].sort((a, b) => a - b);
console.log(`first frame (ms): ${times.join(' ')}; median ${sorted[2]} ms`);
