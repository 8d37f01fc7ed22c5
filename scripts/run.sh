#!/usr/bin/env bash
# The README's run command: installs what it needs, builds the wasm package
# (release) and serves the browser calculator at http://127.0.0.1:8080 with
# its default scenario (see README "Two commands"). Ctrl-C stops it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
bash scripts/build-web.sh
echo "gyrodrift: open http://127.0.0.1:8080/ (Ctrl-C to stop)" >&2
exec python3 -m http.server --bind 127.0.0.1 8080 --directory www
