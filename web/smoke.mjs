// Browser smoke test: serves dist/ on 127.0.0.1, opens it in Debian's
// headless Chromium through playwright-core, waits for the app's first
// frames, fails on any console error or panic, saves a screenshot under
// target/, checks that the wgpu scene drew the cart (its colour), that a
// reload works offline, and that a panic is shown in the page.
import { PNG } from 'pngjs';
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const shot = path.resolve(process.argv[3] ?? 'target/smoke.png');
const CART = [0x3d, 0x7b, 0xe0]; // render::Palette::CART_RGB
// Link colours of render::Palette, light and dark themes.
const LINK1 = [[204, 133, 26], [232, 163, 61]];
const LINK2 = [[191, 56, 51], [217, 84, 79]];
const server = await serve(process.argv[2] ?? 'dist');

const failures = [];
let passed = 0;
const check = (ok, what) => { if (ok) { passed++; console.log(`ok   ${what}`); } else { failures.push(what); console.log(`FAIL ${what}`); } };

const browser = await launch();
try {
  const page = await (await browser.newContext({ viewport: { width: 1100, height: 700 } })).newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(server.url);
  // The loading indicator is removed once eframe has started.
  await page.waitForSelector('#loading', { state: 'detached', timeout: 30000 });
  await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000 });
  const firstFrame = Date.now() - t0;
  // Let the run play for a few seconds.
  await page.waitForTimeout(4000);
  const stats = await page.evaluate(() => window.__dipc);
  const errorBox = await page.$eval('#error', (e) => (e.hidden ? '' : e.textContent));
  check(errorBox === '', `no start-up error shown in the page ${errorBox ? `(${errorBox})` : ''}`);
  fs.mkdirSync(path.dirname(shot), { recursive: true });
  const png = PNG.sync.read(await page.screenshot({ path: shot }));
  const count = (rgbs) => {
    let n = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      for (const c of rgbs) {
        const d = Math.abs(png.data[i] - c[0]) + Math.abs(png.data[i + 1] - c[1]) + Math.abs(png.data[i + 2] - c[2]);
        if (d < 12) { n++; break; }
      }
    }
    return n;
  };
  const [cart, l1, l2] = [count([CART]), count(LINK1), count(LINK2)];
  check(cart > 400, `the scene shows the cart (${cart} pixels of its colour) — screenshot ${shot}`);
  check(l1 > 100 && l2 > 100, `the scene shows both links (${l1} and ${l2} pixels)`);
  check(stats.simT > 0.5 && stats.traceLen > 100, `the run plays and the plots have data (t = ${stats.simT.toFixed(2)} s, ${stats.traceLen} samples)`);
  check(errors.length === 0, `no console errors or panics${errors.length ? ':\n  ' + errors.join('\n  ') : ''}`);
  console.log(`first frame ${firstFrame} ms after navigation; ${stats.frames} frames; median frame CPU ${stats.frameCpuMs.toFixed(2)} ms`);
  // Offline once loaded: the service worker's cache serves a reload.
  await page.evaluate(() => navigator.serviceWorker.ready);
  await page.reload();
  await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000 });
  await page.context().setOffline(true);
  await page.reload();
  const offline = await page
    .waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: 30000 })
    .then(() => true, () => false);
  check(offline, 'offline: a reload without network still starts the app (service worker)');
  await page.context().setOffline(false);
  // A panic is shown in the page with a reload button (test hook ?panic-test=1).
  const crash = await page.context().newPage();
  await crash.goto(`${server.url}?panic-test=1`);
  const shown = await crash
    .waitForSelector('#error:not([hidden]) #reload', { timeout: 30000 })
    .then(() => true, () => false);
  const text = shown ? await crash.$eval('#error', (e) => e.textContent) : '';
  check(shown && text.includes('panicked'), `a panic is shown in the page with a reload button${text ? ` ("${text.slice(0, 80)}…")` : ''}`);
} finally {
  await browser.close();
  server.close();
}
console.log(`smoke: ${passed} passed, ${failures.length} failed`);
process.exit(failures.length ? 1 : 0);
