#!/usr/bin/env python3
"""Reference values for src/stats/ from scipy.stats (and numpy.polyfit).

Writes tests/fixtures/scipy/*.json: each case holds its input data and the
values scipy computes, so the Rust tests (tests/stats_scipy.rs) compare to
1e-6 without needing Python. Inputs come from numpy's PCG64 generator with
fixed seeds, rounded to a few decimals (rounding also creates the ties the
rank tests must handle).

    pip install scipy numpy && python3 scripts/scipy_reference.py

With `--paper DIR` it reads instead the output of a `gyrodrift reproduce`
run in DIR (findings.json and the per-run samples_<id>.csv) and writes
DIR/scipy.json: scipy's statistic and p of every test of the findings, on
those samples (tests/reproduce_cli.rs compares):

    gyrodrift reproduce --out tests/fixtures/paper50 --runs 50
    python3 scripts/scipy_reference.py --paper tests/fixtures/paper50
"""
import json
import os

import numpy as np
import scipy
from scipy import stats

OUT = os.path.join(os.path.dirname(__file__), "..", "tests", "fixtures", "scipy")


def rng(seed):
    return np.random.default_rng(seed)


def dump(name, cases):
    os.makedirs(OUT, exist_ok=True)
    doc = {"generator": "scripts/scipy_reference.py", "scipy": scipy.__version__,
           "numpy": np.__version__, "cases": cases}
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def samples():
    """Named samples of several sizes and shapes."""
    r = rng(20150923)
    out = []
    for n in [3, 4, 5, 6, 7, 11, 12, 20, 37, 100, 500]:
        out.append((f"normal_{n}", np.round(r.normal(2.0, 0.5, n), 6)))
    for n in [8, 30, 500]:
        out.append((f"exponential_{n}", np.round(r.exponential(1.0, n), 6)))
    out.append(("uniform_50", np.round(r.uniform(-1, 1, 50), 6)))
    out.append(("ties_40", np.round(r.normal(0, 1, 40), 1)))
    return out


def shapiro():
    cases = []
    for name, x in samples():
        res = stats.shapiro(x)
        cases.append({"name": name, "x": x.tolist(), "w": float(res.statistic), "p": float(res.pvalue)})
    dump("shapiro", cases)


def two_sample_pairs():
    r = rng(6)
    pairs = []
    pairs.append(("normal_20_25", np.round(r.normal(0, 1, 20), 4), np.round(r.normal(0.5, 1.5, 25), 4)))
    pairs.append(("ties_30_40", np.round(r.normal(0, 1, 30), 0), np.round(r.normal(0.4, 1, 40), 0)))
    pairs.append(("ties_9_12", np.round(r.normal(0, 1, 9), 1), np.round(r.normal(0.3, 1, 12), 1)))
    pairs.append(("runs_500_500", np.round(r.normal(7.9, 0.3, 500), 3), np.round(r.normal(7.95, 0.35, 500), 3)))
    pairs.append(("skew_50_60", np.round(r.exponential(1, 50), 3), np.round(r.exponential(1.3, 60), 3)))
    return pairs


def mannwhitney():
    cases = []
    for name, x, y in two_sample_pairs():
        res = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic", use_continuity=True)
        auto = stats.mannwhitneyu(x, y, alternative="two-sided")  # scipy's default method='auto'
        cases.append({"name": name, "x": x.tolist(), "y": y.tolist(), "u": float(res.statistic),
                      "p": float(res.pvalue), "p_default_method": float(auto.pvalue)})
    dump("mannwhitneyu", cases)


def ttests():
    cases = []
    for name, x, y in two_sample_pairs():
        s = stats.ttest_ind(x, y, equal_var=True)
        w = stats.ttest_ind(x, y, equal_var=False)
        cases.append({"name": name, "x": x.tolist(), "y": y.tolist(),
                      "student_t": float(s.statistic), "student_p": float(s.pvalue), "student_df": float(s.df),
                      "welch_t": float(w.statistic), "welch_p": float(w.pvalue), "welch_df": float(w.df)})
    dump("ttest", cases)


def groups_cases():
    r = rng(11)
    out = []
    out.append(("three_normal", [np.round(r.normal(m, 1, n), 4) for m, n in [(0, 15), (0.5, 20), (1.0, 18)]]))
    out.append(("four_ties", [np.round(r.normal(m, 1, n), 0) for m, n in [(0, 25), (0.2, 30), (0.8, 22), (0.1, 28)]]))
    out.append(("two_groups", [np.round(r.normal(m, 2, n), 3) for m, n in [(1, 40), (1.5, 35)]]))
    out.append(("five_skew", [np.round(r.exponential(s, 30), 3) for s in [1, 1.1, 1.5, 0.9, 2.0]]))
    return out


def kruskal_anova():
    kc, ac, bc = [], [], []
    for name, groups in groups_cases():
        h = stats.kruskal(*groups)
        f = stats.f_oneway(*groups)
        g = [x.tolist() for x in groups]
        kc.append({"name": name, "groups": g, "h": float(h.statistic), "p": float(h.pvalue)})
        ac.append({"name": name, "groups": g, "f": float(f.statistic), "p": float(f.pvalue)})
        # Bonferroni post hoc: every pair, each with Mann-Whitney U (asymptotic) and Welch t;
        # adjusted p = min(1, m * p) with m the number of pairs.
        pairs = []
        k = len(groups)
        m = k * (k - 1) // 2
        for i in range(k):
            for j in range(i + 1, k):
                pu = stats.mannwhitneyu(groups[i], groups[j], method="asymptotic").pvalue
                pt = stats.ttest_ind(groups[i], groups[j], equal_var=False).pvalue
                pairs.append({"i": i, "j": j, "mann_whitney_p": float(pu), "mann_whitney_p_adjusted": float(min(1.0, m * pu)),
                              "welch_p": float(pt), "welch_p_adjusted": float(min(1.0, m * pt))})
        bc.append({"name": name, "groups": g, "pairs": pairs})
    dump("kruskal", kc)
    dump("anova", ac)
    dump("bonferroni", bc)


def polyfit():
    r = rng(3)
    cases = []
    x = np.linspace(-0.004, 0.004, 11)  # the paper's residual-bias levels, rad/s
    for name, deg, y in [
        ("linear", 1, 3.0 + 1500.0 * x + r.normal(0, 0.2, 11)),
        ("quadratic", 2, 0.5 + 10.0 * x + 4.0e5 * x * x + r.normal(0, 0.05, 11)),
        ("cubic", 3, 1.0 - 200.0 * x + 3.0e4 * x * x + 5.0e7 * x ** 3 + r.normal(0, 0.01, 11)),
    ]:
        c = np.polyfit(x, y, deg)  # highest power first
        fit = np.polyval(c, x)
        r2 = 1.0 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2)
        cases.append({"name": name, "degree": deg, "x": x.tolist(), "y": y.tolist(),
                      "coefficients_ascending": c[::-1].tolist(), "r2": float(r2)})
    xs = np.linspace(0, 0.05, 11)
    y = 0.8 * xs + 0.01 * r.normal(0, 1, 11) + 0.02
    c = np.polyfit(xs, y, 1)
    fit = np.polyval(c, xs)
    cases.append({"name": "white_noise_levels", "degree": 1, "x": xs.tolist(), "y": y.tolist(),
                  "coefficients_ascending": c[::-1].tolist(),
                  "r2": float(1 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2))})
    dump("polyfit", cases)


def paper(directory):
    """scipy's values of every test in DIR/findings.json, on DIR's samples."""
    import csv
    import sys
    with open(os.path.join(directory, "findings.json")) as f:
        findings = json.load(f)
    tests = {}
    for x in findings + [x["second_reading"] for x in findings if x.get("second_reading")]:
        t = x.get("test")
        if not t:
            continue
        groups = {}
        with open(os.path.join(directory, f"samples_{x['id']}.csv")) as f:
            for row in csv.DictReader(f):
                groups.setdefault(row["group"], []).append(float(row["rms_deg"]))
        g = [np.array(groups[name]) for name in t["groups"]]
        if t["name"] == "student_t":
            r = stats.ttest_ind(g[0], g[1], equal_var=True)
        elif t["name"] == "mann_whitney_u":
            r = stats.mannwhitneyu(g[0], g[1], alternative="two-sided", method="asymptotic", use_continuity=True)
        elif t["name"] == "kruskal_wallis":
            r = stats.kruskal(*g)
        else:
            sys.exit(f"unknown test {t['name']}")
        key = x["id"] + " " + json.dumps(t["groups"], separators=(",", ":"), ensure_ascii=False)
        tests[key] = {"name": t["name"], "statistic": float(r.statistic), "p": float(r.pvalue)}
    doc = {"generator": "scripts/scipy_reference.py --paper", "scipy": scipy.__version__,
           "numpy": np.__version__, "tests": tests}
    with open(os.path.join(directory, "scipy.json"), "w") as f:
        json.dump(doc, f, indent=1, ensure_ascii=False)
        f.write("\n")
    print("wrote", os.path.join(directory, "scipy.json"), len(tests), "tests")


if __name__ == "__main__" and len(os.sys.argv) == 3 and os.sys.argv[1] == "--paper":
    paper(os.sys.argv[2])
elif __name__ == "__main__":
    shapiro()
    mannwhitney()
    ttests()
    kruskal_anova()
    polyfit()
    print("wrote", os.path.abspath(OUT))
