// Form helpers shared by the calculator (app.js) and the study page
// (study.js): the state of every named input (what the share link in the
// URL's fragment carries), reading a number with an error that names the
// field, downloads, and a run with a progress bar, status line and ETA.
//
//   <form> ─ state(form) ─► {name: value}  (radios: the checked value; checkboxes: '1' / '0')
//   {name: value} ─ applyState(form, s) ─► <form>

/** The named inputs of `form` (file inputs excluded: a file cannot be restored). */
const els = (form) => Array.from(form.elements).filter((e) => e.name && e.type !== 'file');

/** Every named input's value. */
export function state(form) {
  const s = {};
  for (const e of els(form)) {
    if (e.type === 'radio') { if (e.checked) s[e.name] = e.value; }
    else if (e.type === 'checkbox') s[e.name] = e.checked ? '1' : '0';
    else s[e.name] = e.value;
  }
  return s;
}

/** Sets the inputs named in `s`. */
export function applyState(form, s) {
  for (const e of els(form)) {
    if (!(e.name in s)) continue;
    if (e.type === 'radio') e.checked = e.value === s[e.name];
    else if (e.type === 'checkbox') e.checked = s[e.name] === '1';
    else e.value = s[e.name];
  }
}

/** A bad input: the message names the field and says what was expected. */
export class InputError extends Error {}

/** The number in input `name` (described as `what` in errors), checked; marks the field invalid otherwise. */
export function num(form, name, what, { min = -Infinity, positive = false, integer = false } = {}) {
  const e = form.elements[name];
  const v = e.valueAsNumber;
  const fail = (why) => {
    e.setAttribute('aria-invalid', 'true');
    throw new InputError(`${what}: ${why} (got "${e.value}")`);
  };
  e.removeAttribute('aria-invalid');
  if (!Number.isFinite(v)) fail('enter a number');
  if (positive && !(v > 0)) fail('must be > 0');
  if (v < min) fail(`must be ≥ ${min}`);
  if (integer && !Number.isSafeInteger(v)) fail('must be a whole number');
  return v;
}

/** Offers `text` as a file download named `name`. */
export function download(name, type, text) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** Seconds as an ETA: '< 1 s', '4.2 s', '37 s'; '…' while unknown. */
export const eta = (s) => (!Number.isFinite(s) ? '…' : s < 1 ? '< 1 s' : `${s.toFixed(s < 10 ? 1 : 0)} s`);

/**
 * Runs `work(progress)` with the page's progress bar and status line:
 * `progress(done, total, detail)` shows "P % detail · elapsed · ETA"; a
 * cancel (the pool rejects with 'cancelled') or a failure is shown, not
 * thrown. Returns {out, seconds}, or null when cancelled or failed.
 * `ui`: {bar, status, setBusy, setError, start} (start: the first status text).
 */
export async function withProgress(ui, work) {
  ui.setError('');
  ui.setBusy(true);
  ui.bar.value = 0;
  ui.status.textContent = ui.start || 'starting…';
  const t0 = performance.now();
  const progress = (done, total, detail = '') => {
    ui.bar.value = total > 0 ? done / total : 0;
    const el = (performance.now() - t0) / 1000;
    ui.status.textContent = `${Math.round((100 * done) / total)} %${detail} · ${el.toFixed(1)} s · ETA ${eta(done > 0 ? (el * (total - done)) / done : NaN)}`;
  };
  try {
    const out = await work(progress);
    ui.bar.value = 1;
    return { out, seconds: (performance.now() - t0) / 1000 };
  } catch (e) {
    if (e.message === 'cancelled') ui.status.textContent = 'cancelled';
    else { ui.status.textContent = 'failed'; ui.setError(e.message); }
    return null;
  } finally {
    ui.setBusy(false);
  }
}
