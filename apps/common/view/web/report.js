// The report page: what a pipeline wrote into one directory (sea-identify's, sea-design's and sea-run's
// --plot-dir data beside their PNGs, CSV logs, model.json, controller.json), drawn with Chart.js.
'use strict';
(function () {
  const token = new URLSearchParams(location.search).get('token') || '';
  const q = '?token=' + encodeURIComponent(token);
  const root = document.getElementById('report');
  let shown = 0;

  // gnuplot data: '#' comments (the first one names the columns), blocks separated by blank lines; each
  // block's name is the last comment line before its first row.
  function parseDat(text) {
    const blocks = [[]];
    const names = [];
    let cols = null;
    let blank = 0;
    let lastComment = '';
    for (const raw of text.split('\n')) {
      const line = raw.trim();
      if (line.startsWith('#')) {
        if (cols === null && blocks.length === 1 && blocks[0].length === 0) cols = line.slice(1).trim().split(/\s+/);
        lastComment = line.slice(1).trim();
        continue;
      }
      if (line === '') { blank++; continue; }
      if (blank > 0 && blocks[blocks.length - 1].length > 0) blocks.push([]);
      blank = 0;
      const b = blocks.length - 1;
      if (blocks[b].length === 0) names[b] = lastComment;
      blocks[b].push(line.split(/\s+/).map(Number));
    }
    return { cols: cols || [], blocks: blocks, names: names };
  }

  // CSV log: '#' metadata lines, a header row, numbers.
  function parseCsv(text) {
    const rows = [];
    let cols = null;
    const meta = [];
    for (const raw of text.split('\n')) {
      const line = raw.trim();
      if (line === '') continue;
      if (line.startsWith('#')) { meta.push(line); continue; }
      const f = line.split(',');
      if (cols === null) { cols = f; continue; }
      rows.push(f.map(Number));
    }
    return { cols: cols || [], rows: rows, meta: meta };
  }

  const xy = (rows, i, j, keep) => rows.filter((r) => !keep || keep(r)).map((r) => ({ x: r[i], y: r[j] }));

  function section(title, file) {
    const s = document.createElement('section');
    const h = document.createElement('h2');
    h.textContent = title + ' (' + file + ')';
    s.appendChild(h);
    const row = document.createElement('div');
    row.className = 'row';
    s.appendChild(row);
    root.appendChild(s);
    shown++;
    document.getElementById('file-count').textContent = String(shown);
    return row;
  }

  const get = (name) => fetch('files/' + name.split('/').map(encodeURIComponent).join('/') + q).then((r) => {
    if (!r.ok) throw new Error(name + ': HTTP ' + r.status);
    return r.text();
  });

  const drawers = {
    'fit.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-identify: fit', f);
      seaChart(s, 'measured y and the model', [{ label: 'measured', data: xy(d, 0, 1) }, { label: 'model', data: xy(d, 0, 2) }]);
      seaChart(s, 'residual y - y_model', [{ label: 'residual', data: xy(d, 0, 3) }]);
    },
    'frf.dat': async (t, f, files) => {
      const d = parseDat(t).blocks[0];
      const mf = f.replace(/frf\.dat$/, 'model_frf.dat');
      const m = files.includes(mf) ? parseDat(await get(mf)).blocks[0] : [];
      const s = section('sea-identify: Bode, FRF and coherence', f);
      const good = (r) => r[3] >= 0.5, bad = (r) => r[3] < 0.5;
      const pts = { showLine: false, pointRadius: 2 };
      seaChart(s, 'magnitude [dB]', [
        Object.assign({ label: 'H1 estimate', data: xy(d, 0, 1, good) }, pts),
        Object.assign({ label: 'H1, coherence < 0.5', data: xy(d, 0, 1, bad), borderColor: '#bbb' }, pts),
        { label: 'model', data: xy(m, 0, 1), borderWidth: 2 }], { xlog: true, xlabel: 'f [Hz]' });
      seaChart(s, 'phase [deg]', [
        Object.assign({ label: 'H1 estimate', data: xy(d, 0, 2, good) }, pts),
        Object.assign({ label: 'H1, coherence < 0.5', data: xy(d, 0, 2, bad), borderColor: '#bbb' }, pts),
        { label: 'model', data: xy(m, 0, 2), borderWidth: 2 }], { xlog: true, xlabel: 'f [Hz]' });
      seaChart(s, 'coherence', [{ label: 'coherence', data: xy(d, 0, 3) }], { xlog: true, xlabel: 'f [Hz]' });
    },
    'autocorr.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-identify: residual autocorrelation', f);
      seaChart(s, 'r_ee(lag)', [{ label: 'autocorrelation', data: xy(d, 0, 1), pointRadius: 2 }], { xlabel: 'lag [samples]' });
    },
    'crosscorr.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-identify: residual cross-correlation with u', f);
      seaChart(s, 'r_eu(lag)', [{ label: 'cross-correlation', data: xy(d, 0, 1), pointRadius: 2 }], { xlabel: 'lag [samples]' });
    },
    'delay.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-identify: cost against the delay', f);
      seaChart(s, 'fit cost per delay', [
        { label: 'refitted', data: xy(d, 0, 1, (r) => r[2] > 0), pointRadius: 3 },
        { label: 'not refitted (upper bound)', data: xy(d, 0, 1, (r) => r[2] <= 0), pointRadius: 3, showLine: false }],
      { xlabel: 'delay [samples]' });
    },
    'front.dat': (t, f) => {
      const p = parseDat(t);
      const s = section('sea-design: the front (max|e1| against HF-RMS u)', f);
      const ds = p.blocks.map((b, i) => ({
        label: p.names[i] || ('block ' + i), data: xy(b, 0, 1, (r) => isFinite(r[0]) && isFinite(r[1])),
        pointRadius: 3, showLine: true }));
      seaChart(s, 'front', ds, { type: 'scatter', xlog: true, ylog: true, xlabel: 'HF-RMS u', ylabel: 'max|e1|' });
    },
    'delta_q.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-design: robust stability |Delta Q|', f);
      seaChart(s, '|Delta Q| < 1', [{ label: '|Q|', data: xy(d, 0, 1) }, { label: '|Delta|', data: xy(d, 0, 2) },
        { label: '|Delta Q|', data: xy(d, 0, 3), borderWidth: 2 }], { xlog: true, ylog: true, xlabel: 'f [Hz]' });
    },
    'poles.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-design: poles (z-plane)', f);
      const circle = [];
      for (let i = 0; i <= 100; ++i) circle.push({ x: Math.cos(2 * Math.PI * i / 100), y: Math.sin(2 * Math.PI * i / 100) });
      seaChart(s, 'poles', [
        { label: 'loop', data: xy(d, 0, 1, (r) => r[2] === 0), pointRadius: 5 },
        { label: 'observer', data: xy(d, 0, 1, (r) => r[2] === 1), pointRadius: 5 },
        { label: 'Q', data: xy(d, 0, 1, (r) => r[2] === 2), pointRadius: 5 },
        { label: 'unit circle', data: circle, showLine: true, borderColor: '#999', borderDash: [4, 4] }],
      { type: 'scatter', square: true, xlabel: 'Re z', ylabel: 'Im z' });
    },
    'run.dat': (t, f) => {
      const d = parseDat(t).blocks[0];
      const s = section('sea-run: the run against its prediction', f);
      seaChart(s, 'y against the nominal (designed) response', [{ label: 'r', data: xy(d, 0, 1), borderWidth: 2 },
        { label: 'y nominal', data: xy(d, 0, 8), borderDash: [6, 4], borderColor: '#999', order: 10 },
        { label: 'y', data: xy(d, 0, 2) }]);
      seaChart(s, 'u and its parts', [{ label: 'u', data: xy(d, 0, 3) }, { label: 'u0', data: xy(d, 0, 4) },
        { label: 'u_d', data: xy(d, 0, 5) }, { label: 'd_e', data: xy(d, 0, 6), borderWidth: 2 }]);
      seaChart(s, 'sliding variable s2', [{ label: 's2', data: xy(d, 0, 7) }]);
    },
  };

  function responseDrawer(t, f) {
    const d = parseDat(t).blocks[0];
    const s = section('sea-design: response ' + f.replace(/^(.*\/)?response_|\.dat$/g, ''), f);
    seaChart(s, 'states', [{ label: 'x1', data: xy(d, 0, 1) }, { label: 'x2', data: xy(d, 0, 2) },
      { label: 'x1 nominal', data: xy(d, 0, 3), borderDash: [6, 4] }]);
    seaChart(s, 'input', [{ label: 'u', data: xy(d, 0, 5) }, { label: 'u0', data: xy(d, 0, 6) }, { label: 'u_d', data: xy(d, 0, 7) }]);
    seaChart(s, 'disturbance and its estimate', [{ label: 'd', data: xy(d, 0, 8) }, { label: 'd_e', data: xy(d, 0, 9) }]);
  }

  // A log's columns in the panels the tools use (y with r, u with its parts, s2), any other column alone.
  const kLogPanels = [['r', 'y'], ['u', 'u0', 'u_d', 'd_e'], ['s2']];

  function csvDrawer(t, f) {
    const c = parseCsv(t);
    const ti = c.cols.indexOf('t');
    if (ti < 0 || c.rows.length === 0) return;
    const s = section('log', f);
    const step = Math.max(1, Math.floor(c.rows.length / 100000));
    const rows = c.rows.filter((r, i) => i % step === 0);
    const rest = c.cols.filter((n) => !['seq', 't', 'flags'].includes(n) && !kLogPanels.flat().includes(n));
    const panels = kLogPanels.map((p) => p.filter((n) => c.cols.includes(n))).concat(rest.map((n) => [n]));
    for (const p of panels) {
      if (p.length === 0) continue;
      seaChart(s, p.join(', ') + ' (' + rows.length + ' samples)',
        p.map((n) => ({ label: n, data: xy(rows, ti, c.cols.indexOf(n)) })));
    }
    const det = document.createElement('details');
    const sum = document.createElement('summary');
    sum.textContent = 'metadata and summary (' + c.meta.length + ' lines)';
    const pre = document.createElement('pre');
    pre.textContent = c.meta.join('\n');
    det.appendChild(sum);
    det.appendChild(pre);
    s.appendChild(det);
  }

  function jsonDrawer(t, f) {
    const s = section(/(^|\/)model[^/]*$/.test(f) ? 'sea-identify: model' : 'json', f);
    const det = document.createElement('details');
    const sum = document.createElement('summary');
    sum.textContent = 'the document';
    const pre = document.createElement('pre');
    try { pre.textContent = JSON.stringify(JSON.parse(t), null, 2); } catch (e) { pre.textContent = t; }
    det.appendChild(sum);
    det.appendChild(pre);
    s.appendChild(det);
  }

  async function main() {
    const r = await fetch('api/files' + q);
    const listing = await r.json();
    document.getElementById('dir').textContent = listing.dir;
    document.getElementById('title').textContent = 'sea-view ' + listing.dir;
    const files = listing.files;
    // The pipeline's order: identify, design, run (their plot data), then the logs and the documents.
    const order = ['fit.dat', 'frf.dat', 'autocorr.dat', 'crosscorr.dat', 'delay.dat', 'front.dat'];
    const rank = (f) => {
      const b = f.split('/').pop();
      if (order.includes(b)) return order.indexOf(b);
      if (/^response_.*\.dat$/.test(b)) return 10;
      if (b === 'delta_q.dat') return 11;
      if (b === 'poles.dat') return 12;
      if (b === 'run.dat') return 20;
      if (/\.csv$/.test(b)) return 30;
      return 40;
    };
    files.sort((a, b) => rank(a) - rank(b) || (a < b ? -1 : a > b ? 1 : 0));
    for (const f of files) {
      const base = f.split('/').pop();
      let draw = drawers[base];
      if (!draw && /^response_.*\.dat$/.test(base)) draw = responseDrawer;
      if (!draw && /\.csv$/.test(f)) draw = csvDrawer;
      if (!draw && /\.json$/.test(f)) draw = jsonDrawer;
      if (!draw) continue;
      try {
        await draw(await get(f), f, files);
      } catch (e) {
        const s = section('could not draw', f);
        s.appendChild(document.createTextNode(String(e)));
      }
    }
  }
  main().finally(() => { document.body.dataset.done = '1'; });
})();
