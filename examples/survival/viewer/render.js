// Draws one frame of a replay on the arena canvas: the walls, the camera and infrared cones, the lines to the
// targets each camera reports, the battery packs, the robots (body, face, heading, tail LED, magnet) and a flash
// on each event of the last few frames. Geometry comes from the replay's config (the same numbers the run used).
// World frame as in the simulator: metres, x right, y up, headings counter-clockwise from +x.
(function (ns) {
  'use strict';

  const { FLAG, SIGHT } = ns.replay;
  const DEG = Math.PI / 180;
  const FLASH_FRAMES = 8;  // an event stays visible, fading, for this many frames
  const PALETTE = ['#f28e2b', '#9467bd', '#17becf', '#8c564b', '#e377c2', '#bcbd22', '#7f7f7f', '#ff9da7'];
  const COLOURS = {
    floor: '#fbfaf6', grid: '#ebe8df', wall: '#3d4047', pack: '#1f5fbf', packRim: '#0d3a80',
    camera: 'rgba(255, 196, 0, 0.13)', cameraEdge: 'rgba(200, 150, 0, 0.45)',
    infrared: 'rgba(214, 39, 40, 0.10)', infraredEdge: 'rgba(214, 39, 40, 0.40)',
    battery: '#1f5fbf', tail: '#12a150', face: '#d62728', ledOn: '#39e639', ledOff: '#555a60',
    capture: '#2b6cb0', invitation: '#d36fb4', mating: '#c2185b', reproductive: '#e0a800', death: '#111111',
  };

  function robotColour(r) {
    return r < PALETTE.length ? PALETTE[r] : 'hsl(' + ((r * 137) % 360) + ', 55%, 50%)';
  }

  function point(v) { return { x: v[0], y: v[1] }; }

  // The camera's detection region (Section 3.1, vision.hpp's detection_range): the full range within the central
  // half angle, falling linearly to edge_range at the field of view's edge; a polygon in the camera's frame.
  function detectionPolygon(range, v) {
    const fov = v.field_of_view_half_angle_deg * DEG;
    const full = v.full_range_half_angle_deg * DEG;
    const pts = [{ x: 0, y: 0 }];
    const n = 40;
    for (let i = 0; i <= n; ++i) {
      const a = -fov + (2 * fov * i) / n;
      const abs = Math.abs(a);
      const r = abs <= full ? range : range + (v.edge_range - range) * (abs - full) / (fov - full);
      pts.push({ x: r * Math.cos(a), y: r * Math.sin(a) });
    }
    return pts;
  }

  function wedge(range, half) {
    const pts = [{ x: 0, y: 0 }];
    const n = 24;
    for (let i = 0; i <= n; ++i) {
      const a = -half + (2 * half * i) / n;
      pts.push({ x: range * Math.cos(a), y: range * Math.sin(a) });
    }
    return pts;
  }

  class ArenaRenderer {
    constructor(canvas) {
      this.canvas = canvas;
      this.ctx = canvas.getContext('2d');
      this.replay = null;
      this.robot = [];
      this.lastDraw = null;
      this.width = 0;
      this.height = 0;
      this.dpr = 1;
      this.transform = { scale: 1, ox: 0, oy: 0 };
    }

    setReplay(replay) {
      this.replay = replay;
      const c = replay.config;
      this.geometry = {
        width: c.arena.width, height: c.arena.height, packRadius: c.arena.battery_radius,
        body: c.robot.body_radius, camera: point(c.robot.camera), face: point(c.robot.face),
        tail: point(c.robot.tail_led), ir: point(c.robot.ir_port), jaw: point(c.robot.jaw),
      };
      const v = c.vision;
      this.cameraPolygon = detectionPolygon(Math.max(v.battery_range, v.tail_led_range), v);
      this.facePolygon = detectionPolygon(v.face_range, v);
      this.infraredPolygon = wedge(c.infrared.range, c.infrared.half_angle_deg * DEG);
      this.robot = [];
      for (let r = 0; r < replay.robots; ++r) this.robot.push({});
      this.resize();
    }

    // Fits the arena into the canvas, keeping its aspect; call when the canvas's box changes.
    resize() {
      const box = this.canvas.getBoundingClientRect();
      this.dpr = window.devicePixelRatio || 1;
      this.width = Math.max(1, box.width);
      this.height = Math.max(1, box.height);
      this.canvas.width = Math.round(this.width * this.dpr);
      this.canvas.height = Math.round(this.height * this.dpr);
      if (!this.replay) return;
      const margin = 18;
      const g = this.geometry;
      const scale = Math.min((this.width - 2 * margin) / g.width, (this.height - 2 * margin) / g.height);
      const ox = (this.width - g.width * scale) / 2;
      const oy = (this.height + g.height * scale) / 2;
      this.transform = { scale, ox, oy };
    }

    // CSS pixels of a world point.
    toScreen(x, y) {
      const t = this.transform;
      return { x: t.ox + x * t.scale, y: t.oy - y * t.scale };
    }

    // Draws frame k; returns what was drawn (read by the tests).
    draw(k, toggles) {
      const ctx = this.ctx;
      const replay = this.replay;
      const g = this.geometry;
      const t = this.transform;
      const drawn = { frame: k, robots: [], packs: [], cones: { camera: 0, infrared: 0 }, sightLines: 0, flashes: 0 };
      ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      ctx.clearRect(0, 0, this.width, this.height);
      if (!replay) return drawn;
      for (let r = 0; r < replay.robots; ++r) replay.readRobot(k, r, this.robot[r]);

      // World space from here: metres, y up.
      ctx.setTransform(this.dpr * t.scale, 0, 0, -this.dpr * t.scale, this.dpr * t.ox, this.dpr * t.oy);
      const px = 1 / t.scale;  // one CSS pixel in metres
      ctx.save();
      ctx.beginPath();
      ctx.rect(0, 0, g.width, g.height);
      ctx.clip();  // cones and sight lines end at the walls
      ctx.fillStyle = COLOURS.floor;
      ctx.fillRect(0, 0, g.width, g.height);
      ctx.strokeStyle = COLOURS.grid;
      ctx.lineWidth = px;
      ctx.beginPath();
      for (let x = 0.25; x < g.width; x += 0.25) { ctx.moveTo(x, 0); ctx.lineTo(x, g.height); }
      for (let y = 0.25; y < g.height; y += 0.25) { ctx.moveTo(0, y); ctx.lineTo(g.width, y); }
      ctx.stroke();

      // Cones under everything else.
      for (let r = 0; r < replay.robots; ++r) {
        const x = this.robot[r];
        if (!(x.flags & FLAG.controlled)) continue;
        if (toggles.camera) {
          this.polygon(x, g.camera, this.cameraPolygon, COLOURS.camera, COLOURS.cameraEdge, px);
          this.polygon(x, g.camera, this.facePolygon, null, COLOURS.cameraEdge, px, [4 * px, 4 * px]);
          drawn.cones.camera += 1;
        }
        if (toggles.infrared) {
          this.polygon(x, g.ir, this.infraredPolygon, COLOURS.infrared, COLOURS.infraredEdge, px);
          drawn.cones.infrared += 1;
        }
      }

      // What each camera reports: a line from the camera to the (noisy) target position.
      if (toggles.sightings) {
        ctx.lineWidth = 1.5 * px;
        for (let r = 0; r < replay.robots; ++r) {
          const x = this.robot[r];
          const cam = this.local(x, g.camera);
          const sights = [[SIGHT.battery, x.batteryAngle, x.batteryDistance, COLOURS.battery],
            [SIGHT.tail, x.tailAngle, x.tailDistance, COLOURS.tail], [SIGHT.face, x.faceAngle, x.faceDistance, COLOURS.face]];
          for (const [bit, angle, distance, colour] of sights) {
            if (!(x.sightings & bit)) continue;
            const a = x.heading + angle;
            const ex = cam.x + distance * Math.cos(a);
            const ey = cam.y + distance * Math.sin(a);
            ctx.strokeStyle = colour;
            ctx.globalAlpha = 0.8;
            ctx.beginPath();
            ctx.moveTo(cam.x, cam.y);
            ctx.lineTo(ex, ey);
            ctx.stroke();
            ctx.beginPath();
            ctx.arc(ex, ey, 3 * px, 0, 2 * Math.PI);
            ctx.stroke();
            ctx.globalAlpha = 1;
            drawn.sightLines += 1;
          }
        }
      }

      // Battery packs.
      for (let b = 0; b < replay.batteries; ++b) {
        const bx = replay.packX(k, b);
        const by = replay.packY(k, b);
        ctx.fillStyle = COLOURS.pack;
        ctx.beginPath();
        ctx.arc(bx, by, g.packRadius, 0, 2 * Math.PI);
        ctx.fill();
        ctx.strokeStyle = COLOURS.packRim;
        ctx.lineWidth = 1.5 * px;
        ctx.stroke();
        const s = this.toScreen(bx, by);
        drawn.packs.push({ x: bx, y: by, px: s.x, py: s.y });
      }

      // Matings: a line between the partners.
      ctx.lineWidth = 3 * px;
      ctx.strokeStyle = COLOURS.mating;
      for (let r = 0; r < replay.robots; ++r) {
        const x = this.robot[r];
        if (x.partner > r) {
          const y = this.robot[x.partner];
          ctx.beginPath();
          ctx.moveTo(x.x, x.y);
          ctx.lineTo(y.x, y.y);
          ctx.stroke();
        }
      }

      // Robots.
      for (let r = 0; r < replay.robots; ++r) {
        const x = this.robot[r];
        const controlled = (x.flags & FLAG.controlled) !== 0;
        ctx.fillStyle = robotColour(r);
        ctx.beginPath();
        ctx.arc(x.x, x.y, g.body, 0, 2 * Math.PI);
        ctx.fill();
        ctx.lineWidth = 1.5 * px;
        ctx.strokeStyle = controlled ? '#202226' : '#9a9da3';
        ctx.setLineDash(controlled ? [] : [4 * px, 3 * px]);
        ctx.stroke();
        ctx.setLineDash([]);
        if (toggles.face) {
          ctx.strokeStyle = COLOURS.face;
          ctx.lineWidth = 4 * px;
          ctx.beginPath();
          ctx.arc(x.x, x.y, g.body - 2 * px, x.heading - 0.6, x.heading + 0.6);
          ctx.stroke();
        }
        if (toggles.heading) {
          const c = Math.cos(x.heading);
          const s = Math.sin(x.heading);
          ctx.strokeStyle = '#ffffff';
          ctx.lineWidth = 2.5 * px;
          ctx.beginPath();
          ctx.moveTo(x.x + 0.35 * g.body * c, x.y + 0.35 * g.body * s);
          ctx.lineTo(x.x + 0.85 * g.body * c, x.y + 0.85 * g.body * s);
          ctx.stroke();
        }
        if (x.flags & FLAG.magnet) {
          const jaw = this.local(x, g.jaw);
          ctx.fillStyle = '#2a2d33';
          ctx.beginPath();
          ctx.arc(jaw.x, jaw.y, 3 * px, 0, 2 * Math.PI);
          ctx.fill();
        }
        if (toggles.tailLed) {
          const led = this.local(x, g.tail);
          ctx.fillStyle = x.flags & FLAG.tailLed ? COLOURS.ledOn : COLOURS.ledOff;
          ctx.beginPath();
          ctx.arc(led.x, led.y, 4 * px, 0, 2 * Math.PI);
          ctx.fill();
          ctx.strokeStyle = '#202226';
          ctx.lineWidth = px;
          ctx.stroke();
        }
        const s = this.toScreen(x.x, x.y);
        drawn.robots.push({ x: x.x, y: x.y, heading: x.heading, px: s.x, py: s.y, controlled });
      }

      drawn.flashes = this.flashes(k, px);
      ctx.restore();

      // Screen space: the robots' numbers.
      ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
      ctx.font = '600 12px system-ui, sans-serif';
      ctx.textBaseline = 'bottom';
      for (let r = 0; r < replay.robots; ++r) {
        const d = drawn.robots[r];
        const off = g.body * t.scale * 0.75;
        ctx.fillStyle = '#22252a';
        ctx.fillText(String(r), d.px + off + 2, d.py - off - 1);
      }
      ctx.strokeStyle = COLOURS.wall;
      ctx.lineWidth = 3;
      ctx.strokeRect(t.ox - 1.5, t.oy - g.height * t.scale - 1.5, g.width * t.scale + 3, g.height * t.scale + 3);
      this.lastDraw = drawn;
      return drawn;
    }

    // A point given in robot x's frame, in world coordinates.
    local(x, p) {
      const c = Math.cos(x.heading);
      const s = Math.sin(x.heading);
      return { x: x.x + c * p.x - s * p.y, y: x.y + s * p.x + c * p.y };
    }

    // A polygon given in the frame of the point `origin` of robot x (axis along the heading).
    polygon(x, origin, pts, fill, stroke, px, dash) {
      const ctx = this.ctx;
      const o = this.local(x, origin);
      const c = Math.cos(x.heading);
      const s = Math.sin(x.heading);
      ctx.beginPath();
      for (let i = 0; i < pts.length; ++i) {
        const wx = o.x + c * pts[i].x - s * pts[i].y;
        const wy = o.y + s * pts[i].x + c * pts[i].y;
        if (i === 0) ctx.moveTo(wx, wy); else ctx.lineTo(wx, wy);
      }
      ctx.closePath();
      if (fill) {
        ctx.fillStyle = fill;
        ctx.fill();
      }
      ctx.strokeStyle = stroke;
      ctx.lineWidth = px;
      ctx.setLineDash(dash || []);
      ctx.stroke();
      ctx.setLineDash([]);
    }

    // Rings around the robots for the events of the last FLASH_FRAMES frames, fading; returns how many.
    flashes(k, px) {
      const ctx = this.ctx;
      const ev = this.replay.events;
      const g = this.geometry;
      const first = Math.max(0, k - FLASH_FRAMES + 1);
      let n = 0;
      for (let i = ev.start[first]; i < ev.start[k + 1]; ++i) {
        const age = (k - ev.frame[i]) / FLASH_FRAMES;
        const x = this.robot[ev.robot[i]];
        const kind = ev.kind[i];
        ctx.globalAlpha = 1 - age;
        ctx.lineWidth = (kind === 1 ? 1.5 : 3) * px;
        if (kind === 0) {  // capture
          ctx.strokeStyle = COLOURS.capture;
          ring(ctx, x.x, x.y, g.body * (1.25 + 0.9 * age));
        } else if (kind === 1) {  // invitation: a ripple ahead of the infrared port
          const ir = this.local(x, g.ir);
          ctx.strokeStyle = COLOURS.invitation;
          ctx.beginPath();
          ctx.arc(ir.x, ir.y, g.body * (0.4 + 1.2 * age), x.heading - 0.5, x.heading + 0.5);
          ctx.stroke();
        } else if (kind === 2) {  // mating
          ctx.strokeStyle = COLOURS.mating;
          ring(ctx, x.x, x.y, g.body * (1.4 + 1.2 * age));
        } else if (kind === 3) {  // reproductive mating
          ctx.strokeStyle = COLOURS.reproductive;
          ring(ctx, x.x, x.y, g.body * (1.8 + 1.4 * age));
        } else {  // death
          ctx.strokeStyle = COLOURS.death;
          const d = g.body * 0.8;
          ctx.beginPath();
          ctx.moveTo(x.x - d, x.y - d); ctx.lineTo(x.x + d, x.y + d);
          ctx.moveTo(x.x - d, x.y + d); ctx.lineTo(x.x + d, x.y - d);
          ctx.stroke();
          ring(ctx, x.x, x.y, g.body * (1.3 + age));
        }
        n += 1;
      }
      ctx.globalAlpha = 1;
      return n;
    }
  }

  function ring(ctx, x, y, r) {
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.stroke();
  }

  ns.render = { ArenaRenderer, robotColour, COLOURS, FLASH_FRAMES };
})(window.EmbevoViewer = window.EmbevoViewer || {});
