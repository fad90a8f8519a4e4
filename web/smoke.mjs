// Browser smoke test: serves dist/ on 127.0.0.1 (or tests the server at a
// URL given instead, such as `bash .ci/serve`'s), opens it in Debian's
// headless Chromium through playwright-core at 1280×800 and at 390×844
// (a phone), fails on any console error or panic, saves a screenshot of
// each (target/smoke.png and target/smoke-390x844.png), and checks from the
// pixels that the wgpu scene drew the cart and both links, that the title
// and the caption are drawn, that the upright pendulum spans at least 35 %
// of the scene's height, and (from the app's layout report) that nothing
// floats over the plots' data areas; then that a reload works offline and
// that a panic is shown in the page. Every wait is for a condition, with a
// generous timeout: software-rendered Chromium runs at a few frames per
// second here.
import { PNG } from 'pngjs';
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const shot = path.resolve(process.argv[3] ?? 'target/smoke.png');
const phoneShot = shot.replace(/\.png$/, '-390x844.png');
const CART = [0x3d, 0x7b, 0xe0]; // render::Palette::CART_RGB
// Link colours of render::Palette, light and dark themes.
const LINK1 = [[204, 133, 26], [232, 163, 61]];
const LINK2 = [[191, 56, 51], [217, 84, 79]];
const UPRIGHT_SHARE = 0.35;
const TIMEOUT = 90000;
const root = process.argv[2] ?? 'dist';
const server = /^https?:\/\//.test(root) ? { url: root.replace(/\/?$/, '/'), close() {} } : await serve(root);

const failures = [];
let passed = 0;
const check = (ok, what) => { if (ok) { passed++; console.log(`ok   ${what}`); } else { failures.push(what); console.log(`FAIL ${what}`); } };

// The page as served: no template left unfilled. Trunk's live-reload script
// leaves `{{__TRUNK_ADDRESS__}}` in dist/index.html (trunk fills it only when
// it serves the page itself): served from dist/ by anything else it is a
// console error per retry, so dist/ must be built without it.
const html = await (await fetch(server.url)).text();
const unfilled = [...new Set(html.match(/\{\{[^}]*\}\}/g) ?? [])];
check(unfilled.length === 0, unfilled.length
  ? `the served index.html has unfilled templates ${unfilled.join(', ')}: a build tool's placeholder was never replaced (trunk's live-reload script? see Trunk.toml [serve])`
  : 'the served index.html has no unfilled {{…}} template');

const near = (png, i, c) => Math.abs(png.data[i] - c[0]) + Math.abs(png.data[i + 1] - c[1]) + Math.abs(png.data[i + 2] - c[2]) < 12;
/// Pixels of any of `rgbs` inside `rect` ([x, y, w, h]; whole image if absent), and their bounding box.
function find(png, rgbs, rect) {
  const [x0, y0, w, h] = rect ?? [0, 0, png.width, png.height];
  let n = 0, top = Infinity, bottom = -Infinity;
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(png.height, y0 + h); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(png.width, x0 + w); x++) {
      const i = (y * png.width + x) * 4;
      if (rgbs.some((c) => near(png, i, c))) { n++; top = Math.min(top, y); bottom = Math.max(bottom, y); }
    }
  }
  return { n, top, bottom };
}
/// Pixels inside `rect` that differ clearly from its most common colour (drawn text).
function ink(png, rect) {
  const [x0, y0, w, h] = rect.map(Math.round);
  const counts = new Map();
  const px = [];
  for (let y = y0; y < y0 + h; y++) for (let x = x0; x < x0 + w; x++) {
    const i = (y * png.width + x) * 4;
    const key = (png.data[i] << 16) | (png.data[i + 1] << 8) | png.data[i + 2];
    px.push(i);
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  const bg = [...counts.entries()].sort((a, b) => b[1] - a[1])[0][0];
  const c = [(bg >> 16) & 255, (bg >> 8) & 255, bg & 255];
  return px.filter((i) => Math.abs(png.data[i] - c[0]) + Math.abs(png.data[i + 1] - c[1]) + Math.abs(png.data[i + 2] - c[2]) > 90).length;
}
const overlaps = (a, b) => a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];

/// Opens `query` in a fresh context of the given size and waits for frames.
async function open(viewport, query = '') {
  const page = await (await browser.newContext({ viewport })).newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(server.url + query);
  // The loading indicator is removed once eframe has started.
  await page.waitForSelector('#loading', { state: 'detached', timeout: TIMEOUT });
  await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: TIMEOUT });
  return { page, errors, firstFrame: Date.now() - t0 };
}

/// The checks at one viewport; `file` is where its screenshot goes.
async function atSize(viewport, file) {
  const tag = `${viewport.width}×${viewport.height}`;
  const { page, errors, firstFrame } = await open(viewport);
  // Wait for the run to play (no fixed sleep: the frame rate varies a lot).
  const played = await page
    .waitForFunction(() => window.__dipc.simT > 0.5 && window.__dipc.traceLen > 100, null, { timeout: TIMEOUT, polling: 250 })
    .then(() => true, () => false);
  const stats = await page.evaluate(() => window.__dipc);
  check(played, `${tag}: the run plays and the plots have data (t = ${stats.simT.toFixed(2)} s, ${stats.traceLen} samples)`);
  const errorBox = await page.$eval('#error', (e) => (e.hidden ? '' : e.textContent));
  check(errorBox === '', `${tag}: no start-up error shown in the page ${errorBox ? `(${errorBox})` : ''}`);
  fs.mkdirSync(path.dirname(file), { recursive: true });
  const png = PNG.sync.read(await page.screenshot({ path: file }));
  const now = await page.evaluate(() => window.__dipc);
  const [cart, l1, l2] = [find(png, [CART], now.scene).n, find(png, LINK1, now.scene).n, find(png, LINK2, now.scene).n];
  check(cart > 300, `${tag}: the scene shows the cart (${cart} pixels of its colour) — screenshot ${file}`);
  check(l1 > 100 && l2 > 100, `${tag}: the scene shows both links (${l1} and ${l2} pixels)`);
  const [ti, ci] = [ink(png, now.title), ink(png, now.captionRect)];
  check(ti > 150 && now.title[2] > 100, `${tag}: the title is drawn (${ti} text pixels in ${now.title.map(Math.round)})`);
  check(ci > 150 && now.caption.length > 10, `${tag}: the caption is drawn (${ci} text pixels): "${now.caption}"`);
  const floating = now.overlays.filter((o) => now.plots.some((p) => overlaps(o, p)));
  const inPlots = [now.scene, now.captionRect, now.title].filter((r) => now.plots.some((p) => overlaps(r, p)));
  check(now.plots.length === 2 && floating.length === 0 && inPlots.length === 0,
    `${tag}: nothing overlaps the plots' data areas (${now.plots.length} plots, ${now.overlays.length} floating layers, ${floating.length + inPlots.length} overlapping)`);
  check(errors.length === 0, `${tag}: ${errors.length} console errors or panics${errors.length ? ':\n  ' + errors.slice(0, 10).join('\n  ') : ''}`);
  console.log(`${tag}: first frame ${firstFrame} ms after navigation; ${stats.frames} frames; median frame CPU ${now.frameCpuMs.toFixed(2)} ms`);
  await page.context().close();
  // Upright under LQR (at 4× to get there sooner): the links' pixels span
  // at least UPRIGHT_SHARE of the scene's height once the view has settled.
  const fast = await open(viewport, '?speed=4');
  const upright = await fast.page
    .waitForFunction(() => window.__dipc.mode === 'lqr' && window.__dipc.simT > 10, null, { timeout: TIMEOUT, polling: 250 })
    .then(() => true, () => false);
  const up = PNG.sync.read(await fast.page.screenshot());
  const u = await fast.page.evaluate(() => window.__dipc);
  const links = find(up, [...LINK1, ...LINK2], u.scene);
  const share = (links.bottom - links.top + 1) / u.scene[3];
  check(upright && share >= UPRIGHT_SHARE,
    `${tag}: the upright pendulum spans ${(100 * share).toFixed(0)} % of the scene's height (≥ ${100 * UPRIGHT_SHARE} %; mode ${u.mode} at t = ${u.simT.toFixed(1)} s, scene ${u.scene.map(Math.round)})`);
  check(fast.errors.length === 0, `${tag} at 4×: ${fast.errors.length} console errors${fast.errors.length ? ':\n  ' + fast.errors.slice(0, 10).join('\n  ') : ''}`);
  await fast.page.context().close();
}

const browser = await launch();
try {
  await atSize({ width: 1280, height: 800 }, shot);
  await atSize({ width: 390, height: 844 }, phoneShot);
  // Offline once loaded: the service worker's cache serves a reload.
  const { page } = await open({ width: 1100, height: 700 });
  await page.evaluate(() => navigator.serviceWorker.ready);
  await page.reload();
  await page.waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: TIMEOUT });
  await page.context().setOffline(true);
  await page.reload();
  const offline = await page
    .waitForFunction(() => window.__dipc && window.__dipc.frames >= 1, null, { timeout: TIMEOUT })
    .then(() => true, () => false);
  check(offline, 'offline: a reload without network still starts the app (service worker)');
  await page.context().setOffline(false);
  // A panic is shown in the page with a reload button (test hook ?panic-test=1).
  const crash = await page.context().newPage();
  await crash.goto(`${server.url}?panic-test=1`);
  const shown = await crash
    .waitForSelector('#error:not([hidden]) #reload', { timeout: TIMEOUT })
    .then(() => true, () => false);
  const text = shown ? await crash.$eval('#error', (e) => e.textContent) : '';
  check(shown && text.includes('panicked'), `a panic is shown in the page with a reload button${text ? ` ("${text.slice(0, 80)}…")` : ''}`);
} finally {
  await browser.close();
  server.close();
}
console.log(`smoke: ${passed} passed, ${failures.length} failed`);
process.exit(failures.length ? 1 : 0);
