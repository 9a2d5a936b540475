// Browser test of the predictive display (docs/viz.md, "Predictive display"): the section 7.2
// grasp in the VE on the ground with vdr-viz, vdr-robot in space across a link of a fixed one-way
// delay d (viz_robot.yaml, `vdr-launch --link custom:delay=<d>`), the page in headless Chromium
// (playwright-core, the system's /usr/bin/chromium). While the scripted scenario plays:
//   - the VE's hand and cylinder are drawn solid, the robot's (frames robot/<name>, children of
//     world) as a translucent ghost;
//   - the ghost's palm follows the VE's palm a round trip 2d late. The palm positions the page
//     draws are read in the page right after each /tf and /robot/tf it takes in
//     (window.vdrViewer.onFrame) and timed by the frame's message time (vdr-viz's reception of
//     the sample: one clock for both, and no dependence on when a busy page gets to run). For
//     every sample of the moving ghost, once it has caught up with the VE (from one round trip
//     after the VE's approach began), its lag is the time since the VE's palm passed where the
//     ghost's is (ghostLag); most of them must find the VE's path within 2 mm (the ghost is the
//     VE's motion, delayed, not some other motion), and their median must lie within the bounds
//     below;
//   - the robot's card reads a round trip (median) of about 2d, an acknowledgement round trip
//     of about 2d, the last acknowledged command one of the glove's last ones, and a divergence
//     of the cylinder that agrees with the positions drawn.
// The bounds, from what lies between a command and its pose on the ghost (docs/viz.md):
//   round trip (telemetry) in [2d - 1 ms, 2d + T + 10 ms]: the link's two delays, then up to one
//     physics step (1 ms) and one telemetry period T (the robot's telemetry.rate_hz) before the
//     robot reports the command; 10 ms for the processes and the link's timers on a busy machine;
//   acknowledgement round trip in [2d - 1 ms, 2d + 51 ms]: the link's two delays and the robot's
//     loop, which acknowledges every command at its next physics step; on a busy machine that loop
//     runs late, by up to 50 steps (50 ms) before it skips steps instead (services/robot), and
//     commands wait in its inbox meanwhile. (The telemetry's round trip hides most of that: of
//     the commands that waited together, it times only the newest, which a RobotState reports.)
//   ghost lag in [2d + P - 10 ms, 2d + P + T + 2 tau + 20 ms]: the telemetry's round trip (up to
//     T of waiting for a telemetry sample, T/2 on average), plus the robot's playout delay P
//     (safety.playout_delay_s: each command is played out at its stamp plus the smallest delay
//     seen plus P, docs/robot.md), plus the robot hand's lag behind its
//     target: its base is welded to the commanded pose by a critically damped constraint of time
//     constant tau (physics.wrist_time_constant_s), which trails a steady motion by 2 tau; less
//     the VE's own latency (a few ms: glove to kinematics to viewer; /tf goes out again with each
//     grasp state, a few ms after its HandState); 20 ms for the processes' scheduling on a busy
//     machine (the robot's physics then falls behind real time: its summary counts skipped steps).
// The page that is measured runs without WebGL: its scene graph (the frames, the entities and
// their materials, which framePosition and opacity read) is kept all the same, and a software
// WebGL (no GPU here) held a busy page's main thread for up to a second at a time, so that it took
// in frames in bursts, too few to read the lag from. At the end a second browser, with WebGL,
// opens the page and must draw the ghost.
// Screenshots of that page: viz_ghost.png (the 3D view at the end: the robot's hand over the VE's,
// its cylinder where the robot put it down), viz_predictive.png (the page with the robot's card);
// the measured page's samples (ghost_samples.json), the launcher's and services' logs in
// --out-dir.
//
// usage: node viz_ghost_test.mjs --bin-dir <build>/bin --domain <id> --out-dir <dir>
//                                [--one-way-delay-s <d>] [--chromium <path>]
// Exit code 0 when every check passed, 1 otherwise, 2 for a bad command line.

import { spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const SOURCE_DIR = path.resolve(HERE, '../../..');
const DEPLOYMENT = path.join(HERE, 'viz_robot.yaml');
const ROBOT_CONFIG = path.join(SOURCE_DIR, 'deploy/config/robot.yaml');
const TOKEN = randomBytes(16).toString('hex');
process.env.VDR_VIZ_TOKEN = TOKEN;
const PALM = 'palm';
const OBJECT = 'cylinder';
const GHOST_PALM = `robot/${PALM}`;
const GHOST_OBJECT = `robot/${OBJECT}`;
const VIEWPORT = { width: 1600, height: 900 };
// The page with WebGL: a software WebGL's cost grows with the pixels it draws, and it runs beside
// the processes under test.
const PICTURE_VIEWPORT = { width: 1280, height: 720 };
const DRAIN_MS = 200;
// The ghost's lag (ghostLag): samples of a moving ghost palm, the VE's track where its frames are
// close enough together to stand for the motion (a page that did not run for a while took in
// nothing then; a straight line across is not the motion), and how close to the VE's path a
// ghost's palm must be: the robot's hand follows its target through a weld and contacts push it
// a little.
const MIN_SPEED_M_S = 0.02;
const MAX_TRACK_GAP_MS = 100;
const MAX_MATCH_M = 0.002;
// The ghost's motion is the VE's: at least this share of the moving ghost samples lies on the
// VE's path, and there are enough of them. The others would be those whose VE counterpart fell
// into a gap of the VE's track (with WebGL on a busy machine: up to a third of them).
const MIN_MATCHED_SHARE = 0.5;
const MIN_MATCHED = 30;
// The divergence shown against the positions drawn, at rest: the panel's 0.1 mm rounding and
// the two objects' poses, one of which the page takes from /vdr/grasp_state on its timer.
const DIVERGENCE_TOLERANCE_MM = 0.5;
const PORT_TIMEOUT_MS = 30_000;
const CONNECT_TIMEOUT_MS = 15_000;
const GHOST_TIMEOUT_MS = 60_000;
const SCENARIO_TIMEOUT_MS = 90_000;
const CATCH_UP_TIMEOUT_MS = 30_000; // for a busy page to take in what is on its way
const DRAW_TIMEOUT_MS = 60_000;     // for a page with a software WebGL to draw on a busy machine
const STOP_GRACE_MS = 30_000;
const SERVICE_GRACE_S = 20;
const LAUNCH_TIMEOUT_S = 170;
const SERVICES = ['vdr-launch', 'vdr-viz', 'vdr-robot', 'vdr-glove', 'vdr-kinematics', 'vdr-collision', 'vdr-force',
  'vdr-grasp', 'vdr-monitor'];
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-quic', '--no-first-run', '--disable-component-update', '--disable-sync'];
const WITHOUT_WEBGL = ['--disable-webgl', '--disable-3d-apis'];

function usage(message) {
  console.error(`viz_ghost_test: ${message}`);
  console.error('usage: node viz_ghost_test.mjs --bin-dir <build>/bin --domain <id> --out-dir <dir> ' +
    '[--one-way-delay-s <d>] [--chromium <path>]');
  process.exit(2);
}

function parseArgs(argv) {
  const options = { chromium: '/usr/bin/chromium', oneWayDelayS: '0.5' };
  const names = { '--bin-dir': 'binDir', '--domain': 'domain', '--out-dir': 'outDir',
    '--one-way-delay-s': 'oneWayDelayS', '--chromium': 'chromium' };
  for (let i = 0; i < argv.length; i += 2) {
    const key = names[argv[i]];
    if (!key) usage(`unknown option "${argv[i]}"`);
    if (i + 1 >= argv.length) usage(`${argv[i]} needs a value`);
    options[key] = argv[i + 1];
  }
  for (const required of ['binDir', 'domain', 'outDir']) {
    if (!options[required]) usage(`--${required.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`)} is required`);
  }
  if (!/^\d+$/.test(options.domain) || +options.domain > 232) usage(`--domain "${options.domain}" is not a DDS domain id 0..232`);
  const d = Number(options.oneWayDelayS);
  if (!Number.isFinite(d) || d < 0.05 || d > 3) usage(`--one-way-delay-s "${options.oneWayDelayS}" is not 0.05..3 s`);
  options.oneWayDelayMs = d * 1e3;
  options.binDir = path.resolve(options.binDir);
  options.outDir = path.resolve(options.outDir);
  return options;
}

// --- Outcome bookkeeping ---------------------------------------------------------------

let passed = 0;
let failed = 0;
function check(condition, what, detail = '') {
  if (condition) {
    passed += 1;
    console.log(`ok: ${what}`);
  } else {
    failed += 1;
    console.log(`FAIL: ${what}${detail ? `\n      ${detail.replace(/\n/g, '\n      ')}` : ''}`);
  }
  return condition;
}

class Fatal extends Error {}
function fatal(message) {
  throw new Fatal(message);
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

function readText(file) {
  try {
    return fs.readFileSync(file, 'utf8');
  } catch {
    return '';
  }
}

function tail(text, lines = 30) {
  return text.split('\n').slice(-lines).join('\n');
}

// A number `key: <value>` inside the `section:` block of deploy/config/robot.yaml.
function robotParameter(section, key) {
  const text = readText(ROBOT_CONFIG);
  const block = new RegExp(`^${section}:\\s*(?:#.*)?\\n((?:[ \\t]+.*\\n|\\s*\\n)*)`, 'm').exec(text);
  const m = block && new RegExp(`^\\s+${key}:\\s*([0-9.eE+-]+)`, 'm').exec(block[1]);
  if (!m || !Number.isFinite(Number(m[1]))) fatal(`${ROBOT_CONFIG}: no number ${section}.${key}`);
  return Number(m[1]);
}

// --- The processes ---------------------------------------------------------------------

class Program {
  constructor(options, program, args, logPath) {
    this.logPath = logPath;
    const log = fs.openSync(logPath, 'w');
    fs.writeSync(log, `$ ${path.join(options.binDir, program)} ${args.join(' ')}\n`);
    this.child = spawn(path.join(options.binDir, program), args, { stdio: ['ignore', log, log] });
    fs.closeSync(log);
    this.exit = null;
    this.ended = new Promise((resolve) => {
      this.child.on('exit', (code, signal) => {
        this.exit = { code, signal };
        resolve(this.exit);
      });
    });
  }

  running() {
    return this.exit === null;
  }

  log() {
    return readText(this.logPath);
  }

  // SIGTERM, then SIGKILL after the grace period. The exit, or null when SIGKILL was needed.
  async stop() {
    if (!this.running()) return this.exit;
    this.child.kill('SIGTERM');
    const exit = await Promise.race([this.ended, sleep(STOP_GRACE_MS).then(() => null)]);
    if (exit) return exit;
    this.child.kill('SIGKILL');
    await this.ended;
    return null;
  }
}

class Deployment extends Program {
  constructor(options) {
    const runDir = path.join(options.outDir, 'run');
    fs.rmSync(runDir, { recursive: true, force: true });
    super(options, 'vdr-launch', ['run', DEPLOYMENT, '--domain', options.domain, '--bin-dir', options.binDir,
      '--link', `custom:delay=${options.oneWayDelayMs / 1e3}`, '--set', 'VDR_VIZ_PORT=0',
      '--run-dir', runDir, '--timeout', String(LAUNCH_TIMEOUT_S), '--grace', String(SERVICE_GRACE_S)],
    path.join(options.outDir, 'launcher.log'));
    this.runDir = runDir;
  }

  serviceLog(name) {
    return readText(path.join(this.runDir, `${name}.log`));
  }

  async vizPort() {
    const deadline = Date.now() + PORT_TIMEOUT_MS;
    const pattern = /\[vdr-viz\] viewer at http:\/\/127\.0\.0\.1:(\d+)\//;
    while (Date.now() < deadline) {
      const m = pattern.exec(this.serviceLog('viz'));
      if (m) return Number(m[1]);
      if (!this.running()) fatal(`the deployment ended before vdr-viz printed its port:\n${tail(this.log())}`);
      await sleep(100);
    }
    fatal(`vdr-viz printed no viewer line within ${PORT_TIMEOUT_MS / 1000} s:\n${tail(this.serviceLog('viz'))}`);
    return 0;
  }
}

// --- The page's samples ----------------------------------------------------------------

// In the page, after every frame it takes in (window.vdrViewer.onFrame): the drawn world
// positions of the VE's palm and cylinder after a /tf, of the ghost's after a /robot/tf, and the
// VE's segment from /vdr/grasp_state; t: the message time in ms.
async function installRecorder(page) {
  await page.evaluate((names) => {
    const buffer = [];
    window.ghostTestSamples = buffer;
    const v = window.vdrViewer;
    v.onFrame((topic, message, stampNs) => {
      const t = Number(stampNs) / 1e6;
      if (topic === '/tf') buffer.push({ t, kind: 've', p: v.framePosition(names.palm), o: v.framePosition(names.object) });
      else if (topic === '/robot/tf') buffer.push({ t, kind: 'ghost', p: v.framePosition(names.ghostPalm), o: v.framePosition(names.ghostObject) });
      else if (topic === '/vdr/grasp_state' && typeof message?.status?.segment === 'string') {
        buffer.push({ t, kind: 'segment', segment: message.status.segment });
      }
    });
  }, { palm: PALM, object: OBJECT, ghostPalm: GHOST_PALM, ghostObject: GHOST_OBJECT });
}

const distance = (a, b) => Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);

// The ghost's lag behind the VE, read off the ghost's motion: for every ghost sample from fromMs
// on while the ghost moves (at least MIN_SPEED_M_S between its neighbours), the time at which the
// VE's palm passed closest to where the ghost's palm is (on the VE's track between two frames at
// most MAX_TRACK_GAP_MS apart, within lags [minLagMs, maxLagMs]); its lag is the ghost sample's
// time minus that, counted when the two are within MAX_MATCH_M. Each sample's lag stands on its
// own: a page that took in nothing for a while leaves out the samples of that while, without
// changing the others'. Returns the lags' quartiles, how many moving samples were matched, and the
// median distance between the ghost and the VE as shown at the same time (lag 0).
function ghostLag(samples, fromMs, minLagMs, maxLagMs) {
  const ve = samples.filter((s) => s.kind === 've' && s.p);
  const ghost = samples.filter((s) => s.kind === 'ghost' && s.p && s.t >= fromMs);
  const lags = [];
  const apartNow = [];
  let moving = 0;
  let first = 0; // the first VE sample of the window, moving on with the ghost samples
  for (let i = 1; i + 1 < ghost.length; ++i) {
    const [before, g, after] = [ghost[i - 1], ghost[i], ghost[i + 1]];
    if (after.t - before.t > 2 * MAX_TRACK_GAP_MS) continue;
    if (distance(after.p, before.p) / ((after.t - before.t) * 1e-3) < MIN_SPEED_M_S) continue;
    moving += 1;
    while (first < ve.length && ve[first].t < g.t - maxLagMs) first += 1;
    let best = { d: Infinity, lag: NaN };
    for (let j = first; j + 1 < ve.length && ve[j].t <= g.t - minLagMs; ++j) {
      const [a, b] = [ve[j], ve[j + 1]];
      if (b.t - a.t > MAX_TRACK_GAP_MS) continue;
      const ab = { x: b.p.x - a.p.x, y: b.p.y - a.p.y, z: b.p.z - a.p.z };
      const length2 = ab.x ** 2 + ab.y ** 2 + ab.z ** 2;
      const u = length2 > 0 ? Math.min(1, Math.max(0,
        ((g.p.x - a.p.x) * ab.x + (g.p.y - a.p.y) * ab.y + (g.p.z - a.p.z) * ab.z) / length2)) : 0;
      const q = { x: a.p.x + u * ab.x, y: a.p.y + u * ab.y, z: a.p.z + u * ab.z };
      const d = distance(g.p, q);
      if (d < best.d) best = { d, lag: g.t - (a.t + u * (b.t - a.t)) };
    }
    if (best.d <= MAX_MATCH_M) lags.push(best.lag);
    const now = ve.findLast((v) => v.t <= g.t);
    if (now) apartNow.push(distance(now.p, g.p));
  }
  lags.sort((a, b) => a - b);
  apartNow.sort((a, b) => a - b);
  const quantile = (values, q) => (values.length > 0 ? values[Math.round(q * (values.length - 1))] : NaN);
  return {
    moving, matched: lags.length,
    p25Ms: quantile(lags, 0.25), medianMs: quantile(lags, 0.5), p75Ms: quantile(lags, 0.75),
    apartNowM: quantile(apartNow, 0.5),
  };
}

// --- The run ---------------------------------------------------------------------------

async function preconditions(options) {
  const missing = [];
  let playwright = null;
  try {
    playwright = await import('playwright-core');
  } catch (error) {
    missing.push(`playwright-core is not installed (${error.code ?? error.message}): ` +
      `npm ci --prefix ${path.relative(SOURCE_DIR, HERE)} (in ${SOURCE_DIR})`);
  }
  const three = path.join(SOURCE_DIR, 'services/viz/web/node_modules/three/build/three.module.js');
  if (!fs.existsSync(three)) missing.push(`three.js is not installed for the page: npm ci --prefix services/viz/web (in ${SOURCE_DIR})`);
  if (!fs.existsSync(options.chromium)) missing.push(`Chromium is not installed (no ${options.chromium}): apt-get install chromium`);
  const programs = SERVICES.filter((p) => !fs.existsSync(path.join(options.binDir, p)));
  if (programs.length > 0) {
    missing.push(`${options.binDir} lacks ${programs.join(', ')}: cmake --build <build dir> --target viz_browser_test_programs`);
  }
  if (missing.length > 0) fatal(`missing prerequisites:\n  - ${missing.join('\n  - ')}`);
  return playwright;
}

async function run(options) {
  fs.mkdirSync(options.outDir, { recursive: true });
  for (const f of ['viz_ghost.png', 'viz_predictive.png', 'viz_ghost_failure.png', 'ghost_samples.json', 'monitor.log']) {
    fs.rmSync(path.join(options.outDir, f), { force: true });
  }
  const { chromium } = await preconditions(options);
  const roundTripMs = 2 * options.oneWayDelayMs;
  const telemetryMs = 1e3 / robotParameter('telemetry', 'rate_hz');
  const weldMs = 1e3 * robotParameter('physics', 'wrist_time_constant_s');
  const playoutMs = 1e3 * robotParameter('safety', 'playout_delay_s');
  const bounds = {
    rtt: [roundTripMs - 1, roundTripMs + telemetryMs + 10],
    ack: [roundTripMs - 1, roundTripMs + 51],
    lag: [roundTripMs + playoutMs - 10, roundTripMs + playoutMs + telemetryMs + 2 * weldMs + 20],
  };
  console.log(`one-way delay ${options.oneWayDelayMs} ms, telemetry every ${telemetryMs} ms, weld ${weldMs} ms, ` +
    `playout ${playoutMs} ms; ` +
    `domain ${options.domain}`);

  const browser = await chromium.launch({ executablePath: options.chromium, args: [...CHROMIUM_ARGS, ...WITHOUT_WEBGL] });
  let drawing = null; // the browser with WebGL
  let deployment = null;
  let monitor = null;
  let page = null;
  let samples = [];
  const pageErrors = [];
  const drain = async () => {
    samples.push(...await page.evaluate(() => window.ghostTestSamples.splice(0)));
  };
  // Drains the page's samples until done() holds; false after timeoutMs.
  const until = async (timeoutMs, done) => {
    const deadline = Date.now() + timeoutMs;
    for (;;) {
      await drain();
      if (await done()) return true;
      if (Date.now() > deadline) return false;
      if (!deployment.running()) fatal(`the deployment ended (${JSON.stringify(deployment.exit)}):\n${tail(deployment.log())}`);
      await sleep(DRAIN_MS);
    }
  };
  try {
    page = await browser.newPage({ viewport: VIEWPORT });
    page.on('pageerror', (error) => pageErrors.push(error.message));
    deployment = new Deployment(options);
    const port = await deployment.vizPort();
    const url = `http://127.0.0.1:${port}/`;
    await page.goto(`${url}?token=${TOKEN}`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.vdrViewer?.connected && window.vdrViewer.linkColor('palm') !== null, null,
      { timeout: CONNECT_TIMEOUT_MS }).catch(() => fatal(`the page did not connect and show the hand: ${pageErrors.join('; ')}`));
    await installRecorder(page);
    // The glove's last HandCommand reader: the page sees the scenario from its start.
    monitor = new Program(options, 'vdr-monitor', ['--domain', options.domain, '--until-quiet', '3', '--interval', '5'],
      path.join(options.outDir, 'monitor.log'));

    const ghostSeen = await until(GHOST_TIMEOUT_MS, () => samples.some((s) => s.kind === 'ghost' && s.p && s.o));
    if (!check(ghostSeen, 'the robot\'s telemetry reaches the page: the ghost\'s palm and cylinder are placed',
      `robot:\n${tail(deployment.serviceLog('robot'))}\nviz:\n${tail(deployment.serviceLog('viz'))}`)) {
      fatal('no ghost');
    }
    const look = await page.evaluate((names) => Object.fromEntries(names.map((n) => [n,
      { opacity: window.vdrViewer.opacity(n), parent: window.vdrViewer.frameParent(n) }])), [PALM, OBJECT, GHOST_PALM, GHOST_OBJECT]);
    check(look[PALM].opacity === 1 && look[OBJECT].opacity === 1, 'the VE\'s hand and cylinder are drawn solid', JSON.stringify(look));
    check(look[GHOST_PALM].opacity > 0 && look[GHOST_PALM].opacity < 1 && look[GHOST_OBJECT].opacity > 0 && look[GHOST_OBJECT].opacity < 1,
      `the robot's hand and cylinder are a translucent ghost (opacity ${look[GHOST_PALM].opacity})`, JSON.stringify(look));
    check(look[GHOST_PALM].parent === 'world' && look[GHOST_OBJECT].parent === 'world',
      'the robot\'s frames are robot/<name>, children of world', JSON.stringify(look));
    check(await page.evaluate(() => !document.getElementById('legend-ghost-item').hidden), 'the legend shows the ghost');

    const played = await until(SCENARIO_TIMEOUT_MS, () => /summary:/.test(deployment.serviceLog('glove')));
    check(played, 'the glove played the whole scenario', tail(deployment.serviceLog('glove')));
    // The ghost plays the scenario's end a round trip later; then both stand still. A busy page
    // may be behind: it has caught up once it has drawn the robot standing still for a second.
    await drain();
    const endMs = samples.filter((s) => s.kind === 've').at(-1)?.t ?? 0;
    const caughtUp = await until(CATCH_UP_TIMEOUT_MS,
      () => samples.some((s) => s.kind === 'ghost' && s.t > endMs + roundTripMs + 1000));
    check(caughtUp, 'the page took in the robot\'s telemetry to a second after the end of the scenario, a round trip late',
      `last VE frame at ${endMs} ms, last ghost frame at ${samples.filter((s) => s.kind === 'ghost').at(-1)?.t} ms`);

    // The ghost's lag, from one round trip after the VE's approach began (the robot
    // has come from its home pose by then) to the end.
    const approach = samples.find((s) => s.segment === 'approach');
    check(approach !== undefined, 'the VE went through the approach', samples.at(-1)?.segment);
    const fromMs = (approach?.t ?? 0) + roundTripMs;
    const lag = ghostLag(samples, fromMs, roundTripMs / 2, 2 * roundTripMs);
    console.log(`ghost lag over ${lag.matched} of ${lag.moving} samples of the moving ghost: median ${lag.medianMs?.toFixed(1)} ms ` +
      `(quartiles ${lag.p25Ms?.toFixed(1)}, ${lag.p75Ms?.toFixed(1)}); ghost and VE palm drawn ${(lag.apartNowM * 1e3).toFixed(1)} mm ` +
      'apart at the same time (median)');
    check(lag.matched >= MIN_MATCHED && lag.matched >= MIN_MATCHED_SHARE * lag.moving,
      `the ghost's palm moves along the VE's path, a while later: ${lag.matched} of ${lag.moving} samples of its motion ` +
      `within ${MAX_MATCH_M * 1e3} mm of it`, JSON.stringify(lag));
    check(lag.medianMs >= bounds.lag[0] && lag.medianMs <= bounds.lag[1],
      `the ghost's palm lags the VE's by ${lag.medianMs?.toFixed(1)} ms (median), the configured round trip ${roundTripMs} ms ` +
      `within [${bounds.lag[0]}, ${bounds.lag[1]}] ms`, JSON.stringify(lag));

    // The robot's card, once it shows the end of the run: the last command the robot executed
    // acknowledged (the panel is written on a timer, and a busy page is behind).
    let card = null;
    let acked = null;
    await until(CATCH_UP_TIMEOUT_MS, async () => {
      card = await page.evaluate(() => window.vdrViewer.predictive());
      acked = /^#(\d+) (accepted|executing)$/.exec(card.ack);
      return acked !== null && card.command === `#${acked[1]}` && card.holding === 'yes';
    });
    console.log(`robot card: ${JSON.stringify(card)}`);
    check(card.roundTripMs !== null && card.roundTripMs >= bounds.rtt[0] && card.roundTripMs <= bounds.rtt[1],
      `the panel's round trip reads ${card.roundTripMs?.toFixed(1)} ms, within [${bounds.rtt[0]}, ${bounds.rtt[1]}] ms`,
      JSON.stringify(card));
    check(card.ackRoundTripMs !== null && card.ackRoundTripMs >= bounds.ack[0] && card.ackRoundTripMs <= bounds.ack[1],
      `the panel's acknowledgement round trip reads ${card.ackRoundTripMs?.toFixed(1)} ms, within [${bounds.ack[0]}, ${bounds.ack[1]}] ms`,
      JSON.stringify(card));
    check(acked !== null && card.command === `#${acked[1]}` && card.holding === 'yes',
      `after the scenario the robot holds, and the last acknowledged command (${card.ack}) is the one it executed last (${card.command})`,
      JSON.stringify(card));
    check(/^\d+ \/ 0$/.test(card.ackCounts) && card.lastRejected === 'none', `no command was rejected (${card.ackCounts})`, JSON.stringify(card));
    // At rest, the divergence as shown is the distance between the cylinders drawn (read in one
    // go: the robot's cylinder still creeps on the table by a fraction of a millimetre a second).
    const rest = await page.evaluate(([a, b]) => ({ card: window.vdrViewer.predictive(),
      ve: window.vdrViewer.framePosition(a), robot: window.vdrViewer.framePosition(b) }), [OBJECT, GHOST_OBJECT]);
    const drawnMm = rest.ve && rest.robot ? distance(rest.ve, rest.robot) * 1e3 : NaN;
    const row = rest.card.divergence.find((d) => d.object === OBJECT);
    console.log(`drawn: VE ${JSON.stringify(rest.ve)}, robot ${JSON.stringify(rest.robot)}`);
    console.log(`cylinder, VE vs robot: ${row?.mm} mm, ${row?.deg} deg for the same command; drawn ${drawnMm.toFixed(1)} mm apart`);
    check(row !== undefined && Math.abs(Number(row.nowMm) - drawnMm) <= DIVERGENCE_TOLERANCE_MM,
      `the cylinder's divergence as shown (${row?.nowMm} mm) is the distance drawn (${drawnMm.toFixed(2)} mm)`, JSON.stringify(row));
    check(row !== undefined && Number.isFinite(Number(row.mm)) && Math.abs(Number(row.mm) - Number(row.nowMm)) <= DIVERGENCE_TOLERANCE_MM,
      'at rest the divergence for the same command equals the one shown', JSON.stringify(row));
    check(pageErrors.length === 0, 'no uncaught errors in the page', pageErrors.join('\n'));

    // A page with WebGL, opened now that the measurement is done (beside the services, a
    // software WebGL takes a core): it draws the ghost, from the latched frames.
    drawing = await chromium.launch({ executablePath: options.chromium, args: CHROMIUM_ARGS });
    const picture = await drawing.newPage({ viewport: PICTURE_VIEWPORT });
    picture.on('pageerror', (error) => pageErrors.push(`page with WebGL: ${error.message}`));
    await picture.goto(`${url}?token=${TOKEN}`, { waitUntil: 'load' });
    const drawn = await picture.waitForFunction((ghost) => {
      const v = window.vdrViewer;
      return v?.connected && v.rendering && v.framePosition(ghost) !== null && v.renderStats.frames > 0 &&
        document.getElementById('robot-rtt').dataset.ms !== undefined;
    }, GHOST_PALM, { timeout: DRAW_TIMEOUT_MS }).then(() => true).catch(() => false);
    check(drawn, `with WebGL the page draws the ghost (${await picture.evaluate(() => window.vdrViewer?.glRenderer)})`);
    const image = await picture.evaluate(() => window.vdrViewer.snapshot());
    if (typeof image === 'string' && image.startsWith('data:image/png;base64,')) {
      fs.writeFileSync(path.join(options.outDir, 'viz_ghost.png'), Buffer.from(image.slice(22), 'base64'));
    }
    await picture.screenshot({ path: path.join(options.outDir, 'viz_predictive.png') });
    await drawing.close();
    drawing = null;

    const exit = await deployment.stop();
    check(exit !== null && exit.code === 0, 'the deployment stops cleanly on SIGTERM', `${JSON.stringify(exit)}\n${tail(deployment.log())}`);
    const robotSummary = /summary: (.*)/.exec(deployment.serviceLog('robot'))?.[1];
    console.log(`vdr-robot: ${robotSummary ?? 'no summary'}`);
    // The card's counts are the robot's own (it acknowledged every command it received).
    const counts = /accepted=(\d+) rejected=(\d+)/.exec(robotSummary ?? '');
    check(counts !== null && card.ackCounts === `${counts[1]} / ${counts[2]}`,
      `the card's accepted / rejected (${card.ackCounts}) are vdr-robot's (${counts?.slice(1).join(' / ')})`, robotSummary);
    console.log(`frames the measured page took in: ${samples.filter((s) => s.kind === 've').length} /tf, ` +
      `${samples.filter((s) => s.kind === 'ghost').length} /robot/tf`);
  } catch (error) {
    if (page) await page.screenshot({ path: path.join(options.outDir, 'viz_ghost_failure.png') }).catch(() => {});
    throw error;
  } finally {
    fs.writeFileSync(path.join(options.outDir, 'ghost_samples.json'), JSON.stringify(samples));
    if (monitor) await monitor.stop();
    if (deployment) await deployment.stop();
    if (drawing) await drawing.close();
    await browser.close();
  }
}

const options = parseArgs(process.argv.slice(2));
try {
  await run(options);
} catch (error) {
  failed += 1;
  console.log(`FAIL: ${error instanceof Fatal ? error.message : `unexpected error: ${error.stack ?? error}`}`);
}
console.log(`artifacts in ${options.outDir}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
