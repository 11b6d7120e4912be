// Reads a replay file (docs/OUTPUTS.md "Replays"; written by examples/survival/replay/replay_format.hpp):
//   "embevo-replay\n", one line of JSON header, then a body of fixed-size little-endian frames and the lifetimes'
//   potential grids.
// Frame k is read where it lies (k x frame_bytes into the body), so scrubbing decodes nothing else. Every check
// fails with a ReplayError whose one-line message the page shows. A gzipped replay is inflated first.
(function (ns) {
  'use strict';

  const MAGIC = 'embevo-replay\n';
  const VERSION = 1;
  // The robot record's fields the viewer reads, with their types; their offsets come from the header.
  const FIELDS = {
    x: 'f32', y: 'f32', heading: 'f32', energy: 'f32', lifetime: 'u32', flags: 'u8', action: 'u8', round: 'u8',
    partner: 'i8', sightings: 'u8', state: 'u8', time_sharing: 'u16', state_angle: 'f32', state_distance: 'f32',
    phi: 'f32', battery_angle: 'f32', battery_distance: 'f32', tail_angle: 'f32', tail_distance: 'f32',
    face_angle: 'f32', face_distance: 'f32',
  };
  const FLAG = {
    controlled: 1, tailLed: 2, magnet: 4, matingModule: 8, invitation: 16, capture: 32, reproductive: 64, death: 128,
  };
  const SIGHT = { battery: 1, tail: 2, face: 4 };
  const SPECIAL = 0x80;
  const IDLE = 0xFFFFFFFF;
  // Event kinds, in the order of the timeline's rows.
  const EVENT_KINDS = ['capture', 'invitation', 'mating', 'reproductive', 'death'];

  class ReplayError extends Error {}

  // The bytes of a file, inflated when it is gzipped (magic 1f 8b).
  async function inflateIfGzipped(buffer) {
    const b = new Uint8Array(buffer);
    if (b.length < 2 || b[0] !== 0x1f || b[1] !== 0x8b) return buffer;
    if (typeof DecompressionStream === 'undefined') throw new ReplayError('this browser cannot inflate a gzipped replay');
    try {
      const stream = new Blob([buffer]).stream().pipeThrough(new DecompressionStream('gzip'));
      return await new Response(stream).arrayBuffer();
    } catch (e) {
      throw new ReplayError('truncated or damaged gzip file (' + e.message + ')');
    }
  }

  function isCount(v) { return Number.isInteger(v) && v >= 0; }

  function parseReplay(buffer) {
    const bytes = new Uint8Array(buffer);
    for (let i = 0; i < MAGIC.length; ++i) {
      if (bytes[i] !== MAGIC.charCodeAt(i)) {
        throw new ReplayError('not an embevo replay (the file does not start with "embevo-replay")');
      }
    }
    const end = bytes.indexOf(10, MAGIC.length);
    if (end < 0) throw new ReplayError('truncated replay: the header line has no end');
    let h;
    try {
      h = JSON.parse(new TextDecoder().decode(bytes.subarray(MAGIC.length, end)));
    } catch (e) {
      throw new ReplayError('malformed replay header (' + e.message + ')');
    }
    if (h === null || typeof h !== 'object' || h.format !== 'embevo-replay') {
      throw new ReplayError('not an embevo replay header');
    }
    if (h.version !== VERSION) {
      throw new ReplayError('replay version ' + h.version + ', this viewer reads version ' + VERSION);
    }
    for (const key of ['frames', 'robots', 'batteries', 'frame_bytes', 'robot_bytes']) {
      if (!isCount(h[key])) throw new ReplayError('malformed replay header (no count "' + key + '")');
    }
    if (h.robots < 1 || h.frame_bytes !== 4 + 8 * h.batteries + h.robot_bytes * h.robots) {
      throw new ReplayError('malformed replay header (frame_bytes does not match the robots and packs)');
    }
    if (!Array.isArray(h.lifetimes) || !h.potential_grid || !isCount(h.potential_grid.values)) {
      throw new ReplayError('malformed replay header (no lifetimes or potential_grid)');
    }
    const offsets = {};
    for (const f of Array.isArray(h.robot_fields) ? h.robot_fields : []) offsets[f.name] = f;
    for (const [name, type] of Object.entries(FIELDS)) {
      const f = offsets[name];
      if (!f || f.type !== type || !isCount(f.offset) || f.offset >= h.robot_bytes) {
        throw new ReplayError('malformed replay header (robot field "' + name + '" missing or not ' + type + ')');
      }
    }
    const c = h.config;
    if (!c || !c.arena || !(c.arena.width > 0) || !(c.arena.height > 0) || !c.robot || !c.vision || !c.infrared) {
      throw new ReplayError('malformed replay header (no config with arena, robot, vision and infrared)');
    }
    const body = end + 1;
    const grid = h.potential_grid;
    const expected = body + h.frames * h.frame_bytes + h.lifetimes.length * grid.values * 4;
    if (bytes.length !== expected) {
      throw new ReplayError((bytes.length < expected ? 'truncated' : 'oversized') + ' replay: the header gives ' +
        expected + ' bytes, the file has ' + bytes.length);
    }
    return new Replay(h, buffer, body, offsets);
  }

  class Replay {
    constructor(header, buffer, body, fields) {
      this.header = header;
      this.config = header.config;
      this.frames = header.frames;
      this.robots = header.robots;
      this.batteries = header.batteries;
      this.frameBytes = header.frame_bytes;
      this.robotBytes = header.robot_bytes;
      this.lifetimes = header.lifetimes;
      this.grid = header.potential_grid;
      this.view = new DataView(buffer, body);
      this.potentialStart = this.frames * this.frameBytes;
      const o = {};
      for (const name of Object.keys(FIELDS)) o[name] = fields[name].offset;
      this.o = o;
      this.potentialCache = new Map();
      this.scanEvents();
    }

    step(k) { return this.view.getUint32(k * this.frameBytes, true); }
    packX(k, b) { return this.view.getFloat32(k * this.frameBytes + 4 + 8 * b, true); }
    packY(k, b) { return this.view.getFloat32(k * this.frameBytes + 8 + 8 * b, true); }

    // Robot r in frame k, written into `out` (reused, so drawing allocates nothing per frame).
    readRobot(k, r, out) {
      const v = this.view;
      const o = this.o;
      const at = k * this.frameBytes + 4 + 8 * this.batteries + this.robotBytes * r;
      out.x = v.getFloat32(at + o.x, true);
      out.y = v.getFloat32(at + o.y, true);
      out.heading = v.getFloat32(at + o.heading, true);
      out.energy = v.getFloat32(at + o.energy, true);
      out.lifetime = v.getUint32(at + o.lifetime, true);
      out.flags = v.getUint8(at + o.flags);
      out.action = v.getUint8(at + o.action);
      out.round = v.getUint8(at + o.round);
      out.partner = v.getInt8(at + o.partner);
      out.sightings = v.getUint8(at + o.sightings);
      out.state = v.getUint8(at + o.state);
      out.timeSharing = v.getUint16(at + o.time_sharing, true);
      out.stateAngle = v.getFloat32(at + o.state_angle, true);
      out.stateDistance = v.getFloat32(at + o.state_distance, true);
      out.phi = v.getFloat32(at + o.phi, true);
      out.batteryAngle = v.getFloat32(at + o.battery_angle, true);
      out.batteryDistance = v.getFloat32(at + o.battery_distance, true);
      out.tailAngle = v.getFloat32(at + o.tail_angle, true);
      out.tailDistance = v.getFloat32(at + o.tail_distance, true);
      out.faceAngle = v.getFloat32(at + o.face_angle, true);
      out.faceDistance = v.getFloat32(at + o.face_distance, true);
      return out;
    }

    // Lifetime i's potential values (grid.values float32: foraging grid, face grid, tail LED grid, specials).
    potentials(i) {
      let p = this.potentialCache.get(i);
      if (!p) {
        const n = this.grid.values;
        p = new Float32Array(n);
        const at = this.potentialStart + i * n * 4;
        for (let k = 0; k < n; ++k) p[k] = this.view.getFloat32(at + 4 * k, true);
        this.potentialCache.set(i, p);
      }
      return p;
    }

    // Every robot's events, frame by frame (each robot's own: a mating shows in both partners' records), the
    // totals per kind, and where the recorded steps jump (a lifetime's time-sharings lie apart).
    scanEvents() {
      const frame = [];
      const robot = [];
      const kind = [];
      const start = new Uint32Array(this.frames + 1);
      const counts = { capture: 0, invitation: 0, mating: 0, reproductive: 0, death: 0 };
      const gaps = [];
      const x = {};
      for (let k = 0; k < this.frames; ++k) {
        start[k] = frame.length;
        if (k > 0 && this.step(k) !== this.step(k - 1) + 1) gaps.push(k);
        for (let r = 0; r < this.robots; ++r) {
          this.readRobot(k, r, x);
          if (x.lifetime !== IDLE && x.lifetime >= this.lifetimes.length) {
            throw new ReplayError('malformed replay: frame ' + k + ' refers to lifetime ' + x.lifetime + ' of ' +
              this.lifetimes.length);
          }
          const add = (name, id) => { frame.push(k); robot.push(r); kind.push(id); counts[name] += 1; };
          if (x.flags & FLAG.capture) add('capture', 0);
          if (x.flags & FLAG.invitation) add('invitation', 1);
          if (x.partner >= 0) add('mating', 2);
          if (x.flags & FLAG.reproductive) add('reproductive', 3);
          if (x.flags & FLAG.death) add('death', 4);
        }
      }
      start[this.frames] = frame.length;
      this.events = { frame: Int32Array.from(frame), robot: Int32Array.from(robot), kind: Int8Array.from(kind), start };
      this.eventCounts = counts;
      this.gaps = gaps;
    }
  }

  ns.replay = { parseReplay, inflateIfGzipped, ReplayError, Replay, FLAG, SIGHT, SPECIAL, IDLE, EVENT_KINDS };
})(window.EmbevoViewer = window.EmbevoViewer || {});
