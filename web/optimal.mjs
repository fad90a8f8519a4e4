// The optimal swing-up in the page (issue 39), as a person chooses it:
// the method menu → optimal on the paper's preset, timed from the click to
// the run starting (its plan made on a worker; the goal is ≤ 4 s), with
// the progress over the scene checked on the way; the ghost set to the
// paper's swing-up beside it; the hanging preset, then optimal again; and
// a scenario with no trajectory (hanging at 2 N, 0.3 N·m), whose message
// must show while the last run stays. Screenshots target/optimal-*.png.
// No console error allowed.
// Usage: node web/optimal.mjs [dist]
import { serve, launch } from './harness.mjs';

const root = process.argv[2] ?? 'dist';
const server = await serve(root);
const browser = await launch();
const failures = [];
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures.push(what); };

// Positions at 1280×800 (from screenshots of the Parameters panel with
// the swing-up chosen: the ghost's rows move with the method's gains).
const PRESET = [68, 37];
const HANGING = [67, 110];
const METHOD = [57, 60];
const OPTIMAL = [45, 133];
const GHOST_SECTION = [78, 704];
const GHOST_ON = [60, 727];
const GHOST_METHOD = [65, 750];
const GHOST_OPTIMAL = [63, 723];

/// A fresh page at `hash`, its first frames drawn.
async function open(hash = '') {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`${server.url}?guide=0${hash}`);
  await page.waitForFunction(() => window.__dipc?.frames > 5, null, { timeout: 90000 });
  return { page, errors };
}

/// Clicks `at` and lets a frame or two draw it.
async function click(page, at) {
  await page.mouse.click(at[0], at[1]);
  await page.waitForTimeout(400);
}

/// Opens the menu at `menu` and clicks optimal at `item`; resolves to what
/// the page did from the click: when progress first showed and what it
/// said, when the wait for the plan ended (s), and the app's own figure.
/// `shot`: a screenshot this long after the click, while it plans.
async function chooseOptimal(page, menu = METHOD, item = OPTIMAL, shot) {
  await click(page, menu);
  const watch = page.evaluate(() => new Promise((done) => {
    const t0 = performance.now();
    const seen = [];
    let shown = null;
    const tick = () => {
      const d = window.__dipc;
      const t = (performance.now() - t0) / 1000;
      if (d.planning !== null && d.planning !== undefined) {
        shown ??= t;
        if (seen[seen.length - 1] !== d.planning) seen.push(d.planning);
      } else if (shown !== null && (d.simT > 0 || d.invalid)) {
        return done({ shown, seen, started: t, mode: d.mode, invalid: d.invalid, plannedIn: d.plannedIn, ghost: d.ghost?.method });
      }
      if (t > 120) return done({ shown, seen, started: NaN, timeout: true });
      setTimeout(tick, 10);
    };
    tick();
  }));
  await page.mouse.click(item[0], item[1]);
  if (shot) {
    await page.waitForTimeout(shot.after);
    await page.screenshot({ path: shot.path });
  }
  return watch;
}

const percent = (seen) => seen.map((p) => `${Math.round(100 * p)} %`).join(', ');
const said = (name, r) => console.log(`${name}: click to run ${r.started.toFixed(2)} s (the app's wait ${r.plannedIn?.toFixed(2)} s); progress shown after ${r.shown?.toFixed(2)} s: ${percent(r.seen)}`);
/// The shares seen climb within [0, 1]; a software-rendered page draws one
/// frame a second while workers run (the pool's pace), and its first frames
/// after the click start the worker, so only a plan of three seconds or more
/// (the paper's preset took 1.5-2.0 s, hanging 5 s) must show one on the way.
const shares = (r) => {
  check(r.seen.every((p, i) => p >= 0 && p <= 1 && (i === 0 || p >= r.seen[i - 1])), `progress climbs within 0-100 % (${percent(r.seen)})`);
  if (r.started >= 3) check(r.seen.some((p) => p > 0 && p < 1), 'progress between 0 and 100 % on the way');
};
const clean = (errors) => check(errors.length === 0, `no console error${errors.length ? `: ${errors.join(' | ')}` : ''}`);
const ghostOf = (page) => page.evaluate(() => ({ ...window.__dipc.ghost, t: window.__dipc.simT, invalid: window.__dipc.invalid }));

// 1. The paper's preset: optimal from the menu, timed.
{
  const { page, errors } = await open();
  await page.waitForTimeout(1500);
  const r = await chooseOptimal(page);
  said('paper preset', r);
  check(r.started <= 4, `the plan on a worker within 4 s of the click (${r.started.toFixed(2)} s)`);
  check(r.seen.length > 0, 'progress shown while it plans');
  shares(r);
  check(r.mode === 'track' && !r.invalid, `the optimal run starts in its plan (mode ${r.mode})`);
  await page.waitForTimeout(3000);
  await page.screenshot({ path: 'target/optimal-paper.png' });
  clean(errors);
  await page.close();
}

// 2. The paper's run live, the optimal one as its ghost (the ghost's plan).
{
  const { page, errors } = await open();
  await click(page, GHOST_SECTION);
  await click(page, GHOST_ON);
  const r = await chooseOptimal(page, GHOST_METHOD, GHOST_OPTIMAL);
  said('paper preset, optimal as the ghost', r);
  check(r.seen.length > 0 && r.ghost === 'optimal' && !r.invalid, 'the ghost waits for its plan, then runs optimal');
  await page.waitForTimeout(5000);
  await page.screenshot({ path: 'target/optimal-ghost.png' });
  const g = await ghostOf(page);
  check(g.method === 'optimal' && g.simT > 1 && g.simT === g.t, `live swing-up and ghost optimal on one clock (t = ${g.t.toFixed(2)} s)`);
  clean(errors);
  await page.close();
}

// 3. Hanging: the ghost stays the paper's swing-up, the live run goes optimal.
{
  const { page, errors } = await open();
  await click(page, PRESET);
  await click(page, HANGING);
  await click(page, GHOST_SECTION);
  await click(page, GHOST_ON);
  const r = await chooseOptimal(page, METHOD, OPTIMAL, { after: 1500, path: 'target/optimal-planning.png' });
  said('hanging preset', r);
  check(r.seen.length > 0, 'progress shown while it plans');
  shares(r);
  check(r.mode === 'track' && !r.invalid && r.ghost === 'swing-up', `optimal from hanging beside the swing-up (mode ${r.mode}, ghost ${r.ghost})`);
  await page.waitForTimeout(6000);
  await page.screenshot({ path: 'target/optimal-hanging.png' });
  const g = await ghostOf(page);
  check(g.method === 'swing-up' && g.simT === g.t, `both on one clock (t = ${g.t.toFixed(2)} s)`);
  clean(errors);
  await page.close();
}

// 4. No trajectory: hanging at 2 N and 0.3 N·m (a link of the swing-up), then optimal.
{
  const link = '#v1&th1_0=-1.5707963267948966&th2_0=0&u1_max=2&u2_max=0.3';
  const { page, errors } = await open(link);
  await page.waitForTimeout(1500);
  const before = await page.evaluate(() => window.__dipc.simT);
  const r = await chooseOptimal(page);
  await page.waitForTimeout(1000);
  await page.screenshot({ path: 'target/optimal-no-trajectory.png' });
  console.log(`no trajectory: the message after ${r.started.toFixed(2)} s: ${r.invalid}`);
  check(/^no trajectory: /.test(r.invalid ?? ''), 'the reason is shown');
  const after = await page.evaluate(() => ({ t: window.__dipc.simT, mode: window.__dipc.mode }));
  check(after.t >= before && after.mode !== 'track', `the last run stays on screen (t = ${after.t.toFixed(2)} s, ${after.mode})`);
  clean(errors);
  await page.close();
}

await browser.close();
server.close();
console.log(failures.length ? `optimal: ${failures.length} failed` : 'optimal: all passed');
process.exit(failures.length ? 1 : 0);
