// @ts-check
// Every run of this page session, kept in a list labelled by its signal
// and its device or spec; pinned runs are shown side by side: a table of
// their headline numbers and their median θ(t) (combined part) overlaid,
// one colour each, with a legend. Nothing leaves the page; a reload
// starts a new session.
//
//   app.js run ─ add(result) ─► runs[] ─► #runs-list (pin checkboxes)
//   pinned ─► #compare-table + compareChart(#chart-compare)

import * as core from './core.js';
import { compareChart, saveButton } from './charts.js';
import { $, byId, fmt, numberSpan, sampleCount } from './form.js';
import { shareSegments } from './results.js';

/**
 * One kept run.
 * @typedef {{id: number, label: string, headline: import('./core.js').Headline, summaries: any[],
 *   plan: import('./pool.js').Plan, pinned: boolean}} Kept
 */

/** @type {Kept[]} */
const runs = [];
/** @type {import('../vendor/uplot/uPlot.esm.js').default | null} */
let chart = null;

/**
 * What a run's scenario is, in a few words: its signal and its device,
 * spec or error types.
 * @param {Record<string, any>} sc
 * @param {import('./pool.js').Plan} plan
 */
export function describe(sc, plan) {
  const s = sc.signal;
  const signal = s.gait
    ? `gait:${s.gait.model}`
    : s.constant
      ? `constant ω (${s.constant.omega.map((/** @type {number} */ w) => fmt(w)).join(', ')}) rad/s`
      : s.samples
        ? `recording (${sampleCount(s.samples.omega)} samples)`
        : 'signal';
  const n = sc.noise || {};
  const preset = n.device && core.meta().presets.find((p) => p.id === n.device);
  const noise = preset
    ? `${preset.name}${n.calibration === 'uncalibrated' ? ', uncalibrated' : ''}${n.spec ? ', figures changed' : ''}`
    : n.spec
      ? 'own datasheet figures'
      : `${plan.parts
          .filter((p) => p.kind !== 'combined')
          .map((p) => p.kind)
          .join('+')} (simulation units)`;
  return `${signal} · ${noise} · ${fmt(plan.duration)} s at ${fmt(plan.fs)} Hz · seed ${sc.seed}`;
}

/**
 * Keeps a finished run in the session's list.
 * @param {{scenario: Record<string, any>, plan: import('./pool.js').Plan, summaries: any[]}} r
 * @param {import('./core.js').Headline} headline
 */
export function add(r, headline) {
  const id = runs.length + 1;
  runs.push({
    id,
    label: `#${id} ${describe(r.scenario, r.plan)}`,
    headline,
    summaries: r.summaries,
    plan: r.plan,
    pinned: false,
  });
  show();
}

/** The kept runs (for tests). */
export const kept = () => runs;

function show() {
  $('runs-list').replaceChildren(
    ...runs.map((k) => {
      const li = document.createElement('li');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = k.pinned;
      box.dataset.testid = `pin-${k.id}`;
      box.addEventListener('change', () => {
        k.pinned = box.checked;
        showPinned();
      });
      const label = document.createElement('label');
      label.append(box, ` pin ${k.label} — `, k.headline.text);
      li.append(label);
      return li;
    }),
  );
  showPinned();
}

/** The combined part (or the only part) of a kept run: its index. @param {Kept} k */
const mainPart = (k) => {
  const i = k.plan.parts.findIndex((p) => p.kind === 'combined');
  return i >= 0 ? i : k.plan.parts.length - 1;
};

function showPinned() {
  const pinned = runs.filter((k) => k.pinned);
  $('compare-pinned').hidden = pinned.length === 0;
  const tbody = byId('compare-table', HTMLTableElement).tBodies[0];
  tbody.replaceChildren(
    ...pinned.map((k) => {
      const s = k.summaries[mainPart(k)];
      const tr = document.createElement('tr');
      tr.dataset.testid = `compare-row-${k.id}`;
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = k.label;
      const td = (/** @type {Node | string} */ c, /** @type {string} */ testid) => {
        const e = document.createElement('td');
        e.append(c);
        e.dataset.testid = testid;
        return e;
      };
      const top = shareSegments(k.headline)[0];
      const share = document.createElement('span');
      if (top) share.append(`${top.name} `, numberSpan(100 * top.share, '%'));
      else share.append('—');
      tr.append(
        th,
        td(numberSpan(k.headline.median_deg), 'compare-median'),
        td(numberSpan(k.headline.p95_deg), 'compare-p95'),
        td(numberSpan(s.rms_deg.mean), 'compare-rms'),
        td(share, 'compare-share'),
      );
      return tr;
    }),
  );
  if (chart) chart.destroy();
  chart = null;
  if (!pinned.length) return;
  const el = $('chart-compare');
  chart = compareChart(
    el,
    pinned.map((k) => {
      const c = k.summaries[mainPart(k)].curve;
      return { label: k.label, t: c.t, y: c.p50_deg };
    }),
    'median θ',
  );
  saveButton(el, () => chart, 'gyrodrift-compare.png', 'median θ(t) of the pinned runs');
}

/** Redraws the pinned runs' chart at the page's width. */
export function redraw() {
  if (runs.some((k) => k.pinned)) showPinned();
}
