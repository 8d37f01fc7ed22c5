#!/usr/bin/env python3
"""Reference values for tests/allan.rs, computed with allantools.

Writes tests/fixtures/allan/rate.txt (a synthetic gyro axis, rad/s, one sample per
line at 100 Hz: white rate noise + a rate random walk + a constant bias, numpy seed 5)
and tests/fixtures/allan/oadev_reference.json: allantools' overlapping ADEV
(`oadev`, data_type="freq") on the octave grid, its `edf_simple` and
`edf_greenhall` (overlapping, unmodified) for every noise type alpha with
`confidence_interval` at 68.3 % from each, `autocorr_noise_id` (lag-1
ACF, Riley & Greenhall) of the phase x_k = sum (y - mean y)/fs, x_0 = 0 (what
gyrodrift identifies on) at each m with at least 30 decimated points, and
scipy's chi-square quantiles `chi2_ppf` at the edfs the intervals meet.

    pip install allantools numpy scipy
    python3 scripts/allantools_reference.py
The Rust tests read the files; they never run Python.
"""
import json
import os

import allantools
import numpy as np
import scipy.stats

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
edf_g = {}
ci_g = {}
for alpha in [2, 1, 0, -1, -2]:
    e = [float(allantools.edf_simple(n_phase, m, alpha)) for m in ms]
    edf[str(alpha)] = e
    ci[str(alpha)] = [list(map(float, allantools.confidence_interval(d, max(x, 1.0), ci=CI))) for d, x in zip(ad, e)]
    g = [float(allantools.edf_greenhall(alpha=alpha, d=2, m=m, N=n_phase, overlapping=True, modified=False))
         for m in ms]
    edf_g[str(alpha)] = g
    ci_g[str(alpha)] = [list(map(float, allantools.confidence_interval(d, x, ci=CI))) for d, x in zip(ad, g)]
phase = np.concatenate([[0.0], np.cumsum(rate - rate.mean()) / FS])
noise_id = [int(allantools.autocorr_noise_id(phase, m, data_type="phase")[0]) if len(phase[::m]) >= 30 else None
            for m in ms]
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
    "edf_greenhall": edf_g,
    "confidence_interval_greenhall": ci_g,
    "autocorr_noise_id": noise_id,
    # scipy's chi-square quantiles, for allan::chi_square_quantile
    "chi2_ppf": [{"nu": nu, "p": p, "q": float(scipy.stats.chi2.ppf(p, nu))}
                 for nu in [0.7, 1.0, 2.5, 8.9, 41.86, 297.4751420225555, 3204.99, 124054.2, 2.5e6]
                 for p in [0.025, 0.1585, 0.8415, 0.975]],
}
with open(os.path.join(here, "oadev_reference.json"), "w") as f:
    json.dump(out, f, indent=1)
print("wrote", len(ms), "taus")
