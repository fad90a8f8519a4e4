// A quick drag on a slow machine, as a class does it: the page balancing
// upright, the CPU throttled 4× (2–3 fps here), a press on the cart with no
// hover first, then a 120 px move and the release within 0.3 s, coming
// between two frames; three times on the cart, once on tip 2. Each must
// pull its body: a `drag=BODY:` item more in the page's link (issue 37:
// such a flick was lost, neither a drag nor a pan).
// Usage: node web/flick.mjs [dist]
import { serve, launch } from './harness.mjs';

const root = process.argv[2] ?? 'dist';
const server = await serve(root);
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
page.on('pageerror', (e) => errors.push(String(e)));
// Balancing from the start: x0 … th2d0 upright.
await page.goto(`${server.url}?guide=0#v1&th1_0=1.5707963267948966&th2_0=0`);
await page.waitForFunction(() => (window.__dipc?.frames ?? 0) > 5, null, { timeout: 120000 });
const cdp = await page.context().newCDPSession(page);
await cdp.send('Emulation.setCPUThrottlingRate', { rate: 4 });
const mouse = (type, [x, y]) => cdp.send('Input.dispatchMouseEvent', {
  type, x, y, button: 'left', buttons: type === 'mouseReleased' ? 0 : 1, clickCount: 1,
});
let passed = 0;
const failures = [];
const tries = [['cart', 0], ['cart', 0], ['cart', 0], ['tip2', 2]];
for (const [name, i] of tries) {
  await page.waitForTimeout(1500);
  const before = await page.evaluate(() => ({ scene: window.__dipc.scene, bodies: window.__dipc.bodies, hash: location.hash }));
  const n0 = (before.hash.match(new RegExp(`drag=${name}:`, 'g')) ?? []).length;
  const [bx, by] = before.bodies[i];
  const at = [bx, by + (name === 'cart' ? 8 : 0)];
  const to = [at[0] + 120, at[1]];
  // Not awaited one by one: the three land within a few ms, between frames.
  await Promise.all([
    mouse('mousePressed', at),
    mouse('mouseMoved', [at[0] + 60, at[1]]),
    mouse('mouseMoved', to),
    mouse('mouseReleased', to),
  ]);
  await page.waitForTimeout(2500);
  const after = await page.evaluate(() => ({ scene: window.__dipc.scene, hash: location.hash }));
  const n1 = (after.hash.match(new RegExp(`drag=${name}:`, 'g')) ?? []).length;
  const ok = n1 > n0;
  console.log(`flick on ${name}: drag items ${n0} -> ${n1} ${ok ? 'ok' : 'FAIL (the gesture was lost)'}`);
  if (ok) passed++; else failures.push(name);
}
await browser.close();
server.close();
if (errors.length) { failures.push('console errors'); console.log(errors.join('\n')); }
console.log(`flick: ${passed} passed, ${failures.length} failed`);
process.exit(failures.length ? 1 : 0);
