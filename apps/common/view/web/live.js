// The live page: the tool's WebSocket frames into the charts (redrawn at most once per animation frame),
// the status line, the fault banner, the progress bar and the stop button.
'use strict';
(function () {
  const token = new URLSearchParams(location.search).get('token') || '';
  const el = (id) => document.getElementById(id);
  const kMaxPointsPerSeries = 200000;  // an endless run keeps the last ones (the CSV log has them all)
  let series = [];   // per channel: the datasets it feeds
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
        const ds = { label: name, data: [] };
        datasets.push(ds);
        feeds.push([channels.indexOf(name), ds]);
      });
      (p.predictions || []).forEach((pr) => {
        const data = pr.t.map((t, i) => ({ x: t, y: pr.y[i] }));
        datasets.push({ label: pr.label, data: data, borderDash: [6, 4], borderColor: '#999', order: 10 });
      });
      const chart = seaChart(root, p.title, datasets, { ylabel: p.ylabel });
      charts.push(chart);
      feeds.forEach(([c, ds]) => { if (c >= 0) series[c].push(ds); });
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

  function onFrame(f) {
    const n = f.t.length;
    for (let c = 0; c < series.length; ++c) {
      const v = f.v[c];
      for (const ds of series[c]) {
        for (let i = 0; i < n; ++i) ds.data.push({ x: f.t[i], y: v[i] });
        if (ds.data.length > kMaxPointsPerSeries) ds.data.splice(0, ds.data.length - kMaxPointsPerSeries / 2);
      }
    }
    received += n;
    el('sample-count').textContent = String(received);
    el('sample-total').textContent = String(f.total);
    if (n > 0) el('t').textContent = Number(f.t[n - 1]).toFixed(3);
    if (f.status) showStatus(f.status);
    dirty = true;
  }

  function draw() {
    if (dirty) {
      dirty = false;
      for (const c of charts) c.update('none');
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
