// The app's 50×50 (k1, α) sweep in headless Chromium, as a user runs it:
// open Sweep, drag both axes' n to 50, press Run sweep, wait for the last
// cell. With the worker pool (one worker per core), the live run paused
// (software rendering of the playing run takes a core) and playing, and
// with `?workers=0` (every cell on the page's thread, paused); prints each wall time as
// the app measured it (from Run to the last cell, `window.__dipc.sweep`),
// the frame CPU time while it ran, and fails unless both sweeps' results
// are equal bit for bit (their fingerprints). Saves a screenshot of each
// finished heat map (target/sweep-workers-N.png).
//
// Usage: node web/sweep_workers.mjs [dist] [runs] [workers|cancel]
// (`workers`: only the two runs on the pool, not the page-thread one, which
// takes several times as long; .ci/bench alternates these with the native
// CLI. `cancel`: a paused sweep on the pool, then one started, cancelled
// after 1.5 s and started again at once: its time says how long the work
// the workers held when Cancel was pressed kept them.)
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const dist = process.argv[2] ?? 'dist';
const runs = Number(process.argv[3] ?? 1);
const mode = process.argv[4];
const workersOnly = mode === 'workers' || mode === 'cancel';
const TIMEOUT = 180000;
const server = await serve(dist);
const browser = await launch();

/// One sweep on a fresh page with `query`; resolves to the app's report.
async function sweep(query, shot, paused, cancelAfter = 0) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(server.url + query);
  await page.waitForFunction(() => (window.__dipc?.frames ?? 0) > 3, null, { timeout: TIMEOUT });
  const frames = async () => page.evaluate(() => window.__dipc.frames);
  // A few frames, or a moment when nothing asks for one (the run paused).
  const settle = async (n = 3) => {
    const f = await frames();
    await page.waitForFunction((f0) => window.__dipc.frames >= f0, f + n, { timeout: 1500 }).catch(() => {});
  };
  // The top bar's Sweep toggle, then the axes' "n" fields (egui draws no
  // DOM: positions from the 1280×800 layout), each clicked and typed 50.
  if (paused) { await page.mouse.click(PAUSE[0], PAUSE[1]); await settle(); }
  await page.mouse.click(SWEEP_TOGGLE[0], SWEEP_TOGGLE[1]);
  await settle();
  for (const [x, y] of N_FIELDS) {
    await page.mouse.click(x, y);
    await settle();
    await page.keyboard.press('Control+A');
    await page.keyboard.type('50');
    await page.keyboard.press('Enter');
    await settle();
  }
  if (cancelAfter) {
    await page.mouse.click(RUN_BUTTON[0], RUN_BUTTON[1]);
    await page.waitForTimeout(cancelAfter);
    await page.mouse.click(CANCEL_BUTTON[0], CANCEL_BUTTON[1]);
    await settle(2);
    // Cancelled, not missed: no cell is booked a second later (a sweep
    // still running books one every few frames).
    const done = () => page.evaluate(() => window.__dipc.sweep);
    const a = await done();
    await page.waitForTimeout(1000);
    await settle(2);
    const b = await done();
    if (Number.isFinite(b.seconds) || b.done !== a.done) throw new Error(`Cancel was missed (cells ${a.done} then ${b.done} of ${b.total})`);
  }
  const f0 = await frames();
  const sim0 = await page.evaluate(() => [window.__dipc.simT, performance.now()]);
  await page.mouse.click(RUN_BUTTON[0], RUN_BUTTON[1]);
  await page.waitForFunction(() => window.__dipc.sweep !== undefined, null, { timeout: TIMEOUT });
  const cpu = [];
  while (true) {
    const s = await page.evaluate(() => ({ ...window.__dipc.sweep, cpu: window.__dipc.frameCpuMs }));
    if (Number.isFinite(s.cpu)) cpu.push(s.cpu);
    if (Number.isFinite(s.seconds)) {
      const fps = ((await frames()) - f0) / s.seconds;
      // Simulated seconds per wall second meanwhile: the live run keeps
      // its speed (0.5 by default, less while the first swing-up is
      // guided) however few frames are drawn.
      const sim1 = await page.evaluate(() => [window.__dipc.simT, performance.now()]);
      const pace = (sim1[0] - sim0[0]) / ((sim1[1] - sim0[1]) / 1000);
      await settle();
      await page.screenshot({ path: shot });
      await page.close();
      cpu.sort((a, b) => a - b);
      return { ...s, cpuMedian: cpu[cpu.length >> 1], fps, pace, errors };
    }
    await page.waitForTimeout(50);
  }
}

// Positions at 1280×800 (from a screenshot of the Sweep panel).
const SWEEP_TOGGLE = [232, 12];
const PAUSE = [453, 12];
const N_FIELDS = [[1242, 85], [950, 131]];
const RUN_BUTTON = [968, 177];
const CANCEL_BUTTON = [955, 177];

let bad = false;
const prints = new Set();
const workers = new Set();
for (let r = 0; r < runs; r++) {
  const kinds = mode === 'cancel'
    ? [['', 'workers', true], ['', 'workers, after a Cancel', true, 1500]]
    : [['', 'workers', true], ['', 'workers', false], ['?workers=0', 'page thread', true]];
  for (const [query, name, paused, cancelAfter] of workersOnly ? kinds.slice(0, 2) : kinds) {
    const shot = path.resolve(`target/sweep-workers-${query ? 0 : 'all'}${paused ? '-paused' : ''}${cancelAfter ? '-cancel' : ''}.png`);
    const s = await sweep(query, shot, paused, cancelAfter);
    console.log(`chromium sweep ${s.total} cells on ${name} (${s.workers}), live run ${paused ? 'paused' : 'playing'}: ${s.seconds.toFixed(3)} s, frame CPU median ${s.cpuMedian?.toFixed(1)} ms at ${s.fps.toFixed(1)} fps${paused ? '' : `, live run at ${s.pace.toFixed(2)} sim s/s`}, fingerprint ${s.fingerprint}`);
    if (s.total !== 2500) { console.log(`FAIL the sweep had ${s.total} cells, not 2500 (the n fields were missed)`); bad = true; }
    if (s.errors.length) { console.log(`FAIL console errors: ${s.errors.join(' | ')}`); bad = true; }
    prints.add(s.fingerprint);
    workers.add(s.workers);
  }
}
// After a Cancel the workers that held only cancelled work are replaced:
// the restarted sweep must find as many ready as the fresh one did.
if (workers.size !== 1) { console.log('FAIL the sweeps ran on different numbers of workers: ' + [...workers].join(' ')); bad = true; }
if (prints.size !== 1) { console.log('FAIL the sweeps differ: ' + [...prints].join(' ')); bad = true; }
else console.log(`ok   equal results ${mode === 'cancel' ? 'fresh and after a Cancel' : workersOnly ? 'paused and playing' : 'with and without workers'}`);
console.log(`sweep: ${bad ? 'FAILED' : 'ok'} (${runs} run${runs > 1 ? 's' : ''}${mode ? `, ${mode}` : ''})`);
await browser.close();
server.close();
process.exit(bad ? 1 : 0);
