// Measures the viewer's playback in headless Chromium: plays a replay at each given speed for a few seconds and
// prints the animation frames per second and the time to draw one frame (mean, 95th percentile, max).
// Usage: node tests/viewer/measure.mjs REPLAY [SECONDS] [SPEED...]   (defaults: 5 s at 1x, 4x and 64x)
// A measurement, not a test: headless Chromium paces animation frames at 60 per second at most.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

import { launch, missingDependency, openPage, serve, settled } from './harness.mjs';

const [replayPath, seconds = '5', ...speeds] = process.argv.slice(2);
if (!replayPath) {
  console.error('usage: node tests/viewer/measure.mjs REPLAY [SECONDS] [SPEED...]');
  process.exit(2);
}
const missing = await missingDependency();
if (missing) {
  console.error('measure.mjs: ' + missing);
  process.exit(2);
}
const viewerDir = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'examples', 'survival', 'viewer');
const server = await serve(viewerDir, { 'replay.replay': readFileSync(replayPath) });
const chromium = await launch();
const errors = [];
try {
  const page = await openPage(chromium.browser, errors);
  await page.goto(server.url + '/index.html?replay=/data/replay.replay');
  if ((await settled(page)) !== 'ready') throw new Error(await page.evaluate(() => window.embevoViewer.state.message));
  const info = await page.evaluate(() => ({ frames: window.embevoViewer.state.replay.frames,
    robots: window.embevoViewer.state.replay.robots }));
  console.log(replayPath + ': ' + info.frames + ' frames, ' + info.robots + ' robots; viewport 1280 x 800');
  for (const speed of speeds.length ? speeds.map(Number) : [1, 4, 64]) {
    const r = await page.evaluate(async (s, ms) => {
      const v = window.embevoViewer;
      v.setFrame(0);
      v.setSpeed(s);
      v.play();
      const start = performance.now();
      // Until the time is up or the replay's end stops the playback.
      while (performance.now() - start < ms && v.state.playing) await new Promise((resolve) => setTimeout(resolve, 20));
      const elapsed = performance.now() - start;
      const frames = v.stats.playedFrames;
      v.pause();
      const draws = v.stats.drawMs.slice(-Math.min(frames, 600)).sort((a, b) => a - b);
      return { fps: (frames / elapsed) * 1000, frame: v.state.frame, mean: draws.reduce((a, b) => a + b, 0) / draws.length,
        p95: draws[Math.floor(draws.length * 0.95)], max: draws[draws.length - 1] };
    }, speed, Number(seconds) * 1000);
    console.log('speed ' + speed + 'x: ' + r.fps.toFixed(1) + ' frames/s drawn, draw time mean ' + r.mean.toFixed(2) +
      ' ms, p95 ' + r.p95.toFixed(2) + ' ms, max ' + r.max.toFixed(2) + ' ms (reached replay frame ' + r.frame + ')');
  }
  if (errors.length) console.log('console errors: ' + errors.join(' | '));
} finally {
  await chromium.close();
  await server.close();
}
