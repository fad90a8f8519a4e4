import { serve, launch } from './harness.mjs';
const server = await serve('dist');
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
page.on('console', (m) => { if (m.type() !== 'warning') console.log('console', m.type(), m.text()); });
await page.goto(server.url + (process.argv[2] ?? ''));
await page.waitForFunction(() => (window.__dipc?.frames ?? 0) > 3, null, { timeout: 90000 });
await page.mouse.click(232, 12);
await page.waitForTimeout(1000);
await page.mouse.click(857, 131);
for (let i = 0; i < 12; i++) {
  const s = await page.evaluate(() => ({ f: window.__dipc.frames, d: window.__dipc.sweep?.done, cpu: window.__dipc.frameCpuMs }));
  console.log(JSON.stringify(s));
  await page.waitForTimeout(1000);
}
await page.screenshot({ path: '/tmp/p2.png' });
await browser.close(); server.close();
