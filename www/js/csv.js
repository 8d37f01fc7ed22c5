// CSV recordings: pick or drop a file, inspect it in a worker (the core's
// importer: columns, units, rate), preview, overrides, and the scenario's
// signal source.
let loaded = null;

/** The inspected recording, or null. */
export function current() {
  return loaded;
}

/** The scenario's signal for the loaded recording and the overrides in `s`. */
export function source(c, s) {
  return c.source(s);
}

/** Wires the file input and the drop zone. */
export function wire({ onError }) {
  const input = document.querySelector('[data-testid=csv-input]');
  const unavailable = () => onError('CSV recordings are not supported by this build yet');
  input.addEventListener('change', () => input.files[0] && unavailable());
  const drop = document.getElementById('drop');
  drop.addEventListener('dragover', (e) => e.preventDefault());
  drop.addEventListener('drop', (e) => { e.preventDefault(); unavailable(); });
}
