// Browser tests of the replay viewer (examples/survival/viewer/) in Debian's headless Chromium, on a replay the
// survival program recorded in the ctest run (tests/viewer/viewer.cmake). Run by ctest (test viewer_browser,
// label viewer) as  node --test viewer.test.mjs  with
//   EMBEVO_VIEWER_DIR       the viewer's folder
//   EMBEVO_REPLAY           a 4-robot replay recorded by `survival --record`
//   EMBEVO_TRANSFER_REPLAY  (optional) a 2-robot replay recorded by `transfer --record`
//   EMBEVO_VIEWER_REQUIRED  1: a missing Chromium or puppeteer-core fails the tests instead of skipping them
// The expected values come from the file itself, read by harness.mjs's own reader (docs/OUTPUTS.md).
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { gzipSync } from 'node:zlib';

import { launch, missingDependency, openPage, readReplay, ROBOT_FIELDS, serve, settled } from './harness.mjs';

const missing = await missingDependency();
if (missing) {
  if (process.env.EMBEVO_VIEWER_REQUIRED === '1') throw new Error('viewer tests required, but ' + missing);
  console.log('EMBEVO_VIEWER_SKIPPED: ' + missing);
  process.exit(0);
}

const viewerDir = process.env.EMBEVO_VIEWER_DIR;
const replayBytes = readFileSync(process.env.EMBEVO_REPLAY);
const file = readReplay(replayBytes);
const transferBytes = process.env.EMBEVO_TRANSFER_REPLAY ? readFileSync(process.env.EMBEVO_TRANSFER_REPLAY) : null;

// Damaged copies of the replay, one per way a file can be bad.
const headerLine = replayBytes.indexOf(10, 14);
const bad = {
  'garbage.bin': Buffer.from('PK\x03\x04 this is a zip file, not a replay', 'latin1'),
  'truncated.replay': replayBytes.subarray(0, file.body + Math.floor(file.frames / 2) * file.header.frame_bytes + 17),
  'header-cut.replay': replayBytes.subarray(0, 40),
  'bad-json.replay': Buffer.concat([Buffer.from('embevo-replay\n{"format": "embevo-replay", "frames": 3,\n'),
    replayBytes.subarray(headerLine + 1)]),
  'truncated.replay.gz': gzipSync(replayBytes).subarray(0, 200),
};
const expectedMessage = {
  'garbage.bin': /^Cannot open garbage\.bin: not an embevo replay/,
  'truncated.replay': /^Cannot open truncated\.replay: truncated replay: the header gives \d+ bytes, the file has \d+$/,
  'header-cut.replay': /^Cannot open header-cut\.replay: truncated replay: the header line has no end$/,
  'bad-json.replay': /^Cannot open bad-json\.replay: malformed replay header/,
  'truncated.replay.gz': /^Cannot open truncated\.replay\.gz: truncated or damaged gzip file/,
};
const data = { 'replay.replay': replayBytes, 'replay.replay.gz': gzipSync(replayBytes), ...bad };
if (transferBytes) data['transfer.replay'] = transferBytes;

let server;
let chromium;
const errors = [];
const scratch = mkdtempSync(join(tmpdir(), 'embevo-viewer-test-'));

before(async () => {
  server = await serve(viewerDir, data);
  chromium = await launch();
});
after(async () => {
  if (chromium) await chromium.close();
  if (server) await server.close();
  rmSync(scratch, { recursive: true, force: true });
});

async function openReplay(name) {
  const page = await openPage(chromium.browser, errors);
  await page.goto(server.url + '/index.html?replay=/data/' + name);
  return { page, status: await settled(page) };
}

const viewer = (page, f, ...args) => page.evaluate(f, ...args);

test('the recorded replay is what the format says', () => {
  assert.deepEqual(file.header.robot_fields.map((f) => [f.name, f.offset, f.type]), ROBOT_FIELDS);
  assert.equal(file.header.robot_bytes, 64);
  assert.equal(file.header.frame_bytes, 4 + 8 * file.batteries + 64 * file.robots);
  assert.equal(file.robots, 4);
  assert.ok(file.frames >= 100, 'a replay of ' + file.frames + ' frames');
  assert.equal(file.bodyFrames, file.frames);
  // The replay has events of several kinds, so that the counts below check something.
  assert.ok(file.events.capture > 0 && file.events.invitation > 0, JSON.stringify(file.events));
});

test('a recorded replay loads: its frames and events are the file\'s', async () => {
  const { page, status } = await openReplay('replay.replay');
  assert.equal(status, 'ready');
  const seen = await viewer(page, () => {
    const v = window.embevoViewer;
    return { frames: v.state.replay.frames, robots: v.state.replay.robots, events: v.state.replay.eventCounts,
      steps: Array.from({ length: v.state.replay.frames }, (_, k) => v.state.replay.step(k)),
      title: document.getElementById('title').textContent, message: v.state.message };
  });
  assert.equal(seen.frames, file.frames);
  assert.equal(seen.robots, 4);
  assert.deepEqual(seen.events, file.events);
  const h = file.header.events;
  assert.deepEqual(seen.events, { capture: h.captures, invitation: h.invitations, mating: h.matings,
    reproductive: h.reproductive_matings, death: h.deaths });
  assert.deepEqual(seen.steps, Array.from({ length: file.frames }, (_, k) => file.step(k)));
  assert.match(seen.title, /survival/);
  assert.equal(seen.message, '');
  // The lifetimes' potentials are the file's numbers.
  const phi = await viewer(page, () => Array.from(window.embevoViewer.state.replay.potentials(0)));
  assert.deepEqual(phi, file.potentials(0));
  await page.close();
});

test('the robots drawn at frame k sit where the file says', async () => {
  const { page } = await openReplay('replay.replay');
  for (const k of [0, 1, Math.floor(file.frames / 2), file.frames - 1]) {
    const drawn = await viewer(page, (frame) => {
      const v = window.embevoViewer;
      v.setFrame(frame);
      const box = document.getElementById('arena').getBoundingClientRect();
      return { last: v.renderer.lastDraw, t: v.renderer.transform, box: { w: box.width, h: box.height } };
    }, k);
    assert.equal(drawn.last.frame, k);
    assert.equal(drawn.last.robots.length, 4);
    for (let r = 0; r < 4; ++r) {
      const want = file.robot(k, r);
      const got = drawn.last.robots[r];
      assert.equal(got.x, want.x, 'robot ' + r + ' x at frame ' + k);
      assert.equal(got.y, want.y);
      assert.equal(got.heading, want.heading);
      assert.ok(Math.abs(got.px - (drawn.t.ox + want.x * drawn.t.scale)) < 1e-9);
      assert.ok(Math.abs(got.py - (drawn.t.oy - want.y * drawn.t.scale)) < 1e-9);
      assert.ok(got.px > 0 && got.px < drawn.box.w && got.py > 0 && got.py < drawn.box.h);
    }
    for (let b = 0; b < file.batteries; ++b) {
      assert.deepEqual({ x: drawn.last.packs[b].x, y: drawn.last.packs[b].y }, file.pack(k, b));
    }
  }
  await page.close();
});

test('play, the step buttons, the keys and the timeline move the frame', async () => {
  const { page } = await openReplay('replay.replay');
  const frame = () => viewer(page, () => window.embevoViewer.state.frame);
  await page.select('#speed', '64');
  assert.equal(await viewer(page, () => window.embevoViewer.state.speed), 64);
  await page.click('#play');
  await new Promise((resolve) => setTimeout(resolve, 700));
  const played = await viewer(page, () => ({ frame: window.embevoViewer.state.frame, playing: window.embevoViewer.state.playing,
    stats: window.embevoViewer.stats }));
  assert.ok(played.frame > 0, 'played to frame ' + played.frame);
  const drawMs = played.stats.drawMs.slice(-played.stats.playedFrames);
  console.log('# played ' + played.stats.playedFrames + ' animation frames, mean draw ' +
    (drawMs.reduce((a, b) => a + b, 0) / Math.max(1, drawMs.length)).toFixed(2) + ' ms');
  if (played.playing) await page.click('#play');  // pause
  const paused = await frame();
  await new Promise((resolve) => setTimeout(resolve, 200));
  assert.equal(await frame(), paused);
  assert.equal(await viewer(page, () => window.embevoViewer.state.playing), false);

  await page.click('#forward');
  assert.equal(await frame(), Math.min(paused + 1, file.frames - 1));
  await page.click('#back');
  assert.equal(await frame(), paused);
  await page.keyboard.press('ArrowRight');
  assert.equal(await frame(), Math.min(paused + 1, file.frames - 1));

  const box = await (await page.$('#timeline')).boundingBox();
  const at = (fraction) => box.x + 6 + fraction * (box.width - 12);
  await page.mouse.click(at(0.25), box.y + box.height / 2);
  const quarter = await frame();
  assert.ok(Math.abs(quarter - file.frames * 0.25) <= 1.5, 'clicked at a quarter: frame ' + quarter);
  await page.mouse.move(at(0.25), box.y + 10);
  await page.mouse.down();
  await page.mouse.move(at(0.5), box.y + 10, { steps: 5 });
  await page.mouse.move(at(0.75), box.y + 10, { steps: 5 });
  await page.mouse.up();
  const dragged = await frame();
  assert.ok(Math.abs(dragged - file.frames * 0.75) <= 1.5, 'dragged to three quarters: frame ' + dragged);
  const clock = await page.$eval('#clock', (e) => e.textContent);
  assert.match(clock, new RegExp('^frame ' + (dragged + 1) + ' / ' + file.frames + ' · step ' + file.step(dragged) + ' '));
  await page.close();
});

test('the toggles hide and show the cones', async () => {
  const { page } = await openReplay('replay.replay');
  const k = Math.floor(file.frames / 3);
  // A point inside a robot's camera cone and one inside an infrared cone: along the heading from the camera
  // (0.3 to 0.9 m) and from the IR port (0.2 to 0.8 m), inside the arena, clear of every robot and pack;
  // returned in canvas pixels with the pixel's colour.
  const probe = () => viewer(page, (frame) => {
    const v = window.embevoViewer;
    v.setFrame(frame);
    const c = v.state.replay.config;
    const canvas = document.getElementById('arena');
    const ctx = canvas.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    const out = { cones: v.renderer.lastDraw.cones, camera: null, infrared: null };
    const drawn = v.renderer.lastDraw;
    const clear = (wx, wy) => drawn.robots.every((r) => Math.hypot(r.x - wx, r.y - wy) > c.robot.body_radius + 0.03) &&
      drawn.packs.every((p) => Math.hypot(p.x - wx, p.y - wy) > c.arena.battery_radius + 0.03);
    for (const x of drawn.robots) {
      for (const [name, origin, first] of [['camera', c.robot.camera, 0.3], ['infrared', c.robot.ir_port, 0.2]]) {
        for (let ahead = first; ahead <= first + 0.6 && !out[name]; ahead += 0.05) {
          const ch = Math.cos(x.heading);
          const sh = Math.sin(x.heading);
          const wx = x.x + ch * (origin[0] + ahead) - sh * origin[1];
          const wy = x.y + sh * (origin[0] + ahead) + ch * origin[1];
          if (wx < 0.1 || wy < 0.1 || wx > c.arena.width - 0.1 || wy > c.arena.height - 0.1 || !clear(wx, wy)) continue;
          const s = v.renderer.toScreen(wx, wy);
          const p = ctx.getImageData(Math.round(s.x * dpr), Math.round(s.y * dpr), 1, 1).data;
          out[name] = { px: s.x, py: s.y, rgb: [p[0], p[1], p[2]] };
        }
      }
    }
    return out;
  }, k);
  const on = await probe();
  const controlled = Array.from({ length: 4 }, (_, r) => file.robot(k, r)).filter((x) => x.flags & 1).length;
  assert.deepEqual(on.cones, { camera: controlled, infrared: controlled });
  assert.ok(on.camera && on.infrared, 'found points in the cones');

  await page.click('[data-toggle="camera"]');
  const noCamera = await probe();
  assert.equal(noCamera.cones.camera, 0);
  assert.equal(noCamera.cones.infrared, controlled);
  const at = (where, px, py) => viewer(page, ([x, y]) => {
    const ctx = document.getElementById('arena').getContext('2d');
    const d = ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data;
    return [d[0], d[1], d[2]];
  }, [px, py]);
  assert.notDeepEqual(await at('camera', on.camera.px, on.camera.py), on.camera.rgb);

  await page.click('[data-toggle="infrared"]');
  const none = await probe();
  assert.deepEqual(none.cones, { camera: 0, infrared: 0 });
  assert.notDeepEqual(await at('infrared', on.infrared.px, on.infrared.py), on.infrared.rgb);

  await page.click('[data-toggle="camera"]');
  await page.click('[data-toggle="infrared"]');
  const back = await probe();
  assert.deepEqual(back.cones, on.cones);
  assert.deepEqual(await at('camera', on.camera.px, on.camera.py), on.camera.rgb);
  assert.deepEqual(await at('infrared', on.infrared.px, on.infrared.py), on.infrared.rgb);
  await page.close();
});

// A frame in which no event flashes, the robots stand apart and no pack lies under a robot, so that the
// centre pixel of every robot and pack shows its own colour.
function clearFrame() {
  const body = file.header.config.robot.body_radius;
  const pack = file.header.config.arena.battery_radius;
  for (let k = Math.floor(file.frames / 2); k < file.frames; ++k) {
    let ok = true;
    for (let j = Math.max(0, k - 8); j <= k && ok; ++j) {
      for (let r = 0; r < 4; ++r) {
        const x = file.robot(j, r);
        if (x.flags & (32 | 16 | 64 | 128) || x.partner >= 0) ok = false;
      }
    }
    const robots = Array.from({ length: 4 }, (_, r) => file.robot(k, r));
    for (let a = 0; a < 4 && ok; ++a) {
      if (!(robots[a].flags & 1)) ok = false;
      for (let b = a + 1; b < 4; ++b) {
        if (Math.hypot(robots[a].x - robots[b].x, robots[a].y - robots[b].y) < 3 * body) ok = false;
      }
      for (let p = 0; p < file.batteries; ++p) {
        const q = file.pack(k, p);
        if (Math.hypot(robots[a].x - q.x, robots[a].y - q.y) < body + pack + 0.03) ok = false;
      }
    }
    if (ok) return k;
  }
  throw new Error('no clear frame in the replay');
}

test('a screenshot of a known frame has the four robots and the packs in place', async () => {
  const { page } = await openReplay('replay.replay');
  const k = clearFrame();
  const drawn = await viewer(page, (frame) => { window.embevoViewer.setFrame(frame); return window.embevoViewer.renderer.lastDraw; }, k);
  const png = await page.screenshot({ encoding: 'base64' });
  // The screenshot decoded by the browser itself, its pixels read at the robots' and packs' centres.
  const points = [...drawn.robots.map((r) => [r.px, r.py]), ...drawn.packs.map((p) => [p.px, p.py])];
  const pixels = await viewer(page, async ([b64, pts]) => {
    const image = new Image();
    image.src = 'data:image/png;base64,' + b64;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = image.width;
    canvas.height = image.height;
    const ctx = canvas.getContext('2d');
    ctx.drawImage(image, 0, 0);
    const arena = document.getElementById('arena').getBoundingClientRect();
    return { size: [image.width, image.height], rgb: pts.map(([x, y]) => {
      const d = ctx.getImageData(Math.round(arena.left + x), Math.round(arena.top + y), 1, 1).data;
      return [d[0], d[1], d[2]];
    }) };
  }, [png, points]);
  assert.deepEqual(pixels.size, [1280, 800]);
  const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));
  const near = (got, want, what) => assert.ok(got.every((v, i) => Math.abs(v - want[i]) <= 24),
    what + ': got rgb(' + got + '), expected about rgb(' + want + ')');
  const robotColours = ['#f28e2b', '#9467bd', '#17becf', '#8c564b'];
  for (let r = 0; r < 4; ++r) near(pixels.rgb[r], hex(robotColours[r]), 'robot ' + r + ' at frame ' + k);
  for (let b = 0; b < file.batteries; ++b) near(pixels.rgb[4 + b], hex('#1f5fbf'), 'pack ' + b + ' at frame ' + k);
  // And the robots are where the file puts them (the screenshot's pixels above were read there).
  for (let r = 0; r < 4; ++r) assert.equal(drawn.robots[r].x, file.robot(k, r).x);
  await page.close();
});

test('the page is readable at 1280 x 800: nothing overflows, every robot\'s card is in view', async () => {
  const { page } = await openReplay('replay.replay');
  const layout = await viewer(page, () => {
    const panel = document.getElementById('panel');
    const cards = [...panel.querySelectorAll('.robot')].map((c) => c.getBoundingClientRect());
    const arena = document.getElementById('arena').getBoundingClientRect();
    return { scrollWidth: document.documentElement.scrollWidth, scrollHeight: document.documentElement.scrollHeight,
      cards: cards.map((c) => c.bottom), panelBottom: panel.getBoundingClientRect().bottom,
      arena: [arena.width, arena.height] };
  });
  assert.ok(layout.scrollWidth <= 1280 && layout.scrollHeight <= 800, JSON.stringify(layout));
  assert.equal(layout.cards.length, 4);
  assert.ok(layout.cards.every((b) => b <= layout.panelBottom), JSON.stringify(layout));
  assert.ok(Math.min(...layout.arena) >= 550, 'the arena canvas is ' + layout.arena);
  await page.close();
});

test('a gzipped replay and a dropped file open as the replay itself', async () => {
  const { page, status } = await openReplay('replay.replay.gz');
  assert.equal(status, 'ready');
  assert.equal(await viewer(page, () => window.embevoViewer.state.replay.frames), file.frames);
  const dropped = await viewer(page, async () => {
    const bytes = await (await fetch('/data/replay.replay')).arrayBuffer();
    const transfer = new DataTransfer();
    transfer.items.add(new File([bytes], 'dropped.replay'));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true, cancelable: true }));
    await new Promise((resolve) => setTimeout(resolve, 50));
    return { status: window.embevoViewer.state.status, name: window.embevoViewer.state.name,
      frames: window.embevoViewer.state.replay && window.embevoViewer.state.replay.frames };
  });
  assert.deepEqual(dropped, { status: 'ready', name: 'dropped.replay', frames: file.frames });
  await page.close();
});

test('the transfer program\'s replay (two robots, the small arena) opens', { skip: !transferBytes }, async () => {
  const transfer = readReplay(transferBytes);
  const { page, status } = await openReplay('transfer.replay');
  assert.equal(status, 'ready');
  const seen = await viewer(page, () => ({ frames: window.embevoViewer.state.replay.frames,
    robots: window.embevoViewer.renderer.lastDraw.robots.length, cards: document.querySelectorAll('.robot').length,
    title: document.getElementById('title').textContent }));
  assert.deepEqual({ frames: seen.frames, robots: seen.robots, cards: seen.cards },
    { frames: transfer.frames, robots: 2, cards: 2 });
  assert.match(seen.title, /transfer · run 0 · test lifetime, trial \d+, with shaping/);
  await page.close();
});

test('a malformed or truncated replay shows one clear message', async () => {
  // The first from ?replay=URL in a new page, the others from URLs opened one after the other in that page.
  const { page: first, status: firstStatus } = await openReplay(Object.keys(bad)[0]);
  assert.equal(firstStatus, 'error');
  for (const name of Object.keys(bad)) {
    const page = first;
    const status = await viewer(page, async (url) => {
      await window.embevoViewer.openUrl(url);
      return window.embevoViewer.state.status;
    }, '/data/' + name);
    assert.equal(status, 'error', name);
    const shown = await viewer(page, () => [...document.querySelectorAll('[role="alert"]')]
      .filter((e) => !e.hidden && e.getClientRects().length > 0).map((e) => e.textContent));
    assert.equal(shown.length, 1, name + ': ' + JSON.stringify(shown));
    assert.match(shown[0], expectedMessage[name]);
    assert.ok(!shown[0].includes('\n'));
    assert.equal(await viewer(page, () => window.embevoViewer.state.replay), null);
  }
  await first.close();
  // The same from the file picker, after a good replay was open: the message replaces it.
  const { page } = await openReplay('replay.replay');
  const path = join(scratch, 'truncated.replay');
  writeFileSync(path, bad['truncated.replay']);
  const input = await page.$('#file');
  await input.uploadFile(path);
  await page.waitForFunction(() => window.embevoViewer.state.status === 'error');
  assert.match(await page.$eval('#message', (e) => e.textContent), expectedMessage['truncated.replay']);
  // And a good file from the picker clears the message.
  const good = join(scratch, 'good.replay');
  writeFileSync(good, replayBytes);
  await input.uploadFile(good);
  await page.waitForFunction(() => window.embevoViewer.state.status === 'ready');
  assert.equal(await page.$eval('#message', (e) => e.hidden), true);
  await page.close();
});

test('no console errors on any page', () => {
  assert.deepEqual(errors, []);
});
