#!/usr/bin/env bash
# Installs what the tests and the app need on a fresh machine: runs every
# scripts/install.d/*.sh in order. Each step skips itself when what it
# installs is already there at the right version.
set -euo pipefail
cd "$(dirname "$0")/.."
for s in scripts/install.d/*.sh; do
  bash "$s"
done
