// vigil replay page (web/replay): animates a mission from the JSON that replay::html embeds in
// <script id="vigil-data"> (schema "vigil.replay/1", docs/replay.md). Nothing here touches the
// network. Every UAV position, heading, speed and turn rate is evaluated from the pieces' Bernstein
// control points (de Casteljau), exactly as the library does; the true target is interpolated
// linearly between its samples. The page reports what it shows in window.vigilReplay and in
// <pre id="state"> (for tests).
(function () {
  'use strict';

  const D = JSON.parse(document.getElementById('vigil-data').textContent);
  if (D.schema !== 'vigil.replay/1') throw new Error('vigil replay: unknown data schema ' + D.schema);

  const T = D.duration;
  const EPS = 1e-9;
  const COLOURS = ['#1f6fd1', '#d1342f', '#2b9a3e', '#8a4fd1', '#e07b00', '#0fa3b1', '#8c564b', '#d6479b'];
  const HIGHLIGHT = '#f2b200';
  const colour = (i) => COLOURS[i % COLOURS.length];
  const byId = (id) => document.getElementById(id);
  const finite = (v) => typeof v === 'number' && Number.isFinite(v);

  // ---- Bernstein pieces ------------------------------------------------------------------------

  /// Control points as two arrays, and those of the first two derivatives (Property A.2:
  /// p' has control points n (c_{k+1} − c_k) / (tf − t0)).
  function derivativePoints(xs, ys, span) {
    const n = xs.length - 1;
    const dx = [], dy = [];
    for (let k = 0; k < n; ++k) {
      dx.push((n * (xs[k + 1] - xs[k])) / span);
      dy.push((n * (ys[k + 1] - ys[k])) / span);
    }
    return [dx, dy];
  }

  const scratchX = new Float64Array(64), scratchY = new Float64Array(64);
  /// de Casteljau's algorithm at s ∈ [0, 1]: [x, y].
  function casteljau(xs, ys, s) {
    const n = xs.length;
    if (n === 0) return [0, 0];
    const bx = n <= 64 ? scratchX : new Float64Array(n), by = n <= 64 ? scratchY : new Float64Array(n);
    for (let k = 0; k < n; ++k) { bx[k] = xs[k]; by[k] = ys[k]; }
    const r = 1 - s;
    for (let j = n - 1; j > 0; --j)
      for (let k = 0; k < j; ++k) {
        bx[k] = r * bx[k] + s * bx[k + 1];
        by[k] = r * by[k] + s * by[k + 1];
      }
    return [bx[0], by[0]];
  }

  class Piece {
    constructor(raw, uav, index) {
      Object.assign(this, raw);
      this.uav = uav;
      this.index = index;
      this.xs = raw.cp.map((p) => p[0]);
      this.ys = raw.cp.map((p) => p[1]);
      const span = raw.tf - raw.t0;
      [this.dxs, this.dys] = derivativePoints(this.xs, this.ys, span);
      [this.ddxs, this.ddys] = derivativePoints(this.dxs, this.dys, span);
      this.flown = raw.flown_to > raw.flown_from;
      // Cut short by a replan (the mission's end does not replace a piece).
      this.replacedAt = raw.flown_to < raw.tf - EPS && raw.flown_to < T - EPS ? raw.flown_to : Infinity;
      this.pred = raw.prediction && raw.prediction.cp.length
        ? { t0: raw.prediction.t0, tf: raw.prediction.tf,
            xs: raw.prediction.cp.map((p) => p[0]), ys: raw.prediction.cp.map((p) => p[1]) }
        : null;
      // A polyline for drawing, at least 200 points per piece.
      this.step = Math.min(0.05, span / 200);
      const m = Math.ceil(span / this.step);
      this.line = new Float64Array(2 * (m + 1));
      for (let i = 0; i <= m; ++i) {
        const p = this.at(Math.min(raw.t0 + i * this.step, raw.tf));
        this.line[2 * i] = p[0];
        this.line[2 * i + 1] = p[1];
      }
    }
    s(t) { return (t - this.t0) / (this.tf - this.t0); }
    at(t) { return casteljau(this.xs, this.ys, this.s(t)); }
    /// Position, heading (rad, atan2 of the velocity), speed (m/s), turn rate (rad/s, Eq. 16).
    state(t) {
      const s = this.s(t);
      const [x, y] = casteljau(this.xs, this.ys, s);
      const [vx, vy] = casteljau(this.dxs, this.dys, s);
      const [ax, ay] = this.ddxs.length ? casteljau(this.ddxs, this.ddys, s) : [0, 0];
      const v2 = vx * vx + vy * vy;
      return {
        x, y,
        heading: Math.atan2(vy, vx),
        speed: Math.sqrt(v2),
        turn_rate: v2 > 0 ? (vx * ay - vy * ax) / v2 : 0,
      };
    }
    predictionAt(t) {
      const p = this.pred;
      if (!p) return null;
      const s = Math.min(1, Math.max(0, (t - p.t0) / (p.tf - p.t0)));
      return casteljau(p.xs, p.ys, s);
    }
  }

  const uavs = D.uavs.map((u, i) => ({ id: u.id, pieces: u.pieces.map((p, k) => new Piece(p, i, k)) }));
  const allPieces = uavs.flatMap((u) => u.pieces);

  /// The piece UAV u flies at t: the last one whose flown part contains t (at a hand-over the
  /// piece that starts there), as samples.csv does; null when it flies none.
  function flownAt(u, t) {
    let found = null;
    for (const p of u.pieces) if (p.flown && p.flown_from <= t && t <= p.flown_to) found = p;
    return found;
  }

  // ---- the true target ---------------------------------------------------------------------------

  const target = D.target.samples; // rows [t, x, y, heading]
  function targetAt(t) {
    let lo = 0, hi = target.length - 1;
    if (t <= target[0][0]) return { x: target[0][1], y: target[0][2], heading: target[0][3] };
    if (t >= target[hi][0]) return { x: target[hi][1], y: target[hi][2], heading: target[hi][3] };
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (target[mid][0] <= t) lo = mid; else hi = mid;
    }
    const a = target[lo], b = target[hi];
    const f = (t - a[0]) / (b[0] - a[0]);
    return { x: a[1] + f * (b[1] - a[1]), y: a[2] + f * (b[2] - a[2]), heading: a[3] + f * (b[3] - a[3]) };
  }

  const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));

  /// Everything the page shows at time t.
  function snapshot(t) {
    const tgt = targetAt(t);
    const list = uavs.map((u) => {
      const p = flownAt(u, t);
      if (!p) return null;
      const st = p.state(t);
      st.id = u.id;
      st.kind = p.kind;
      st.slot = p.slot;
      st.piece = p;
      st.target_distance = Math.hypot(tgt.x - st.x, tgt.y - st.y);
      st.los_error = Math.abs(wrap(Math.atan2(tgt.y - st.y, tgt.x - st.x) - st.heading));
      return st;
    });
    let separation = Infinity;
    for (let i = 0; i < list.length; ++i)
      for (let j = i + 1; j < list.length; ++j)
        if (list[i] && list[j]) separation = Math.min(separation, Math.hypot(list[i].x - list[j].x, list[i].y - list[j].y));
    const monitoring = list.find((s) => s && s.kind === 'monitoring') || null;
    return { t, target: tgt, uavs: list, separation, monitoring };
  }

  // ---- time histories (uPlot) ------------------------------------------------------------------

  function historyTimes() {
    const h = D.history_period, ts = [];
    const r = 1 / h, whole = Math.abs(r - Math.round(r)) < 1e-9 * r;
    for (let k = 0; ; ++k) {
      const t = whole ? k / Math.round(r) : k * h;
      if (t > T + 1e-9 * Math.max(1, T)) break;
      ts.push(Math.min(t, T));
    }
    if (ts[ts.length - 1] < T) ts.push(T);
    return ts;
  }

  const deg = 180 / Math.PI;
  const L = D.limits, M = D.monitoring, beta = D.camera_half_angle;
  const histories = (() => {
    const ts = historyTimes();
    const per = () => uavs.map(() => new Array(ts.length).fill(null));
    const speed = per(), turn = per(), dist = per(), los = per();
    const sep = new Array(ts.length).fill(null);
    ts.forEach((t, k) => {
      const snap = snapshot(t);
      snap.uavs.forEach((s, i) => {
        if (!s) return;
        speed[i][k] = s.speed;
        turn[i][k] = s.turn_rate;
        dist[i][k] = s.target_distance;
        if (s.kind === 'monitoring') los[i][k] = s.los_error * deg;
      });
      if (finite(snap.separation)) sep[k] = snap.separation;
    });
    const constant = (v) => new Array(ts.length).fill(v);
    return { ts, speed, turn, dist, los, sep, constant };
  })();

  const plots = [];
  function uavSeries(label) {
    return uavs.map((u, i) => ({ label: 'UAV ' + u.id, stroke: colour(i), width: 1.5, spanGaps: false,
      value: (self, v) => (v == null ? '–' : v.toFixed(label === 'deg' ? 2 : 3)) }));
  }
  /// A limit drawn as a dashed constant (named in the plot's title, left out of its legend).
  const limitSeries = (stroke) => ({ label: 'limit', stroke, width: 1, dash: [5, 4], points: { show: false }, limit: true });

  function makePlots() {
    const H = histories;
    const specs = [
      { title: 'speed (m/s); dashed: v_min = ' + L.speed_min + ', v_max = ' + L.speed_max,
        series: [...uavSeries(), limitSeries('#888'), limitSeries('#888')],
        data: [...H.speed, H.constant(L.speed_min), H.constant(L.speed_max)] },
      { title: 'turn rate (rad/s); dashed: ±ω_max = ' + L.turn_rate_max,
        series: [...uavSeries(), limitSeries('#888'), limitSeries('#888')],
        data: [...H.turn, H.constant(-L.turn_rate_max), H.constant(L.turn_rate_max)] },
      { title: 'distance to the true target (m); dashed: R_T = ' + M.no_fly_radius + ', R_O = ' + M.outer_radius,
        series: [...uavSeries(), limitSeries('#c92a2a'), limitSeries('#888')],
        data: [...H.dist, H.constant(M.no_fly_radius), H.constant(M.outer_radius)] },
      { title: 'minimum separation between UAVs (m); dashed: D_s = ' + L.separation_min,
        series: [{ label: 'min separation', stroke: '#333', width: 1.5, value: (s, v) => (v == null ? '–' : v.toFixed(2)) },
          limitSeries('#c92a2a')],
        data: [H.sep, H.constant(L.separation_min)] },
      { title: 'line-of-sight error of the monitoring UAV (deg); dashed: β = ' + +(beta * deg).toFixed(2),
        series: [...uavSeries('deg'), limitSeries('#c92a2a')],
        data: [...H.los, H.constant(beta * deg)] },
    ];
    const box = byId('plots');
    const heading = document.createElement('h2');
    heading.textContent = 'Time histories (sampled every ' + D.history_period + ' s; the orange line is the current time)';
    box.appendChild(heading);
    const width = Math.max(320, box.clientWidth - 22);
    for (const spec of specs) {
      const div = document.createElement('div');
      div.className = 'plot';
      const title = document.createElement('div');
      title.className = 'title';
      title.textContent = spec.title;
      div.appendChild(title);
      box.appendChild(div);
      const u = new uPlot({
        width, height: 130,
        scales: { x: { time: false, range: [0, T] } },
        axes: [{ size: 28 }, { size: 52, space: 22 }],
        cursor: { y: false, sync: { key: 'vigil' }, drag: { x: false, y: false }, points: { size: 6 } },
        legend: { live: true },
        series: [{ label: 't (s)', value: (s, v) => (v == null ? '–' : v.toFixed(2)) }, ...spec.series],
      }, [H.ts, ...spec.data], div);
      // The limits are named in the title; their legend entries would only repeat them.
      const rows = u.root.querySelectorAll('.u-legend .u-series');
      spec.series.forEach((se, k) => { if (se.limit && rows[k + 1]) rows[k + 1].style.display = 'none'; });
      const now = document.createElement('div');
      now.className = 'now-line';
      u.over.appendChild(now);
      u.over.addEventListener('mouseenter', () => { hovering = true; });
      u.over.addEventListener('mouseleave', () => { hovering = false; updatePlots(true); });
      u.over.addEventListener('click', () => {
        if (u.cursor.left != null && u.cursor.left >= 0) seek(u.posToVal(u.cursor.left, 'x'));
      });
      plots.push({ u, now });
    }
  }
  let hovering = false;

  function updatePlots(force) {
    for (const { u, now } of plots) {
      const left = u.valToPos(time, 'x');
      now.style.left = left + 'px';
      if (!hovering || force) u.setCursor({ left, top: 10 }, false);
    }
  }

  // ---- the map ---------------------------------------------------------------------------------

  const canvas = byId('map'), ctx = canvas.getContext('2d');
  const view = { cx: 0, cy: 0, scale: 1 }; // metres at the centre, pixels per metre
  let cssW = 1, cssH = 1;
  const sx = (x) => cssW / 2 + (x - view.cx) * view.scale;
  const sy = (y) => cssH / 2 - (y - view.cy) * view.scale;

  function resizeCanvas(c) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, c.clientWidth), h = Math.max(1, c.clientHeight);
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    c.getContext('2d').setTransform(dpr, 0, 0, dpr, 0, 0);
    return [w, h];
  }

  /// Fits the flown paths and the target's path (with its no-fly disc) into the canvas.
  function fit() {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const add = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (const p of allPieces) {
      if (!p.flown) continue;
      const i0 = Math.floor((p.flown_from - p.t0) / p.step), i1 = Math.ceil((p.flown_to - p.t0) / p.step);
      for (let i = Math.max(0, i0); i <= Math.min(p.line.length / 2 - 1, i1); ++i) add(p.line[2 * i], p.line[2 * i + 1]);
    }
    for (const r of target) add(r[1], r[2]);
    if (!finite(x0)) { x0 = -10; x1 = 10; y0 = -10; y1 = 10; }
    const pad = 0.2 * M.outer_radius;
    x0 -= pad; x1 += pad; y0 -= pad; y1 += pad;
    [cssW, cssH] = resizeCanvas(canvas);
    view.cx = (x0 + x1) / 2;
    view.cy = (y0 + y1) / 2;
    view.scale = Math.min(cssW / (x1 - x0), cssH / (y1 - y0));
  }

  /// Follow mode: the target at the centre, its outer circle filling most of the map.
  function followZoom() {
    [cssW, cssH] = resizeCanvas(canvas);
    view.scale = Math.min(cssW, cssH) / (2.6 * M.outer_radius);
  }

  function niceStep(minPixels) {
    const raw = minPixels / view.scale, p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  function drawGrid() {
    const step = niceStep(70);
    const xa = view.cx - cssW / 2 / view.scale, xb = view.cx + cssW / 2 / view.scale;
    const ya = view.cy - cssH / 2 / view.scale, yb = view.cy + cssH / 2 / view.scale;
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#e9ecf0';
    ctx.fillStyle = '#9aa1ab';
    ctx.font = '10px system-ui, sans-serif';
    ctx.beginPath();
    for (let x = Math.ceil(xa / step) * step; x <= xb; x += step) { ctx.moveTo(Math.round(sx(x)) + 0.5, 0); ctx.lineTo(Math.round(sx(x)) + 0.5, cssH); }
    for (let y = Math.ceil(ya / step) * step; y <= yb; y += step) { ctx.moveTo(0, Math.round(sy(y)) + 0.5); ctx.lineTo(cssW, Math.round(sy(y)) + 0.5); }
    ctx.stroke();
    ctx.textBaseline = 'top';
    for (let x = Math.ceil(xa / step) * step; x <= xb; x += step) ctx.fillText(+x.toFixed(6) + '', sx(x) + 2, 2);
    ctx.textBaseline = 'bottom';
    for (let y = Math.ceil(ya / step) * step; y <= yb; y += step) ctx.fillText(+y.toFixed(6) + '', 2, sy(y) - 1);
    // Scale bar.
    const bar = step * view.scale;
    ctx.strokeStyle = '#333';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(cssW - 12 - bar, cssH - 24); ctx.lineTo(cssW - 12, cssH - 24);
    ctx.stroke();
    ctx.fillStyle = '#333';
    ctx.textBaseline = 'bottom';
    ctx.fillText(step + ' m', cssW - 12 - bar, cssH - 27);
  }

  /// Traces the piece's curve on [a, b] (s) into the current path.
  function tracePiece(p, a, b) {
    a = Math.max(a, p.t0);
    b = Math.min(b, p.tf);
    if (!(b > a)) return false;
    const start = p.at(a), end = p.at(b);
    ctx.moveTo(sx(start[0]), sy(start[1]));
    const i0 = Math.floor((a - p.t0) / p.step) + 1, i1 = Math.ceil((b - p.t0) / p.step) - 1;
    for (let i = i0; i <= i1 && i < p.line.length / 2; ++i) ctx.lineTo(sx(p.line[2 * i]), sy(p.line[2 * i + 1]));
    ctx.lineTo(sx(end[0]), sy(end[1]));
    return true;
  }

  function strokePiece(p, a, b, style) {
    ctx.beginPath();
    if (!tracePiece(p, a, b)) return;
    ctx.globalAlpha = style.alpha;
    ctx.strokeStyle = style.colour;
    ctx.lineWidth = style.width;
    ctx.setLineDash(style.dash || []);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  const dashOf = (p) => (p.kind === 'monitoring' ? [7, 4] : p.kind === 'fallback' ? [9, 3, 2, 3] : []);

  function drawPieces(t) {
    const trail = trailLength();
    // Replan highlights under everything else.
    for (const p of allPieces) {
      if (!p.replan || p.planned_at > t + EPS) continue;
      const end = Math.min(p.tf, p.replacedAt <= t ? p.replacedAt : p.tf);
      strokePiece(p, Math.max(p.t0, t - trail), Math.min(t, end), { colour: HIGHLIGHT, alpha: 0.35, width: 6 });
      strokePiece(p, Math.max(p.t0, t), end, { colour: HIGHLIGHT, alpha: 0.15, width: 5 }); // ahead
    }
    for (const p of allPieces) {
      if (p.planned_at > t + EPS) continue; // not planned yet
      const c = colour(p.uav), dash = dashOf(p);
      if (p.replacedAt <= t) {
        // What a replan (or a piece never flown) left unflown: faint.
        strokePiece(p, Math.max(p.replacedAt, t - trail), p.tf, { colour: c, alpha: 0.22, width: 1, dash: [2, 3] });
      } else if (t < p.tf) {
        // The plan ahead of the UAV: lighter.
        strokePiece(p, Math.max(t, p.flown_from), p.tf, { colour: c, alpha: 0.45, width: 1.5, dash });
      }
      if (p.flown && t > p.flown_from)
        strokePiece(p, Math.max(p.flown_from, t - trail), Math.min(t, p.flown_to), { colour: c, alpha: 1, width: 2.2, dash });
    }
    // Where each replan happened, and a ring that fades over 4 s of mission time.
    for (const p of allPieces) {
      if (!p.replan || p.planned_at > t + EPS || p.planned_at < t - trail) continue;
      const [x, y] = p.at(p.planned_at);
      ctx.fillStyle = HIGHLIGHT;
      ctx.strokeStyle = '#6b4e00';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.arc(sx(x), sy(y), 4.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      const age = t - p.planned_at;
      if (age < 4) {
        ctx.globalAlpha = 1 - age / 4;
        ctx.strokeStyle = HIGHLIGHT;
        ctx.lineWidth = 3;
        ctx.beginPath();
        ctx.arc(sx(x), sy(y), 8 + 6 * age, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.font = 'bold 12px system-ui, sans-serif';
        ctx.fillStyle = '#8a6400';
        ctx.textBaseline = 'bottom';
        const text = 'replan UAV ' + uavs[p.uav].id, w = ctx.measureText(text).width;
        // Left of the replan point, away from where the UAV flies on.
        ctx.fillText(text, sx(x) - 12 - w, sy(y) - 6);
        takenLabels.push([sx(x) - 12 - w, sy(y) - 20, w, 14]);
        ctx.globalAlpha = 1;
      }
    }
  }

  function drawTarget(snap, t) {
    const g = snap.target, X = sx(g.x), Y = sy(g.y);
    // The true target's path so far.
    ctx.strokeStyle = '#555';
    ctx.lineWidth = 1;
    ctx.setLineDash([1, 2]);
    ctx.beginPath();
    ctx.moveTo(sx(target[0][1]), sy(target[0][2]));
    for (const r of target) { if (r[0] > t) break; ctx.lineTo(sx(r[1]), sy(r[2])); }
    ctx.lineTo(X, Y);
    ctx.stroke();
    ctx.setLineDash([]);
    // Outer circle R_O (dashed) and the no-fly disc R_T.
    ctx.strokeStyle = '#8a9099';
    ctx.lineWidth = 1;
    ctx.setLineDash([6, 5]);
    ctx.beginPath();
    ctx.arc(X, Y, M.outer_radius * view.scale, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = 'rgba(201, 42, 42, 0.16)';
    ctx.strokeStyle = 'rgba(201, 42, 42, 0.8)';
    ctx.beginPath();
    ctx.arc(X, Y, M.no_fly_radius * view.scale, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    // The target: a diamond with a heading tick.
    const r = 6;
    ctx.fillStyle = '#111';
    ctx.beginPath();
    ctx.moveTo(X + r, Y); ctx.lineTo(X, Y - r); ctx.lineTo(X - r, Y); ctx.lineTo(X, Y + r);
    ctx.closePath();
    ctx.fill();
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(X, Y);
    ctx.lineTo(X + 14 * Math.cos(g.heading), Y - 14 * Math.sin(g.heading));
    ctx.stroke();
    // E[p_T] the monitoring piece was planned against.
    if (snap.monitoring) {
      const e = snap.monitoring.piece.predictionAt(t);
      if (e) {
        ctx.strokeStyle = colour(snap.uavs.indexOf(snap.monitoring));
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.moveTo(sx(e[0]) - 5, sy(e[1])); ctx.lineTo(sx(e[0]) + 5, sy(e[1]));
        ctx.moveTo(sx(e[0]), sy(e[1]) - 5); ctx.lineTo(sx(e[0]), sy(e[1]) + 5);
        ctx.stroke();
      }
    }
  }

  function drawUavs(snap) {
    const reach = M.outer_radius * view.scale; // cone drawn out to R_O
    const labels = [];
    snap.uavs.forEach((s, i) => {
      if (!s) return;
      const X = sx(s.x), Y = sy(s.y), h = -s.heading; // screen y points down
      const c = colour(i), mon = s.kind === 'monitoring';
      // Camera cone, half-angle β about the heading.
      ctx.fillStyle = c;
      ctx.globalAlpha = mon ? 0.2 : 0.07;
      ctx.beginPath();
      ctx.moveTo(X, Y);
      ctx.arc(X, Y, reach, h - beta, h + beta);
      ctx.closePath();
      ctx.fill();
      ctx.globalAlpha = mon ? 0.9 : 0.35;
      ctx.strokeStyle = c;
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.globalAlpha = 1;
      // The UAV: an arrowhead along its heading.
      const a = 11, b = 6;
      const cos = Math.cos(h), sin = Math.sin(h);
      const pt = (u, v) => [X + u * cos - v * sin, Y + u * sin + v * cos];
      ctx.beginPath();
      ctx.moveTo(...pt(a, 0));
      ctx.lineTo(...pt(-a * 0.6, b));
      ctx.lineTo(...pt(-a * 0.3, 0));
      ctx.lineTo(...pt(-a * 0.6, -b));
      ctx.closePath();
      ctx.fillStyle = c;
      ctx.fill();
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 1.5;
      ctx.stroke();
      labels.push({ X, Y, c, text: 'UAV ' + s.id });
    });
    // Labels last, each at the first spot around its marker that no earlier label covers.
    ctx.font = '600 11px system-ui, sans-serif';
    ctx.textBaseline = 'middle';
    const taken = takenLabels;
    for (const l of labels) {
      const w = ctx.measureText(l.text).width, h = 12;
      const spots = [[10, 12], [10, -12], [-10 - w, 12], [-10 - w, -12], [10, 26], [-10 - w, 26], [10, -26], [-10 - w, -26]];
      let [dx, dy] = spots[0];
      for (const [sx_, sy_] of spots) {
        const box = [l.X + sx_, l.Y + sy_ - h / 2, w, h];
        if (!taken.some((b) => box[0] < b[0] + b[2] && b[0] < box[0] + box[2] && box[1] < b[1] + b[3] && b[1] < box[1] + box[3])) {
          [dx, dy] = [sx_, sy_];
          break;
        }
      }
      taken.push([l.X + dx, l.Y + dy - h / 2, w, h]);
      ctx.lineWidth = 3;
      ctx.strokeStyle = 'rgba(255, 255, 255, 0.85)';
      ctx.strokeText(l.text, l.X + dx, l.Y + dy);
      ctx.fillStyle = l.c;
      ctx.fillText(l.text, l.X + dx, l.Y + dy);
    }
  }

  let takenLabels = []; // boxes [x, y, w, h] of the labels drawn in this frame
  function drawMap(snap) {
    takenLabels = [];
    [cssW, cssH] = resizeCanvas(canvas);
    if (followInput.checked) { view.cx = snap.target.x; view.cy = snap.target.y; }
    ctx.clearRect(0, 0, cssW, cssH);
    drawGrid();
    drawTarget(snap, snap.t);
    drawPieces(snap.t);
    drawUavs(snap);
  }

  // Pan (drag) and zoom (wheel, about the pointer).
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, cx: view.cx, cy: view.cy };
    canvas.setPointerCapture(e.pointerId);
    canvas.classList.add('dragging');
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag || Math.abs(e.clientX - drag.x) + Math.abs(e.clientY - drag.y) < 3) return;
    followInput.checked = false; // panning leaves the follow mode
    view.cx = drag.cx - (e.clientX - drag.x) / view.scale;
    view.cy = drag.cy + (e.clientY - drag.y) / view.scale;
    render();
  });
  const endDrag = () => { drag = null; canvas.classList.remove('dragging'); };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const r = canvas.getBoundingClientRect();
    const px = e.clientX - r.left, py = e.clientY - r.top;
    const wx = view.cx + (px - cssW / 2) / view.scale, wy = view.cy - (py - cssH / 2) / view.scale;
    view.scale *= Math.exp(-e.deltaY * 0.0015);
    view.cx = wx - (px - cssW / 2) / view.scale;
    view.cy = wy + (py - cssH / 2) / view.scale;
    render();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => { followInput.checked = false; fit(); render(); });

  // ---- timeline: what each UAV flies, replans, the current time --------------------------------

  const timeline = byId('timeline'), tctx = timeline.getContext('2d');
  const TL_PAD = 8;
  function drawTimeline() {
    const [w, h] = resizeCanvas(timeline);
    tctx.clearRect(0, 0, w, h);
    const tx = (t) => TL_PAD + (t / T) * (w - 2 * TL_PAD);
    const rowH = Math.max(4, Math.floor((h - 14) / Math.max(1, uavs.length)) - 2);
    uavs.forEach((u, i) => {
      const y = 2 + i * (rowH + 2);
      tctx.fillStyle = '#eef0f3';
      tctx.fillRect(tx(0), y, tx(T) - tx(0), rowH);
      for (const p of u.pieces) {
        if (!p.flown) continue;
        tctx.fillStyle = colour(i);
        tctx.globalAlpha = p.kind === 'monitoring' ? 1 : p.kind === 'fallback' ? 0.6 : 0.25;
        tctx.fillRect(tx(p.flown_from), y, Math.max(1, tx(p.flown_to) - tx(p.flown_from)), rowH);
        tctx.globalAlpha = 1;
      }
      for (const p of u.pieces) {
        if (!p.replan) continue;
        const x = tx(p.planned_at);
        tctx.fillStyle = HIGHLIGHT;
        tctx.strokeStyle = '#6b4e00';
        tctx.beginPath();
        tctx.moveTo(x, y + rowH); tctx.lineTo(x - 4, y - 1); tctx.lineTo(x + 4, y - 1);
        tctx.closePath();
        tctx.fill();
        tctx.stroke();
      }
    });
    // Axis ticks every 10 s (or a nicer step for long missions).
    const step = [1, 2, 5, 10, 20, 30, 60, 120, 300, 600, 1800, 3600].find((s) => (s / T) * w >= 40) || T;
    tctx.fillStyle = '#8a9099';
    tctx.font = '9px system-ui, sans-serif';
    tctx.textBaseline = 'bottom';
    for (let t = 0; t <= T + EPS; t += step) {
      const label = String(+t.toFixed(3)), lw = tctx.measureText(label).width;
      tctx.fillText(label, Math.min(w - lw, Math.max(0, tx(t) - lw / 2)), h);
    }
    // The current time.
    tctx.strokeStyle = '#111';
    tctx.lineWidth = 2;
    tctx.beginPath();
    tctx.moveTo(tx(time), 0);
    tctx.lineTo(tx(time), h - 10);
    tctx.stroke();
  }
  function timelineSeek(e) {
    const r = timeline.getBoundingClientRect();
    seek(((e.clientX - r.left - TL_PAD) / (r.width - 2 * TL_PAD)) * T);
  }
  let timelineDrag = false;
  timeline.addEventListener('pointerdown', (e) => { timelineDrag = true; timeline.setPointerCapture(e.pointerId); timelineSeek(e); });
  timeline.addEventListener('pointermove', (e) => { if (timelineDrag) timelineSeek(e); });
  timeline.addEventListener('pointerup', () => { timelineDrag = false; });

  // ---- status table, legend, events ------------------------------------------------------------

  const fmt = (v, d) => (v == null || !finite(v) ? '–' : v.toFixed(d));
  function drawStatus(snap) {
    const rows = ['<tr><th>UAV</th><th>flies</th><th>x (m)</th><th>y (m)</th><th>heading (deg)</th>' +
      '<th>speed (m/s)</th><th>turn (rad/s)</th><th>to target (m)</th></tr>'];
    snap.uavs.forEach((s, i) => {
      const name = '<span class="swatch" style="background:' + colour(i) + '"></span>' + uavs[i].id;
      if (!s) { rows.push('<tr><td>' + name + '</td><td>–</td><td colspan="6"></td></tr>'); return; }
      const what = s.kind + (s.slot >= 0 ? ' (slot ' + s.slot + ')' : '');
      rows.push('<tr><td>' + name + '</td><td>' + what + '</td><td>' + fmt(s.x, 2) + '</td><td>' + fmt(s.y, 2) +
        '</td><td>' + fmt(s.heading * deg, 1) + '</td><td>' + fmt(s.speed, 2) + '</td><td>' + fmt(s.turn_rate, 3) +
        '</td><td>' + fmt(s.target_distance, 2) + '</td></tr>');
    });
    const g = snap.target;
    let view_ = '–';
    if (snap.monitoring) {
      const inView = snap.monitoring.los_error <= beta;
      view_ = 'UAV ' + snap.monitoring.id + ', line-of-sight error ' + fmt(snap.monitoring.los_error * deg, 2) +
        ' deg (' + (inView ? 'in view' : 'OUT of view') + ')';
    }
    rows.push('<tr><td>target</td><td>true</td><td>' + fmt(g.x, 2) + '</td><td>' + fmt(g.y, 2) + '</td><td>' +
      fmt(g.heading * deg, 1) + '</td><td colspan="3" style="text-align:left">monitoring: ' + view_ + '</td></tr>');
    byId('status').innerHTML = rows.join('');
  }

  function buildLegend() {
    const line = (dash, alpha, width, c) => '<svg width="26" height="8"><line x1="1" y1="4" x2="25" y2="4" stroke="' + (c || '#333') +
      '" stroke-opacity="' + alpha + '" stroke-width="' + width + '" stroke-dasharray="' + dash + '"/></svg>';
    const parts = uavs.map((u, i) => '<span><span class="swatch" style="background:' + colour(i) + '"></span>UAV ' + u.id + '</span>');
    parts.push('<span>' + line('', 1, 2.2) + 'flown flight</span>');
    parts.push('<span>' + line('7,4', 1, 2.2) + 'flown monitoring</span>');
    parts.push('<span>' + line('', 0.45, 1.5) + 'planned ahead</span>');
    parts.push('<span>' + line('2,3', 0.3, 1) + 'replaced (not flown)</span>');
    parts.push('<span>' + line('', 0.5, 6, HIGHLIGHT) + 'replan</span>');
    parts.push('<span><svg width="14" height="10"><circle cx="7" cy="5" r="4.5" fill="rgba(201,42,42,0.2)" stroke="#c92a2a"/></svg>' +
      'no-fly R<sub>T</sub> = ' + M.no_fly_radius + ' m; dashed: R<sub>O</sub> = ' + M.outer_radius + ' m</span>');
    parts.push('<span>cone: camera, β = ' + fmt(beta * deg, 1) + ' deg</span>');
    parts.push('<span>+ : E[p<sub>T</sub>] planned against</span>');
    byId('legend').innerHTML = parts.join('');
  }

  function buildEvents() {
    const box = byId('events');
    const events = allPieces.filter((p) => p.replan || p.kind === 'fallback' || !p.certified)
      .sort((a, b) => a.planned_at - b.planned_at || a.uav - b.uav);
    const h = document.createElement('h2');
    h.textContent = events.length ? 'Replans and fallbacks (click to go there)' : 'No replans, no fallbacks';
    box.appendChild(h);
    for (const p of events) {
      const b = document.createElement('button');
      b.type = 'button';
      const what = [];
      if (p.replan) what.push('replanned its ' + p.intended + (p.slot >= 0 ? ' (slot ' + p.slot + ')' : ''));
      if (p.kind === 'fallback') what.push('flies a fallback (' + p.status + ')');
      if (!p.certified) { what.push('NOT certified'); b.className = 'bad'; }
      b.textContent = 't = ' + p.planned_at.toFixed(2) + ' s — UAV ' + uavs[p.uav].id + ' ' + what.join(', ');
      b.addEventListener('click', () => seek(p.planned_at));
      box.appendChild(b);
    }
  }

  function buildHeader() {
    byId('title').textContent = D.title;
    const m = D.metrics;
    const pct = (v) => (finite(v) ? (100 * v).toFixed(1) + ' %' : '–');
    byId('summary').innerHTML = [
      uavs.length + ' UAVs, ' + T + ' s, seed ' + D.seed,
      'coverage <b>' + pct(m.coverage) + '</b>',
      'view <b>' + pct(m.view_fraction) + '</b>',
      'certified min separation <b>' + fmt(m.min_separation, 2) + ' m</b>',
      'plans / replans / fallbacks <b>' + m.plans + ' / ' + m.replans + ' / ' + m.fallbacks + '</b>',
      'all flown pieces certified <b>' + (m.all_certified ? 'yes' : 'NO') + '</b>',
    ].join(' · ');
  }

  // ---- time, playback, controls ----------------------------------------------------------------

  let time = 0, playing = false, speed = 5, frames = 0, lastWall = null;
  const slider = byId('slider'), timeInput = byId('time-input'), playButton = byId('play');
  const speedSelect = byId('speed'), trailSelect = byId('trail'), followInput = byId('follow');
  slider.max = String(T);
  timeInput.max = String(T);
  function trailLength() { return trailSelect.value === 'all' ? Infinity : Number(trailSelect.value); }

  function clampTime(t) { return Math.min(T, Math.max(0, finite(t) ? t : 0)); }
  function seek(t) { time = clampTime(t); render(); }
  function setPlaying(on) {
    if (on && time >= T) time = 0;
    playing = on;
    lastWall = null;
    playButton.innerHTML = on ? '&#10073;&#10073;' : '&#9654;';
    playButton.classList.toggle('playing', on);
    if (on) requestAnimationFrame(tick);
    render();
  }
  function tick(now) {
    if (!playing) return;
    if (lastWall != null) time = Math.min(T, time + ((now - lastWall) / 1000) * speed);
    lastWall = now;
    if (time >= T) { setPlaying(false); return; }
    render();
    requestAnimationFrame(tick);
  }

  slider.addEventListener('input', () => seek(Number(slider.value)));
  const fromInput = () => { if (timeInput.value !== '') seek(Number(timeInput.value)); };
  timeInput.addEventListener('change', fromInput);
  timeInput.addEventListener('keydown', (e) => { if (e.key === 'Enter') fromInput(); });
  playButton.addEventListener('click', () => setPlaying(!playing));
  speedSelect.addEventListener('change', () => { speed = Number(speedSelect.value); render(); });
  trailSelect.addEventListener('change', () => render());
  byId('fit').addEventListener('click', () => { followInput.checked = false; fit(); render(); });
  followInput.addEventListener('change', () => { if (followInput.checked) followZoom(); else fit(); render(); });
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === 'ArrowRight') seek(time + (e.shiftKey ? 10 : 1));
    else if (e.key === 'ArrowLeft') seek(time - (e.shiftKey ? 10 : 1));
  });
  window.addEventListener('resize', () => {
    const w = Math.max(320, byId('plots').clientWidth - 22);
    for (const { u } of plots) u.setSize({ width: w, height: 130 });
    render();
  });

  // ---- render and report -----------------------------------------------------------------------

  const statePre = byId('state');
  const round = (v, d) => (v == null || !finite(v) ? null : Number(v.toFixed(d)));
  function report(snap) {
    const state = {
      ready: true,
      time,
      playing,
      speed,
      frames,
      uavs: snap.uavs.map((s, i) => (s ? { id: uavs[i].id, x: s.x, y: s.y, heading: s.heading, speed: s.speed,
        turn_rate: s.turn_rate, kind: s.kind } : null)),
      target: { x: snap.target.x, y: snap.target.y, heading: snap.target.heading },
      monitoring: snap.monitoring ? snap.monitoring.id : null,
      separation: finite(snap.separation) ? snap.separation : null,
      planned: allPieces.filter((p) => p.planned_at <= time + EPS).length,
    };
    Object.assign(window.vigilReplay, state);
    statePre.textContent = JSON.stringify(state, (k, v) => (typeof v === 'number' ? round(v, 9) : v));
  }

  function render() {
    ++frames;
    const snap = snapshot(time);
    slider.value = String(time);
    if (document.activeElement !== timeInput) timeInput.value = time.toFixed(2);
    byId('time').textContent = 't = ' + time.toFixed(2) + ' s';
    drawMap(snap);
    drawTimeline();
    drawStatus(snap);
    updatePlots(false);
    report(snap);
  }

  window.vigilReplay = { ready: false, seek, play: () => setPlaying(true), pause: () => setPlaying(false) };

  // URL parameters: ?t=50&play=0&speed=10&trail=30&follow=1
  const params = new URLSearchParams(window.location.search);
  if (params.has('speed') && finite(Number(params.get('speed'))) && Number(params.get('speed')) > 0) {
    speed = Number(params.get('speed'));
    if (![...speedSelect.options].some((o) => Number(o.value) === speed)) {
      const o = document.createElement('option');
      o.value = String(speed);
      o.textContent = speed + '×';
      speedSelect.appendChild(o);
    }
  }
  speedSelect.value = String(speed);
  if (params.has('trail')) trailSelect.value = params.get('trail');
  if (!trailSelect.value) trailSelect.value = 'all';
  if (params.has('t')) time = clampTime(Number(params.get('t')));

  buildHeader();
  buildLegend();
  buildEvents();
  fit();
  if (params.get('follow') === '1') { followInput.checked = true; followZoom(); }
  makePlots();
  render();
  setPlaying(params.get('play') !== '0' && params.get('play') !== 'false');
})();
