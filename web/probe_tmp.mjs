import { serve, launch } from './harness.mjs';
const server = await serve('dist');
const browser = await launch();
const [w, h] = [+(process.argv[3] ?? 1280), +(process.argv[4] ?? 800)];
const page = await browser.newPage({ viewport: { width: w, height: h } });
page.on('console', (m) => { if (m.type() !== 'warning') console.log('console', m.type(), m.text().slice(0, 200)); });
page.on('crash', () => console.log('PAGE CRASHED'));
await page.goto(server.url + (process.argv[2] ?? ''));
await page.waitForFunction(() => (window.__dipc?.frames ?? 0) > 3, null, { timeout: 90000 });
await page.mouse.click(453, 12);
await page.waitForTimeout(500);
await page.mouse.click(232, 12);
await page.waitForTimeout(1000);
await page.mouse.click(857, 131);
const t0 = Date.now();
for (let i = 0; i < 40; i++) {
  const s = await page.evaluate(() => ({ f: window.__dipc.frames, d: window.__dipc.sweep?.done, s: window.__dipc.sweep?.seconds }));
  console.log(((Date.now() - t0) / 1000).toFixed(1), JSON.stringify(s));
  if (Number.isFinite(s.s)) break;
  await page.waitForTimeout(1000);
}
await page.screenshot({ path: '/tmp/p3.png' });
await browser.close(); server.close();
