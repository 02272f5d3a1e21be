#!/usr/bin/env bash
# Fuzzes the REST API from its own OpenAPI document with schemathesis: starts a real
# `dammp serve` on a fresh data directory (with a tiny planned dataset and one trial so
# ids resolve), then generates requests for every documented operation and fails if
# any answer is a 5xx. Not part of `cargo test` (it needs PyPI and a few minutes).
#
#   tests/fuzz_api.sh [--max-examples N]      (default 30 per operation)
#
# The virtual environment lives in target/fuzz-venv; the binary is built in release
# unless DAMMP_BIN names one (e.g. DAMMP_BIN=target/debug/dammp after `cargo build`).
set -euo pipefail
cd "$(dirname "$0")/.."
examples=30
if [ "${1:-}" = "--max-examples" ]; then examples=$2; fi

venv=target/fuzz-venv
if [ ! -x "$venv/bin/schemathesis" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "schemathesis>=4,<5"
fi
bin=${DAMMP_BIN:-target/release/dammp}
if [ -z "${DAMMP_BIN:-}" ]; then cargo build --release --bin dammp -q; fi
data=$(mktemp -d)
log=$(mktemp)
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$data" "$log"' EXIT

"$bin" --data "$data" plan --dataset d --n 4 --seed 1 >/dev/null
"$bin" serve --addr 127.0.0.1:0 --bootstrap off --json --data "$data" >"$log" 2>/dev/null &
pid=$!
for _ in $(seq 100); do
  url=$(grep -o '"url":"[^"]*"' "$log" | head -1 | cut -d'"' -f4 || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { echo "server did not start" >&2; exit 1; }
curl -s -X POST "$url/api/throws" -H 'content-type: application/json' \
  -d '{"r": 1.8, "method": "planning", "backend": "kinematic"}' >/dev/null

echo "fuzzing $url/api/openapi.json ($examples examples per operation)"
"$venv/bin/schemathesis" run "$url/api/openapi.json" --url "$url" \
  --checks not_a_server_error --max-examples "$examples" \
  --phases examples,coverage,fuzzing --workers 2 --request-timeout 120 \
  --suppress-health-check all --warnings off
