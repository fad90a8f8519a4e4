// A hand in the browser, as the done-when asks: the page opened on
// a link holding link 2's tip from 3 s to 8 s (the scenario's own
// perturbation, as a recorded gesture replays), played at 4×, must be
// balanced through by LQR (no stop, raise, pump or removal once caught:
// issue 37) and end in LQR with no console error; it saves a screenshot.
// Usage: node web/hold.mjs dist target/hold.png
import { serve, launch } from './harness.mjs';

const [root = 'dist', shot = 'target/hold.png'] = process.argv.slice(2);
const server = await serve(root);
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
page.on('pageerror', (e) => errors.push(String(e)));
await page.goto(`${server.url}?speed=4#v1&hold=tip2:3:8`);
const modes = new Set();
const afterCatch = new Set();
const t0 = Date.now();
let s = null;
while (Date.now() - t0 < 240_000) {
  s = await page.evaluate(() => window.__dipc && { t: window.__dipc.simT, mode: window.__dipc.mode });
  if (s) modes.add(s.mode);
  if (s && s.t > 2.0) afterCatch.add(s.mode);
  if (s && s.t > 18.5) break;
  await page.waitForTimeout(500);
}
await page.screenshot({ path: shot });
await browser.close();
server.close();
console.log(`hold: sim t ${s?.t?.toFixed(2)} s, modes seen: ${[...modes].join(', ')}, after the catch: ${[...afterCatch].join(', ')}, console errors: ${errors.length}`);
const reswung = [...afterCatch].some((m) => ['stop', 'raise', 'pump+', 'pump-', 'remove'].includes(m));
const ok = s && s.t > 18.5 && s.mode === 'lqr' && !reswung && errors.length === 0;
console.log(ok ? 'hold: 1 passed, 0 failed' : 'hold: 0 passed, 1 failed');
process.exit(ok ? 0 : 1);
