#!/usr/bin/env bash
# The lint gate, first: one format, no clippy warning (native and wasm32),
# rustdoc without warnings (private items too: their links are read by
# whoever works on them), no import cycle between the top-level modules,
# no function over 80 lines, and the page's JavaScript type-checked and
# formatted (scripts/lint-js.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
echo "-- cargo fmt --check" >&2
cargo fmt --all --check
(cd fuzz && cargo fmt --all --check)
echo "-- cargo clippy (native, all targets)" >&2
cargo clippy --all-targets -- -D warnings
echo "-- cargo clippy (wasm32 library)" >&2
cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings
echo "-- cargo doc (private items too)" >&2
RUSTDOCFLAGS=-Dwarnings cargo doc --no-deps --document-private-items
echo "-- module graph (no import cycle between the top-level modules of src/)" >&2
python3 scripts/module-graph.py >/dev/null || python3 scripts/module-graph.py
echo "-- function length (none in src/ over 80 lines, tests excepted)" >&2
python3 scripts/long-functions.py --top 3
bash scripts/lint-js.sh
