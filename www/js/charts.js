// Charts drawn with uPlot (vendored in www/vendor/uplot, MIT): θ(t) with its
// 5–95 % band, and the reference signal's |ω| and components.
import uPlot from '../vendor/uplot/uPlot.esm.js';

function width(el) {
  return Math.max(320, Math.floor(el.clientWidth || el.parentElement.clientWidth || 800));
}

/** θ(t) of one part: mean over runs and the p5–p95 band, degrees. */
export function thetaChart(el, curve, name) {
  el.replaceChildren();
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

/** The signal: |ω| and ωx, ωy, ωz, rad/s. */
export function signalChart(el, p) {
  el.replaceChildren();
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
