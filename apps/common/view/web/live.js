// The live page: the tool's WebSocket frames into the charts (redrawn at most once per animation frame),
// the status line, the fault banner, the progress bar and the stop button.
'use strict';
(function () {
  const token = new URLSearchParams(location.search).get('token') || '';
  const el = (id) => document.getElementById(id);
  const kMaxPointsPerSeries = 60000;  // per series the page keeps the last ones (the CSV log has them all)
  const kWindowS = 10;                // the plots follow the last 10 s (drag to zoom into older data)
  // Chart.js's decimation replaces a dataset's `data` by its decimated copy, so the points live here and each
  // dataset is pointed at its store before a redraw.
  let series = [];   // per channel: [{ds, store}] of the datasets it feeds
  let charts = [];
  let received = 0;
  let dirty = false;
  let stopped = false;

  function setup(hello) {
    const meta = hello.meta || {};
    el('title').textContent = meta.title || hello.tool;
    document.title = (meta.title || hello.tool) + ': live view';
    const channels = hello.channels || [];
    series = channels.map(() => []);
    const panels = meta.panels || channels.map((c) => ({ title: c, channels: [c] }));
    const root = el('charts');
    root.textContent = '';
    charts = [];
    panels.forEach((p) => {
      const datasets = [];
      const feeds = [];
      (p.channels || []).forEach((name) => {
        const store = [];
        const ds = { label: name, data: store };
        datasets.push(ds);
        feeds.push([channels.indexOf(name), { ds: ds, store: store }]);
      });
      (p.predictions || []).forEach((pr) => {
        const data = pr.t.map((t, i) => ({ x: t, y: pr.y[i] }));
        datasets.push({ label: pr.label, data: data, borderDash: [6, 4], borderColor: '#999', order: 10 });
      });
      const chart = seaChart(root, p.title, datasets, { ylabel: p.ylabel });
      charts.push(chart);
      feeds.forEach(([c, feed]) => { if (c >= 0) series[c].push(feed); });
    });
    if (meta.notes) el('notes').textContent = meta.notes.join('\n');
  }

  function showStatus(s) {
    const st = el('state');
    st.textContent = s.state || '-';
    st.className = 'state ' + (s.state || '');
    if (s.progress !== null && s.progress >= 0) {
      el('progress').value = s.progress;
      el('progress-text').textContent = Math.round(100 * s.progress) + ' %';
    } else {
      el('progress').removeAttribute('value');
      el('progress-text').textContent = 'until STOP';
    }
    el('link').textContent = s.link || '-';
    if (s.device_stats) el('device-stats').textContent = 'device STATS: ' + s.device_stats;
    if (s.fault) {
      const b = el('fault-banner');
      b.hidden = false;
      b.textContent = 'DEVICE FAULT: ' + s.fault + ' at t = ' + Number(s.fault_t_s).toFixed(3) +
          ' s (device time): the actuator is stopped';
    }
    if (s.end) {
      const e = el('end-banner');
      e.hidden = false;
      e.textContent = 'ended: ' + s.end;
      el('stop').disabled = true;
    }
  }

  let lastFrameMs = 0;  // when the newest frame arrived (performance.now)

  function onFrame(f) {
    const n = f.t.length;
    if (n > 0) lastFrameMs = performance.now();
    for (let c = 0; c < series.length; ++c) {
      const v = f.v[c];
      for (const feed of series[c]) {
        const st = feed.store;
        for (let i = 0; i < n; ++i) st.push({ x: f.t[i], y: v[i] });
        if (st.length > kMaxPointsPerSeries) st.splice(0, st.length - kMaxPointsPerSeries / 2);
      }
    }
    received += n;
    el('sample-count').textContent = String(received);
    el('sample-total').textContent = String(f.total);
    if (n > 0) {
      lastT = f.t[n - 1];
      el('t').textContent = Number(lastT).toFixed(3);
    }
    if (f.status) showStatus(f.status);
    dirty = true;
  }

  // Redraws at most once per animation frame, and leaves the page's thread at least half of its time (a
  // slow machine draws less often rather than answering the stop button late).
  let nextDrawMs = 0;
  let lastT = 0;
  function draw(nowMs) {
    if (dirty && nowMs >= nextDrawMs) {
      dirty = false;
      const t0 = performance.now();
      for (const feeds of series) for (const feed of feeds) feed.ds.data = feed.store;
      for (const c of charts) {
        if (!c.seaZoomed) {
          c.options.scales.x.min = Math.max(0, lastT - kWindowS);
          c.options.scales.x.max = Math.max(lastT, kWindowS);
        }
        c.update('none');
      }
      const took = performance.now() - t0;
      nextDrawMs = nowMs + 2 * took;
    }
    requestAnimationFrame(draw);
  }

  function connect() {
    const ws = new WebSocket('ws://' + location.host + '/ws?token=' + encodeURIComponent(token));
    ws.onmessage = (ev) => {
      const m = JSON.parse(ev.data);
      if (m.type === 'hello') setup(m);
      else if (m.type === 'frame') onFrame(m);
    };
    ws.onclose = () => {
      const st = el('state');
      if (!el('end-banner').hidden) return;
      st.textContent = 'disconnected (the tool has ended)';
      st.className = 'state';
      el('stop').disabled = true;
    };
    el('stop').onclick = () => {
      // For the browser test: when the page took the click, and the device time of its latest sample then.
      window.seaStopClickMs = performance.timeOrigin + performance.now();
      window.seaStopLastT = lastT;
      window.seaStopFrameAgeMs = performance.now() - lastFrameMs;
      if (stopped) return;
      stopped = true;
      if (ws.readyState === WebSocket.OPEN) ws.send('stop');
      else fetch('api/stop?token=' + encodeURIComponent(token), { method: 'POST' }).catch(() => {});
      el('state').textContent = 'STOP sent';
    };
  }

  connect();
  requestAnimationFrame(draw);
})();
