#!/usr/bin/env bash
# Type-checks the cargo-fuzz targets (`fuzz/`, outside the main workspace) on the
# stable toolchain, so an API change that breaks them fails CI instead of the next
# fuzzing campaign (`scripts/fuzz-cargo.sh` runs them on nightly). The fuzz crate
# resolves against the workspace's lock file and shares its target directory.
set -euo pipefail
cd "$(dirname "$0")/.."
cp Cargo.lock fuzz/Cargo.lock
CARGO_TARGET_DIR=target cargo check --manifest-path fuzz/Cargo.toml --bins
