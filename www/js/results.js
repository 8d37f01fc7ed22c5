// @ts-check
// The calculator's answer, as the core computes it (core.js: headline,
// crossings) and the summaries hold it: the headline sentence, each error
// type's share of the combined error as a bar, the warnings of θ passing
// 90° or wrapping at 180°, the table, and when θ(t) first reaches the
// threshold. Every number shown is rounded to 3 significant digits and
// carries its full value in data-value (form.js numberSpan).
//
//   plan.parts + summaries ─ core.headline ─► #headline (sentence) + #shares (bar)
//   summaries[i].warnings  ─► #warnings
//   summaries[i].curve + threshold ─ core.crossings ─► #threshold-time (and the chart's marks)
//   summaries[i].tilt, .heading (with a vertical) ─► #tilt-table, #tilt-curve

import * as core from './core.js';
import { $, numberSpan, sig3 } from './form.js';

/**
 * @typedef {import('./pool.js').Plan} Plan
 * @typedef {{kind: string, name: string}} Part
 */

/** The kinds' colours in the shares bar and the compare chart's legend. @type {Record<string, string>} */
const COLOURS = {
  residual_bias: '#1d4e89',
  scale_factor: '#27ae60',
  white_noise: '#d35400',
  bias_instability: '#8e44ad',
  measurement_stage: '#7f8c8d',
};

/**
 * The headline of a run: its parts (plan order) and their summaries.
 * @param {Plan} plan
 * @param {any[]} summaries
 */
export function headlineOf(plan, summaries) {
  return core.headline(
    plan.parts.map((p, i) => ({ kind: p.kind, summary: summaries[i] })),
    plan.scenario,
  );
}

/**
 * Shows the headline sentence in `el`: words as text, numbers as spans
 * with their full value (data-testid headline-median, headline-p95, …).
 * @param {HTMLElement} el
 * @param {import('./core.js').Headline} h
 */
export function showHeadline(el, h) {
  el.replaceChildren(
    ...h.sentence.map((p) =>
      'text' in p
        ? document.createTextNode(p.text)
        : numberSpan(p.value, p.unit, `headline-${p.what}`),
    ),
  );
}

/**
 * The segments of headline `h`'s shares bar as the core orders them
 * (largest first; the measurement stage only when it adds anything), each
 * with its colour key (a kind's field, or `measurement_stage`) and its
 * name for a legend.
 * @param {import('./core.js').Headline} h
 * @returns {{key: string, part: string, name: string, share: number}[]}
 */
export function shareSegments(h) {
  return h.segments.map((s) => ({
    key: s.kind ?? 'measurement_stage',
    part: s.part,
    name: s.stage.length ? `${s.name} (${s.stage.join(', ')})` : s.name,
    share: s.share,
  }));
}

/**
 * Each type's mean-square share of the combined final error (and the
 * measurement stage's) as one bar of segments, with a legend; hidden when
 * there are fewer than two.
 * @param {HTMLElement} el
 * @param {import('./core.js').Headline} h
 */
export function showShares(el, h) {
  const segs = shareSegments(h);
  el.hidden = segs.length < 2;
  if (el.hidden) return el.replaceChildren();
  const bar = document.createElement('div');
  bar.className = 'share-bar';
  bar.setAttribute('role', 'img');
  const legend = document.createElement('ul');
  legend.className = 'share-legend';
  const words = [];
  for (const s of segs) {
    const pct = 100 * s.share;
    const seg = document.createElement('span');
    seg.style.width = `${pct}%`;
    seg.style.background = COLOURS[s.key] ?? '#7f8c8d';
    seg.dataset.value = String(s.share);
    seg.dataset.kind = s.key;
    bar.append(seg);
    const li = document.createElement('li');
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = seg.style.background;
    li.append(sw, `${s.name} `, numberSpan(pct, '%'));
    legend.append(li);
    words.push(`${s.name} ${sig3(pct)} %`);
  }
  bar.setAttribute('aria-label', `share of the final error: ${words.join(', ')}`);
  const caption = document.createElement('p');
  caption.className = 'help';
  caption.textContent =
    'Share of the combined final error: each type alone on an ideal measurement' +
    (h.measurement_stage ? ' and the measurement stage alone (no error type)' : '') +
    ', its mean square E[θ²] at the end over the sum of all of them (for independent errors the mean squares add, so the shares sum to 100 %).';
  el.replaceChildren(bar, legend, caption);
}

/**
 * The warnings of every part (θ past 90°, θ near 180°), each under its
 * part's name; hidden when none.
 * @param {HTMLElement} el
 * @param {Part[]} parts
 * @param {any[]} summaries
 */
export function showWarnings(el, parts, summaries) {
  const items = parts.flatMap((p, i) =>
    summaries[i].warnings.map((/** @type {string} */ w) => {
      const li = document.createElement('li');
      li.textContent = `${p.name}: ${w}`;
      li.dataset.kind = p.kind;
      return li;
    }),
  );
  el.replaceChildren(...items);
  el.hidden = items.length === 0;
}

/** @type {Record<string, string>} */
const TESTID = {
  rb: 'rms-mean-rb',
  sf: 'rms-mean-sf',
  wn: 'rms-mean-wn',
  bi: 'rms-mean-bi',
  ms: 'rms-mean-ms',
  combined: 'rms-mean-combined',
};

/**
 * The results table: per part, runs, RMS mean ± SD, RMS p5–p95, final and
 * max mean ± SD (degrees, 3 significant digits, full values in data-value).
 * @param {HTMLTableSectionElement} tbody
 * @param {Part[]} parts
 * @param {any[]} summaries
 */
export function showTable(tbody, parts, summaries) {
  tbody.replaceChildren(
    ...parts.map((p, i) => {
      const s = summaries[i];
      const tr = document.createElement('tr');
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = p.name;
      /** @param {(Node | string)[]} content @param {number} [value] @param {string} [testid] */
      const cell = (content, value, testid) => {
        const td = document.createElement('td');
        td.append(...content);
        if (value !== undefined) td.dataset.value = String(value);
        if (testid) td.dataset.testid = testid;
        return td;
      };
      /** @param {{mean: number, sd: number}} st */
      const pm = (st) => [numberSpan(st.mean), ' ± ', numberSpan(st.sd)];
      tr.append(
        th,
        cell([String(s.runs)], s.runs),
        cell([numberSpan(s.rms_deg.mean)], s.rms_deg.mean, TESTID[p.kind]),
        cell([numberSpan(s.rms_deg.sd)], s.rms_deg.sd),
        cell([numberSpan(s.rms_deg.p5), ' – ', numberSpan(s.rms_deg.p95)]),
        cell(pm(s.final_deg)),
        cell(pm(s.max_deg)),
      );
      return tr;
    }),
  );
}

/** The parts of θ the split shows, as the summaries name them. */
const SPLIT = /** @type {const} */ (['tilt', 'heading']);

/**
 * The tilt and heading of every part (summaries with a vertical): per part
 * and angle, the final median and p95, the RMS mean and the max mean
 * (degrees, full values in data-value; data-testid
 * `ANGLE-WHAT-KIND`, e.g. heading-final-p50-combined). Hidden when the
 * summaries carry no split.
 * @param {HTMLElement} section
 * @param {HTMLTableSectionElement} tbody
 * @param {Part[]} parts
 * @param {any[]} summaries
 */
export function showTiltHeading(section, tbody, parts, summaries) {
  section.hidden = !summaries.every((s) => s.tilt && s.heading);
  if (section.hidden) return tbody.replaceChildren();
  tbody.replaceChildren(
    ...parts.flatMap((p, i) =>
      SPLIT.map((angle, k) => {
        const s = summaries[i][angle];
        const tr = document.createElement('tr');
        tr.dataset.kind = p.kind;
        if (k === 0) {
          const th = document.createElement('th');
          th.scope = 'row';
          th.rowSpan = SPLIT.length;
          th.textContent = p.name;
          tr.append(th);
        }
        /** @param {number} v @param {string} what */
        const cell = (v, what) => {
          const td = document.createElement('td');
          td.append(numberSpan(v, '°', `${angle}-${what}-${p.kind}`));
          return td;
        };
        tr.append(
          Object.assign(document.createElement('td'), { textContent: angle }),
          cell(s.final_deg.p50, 'final-p50'),
          cell(s.final_deg.p95, 'final-p95'),
          cell(s.rms_deg.mean, 'rms-mean'),
          cell(s.max_deg.mean, 'max-mean'),
        );
        return tr;
      }),
    ),
  );
}

/** Rows of the tilt-and-heading curve table: every tenth of the curve's points and the last. */
const CURVE_ROWS = 10;

/**
 * θ, tilt and heading of one part's summary `s` over time at about
 * CURVE_ROWS + 1 of its curve points (the first, every tenth, the last):
 * time, θ median, tilt median and p95, heading median and p95 (degrees;
 * data-value the full value, data-index the curve point).
 * @param {HTMLTableSectionElement} tbody
 * @param {any} s
 */
export function showTiltCurve(tbody, s) {
  if (!s.tilt || !s.heading) return tbody.replaceChildren();
  const n = s.curve.t.length;
  const rows = [
    ...new Set(
      Array.from({ length: CURVE_ROWS + 1 }, (_, j) => Math.round((j * (n - 1)) / CURVE_ROWS)),
    ),
  ];
  tbody.replaceChildren(
    ...rows.map((j) => {
      const tr = document.createElement('tr');
      tr.dataset.index = String(j);
      /** @param {number} v @param {string} unit */
      const cell = (v, unit) => {
        const td = document.createElement('td');
        td.append(numberSpan(v, unit));
        return td;
      };
      tr.append(
        cell(s.curve.t[j], 's'),
        cell(s.curve.p50_deg[j], '°'),
        cell(s.tilt.curve.p50_deg[j], '°'),
        cell(s.tilt.curve.p95_deg[j], '°'),
        cell(s.heading.curve.p50_deg[j], '°'),
        cell(s.heading.curve.p95_deg[j], '°'),
      );
      return tr;
    }),
  );
}

/**
 * The first crossings of `deg` by `curve` (null without a threshold).
 * @param {any} curve
 * @param {number} deg NaN: none
 * @returns {import('./core.js').Crossings | null}
 */
export function crossingsOf(curve, deg) {
  return Number.isFinite(deg) && deg > 0 ? core.crossings(curve, deg) : null;
}

/**
 * Says when the mean, median and p95 of θ(t) of part `name` first reach
 * the threshold, or that they do not within `duration` (s).
 * @param {HTMLElement} el
 * @param {import('./core.js').Crossings | null} c
 * @param {string} name
 * @param {number} duration
 */
export function showCrossings(el, c, name, duration) {
  if (!c) {
    el.replaceChildren('Set a threshold θ in Settings to see when θ(t) first reaches it.');
    return;
  }
  /** @param {string} what @param {number | null} t @param {string} id */
  const at = (what, t, id) => {
    const span = document.createElement('span');
    span.dataset.testid = `threshold-${id}`;
    if (t === null) {
      span.dataset.value = '';
      span.append(`${what} not within the duration (${sig3(duration)} s)`);
    } else {
      span.dataset.value = String(t);
      span.append(`${what} at `, numberSpan(t, 's'));
    }
    return span;
  };
  el.replaceChildren(
    `${name}: θ first reaches `,
    numberSpan(c.threshold_deg, '°'),
    ' — ',
    at('mean', c.mean_s, 'mean'),
    ', ',
    at('median', c.median_s, 'median'),
    ', ',
    at('p95', c.p95_s, 'p95'),
    ' (linear between curve points).',
  );
}

/** Moves the keyboard focus to the results' heading (after a run). */
export function focusResults() {
  $('h-results').focus();
}
