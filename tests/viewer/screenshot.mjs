// Writes a PNG screenshot of the viewer at 1280 x 800 showing a replay: the README's picture
// (scripts/viewer_screenshot.sh). Usage: node tests/viewer/screenshot.mjs REPLAY OUT.png [FRAME]
// Without FRAME: the first frame, from the middle on, in which a mating flashes and every robot is controlled.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

import { launch, missingDependency, openPage, readReplay, serve, settled } from './harness.mjs';

const [replayPath, out, frameArg] = process.argv.slice(2);
if (!replayPath || !out) {
  console.error('usage: node tests/viewer/screenshot.mjs REPLAY OUT.png [FRAME]');
  process.exit(2);
}
const missing = await missingDependency();
if (missing) {
  console.error('screenshot.mjs: ' + missing);
  process.exit(2);
}
const bytes = readFileSync(replayPath);
const file = readReplay(bytes);
let frame = frameArg === undefined ? -1 : Number(frameArg);
for (let k = Math.floor(file.frames / 2); frame < 0 && k < file.frames; ++k) {
  const robots = Array.from({ length: file.robots }, (_, r) => file.robot(k, r));
  if (robots.every((x) => x.flags & 1) && robots.some((x) => x.partner >= 0)) frame = k + 2;
}
if (frame < 0 || frame >= file.frames) frame = Math.floor(file.frames / 2);

const viewerDir = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'examples', 'survival', 'viewer');
const server = await serve(viewerDir, { [replayPath.split('/').pop()]: bytes });
const chromium = await launch();
try {
  const page = await openPage(chromium.browser, []);
  await page.goto(server.url + '/index.html?replay=/data/' + encodeURIComponent(replayPath.split('/').pop()));
  if ((await settled(page)) !== 'ready') throw new Error(await page.evaluate(() => window.embevoViewer.state.message));
  await page.evaluate((k) => window.embevoViewer.setFrame(k), frame);
  await page.screenshot({ path: out });
  console.log('screenshot.mjs: frame ' + frame + ' of ' + replayPath + ' written to ' + out);
} finally {
  await chromium.close();
  await server.close();
}
