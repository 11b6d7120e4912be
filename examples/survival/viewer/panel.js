// The side panel: one card per robot with the controlling agent (index, generation, round, time-sharing), its
// energy as a bar, the module and action it ran, its genotype's alpha, gamma, lambda and tau, and the running
// module's shaping potential Phi over the module's states as a small heat map, with the robot's state s' marked.
// The potentials are the values the recorder evaluated with the simulator's own RbfPotential (Eq. 9-10): this
// page only colours them.
(function (ns) {
  'use strict';

  const { FLAG, SPECIAL, IDLE } = ns.replay;
  const CELL = 4;       // px per grid point
  const SPECIAL_W = 14; // px, the column of the three not-visible states
  const GAP = 5;
  // Grids in a lifetime's potentials, in the recorder's order.
  const GRID = { foraging: 0, face: 1, tail: 2 };
  const GRID_NAME = ['foraging', 'mating, face seen', 'mating, tail LED seen'];
  const SPECIAL_NAMES = ['last seen right', 'last seen left', 'not seen'];

  function fmt(v, digits) { return Number.isFinite(v) ? v.toFixed(digits) : '—'; }

  // Blue (negative) - white (0) - red (positive), t in [-1, 1].
  function diverging(t) {
    const a = Math.min(1, Math.abs(t));
    const [r, g, b] = t < 0 ? [33, 102, 172] : [178, 24, 43];
    return 'rgb(' + Math.round(255 + (r - 255) * a) + ',' + Math.round(255 + (g - 255) * a) + ',' +
      Math.round(255 + (b - 255) * a) + ')';
  }

  class Panel {
    constructor(element) {
      this.element = element;
      this.cards = [];
      this.heatmaps = new Map();
      this.robot = {};
    }

    setReplay(replay) {
      this.replay = replay;
      this.heatmaps.clear();
      this.element.textContent = '';
      this.cards = [];
      const c = replay.config;
      this.maxEnergy = c.evolution && c.evolution.max_energy > 0 ? c.evolution.max_energy : 500;
      this.actions = { foraging: [], mating: [] };
      for (let a = 0; c.task && c.task['foraging_action_' + a]; ++a) this.actions.foraging.push(c.task['foraging_action_' + a]);
      for (let a = 0; c.task && c.task['mating_action_' + a]; ++a) this.actions.mating.push(c.task['mating_action_' + a]);
      const e = c.encoder || {};
      const half = e.angle_half_range_deg || 75;
      this.axes = [e.battery_distance_max || 1.2, e.face_distance_max || 0.8, e.tail_led_distance_max || 1.2]
        .map((d) => 'x: angle ' + (-half) + '°…' + half + '°, y: distance 0 (bottom)…' + Math.round(d * 100) + ' cm');
      const A = replay.grid.angle_points;
      const D = replay.grid.distance_points;
      for (let r = 0; r < replay.robots; ++r) {
        const card = document.createElement('div');
        card.className = 'robot';
        card.innerHTML =
          '<h2><span class="swatch"></span><span class="name"></span><span class="who"></span></h2>' +
          '<div class="info"><div class="line module"></div><div class="energy"><div></div></div>' +
          '<div class="line energy-text"></div><div class="line genes"></div></div>' +
          '<div class="phi"><canvas></canvas><div class="phi-label"></div></div>';
        card.querySelector('.swatch').style.background = ns.render.robotColour(r);
        card.querySelector('.name').textContent = 'robot ' + r;
        const canvas = card.querySelector('canvas');
        const dpr = window.devicePixelRatio || 1;
        const w = A * CELL + GAP + SPECIAL_W;
        const h = D * CELL;
        canvas.width = Math.round(w * dpr);
        canvas.height = Math.round(h * dpr);
        canvas.style.width = w + 'px';
        canvas.style.height = h + 'px';
        this.element.appendChild(card);
        this.cards.push({
          card, canvas, ctx: canvas.getContext('2d'), dpr, grid: GRID.face,
          who: card.querySelector('.who'), module: card.querySelector('.module'),
          bar: card.querySelector('.energy > div'), energyBox: card.querySelector('.energy'),
          energy: card.querySelector('.energy-text'), genes: card.querySelector('.genes'),
          phi: card.querySelector('.phi-label'), text: {},
        });
      }
    }

    // Sets an element's text only when it changes (no layout work for what stays).
    set(card, key, element, text) {
      if (card.text[key] === text) return;
      card.text[key] = text;
      element.textContent = text;
    }

    update(k) {
      const replay = this.replay;
      if (!replay) return;
      const x = this.robot;
      for (let r = 0; r < replay.robots; ++r) {
        const card = this.cards[r];
        replay.readRobot(k, r, x);
        const controlled = (x.flags & FLAG.controlled) !== 0 && x.lifetime !== IDLE;
        card.card.classList.toggle('idle', !controlled);
        if (!controlled) {
          this.set(card, 'who', card.who, 'idle');
          this.set(card, 'module', card.module, 'no agent: the robot stands still');
          this.set(card, 'energy', card.energy, '');
          this.set(card, 'genes', card.genes, '');
          this.set(card, 'phi', card.phi, '');
          this.setBar(card, 0);
          this.drawHeatmap(card, -1, 0, null);
          continue;
        }
        const l = replay.lifetimes[x.lifetime];
        this.set(card, 'who', card.who, 'agent ' + l.agent + ' · gen ' + l.generation + ' · round ' + x.round +
          ' · time-sharing ' + x.timeSharing);
        const mating = (x.flags & FLAG.matingModule) !== 0;
        const wheels = (mating ? this.actions.mating : this.actions.foraging)[x.action];
        const speeds = wheels ? ' (' + wheels[0] + ', ' + wheels[1] + ')' : '';
        const extra = x.flags & FLAG.invitation ? ' · invites' : x.flags & FLAG.magnet ? ' · magnet' : '';
        this.set(card, 'module', card.module, (mating ? 'mating' : 'foraging') + ' · action ' + x.action + speeds + extra);
        this.set(card, 'energy', card.energy, 'energy ' + fmt(x.energy, 0) + ' / ' + this.maxEnergy +
          (x.flags & FLAG.death ? ' · died' : ''));
        this.setBar(card, Number.isFinite(x.energy) ? x.energy / this.maxEnergy : 0);
        this.set(card, 'genes', card.genes, 'α ' + fmt(l.alpha, 3) + '  γ ' + fmt(l.gamma, 3) + '  λ ' + fmt(l.lambda, 3) +
          '  τ ' + fmt(l.tau, 3));
        const special = (x.state & SPECIAL) !== 0;
        let grid = GRID.foraging;
        if (mating) {
          if (!special) card.grid = x.state === 0 ? GRID.face : GRID.tail;
          grid = card.grid;
        }
        const where = special ? { special: x.state & ~SPECIAL } : { x0: x.stateAngle, x1: x.stateDistance };
        this.set(card, 'phi', card.phi, 'Φ ' + GRID_NAME[grid] + ' = ' + fmt(x.phi, 3) +
          (special ? ' (' + SPECIAL_NAMES[where.special] + ')' : ''));
        if (card.text.title !== grid) {
          card.text.title = grid;
          card.canvas.title = 'Φ ' + GRID_NAME[grid] + '; ' + this.axes[grid] + '; right: the three not-visible states';
        }
        this.drawHeatmap(card, x.lifetime, grid, where);
      }
    }

    setBar(card, fraction) {
      const w = Math.round(Math.max(0, Math.min(1, fraction)) * 1000) / 10 + '%';
      if (card.text.bar !== w) {
        card.text.bar = w;
        card.bar.style.width = w;
        card.energyBox.classList.toggle('low', fraction < 0.2);
      }
    }

    // The heat map of lifetime i's grid (cached as an image), then the marker of the state.
    drawHeatmap(card, i, grid, where) {
      const ctx = card.ctx;
      ctx.setTransform(card.dpr, 0, 0, card.dpr, 0, 0);
      ctx.clearRect(0, 0, card.canvas.width, card.canvas.height);
      if (i < 0) return;
      ctx.drawImage(this.heatmap(i, grid), 0, 0, card.canvas.width / card.dpr, card.canvas.height / card.dpr);
      const A = this.replay.grid.angle_points;
      const D = this.replay.grid.distance_points;
      ctx.lineWidth = 1.5;
      if (where.special !== undefined) {
        ctx.strokeStyle = '#000';
        ctx.strokeRect(A * CELL + GAP + 0.75, where.special * (D * CELL / 3) + 0.75, SPECIAL_W - 1.5, D * CELL / 3 - 1.5);
      } else {
        // Angle left to right; distance 0 at the bottom: the normalized distance 1 - d/d_max grows downwards.
        const cx = where.x0 * (A - 1) * CELL + CELL / 2;
        const cy = where.x1 * (D - 1) * CELL + CELL / 2;
        ctx.strokeStyle = '#000';
        ctx.beginPath();
        ctx.arc(cx, cy, 4, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.strokeStyle = '#fff';
        ctx.beginPath();
        ctx.arc(cx, cy, 2.5, 0, 2 * Math.PI);
        ctx.stroke();
      }
    }

    heatmap(i, grid) {
      const key = i * 4 + grid;
      let image = this.heatmaps.get(key);
      if (image) return image;
      const A = this.replay.grid.angle_points;
      const D = this.replay.grid.distance_points;
      const p = this.replay.potentials(i);
      const base = grid * A * D;
      const specials = 3 * A * D + (grid === GRID.foraging ? 0 : 3);
      let m = 0;
      for (let k = 0; k < A * D; ++k) m = Math.max(m, Math.abs(p[base + k]));
      for (let k = 0; k < 3; ++k) m = Math.max(m, Math.abs(p[specials + k]));
      const dpr = window.devicePixelRatio || 1;
      image = document.createElement('canvas');
      image.width = Math.round((A * CELL + GAP + SPECIAL_W) * dpr);
      image.height = Math.round(D * CELL * dpr);
      const ctx = image.getContext('2d');
      ctx.scale(dpr, dpr);
      for (let j = 0; j < D; ++j) {
        for (let a = 0; a < A; ++a) {
          ctx.fillStyle = diverging(m > 0 ? p[base + j * A + a] / m : 0);
          ctx.fillRect(a * CELL, j * CELL, CELL, CELL);
        }
      }
      for (let k = 0; k < 3; ++k) {
        ctx.fillStyle = diverging(m > 0 ? p[specials + k] / m : 0);
        ctx.fillRect(A * CELL + GAP, k * (D * CELL / 3), SPECIAL_W, D * CELL / 3);
      }
      ctx.strokeStyle = '#c9c5ba';
      ctx.lineWidth = 1;
      ctx.strokeRect(0.5, 0.5, A * CELL - 1, D * CELL - 1);
      ctx.strokeRect(A * CELL + GAP + 0.5, 0.5, SPECIAL_W - 1, D * CELL - 1);
      this.heatmaps.set(key, image);
      return image;
    }
  }

  ns.panel = { Panel, diverging, GRID };
})(window.EmbevoViewer = window.EmbevoViewer || {});
