// The viewer page: opening a replay (file picker, drag and drop, ?replay=URL), playback (play / pause, speed,
// step by step), the timeline with the events marked on it, and the toggles. One frame per animation frame is
// drawn while playing; a paused page draws only when something changes.
//
// window.embevoViewer is the page's state and a few actions, for the browser tests (tests/viewer) and for
// anyone at the console: state.frame, state.playing, state.speed, state.toggles, state.status ("empty",
// "loading", "ready", "error"), state.message, renderer.lastDraw (what the last frame drew, with the robots' and
// packs' screen positions), setFrame(k), play(), pause(), setSpeed(s), setToggle(name, on), openUrl(url).
(function (ns) {
  'use strict';

  const { parseReplay, inflateIfGzipped, ReplayError, EVENT_KINDS } = ns.replay;
  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64];
  const EVENT_COLOURS = ['capture', 'invitation', 'mating', 'reproductive', 'death'].map((k) => ns.render.COLOURS[k]);

  const $ = (id) => document.getElementById(id);
  const canvas = $('arena');
  const renderer = new ns.render.ArenaRenderer(canvas);
  const panel = new ns.panel.Panel($('panel'));
  const timeline = $('timeline');
  const playButton = $('play');
  const speedSelect = $('speed');
  const clock = $('clock');
  const message = $('message');

  const state = {
    status: 'empty', message: '', name: '', replay: null, frame: 0, playing: false, speed: 4,
    toggles: { camera: true, infrared: true, sightings: true, heading: true, face: true, tailLed: true },
  };
  // Playback figures, for measuring: animation frames drawn while playing, and the last draw times (ms).
  const stats = { playedFrames: 0, drawMs: [], startedAt: 0 };

  function setStatus(status) {
    state.status = status;
    document.body.dataset.state = status;
  }

  function showMessage(text) {
    state.message = text;
    message.textContent = text;
    message.hidden = !text;
  }

  function fail(name, error) {
    pause();
    state.replay = null;
    renderer.replay = null;
    renderer.lastDraw = null;
    panel.replay = null;
    $('panel').textContent = '';
    $('title').textContent = '';
    setStatus('error');
    const why = error instanceof ReplayError ? error.message : 'could not read it (' + error.message + ')';
    showMessage('Cannot open ' + name + ': ' + why);
    draw();
  }

  async function openBuffer(buffer, name) {
    pause();
    setStatus('loading');
    showMessage('');
    try {
      const replay = parseReplay(await inflateIfGzipped(buffer));
      if (replay.frames === 0) throw new ReplayError('the replay holds no frames');
      state.replay = replay;
      state.name = name;
      state.frame = 0;
      renderer.setReplay(replay);
      panel.setReplay(replay);
      drawTimelineBackground();
      $('title').textContent = describe(replay, name);
      setStatus('ready');
      draw();
    } catch (e) {
      fail(name, e);
    }
  }

  function describe(replay, name) {
    const h = replay.header;
    const s = h.stretch || {};
    const src = h.source || {};
    let what = '';
    if (s.kind === 'last_steps') what = 'the last ' + replay.frames + ' steps';
    else if (s.kind === 'generation') what = 'robot ' + s.robot + "'s generation " + s.generation +
      (s.time_sharing ? ', time-sharing ' + s.time_sharing : '');
    else if (s.kind === 'lifetime') what = 'agent ' + s.agent + ' of robot ' + s.robot + ', generation ' + s.generation;
    else if (s.kind === 'test_lifetime') what = 'test lifetime, trial ' + s.trial + (s.shaping ? ', with' : ', without') +
      ' shaping';
    const run = src.run !== undefined ? ' · run ' + src.run + (src.selection ? ' (' + src.selection + ')' : '') : '';
    return name + ' · ' + (h.program || '?') + run + ' · ' + what;
  }

  async function openFile(file) {
    let buffer;
    try {
      buffer = await file.arrayBuffer();
    } catch (e) {
      fail(file.name, e);
      return;
    }
    await openBuffer(buffer, file.name);
  }

  async function openUrl(url) {
    setStatus('loading');
    let response;
    try {
      response = await fetch(url);
    } catch (e) {
      fail(url, new ReplayError('the address could not be fetched (' + e.message + ')'));
      return;
    }
    if (!response.ok) {
      fail(url, new ReplayError('the server answered ' + response.status + ' ' + response.statusText));
      return;
    }
    await openBuffer(await response.arrayBuffer(), url.split('/').pop() || url);
  }

  // --- playback ---

  let raf = 0;
  let last = 0;
  let carry = 0;

  function stepSeconds() {
    const a = state.replay && state.replay.config.arena;
    return a && a.step_seconds > 0 ? a.step_seconds : 0.24;
  }

  function play() {
    if (!state.replay) return;
    if (state.frame >= state.replay.frames - 1) state.frame = 0;
    state.playing = true;
    playButton.innerHTML = '&#10074;&#10074;';
    last = 0;
    carry = 0;
    stats.playedFrames = 0;
    stats.startedAt = performance.now();
    if (!raf) raf = requestAnimationFrame(tick);
  }

  function pause() {
    state.playing = false;
    playButton.innerHTML = '&#9654;';
  }

  function tick(now) {
    raf = 0;
    if (!state.playing || !state.replay) return;
    if (last) {
      carry += ((now - last) / 1000) * state.speed / stepSeconds();
      const advance = Math.floor(carry);
      carry -= advance;
      state.frame = Math.min(state.frame + advance, state.replay.frames - 1);
      if (state.frame === state.replay.frames - 1) pause();
    }
    last = now;
    draw();
    stats.playedFrames += 1;
    if (state.playing) raf = requestAnimationFrame(tick);
  }

  function setFrame(k) {
    if (!state.replay) return;
    state.frame = Math.max(0, Math.min(state.replay.frames - 1, Math.round(k)));
    draw();
  }

  function setSpeed(s) {
    const speed = Number(s);
    if (!SPEEDS.includes(speed)) return;
    state.speed = speed;
    speedSelect.value = String(speed);
  }

  function setToggle(name, on) {
    if (!(name in state.toggles)) return;
    state.toggles[name] = !!on;
    const box = document.querySelector('[data-toggle="' + name + '"]');
    if (box) box.checked = !!on;
    draw();
  }

  // --- drawing ---

  let timelineImage = null;

  function sizeTimeline() {
    const box = timeline.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    timeline.width = Math.round(box.width * dpr);
    timeline.height = Math.round(box.height * dpr);
  }

  const PAD = 6;
  function frameToX(k, width) {
    const n = state.replay.frames;
    return PAD + ((k + 0.5) / n) * (width - 2 * PAD);
  }
  function xToFrame(x, width) {
    const n = state.replay.frames;
    return Math.floor(((x - PAD) / (width - 2 * PAD)) * n);
  }

  // The events as ticks in one row per kind, and the jumps between the recorded steps, drawn once.
  function drawTimelineBackground() {
    sizeTimeline();
    const replay = state.replay;
    if (!replay) return;
    const dpr = window.devicePixelRatio || 1;
    const w = timeline.width / dpr;
    const h = timeline.height / dpr;
    timelineImage = document.createElement('canvas');
    timelineImage.width = timeline.width;
    timelineImage.height = timeline.height;
    const ctx = timelineImage.getContext('2d');
    ctx.scale(dpr, dpr);
    ctx.fillStyle = '#f1efe8';
    ctx.fillRect(PAD, 0, w - 2 * PAD, h);
    ctx.strokeStyle = '#b5b1a6';
    for (const k of replay.gaps) {
      const x = Math.round(PAD + (k / replay.frames) * (w - 2 * PAD)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, 0);
      ctx.lineTo(x, h);
      ctx.stroke();
    }
    const rows = EVENT_KINDS.length;
    const rowH = (h - 4) / rows;
    const ev = replay.events;
    for (let i = 0; i < ev.frame.length; ++i) {
      const kind = ev.kind[i];
      ctx.fillStyle = EVENT_COLOURS[kind];
      const x = frameToX(ev.frame[i], w);
      ctx.fillRect(x - (kind === 1 ? 0.5 : 1), 2 + kind * rowH, kind === 1 ? 1 : 2, rowH - 1);
    }
  }

  function drawTimeline() {
    const ctx = timeline.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, timeline.width, timeline.height);
    if (!state.replay || !timelineImage) return;
    ctx.drawImage(timelineImage, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const w = timeline.width / dpr;
    const h = timeline.height / dpr;
    const x = frameToX(state.frame, w);
    ctx.fillStyle = '#2f6fb3';
    ctx.fillRect(x - 1, 0, 2, h);
    ctx.beginPath();
    ctx.moveTo(x - 5, 0);
    ctx.lineTo(x + 5, 0);
    ctx.lineTo(x, 6);
    ctx.fill();
  }

  let lastClock = '';
  function drawClock() {
    let text = '';
    if (state.replay) {
      const step = state.replay.step(state.frame);
      text = 'frame ' + (state.frame + 1) + ' / ' + state.replay.frames + ' · step ' + step + ' · ' +
        (step * stepSeconds()).toFixed(1) + ' s';
    }
    if (text !== lastClock) {
      lastClock = text;
      clock.textContent = text;
    }
  }

  function draw() {
    const t0 = performance.now();
    renderer.draw(state.replay ? state.frame : 0, state.toggles);
    if (state.replay) panel.update(state.frame);
    drawTimeline();
    drawClock();
    const ms = performance.now() - t0;
    stats.drawMs.push(ms);
    if (stats.drawMs.length > 600) stats.drawMs.shift();
  }

  // --- wiring ---

  playButton.addEventListener('click', () => (state.playing ? pause() : play()));
  $('back').addEventListener('click', () => { pause(); setFrame(state.frame - 1); });
  $('forward').addEventListener('click', () => { pause(); setFrame(state.frame + 1); });
  speedSelect.addEventListener('change', () => setSpeed(speedSelect.value));
  for (const box of document.querySelectorAll('[data-toggle]')) {
    box.addEventListener('change', () => setToggle(box.dataset.toggle, box.checked));
  }
  $('file').addEventListener('change', (e) => {
    const file = e.target.files && e.target.files[0];
    if (file) openFile(file);
    e.target.value = '';
  });

  let scrubbing = false;
  function scrub(e) {
    if (!state.replay) return;
    const box = timeline.getBoundingClientRect();
    setFrame(xToFrame(e.clientX - box.left, box.width));
  }
  timeline.addEventListener('pointerdown', (e) => {
    if (!state.replay) return;
    pause();
    scrubbing = true;
    if (timeline.setPointerCapture) timeline.setPointerCapture(e.pointerId);
    scrub(e);
  });
  timeline.addEventListener('pointermove', (e) => { if (scrubbing) scrub(e); });
  const endScrub = () => { scrubbing = false; };
  timeline.addEventListener('pointerup', endScrub);
  timeline.addEventListener('pointercancel', endScrub);

  document.addEventListener('keydown', (e) => {
    if (e.target && (e.target.tagName === 'SELECT' || e.target.tagName === 'INPUT')) return;
    if (e.key === ' ') { e.preventDefault(); state.playing ? pause() : play(); }
    else if (e.key === 'ArrowLeft') { pause(); setFrame(state.frame - 1); }
    else if (e.key === 'ArrowRight') { pause(); setFrame(state.frame + 1); }
    else if (e.key === '+' || e.key === '=') setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, SPEEDS.indexOf(state.speed) + 1)]);
    else if (e.key === '-') setSpeed(SPEEDS[Math.max(0, SPEEDS.indexOf(state.speed) - 1)]);
  });

  const drop = $('drop');
  let dragDepth = 0;
  document.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth += 1; drop.hidden = false; });
  document.addEventListener('dragover', (e) => { e.preventDefault(); });
  document.addEventListener('dragleave', () => { dragDepth = Math.max(0, dragDepth - 1); if (!dragDepth) drop.hidden = true; });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    dragDepth = 0;
    drop.hidden = true;
    const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
    if (file) openFile(file);
  });

  window.addEventListener('resize', () => {
    renderer.resize();
    if (state.replay) drawTimelineBackground(); else sizeTimeline();
    draw();
  });

  renderer.resize();
  sizeTimeline();
  draw();

  window.embevoViewer = { state, stats, renderer, panel, setFrame, play, pause, setSpeed, setToggle, openUrl, openBuffer, draw };

  const url = new URLSearchParams(window.location.search).get('replay');
  if (url) openUrl(url);
})(window.EmbevoViewer = window.EmbevoViewer || {});
