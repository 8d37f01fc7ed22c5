#!/usr/bin/env python3
"""Instructions per run-step of the kernel, split by stage.

Two callgrind profiles of `examples/run_step_instructions` (the same error
type and instruction set, 8 and 16 runs, recorded with --dump-instr=yes --compress-pos=no)
differ by 8 runs × 7680 samples of the step loop alone (setup cancels).
Each instruction's difference is attributed to a stage by its inline chain
(addr2line -i on the binary), so inlined code is counted where it belongs:

    python3 scripts/run-step-stages.py BINARY CG_8_RUNS CG_16_RUNS [SAMPLES]
"""
import collections
import re
import subprocess
import sys

# (stage, substrings of an inlined function's name), first match wins,
# innermost frame first.
STAGES = [
    ("normals: Xoshiro words + rectangle test", ["words_and_rectangles", "next_u64s"]),
    ("normals: wedge and tail (libm exp/log)", ["finish_lanes", "normal::finish", "libm::"]),
    ("normals: sample_lanes call", ["sample_lanes"]),
    ("exp(h): series and fix-up", ["exp_quat", "exp_parts"]),
    ("quaternion chain", ["propagate"]),
    ("error angle θ (sqrt, div, atan)", ["kernel::angle", "wide_angles", "atan::"]),
    ("metrics Σθ², max θ", ["::measure"]),
    ("renormalise", ["renormalise"]),
    ("curve points", ["kernel::keep"]),
    ("noise a = σ·n (+ bias)", ["LaneNoise", "additive_block"]),
    ("h = (1+s)ω·Δt/2 + noise", ["noisy_half_angle"]),
    ("ideal block", ["IdealIncrements", "exp_half", "Signal"]),
]


def instructions(path):
    """Self Ir per instruction address (lines after calls= are call costs)."""
    ir, after_call = collections.Counter(), False
    for line in open(path):
        if line.startswith("calls="):
            after_call = True
            continue
        # "addr [line] Ir" (callgrind --dump-instr=yes --compress-pos=no)
        m = re.match(r"^(0x[0-9a-f]+)((?: \d+)+)$", line)
        if m:
            if not after_call:
                ir[int(m.group(1), 16)] += int(m.group(2).split()[-1])
            after_call = False
    return ir


def inline_chains(binary, addrs):
    out = subprocess.run(
        ["addr2line", "-f", "-i", "-C", "-a", "-e", binary] + [hex(a) for a in addrs],
        capture_output=True, text=True, check=True,
    ).stdout.splitlines()
    chains, cur = {}, None
    for line in out:
        if line.startswith("0x"):
            cur = int(line, 16)
            chains[cur] = []
        elif cur is not None and line:
            chains[cur].append(line)
    return {a: c[0::2] for a, c in chains.items()}  # function names only


def main():
    binary, small, large = sys.argv[1:4]
    samples = int(sys.argv[4]) if len(sys.argv) > 4 else 7680
    a, b = instructions(small), instructions(large)
    diff = {k: b[k] - a.get(k, 0) for k in b if b[k] != a.get(k, 0)}
    chains = inline_chains(binary, sorted(diff))
    per = collections.Counter()
    for addr, n in diff.items():
        names = " | ".join(chains.get(addr, []))
        stage = next((s for s, pats in STAGES if any(p in names for p in pats)),
                     "loop control, other")
        per[stage] += n
    steps = 8 * samples
    total = sum(per.values())
    for stage, n in per.most_common():
        print(f"{stage:42s} {n / steps:7.2f} Ir/run-step {100 * n / total:5.1f} %")
    print(f"{'total':42s} {total / steps:7.2f} Ir/run-step")


if __name__ == "__main__":
    main()
