#!/usr/bin/env bash
# Lints the browser app (`web/src/app`, compiled for wasm32 only) with clippy for
# wasm32-unknown-unknown, warnings denied: the part of the page the native
# `cargo clippy --workspace` never sees.
#
# With a rustup toolchain that has the wasm32 target, plain cargo is used. Otherwise
# Debian's Rust for web builds (rustc-web, rust-web-src, rust-web-clippy, lld) builds
# the standard library from source, as for the bundle.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=target/wasm-clippy
if rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
  exec cargo clippy --target wasm32-unknown-unknown -p dammp-web --target-dir "$target_dir" -- -D warnings
fi
if [ ! -x /usr/bin/rustc ] || [ ! -x /usr/bin/cargo-clippy ] || ! command -v wasm-ld >/dev/null; then
  echo "no wasm32 clippy: install Debian's rustc-web rust-web-src rust-web-clippy lld" >&2
  exit 1
fi
PATH=/usr/bin:$PATH RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc CARGO=/usr/bin/cargo \
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld \
  /usr/bin/cargo-clippy clippy --target wasm32-unknown-unknown \
  -Z build-std=std,panic_abort -p dammp-web --target-dir "$target_dir" -- -D warnings
