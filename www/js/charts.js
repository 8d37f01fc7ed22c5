// @ts-check
// Charts drawn with uPlot (vendored in www/vendor/uplot, MIT): θ(t) with its
// 5–95 % band, the reference signal's |ω| and components, and an imported
// recording's |ω| with its walking parts and strides marked.
import uPlot from '../vendor/uplot/uPlot.esm.js';

/** @param {HTMLElement} el */
function width(el) {
  return Math.max(320, Math.floor(el.clientWidth || el.parentElement?.clientWidth || 800));
}

/**
 * θ(t) of one part: mean over runs and the p5–p95 band, degrees.
 * @param {HTMLElement} el
 * @param {{t: number[], mean_deg: number[], p5_deg: number[], p95_deg: number[]}} curve
 * @param {string} name
 */
export function thetaChart(el, curve, name) {
  el.replaceChildren();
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
    ],
    bands: [{ series: [3, 1], fill: 'rgba(29, 78, 137, 0.15)' }],
  };
  return new uPlot(opts, [curve.t, curve.p5_deg, curve.mean_deg, curve.p95_deg], el);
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
  return new uPlot(opts, [x, ...series.map((s) => s.y)], box);
}
