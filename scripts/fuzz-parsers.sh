#!/usr/bin/env bash
# A long fuzzing campaign over the parsers and the safety check: the property tests of
# server/tests/parser_property.rs and core/tests/safety_property.rs with SCALE times
# their CI case count, drawn from SEED (defaults: 200, the current time).
#   scripts/fuzz-parsers.sh [SCALE] [SEED]
# Prints each test's count of inputs tried; a finding fails the run with the input
# that broke the property (proptest shrinks it first).
set -euo pipefail
cd "$(dirname "$0")/.."
scale="${1:-200}"
seed="${2:-$(date +%s)}"
echo "fuzzing with DAMMP_FUZZ_SCALE=$scale DAMMP_FUZZ_SEED=$seed"
start=$(date +%s)
for target in "dammp-server parser_property" "dammp-core safety_property"; do
  set -- $target
  DAMMP_FUZZ_SCALE="$scale" DAMMP_FUZZ_SEED="$seed" cargo test --release -p "$1" \
    --test "$2" -- --nocapture --test-threads 1 2>&1 |
    grep -E "tried|refused|accepted|test result|panicked|FAILED|minimal failing"
done
echo "finished in $(( $(date +%s) - start )) s"
