#!/usr/bin/env bash
# Runs one fuzz target of fuzz/ for a given time (seconds), installing
# cargo-fuzz first when it is missing (a project script, not CI: fuzzing
# needs a nightly-only sanitizer flag, enabled here by RUSTC_BOOTSTRAP=1 on
# the stable toolchain). The corpus grows in fuzz/corpus/TARGET (kept in git:
# small, and it is where the next run starts); a crash is written to
# fuzz/artifacts/TARGET and makes the script fail.
#
#   bash scripts/fuzz.sh import 1800
#   bash scripts/fuzz.sh scenario 1800
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS (targets: $(ls fuzz/fuzz_targets | sed 's/\.rs$//' | tr '\n' ' '))}
seconds=${2:-60}
export PATH="$HOME/.cargo/bin:$PATH"
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "== cargo install cargo-fuzz" >&2
  cargo install cargo-fuzz --locked
fi
mkdir -p "fuzz/corpus/$target"
# -max_len bounds an input (a scenario or a recording of a few hundred rows);
# -rss_limit_mb keeps one input from taking the shared machine's memory.
RUSTC_BOOTSTRAP=1 cargo fuzz run "$target" "fuzz/corpus/$target" -- \
  -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 -timeout=10
# Keep the corpus small: merge it into its minimal covering set.
RUSTC_BOOTSTRAP=1 cargo fuzz cmin "$target" "fuzz/corpus/$target" >/dev/null 2>&1 || true
