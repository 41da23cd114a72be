// kosmodyn report page: reads the JSON that `kosmodyn report` embedded, draws the time histories
// with uPlot, renders summary.json as tables, and plays the formation back on a 2-D canvas.
//
// The playback uses a plain canvas with an orthographic projection rather than a WebGL library:
// the scene is a handful of points and lines, and WebGL is often unavailable (remote desktops,
// virtual machines, headless browsers), where a report must still open.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('kosmodyn-data').textContent);
  const state = { ready: false, errors: [], plots: [], playback: null, time: null };
  window.kosmodynReport = state;

  const { el, PALETTE, tickLabels, renderSummary: renderSummaryInto } = window.kosmodynCommon;

  function fmtTime(t) { return (Math.abs(t) >= 1e4 ? t.toFixed(0) : t.toPrecision(6).replace(/\.?0+$/, '')) + ' s'; }

  // ---- header ------------------------------------------------------------------------------
  function renderHeader() {
    document.getElementById('title').textContent = data.title;
    const inp = data.inputs;
    document.getElementById('inputs').textContent =
      `${inp.timeseries}: ${inp.rows} rows × ${inp.columns} columns, t = ${inp.t_start} … ${inp.t_end} s` +
      (inp.summary ? `; ${inp.summary}` : '; no summary.json');
    const notes = document.getElementById('notes');
    for (const n of data.notes) notes.append(el('li', { text: n }));
    document.getElementById('footer').textContent =
      `Written by kosmodyn ${data.kosmodyn_version}` + (data.uplot_version ? ` with uPlot ${data.uplot_version}` : '') + '.';
  }

  // ---- time histories -------------------------------------------------------------------------
  const cursorSync = uPlot.sync('kosmodyn');
  const sharedX = { min: null, max: null };

  function eventLinesPlugin(events) {
    return {
      hooks: {
        draw: [(u) => {
          const ctx = u.ctx;
          const { top, height } = u.bbox;
          ctx.save();
          ctx.lineWidth = 1 * devicePixelRatio;
          ctx.setLineDash([4 * devicePixelRatio, 4 * devicePixelRatio]);
          ctx.strokeStyle = 'rgba(90, 100, 120, 0.55)';
          for (const te of events) {
            const x = Math.round(u.valToPos(te, 'x', true)) + 0.5;
            if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
            ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
          }
          if (state.time !== null) {
            const x = Math.round(u.valToPos(state.time, 'x', true)) + 0.5;
            ctx.setLineDash([]);
            ctx.strokeStyle = '#e67e22';
            ctx.lineWidth = 2 * devicePixelRatio;
            ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
          }
          ctx.restore();
        }],
      },
    };
  }

  function plotWidth(box) { return Math.max(320, box.clientWidth - 20); }

  function renderPlot(group, index) {
    const box = el('div', { class: 'plot', id: 'plot-' + index });
    box.append(el('h3', { text: group.title }));
    if (group.rows_shown < group.rows_total)
      box.append(el('p', { class: 'muted note', text: `${group.rows_shown} of ${group.rows_total} rows drawn (per-bucket minima and maxima and every event row kept)` }));
    document.getElementById('plots').append(box);

    const units = [];
    for (const s of group.series) if (!units.includes(s.unit)) units.push(s.unit);
    const scales = { x: { time: false } };
    for (const u of units) scales['u:' + u] = { auto: true };
    const axes = [{ label: 't [s]', labelSize: 20, size: 40 }];
    units.forEach((u, i) => {
      axes.push({
        scale: 'u:' + u, label: u ? `[${u}]` : '[-]', labelSize: 20, size: 64,
        values: (_u, splits) => tickLabels(splits),
        side: i % 2 === 0 ? 3 : 1, grid: { show: i === 0 },
      });
    });
    // Legend: the values under the cursor; with the cursor away, those at the playback time
    // (redrawPlots) or, before any, of the last row.
    const legendValue = (u, v, si, idx) => {
      if (idx == null) { const col = u.data[si]; v = col[col.length - 1]; }
      return v == null ? '—' : String(v);
    };
    const series = [{ label: 't [s]', value: legendValue }];
    group.series.forEach((s, i) => {
      series.push({
        label: s.unit ? `${s.name} [${s.unit}]` : s.name, scale: 'u:' + s.unit,
        stroke: PALETTE[i % PALETTE.length], width: 1.5, spanGaps: false,
        value: legendValue,
      });
    });
    const opts = {
      width: plotWidth(box), height: 260, scales, axes, series,
      cursor: { sync: { key: cursorSync.key }, drag: { x: true, y: false } },
      legend: { live: true },
      plugins: [eventLinesPlugin(group.events)],
      hooks: { setScale: [(u, key) => { if (key === 'x') syncZoom(u); }] },
    };
    const columns = [group.t, ...group.series.map((s) => s.values)];
    const plot = new uPlot(opts, columns, box);
    state.plots.push({ title: group.title, series: group.series.map((s) => s.name), uplot: plot, box });
  }

  // Zooming one plot zooms all of them in time.
  let syncing = false;
  function syncZoom(src) {
    if (syncing) return;
    syncing = true;
    const { min, max } = src.scales.x;
    sharedX.min = min; sharedX.max = max;
    for (const p of state.plots) if (p.uplot !== src) p.uplot.setScale('x', { min, max });
    syncing = false;
  }

  function renderPlots() {
    data.groups.forEach(renderPlot);
    if (!data.groups.length) document.getElementById('plots').append(el('p', { class: 'muted', text: 'The time series holds no signal besides time.' }));
    let pending = null;
    window.addEventListener('resize', () => {
      clearTimeout(pending);
      pending = setTimeout(() => { for (const p of state.plots) p.uplot.setSize({ width: plotWidth(p.box), height: 260 }); }, 100);
    });
  }
  // Redraws the playback-time line; with the cursor away from a plot its legend shows the
  // values at the playback time (the last plotted row at or before it).
  function redrawPlots() {
    for (const p of state.plots) {
      const u = p.uplot;
      u.redraw(false, false);
      if (state.time === null || (u.cursor.left != null && u.cursor.left >= 0)) continue;
      const t = u.data[0];
      let lo = 0, hi = t.length - 1;
      while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (t[mid] <= state.time) lo = mid; else hi = mid - 1; }
      u.setLegend({ idx: lo });
    }
  }

  // ---- playback -------------------------------------------------------------------------------
  function niceStep(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x)));
    const m = x / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  function fmtLength(m) { return m >= 1000 ? `${m / 1000} km` : m >= 1 ? `${m} m` : `${m * 100} cm`; }

  function renderPlayback() {
    const pb = data.playback;
    if (!pb) return;
    const section = document.getElementById('playback-section');
    section.hidden = false;
    const canvas = document.getElementById('scene');
    const slider = document.getElementById('slider');
    const clock = document.getElementById('clock');
    const playBtn = document.getElementById('play');
    const speedSel = document.getElementById('speed');
    const viewSel = document.getElementById('view');
    const trails = document.getElementById('trails');
    const nFrames = pb.t.length;
    slider.max = String(nFrames - 1);

    const views = pb.planar ? [['xy', 'x–y plane']] :
      [['3d', '3-D (drag to turn)'], ['xy', 'x–y plane'], ['xz', 'x–z plane'], ['yz', 'y–z plane']];
    for (const [v, label] of views) viewSel.append(el('option', { value: v, text: label }));
    if (views.length === 1) document.getElementById('view-label').hidden = true;

    const duration = pb.t[nFrames - 1] - pb.t[0];
    // Offer playback rates around the one that plays the whole run in about 20 s.
    const base = duration > 0 ? niceStep(duration / 20) : 1;
    const speeds = [base / 10, base / 2, base, base * 2, base * 10];
    for (const s of speeds) speedSel.append(el('option', { value: String(s), text: `×${s}` }));
    speedSel.value = String(base);

    let maxR = 0;
    for (const b of pb.bodies) for (let f = 0; f < nFrames; f++) {
      const r = Math.hypot(b.x[f], b.y[f], b.z[f]);
      if (r > maxR) maxR = r;
    }
    if (!(maxR > 0)) maxR = Math.max(1, pb.hub_radius);

    const cam = { az: -0.6, el: 0.45 };
    const TRAIL = Math.max(20, Math.round(nFrames / 8));
    let frame = 0;
    let playing = false;
    let lastTs = null;
    let playTime = pb.t[0];

    // Orthographic projection to screen (right, up) in metres.
    function project(x, y, z) {
      switch (viewSel.value) {
        case 'xz': return [x, z];
        case 'yz': return [y, z];
        case '3d': {
          const ca = Math.cos(cam.az), sa = Math.sin(cam.az), ce = Math.cos(cam.el), se = Math.sin(cam.el);
          const xr = ca * x - sa * y, yr = sa * x + ca * y;
          return [xr, ce * z - se * yr];
        }
        default: return [x, y];
      }
    }
    function draw() {
      const dpr = window.devicePixelRatio || 1;
      const W = canvas.clientWidth, H = canvas.clientHeight;
      if (canvas.width !== Math.round(W * dpr) || canvas.height !== Math.round(H * dpr)) {
        canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
      }
      const ctx = canvas.getContext('2d');
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, W, H);
      const s = 0.44 * Math.min(W, H) / maxR;
      const cx = W / 2, cy = H / 2;
      const toScreen = (x, y, z) => { const [u, v] = project(x, y, z); return [cx + s * u, cy - s * v]; };

      // Axes through the origin and a scale bar.
      ctx.lineWidth = 1;
      ctx.strokeStyle = '#d5dbe5';
      ctx.fillStyle = '#8a94a6';
      ctx.font = '12px system-ui, "DejaVu Sans", sans-serif';
      const axisNames = viewSel.value === '3d' ? [['x', 1, 0, 0], ['y', 0, 1, 0], ['z', 0, 0, 1]]
        : viewSel.value === 'xz' ? [['x', 1, 0, 0], ['z', 0, 0, 1]]
          : viewSel.value === 'yz' ? [['y', 0, 1, 0], ['z', 0, 0, 1]] : [['x', 1, 0, 0], ['y', 0, 1, 0]];
      for (const [name, ax, ay, az] of axisNames) {
        const [x0, y0] = toScreen(-maxR * ax, -maxR * ay, -maxR * az);
        const [x1, y1] = toScreen(maxR * ax, maxR * ay, maxR * az);
        ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
        ctx.fillText(name, x1 + 4, y1 - 4);
      }
      const bar = niceStep(maxR / 3);
      ctx.strokeStyle = '#5c6677'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(16, H - 18); ctx.lineTo(16 + bar * s, H - 18); ctx.stroke();
      ctx.fillStyle = '#5c6677';
      ctx.fillText(fmtLength(bar), 16, H - 24);

      // Trails of the bodies other than the hub.
      // Trails of the bodies other than the hub: the path back over 1.5 times the body's distance
      // from the origin (a quarter turn of a spinning formation), at most TRAIL frames, fading.
      if (trails.checked) {
        pb.bodies.forEach((b, i) => {
          if (i === pb.hub) return;
          const reach = 1.5 * Math.max(Math.hypot(b.x[frame], b.y[frame], b.z[frame]), 0.05 * maxR);
          ctx.strokeStyle = PALETTE[i % PALETTE.length];
          ctx.lineWidth = 1.4;
          let along = 0;
          for (let f = frame; f > 0 && f > frame - TRAIL && along < reach; f--) {
            const step = Math.hypot(b.x[f] - b.x[f - 1], b.y[f] - b.y[f - 1], b.z[f] - b.z[f - 1]);
            const [x0, y0] = toScreen(b.x[f], b.y[f], b.z[f]);
            const [x1, y1] = toScreen(b.x[f - 1], b.y[f - 1], b.z[f - 1]);
            ctx.globalAlpha = 0.7 * (1 - along / reach);
            ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
            along += step;
          }
          ctx.globalAlpha = 1;
        });
      }
      // Tethers.
      ctx.strokeStyle = '#39424f';
      ctx.lineWidth = 1.5;
      for (const t of pb.tethers) {
        const from = t.ax ? [t.ax[frame], t.ay[frame], t.az[frame]]
          : [pb.bodies[t.from].x[frame], pb.bodies[t.from].y[frame], pb.bodies[t.from].z[frame]];
        const to = pb.bodies[t.to];
        const [x0, y0] = toScreen(...from);
        const [x1, y1] = toScreen(to.x[frame], to.y[frame], to.z[frame]);
        ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
      }
      // Bodies; the hub at its radius (at least a few pixels), with a mark showing its angle.
      pb.bodies.forEach((b, i) => {
        const [x, y] = toScreen(b.x[frame], b.y[frame], b.z[frame]);
        const isHub = i === pb.hub;
        const rad = isHub ? Math.max(7, pb.hub_radius * s) : 5.5;
        ctx.beginPath(); ctx.arc(x, y, rad, 0, 2 * Math.PI);
        ctx.fillStyle = isHub ? '#aab4c3' : PALETTE[i % PALETTE.length];
        ctx.fill();
        ctx.lineWidth = 1; ctx.strokeStyle = '#39424f'; ctx.stroke();
        if (isHub && pb.hub_angle) {
          const a = pb.hub_angle[frame];
          ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + rad * Math.cos(a), y - rad * Math.sin(a)); ctx.stroke();
        }
        ctx.fillStyle = '#1d2330';
        ctx.fillText(b.name, x + rad + 4, y - rad - 2);
      });
      ctx.fillStyle = '#1d2330';
      ctx.font = '600 14px system-ui, "DejaVu Sans", sans-serif';
      ctx.fillText(`t = ${fmtTime(pb.t[frame])}`, 14, 22);
    }
    function setFrame(f, fromPlay) {
      frame = Math.max(0, Math.min(nFrames - 1, f | 0));
      if (!fromPlay) playTime = pb.t[frame];
      slider.value = String(frame);
      clock.textContent = `t = ${fmtTime(pb.t[frame])}  (${frame + 1}/${nFrames})`;
      clock.dataset.t = String(pb.t[frame]);
      state.time = pb.t[frame];
      draw();
      redrawPlots();
    }
    function frameAt(t) {  // last frame with time <= t
      let lo = 0, hi = nFrames - 1;
      while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (pb.t[mid] <= t) lo = mid; else hi = mid - 1; }
      return lo;
    }
    function tick(ts) {
      if (!playing) return;
      if (lastTs !== null) playTime += (ts - lastTs) / 1000 * Number(speedSel.value);
      lastTs = ts;
      if (playTime >= pb.t[nFrames - 1]) { playTime = pb.t[nFrames - 1]; setFrame(nFrames - 1, true); setPlaying(false); return; }
      setFrame(frameAt(playTime), true);
      requestAnimationFrame(tick);
    }
    function setPlaying(p) {
      playing = p;
      playBtn.innerHTML = p ? '&#10074;&#10074; Pause' : '&#9654; Play';
      if (p) {
        if (frame >= nFrames - 1) { setFrame(0); }
        lastTs = null;
        requestAnimationFrame(tick);
      }
    }
    playBtn.addEventListener('click', () => setPlaying(!playing));
    slider.addEventListener('input', () => setFrame(Number(slider.value)));
    viewSel.addEventListener('change', draw);
    trails.addEventListener('change', draw);
    window.addEventListener('resize', draw);
    document.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
      if (e.code === 'Space') { e.preventDefault(); setPlaying(!playing); }
    });
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => { if (viewSel.value === '3d') { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); } });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      cam.az -= (e.clientX - drag[0]) * 0.01;
      cam.el = Math.max(-1.5, Math.min(1.5, cam.el + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      draw();
    });
    canvas.addEventListener('pointerup', () => { drag = null; });

    const caption = [`${pb.bodies.length} bodies, ${pb.tethers.length} tethers; ${pb.frame}.`];
    if (nFrames < data.inputs.rows) caption.push(`${nFrames} of ${data.inputs.rows} rows used as frames.`);
    for (const n of pb.notes) caption.push(n + '.');
    document.getElementById('playback-caption').textContent = caption.join(' ');
    state.playback = { frames: nFrames, setFrame, get frame() { return frame; }, draw };
    setFrame(nFrames - 1);
  }

  function guarded(name, fn) {
    try { fn(); } catch (e) {
      state.errors.push(`${name}: ${e && e.message ? e.message : e}`);
      document.getElementById('notes').append(el('li', { text: `The report page failed to draw ${name}: ${e}` }));
    }
  }
  guarded('the header', renderHeader);
  guarded('the summary', () => renderSummaryInto(document.getElementById('summary'), document.getElementById('verdict-banner'), data.summary,
    'No summary.json next to the time series.'));
  guarded('the plots', renderPlots);
  guarded('the playback', renderPlayback);
  state.ready = true;
})();
