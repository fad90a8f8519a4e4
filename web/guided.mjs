// The page's guided first swing-up as a slow machine shows it: the CPU
// throttled (CDP, 4× by default), a screenshot every 1.5 s until the
// catch; prints each frame's instant, mode and caption, and fails unless
// the first frame shows t = 0… (the clock starts with the first painted
// frame), the brake's caption was on screen and every pump had six frames.
// Usage: node web/guided.mjs [dist] [out-dir] [throttle]
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const [root = 'dist', out = 'target/guided', rate = '4'] = process.argv.slice(2);
fs.mkdirSync(out, { recursive: true });
const server = await serve(root);
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const cdp = await page.context().newCDPSession(page);
await cdp.send('Emulation.setCPUThrottlingRate', { rate: Number(rate) });
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
// Every frame the app publishes, recorded in the page (a poll from here
// would miss frames and slow the page down).
await page.addInitScript(() => {
  window.__rec = [];
  const loop = () => {
    const d = window.__dipc;
    const r = window.__rec;
    if (d && (r.length === 0 || r[r.length - 1].f !== d.frames)) {
      r.push({ f: d.frames, t: d.simT, mode: d.mode, caption: d.caption, wall: performance.now() / 1000 });
    }
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
});
await page.goto(server.url);
const t0 = Date.now();
let shots = 0;
let frames = [];
while (Date.now() - t0 < 180_000) {
  await page.waitForTimeout(1500);
  if (shots < 40) await page.screenshot({ path: path.join(out, `s${String(++shots).padStart(2, '0')}.png`) });
  frames = await page.evaluate(() => window.__rec);
  if (frames.filter((x) => x.mode === 'lqr').length > 6) break;
}
await browser.close();
server.close();
const w0 = frames[0].wall;
for (const f of frames) console.log(`${(f.wall - w0).toFixed(2)} s  frame ${f.f}  t = ${f.t.toFixed(4)}  ${f.mode}  | ${f.caption}`);
const walls = frames.map((f) => f.wall);
const fps = frames.length / (walls[walls.length - 1] - walls[0]);
const brake = frames.some((f) => f.caption.startsWith('brake'));
// Distinct instants shown in each pump (a run of pump+/pump- frames).
const pumps = [];
for (const f of frames) {
  const pump = f.mode.startsWith('pump');
  if (pump && (pumps.length === 0 || pumps[pumps.length - 1].done)) pumps.push({ ts: new Set(), done: false });
  if (pump) pumps[pumps.length - 1].ts.add(f.t);
  else if (pumps.length) pumps[pumps.length - 1].done = true;
}
const fewest = Math.min(...pumps.map((p) => p.ts.size));
console.log(`guided: ${frames.length} frames polled at ~${fps.toFixed(1)} fps (throttle ${rate}×); first t = ${frames[0].t}; brake caption seen: ${brake}; pumps ${pumps.length}, fewest pictures ${fewest}; console errors ${errors.length}`);
const ok = frames[0].t < 0.01 && brake && pumps.length >= 3 && fewest >= 6 && errors.length === 0;
console.log(ok ? 'guided: 1 passed, 0 failed' : 'guided: 0 passed, 1 failed');
process.exit(ok ? 0 : 1);
