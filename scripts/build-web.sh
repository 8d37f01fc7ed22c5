#!/usr/bin/env bash
# Builds the wasm package of the browser calculator (release) into www/pkg,
# then optimises the module with wasm-opt -O3 from the binaryen npm package
# (pinned in package.json, installed by scripts/install.d/40-browser.sh;
# wasm-pack's own wasm-opt is off in Cargo.toml: it would download one).
# The features enabled are those rustc's wasm32 target emits (+simd128 from
# .cargo/config.toml): wasm-opt refuses or mis-handles a module whose
# instructions it was not told it may see. The .d.ts files wasm-pack writes
# beside the module type the page's imports (scripts/lint-js.sh checks them).
#
#   bash scripts/build-web.sh            # optimised (what the page and the e2e tests use)
#   WASM_OPT=0 bash scripts/build-web.sh # without wasm-opt (to compare size and speed)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
wasm-pack --quiet build --release --target web --out-dir www/pkg --no-pack
rm -f www/pkg/.gitignore
if [ "${WASM_OPT:-1}" != 0 ]; then
  node_modules/.bin/wasm-opt -O3 \
    --enable-simd --enable-bulk-memory --enable-sign-ext --enable-mutable-globals \
    --enable-nontrapping-float-to-int --enable-reference-types --enable-multivalue \
    www/pkg/gyrodrift_bg.wasm -o www/pkg/gyrodrift_bg.wasm
fi
