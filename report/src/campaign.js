// kosmodyn campaign page: success rate with its confidence interval, the parameters ranked by
// how they separate success from failure, histograms of every parameter and metric split by
// success, a scatter of any two columns, the failed runs, and the campaign's summary.json. The numbers (rate, interval, bins) come computed from kosmodyn.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('kosmodyn-data').textContent);
  const { el, renderSummary } = window.kosmodynCommon;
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

  function renderHistogram(c, index) {
    const h = c.histogram;
    const box = el('div', { class: 'plot', id: 'hist-' + index });
    box.append(el('h3', { text: `${label(c)} (${c.role})` }));
    if (h.missing) box.append(el('p', { class: 'muted note', text: `${h.missing} runs without a value` }));
    document.getElementById('histograms').append(box);
    if (!h.edges.length) { box.append(el('p', { class: 'muted', text: 'no finite values' })); return; }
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
    sx.addEventListener('change', draw);
    sy.addEventListener('change', draw);
    draw();
  }

  function renderFailures() {
    const box = document.getElementById('failures');
    const failed = data.ok.map((ok, i) => (ok ? -1 : i)).filter((i) => i >= 0);
    if (!failed.length) { box.append(el('p', { class: 'muted', text: 'None: every run succeeded.' })); return; }
    const LIMIT = 200;
    const t = el('table');
    const head = el('tr', null, el('th', { text: 'run' }));
    for (const c of columns) head.append(el('th', { text: label(c) }));
    t.append(head);
    for (const i of failed.slice(0, LIMIT)) {
      const tr = el('tr', null, el('td', { class: 'num', text: String(data.run[i]) }));
      for (const c of columns) tr.append(el('td', { class: 'num', text: c.values[i] == null ? '—' : String(c.values[i]) }));
      t.append(tr);
    }
    // A long list is folded away: the plots above say more than a page of numbers.
    const fold = el('details', null, el('summary', { text: `${failed.length} of ${data.ok.length} runs failed: show them` }), t);
    if (failed.length <= 20) fold.open = true;
    box.append(fold);
    if (failed.length > LIMIT) box.append(el('p', { class: 'muted', text: `${failed.length - LIMIT} more failed runs not listed` }));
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
})();
