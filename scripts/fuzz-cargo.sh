#!/usr/bin/env bash
# Coverage-guided fuzzing (cargo-fuzz + libFuzzer, nightly toolchain) of the parsers:
# the dammp.joint_trajectory.v1 reader, the scene TOML and URDF loaders, the job request
# parser and the throw request parser (targets in fuzz/fuzz_targets/).
#   scripts/fuzz-cargo.sh [SECONDS_PER_TARGET] [TARGET...]
# Needs `cargo install cargo-fuzz` and `rustup toolchain install nightly`. Seeds come
# from the assets and from one planned, exported throw; corpora and any crash inputs
# stay under fuzz/corpus and fuzz/artifacts (ignored by git). An input that takes over
# 10 s counts as a hang. Prints each target's runs.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(v1_reader scene_toml urdf job_params throw_request)

corpus=fuzz/corpus
mkdir -p "$corpus"/{v1_reader,scene_toml,urdf,job_params,throw_request}
cp assets/config/scene.toml "$corpus/scene_toml/scene.toml"
cp assets/robots/a1/a1.urdf "$corpus/urdf/a1.urdf"
if [ ! -s "$corpus/v1_reader/planned.json" ]; then
  cargo build -q -p dammp-server
  tmp=$(mktemp -d)
  ./target/debug/dammp --data "$tmp" plan --dataset seed --n 1 --seed 1 > /dev/null
  ./target/debug/dammp --data "$tmp" export-trajectory --dataset seed --index 0 \
    --out "$corpus/v1_reader/planned.json" > /dev/null
  rm -rf "$tmp"
fi
printf '%s' '{"kind":"plan","params":{"dataset":"d","n":20,"seed":1,"r_min":1.0,"r_max":2.5}}' > "$corpus/job_params/plan.json"
printf '%s' '{"kind":"evaluate","params":{"model":"quick","backend":"sim","methods":["dammp","residual"],"seeds":[1,2]}}' > "$corpus/job_params/evaluate.json"
printf '%s' '{"kind":"pipeline","params":{}}' > "$corpus/job_params/pipeline.json"
printf '%s' '{"kind":"reproduce","params":{"preset":"quick","only":"table1"}}' > "$corpus/job_params/reproduce.json"
printf '%s' '{"r":1.7,"method":"planning","backend":"sim"}' > "$corpus/throw_request/r.json"
printf '%s' '{"x":1.2,"y":-0.4,"method":"dammp","backend":"reality","model":"quick","drag":"off","seed":3}' > "$corpus/throw_request/xy.json"

for t in "${targets[@]}"; do
  echo "== $t: $seconds s"
  (cd fuzz && cargo +nightly fuzz run -O "$t" "corpus/$t" -- -max_total_time="$seconds" -timeout=10 \
      -print_final_stats=1 2>&1) | grep -E "^Done|stat::number_of_executed_units|stat::peak_rss|SUMMARY|panicked|artifact_prefix|Test unit written" || true
done
