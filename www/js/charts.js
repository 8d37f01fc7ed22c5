// @ts-check
// Charts drawn with uPlot (vendored in www/vendor/uplot, MIT): θ(t) with its
// 5–95 % band, median and threshold marks, the reference signal's |ω| and
// components, an imported recording's |ω| with its walking parts and strides
// marked, pinned runs' θ(t) overlaid, and the studies' curves.
//
// Every chart can be saved as PNG (savePng / saveButton): uPlot draws on a
// canvas, whose pixels go into the PNG with the chart's title and a legend
// drawn under it (uPlot has no SVG output). The device comparison's bar
// chart (barChart) is plain SVG: a few bars need no plotting library.
import uPlot from '../vendor/uplot/uPlot.esm.js';

/** @param {HTMLElement} el */
function width(el) {
  return Math.max(320, Math.floor(el.clientWidth || el.parentElement?.clientWidth || 800));
}

/**
 * θ(t) of one part: mean and median over runs and the p5–p95 band,
 * degrees; with `marks`, the threshold as a dashed line and the first
 * crossings of the mean, median and p95 as vertical lines (el's
 * data-marks names the marks drawn: "threshold mean median p95").
 * @param {HTMLElement} el
 * @param {{t: number[], mean_deg: number[], p5_deg: number[], p95_deg: number[], p50_deg: number[]}} curve
 * @param {string} name
 * @param {import('./core.js').Crossings | null} [marks]
 */
export function thetaChart(el, curve, name, marks = null) {
  el.replaceChildren();
  /** @param {uPlot} u */
  const drawMarks = (u) => {
    el.dataset.marks = marks
      ? [
          'threshold',
          ...[marks.mean_s, marks.median_s, marks.p95_s].flatMap((t, k) =>
            t === null ? [] : [['mean', 'median', 'p95'][k]],
          ),
        ].join(' ')
      : '';
    if (!marks) return;
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.strokeStyle = '#a4161a';
    ctx.fillStyle = '#a4161a';
    ctx.lineWidth = Math.max(1, devicePixelRatio);
    ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
    const y = u.valToPos(marks.threshold_deg, 'y', true);
    if (y >= top && y <= top + height) {
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(left + width, y);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.font = `${11 * devicePixelRatio}px system-ui, sans-serif`;
    /** @type {[string, number | null][]} */
    const at = [
      ['mean', marks.mean_s],
      ['median', marks.median_s],
      ['p95', marks.p95_s],
    ];
    at.forEach(([label, t], i) => {
      if (t === null) return;
      const x = u.valToPos(t, 'x', true);
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
      ctx.fillText(label, x + 3 * devicePixelRatio, top + (12 + 12 * i) * devicePixelRatio);
    });
    ctx.restore();
  };
  /** @type {uPlot.Options} */
  const opts = {
    width: width(el),
    height: 300,
    scales: { x: { time: false } },
    axes: [{ label: 't, s' }, { label: 'θ, °' }],
    series: [
      { label: 't, s' },
      { label: 'p5, °', stroke: '#7aa6d6', width: 1 },
      { label: `${name}: mean θ, °`, stroke: '#1d4e89', width: 2 },
      { label: 'p95, °', stroke: '#7aa6d6', width: 1 },
      { label: 'median θ, °', stroke: '#d35400', width: 1.5, dash: [5, 3] },
    ],
    bands: [{ series: [3, 1], fill: 'rgba(29, 78, 137, 0.15)' }],
    hooks: { draw: [drawMarks] },
  };
  const data = [curve.t, curve.p5_deg, curve.mean_deg, curve.p95_deg, curve.p50_deg];
  return new uPlot(opts, /** @type {uPlot.AlignedData} */ (data), el);
}

/**
 * Pinned runs' θ(t) overlaid, one colour each, degrees: `runs` are
 * [{label, t, y}] (the label goes into the legend); their times may differ.
 * @param {HTMLElement} el
 * @param {{label: string, t: number[], y: number[]}[]} runs
 * @param {string} what the curve drawn, for the y axis ("median θ")
 */
export function compareChart(el, runs, what) {
  el.replaceChildren();
  const data = uPlot.join(runs.map((r) => /** @type {uPlot.AlignedData} */ ([r.t, r.y])));
  /** @type {uPlot.Options} */
  const opts = {
    width: width(el),
    height: 300,
    scales: { x: { time: false } },
    axes: [{ label: 't, s' }, { label: `${what}, °` }],
    series: [
      { label: 't, s' },
      ...runs.map((r, i) => ({
        label: r.label,
        stroke: PALETTE[i % PALETTE.length],
        width: 2,
        spanGaps: true,
      })),
    ],
  };
  return new uPlot(opts, data, el);
}

/** The colour of a series as drawn (uPlot keeps it as a function). @param {uPlot} u @param {number} i */
function strokeOf(u, i) {
  const s = /** @type {any} */ (u.series[i]).stroke;
  return typeof s === 'function' ? s(u, i) : s || '#222';
}

/**
 * The chart `u` as a PNG: its canvas (axes, curves, marks), `title` above
 * and a legend of its shown series below, on white.
 * @param {uPlot} u
 * @param {string} title
 * @returns {Promise<Blob>}
 */
export function savePng(u, title) {
  const src = u.ctx.canvas;
  const r = src.width / u.width || 1;
  const line = 18 * r;
  const shown = u.series.map((s, i) => ({ s, i })).filter(({ s, i }) => i > 0 && s.show !== false);
  const head = title ? line * 1.5 : 0;
  const out = document.createElement('canvas');
  out.width = src.width;
  out.height = src.height + head + line * (shown.length + 0.5);
  const ctx = /** @type {CanvasRenderingContext2D} */ (out.getContext('2d'));
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = '#1b1f24';
  ctx.font = `600 ${13 * r}px system-ui, sans-serif`;
  if (title) ctx.fillText(title, 8 * r, line);
  ctx.drawImage(src, 0, head);
  ctx.font = `${12 * r}px system-ui, sans-serif`;
  shown.forEach(({ s, i }, k) => {
    const y = head + src.height + line * (k + 0.5);
    ctx.fillStyle = strokeOf(u, i);
    ctx.fillRect(8 * r, y + 4 * r, 18 * r, 4 * r);
    ctx.fillStyle = '#1b1f24';
    ctx.fillText(String(s.label ?? ''), 32 * r, y + 10 * r);
  });
  return new Promise((resolve, reject) =>
    out.toBlob(
      (b) => (b ? resolve(b) : reject(new Error('the PNG could not be made'))),
      'image/png',
    ),
  );
}

/**
 * A "Save PNG" button after `el` for the chart `chart()` returns (the
 * current one when clicked), downloaded as `file`; replaces an earlier
 * button of `el`.
 * @param {HTMLElement} el
 * @param {() => uPlot | null | undefined} chart
 * @param {string} file
 * @param {string} title
 */
export function saveButton(el, chart, file, title) {
  const id = `${el.id || 'chart'}-png`;
  document.getElementById(id)?.remove();
  const b = document.createElement('button');
  b.type = 'button';
  b.id = id;
  b.className = 'save-png';
  b.dataset.testid = id;
  b.textContent = 'Save PNG';
  b.setAttribute('aria-label', `Save the chart “${title}” as PNG`);
  b.addEventListener('click', async () => {
    const u = chart();
    if (!u) return;
    const blob = await savePng(u, title);
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = file;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });
  el.after(b);
  return b;
}

/**
 * The signal: |ω| and ωx, ωy, ωz, rad/s.
 * @param {HTMLElement} el
 * @param {{t: Float64Array, x: Float64Array, y: Float64Array, z: Float64Array, norm: Float64Array}} p the 'preview' answer
 */
export function signalChart(el, p) {
  el.replaceChildren();
  /** @type {uPlot.Options} */
  const opts = {
    width: width(el),
    height: 240,
    scales: { x: { time: false } },
    axes: [{ label: 't, s' }, { label: 'ω, rad/s' }],
    series: [
      { label: 't, s' },
      { label: '|ω|', stroke: '#222', width: 2 },
      { label: 'ωx', stroke: '#c0392b', width: 1 },
      { label: 'ωy', stroke: '#27ae60', width: 1 },
      { label: 'ωz', stroke: '#2980b9', width: 1 },
    ],
  };
  return new uPlot(opts, [p.t, p.norm, p.x, p.y, p.z], el);
}

/**
 * An imported recording's |ω| (rad/s) over t (s), its walking parts shaded
 * and the start of each steady stride marked (times in s).
 * @param {HTMLElement} el
 * @param {{t: Float64Array, norm: Float64Array, walking: number[][], strides: number[]}} p
 */
export function importChart(el, p) {
  el.replaceChildren();
  /** @param {uPlot} u */
  const marks = (u) => {
    const { ctx, bbox } = u;
    const x = (/** @type {number} */ t) => u.valToPos(t, 'x', true);
    ctx.save();
    ctx.fillStyle = 'rgba(39, 174, 96, 0.12)';
    for (const [a, b] of p.walking) ctx.fillRect(x(a), bbox.top, x(b) - x(a), bbox.height);
    ctx.strokeStyle = 'rgba(192, 57, 43, 0.7)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (const t of p.strides) {
      ctx.moveTo(Math.round(x(t)) + 0.5, bbox.top);
      ctx.lineTo(Math.round(x(t)) + 0.5, bbox.top + bbox.height);
    }
    ctx.stroke();
    ctx.restore();
  };
  /** @type {uPlot.Options} */
  const opts = {
    width: width(el),
    height: 180,
    scales: { x: { time: false } },
    axes: [{ label: 't, s' }, { label: '|ω|, rad/s' }],
    series: [{ label: 't, s' }, { label: '|ω|, rad/s', stroke: '#222', width: 1 }],
    legend: { show: false },
    hooks: { drawAxes: [marks] },
  };
  return new uPlot(opts, [p.t, p.norm], el);
}
/** Numbers the study charts' boxes (their PNG buttons' ids). */
let serial = 0;

const PALETTE = [
  '#1d4e89',
  '#c0392b',
  '#27ae60',
  '#8e44ad',
  '#d35400',
  '#16a085',
  '#7f8c8d',
  '#2c3e50',
];

/**
 * A study's curves on one x axis: `x` (ascending) and `series` [{label, y,
 * dash?, points?}] with `xLabel` and `yLabel` carrying their units; `logX`
 * for a logarithmic x axis. Missing values are null.
 * @param {HTMLElement} el
 * @param {{title?: string, x: number[], xLabel: string, yLabel: string, logX?: boolean, height?: number,
 *   series: {label: string, y: (number | null)[], dash?: boolean, points?: boolean, color?: string}[]}} chart
 */
export function xyChart(el, { title, x, xLabel, yLabel, series, logX = false, height = 280 }) {
  const box = document.createElement('div');
  box.className = 'chart';
  if (title) {
    const h = document.createElement('h4');
    h.textContent = title;
    el.append(h);
  }
  el.append(box);
  /** @type {uPlot.Options} */
  const opts = {
    width: width(el),
    height,
    scales: { x: logX ? { time: false, distr: 3 } : { time: false } },
    // tick labels with 3 significant digits (small levels such as 0.0008 rad/s stay distinct)
    axes: [
      {
        label: xLabel,
        values: (u, ticks) => ticks.map((v) => (v == null ? '' : String(Number(v.toPrecision(3))))),
      },
      { label: yLabel },
    ],
    series: [
      { label: xLabel },
      ...series.map((s, i) => ({
        label: s.label,
        stroke: s.color || PALETTE[i % PALETTE.length],
        width: s.dash ? 1 : 2,
        dash: s.dash ? [6, 4] : undefined,
        points: { show: s.points !== false, size: 5 },
        spanGaps: true,
      })),
    ],
  };
  const u = new uPlot(opts, [x, ...series.map((s) => s.y)], box);
  const name = (title || yLabel)
    .replace(/[^\w.-]+/g, '-')
    .replace(/^-|-$/g, '')
    .toLowerCase();
  box.id = `xy-${++serial}`;
  saveButton(box, () => u, `gyrodrift-${name}.png`, title || yLabel);
  return u;
}

/**
 * A horizontal bar chart as SVG (scales with its box, so it fits a narrow
 * screen): per row its `label` and one bar per series (`values[i]`), the
 * value axis from 0 with ticks and `axisLabel` (say the unit).
 * @param {HTMLElement} el
 * @param {{label: string, values: number[]}[]} rows
 * @param {{series: string[], axisLabel: string}} options
 */
export function barChart(el, rows, { series, axisLabel }) {
  const NS = 'http://www.w3.org/2000/svg';
  const colors = ['#1f77b4', '#d35400', '#8e44ad'];
  const W = Math.max(320, Math.min(800, el.clientWidth || 600)); // px: text stays 12 px on a phone
  const left = 100;
  const right = 20;
  const barH = 12;
  const rowH = series.length * barH + 12;
  const top = 24;
  const H = top + rows.length * rowH + 44;
  const max = Math.max(...rows.flatMap((r) => r.values).filter(Number.isFinite), 0) || 1;
  const x = (/** @type {number} */ v) => left + ((W - left - right) * v) / max;
  /** @param {string} tag @param {Record<string, string | number>} attrs @param {string} [text] */
  const node = (tag, attrs, text) => {
    const e = document.createElementNS(NS, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const svg = node('svg', {
    viewBox: `0 0 ${W} ${H}`,
    width: '100%',
    role: 'img',
    'font-family': 'system-ui, sans-serif',
    'font-size': 12,
  });
  svg.append(node('title', {}, axisLabel));
  series.forEach((s, k) => {
    svg.append(node('rect', { x: left + 80 * k, y: 6, width: 10, height: 10, fill: colors[k] }));
    svg.append(node('text', { x: left + 80 * k + 14, y: 15 }, s));
  });
  rows.forEach((r, i) => {
    const y0 = top + i * rowH;
    svg.append(node('text', { x: left - 6, y: y0 + rowH / 2, 'text-anchor': 'end' }, r.label));
    r.values.forEach((v, k) => {
      svg.append(
        node('rect', {
          x: left,
          y: y0 + 4 + k * barH,
          width: Math.max(0, x(v) - left),
          height: barH - 2,
          fill: colors[k],
          'data-value': v,
        }),
      );
    });
  });
  const axisY = top + rows.length * rowH + 4;
  svg.append(node('line', { x1: left, x2: W - right, y1: axisY, y2: axisY, stroke: '#333' }));
  const step = 10 ** Math.floor(Math.log10(max / 4));
  const tick = [1, 2, 5, 10].map((m) => m * step).find((t) => max / t <= 6) ?? step * 10;
  for (let v = 0; v <= max * 1.0001; v += tick) {
    svg.append(node('line', { x1: x(v), x2: x(v), y1: axisY, y2: axisY + 4, stroke: '#333' }));
    svg.append(
      node(
        'text',
        { x: x(v), y: axisY + 16, 'text-anchor': 'middle' },
        String(Number(v.toPrecision(3))),
      ),
    );
  }
  svg.append(
    node('text', { x: (left + W - right) / 2, y: axisY + 34, 'text-anchor': 'middle' }, axisLabel),
  );
  el.replaceChildren(svg);
}
