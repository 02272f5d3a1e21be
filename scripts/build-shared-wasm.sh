#!/usr/bin/env bash
# Builds the `dammp-shared` crate for wasm32-unknown-unknown, proving it stays free of
# threads and filesystem access so the browser can use it.
#
# With a rustup toolchain that has the wasm32 target, plain cargo is used. Otherwise
# Debian's Rust for web builds (packages rustc-web, rust-web-src, lld) compiles the
# standard library from source (see the toolchain notes in the README).
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=target/wasm
if rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
  exec cargo build --release --target wasm32-unknown-unknown -p dammp-shared --target-dir "$target_dir"
fi
if [ ! -x /usr/bin/rustc ] || ! command -v wasm-ld >/dev/null; then
  echo "no wasm32 toolchain: install Debian's rustc-web rust-web-src lld" >&2
  exit 1
fi
RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc \
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld \
  /usr/bin/cargo build --release --target wasm32-unknown-unknown \
  -Z build-std=std,panic_abort -p dammp-shared --target-dir "$target_dir"
