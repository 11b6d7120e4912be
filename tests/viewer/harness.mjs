// What the viewer's browser tests, the screenshot script and the frame-rate measurement share: a local HTTP
// server for the viewer's folder and test data, Debian's headless Chromium driven by puppeteer-core (no browser
// download), and a reader of replay files written here from docs/OUTPUTS.md, independent of the viewer's own.
import { existsSync, readFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';

export const CHROMIUM = process.env.EMBEVO_CHROMIUM || '/usr/bin/chromium';
// The launch flags that work on a headless machine as root, with a new, empty profile.
export const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

// Why the tests cannot run here, or null. Missing pieces are a skip unless EMBEVO_VIEWER_REQUIRED=1.
export async function missingDependency() {
  if (!existsSync(CHROMIUM)) return 'no Chromium at ' + CHROMIUM + ' (scripts/install-deps.sh --viewer installs it)';
  try {
    await import('puppeteer-core');
  } catch {
    return 'puppeteer-core is not installed in tests/viewer (scripts/install-deps.sh --viewer runs npm ci)';
  }
  return null;
}

const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.png': 'image/png' };

// Serves the viewer folder at / and the given buffers at /data/NAME, on 127.0.0.1 and a free port.
export async function serve(viewerDir, data) {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    if (path.startsWith('/data/')) {
      const body = data[path.slice(6)];
      if (!body) return void response.writeHead(404).end();
      response.writeHead(200, { 'Content-Type': 'application/octet-stream', 'Content-Length': body.length });
      return void response.end(body);
    }
    const file = normalize(join(viewerDir, path === '/' ? 'index.html' : path));
    if (!file.startsWith(normalize(viewerDir)) || !existsSync(file)) return void response.writeHead(404).end();
    response.writeHead(200, { 'Content-Type': TYPES[extname(file)] || 'application/octet-stream' });
    response.end(readFileSync(file));
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  return { url: 'http://127.0.0.1:' + port, close: () => new Promise((resolve) => server.close(resolve)) };
}

export async function launch() {
  const { default: puppeteer } = await import('puppeteer-core');
  const profile = mkdtempSync(join(tmpdir(), 'embevo-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM, headless: true, args: [...CHROMIUM_FLAGS, '--user-data-dir=' + profile],
  });
  return {
    browser,
    close: async () => {
      await browser.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// A page of 1280 x 800 CSS pixels whose console errors and uncaught exceptions are collected in `errors`.
export async function openPage(browser, errors) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800, deviceScaleFactor: 1 });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  return page;
}

// Waits until the page has opened (or failed to open) what it was given.
export async function settled(page) {
  await page.waitForFunction(() => window.embevoViewer &&
    (window.embevoViewer.state.status === 'ready' || window.embevoViewer.state.status === 'error'), { timeout: 20000 });
  return page.evaluate(() => window.embevoViewer.state.status);
}

// docs/OUTPUTS.md, "Replays": the robot record's fields and offsets.
export const ROBOT_FIELDS = [
  ['x', 0, 'f32'], ['y', 4, 'f32'], ['heading', 8, 'f32'], ['energy', 12, 'f32'], ['lifetime', 16, 'u32'],
  ['flags', 20, 'u8'], ['action', 21, 'u8'], ['round', 22, 'u8'], ['partner', 23, 'i8'], ['sightings', 24, 'u8'],
  ['state', 25, 'u8'], ['time_sharing', 26, 'u16'], ['state_angle', 28, 'f32'], ['state_distance', 32, 'f32'],
  ['phi', 36, 'f32'], ['battery_angle', 40, 'f32'], ['battery_distance', 44, 'f32'], ['tail_angle', 48, 'f32'],
  ['tail_distance', 52, 'f32'], ['face_angle', 56, 'f32'], ['face_distance', 60, 'f32'],
];
export const FLAG = { controlled: 1, tailLed: 2, magnet: 4, matingModule: 8, invitation: 16, capture: 32,
  reproductive: 64, death: 128 };

// Reads a replay file as docs/OUTPUTS.md describes it.
export function readReplay(buffer) {
  const magic = 'embevo-replay\n';
  if (buffer.subarray(0, magic.length).toString('latin1') !== magic) throw new Error('not a replay');
  const end = buffer.indexOf(10, magic.length);
  const header = JSON.parse(buffer.subarray(magic.length, end).toString('utf8'));
  const body = end + 1;
  const { frames, robots, batteries, frame_bytes: frameBytes } = header;
  const view = new DataView(buffer.buffer, buffer.byteOffset + body, buffer.length - body);
  const read = { f32: (o) => view.getFloat32(o, true), u32: (o) => view.getUint32(o, true), u16: (o) => view.getUint16(o, true),
    u8: (o) => view.getUint8(o), i8: (o) => view.getInt8(o) };
  const robot = (k, r) => {
    const at = k * frameBytes + 4 + 8 * batteries + 64 * r;
    const out = {};
    for (const [name, offset, type] of ROBOT_FIELDS) out[name] = read[type](at + offset);
    return out;
  };
  const pack = (k, b) => ({ x: read.f32(k * frameBytes + 4 + 8 * b), y: read.f32(k * frameBytes + 8 + 8 * b) });
  const step = (k) => read.u32(k * frameBytes);
  const potentials = (i) => {
    const n = header.potential_grid.values;
    const at = frames * frameBytes + i * n * 4;
    return Array.from({ length: n }, (_, k) => read.f32(at + 4 * k));
  };
  const events = { capture: 0, invitation: 0, mating: 0, reproductive: 0, death: 0 };
  for (let k = 0; k < frames; ++k) {
    for (let r = 0; r < robots; ++r) {
      const x = robot(k, r);
      if (x.flags & FLAG.capture) events.capture += 1;
      if (x.flags & FLAG.invitation) events.invitation += 1;
      if (x.partner >= 0) events.mating += 1;
      if (x.flags & FLAG.reproductive) events.reproductive += 1;
      if (x.flags & FLAG.death) events.death += 1;
    }
  }
  const bodyFrames = (buffer.length - body - header.lifetimes.length * header.potential_grid.values * 4) / frameBytes;
  return { header, frames, robots, batteries, robot, pack, step, potentials, events, bodyFrames, body };
}
