// The view's plotting on Chart.js (Debian's libjs-chart.js): line charts over a linear x axis with the
// min-max decimation, drag-to-zoom on x, double-click to reset, hover values from Chart.js's tooltip.
'use strict';
const SEA_COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

function seaChart(parent, title, datasets, opts) {
  opts = opts || {};
  const box = document.createElement('div');
  box.className = 'chart';
  const canvas = document.createElement('canvas');
  box.appendChild(canvas);
  parent.appendChild(box);
  const scales = {
    x: { type: opts.xlog ? 'logarithmic' : 'linear', title: { display: true, text: opts.xlabel || 't [s]' } },
    y: { type: opts.ylog ? 'logarithmic' : 'linear', title: { display: !!opts.ylabel, text: opts.ylabel || '' } },
  };
  if (opts.square) { scales.x.min = -1.1; scales.x.max = 1.1; scales.y.min = -1.1; scales.y.max = 1.1; }
  datasets.forEach((d, i) => {
    d.borderColor = d.borderColor || SEA_COLORS[i % SEA_COLORS.length];
    d.backgroundColor = d.backgroundColor || d.borderColor;
    d.borderWidth = d.borderWidth || 1;
    d.pointRadius = d.pointRadius === undefined ? 0 : d.pointRadius;
    if (d.data === undefined) d.data = [];
  });
  const chart = new Chart(canvas, {
    type: opts.type || 'line',
    data: { datasets: datasets },
    options: {
      animation: false, parsing: false, normalized: true, maintainAspectRatio: false, spanGaps: true,
      interaction: { mode: opts.type === 'scatter' ? 'nearest' : 'index', axis: 'x', intersect: false },
      scales: scales,
      plugins: {
        title: { display: true, text: title },
        legend: { position: 'top' },
        decimation: { enabled: opts.type !== 'scatter', algorithm: 'min-max' },
      },
    },
  });
  chart.seaZoomed = false;
  let from = null;
  canvas.addEventListener('mousedown', (e) => { from = e.offsetX; });
  canvas.addEventListener('mouseup', (e) => {
    if (from === null) return;
    const a = Math.min(from, e.offsetX), b = Math.max(from, e.offsetX);
    from = null;
    if (b - a < 5) return;
    chart.options.scales.x.min = chart.scales.x.getValueForPixel(a);
    chart.options.scales.x.max = chart.scales.x.getValueForPixel(b);
    chart.seaZoomed = true;
    chart.update('none');
  });
  canvas.addEventListener('dblclick', () => {
    delete chart.options.scales.x.min;
    delete chart.options.scales.x.max;
    if (opts.onReset) opts.onReset(chart);
    if (opts.square) { chart.options.scales.x.min = -1.1; chart.options.scales.x.max = 1.1; }
    chart.seaZoomed = false;
    chart.update('none');
  });
  return chart;
}
