// kosmodyn report pages: pieces shared by the run page (report.js) and the campaign page
// (campaign.js): DOM helper, colours, and the generic rendering of summary.json.
(function () {
  'use strict';

  const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf',
    '#bcbd22', '#7f7f7f', '#ff7f0e'];

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    if (attrs) for (const [k, v] of Object.entries(attrs)) {
      if (k === 'class') e.className = v; else if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    for (const c of children) if (c != null) e.append(c);
    return e;
  }
  function fmtNumber(v) { return typeof v === 'number' ? String(v) : v; }

  // Axis tick labels. uPlot's default prints ticks with fixed decimals from the tick spacing,
  // so an axis of values ~1e-13 (a rounding-level residual) read "0, 0, 0". Here: exponents
  // for very small or very large magnitudes, with as many digits as the spacing needs, and
  // fixed decimals otherwise.
  function tickLabels(splits) {
    const finite = splits.filter((v) => v != null && isFinite(v));
    const big = finite.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
    let step = Infinity;
    for (let i = 1; i < finite.length; i++) step = Math.min(step, Math.abs(finite[i] - finite[i - 1]));
    if (!isFinite(step) || step === 0) step = big || 1;
    if (big !== 0 && (big < 1e-3 || big >= 1e6)) {
      const exponent = (x) => Math.floor(Math.log10(x) + 1e-9);
      const digits = Math.min(6, Math.max(0, exponent(big) - exponent(step)));
      return splits.map((v) => (v == null ? '' : v === 0 ? '0' : v.toExponential(digits)));
    }
    const decimals = Math.min(12, Math.max(0, -Math.floor(Math.log10(step) + 1e-9)));
    return splits.map((v) => (v == null ? '' : v.toFixed(decimals)));
  }
  // ---- summary.json -------------------------------------------------------------------------
  const PASS_RE = /^(pass|passed|ok|met|satisfied|success|succeeded|true|yes)$/i;
  const FAIL_RE = /^(fail|failed|violated|not[ _]met|unsatisfied|failure|false|no|error)$/i;
  const VERDICT_KEYS = ['pass', 'passed', 'ok', 'met', 'satisfied', 'success', 'verdict', 'status', 'result'];

  // true / false for an object that carries a verdict, undefined otherwise.
  function verdictOf(obj) {
    if (obj === null || typeof obj !== 'object' || Array.isArray(obj)) return undefined;
    for (const k of VERDICT_KEYS) {
      if (!(k in obj)) continue;
      const v = obj[k];
      if (typeof v === 'boolean') return v;
      if (typeof v === 'string' && PASS_RE.test(v)) return true;
      if (typeof v === 'string' && FAIL_RE.test(v)) return false;
    }
    return undefined;
  }
  // Badge words follow the key: a check is met or violated, a run is ok or failed.
  function badge(ok, key) {
    const runLike = key === 'ok' || key === 'success' || key === 'status' || key === 'result';
    return el('span', { class: 'badge ' + (ok ? 'ok' : 'bad'), text: runLike ? (ok ? 'ok' : 'failed') : (ok ? 'met' : 'violated') });
  }
  function isScalar(v) { return v === null || typeof v !== 'object'; }
  function cell(v, key) {
    const td = el('td');
    if (typeof v === 'number') td.className = 'num';
    if (typeof v === 'boolean' && VERDICT_KEYS.includes(key)) td.append(badge(v, key));
    else if (typeof v === 'string' && VERDICT_KEYS.includes(key) && (PASS_RE.test(v) || FAIL_RE.test(v))) td.append(badge(PASS_RE.test(v), key));
    else if (isScalar(v)) td.textContent = v === null ? '—' : fmtNumber(String(v));
    else td.append(renderValue(v, key));
    return td;
  }
  function keyValueTable(obj) {
    const t = el('table');
    for (const [k, v] of Object.entries(obj)) t.append(el('tr', null, el('th', { text: k }), cell(v, k)));
    return t;
  }
  // Rows = entries (array items or object keys), columns = the union of their keys.
  function recordTable(entries) {
    let cols = [];
    for (const [, v] of entries) for (const k of Object.keys(v)) if (!cols.includes(k)) cols.push(k);
    // The row header already shows the name; verdicts come first, as they are read first.
    cols = cols.filter((c) => c !== 'name');
    cols = [...cols.filter((c) => VERDICT_KEYS.includes(c)), ...cols.filter((c) => !VERDICT_KEYS.includes(c))];
    const t = el('table');
    const head = el('tr', null, el('th', { text: '' }));
    for (const c of cols) head.append(el('th', { text: c }));
    t.append(head);
    for (const [name, v] of entries) {
      const tr = el('tr', null, el('th', { text: name }));
      for (const c of cols) tr.append(c in v ? cell(v[c], c) : el('td', { text: '' }));
      t.append(tr);
    }
    return t;
  }
  function renderValue(v, key) {
    if (isScalar(v)) return document.createTextNode(v === null ? '—' : String(v));
    if (Array.isArray(v)) {
      if (v.length === 0) return el('span', { class: 'muted', text: 'none' });
      if (/warn/i.test(key || '') && v.every(isScalar)) {
        const ul = el('ul', { class: 'warnings' });
        for (const w of v) ul.append(el('li', { text: String(w) }));
        return ul;
      }
      if (v.every(isScalar)) return el('span', { class: 'mono', text: v.map(String).join(', ') });
      if (v.every((x) => x && typeof x === 'object' && !Array.isArray(x)))
        return recordTable(v.map((x, i) => [x.name != null ? String(x.name) : String(i + 1), x]));
      return el('pre', { text: JSON.stringify(v, null, 1) });
    }
    const vals = Object.values(v);
    if (vals.length > 0 && vals.every((x) => x && typeof x === 'object' && !Array.isArray(x)))
      return recordTable(Object.entries(v));
    return keyValueTable(v);
  }
  function collectVerdicts(v, path, out) {
    const verdict = verdictOf(v);
    if (verdict !== undefined) {
      const why = ['failure', 'reason', 'message'].map((k) => v[k]).find((x) => typeof x === 'string');
      out.push([why && !verdict ? `${path} (${why})` : path, verdict]);
      return;
    }
    if (Array.isArray(v)) {
      v.forEach((x, i) => collectVerdicts(x, x && x.name != null ? String(x.name) : `${path}[${i + 1}]`, out));
    } else if (v && typeof v === 'object') {
      for (const [k, x] of Object.entries(v)) collectVerdicts(x, path ? path + '.' + k : k, out);
    }
  }
  // Renders summary.json into `box`; counts its verdicts into `banner`.
  function renderSummary(box, banner, s, absentText) {
    if (s === null || typeof s !== 'object') {
      box.append(el('p', { class: 'muted', text: absentText }));
      return;
    }
    const verdicts = [];
    collectVerdicts(s, '', verdicts);
    if (verdicts.length) {
      const failed = verdicts.filter(([, ok]) => !ok);
      banner.hidden = false;
      banner.className = failed.length ? 'bad' : 'ok';
      banner.textContent = failed.length
        ? `${failed.length} of ${verdicts.length} checks violated: ${failed.map(([p]) => p).join(', ')}`
        : `All ${verdicts.length} checks met.`;
    }
    // Top-level scalars first, as the run's identity card; then one section per structured key.
    const scalars = {};
    for (const [k, v] of Object.entries(s)) if (isScalar(v)) scalars[k] = v;
    if (Object.keys(scalars).length) { box.append(el('h3', { text: 'General' })); box.append(keyValueTable(scalars)); }
    for (const [k, v] of Object.entries(s)) {
      if (isScalar(v)) continue;
      box.append(el('h3', { text: k.replace(/_/g, ' ') }));
      box.append(renderValue(v, k));
    }
  }

  window.kosmodynCommon = { el, fmtNumber, tickLabels, PALETTE, renderSummary, badge };
})();
