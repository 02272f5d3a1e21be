#!/usr/bin/env bash
# The committed web bundle in assets/web/ must be built from the current sources.
#
# The source hash is sha256 over the sorted list of "sha256  path" lines of:
#   web/Cargo.toml, web/src/**, web/static/**, shared/Cargo.toml, shared/src/**,
#   xtask/Cargo.toml, xtask/src/** (the build tool and its wasm-bindgen version),
#   and the Cargo.lock entries of the crates compiled into the wasm module that change
#   its output (listed in LOCKED below).
# `cargo xtask web` writes this hash to assets/web/SOURCE_HASH (it calls this script
# with --print); without arguments the script compares and fails on a difference.
set -euo pipefail
cd "$(dirname "$0")/.."
export LC_ALL=C

LOCKED='^(wgpu|wgpu-core|wgpu-hal|wgpu-types|naga|wasm-bindgen|wasm-bindgen-backend|wasm-bindgen-macro|wasm-bindgen-macro-support|wasm-bindgen-shared|wasm-bindgen-futures|js-sys|web-sys|nalgebra|serde|serde_json|urdf-rs|bytemuck|console_error_panic_hook|thiserror|glow)$'

source_hash() {
  {
    find web/Cargo.toml web/src web/static shared/Cargo.toml shared/src xtask/Cargo.toml xtask/src \
      -type f | sort | xargs sha256sum
    # Lock entries: "name version" of every [[package]] whose name matches LOCKED.
    awk -v re="$LOCKED" '
      /^\[\[package\]\]/ { name = "" }
      /^name = / { gsub(/"/, "", $3); name = $3 }
      /^version = / { gsub(/"/, "", $3); if (name ~ re) print "lock " name " " $3 }
    ' Cargo.lock | sort
  } | sha256sum | cut -d' ' -f1
}

if [ "${1:-}" = "--print" ]; then
  source_hash
  exit 0
fi

want=$(source_hash)
have=$(cat assets/web/SOURCE_HASH 2>/dev/null || echo "missing")
if [ "$want" != "$have" ]; then
  echo "assets/web is stale: built from sources $have, current sources $want." >&2
  echo "Rebuild the web bundle with: cargo xtask web   (then commit assets/web/)" >&2
  exit 1
fi
echo "assets/web is current ($want)"
