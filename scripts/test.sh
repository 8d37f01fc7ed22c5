#!/usr/bin/env bash
# Runs every test of the project (README's test command; .ci/run calls it).
# Installs what the tests need first (scripts/install.sh), then runs each
# scripts/test.d/*.sh in order and stops at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
for s in scripts/test.d/*.sh; do
  printf '\n== %s\n' "$s" >&2
  bash "$s"
done
printf '\nall test stages passed\n' >&2
