// Browser test of report.html: writes two small synthetic run folders (closed-form curves, not
// simulations), a synthetic Monte Carlo campaign folder and a synthetic 10,000-run runs.jsonl
// (timed: the page must be drawn in under 2 s), runs `kosmodyn report` on each, opens the pages in Debian's Chromium through
// playwright-core and checks what a person would look at: the plots are drawn (non-blank
// canvases), the expected series are named, the verdicts are shown, the playback draws and
// moving its slider changes the scene, and the page asks for nothing over the network.
// Screenshots go to --out. Exit 0 = pass, 1 = fail, 77 = skipped (no Chromium/playwright-core).
//
//   node tests/report/browser_test.mjs --kosmodyn build/kosmodyn --out build/tests/report/browser
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

// A canvas's inked pixels, and how many changed since the last call for the same canvas (the
// pixels are kept in the page: megabytes are no message to pass).
function inkCanvas(page, id) {
  return page.evaluate((canvasId) => {
    const c = document.getElementById(canvasId);
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let inked = 0, changed = 0;
    window.__inkBefore = window.__inkBefore || {};
    const prev = window.__inkBefore[canvasId];
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] > 0 && (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200)) inked++;
      if (prev && (prev[i] !== d[i] || prev[i + 1] !== d[i + 1] || prev[i + 2] !== d[i + 2])) changed++;
    }
    window.__inkBefore[canvasId] = d;
    return { inked, changed };
  }, id);
}


const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
const kosmodyn = args.kosmodyn || path.join(repo, 'build', 'kosmodyn');
const outDir = path.resolve(args.out || path.join(repo, 'build', 'tests', 'report', 'browser'));
const chromiumPath = process.env.KOSMODYN_CHROMIUM || '/usr/bin/chromium';

function skip(why) { console.log(`SKIPPED: ${why}`); process.exit(77); }
if (!fs.existsSync(chromiumPath)) skip(`${chromiumPath} not found (scripts/install-deps.sh installs Debian's chromium)`);
let chromium;
try {
  ({ chromium } = createRequire(path.join(repo, 'report', 'package.json'))('playwright-core'));
} catch (e) {
  skip('playwright-core is not installed in report/node_modules (scripts/install-deps.sh runs npm ci there)');
}

// ---- synthetic run folders ---------------------------------------------------------------
const num = (x) => (Number.isInteger(x) ? x.toFixed(1) : x.toPrecision(17));

// A planar deployment of three satellites, shaped like the paper's nominal program (l from 2 m
// to 1 km over 1700 s, spin dipping and recovering, thrust off between 200 s and 600 s).
function writePlanarRun(dir) {
  fs.mkdirSync(dir, { recursive: true });
  const T = 1700;
  const rows = ['t [s],l [m],l_dot [m/s],theta [rad],theta_t [rad],theta_dot [1/s],theta_t_dot [1/s],F_c [N],F_thrust [N]'];
  const row = (t, thrustOn) => {
    const l = 2 + 998 * (1 - Math.cos(Math.PI * t / T)) / 2;
    const ldot = 998 * Math.PI / (2 * T) * Math.sin(Math.PI * t / T);
    const thetaT = 0.07 * t + 0.03 * T / (2 * Math.PI) * Math.sin(2 * Math.PI * t / T);
    const thetaTdot = 0.07 + 0.03 * Math.cos(2 * Math.PI * t / T);
    const theta = thetaT + 0.02 * Math.sin(0.05 * t);
    const thetaDot = thetaTdot + 0.001 * Math.cos(0.05 * t);
    const Fc = 0.5 + 2 * Math.sin(Math.PI * t / T) ** 2;
    return [t, l, ldot, theta, thetaT, thetaDot, thetaTdot, Fc, thrustOn ? 2 : 0].map(num).join(',');
  };
  for (let t = 0; t <= T; t += 1) {
    if (t === 200) { rows.push(row(t, true)); rows.push(row(t, false)); continue; }  // event: thrust off
    if (t === 600) { rows.push(row(t, false)); rows.push(row(t, true)); continue; }  // event: thrust on
    rows.push(row(t, t < 200 || t > 600));
  }
  fs.writeFileSync(path.join(dir, 'timeseries.csv'), rows.join('\n') + '\n');
  fs.writeFileSync(path.join(dir, 'summary.json'), JSON.stringify({
    kind: 'planar_deployment', scenario: 'synthetic (closed-form curves, browser test)',
    N: 3, hub_radius: 2,
    final: { l: 1000, l_dot: 0, theta_dot: 0.1 },
    constraints: [
      { name: 'F_c >= F_min', pass: true, value: 0.5, limit: 0.2 },
      { name: 'l_dot >= 0', pass: true, value: 0 },
      { name: 'omega_end reached', pass: false, value: 0.07, target: 0.1 },
    ],
    warnings: ['synthetic data: these curves are not a simulation'],
    run: { integrator: 'dop853', rtol: 1e-10, wall_time_s: 0.12 },
  }, null, 2));
}

// Four bodies with recorded positions: a drifting hub and three satellites on a tilted,
// spinning, growing triangle.
function writeSpatialRun(dir) {
  fs.mkdirSync(dir, { recursive: true });
  const names = ['sat1', 'hub', 'sat2', 'sat3'];
  const header = ['t [s]'];
  for (const n of names) header.push(`${n}.r_x [m]`, `${n}.r_y [m]`, `${n}.r_z [m]`);
  header.push('tether1.length [m]', 'tether1.tension [N]', 'hub.w_z [rad/s]');
  const rows = [header.join(',')];
  for (let t = 0; t <= 600; t += 2) {
    const hub = [0.5 * t, 0.1 * t, 0];
    const L = 10 + 0.8 * t;
    const vals = [t];
    for (const n of names) {
      if (n === 'hub') { vals.push(...hub); continue; }
      const k = Number(n.slice(3)) - 1;
      const a = 0.02 * t + 2 * Math.PI * k / 3;
      const tilt = 0.4;
      vals.push(hub[0] + L * Math.cos(a), hub[1] + L * Math.sin(a) * Math.cos(tilt), hub[2] + L * Math.sin(a) * Math.sin(tilt));
    }
    vals.push(L, 1 + Math.sin(0.01 * t), 0.02);
    rows.push(vals.map(num).join(','));
  }
  fs.writeFileSync(path.join(dir, 'timeseries.csv'), rows.join('\n') + '\n');
  fs.writeFileSync(path.join(dir, 'summary.json'), JSON.stringify({ kind: 'spatial', verdict: 'pass' }));
}

// A Monte Carlo campaign of 200 runs (a fixed linear-congruential stream, not a simulation):
// runs fail when the separation speed is too far from nominal.
function writeCampaign(dir) {
  fs.mkdirSync(dir, { recursive: true });
  let seed = 12345;
  const uniform = () => { seed = (1103515245 * seed + 12345) % 2147483648; return seed / 2147483648; };
  const rows = ['run,V_r [m/s],phi [rad],success,l_end_error [m],omega_end [1/s],F_c_min [N]'];
  let failed = 0;
  for (let i = 1; i <= 200; i++) {
    const vr = 0.1 + 0.04 * (uniform() - 0.5);
    const phi = Math.PI / 3 + 0.1 * (uniform() - 0.5);
    const err = 400 * Math.abs(vr - 0.1) + 2 * uniform();
    const ok = err < 5;
    if (!ok) failed++;
    rows.push([i, num(vr), num(phi), ok ? 'true' : 'false', num(err), num(0.1 + 0.01 * (phi - Math.PI / 3)), num(0.2 + uniform())].join(','));
  }
  fs.writeFileSync(path.join(dir, 'campaign.csv'), rows.join('\n') + '\n');
  fs.writeFileSync(path.join(dir, 'summary.json'), JSON.stringify({ runs: 200, seed: 12345, model: 'synthetic' }));
  return failed;
}

async function inspectCampaign(context, dir, failed) {
  const out = execFileSync(kosmodyn, ['report', dir], { encoding: 'utf8' });
  const html = path.join(dir, 'report.html');
  check(fs.existsSync(html) && out.includes('report.html'), `kosmodyn report wrote the campaign page ${html}`);
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const foreign = [];
  const errors = [];
  page.on('request', (r) => { if (!/^(file|data|blob|about):/.test(r.url())) foreign.push(r.url()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });
  const inkAll = () => page.evaluate(() => {
    const inked = (c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && (d[i] < 235 || d[i + 1] < 235 || d[i + 2] < 235)) n++;
      return n;
    };
    const r = window.kosmodynReport;
    return {
      errors: r.errors,
      hist: r.plots.map((p) => [p.title, inked(p.box.querySelector('canvas'))]),
      scatter: inked(document.querySelector('#scatter canvas')),
      rate: document.getElementById('rate-text').textContent,
      failedRows: document.querySelectorAll('#failures tr').length - 1,
      summary: document.getElementById('summary').textContent,
      sensitivity: [...document.querySelectorAll('#sensitivity tr')].slice(1).map((tr) => [...tr.children].map((td) => td.textContent)),
    };
  });
  const info = await inkAll();
  check(info.errors.length === 0 && errors.length === 0, `campaign page: no script errors (${[...info.errors, ...errors].join('; ')})`);
  check(info.hist.length === 5, `5 histograms (2 parameters, 3 metrics): ${info.hist.map(([t]) => t).join(', ')}`);
  for (const [t, n] of info.hist) check(n > 1500, `histogram "${t}" is drawn (${n} inked pixels)`);
  check(info.scatter > 1500, `scatter plot is drawn (${info.scatter} inked pixels)`);
  check(info.rate.startsWith(`${200 - failed} of 200 runs successful`), `success rate text: "${info.rate}"`);
  check(info.failedRows === failed, `failed-runs table lists the ${failed} failed runs (${info.failedRows})`);
  check(info.summary.includes('12345'), 'campaign summary.json shown');
  // The runs fail on both sides of the nominal V_r (|V_r - 0.1| too large): a two-sided split
  // that the KS distance ranks first although V_r's means over the two groups are close.
  // (Measured: D = 0.467 with p 7e-10, while r = 0.047; phi: D = 0.142, p 0.26.)
  check(info.sensitivity.length === 2 && info.sensitivity[0][0].startsWith('V_r') && Number(info.sensitivity[0][1]) > 0.4 &&
        Number(info.sensitivity[0][2]) < 1e-6 && Math.abs(Number(info.sensitivity[0][3])) < 0.1 &&
        Number(info.sensitivity[1][1]) < 0.3,
        `sensitivity table ranks V_r first (${JSON.stringify(info.sensitivity)})`);
  await page.selectOption('#scatter-y', '1');
  const after = await inkAll();
  check(after.scatter > 1500 && after.scatter !== info.scatter, `choosing another y redraws the scatter (${info.scatter} -> ${after.scatter})`);
  await page.selectOption('#scatter-y', '2');
  await page.screenshot({ path: path.join(outDir, 'campaign.png'), fullPage: true });
  await page.screenshot({ path: path.join(outDir, 'campaign-top.png') });
  check(foreign.length === 0, `campaign page: no network requests (${foreign.join(', ')})`);
  await page.close();
}

// A large campaign: a synthetic runs.jsonl of 10,000 runs (the journal `kosmodyn montecarlo`
// writes; a fixed linear-congruential stream, not simulations) with 12 scalar and 4 vector
// parameters (24 parameter columns) and 16 metrics: 40 columns. Runs fail when the drawn thrust
// scale is too far from 1 or the spin rate too high.
const LARGE_RUNS = 10000;
function writeLargeCampaign(dir) {
  fs.mkdirSync(dir, { recursive: true });
  let seed = 271828;
  const uniform = () => { seed = (1103515245 * seed + 12345) % 2147483648; return seed / 2147483648; };
  const lines = [];
  let failed = 0;
  for (let i = 0; i < LARGE_RUNS; i++) {
    const parameters = {};
    for (let k = 0; k < 12; k++) parameters[`p${String(k).padStart(2, '0')}`] = 1 + 0.1 * (uniform() - 0.5);
    for (let k = 0; k < 4; k++) parameters[`v${k}`] = [uniform() - 0.5, 0.01 * uniform(), -uniform()];
    const thrust = parameters.p00, spin = parameters.v0[1];
    const ok = Math.abs(thrust - 1) < 0.04 && spin < 0.009;
    if (!ok) failed++;
    const metrics = {};
    for (let k = 0; k < 16; k++) metrics[`m${String(k).padStart(2, '0')}`] = (k + 1) * Math.abs(thrust - 1) + 0.01 * uniform();
    if (!ok) delete metrics.m15;  // a failed run has no final error
    lines.push(JSON.stringify({ index: i, status: ok ? 'ok' : 'failed', success: ok, reason: ok ? 'ok' : `thrust ${thrust.toFixed(4)}`,
      reason_class: ok ? 'ok' : 'thrust', parameters, metrics, timing: { wall_s: 0.01 } }));
  }
  fs.writeFileSync(path.join(dir, 'runs.jsonl'), lines.join('\n') + '\n');
  return failed;
}

// The embedded page data, for comparing two pages.
function pageData(html) {
  const text = fs.readFileSync(html, 'utf8');
  const m = text.match(/<script type="application\/json" id="kosmodyn-data">([\s\S]*?)<\/script>/);
  const d = JSON.parse(m[1]);
  delete d.inputs.table;
  delete d.title;
  return d;
}

async function inspectLargeCampaign(context, dir, failed) {
  const out = execFileSync(kosmodyn, ['report', dir], { encoding: 'utf8' });
  const html = path.join(dir, 'report.html');
  check(!fs.existsSync(path.join(dir, 'campaign.csv')) && out.includes('report.html'), 'kosmodyn report drew the campaign page from runs.jsonl alone');
  const bytes = fs.statSync(html).size;
  check(bytes < 3e6, `the 10,000-run page is compact (${(bytes / 1e6).toFixed(2)} MB)`);
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const t0 = Date.now();
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });
  // Loaded = navigation start to the first frame painted after the page's script is done.
  const loadMs = await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(performance.now())))));
  const wallMs = Date.now() - t0;
  check(loadMs < 2000, `10,000-run campaign page loaded and drawn in ${loadMs.toFixed(0)} ms (< 2000 ms; ${wallMs} ms from goto)`);
  largeCampaignTiming = { loadMs, wallMs, bytes };
  const ink = (sel) => page.evaluate((q) => {
    const c = document.querySelector(q);
    if (!c) return 0;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && (d[i] < 235 || d[i + 1] < 235 || d[i + 2] < 235)) n++;
    return n;
  }, sel);
  const info = await page.evaluate(() => ({
    errors: window.kosmodynReport.errors,
    rate: document.getElementById('rate-text').textContent,
    boxes: document.querySelectorAll('#histograms .plot').length,
    pending: window.kosmodynReport.histogramsPending,
    failedSummary: document.querySelector('#failures summary') ? document.querySelector('#failures summary').textContent : '',
    note: document.getElementById('scatter-note').hidden ? '' : document.getElementById('scatter-note').textContent,
    firstSensitivity: [...document.querySelectorAll('#sensitivity tr')].slice(1, 2).map((tr) => tr.children[0].textContent)[0],
  }));
  check(info.errors.length === 0 && errors.length === 0, `large campaign: no script errors (${[...info.errors, ...errors].join('; ')})`);
  check(info.rate.startsWith(`${LARGE_RUNS - failed} of ${LARGE_RUNS} runs successful`), `large campaign: success rate text "${info.rate}"`);
  check(info.boxes === 40, `large campaign: 40 histograms (24 parameter columns, 16 metrics): ${info.boxes}`);
  check(info.pending > 0, `large campaign: histograms out of view wait to be drawn (${info.pending} pending at load)`);
  check(info.note.startsWith(`${LARGE_RUNS} runs`), `large campaign: the scatter says how its points are placed ("${info.note.slice(0, 40)}…")`);
  check(await page.evaluate(() => window.kosmodynReport.scatterPending === true), 'large campaign: the scatter, out of view, waits to be drawn');
  await page.locator('#scatter').scrollIntoViewIfNeeded();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  check(await ink('#scatter canvas') > 1500, 'large campaign: scrolled into view, the scatter of 10,000 runs is drawn');
  check(info.firstSensitivity === 'p00', `large campaign: the sensitivity table ranks the thrust scale p00 first (${info.firstSensitivity})`);
  check(info.failedSummary.startsWith(`${failed} of ${LARGE_RUNS} runs failed`), `large campaign: "${info.failedSummary}"`);
  // Scrolling through draws every histogram.
  const t1 = Date.now();
  for (let k = 0; k < info.boxes; k++) {
    await page.locator(`#hist-${k}`).scrollIntoViewIfNeeded();
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  }
  const drawn = await page.evaluate(() => ({ pending: window.kosmodynReport.histogramsPending, plots: window.kosmodynReport.plots.length }));
  check(drawn.pending === 0 && drawn.plots === 40, `large campaign: scrolling draws every histogram (${drawn.plots} drawn in ${Date.now() - t1} ms)`);
  const inks = [];
  for (const k of [0, 23, 39]) inks.push(await ink(`#hist-${k} canvas`));
  check(inks.every((n) => n > 1500), `large campaign: histograms 0, 23, 39 are inked (${inks})`);
  // The failed runs' table is filled when opened: 200 exact rows.
  // The page fills it on the details element's `toggle` event, which the browser fires as a task
  // after the click, so wait for it (up to 5 s) rather than read at once (a race seen at load 2-5).
  await page.locator('#failures summary').click();
  await page.waitForFunction(() => document.querySelectorAll('#failures tr').length > 1, null, { timeout: 5000 }).catch(() => {});
  const rows = await page.evaluate(() => document.querySelectorAll('#failures tr').length - 1);
  check(rows === Math.min(200, failed), `large campaign: opening the failed runs lists ${rows} of them`);
  await page.screenshot({ path: path.join(outDir, 'campaign-10000.png') });
  await page.close();

  // The HDF5 store: the same page from campaign.h5 alone (when this kosmodyn has HDF5).
  let h5 = null;
  try {
    h5 = execFileSync(kosmodyn, ['report', dir, '--format', 'hdf5'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  } catch (e) {
    console.log(`note: no HDF5 in this kosmodyn, the campaign.h5 page is not checked (${String(e.stderr).trim()})`);
  }
  if (h5 !== null) {
    const only = path.join(path.dirname(dir), 'campaign-10000-h5');
    fs.mkdirSync(only, { recursive: true });
    fs.copyFileSync(path.join(dir, 'campaign.h5'), path.join(only, 'campaign.h5'));
    execFileSync(kosmodyn, ['report', only], { encoding: 'utf8' });
    const same = JSON.stringify(pageData(path.join(only, 'report.html'))) === JSON.stringify(pageData(html));
    check(same, 'the page drawn from campaign.h5 alone carries the same data as the one from runs.jsonl');
  }
}
let largeCampaignTiming = null;

// ---- checks ---------------------------------------------------------------------------------
const failures = [];
function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures.push(what);
}

async function inspect(context, runDir, shot, expect) {
  const out = execFileSync(kosmodyn, ['report', runDir], { encoding: 'utf8' });
  const html = path.join(runDir, 'report.html');
  check(fs.existsSync(html) && out.includes('report.html'), `kosmodyn report wrote ${html}`);

  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const foreign = [];
  const errors = [];
  page.on('request', (r) => { if (!/^(file|data|blob|about):/.test(r.url())) foreign.push(r.url()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });

  const info = await page.evaluate(() => {
    const r = window.kosmodynReport;
    // Pixels that differ from the canvas's most common colour (its background).
    const inked = (c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && (d[i] < 235 || d[i + 1] < 235 || d[i + 2] < 235)) n++;
      return n;
    };
    return {
      errors: r.errors,
      plots: r.plots.map((p) => ({ title: p.title, series: p.series, inked: inked(p.box.querySelector('canvas')) })),
      legend: Array.from(document.querySelectorAll('.u-legend .u-label')).map((e) => e.textContent),
      banner: document.getElementById('verdict-banner').hidden ? '' : document.getElementById('verdict-banner').textContent,
      summary: document.getElementById('summary').textContent,
      hasPlayback: !!r.playback,
      frames: r.playback ? r.playback.frames : 0,
    };
  });
  check(info.errors.length === 0 && errors.length === 0, `no script errors (${[...info.errors, ...errors].join('; ')})`);
  // Axis ticks of a rounding-level axis are told apart (uPlot's default printed "0" for all).
  const ticks = await page.evaluate(() => ({
    tiny: window.kosmodynCommon.tickLabels([-2e-13, 0, 2e-13, 4e-13]),
    plain: window.kosmodynCommon.tickLabels([0, 0.5, 1, 1.5]),
    big: window.kosmodynCommon.tickLabels([6.9e6, 6.95e6, 7e6]),
  }));
  check(JSON.stringify(ticks.tiny) === JSON.stringify(['-2e-13', '0', '2e-13', '4e-13']), `tiny ticks: ${ticks.tiny}`);
  check(JSON.stringify(ticks.plain) === JSON.stringify(['0.0', '0.5', '1.0', '1.5']), `plain ticks: ${ticks.plain}`);
  check(JSON.stringify(ticks.big) === JSON.stringify(['6.90e+6', '6.95e+6', '7.00e+6']), `large ticks: ${ticks.big}`);
  for (const title of expect.titles) check(info.plots.some((p) => p.title === title), `plot "${title}" present`);
  for (const p of info.plots) check(p.inked > 2000, `plot "${p.title}" is drawn (${p.inked} inked pixels)`);
  for (const s of expect.legend) check(info.legend.includes(s), `series "${s}" in a legend`);
  if (expect.banner) check(info.banner.includes(expect.banner), `verdict banner says "${expect.banner}" (got "${info.banner}")`);
  for (const s of expect.summary || []) check(info.summary.includes(s), `summary shows "${s}"`);
  check(info.hasPlayback && info.frames > 10, `playback present with ${info.frames} frames`);

  // The scene: drawn, and different after moving the slider.
  // The scene's pixels are kept in the page and compared there (2.6 MB is no message to pass).
  const inkScene = () => inkCanvas(page, 'scene');
  const before = await inkScene();
  check(before.inked > 500, `playback scene is drawn (${before.inked} inked pixels)`);
  const slider = page.locator('#slider');
  const last = Number(await slider.getAttribute('max'));
  await slider.evaluate((s, v) => { s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true })); }, Math.floor(last / 3));
  const { changed } = await inkScene();
  check(changed > 200, `moving the slider changes the scene (${changed} pixels changed)`);
  const legendT = await page.evaluate(() => document.querySelector('#plot-0 .u-legend .u-value').textContent);
  const frameT = await page.evaluate(() => document.getElementById('clock').dataset.t);
  check(legendT === frameT, `the legends follow the playback time (${legendT} s = ${frameT} s)`);
  const clock = await page.locator('#clock').textContent();
  check(clock.includes(`${Math.floor(last / 3) + 1}/${last + 1}`), `the clock follows the slider (${clock})`);

  // Zooming one plot zooms the others in time; Play advances the scene.
  const zoom = await page.evaluate(async () => {
    const p = window.kosmodynReport.plots;
    const span = p[0].uplot.data[0];
    const lo = span[0] + 0.25 * (span[span.length - 1] - span[0]), hi = span[0] + 0.5 * (span[span.length - 1] - span[0]);
    p[0].uplot.setScale('x', { min: lo, max: hi });
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));  // uPlot commits asynchronously
    const ok = p.every((q) => Math.abs(q.uplot.scales.x.min - lo) < 1e-9 && Math.abs(q.uplot.scales.x.max - hi) < 1e-9);
    p[0].uplot.setScale('x', { min: span[0], max: span[span.length - 1] });
    return ok;
  });
  check(zoom, 'zooming one plot zooms every plot to the same time span');
  await page.evaluate(() => window.kosmodynReport.playback.setFrame(0));
  await page.locator('#play').click();
  // Wait for the animation to move (at most 5 s, so a loaded CI machine does not fail it).
  await page.waitForFunction(() => window.kosmodynReport.playback.frame > 0, null, { timeout: 5000 }).catch(() => {});
  await page.locator('#play').click();
  const played = await page.evaluate(() => window.kosmodynReport.playback.frame);
  check(played > 0, `Play advances the playback (frame ${played})`);
  await page.evaluate((f) => window.kosmodynReport.playback.setFrame(f), Math.floor(last / 3));

  await page.screenshot({ path: path.join(outDir, shot), fullPage: true });
  await page.locator('#playback-section').screenshot({ path: path.join(outDir, shot.replace('.png', '-playback.png')) });
  check(foreign.length === 0, `no network requests (${foreign.join(', ')})`);
  await page.close();
}

// ---- spacecraft runs: the attitude-control section ------------------------------------------
// Real runs of scenarios/acs/{relay_wheel,adcs_day}.yaml, shortened to 600 s with 10 s output.
function writeSpacecraftRun(name, dir) {
  fs.mkdirSync(dir, { recursive: true });
  const yaml = fs.readFileSync(path.join(repo, 'scenarios', 'acs', `${name}.yaml`), 'utf8');
  const short = yaml.replace(/^run:.*$/m, 'run: {t_final: 600 s, output_interval: 10 s}');
  if (short === yaml) throw new Error(`scenarios/acs/${name}.yaml: no 'run:' line to shorten`);
  const file = path.join(dir, `${name}-600s.yaml`);
  fs.writeFileSync(file, short);
  const out = execFileSync(kosmodyn, ['run', file, '--out', path.join(dir, 'run')], { encoding: 'utf8' });
  check(out.includes('report.html'), `kosmodyn run ${name} (600 s) wrote its report`);
  return path.join(dir, 'run');
}

async function inspectSpacecraft(context, runDir, shot, expect) {
  const html = path.join(runDir, 'report.html');
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const foreign = [];
  const errors = [];
  page.on('request', (r) => { if (!/^(file|data|blob|about):/.test(r.url())) foreign.push(r.url()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });

  const info = await page.evaluate((colours) => {
    const r = window.kosmodynReport;
    const background = (d, i) => !(d[i + 3] > 0 && (d[i] < 235 || d[i + 1] < 235 || d[i + 2] < 235));
    const inked = (c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (!background(d, i)) n++;
      return n;
    };
    const rgb = (hex) => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
    const near = (d, i, c) => Math.abs(d[i] - c[0]) + Math.abs(d[i + 1] - c[1]) + Math.abs(d[i + 2] - c[2]) < 90 && d[i + 3] > 128;
    const section = document.getElementById('attitude-section');
    const plotsSection = document.getElementById('plots-section');
    const att = r.attitude;
    const plots = att ? att.plots.map((p) => ({ id: p.id, title: p.title, series: p.series, inked: inked(p.box.querySelector('canvas')),
      legend: [...p.box.querySelectorAll('.u-legend .u-label')].map((e) => e.textContent) })) : [];
    // Limit lines: the share of the plot width that is inked along each drawn line's pixel row.
    let limits = [];
    const speeds = att && att.plots.find((p) => p.id === 'wheel_speeds');
    if (speeds) {
      const c = speeds.box.querySelector('canvas');
      const u = speeds.uplot;
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      limits = speeds.drawnLimits.map((l) => {
        const y = Math.floor(l.y);
        let ink = 0;
        const x0 = Math.ceil(u.bbox.left), x1 = Math.floor(u.bbox.left + u.bbox.width);
        for (let x = x0; x < x1; x++) if (!background(d, (y * c.width + x) * 4)) ink++;
        return { label: l.label, value: l.value, share: ink / (x1 - x0) };
      });
    }
    // Phase planes: samples along each switching line in its colour; trajectory-coloured pixels.
    const phase = att ? att.phasePlanes.map((pp) => {
      const d = pp.canvas.getContext('2d').getImageData(0, 0, pp.canvas.width, pp.canvas.height).data;
      const lines = pp.lines.map((ln) => {
        const c = rgb(colours[ln.kind]);
        let hits = 0;
        const n = 200;
        for (let k = 1; k < n; k++) {
          const x = Math.round(ln.from[0] + (ln.to[0] - ln.from[0]) * k / n), y = Math.round(ln.from[1] + (ln.to[1] - ln.from[1]) * k / n);
          let hit = false;
          for (let dy = -1; dy <= 1 && !hit; dy++) for (let dx = -1; dx <= 1 && !hit; dx++) hit = near(d, ((y + dy) * pp.canvas.width + x + dx) * 4, c);
          if (hit) hits++;
        }
        return { label: ln.label, kind: ln.kind, share: hits / (n - 1) };
      });
      const blue = rgb(colours.trajectory);
      let trajectory = 0;
      for (let i = 0; i < d.length; i += 4) if (near(d, i, blue)) trajectory++;
      return { relay: pp.relay, points: pp.points, lines, trajectory, inked: inked(pp.canvas) };
    }) : [];
    return {
      errors: r.errors,
      shown: !!section && !section.hidden,
      first: !!section && !!plotsSection && !!(section.compareDocumentPosition(plotsSection) & Node.DOCUMENT_POSITION_FOLLOWING),
      genericPlots: r.plots.length - plots.length,
      plots, limits, phase,
      playback: !!(att && att.playback),
      frames: att && att.playback ? att.playback.frames : 0,
      legend: [...document.querySelectorAll('#att-legend .key')].map((e) => e.textContent),
      caption: document.getElementById('attitude-caption').textContent,
    };
  }, { on: '#d62728', off: '#9467bd', trajectory: '#1f77b4' });

  const tag = expect.name;
  check(info.errors.length === 0 && errors.length === 0, `${tag}: no script errors (${[...info.errors, ...errors].join('; ')})`);
  check(info.shown && info.first, `${tag}: the attitude section is shown, above the generic plots`);
  check(info.genericPlots > 10, `${tag}: the generic plots are still there (${info.genericPlots})`);
  const ids = info.plots.map((p) => p.id).join(',');
  check(ids === 'error,rates,wheel_speeds,wheel_torques,momentum,power', `${tag}: attitude plots ${ids}`);
  for (const p of info.plots) check(p.inked > 2000, `${tag}: attitude plot "${p.title}" is drawn (${p.inked} inked pixels)`);
  const byId = Object.fromEntries(info.plots.map((p) => [p.id, p]));
  check(JSON.stringify(byId.error.series) === JSON.stringify(expect.error), `${tag}: attitude error series ${byId.error.series}`);
  check(byId.error.legend.every((l, i) => i === 0 || l.endsWith('[deg]')), `${tag}: attitude error in deg (${byId.error.legend.slice(1)})`);
  const wheelSeries = expect.wheels.map((w) => `${w}.Omega`);
  check(JSON.stringify(byId.wheel_speeds.series) === JSON.stringify(wheelSeries), `${tag}: one wheel-speed series per wheel (${byId.wheel_speeds.series})`);
  check(byId.wheel_speeds.legend.slice(1).every((l) => l.endsWith('[rpm]')), `${tag}: wheel speeds in rpm`);
  // Each wheel's limit, + and -, at ±6000 rpm (max_speed in the scenario), drawn dashed across the plot.
  check(info.limits.length === 2 * expect.wheels.length, `${tag}: ${info.limits.length} limit lines drawn (2 per wheel)`);
  check(info.limits.every((l) => Math.abs(Math.abs(l.value) - 6000) < 1e-6), `${tag}: limits at ±6000 rpm (${info.limits.map((l) => l.value)})`);
  check(info.limits.every((l) => l.share > 0.4 && l.share < 0.95), `${tag}: limit lines are dashed and span the plot (${info.limits.map((l) => l.share.toFixed(2))})`);
  // one frame per recorded row (61 grid rows and one per event row; below the playback's frame cap)
  const rows = fs.readFileSync(path.join(runDir, 'timeseries.csv'), 'utf8').split('\n').filter((l) => l && !l.startsWith('#')).length - 1;
  check(info.playback && info.frames === rows && rows >= 61 + expect.minExtraFrames,
        `${tag}: attitude playback with ${info.frames} frames (${rows} rows recorded)`);
  for (const k of ['body x', 'body y', 'body z', 'h_wheels', 'Sun', 'nadir'])
    check(info.legend.some((l) => l.startsWith(k)), `${tag}: playback legend names ${k}`);

  // The attitude scene: drawn, and different after moving its slider.
  const inkScene = () => inkCanvas(page, 'att-scene');
  const before = await inkScene();
  check(before.inked > 1500, `${tag}: attitude playback canvas is drawn (${before.inked} inked pixels)`);
  const slider = page.locator('#att-slider');
  const last = Number(await slider.getAttribute('max'));
  await slider.evaluate((el, v) => { el.value = String(v); el.dispatchEvent(new Event('input', { bubbles: true })); }, Math.floor(last / 4));
  const { changed } = await inkScene();
  check(changed > 200, `${tag}: moving the attitude slider changes the scene (${changed} pixels changed)`);
  const clock = await page.locator('#att-clock').textContent();
  check(clock.includes(`${Math.floor(last / 4) + 1}/${last + 1}`), `${tag}: the attitude clock follows its slider (${clock})`);

  // Unticking "y range includes the limits" scales to the data (the wheels here stay far below
  // their limits, so the lines leave the view).
  const unticked = await page.evaluate(async () => {
    const p = window.kosmodynReport.attitude.plots.find((q) => q.id === 'wheel_speeds');
    const box = p.box.querySelector('input[type=checkbox]');
    box.checked = false; box.dispatchEvent(new Event('change'));
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const out = { drawn: p.drawnLimits.length, max: p.uplot.scales['u:rpm'].max };
    box.checked = true; box.dispatchEvent(new Event('change'));
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    out.again = p.drawnLimits.length;
    return out;
  });
  check(unticked.drawn === 0 && unticked.max < 6000 && unticked.again === 2 * expect.wheels.length,
    `${tag}: the limits tick box rescales to the data and back (${JSON.stringify(unticked)})`);

  check(info.phase.length === expect.relays.length, `${tag}: ${info.phase.length} phase plane(s) for relays [${expect.relays}]`);
  for (const pp of info.phase) {
    check(pp.points > 60 && pp.trajectory > 300, `${pp.relay}: phase plane trajectory drawn (${pp.points} points, ${pp.trajectory} pixels)`);
    const labels = pp.lines.map((l) => l.label).join(' ');
    check(labels === '+σ_on −σ_on +σ_off −σ_off', `${pp.relay}: four switching lines in view (${labels})`);
    for (const l of pp.lines)
      check(l.share > (l.kind === 'on' ? 0.7 : 0.35), `${pp.relay}: switching line ${l.label} is drawn (${(100 * l.share).toFixed(0)} % of its samples)`);
  }
  if (info.phase.length) {
    // Zooming the plots to the last half of the run leaves only that part of the trajectory.
    const zoomed = await page.evaluate(async () => {
      const r = window.kosmodynReport;
      const pp = r.attitude.phasePlanes[0];
      const blueCount = () => {
        const d = pp.canvas.getContext('2d').getImageData(0, 0, pp.canvas.width, pp.canvas.height).data;
        let n = 0;
        for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1f) + Math.abs(d[i + 1] - 0x77) + Math.abs(d[i + 2] - 0xb4) < 90 && d[i + 3] > 128) n++;
        return n;
      };
      const full = blueCount();
      const u = r.plots[0].uplot, t = u.data[0];
      u.setScale('x', { min: t[0] + 0.5 * (t[t.length - 1] - t[0]), max: t[t.length - 1] });
      await new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
      const half = blueCount();
      u.setScale('x', { min: t[0], max: t[t.length - 1] });
      await new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
      return { full, half, back: blueCount() };
    });
    check(zoomed.half < 0.7 * zoomed.full && Math.abs(zoomed.back - zoomed.full) < 0.05 * zoomed.full,
      `${tag}: the phase plane follows the time zoom (${JSON.stringify(zoomed)})`);
  }
  await page.screenshot({ path: path.join(outDir, shot), fullPage: true });
  await page.locator('#attitude-section').screenshot({ path: path.join(outDir, shot.replace('.png', '-attitude.png')) });
  check(foreign.length === 0, `${tag}: no network requests (${foreign.join(', ')})`);
  await page.close();
}

// scenarios/acs/wheel_failure.yaml to 2400 s (rw2 seizes at 1800 s): the report shows the
// envelope of all four wheels (12 faces) and of the three still working (6 faces).
function writeFailureRun(dir) {
  fs.mkdirSync(dir, { recursive: true });
  const yaml = fs.readFileSync(path.join(repo, 'scenarios', 'acs', 'wheel_failure.yaml'), 'utf8');
  const short = yaml.replace(/^run:.*$/m, 'run: {t_final: 2400 s, output_interval: 10 s}');
  if (short === yaml) throw new Error("scenarios/acs/wheel_failure.yaml: no 'run:' line to shorten");
  const file = path.join(dir, 'wheel_failure-2400s.yaml');
  fs.writeFileSync(file, short);
  execFileSync(kosmodyn, ['run', file, '--out', path.join(dir, 'run')], { encoding: 'utf8' });
  return path.join(dir, 'run');
}

async function inspectEnvelopes(context, runDir) {
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(path.join(runDir, 'report.html')).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });
  const views = await page.evaluate(() => (window.kosmodynReport.attitude.envelopes || []).map((v) => {
    const d = v.canvas.getContext('2d').getImageData(0, 0, v.canvas.width, v.canvas.height).data;
    let ink = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200)) ink++;
    return { which: v.which, faces: v.facesDrawn, ink, share: ink / (d.length / 4) };
  }));
  check(errors.length === 0, `wheel_failure: no page errors (${errors.join('; ')})`);
  check(views.length === 2, `wheel_failure: two envelope views (${JSON.stringify(views)})`);
  const all = views.find((v) => v.which === 'all wheels'), working = views.find((v) => v.which === 'working wheels');
  check(all && all.faces === 12, `wheel_failure: the four-wheel envelope drawn with its 12 faces (${all && all.faces})`);
  check(working && working.faces === 6, `wheel_failure: the three working wheels' envelope drawn with 6 faces (${working && working.faces})`);
  for (const v of views) check(v.share > 0.05, `wheel_failure: the ${v.which} envelope is inked (${(100 * v.share).toFixed(1)} % of the canvas)`);
  await page.screenshot({ path: path.join(outDir, 'wheel_failure.png'), fullPage: true });
  await page.close();
}

// scenarios/acs/cmg_pyramid_slew.yaml as it is (issue 15): the CMG momentum envelope is drawn with the
// path h_cmg_B(t) over it in red, and the |h| against h_S plot beside it.
function writeCmgRun(dir) {
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(kosmodyn, ['run', path.join(repo, 'scenarios', 'acs', 'cmg_pyramid_slew.yaml'), '--out', path.join(dir, 'run')], { encoding: 'utf8' });
  return path.join(dir, 'run');
}

async function inspectCmgEnvelope(context, runDir) {
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 900 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(path.join(runDir, 'report.html')).href);
  await page.waitForFunction(() => window.kosmodynReport && window.kosmodynReport.ready, null, { timeout: 20000 });
  const views = await page.evaluate(() => (window.kosmodynReport.attitude.cmgEnvelopes || []).map((v) => {
    const d = v.canvas.getContext('2d').getImageData(0, 0, v.canvas.width, v.canvas.height).data;
    let ink = 0, red = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] > 0 && (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200)) ink++;
      if (d[i + 3] > 0 && d[i] > 180 && d[i + 1] < 90 && d[i + 2] < 90) red++;
    }
    return { cmgs: v.cmgs, share: ink / (d.length / 4), red, plot: !!(v.plot && v.plot.uplot) };
  }));
  check(errors.length === 0, `cmg_pyramid_slew: no page errors (${errors.join('; ')})`);
  check(views.length === 1, `cmg_pyramid_slew: one CMG envelope view (${JSON.stringify(views)})`);
  const v = views[0] || {};
  check(v.share > 0.05, `cmg_pyramid_slew: the envelope is inked (${(100 * v.share).toFixed(1)} % of the canvas)`);
  check(v.red > 100, `cmg_pyramid_slew: the momentum path is drawn (${v.red} red pixels)`);
  check(v.plot, 'cmg_pyramid_slew: the |h| against h_S plot is drawn');
  await page.locator('#cmg-envelope-0').screenshot({ path: path.join(outDir, 'cmg_pyramid_slew-envelope.png') });
  await page.close();
}

fs.rmSync(outDir, { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });
const planar = path.join(outDir, 'planar-run');
const spatial = path.join(outDir, 'spatial-run');
writePlanarRun(planar);
writeSpatialRun(spatial);
const campaign = path.join(outDir, 'campaign');
const campaignFailed = writeCampaign(campaign);
const largeCampaign = path.join(outDir, 'campaign-10000');
const largeFailed = writeLargeCampaign(largeCampaign);
const relayRun = writeSpacecraftRun('relay_wheel', path.join(outDir, 'relay_wheel'));
const adcsRun = writeSpacecraftRun('adcs_day', path.join(outDir, 'adcs_day'));
const failureRun = writeFailureRun(path.join(outDir, 'wheel_failure'));
const cmgRun = writeCmgRun(path.join(outDir, 'cmg_pyramid_slew'));

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'kosmodyn-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  await inspect(context, planar, 'planar.png', {
    titles: ['Tether length and speed', 'Spin rates', 'Tensions and forces', 'Angles'],
    legend: ['l [m]', 'l_dot [m/s]', 'theta_dot [1/s]', 'theta_t_dot [1/s]', 'F_c [N]', 'theta [rad]'],
    banner: '1 of 3 checks violated',
    summary: ['synthetic data: these curves are not a simulation', 'omega_end reached', 'dop853'],
  });
  await inspect(context, spatial, 'spatial.png', {
    titles: ['Tether length and speed', 'Tensions and forces', 'Spin rates', 'sat1.r [m]', 'hub.r [m]'],
    legend: ['tether1.length [m]', 'sat2.r_z [m]', 'hub.w_z [rad/s]'],
    banner: 'All 1 checks met',
  });
  await inspectCampaign(context, campaign, campaignFailed);
  await inspectLargeCampaign(context, largeCampaign, largeFailed);
  await inspectSpacecraft(context, relayRun, 'relay_wheel.png',
    { name: 'relay_wheel', wheels: ['rw'], error: ['relay.angle'], relays: ['relay'], minExtraFrames: 1 });
  await inspectSpacecraft(context, adcsRun, 'adcs_day.png',
    { name: 'adcs_day', wheels: ['rw1', 'rw2', 'rw3', 'rw4'], error: ['pd.error_B.x', 'pd.error_B.y', 'pd.error_B.z'], relays: [], minExtraFrames: 0 });
  await inspectEnvelopes(context, failureRun);
  await inspectCmgEnvelope(context, cmgRun);
} finally {
  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(`screenshots in ${outDir}`);
if (largeCampaignTiming) console.log(`timing: 10,000-run campaign page ${largeCampaignTiming.loadMs.toFixed(0)} ms to drawn (${(largeCampaignTiming.bytes / 1e6).toFixed(2)} MB)`);
const total = failures.length;
console.log(total ? `${total} check(s) failed` : 'all browser checks passed');
process.exit(total ? 1 : 0);
