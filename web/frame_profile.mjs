// Where the app's frame goes in headless Chromium: Chrome's sampling
// profiler (CDP Profiler, ~0.2 ms a sample here) over `secs` seconds once
// 60 s are simulated (`?speed=4&window=all`, as web/frame_time.mjs), then
// each function's self and inclusive time a frame. Samples are weighted by
// the time to the next one: on two busy cores the sampler is late, and
// unweighted counts missed two thirds of eframe's frame time. Function
// names need a dist whose wasm keeps them: index.html's app link with
// data-wasm-opt="0" data-keep-debug, then `wasm-opt -Oz -g` on the built
// *_bg.wasm and the integrity attributes removed (docs/performance.md).
//   node web/frame_profile.mjs <dist> [secs=10] [top=40]
import { serve, launch } from './harness.mjs';

const [dir = 'dist', secs = '10', top = '40'] = process.argv.slice(2);
const browser = await launch();
const server = await serve(dir);
let profile, frames, frameCpu;
try {
  const page = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
  await page.goto(`${server.url}?speed=4&window=all`);
  await page.waitForFunction(() => window.__dipc && window.__dipc.simT >= 60, null, { timeout: 180000, polling: 500 });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 100 });
  const a = await page.evaluate(() => window.__dipc.frames);
  await cdp.send('Profiler.start');
  await page.waitForTimeout(Number(secs) * 1000);
  ({ profile } = await cdp.send('Profiler.stop'));
  const b = await page.evaluate(() => ({ ...window.__dipc }));
  frames = b.frames - a;
  frameCpu = b.frameCpuMs;
} finally {
  await browser.close();
  server.close();
}

const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const parent = new Map();
for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
const weight = new Map();
profile.samples.forEach((id, i) => weight.set(id, (weight.get(id) ?? 0) + (profile.timeDeltas[i + 1] ?? 0)));
const name = (id) => (byId.get(id).callFrame.functionName || '(anonymous)').replace(/::h[0-9a-f]{16}$/, '');
const self = new Map();
const incl = new Map();
let busy = 0;
for (const [id, us] of weight) {
  if (['(idle)', '(program)'].includes(name(id))) continue;
  busy += us;
  self.set(name(id), (self.get(name(id)) ?? 0) + us);
  const seen = new Set();
  for (let q = id; q !== undefined; q = parent.get(q)) {
    if (!seen.has(name(q))) incl.set(name(q), (incl.get(name(q)) ?? 0) + us);
    seen.add(name(q));
  }
}
const ms = (us) => (us / 1000 / frames).toFixed(3).padStart(7);
const pct = (us) => ((100 * us) / busy).toFixed(1).padStart(5);
console.log(`${frames} frames; eframe's frame CPU ${frameCpu.toFixed(2)} ms; sampled busy ${ms(busy)} ms a frame`);
for (const [title, m] of [['self', self], ['inclusive', incl]]) {
  console.log(`--- ${title} (ms a frame, % of busy)`);
  for (const [f, us] of [...m].sort((x, y) => y[1] - x[1]).slice(0, Number(top))) {
    console.log(`${ms(us)} ${pct(us)}  ${f.slice(0, 120)}`);
  }
}
