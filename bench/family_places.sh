#!/usr/bin/env bash
# Place categories on generated warehouses (semmap generate-world) and on the shipped worlds: each is
# simulated without people (scans every RATE-th of a second at SPEED m/s, whole route), then
# places_family_bench scores the seed's descriptor and NDT histogram + openness by the adjusted Rand
# index at the labels' category count. Prints the bench's table and the medians.
#   bench/family_places.sh [WORK_DIR] [SEEDS...]   (defaults: /tmp/family_places, evaluation seeds 100..104)
#   KINDS="narrow mixed open two-halls" SHIPPED=1 RATE=1 SPEED=2 WEIGHTS=0.5 CELL=1
# Seeds 0-99 are for tuning, 100 and up for evaluation (docs/performance.md reports only those).
# A world already simulated in WORK_DIR is reused. About 40 s per world on this machine's kind.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/family_places}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(100 101 102 103 104)
semmap=${SEMMAP:-build/bin/semmap}
bench=${BENCH:-build/bin/places_family_bench}
kinds=(${KINDS:-narrow mixed open two-halls})
rate=${RATE:-1}
speed=${SPEED:-2}
runs=()
simulate() {  # world.yaml out_dir
  if [ ! -f "$2/robot1/places.csv" ]; then
    $semmap simulate --world "$1" --out "$2" --rate "$rate" --speed "$speed" --no-people > "$2.log" 2>&1
  fi
  runs+=("$2")
}
for kind in "${kinds[@]}"; do
  for seed in "${seeds[@]}"; do
    d=$work/$kind/seed$seed
    mkdir -p "$d"
    [ -f "$d/world.yaml" ] || $semmap generate-world --seed "$seed" --kind "$kind" --out "$d/world.yaml" > "$d/generate.log"
    simulate "$d/world.yaml" "$d/sim"
  done
done
if [ "${SHIPPED:-0}" = 1 ]; then
  for w in config/worlds/*.yaml; do
    name=$(basename "$w" .yaml)
    mkdir -p "$work/shipped"
    simulate "$w" "$work/shipped/$name"
  done
fi
$bench --weights "${WEIGHTS:-0.5}" --cell "${CELL:-1}" "${runs[@]}"
