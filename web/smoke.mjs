// Browser smoke test: serves dist/ on 127.0.0.1, opens it in Debian's
// headless Chromium through playwright-core, waits for the app's first
// frames, fails on any console error or panic, saves a screenshot under
// target/, and checks that the wgpu scene drew the cart (its colour).
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const root = path.resolve(process.argv[2] ?? 'dist');
const shot = path.resolve(process.argv[3] ?? 'target/smoke.png');
const CART = [0x3d, 0x7b, 0xe0]; // render::Palette::CART_RGB
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm',
  '.css': 'text/css', '.svg': 'image/svg+xml', '.json': 'application/json' };

const server = http.createServer((req, res) => {
  const rel = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  let file = path.join(root, rel === '/' ? 'index.html' : rel);
  if (!file.startsWith(root) || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const url = `http://127.0.0.1:${server.address().port}/`;

const failures = [];
let passed = 0;
const check = (ok, what) => { if (ok) { passed++; console.log(`ok   ${what}`); } else { failures.push(what); console.log(`FAIL ${what}`); } };

// playwright gives Chromium a new empty profile directory of its own.
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = await (await browser.newContext({ viewport: { width: 1100, height: 700 } })).newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(url);
  // The loading indicator is removed once eframe has started.
  await page.waitForSelector('#loading', { state: 'detached', timeout: 30000 });
  // Let a few frames render.
  await page.waitForTimeout(1500);
  const started = Date.now() - t0;
  const errorBox = await page.$eval('#error', (e) => (e.hidden ? '' : e.textContent));
  check(errorBox === '', `no start-up error shown in the page ${errorBox ? `(${errorBox})` : ''}`);
  fs.mkdirSync(path.dirname(shot), { recursive: true });
  const png = PNG.sync.read(await page.screenshot({ path: shot }));
  let cart = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    const d = Math.abs(png.data[i] - CART[0]) + Math.abs(png.data[i + 1] - CART[1]) + Math.abs(png.data[i + 2] - CART[2]);
    if (d < 12) cart++;
  }
  check(cart > 400, `the scene shows the cart (${cart} pixels of its colour) — screenshot ${shot}`);
  check(errors.length === 0, `no console errors or panics${errors.length ? ':\n  ' + errors.join('\n  ') : ''}`);
  console.log(`app started in ${started} ms (including 1500 ms of frames)`);
} finally {
  await browser.close();
  server.close();
}
console.log(`smoke: ${passed} passed, ${failures.length} failed`);
process.exit(failures.length ? 1 : 0);
