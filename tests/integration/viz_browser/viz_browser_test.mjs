// Browser test of the vdr-viz page: the paper's section 7.2 grasp deployment plus vdr-viz
// (deploy/deployments/viz.yaml) started by vdr-launch on a DDS domain of its own, the page
// opened in headless Chromium (playwright-core, the system's /usr/bin/chromium). vdr-viz runs
// on a free port, and the glove waits for one HandCommand reader more than the file says:
// vdr-monitor, started once the page is connected, so that the page sees the whole scenario
// (deploymentForTest has the details). While the scripted scenario runs:
//   - the thumb, index and middle fingertip links (names from deploy/models/vdr_hand.urdf)
//     are rendered red (window.vdrViewer.linkColor) and #status reads "grasped", with the
//     object's parent frame the palm and the tips listed in #contact-links;
//   - the cylinder is drawn on the palm frame, lifted and carried with the hand;
//   - later #status reads "released", the parent frame is "world" again, the tips are no
//     longer red and the cylinder is drawn on the table where it was put down;
//   - the data window filled in: a row per hand joint, the seven DDS topics with samples,
//     the attach and detach events;
//   - the deployment stops cleanly on SIGTERM once the glove has finished, and the page then
//     shows "disconnected"; a vdr-viz started again on the same port gets the page back, afresh;
//   - over the whole scenario, every sample of the page shows one grasp state: #status,
//     #attached and #parent-frame agree with each other and with the cylinder's parent in the
//     3D view, all from the glove sample #grasp-sequence names, which never goes back;
//   - links near contact are drawn in a colour whose hue and lightness both differ from the red
//     of contact, the legend shows both, and the event list scrolls to its last entry.
// vdr-viz requires a token (VDR_VIZ_TOKEN in the environment of vdr-launch and of the restarted
// vdr-viz): without it the page is 401; the page opened as /?token=... is sent on to / with the
// token in a cookie, which the page's scripts, meshes and WebSocket then carry.
// Screenshots (viz_grasped.png, viz_carry.png: the page with the legend; viz_events.png: the
// event list; viz_near_contact.png: the 3D view while links are near contact; viz_failure.png
// when a check fails), the launcher's and services' logs and the page's
// timeline go to --out-dir.
//
// usage: node viz_browser_test.mjs --bin-dir <build>/bin --domain <id> --out-dir <dir>
//                                  [--deployment <file>] [--chromium <path>]
// Exit code 0 when every check passed, 1 otherwise, 2 for a bad command line.

import { spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const SOURCE_DIR = path.resolve(HERE, '../../..');
const HAND_URDF = path.join(SOURCE_DIR, 'deploy/models/vdr_hand.urdf');
const RED = '#ff0000';
// The viewer's token, to vdr-viz through the environment every program of the test inherits.
const TOKEN = randomBytes(16).toString('hex');
process.env.VDR_VIZ_TOKEN = TOKEN;
// Hue and lightness (HSL) that the near-contact colour must differ from the red of contact by.
const MIN_HUE_DIFFERENCE_DEG = 30;
const MIN_LIGHTNESS_DIFFERENCE = 0.12;
// The grasped object of deploy/scenes/cylinder_on_table.yaml, and what the scenario
// (deploy/glove/scenario_cylinder.yaml) does with it: a 35 mm lift, a 100 mm carry along +x,
// put down on the table.
const OBJECT = 'cylinder';
const LIFT_MIN_M = 0.025;
const CARRY_MIN_M = 0.05;
const REST_TOLERANCE_M = 0.005;
const VIEWPORT = { width: 1600, height: 900 };
const SAMPLE_MS = 40; // in the page
const POLL_MS = 100;  // draining the page's samples
// Hard limits, so that a broken run ends with a message instead of ctest's timeout.
const PORT_TIMEOUT_MS = 30_000;
const CONNECT_TIMEOUT_MS = 15_000;
const GRASP_TIMEOUT_MS = 60_000;
const RELEASE_TIMEOUT_MS = 40_000;
const AFTER_RELEASE_TIMEOUT_MS = 15_000;
const DEPLOYMENT_END_TIMEOUT_MS = 40_000;
const RECONNECT_TIMEOUT_MS = 20_000;
const STOP_GRACE_MS = 30_000;
const SERVICE_GRACE_S = 20; // vdr-launch --grace: SIGTERM to SIGKILL, for a busy machine
const LAUNCH_TIMEOUT_S = 150; // vdr-launch --timeout: it never outlives a killed test for long
const SERVICES = ['vdr-launch', 'vdr-viz', 'vdr-glove', 'vdr-kinematics', 'vdr-collision', 'vdr-force', 'vdr-grasp', 'vdr-monitor'];
const DDS_TOPICS = 9; // HandCommand, HandState, ContactSet, ContactForces, GraspStatus, GraspEvent, ObjectState, RobotState, CommandAck
// The robot's topics (vdr-robot) have no writer in this run: the VE's topics must all have samples.
const ROBOT_TOPICS = /RobotState|CommandAck/;
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-quic', '--no-first-run', '--disable-component-update', '--disable-sync'];

function usage(message) {
  console.error(`viz_browser_test: ${message}`);
  console.error('usage: node viz_browser_test.mjs --bin-dir <build>/bin --domain <id> --out-dir <dir> ' +
    '[--deployment <file>] [--chromium <path>]');
  process.exit(2);
}

function parseArgs(argv) {
  const options = {
    deployment: path.join(SOURCE_DIR, 'deploy/deployments/viz.yaml'),
    chromium: '/usr/bin/chromium',
  };
  const names = { '--bin-dir': 'binDir', '--domain': 'domain', '--out-dir': 'outDir', '--deployment': 'deployment', '--chromium': 'chromium' };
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
  options.binDir = path.resolve(options.binDir);
  options.outDir = path.resolve(options.outDir);
  options.deployment = path.resolve(options.deployment);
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

// Ends the run: `counted` when a failed check already told why.
class Fatal extends Error {
  constructor(message, counted = false) {
    super(message);
    this.counted = counted;
  }
}
function fatal(message) {
  throw new Fatal(message);
}
function stop(reason) {
  throw new Fatal(reason, true);
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// Polls condition() every 100 ms; true once it holds, false after timeoutMs.
async function until(timeoutMs, condition) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    if (condition()) return true;
    if (Date.now() > deadline) return false;
    await sleep(100);
  }
}

function readText(file) {
  try {
    return fs.readFileSync(file, 'utf8');
  } catch {
    return '';
  }
}

function tail(text, lines = 40) {
  return text.split('\n').slice(-lines).join('\n');
}

// --- Preconditions ---------------------------------------------------------------------

// Everything the test needs, each missing piece named with the command that installs it.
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
  if (!fs.existsSync(three)) {
    missing.push(`three.js is not installed for the page (no ${three}): npm ci --prefix services/viz/web (in ${SOURCE_DIR})`);
  }
  if (!fs.existsSync(options.chromium)) {
    missing.push(`Chromium is not installed (no ${options.chromium}): apt-get install chromium ` +
      '(the test never downloads a browser of its own)');
  }
  const programs = SERVICES.filter((p) => !fs.existsSync(path.join(options.binDir, p)));
  if (programs.length > 0) {
    missing.push(`${options.binDir} lacks ${programs.join(', ')}: cmake --build <build dir> ` +
      '--target viz_browser_test_programs');
  }
  if (!fs.existsSync(options.deployment)) missing.push(`the deployment file ${options.deployment} is missing`);
  if (missing.length > 0) fatal(`missing prerequisites:\n  - ${missing.join('\n  - ')}`);
  return playwright;
}

// The thumb, index and middle fingertip links of the hand model, and every link with a visual.
function handLinks() {
  const urdf = readText(HAND_URDF);
  if (!urdf) fatal(`cannot read ${HAND_URDF}`);
  const links = [...urdf.matchAll(/<link\s+name="([^"]+)"\s*>([\s\S]*?)<\/link>/g)];
  const visual = links.filter(([, , body]) => body.includes('<visual')).map(([, name]) => name);
  const tips = ['thumb', 'index', 'middle'].map((finger) => {
    const name = `${finger}_tip`;
    if (!visual.includes(name)) fatal(`${HAND_URDF}: no link "${name}" with a visual (the ${finger}'s fingertip)`);
    return name;
  });
  const joints = [...urdf.matchAll(/<joint\s+name="([^"]+)"\s+type="(revolute|continuous|prismatic)"/g)].map((m) => m[1]);
  return { tips, visual, joints };
}

// --- The processes ---------------------------------------------------------------------

// A program of the build, its output in a log file.
class Program {
  constructor(options, program, args, logPath) {
    this.name = program;
    this.logPath = logPath;
    const log = fs.openSync(logPath, 'w');
    fs.writeSync(log, `$ ${path.join(options.binDir, program)} ${args.join(' ')}\n`);
    this.child = spawn(path.join(options.binDir, program), args, { stdio: ['ignore', log, log] });
    fs.closeSync(log);
    this.exit = null; // { code, signal } once ended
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

  // The exit, or null when it has not ended within timeoutMs.
  async waitEnd(timeoutMs) {
    return Promise.race([this.ended, sleep(timeoutMs).then(() => null)]);
  }

  // SIGTERM, then SIGKILL after the grace period. The exit, or null when SIGKILL was needed.
  async stop() {
    if (!this.running()) return this.exit;
    this.child.kill('SIGTERM');
    const exit = await this.waitEnd(STOP_GRACE_MS);
    if (exit) return exit;
    this.child.kill('SIGKILL');
    await this.ended;
    return null;
  }
}

// Replaces the value of the one `"<option>", "<number>"` argument pair in a deployment's text.
function replaceArgument(file, text, option, value) {
  const pair = new RegExp(`(["']?)${option}\\1\\s*,\\s*(["']?)(\\d+)\\2`, 'g');
  const found = [...text.matchAll(pair)];
  if (found.length !== 1) {
    fatal(`${file}: expected exactly one "${option}", "<n>" argument pair, found ${found.length}`);
  }
  return { text: text.replace(pair, `"${option}", "${value(Number(found[0][3]))}"`), was: Number(found[0][3]) };
}

// The deployment as the test runs it, written to the out dir, with two changes (and vdr-viz on
// a free port: `vdr-launch --set VDR_VIZ_PORT=0`, the port read from its log, so that the test
// never meets a viewer someone runs on the file's default port):
//   - the glove waits for one HandCommand reader more (--wait-readers + 1): vdr-monitor, which
//     the test starts once the page is connected, so the page sees the scenario from its start
//     however slowly the browser comes up. vdr-viz stays one of the readers the glove waits for;
//   - the glove's exit neither ends nor fails the deployment (exit_ends_deployment and critical
//     false): under the lockstep QoS the stages may still be working through its samples on a
//     busy machine; the test stops the deployment itself once the page has shown the release.
function deploymentForTest(options) {
  let text = readText(options.deployment);
  if (!/"--port", "\$\{VDR_VIZ_PORT:-\d+\}"/.test(text)) {
    fatal(`${options.deployment}: vdr-viz's port is not "\${VDR_VIZ_PORT:-<default>}"`);
  }
  const readers = replaceArgument(options.deployment, text, '--wait-readers', (n) => n + 1);
  text = readers.text;
  const ends = /^(\s*)exit_ends_deployment:\s*true\s*$/gm;
  const found = text.match(ends) ?? [];
  if (found.length !== 1) {
    fatal(`${options.deployment}: expected exactly one "exit_ends_deployment: true" (the glove's), found ${found.length}`);
  }
  text = text.replace(ends, '$1exit_ends_deployment: false\n$1critical: false');
  const file = path.join(options.outDir, 'deployment.yaml');
  fs.writeFileSync(file, `# ${options.deployment} with the glove waiting for ` +
    `${readers.was + 1} HandCommand readers and its exit ending nothing (viz_browser_test.mjs)\n${text}`);
  return file;
}

class Deployment extends Program {
  constructor(options, file) {
    const runDir = path.join(options.outDir, 'run');
    fs.rmSync(runDir, { recursive: true, force: true });
    super(options, 'vdr-launch', ['run', file, '--domain', options.domain, '--bin-dir', options.binDir,
      '--set', 'VDR_VIZ_PORT=0',
      '--run-dir', runDir, '--timeout', String(LAUNCH_TIMEOUT_S), '--grace', String(SERVICE_GRACE_S)],
    path.join(options.outDir, 'launcher.log'));
    this.runDir = runDir;
  }

  serviceLog(name) {
    return readText(path.join(this.runDir, `${name}.log`));
  }

  // The port from vdr-viz's start line in its log.
  async vizPort() {
    const deadline = Date.now() + PORT_TIMEOUT_MS;
    const pattern = /\[vdr-viz\] viewer at http:\/\/127\.0\.0\.1:(\d+)\//;
    while (Date.now() < deadline) {
      const m = pattern.exec(this.serviceLog('viz'));
      if (m) return Number(m[1]);
      if (!this.running()) {
        fatal(`the deployment ended before vdr-viz printed its viewer line (${JSON.stringify(this.exit)}):\n` +
          `${tail(this.log())}\nviz.log:\n${tail(this.serviceLog('viz'))}`);
      }
      await sleep(100);
    }
    fatal(`vdr-viz printed no "[vdr-viz] viewer at http://127.0.0.1:<port>/" line within ${PORT_TIMEOUT_MS / 1000} s:\n` +
      `${tail(this.serviceLog('viz'))}\nlauncher:\n${tail(this.log())}`);
    return 0;
  }
}

// --- The page --------------------------------------------------------------------------

// Reads the page's hooks (documented in services/viz/web/main.js) every SAMPLE_MS inside the
// page, into a buffer the test drains: what the test sees is the page's own sequence of
// states, however long the test's calls into the browser take on a busy machine.
class Sampler {
  constructor(page, links) {
    this.page_ = page;
    this.links_ = links;
    this.queue_ = [];   // drained from the page, not yet looked at by until()
    this.samples = [];  // every sample, in order
    this.guard = null;  // called on every poll; throws to end the wait (a deployment that died)
  }

  async install() {
    await this.page_.evaluate(({ names, object, periodMs }) => {
      const buffer = [];
      window.vizTestSamples = buffer;
      const text = (id) => document.getElementById(id)?.textContent ?? null;
      const take = () => {
        const viewer = window.vdrViewer;
        const colors = {};
        for (const name of names) colors[name] = viewer.linkColor(name);
        buffer.push({
          t_ms: Math.round(performance.now()),
          status: text('status'),
          segment: text('segment'),
          parentFrame: text('parent-frame'),
          contactLinks: (text('contact-links') ?? '').split(',').map((l) => l.trim()).filter(Boolean),
          connection: text('connection'),
          connected: viewer.connected,
          framesReceived: viewer.framesReceived,
          object: viewer.framePosition(object),
          objectParent: viewer.frameParent(object),
          state: viewer.graspState(),
          near: viewer.nearLinks(),
          colors,
        });
      };
      take();
      setInterval(take, periodMs);
      // Every change of the grasp facts, seen once the page's task that made it is over: were
      // the facts written in separate steps, a mixed state would be caught here however briefly
      // it was shown.
      const changes = [];
      window.vizTestChanges = changes;
      const observer = new MutationObserver(() => {
        const viewer = window.vdrViewer;
        changes.push({ t_ms: Math.round(performance.now()), status: text('status'), parentFrame: text('parent-frame'),
          objectParent: viewer.frameParent(object), state: viewer.graspState() });
      });
      for (const id of ['status', 'parent-frame', 'attached', 'grasp-sequence', 'segment']) {
        observer.observe(document.getElementById(id), { childList: true, characterData: true, subtree: true });
      }
    }, { names: this.links_, object: OBJECT, periodMs: SAMPLE_MS });
  }

  // Every change of the grasp facts so far (see install()).
  async changes() {
    return this.page_.evaluate(() => window.vizTestChanges.slice());
  }

  last() {
    return this.samples.at(-1) ?? null;
  }

  // The first sample from now on for which done(sample) holds, or null after timeoutMs.
  async until(timeoutMs, done) {
    const deadline = Date.now() + timeoutMs;
    for (;;) {
      while (this.queue_.length > 0) {
        const o = this.queue_.shift();
        if (done(o)) return o;
      }
      if (Date.now() > deadline) return null;
      this.guard?.();
      await sleep(POLL_MS);
      const fresh = await this.page_.evaluate(() => window.vizTestSamples.splice(0));
      this.queue_.push(...fresh);
      this.samples.push(...fresh);
    }
  }

  // The statuses seen, in order, repeats collapsed.
  statusOrder() {
    const seen = [];
    for (const o of this.samples) if (o.status !== seen[seen.length - 1]) seen.push(o.status);
    return seen;
  }
}

// Every sample shows one grasp state (see the top of this file); returns the inconsistent
// samples, described.
function inconsistentStates(samples) {
  const bad = [];
  let sequence = -1;
  for (const o of samples) {
    const s = o.state;
    const problems = [];
    if (s.status !== o.status || s.parentFrame !== o.parentFrame) problems.push('hooks disagree');
    const known = s.parentFrame !== '–';
    if (s.status === 'grasped' && !(s.attached === 'yes' && s.parentFrame === 'palm')) problems.push('grasped but not attached to the palm');
    if (s.status !== 'grasped' && known && !(s.attached === 'no' && s.parentFrame === 'world')) problems.push(`${s.status} but attached ${s.attached} to ${s.parentFrame}`);
    if (known && o.objectParent !== s.parentFrame) problems.push(`3D view parent ${o.objectParent}`);
    const n = Number(s.sequence);
    if (s.sequence !== '–' && Number.isFinite(n)) {
      if (n < sequence) problems.push(`sample ${n} after ${sequence}`);
      sequence = n;
    }
    if (problems.length > 0) bad.push(`t=${o.t_ms} ms: ${problems.join(', ')}: ${JSON.stringify(s)}`);
  }
  return bad;
}

// HSL of "#rrggbb": hue in degrees, lightness in 0..1.
function hsl(hex) {
  const [r, g, b] = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
  const max = Math.max(r, g, b);
  const min = Math.min(r, g, b);
  const l = (max + min) / 2;
  let h = 0;
  if (max !== min) {
    const d = max - min;
    if (max === r) h = ((g - b) / d) % 6;
    else if (max === g) h = (b - r) / d + 2;
    else h = (r - g) / d + 4;
  }
  return { h: (h * 60 + 360) % 360, l };
}
const hueDifference = (a, b) => Math.min(Math.abs(a - b), 360 - Math.abs(a - b));
const rgbToHex = (css) => {
  const m = /rgba?\((\d+),\s*(\d+),\s*(\d+)/.exec(css ?? '');
  return m ? `#${m.slice(1, 4).map((v) => Number(v).toString(16).padStart(2, '0')).join('')}` : null;
};

// Waits (in the page) for links near contact, then takes the 3D view's picture in the same step
// as it reads which links are near and in what colour they are drawn (window.vdrViewer.snapshot:
// a full-page screenshot takes seconds with a software WebGL, longer than a link may stay near).
// Returns the near links, or null when the object was released before any picture showed them.
async function screenshotWhileNear(page, file, nearHex, attempts = []) {
  for (;;) {
    const waited = await page.waitForFunction(() => window.vdrViewer.nearLinks().length > 0 ||
      document.getElementById('status').textContent === 'released', null, { timeout: GRASP_TIMEOUT_MS, polling: 10 })
      .catch(() => null);
    if (waited === null) return null;
    const now = await page.evaluate((hex) => {
      const v = window.vdrViewer;
      const image = v.snapshot();
      const links = v.nearLinks();
      const drawn = links.length > 0 && links.every((l) => v.linkColor(l) === hex);
      return { links, drawn, image, over: document.getElementById('status').textContent === 'released' };
    }, nearHex);
    if (now.drawn && typeof now.image === 'string' && now.image.startsWith('data:image/png;base64,')) {
      fs.writeFileSync(file, Buffer.from(now.image.slice('data:image/png;base64,'.length), 'base64'));
      return now.links;
    }
    attempts.push(JSON.stringify({ ...now, image: typeof now.image === 'string' ? now.image.slice(0, 22) : null }));
    if (now.over) return null;
  }
}

const redLinks = (o) => Object.entries(o.colors).filter(([, c]) => c === RED).map(([name]) => name).sort();
const describe = (o) => (o ? JSON.stringify({ ...o, colors: undefined, red: redLinks(o) }) : 'no sample');

async function run(options) {
  fs.mkdirSync(options.outDir, { recursive: true });
  for (const f of ['viz_near_contact.png', 'viz_grasped.png', 'viz_carry.png', 'viz_events.png', 'viz_failure.png',
    'timeline.json', 'deployment.yaml',
    'monitor.log', 'viz_restarted.log']) {
    fs.rmSync(path.join(options.outDir, f), { force: true });
  }
  const { chromium } = await preconditions(options);
  const hand = handLinks();
  const watched = [...new Set([...hand.visual, OBJECT, 'table'])];
  console.log(`fingertips: ${hand.tips.join(', ')}; ${hand.joints.length} joints; domain ${options.domain}`);

  const startMs = Date.now();
  const elapsed = () => `${((Date.now() - startMs) / 1000).toFixed(1)} s`;
  // Scrollbars shown, as a person sees them (headless Chromium hides them by default): the
  // event list's is in viz_events.png.
  const browser = await chromium.launch({ executablePath: options.chromium, args: CHROMIUM_ARGS,
    ignoreDefaultArgs: ['--hide-scrollbars'] });
  let deployment = null;
  let monitor = null;   // the last HandCommand reader the glove waits for
  let restarted = null; // a vdr-viz of the test's own, after the deployment
  let page = null;
  let sampler = null;
  const pageErrors = [];
  const consoleErrors = [];
  const tips = (o, colour) => hand.tips.every((tip) => o.colors[tip] === colour);
  try {
    page = await browser.newPage({ viewport: VIEWPORT });
    page.on('pageerror', (error) => pageErrors.push(error.message));
    page.on('console', (m) => {
      if (m.type() === 'error') consoleErrors.push(m.text());
    });

    deployment = new Deployment(options, deploymentForTest(options));
    const port = await deployment.vizPort();
    const url = `http://127.0.0.1:${port}/`;
    console.log(`vdr-viz at ${url} after ${elapsed()}`);
    const refused = await fetch(url, { redirect: 'manual' }).catch((error) => ({ status: error.message }));
    check(refused.status === 401, `GET ${url} without the token is refused (401)`, `status ${refused.status}`);
    const response = await page.goto(`${url}?token=${TOKEN}`, { waitUntil: 'load' });
    check(response?.ok() === true, `GET ${url}?token=… serves the page`, `status ${response?.status()}`);
    check(page.url() === url, 'the page\'s address no longer holds the token', page.url());
    await page.waitForFunction(() => window.vdrViewer !== undefined, null, { timeout: CONNECT_TIMEOUT_MS })
      .catch(() => fatal(`the page defined no window.vdrViewer within ${CONNECT_TIMEOUT_MS / 1000} s; page errors: ${pageErrors.join('; ')}`));
    sampler = new Sampler(page, watched);
    sampler.guard = () => {
      if (!deployment.running()) {
        fatal(`the deployment ended during the scenario (${JSON.stringify(deployment.exit)}):\n${tail(deployment.log())}`);
      }
    };
    await sampler.install();

    // Connected, with the hand from /scene: then the glove may start (vdr-monitor is the
    // HandCommand reader it still waits for).
    const ready = await sampler.until(CONNECT_TIMEOUT_MS, (o) => o.connected && hand.tips.every((tip) => o.colors[tip] !== null));
    if (!check(ready !== null, 'the page connects to the WebSocket and shows the hand from /scene', describe(sampler.last()))) {
      stop('not connected');
    }
    check(ready.connection === 'connected' && ready.status === 'free', 'before the scenario #connection reads "connected", #status "free"', describe(ready));
    // The cylinder's start, before the glove can move anything.
    const start = ready.object;
    check(start !== null && ready.objectParent === 'world', 'before the scenario the page places the cylinder on the world frame', describe(ready));
    console.log(`page ready after ${elapsed()}; WebGL: ${await page.evaluate(() => window.vdrViewer.glRenderer)}`);
    monitor = new Program(options, 'vdr-monitor', ['--domain', options.domain, '--until-quiet', '2', '--interval', '5'],
      path.join(options.outDir, 'monitor.log'));
    const channels = await page.evaluate(() => window.vdrViewer.channels());
    check(['/tf', '/scene', '/vdr/grasp_status', '/vdr/grasp_event', '/vdr/topic_stats'].every((t) => channels.includes(t)),
      'the page subscribed to the advertised channels', channels.join(', '));

    const nearHex = rgbToHex(await page.evaluate(() => getComputedStyle(document.getElementById('legend-near')).backgroundColor));

    // Near contact, from the approach (fingers closing on the cylinder) through the carry (the
    // distal phalanges next to it): a picture of the 3D view while links are drawn near.
    const nearAttempts = [];
    const shot = await screenshotWhileNear(page, path.join(options.outDir, 'viz_near_contact.png'), nearHex, nearAttempts);
    check(shot !== null, `viz_near_contact.png (the 3D view) shows links near contact: ${shot?.join(', ')}`,
      nearAttempts.slice(-10).join('\n'));

    // The grasp: every fingertip red while the object is attached.
    const grasped = await sampler.until(GRASP_TIMEOUT_MS, (o) => o.status === 'grasped' && tips(o, RED));
    if (!check(grasped !== null, `while grasped, ${hand.tips.join(', ')} are rendered ${RED} and #status reads "grasped"`,
      `last: ${describe(sampler.last())}\nstatuses seen: ${sampler.statusOrder().join(' -> ')}\n` +
      `glove:\n${tail(deployment.serviceLog('glove'))}`)) {
      stop('no grasp seen');
    }
    await page.screenshot({ path: path.join(options.outDir, 'viz_grasped.png') });

    check(grasped.parentFrame === 'palm', 'while grasped, #parent-frame reads "palm"', describe(grasped));
    check(hand.tips.every((tip) => grasped.contactLinks.includes(tip)), 'while grasped, #contact-links lists the three fingertips', describe(grasped));
    check(redLinks(grasped).every((name) => grasped.contactLinks.includes(name)), 'only links in contact are red', describe(grasped));
    const sceneIds = await page.evaluate(() => window.vdrViewer.entityIds());
    check(hand.visual.every((l) => sceneIds.includes(l)), 'the scene has an entity for every hand link with a visual',
      `missing: ${hand.visual.filter((l) => !sceneIds.includes(l)).join(', ')}`);
    check(sceneIds.includes(OBJECT) && sceneIds.includes('table'), 'the scene has the cylinder and the table', sceneIds.join(', '));

    // The carry: still grasped with red tips, the cylinder on the palm frame, drawn lifted.
    const carry = await sampler.until(RELEASE_TIMEOUT_MS, (o) => o.status !== 'grasped' ||
      (o.segment === 'translate' && o.objectParent === 'palm' && start !== null && o.object !== null &&
        o.object.z >= start.z + LIFT_MIN_M));
    if (check(carry !== null && carry.status === 'grasped' && tips(carry, RED),
      `the cylinder is carried: segment translate, grasped, red tips, on the palm frame in /tf, drawn at least ${LIFT_MIN_M * 1e3} mm above its start`,
      `start ${JSON.stringify(start)}; ${describe(carry ?? sampler.last())}`)) {
      await page.screenshot({ path: path.join(options.outDir, 'viz_carry.png') });
    }


    // The release.
    const released = await sampler.until(RELEASE_TIMEOUT_MS, (o) => o.status === 'released');
    if (!check(released !== null, '#status reads "released" after the grasp', `last: ${describe(sampler.last())}`)) stop('no release seen');
    const open = await sampler.until(AFTER_RELEASE_TIMEOUT_MS,
      (o) => o.parentFrame === 'world' && o.objectParent === 'world' && hand.tips.every((tip) => o.colors[tip] !== RED));
    check(open !== null, 'after the release #parent-frame reads "world", so does the cylinder\'s /tf parent, and no fingertip is red',
      `last: ${describe(sampler.last())}`);
    // Put down where it was carried (the scenario's 100 mm along +x), back on the table.
    const placed = open?.object ?? null;
    check(placed !== null && start !== null && placed.x - start.x >= CARRY_MIN_M && Math.abs(placed.z - start.z) <= REST_TOLERANCE_M,
      `after the release the cylinder is drawn on the table, at least ${CARRY_MIN_M * 1e3} mm from its start along +x`,
      `start ${JSON.stringify(start)}, now ${JSON.stringify(placed)}`);
    const near = sampler.samples.filter((o) => o.near.length > 0);
    check(near.length > 0 && near.every((o) => o.near.every((l) => o.colors[l] === nearHex)),
      `links near contact are drawn in the legend's near-contact colour ${nearHex}, in ${near.length} samples`,
      describe(near.find((o) => !o.near.every((l) => o.colors[l] === nearHex)) ?? sampler.last()));
    const order = sampler.statusOrder();
    check(/^free,grasped,released$/.test(order.join(',')), '#status goes free -> grasped -> released, once', order.join(' -> '));

    // The data window.
    const panel = await page.evaluate(() => ({
      joints: [...document.querySelectorAll('#joints tbody tr')].map((r) => r.cells[0].textContent),
      topics: [...document.querySelectorAll('#topics tbody tr')].map((r) => ({ topic: r.cells[0].textContent, samples: Number(r.cells[1].textContent) })),
      events: [...document.querySelectorAll('#events li')].map((li) => li.dataset.kind),
      conditions: [...document.querySelectorAll('#conditions tbody tr')].map((r) => r.querySelector('.sat').textContent),
      problems: window.vdrViewer.problems.slice(),
      rendering: window.vdrViewer.rendering,
    }));
    check(hand.joints.every((j) => panel.joints.includes(j)), `the joint table has a row for each of the ${hand.joints.length} hand joints`,
      `missing: ${hand.joints.filter((j) => !panel.joints.includes(j)).join(', ')}`);
    check(panel.topics.length === DDS_TOPICS && panel.topics.every((t) => ROBOT_TOPICS.test(t.topic) || t.samples > 0),
      `the topic table lists ${DDS_TOPICS} DDS topics, each of the VE's with samples`, JSON.stringify(panel.topics));
    check(panel.events.includes('attached') && panel.events.includes('detached') && panel.events.includes('segment_changed'),
      'the event list shows segment changes, the attach and the detach',
      `events: ${panel.events.join(', ')}; vdr-viz's count: ${JSON.stringify(panel.topics.find((t) => /GraspEvent/.test(t.topic)))}`);
    check(panel.conditions.every((c) => c === 'yes' || c === 'no'), 'conditions (a), (b), (c) are shown', panel.conditions.join(', '));

    // One state at a time, over the whole scenario so far: every sample, and every change.
    const bad = inconsistentStates(sampler.samples);
    const withState = sampler.samples.filter((o) => o.state.parentFrame !== '–').length;
    check(bad.length === 0 && withState > 20,
      `every one of the ${sampler.samples.length} page samples shows one grasp state (${withState} with a state)`,
      bad.slice(0, 10).join('\n'));
    const changes = await sampler.changes();
    const badChanges = inconsistentStates(changes);
    const attachedChanges = changes.filter((c) => c.state.attached === 'yes').length;
    check(badChanges.length === 0 && changes.length >= 10 && attachedChanges >= 2,
      `every one of the ${changes.length} changes of the grasp facts shows one grasp state (${attachedChanges} attached)`,
      badChanges.slice(0, 10).join('\n'));

    // The legend and the contact colours: hue and lightness apart.
    const legend = await page.evaluate(() => Object.fromEntries(['contact', 'near', 'tip', 'hand'].map((k) => {
      const el = document.getElementById(`legend-${k}`);
      const r = el.getBoundingClientRect();
      return [k, { color: getComputedStyle(el).backgroundColor, visible: r.width > 0 && r.height > 0 }];
    })));
    const contactHex = rgbToHex(legend.contact.color);
    const [c, n] = [hsl(contactHex ?? '#000000'), hsl(rgbToHex(legend.near.color) ?? '#000000')];
    check(Object.values(legend).every((e) => e.visible) && contactHex === RED,
      `the legend shows in contact (${contactHex}), near contact (${rgbToHex(legend.near.color)}), fingertip and hand`, JSON.stringify(legend));
    check(hueDifference(c.h, n.h) >= MIN_HUE_DIFFERENCE_DEG && Math.abs(c.l - n.l) >= MIN_LIGHTNESS_DIFFERENCE,
      `near contact differs from in contact by at least ${MIN_HUE_DIFFERENCE_DEG}° in hue and ${MIN_LIGHTNESS_DIFFERENCE} in lightness`,
      `in contact h ${c.h.toFixed(0)}° l ${c.l.toFixed(2)}, near h ${n.h.toFixed(0)}° l ${n.l.toFixed(2)}`);
    const tipHex = rgbToHex(legend.tip.color);
    check(tipHex !== null && hueDifference(hsl(tipHex).h, c.h) >= MIN_HUE_DIFFERENCE_DEG && hueDifference(hsl(tipHex).h, n.h) >= MIN_HUE_DIFFERENCE_DEG,
      'the fingertips\' own colour is far in hue from both contact colours', `tip ${tipHex}`);

    // The event list: a scrollbar, and its last entry in view once scrolled to the end.
    const events = await page.evaluate(() => {
      const list = document.getElementById('events');
      list.scrollTop = list.scrollHeight;
      const last = list.lastElementChild?.getBoundingClientRect();
      const box = list.getBoundingClientRect();
      return {
        overflowY: getComputedStyle(list).overflowY,
        scrollable: list.scrollHeight > list.clientHeight,
        scrollbar: list.offsetWidth - list.clientWidth,
        lastInView: last !== undefined && last.bottom <= box.bottom + 1 && last.top >= box.top - 1,
        entries: list.children.length,
      };
    });
    check(events.overflowY === 'scroll' && events.scrollbar > 0 && (!events.scrollable || events.lastInView),
      `the event list has a scrollbar and scrolls to its last entry (${events.entries} entries)`, JSON.stringify(events));
    await page.locator('#events-card').screenshot({ path: path.join(options.outDir, 'viz_events.png') });
    check(panel.rendering, 'the 3D view renders (WebGL)');
    check(panel.problems.length === 0, 'the page reported no problems', panel.problems.join('\n'));

    // The scenario is over (the glove's summary); the deployment stops on SIGTERM and the page
    // notices.
    const gloveDone = await until(DEPLOYMENT_END_TIMEOUT_MS, () => /summary:/.test(deployment.serviceLog('glove')));
    check(gloveDone, 'the glove played the whole scenario (its summary line)', tail(deployment.serviceLog('glove')));
    sampler.guard = null;
    const exit = await deployment.stop();
    check(exit !== null && exit.code === 0, 'the deployment stops cleanly on SIGTERM (vdr-launch exit 0)',
      `${JSON.stringify(exit)}\n${tail(deployment.log())}`);
    check(/summary:/.test(deployment.serviceLog('viz')), 'vdr-viz wrote its summary line on the way out', tail(deployment.serviceLog('viz')));
    const gone = await sampler.until(CONNECT_TIMEOUT_MS, (o) => o.connected === false);
    check(gone !== null && gone.connection === 'disconnected', 'the page shows "disconnected" once the server is gone', describe(sampler.last()));

    // A viewer back on the same port: the page reconnects by itself and, the server's session
    // being new, starts afresh. vdr-viz by itself: no pipeline, only the scene and the statistics.
    restarted = new Program(options, 'vdr-viz', ['--port', String(port), '--domain', options.domain,
      '--scene', path.join(SOURCE_DIR, 'deploy/scenes/cylinder_on_table.yaml'),
      '--models-dir', path.join(SOURCE_DIR, 'deploy/models')], path.join(options.outDir, 'viz_restarted.log'));
    const back = await sampler.until(RECONNECT_TIMEOUT_MS,
      (o) => o.connected === true && o.status === 'free' && o.colors[hand.tips[0]] !== null);
    check(back !== null && back.connection === 'connected', 'the page reconnects to a restarted vdr-viz and starts afresh ("free", the scene again)',
      `${describe(sampler.last())}\nvdr-viz:\n${tail(restarted.log())}`);
    const restartedExit = await restarted.stop();
    check(restartedExit?.code === 0, 'the restarted vdr-viz stops cleanly on SIGTERM', JSON.stringify(restartedExit));
    restarted = null;

    const stats = await page.evaluate(() => window.vdrViewer.renderStats);
    console.log(`3D view: ${stats.frames} frames drawn, ${(stats.totalMs / Math.max(1, stats.frames)).toFixed(1)} ms each on average, ` +
      `${stats.maxMs.toFixed(0)} ms at most`);
    check(pageErrors.length === 0, 'no uncaught errors in the page', pageErrors.join('\n'));
    // The one console error a disconnected page may log is its failed reconnect attempt.
    const unexpected = consoleErrors.filter((e) => !/WebSocket connection to .* failed/.test(e));
    check(unexpected.length === 0, 'no errors on the page console', unexpected.join('\n'));
  } catch (error) {
    if (page) await page.screenshot({ path: path.join(options.outDir, 'viz_failure.png') }).catch(() => {});
    throw error;
  } finally {
    if (failed > 0 && page && !fs.existsSync(path.join(options.outDir, 'viz_failure.png'))) {
      await page.screenshot({ path: path.join(options.outDir, 'viz_failure.png') }).catch(() => {});
    }
    if (sampler) fs.writeFileSync(path.join(options.outDir, 'timeline.json'), JSON.stringify(sampler.samples, null, 1));
    if (restarted) await restarted.stop();
    if (monitor) await monitor.stop();
    if (deployment) await deployment.stop();
    await browser.close();
  }
}

const options = parseArgs(process.argv.slice(2));
try {
  await run(options);
} catch (error) {
  if (error instanceof Fatal) {
    if (!error.counted) {
      failed += 1;
      console.log(`FAIL: ${error.message}`);
    } else {
      console.log(`stopped: ${error.message}`);
    }
  } else {
    failed += 1;
    console.log(`FAIL: unexpected error: ${error.stack ?? error}`);
  }
}
console.log(`artifacts in ${options.outDir}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
