#!/usr/bin/env python3
"""Reference values for tests/allan.rs, computed with allantools.

Writes tests/fixtures/allan/rate.txt (a synthetic gyro axis, rad/s, one sample per
line at 100 Hz: white rate noise + a rate random walk + a constant bias, numpy seed 5)
and tests/fixtures/allan/oadev_reference.json: allantools' overlapping ADEV
(`oadev`, data_type="freq") on the octave grid, its `edf_simple` for every noise
type alpha and `confidence_interval` at 68.3 %.

    pip install allantools numpy scipy
    python3 scripts/allantools_reference.py
The Rust tests read the files; they never run Python.
"""
import json
import os

import allantools
import numpy as np

FS = 100.0
N = 4096
CI = 0.683

here = os.path.join(os.path.dirname(__file__), "..", "tests", "fixtures", "allan")
os.makedirs(here, exist_ok=True)
rng = np.random.default_rng(5)
rate = 0.02 + 0.01 * rng.standard_normal(N) + np.cumsum(2e-4 * rng.standard_normal(N))
with open(os.path.join(here, "rate.txt"), "w") as f:
    f.write("# synthetic gyro axis, rad/s, 100 Hz; scripts/allantools_reference.py\n")
    for v in rate:
        f.write(repr(float(v)) + "\n")
# Read back exactly what the Rust test reads.
rate = np.loadtxt(os.path.join(here, "rate.txt"))

ms = [2 ** k for k in range(20) if 2 ** (k + 1) <= N - 1]  # at least 2 second differences
taus = np.array(ms) / FS
t2, ad, ade, ns = allantools.oadev(rate, rate=FS, data_type="freq", taus=taus)
n_phase = N + 1
edf = {}
ci = {}
for alpha in [2, 1, 0, -1, -2]:
    e = [float(allantools.edf_simple(n_phase, m, alpha)) for m in ms]
    edf[str(alpha)] = e
    ci[str(alpha)] = [list(map(float, allantools.confidence_interval(d, max(x, 1.0), ci=CI))) for d, x in zip(ad, e)]
out = {
    "generator": "scripts/allantools_reference.py",
    "allantools_version": allantools.__version__,
    "fs": FS,
    "samples": N,
    "confidence": CI,
    "m": ms,
    "tau": [float(t) for t in t2],
    "oadev": [float(a) for a in ad],
    "n": [int(n) for n in ns],
    "edf_simple": edf,
    "confidence_interval": ci,
}
with open(os.path.join(here, "oadev_reference.json"), "w") as f:
    json.dump(out, f, indent=1)
print("wrote", len(ms), "taus")
