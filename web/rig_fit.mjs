// A rig log dropped on the page (issue 38 item 5), as a person drops one:
// first a scenario (.json, e.g. `dipc simulate --preset rig --json`), then
// a bad log, which must leave `dipc identify`'s line under the bar and the
// page running, then LOG, which must be fitted (the fit's wall time in the
// page is printed) with the live run replaying its commands; screenshots
// target/rig_fit.png (and -bad.png). No console error allowed.
// Usage: node web/rig_fit.mjs dist LOG [SCENARIO.json]
import fs from 'node:fs';
import path from 'node:path';
import { serve, launch } from './harness.mjs';

const [root = 'dist', log, scenario] = process.argv.slice(2);
const server = await serve(root);
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
page.on('pageerror', (e) => errors.push(String(e)));
await page.goto(`${server.url}?guide=0`);
await page.waitForFunction(() => window.__dipc?.frames > 5, null, { timeout: 90000 });

/// Drops a file called `name` holding `text` on the canvas; resolves to the
/// wall time (ms) until the page's File note or notice changed.
async function drop(name, text) {
  return page.evaluate(async ([name, text]) => {
    const said = () => `${window.__dipc.fileNote}|${window.__dipc.notice}`;
    const before = said();
    const dt = new DataTransfer();
    dt.items.add(new File([text], name, { type: 'text/csv' }));
    const t0 = performance.now();
    document.querySelector('canvas').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true }));
    while (said() === before) await new Promise((r) => setTimeout(r, 5));
    return performance.now() - t0;
  }, [name, text]);
}

const failures = [];
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures.push(what); };
if (scenario) {
  await drop(path.basename(scenario), fs.readFileSync(scenario, 'utf8'));
  check(/^loaded /.test(await page.evaluate(() => window.__dipc.fileNote)), `${scenario} loaded`);
}
await drop('bad.csv', 't,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,abc,0,0,0,0\n');
const bad = await page.evaluate(() => ({ note: window.__dipc.notice, rig: window.__dipc.rigFit, t: window.__dipc.simT }));
check(bad.note === 'bad.csv: line 3, column `x`: not a number: `abc`' && !bad.rig, `a bad log, under the bar: "${bad.note}"`);
await page.waitForFunction((t) => window.__dipc.simT > t + 0.2, bad.t, { timeout: 60000 });
check(true, 'the page keeps running');
await page.screenshot({ path: 'target/rig_fit-bad.png' });

const ms = await drop(path.basename(log), fs.readFileSync(log, 'utf8'));
const s = await page.evaluate(() => ({ note: window.__dipc.fileNote, rig: window.__dipc.rigFit, mode: window.__dipc.mode }));
console.log(`note: ${s.note}`);
console.log(`fit in the page: ${s.rig?.seconds?.toFixed(3)} s (the core's fit and held-out replay); drop to note: ${(ms / 1000).toFixed(3)} s (reading the file, parsing, fitting, one frame)`);
check(s.rig?.comparing === true && s.mode === 'inputs', 'fitted: the model replays the log\'s commands');
await page.waitForTimeout(4000);
await page.screenshot({ path: 'target/rig_fit.png' });
check(errors.length === 0, `no console error${errors.length ? `: ${errors.join(' | ')}` : ''}`);
await browser.close();
server.close();
console.log(failures.length ? `rig_fit: ${failures.length} failed` : 'rig_fit: all passed');
process.exit(failures.length ? 1 : 0);
