// The app's robustness scorecard and its gain search in headless Chromium,
// on the worker pool, as a user runs them: pause the live run (the sweep's
// "paused" case: software rendering of a playing run takes a core), open
// Robustness from the top bar and press Run scorecard, or open Tune and
// press Start with the window's defaults; wait for the last result. Prints
// each wall time as the app measured it (from the press to the frame that
// booked the last result: `window.__dipc.robustness` / `.tune`, `seconds`),
// the workers it ran on and what it found, as `dipc robustness` and `dipc
// tune` print it (their summary lines), and fails on a console error, a
// card or search that is not the default one, or two runs that differ.
// With `cpu`, also where Chromium's CPU went meanwhile (per thread name,
// from /proc/PID/task/*/stat: the workers, the page's main thread, the
// rasteriser).
//
// Usage: node web/robustness_workers.mjs [dist] [runs] [robustness|tune|both] [cpu]
// (.ci/bench alternates one run of each with `dipc robustness --preset
// paper --threads 2` and `dipc tune … --threads 2`.)
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const dist = process.argv[2] ?? 'dist';
const runs = Number(process.argv[3] ?? 1);
const which = process.argv[4] ?? 'both';
const cpuMode = process.argv[5] === 'cpu';
const TIMEOUT = 300000;
const server = await serve(dist);
const browser = await launch();

// Positions at 1280×800 (from screenshots of the top bar and of each
// window, which opens in the right-hand panel).
const PAUSE = [453, 12];
const ROBUSTNESS_TOGGLE = [309, 12];
const RUN_SCORECARD = [977, 154];
const TUNE_TOGGLE = [381, 12];
const TUNE_START = [950, 284];
// The default card: 6 criteria × 5 levels × 3 runs; the default search: 4 parts.
const TOTAL = { robustness: 90, tune: 4 };

/// This script's descendants: the Chromium it launched (not another
/// engineer's browser on the same machine).
function descendants() {
  const children = new Map();
  for (const pid of fs.readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    let stat;
    try { stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8'); } catch { continue; }
    const ppid = stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1];
    if (!children.has(ppid)) children.set(ppid, []);
    children.get(ppid).push(pid);
  }
  const out = [];
  const todo = [String(process.pid)];
  while (todo.length) for (const c of children.get(todo.pop()) ?? []) { out.push(c); todo.push(c); }
  return out;
}

/// CPU seconds (utime + stime) of every thread of Chromium's processes,
/// by thread name (`comm`, digits folded: "ThreadPoolForeg…").
function chromiumThreads() {
  const hz = 100;
  const out = new Map();
  for (const pid of descendants()) {
    let cmd;
    try { cmd = fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8'); } catch { continue; }
    if (!cmd.includes('chromium')) continue;
    const type = (cmd.match(/--type=([a-z-]+)/) ?? [, 'browser'])[1];
    let tasks;
    try { tasks = fs.readdirSync(`/proc/${pid}/task`); } catch { continue; }
    for (const tid of tasks) {
      let stat;
      try { stat = fs.readFileSync(`/proc/${pid}/task/${tid}/stat`, 'utf8'); } catch { continue; }
      const comm = stat.slice(stat.indexOf('(') + 1, stat.lastIndexOf(')'));
      const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      const secs = (Number(f[11]) + Number(f[12])) / hz;
      out.set(`${pid}/${tid}`, { name: `${type}:${comm.replace(/\d+/g, '#')}`, secs });
    }
  }
  return out;
}

/// Per thread name, the CPU seconds spent between two snapshots.
function cpuBetween(a, b) {
  const by = new Map();
  for (const [k, t] of b) {
    const d = t.secs - (a.get(k)?.secs ?? 0);
    if (d > 0) by.set(t.name, (by.get(t.name) ?? 0) + d);
  }
  return [...by].sort((x, y) => y[1] - x[1]);
}

/// One scorecard or search on a fresh page; resolves to the app's report.
async function once(kind) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(server.url);
  await page.waitForFunction(() => (window.__dipc?.frames ?? 0) > 3, null, { timeout: TIMEOUT });
  const frames = async () => page.evaluate(() => window.__dipc.frames);
  const settle = async (n = 3) => {
    const f = await frames();
    await page.waitForFunction((f0) => window.__dipc.frames >= f0, f + n, { timeout: 1500 }).catch(() => {});
  };
  await page.mouse.click(PAUSE[0], PAUSE[1]);
  await settle();
  const [toggle, button] = kind === 'robustness' ? [ROBUSTNESS_TOGGLE, RUN_SCORECARD] : [TUNE_TOGGLE, TUNE_START];
  await page.mouse.click(toggle[0], toggle[1]);
  await settle();
  // The pool's workers have loaded (ready) by now: the page has drawn for
  // a few seconds. Give them a moment more on a loaded machine.
  await page.waitForTimeout(1000);
  const f0 = await frames();
  const cpu0 = cpuMode ? chromiumThreads() : null;
  await page.mouse.click(button[0], button[1]);
  await page.waitForFunction((k) => window.__dipc[k] !== undefined, kind, { timeout: 10000 })
    .catch(() => { throw new Error(`${kind}: nothing started (the button at ${button} was missed)`); });
  await page.waitForFunction((k) => Number.isFinite(window.__dipc[k].seconds), kind, { timeout: TIMEOUT, polling: 50 });
  const cpu = cpuMode ? cpuBetween(cpu0, chromiumThreads()) : [];
  const s = await page.evaluate((k) => ({ ...window.__dipc[k] }), kind);
  const fps = ((await frames()) - f0) / s.seconds;
  await settle();
  await page.screenshot({ path: path.resolve(`target/${kind}-workers.png`) });
  await page.close();
  return { ...s, fps, cpu, errors };
}

let bad = false;
const kinds = which === 'both' ? ['robustness', 'tune'] : [which];
const summaries = new Map(kinds.map((k) => [k, new Set()]));
for (let r = 0; r < runs; r++) {
  for (const kind of kinds) {
    const s = await once(kind);
    console.log(`chromium ${kind} ${s.total} ${kind === 'tune' ? 'parts' : 'jobs'} on workers (${s.workers}), live run paused: ${s.seconds.toFixed(3)} s at ${s.fps.toFixed(1)} fps; ${s.summary}`);
    if (cpuMode) {
      const all = s.cpu.reduce((a, [, v]) => a + v, 0);
      console.log(`  chromium CPU ${all.toFixed(2)} s over ${s.seconds.toFixed(2)} s: ` +
        s.cpu.slice(0, 8).map(([n, v]) => `${n} ${v.toFixed(2)} s`).join(', '));
    }
    if (s.total !== TOTAL[kind]) { console.log(`FAIL the ${kind} had ${s.total} parts, not ${TOTAL[kind]} (not the default)`); bad = true; }
    if (s.done !== s.total) { console.log(`FAIL the ${kind} booked ${s.done} of ${s.total}`); bad = true; }
    if (s.workers < 1) { console.log(`FAIL the ${kind} ran on the page's thread, not on workers`); bad = true; }
    if (s.errors.length) { console.log(`FAIL console errors: ${s.errors.join(' | ')}`); bad = true; }
    summaries.get(kind).add(s.summary);
  }
}
for (const [kind, set] of summaries) {
  if (set.size !== 1) { console.log(`FAIL the ${kind} runs differ: ${[...set].join(' | ')}`); bad = true; }
}
console.log(`robustness_workers: ${bad ? 'FAILED' : 'ok'} (${runs} run${runs > 1 ? 's' : ''}, ${kinds.join(' and ')})`);
await browser.close();
server.close();
process.exit(bad ? 1 : 0);
