// kosmodyn campaign page: success rate with its confidence interval, the parameters ranked by
// how they separate success from failure, histograms of every parameter and metric split by
// success, a scatter of any two columns, the failed runs, and the campaign's summary.json. The numbers (rate, interval, bins) come computed from kosmodyn.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('kosmodyn-data').textContent);
  const { el, renderSummary } = window.kosmodynCommon;
  // A large campaign comes compact (report/campaign.hpp, kCompactCampaignRuns): the histograms
  // binned by kosmodyn, the per-run values as base64 columns of 16-bit codes (k in 0..65534:
  // lo + k (hi - lo) / 65534; 65535: missing), the failed runs' exact rows apart.
  function bytesOf(b64) {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return new DataView(out.buffer);
  }
  if (data.compact) {
    const runs = bytesOf(data.run_b64), oks = bytesOf(data.ok_b64);
    const n = oks.byteLength;
    data.run = new Array(n);
    data.ok = new Array(n);
    for (let i = 0; i < n; i++) { data.run[i] = runs.getInt32(4 * i, true); data.ok[i] = oks.getUint8(i) === 1; }
    // A column is decoded when first read (the scatter reads two of them).
    for (const c of [...data.parameters, ...data.metrics]) {
      let v = null;
      Object.defineProperty(c, 'values', { get() {
        if (v) return v;
        const q = bytesOf(c.q.b64), step = (c.q.hi - c.q.lo) / 65534;
        v = new Array(n);
        for (let i = 0; i < n; i++) { const k = q.getUint16(2 * i, true); v[i] = k === 65535 ? null : c.q.lo + k * step; }
        return v;
      } });
    }
  }
  const state = { ready: false, errors: [], plots: [], scatter: null };
  window.kosmodynReport = state;
  const OK = '#2ca02c', BAD = '#d62728';
  const columns = [...data.parameters, ...data.metrics];
  const label = (c) => (c.unit ? `${c.name} [${c.unit}]` : c.name);

  function renderHeader() {
    document.getElementById('title').textContent = data.title;
    const inp = data.inputs;
    document.getElementById('inputs').textContent =
      `${inp.table}: ${inp.runs} runs, ${data.parameters.length} parameters, ${data.metrics.length} metrics`;
    document.getElementById('footer').textContent =
      `Written by kosmodyn ${data.kosmodyn_version}` + (data.uplot_version ? ` with uPlot ${data.uplot_version}` : '') + '.';
  }

  function pct(x) { return `${(100 * x).toFixed(1)} %`; }
  function renderRate() {
    const s = data.success;
    const fig = document.getElementById('rate-figure');
    fig.textContent = pct(s.rate);
    fig.className = s.successes === s.runs ? 'ok' : s.successes === 0 ? 'bad' : '';
    document.getElementById('rate-fill').style.width = `${100 * s.rate}%`;
    const ci = document.getElementById('rate-ci');
    ci.style.left = `${100 * s.low}%`;
    ci.style.width = `${100 * (s.high - s.low)}%`;
    document.getElementById('rate-text').textContent =
      `${s.successes} of ${s.runs} runs successful. ${Math.round(100 * s.confidence)} % confidence interval ` +
      `${pct(s.low)} to ${pct(s.high)} (Wilson score interval; the frame on the bar).`;
  }

  function plotWidth(box) { return Math.max(300, box.clientWidth - 20); }

  // On a compact (large) page a histogram is drawn when it comes near the view, so that the
  // page is drawn at once however many columns it has; a small page draws them all at load.
  const lazy = data.compact && 'IntersectionObserver' in window;
  state.histogramsPending = 0;
  const observer = lazy ? new IntersectionObserver((entries) => {
    for (const e of entries) {
      if (!e.isIntersecting) continue;
      observer.unobserve(e.target);
      const draw = e.target.kosmodynDraw;
      e.target.kosmodynDraw = null;
      guarded('a histogram', draw);
      state.histogramsPending--;
    }
  }, { rootMargin: '300px' }) : null;

  function renderHistogram(c, index) {
    const h = c.histogram;
    const box = el('div', { class: 'plot', id: 'hist-' + index });
    box.append(el('h3', { text: `${label(c)} (${c.role})` }));
    if (h.missing) box.append(el('p', { class: 'muted note', text: `${h.missing} runs without a value` }));
    document.getElementById('histograms').append(box);
    if (!h.edges.length) { box.append(el('p', { class: 'muted', text: 'no finite values' })); return; }
    if (lazy) {
      box.style.minHeight = '260px';
      box.kosmodynDraw = () => drawHistogram(c, h, box);
      state.histogramsPending++;
      observer.observe(box);
      return;
    }
    drawHistogram(c, h, box);
  }

  function drawHistogram(c, h, box) {
    const centres = h.success.map((_, b) => 0.5 * (h.edges[b] + h.edges[b + 1]));
    const total = h.success.map((n, b) => n + h.failure[b]);
    const bars = uPlot.paths.bars({ size: [0.92, Infinity], align: 0 });
    const count = (u, v, si, idx) => {
      if (idx == null) return '—';
      return String(si === 1 ? h.success[idx] : h.failure[idx]);
    };
    const opts = {
      width: plotWidth(box), height: 200,
      scales: { x: { time: false, range: [h.edges[0], h.edges[h.edges.length - 1]] }, y: { range: (u, lo, hi) => [0, Math.max(1, hi)] } },
      axes: [{ label: label(c), labelSize: 20, size: 40 }, { label: 'runs', labelSize: 20, size: 50 }],
      series: [
        { label: label(c), value: (u, v) => (v == null ? '—' : String(v)) },
        { label: 'successful', stroke: OK, fill: OK + 'cc', paths: bars, points: { show: false }, value: count },
        { label: 'failed', stroke: BAD, fill: BAD + 'dd', paths: bars, points: { show: false }, value: count },
      ],
      cursor: { drag: { x: false, y: false } },
      legend: { live: true },
    };
    const plot = new uPlot(opts, [centres, total, h.failure], box);
    state.plots.push({ title: c.name, uplot: plot, box });
  }

  function fillSelect(sel, chosen) {
    columns.forEach((c, i) => sel.append(el('option', { value: String(i), text: `${label(c)} (${c.role})` })));
    sel.value = String(chosen);
  }
  function renderScatter() {
    const section = document.getElementById('scatter-section');
    if (columns.length < 2) { section.hidden = true; return; }
    const sx = document.getElementById('scatter-x');
    const sy = document.getElementById('scatter-y');
    const firstMetric = data.parameters.length < columns.length ? data.parameters.length : 1;
    fillSelect(sx, 0);
    fillSelect(sy, firstMetric === 0 ? 1 : firstMetric);
    const box = document.getElementById('scatter');
    const draw = () => {
      if (state.scatter) state.scatter.destroy();
      const cx = columns[Number(sx.value)], cy = columns[Number(sy.value)];
      // uPlot wants ascending x: sort the runs by x; one y series per outcome.
      const order = cx.values.map((_, i) => i).filter((i) => cx.values[i] != null).sort((a, b) => cx.values[a] - cx.values[b]);
      const xs = order.map((i) => cx.values[i]);
      const yOk = order.map((i) => (data.ok[i] ? cy.values[i] : null));
      const yBad = order.map((i) => (data.ok[i] ? null : cy.values[i]));
      const runOf = (idx) => (idx == null ? '—' : String(data.run[order[idx]]));
      const opts = {
        width: Math.max(320, box.clientWidth), height: 380,
        scales: { x: { time: false } },
        axes: [{ label: label(cx), labelSize: 20, size: 40 }, { label: label(cy), labelSize: 20, size: 70 }],
        series: [
          { label: label(cx), value: (u, v) => (v == null ? '—' : String(v)) },
          { label: 'successful', stroke: OK, fill: OK, paths: () => null, points: { show: true, size: 7, stroke: OK, fill: OK + 'aa' } },
          { label: 'failed', stroke: BAD, fill: BAD, paths: () => null, points: { show: true, size: 7, stroke: BAD, fill: BAD + 'aa' } },
          { label: 'run', paths: () => null, points: { show: false }, value: (u, v, si, idx) => runOf(idx) },
        ],
        legend: { live: true },
      };
      state.scatter = new uPlot(opts, [xs, yOk, yBad, xs.map(() => null)], box);
    };
    if (data.compact) {
      document.getElementById('scatter-note').hidden = false;
      document.getElementById('scatter-note').textContent = `${data.ok.length} runs; the points are placed to 1/65534 of each ` +
        'column\'s range (the page carries 16-bit codes for a large campaign); the failed-runs table has the exact values.';
    }
    sx.addEventListener('change', draw);
    sy.addEventListener('change', draw);
    // A compact page draws its scatter (every run a point) when it comes near the view.
    if (data.compact && 'IntersectionObserver' in window) {
      state.scatterPending = true;
      const seen = new IntersectionObserver((entries) => {
        if (!entries.some((e) => e.isIntersecting)) return;
        seen.disconnect();
        state.scatterPending = false;
        if (!state.scatter) guarded('the scatter plot', draw);
      }, { rootMargin: '300px' });
      seen.observe(box);
      return;
    }
    draw();
  }

  function renderFailures() {
    const box = document.getElementById('failures');
    const LIMIT = 200;
    // Each listed failed run as [run, value per column]: exact values (a compact page carries them apart).
    const listed = data.compact ? data.failed.rows
      : data.ok.map((ok, i) => (ok ? -1 : i)).filter((i) => i >= 0).slice(0, LIMIT)
        .map((i) => [data.run[i], ...columns.map((c) => c.values[i])]);
    const count = data.compact ? data.failed.count : data.ok.filter((ok) => !ok).length;
    if (!count) { box.append(el('p', { class: 'muted', text: 'None: every run succeeded.' })); return; }
    const t = el('table');
    const fill = () => {
      const head = el('tr', null, el('th', { text: 'run' }));
      for (const c of columns) head.append(el('th', { text: label(c) }));
      t.append(head);
      for (const r of listed) {
        const tr = el('tr', null, el('td', { class: 'num', text: String(r[0]) }));
        for (let k = 1; k < r.length; k++) tr.append(el('td', { class: 'num', text: r[k] == null ? '—' : String(r[k]) }));
        t.append(tr);
      }
    };
    // A long list is folded away: the plots above say more than a page of numbers.
    const fold = el('details', null, el('summary', { text: `${count} of ${data.ok.length} runs failed: show them` }), t);
    if (count <= 20) fold.open = true;
    // A compact page fills the folded table when it is opened, not at load.
    if (data.compact && !fold.open) fold.addEventListener('toggle', () => { if (!t.firstChild) fill(); });
    else fill();
    box.append(fold);
    if (count > LIMIT) box.append(el('p', { class: 'muted', text: `${count - LIMIT} more failed runs not listed` }));
  }

  function renderSensitivity() {
    const box = document.getElementById('sensitivity');
    const rows = data.sensitivity || [];
    if (!rows.length) {
      box.append(el('p', { class: 'muted', text: 'Nothing to compare: every run succeeded, or every run failed.' }));
      return;
    }
    const fmt = (x) => (Math.abs(x) >= 1e-3 && Math.abs(x) < 1e4 ? x.toPrecision(4) : x.toExponential(3));
    const t = el('table');
    t.append(el('tr', null, ...['parameter', 'KS distance', 'p-value', 'r (success)', 'mean, successful', 'mean, failed']
      .map((h) => el('th', { text: h }))));
    for (const s of rows) {
      t.append(el('tr', null,
        el('td', { text: s.unit ? `${s.name} [${s.unit}]` : s.name }),
        el('td', { class: 'num', text: s.ks_distance.toFixed(3) }),
        el('td', { class: 'num', text: fmt(s.ks_p_value) }),
        el('td', { class: 'num', text: s.r_point_biserial.toFixed(3) }),
        el('td', { class: 'num', text: fmt(s.mean_success) }),
        el('td', { class: 'num', text: fmt(s.mean_failure) })));
    }
    box.append(t);
  }

  function guarded(name, fn) {
    try { fn(); } catch (e) { state.errors.push(`${name}: ${e && e.message ? e.message : e}`); }
  }
  guarded('the header', renderHeader);
  guarded('the success rate', renderRate);
  guarded('the sensitivity table', renderSensitivity);
  guarded('the scatter plot', renderScatter);
  guarded('the histograms', () => columns.forEach(renderHistogram));
  guarded('the failed runs', renderFailures);
  guarded('the summary', () => renderSummary(document.getElementById('summary'), document.getElementById('verdict-banner'),
    data.summary, 'No summary.json in the campaign folder.'));
  state.ready = true;
  state.readyAt = performance.now();  // ms since navigation start: the browser test's load time
})();
