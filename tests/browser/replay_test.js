#!/usr/bin/env node
// The replay page in a real browser (headless Chromium driven by playwright-core): flies a
// scenario with `vigil run`, opens DIR/replay.html from file://, goes to given times through the
// URL parameter and through the page's own controls (slider, time box, timeline, play/pause,
// speed), takes screenshots, and compares what the page reports (window.vigilReplay, the
// displayed time) with DIR/samples.csv, which the C++ library wrote: a reference independent of
// the page's JavaScript. Any console error, page error or request that leaves file:// fails it.
//
//   node replay_test.js --vigil BIN --scenario FILE --work DIR --chromium BIN --node-modules DIR
// Run through ctest (tests/browser/run_browser.cmake), which finds node and Chromium.
'use strict';

const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');

// ---- arguments -------------------------------------------------------------------------------

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['vigil', 'scenario', 'work', 'chromium', 'node-modules'])
  if (!args[k]) { console.error('replay_test: missing --' + k); process.exit(2); }
if (!fs.existsSync(args.chromium)) {
  console.error('replay_test: Chromium not found at ' + args.chromium + '; run scripts/install-deps.sh');
  process.exit(2);
}
const { chromium } = require(path.resolve(args['node-modules'], 'playwright-core'));

// Tolerances. Positions, speeds, headings and turn rates are evaluated from the same control
// points on both sides (C++ Curve, the page's de Casteljau): they agree to rounding. The target is
// interpolated by the page between samples rounded to 0.01 m.
const TOL = { position: 1e-6, speed: 1e-6, heading: 1e-6, turn_rate: 1e-6, target: 0.011, time: 1e-9 };
// Off the 0.1 s grid (after playing) the reference is the linear interpolation of samples.csv.
const TOL_OFF_GRID = { position: 0.05, speed: 0.05, heading: 0.02, turn_rate: 0.05, target: 0.05 };

let passed = 0, failed = 0;
function check(ok, what) {
  if (ok) { ++passed; return true; }
  ++failed;
  console.error('FAIL ' + what);
  return false;
}

// ---- the mission and its reference samples ---------------------------------------------------

const out = path.join(args.work, 'out');
const shots = path.join(args.work, 'shots');
fs.mkdirSync(shots, { recursive: true });
const run = spawnSync(args.vigil, ['run', args.scenario, '--out', out, '--quiet'], { encoding: 'utf8' });
if (run.status !== 0) {
  console.error('replay_test: vigil run exited ' + run.status + '\n' + run.stdout + run.stderr);
  process.exit(1);
}
const replay = path.join(out, 'replay.html');
check(fs.existsSync(replay), 'vigil run wrote ' + replay);
const size = fs.statSync(replay).size;
check(size < 1e6, 'replay.html is ' + size + ' bytes (< 1 MB)');
console.log('replay.html: ' + size + ' bytes');

function readSamples(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => {
    const cells = l.split(',');
    const row = {};
    header.forEach((h, i) => { row[h] = cells[i]; });
    return row;
  });
  const uavs = header.filter((h) => /^uav\d+_x$/.test(h)).map((h) => Number(h.match(/\d+/)[0]));
  return { rows, uavs };
}
const samples = readSamples(path.join(out, 'samples.csv'));
// Pieces planned by time t, from mission.json (written by the library).
const mission = JSON.parse(fs.readFileSync(path.join(out, 'mission.json'), 'utf8'));
const plannedBy = (t) => mission.uavs.reduce((n, u) => n + u.pieces.filter((p) => p.planned_at <= t + 1e-9).length, 0);
const step = Number(samples.rows[1].t) - Number(samples.rows[0].t);

/// The reference at time t: the row at t when t is on the grid, else the linear interpolation.
function reference(t) {
  const k = Math.round(t / step);
  const onGrid = Math.abs(k * step - t) < 1e-9 && k < samples.rows.length;
  const num = (row, key) => (row[key] === '' ? null : Number(row[key]));
  const at = (row) => ({
    uavs: samples.uavs.map((i) => (row['uav' + i + '_x'] === '' ? null : {
      x: num(row, 'uav' + i + '_x'), y: num(row, 'uav' + i + '_y'), speed: num(row, 'uav' + i + '_speed'),
      heading: num(row, 'uav' + i + '_heading'), turn_rate: num(row, 'uav' + i + '_turn_rate'),
      kind: row['uav' + i + '_kind'] })),
    target: { x: num(row, 'target_x'), y: num(row, 'target_y') },
  });
  if (onGrid) return { onGrid, ...at(samples.rows[k]) };
  const i = Math.min(samples.rows.length - 2, Math.floor(t / step));
  const a = at(samples.rows[i]), b = at(samples.rows[i + 1]);
  const f = (t - Number(samples.rows[i].t)) / (Number(samples.rows[i + 1].t) - Number(samples.rows[i].t));
  const lerp = (u, v) => u + f * (v - u);
  const angle = (u, v) => u + f * wrap(v - u);
  return {
    onGrid,
    uavs: a.uavs.map((ua, j) => {
      const ub = b.uavs[j];
      if (!ua || !ub) return ua || ub;
      return { x: lerp(ua.x, ub.x), y: lerp(ua.y, ub.y), speed: lerp(ua.speed, ub.speed),
        heading: angle(ua.heading, ub.heading), turn_rate: lerp(ua.turn_rate, ub.turn_rate),
        kind: f < 0.5 ? ua.kind : ub.kind };
    }),
    target: { x: lerp(a.target.x, b.target.x), y: lerp(a.target.y, b.target.y) },
  };
}
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));

/// Compares the page's state with samples.csv; `label` names the case in messages.
function compare(state, label, expectTime) {
  if (expectTime != null)
    check(Math.abs(state.time - expectTime) <= TOL.time, label + ': page time ' + state.time + ' s, expected ' + expectTime);
  const ref = reference(state.time);
  const tol = ref.onGrid ? TOL : TOL_OFF_GRID;
  check(state.uavs.length === ref.uavs.length, label + ': ' + state.uavs.length + ' UAVs reported, ' + ref.uavs.length + ' in samples.csv');
  ref.uavs.forEach((r, i) => {
    const s = state.uavs[i];
    if (!r) { check(s === null, label + ': UAV ' + i + ' flies nothing in samples.csv, page shows it'); return; }
    if (!check(s != null, label + ': UAV ' + i + ' missing on the page')) return;
    const d = (k) => Math.abs(s[k] - r[k]);
    check(Math.hypot(s.x - r.x, s.y - r.y) <= tol.position,
      label + ': UAV ' + i + ' at (' + s.x + ', ' + s.y + '), samples.csv (' + r.x + ', ' + r.y + ')');
    check(d('speed') <= tol.speed, label + ': UAV ' + i + ' speed ' + s.speed + ' vs ' + r.speed);
    check(Math.abs(wrap(s.heading - r.heading)) <= tol.heading, label + ': UAV ' + i + ' heading ' + s.heading + ' vs ' + r.heading);
    check(d('turn_rate') <= tol.turn_rate, label + ': UAV ' + i + ' turn rate ' + s.turn_rate + ' vs ' + r.turn_rate);
    if (ref.onGrid) check(s.kind === r.kind, label + ': UAV ' + i + ' flies ' + s.kind + ', samples.csv ' + r.kind);
  });
  check(Math.hypot(state.target.x - ref.target.x, state.target.y - ref.target.y) <= tol.target,
    label + ': target at (' + state.target.x + ', ' + state.target.y + '), samples.csv (' + ref.target.x + ', ' + ref.target.y + ')');
}

// ---- the browser -----------------------------------------------------------------------------

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'vigil-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: args.chromium,
    headless: true,
    offline: true,
    viewport: { width: 1400, height: 950 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  const problems = [];
  // Nothing may leave file:// (the page is self-contained); data: URLs are inline.
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:')) return route.continue();
    problems.push('request to ' + url);
    return route.abort();
  });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') problems.push('console ' + m.type() + ': ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('requestfailed', (r) => problems.push('request failed: ' + r.url()));

  const url = 'file://' + path.resolve(replay);
  const state = async () => JSON.parse(await page.textContent('#state'));
  const shown = async () => (await page.textContent('#time')).trim();
  const ready = () => page.waitForFunction(() => window.vigilReplay && window.vigilReplay.ready === true);
  const shot = (name) => page.screenshot({ path: path.join(shots, name + '.png'), fullPage: true });
  const times = [2, 50, 60, 119];

  // 1. The URL parameter ?t=…&play=0.
  for (const t of times) {
    const loading = Date.now();
    await page.goto(url + '?t=' + t + '&play=0');
    await ready();
    console.log('t=' + t + ': page ready ' + (Date.now() - loading) + ' ms after navigation');
    const s = await state();
    compare(s, 'url t=' + t, t);
    check(!s.playing, 'url t=' + t + ': play=0 leaves the page paused');
    check((await shown()) === 't = ' + t.toFixed(2) + ' s', 'url t=' + t + ': displayed "' + (await shown()) + '"');
    // Pieces appear as they are planned: exactly those with planned_at <= t.
    check(s.planned === plannedBy(t), 'url t=' + t + ': ' + s.planned + ' pieces shown as planned, mission.json ' + plannedBy(t));
    await shot('url_t' + t);
  }

  // 2. The page's own controls, from a paused page at t = 0.
  await page.goto(url + '?play=0');
  await ready();
  compare(await state(), 'start', 0);
  for (const t of times) {
    // The time box: type the time and press Enter.
    await page.fill('#time-input', String(t));
    await page.press('#time-input', 'Enter');
    compare(await state(), 'time box t=' + t, t);
    check((await shown()) === 't = ' + t.toFixed(2) + ' s', 'time box t=' + t + ': displayed "' + (await shown()) + '"');
  }
  for (const t of [119, 2]) {
    // The slider: set its value as a drag would, and fire its input event.
    await page.$eval('#slider', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input', { bubbles: true })); }, t);
    compare(await state(), 'slider t=' + t, t);
    check(Number(await page.inputValue('#slider')) === t, 'slider t=' + t + ': the slider shows ' + (await page.inputValue('#slider')));
  }
  // A real click in the middle of the slider and of the timeline lands near half the mission.
  const T = Number(samples.rows[samples.rows.length - 1].t);
  for (const sel of ['#slider', '#timeline']) {
    const box = await page.locator(sel).boundingBox();
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    const s = await state();
    check(Math.abs(s.time - T / 2) < 0.05 * T, sel + ' click: time ' + s.time + ' s, expected about ' + T / 2);
    compare(s, sel + ' click', null);
  }
  // The keyboard: → steps 1 s.
  await page.fill('#time-input', '50');
  await page.press('#time-input', 'Enter');
  await page.locator('#map').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('ArrowRight');
  compare(await state(), 'arrow key', 51);
  await shot('controls_t51');

  // 3. Play: time advances at the chosen speed; pause stops it.
  await page.fill('#time-input', '40');
  await page.press('#time-input', 'Enter');
  await page.selectOption('#speed', '10');
  const wall0 = Date.now(); // before the click: the page may start playing before click() returns
  await page.click('#play');
  await page.waitForTimeout(1500);
  let s = await state();
  const wall = (Date.now() - wall0) / 1000;
  check(s.playing, 'play: the page reports playing');
  check(s.speed === 10, 'play: speed ' + s.speed + ', expected 10');
  check(s.time > 41 && s.time <= 40 + 10 * wall + 1,
    'play: time went from 40 s to ' + s.time + ' s in ' + wall.toFixed(2) + ' s of wall time at 10x');
  await page.click('#play');
  const paused = (await state()).time;
  await page.waitForTimeout(300);
  s = await state();
  check(!s.playing && s.time === paused, 'pause: time stays at ' + paused + ' s (now ' + s.time + ')');
  compare(s, 'after play', null);
  await shot('played');
  // Playing to the end stops at T.
  await page.goto(url + '?t=' + (T - 1) + '&speed=20');
  await ready();
  await page.waitForFunction((end) => window.vigilReplay.time >= end && !window.vigilReplay.playing, T, { timeout: 10000 });
  s = await state();
  check(s.time === T && !s.playing, 'play to the end: stops at ' + s.time + ' s');
  compare(s, 'end', T);
  await shot('end');

  await context.close();
  fs.rmSync(profile, { recursive: true, force: true });
  for (const p of problems) check(false, p);
  check(problems.length === 0, 'no console errors, page errors or network requests (' + problems.length + ')');
  console.log('replay_test: screenshots in ' + shots);
  console.log(passed + ' passed, ' + failed + ' failed');
  process.exit(failed === 0 ? 0 : 1);
})().catch((e) => {
  console.error('replay_test: ' + (e && e.stack ? e.stack : e));
  process.exit(1);
});
