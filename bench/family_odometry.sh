#!/usr/bin/env bash
# Lidar odometry beside KISS-ICP on every shipped world, both evaluation worlds of config/worlds/eval
# and generated warehouses (semmap generate-world): writes the generated worlds to WORK_DIR and runs
# odometry_bench on all of them in one run (each world's first 120 s, the methods interleaved scan
# by scan on one pinned CPU), so that semmap's and the peer's figures come from the same run.
#   bench/family_odometry.sh [WORK_DIR] [SEEDS...]   (defaults: /tmp/family_odometry, evaluation seeds 100..104)
#   KINDS="narrow mixed open two-halls" SHIPPED=1 ARGS="--no-cv"
# Seeds 0-99 are for tuning, 100 and up for evaluation (docs/performance.md reports only those).
# The peer is KISS-ICP when odometry_bench was built with it (bench/peers/kiss_icp.sh); otherwise
# only semmap runs. About 30 s per world on this machine's kind.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/family_odometry}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(100 101 102 103 104)
semmap=${SEMMAP:-build/bin/semmap}
bench=${BENCH:-build/bin/odometry_bench}
kinds=(${KINDS:-narrow mixed open two-halls})
worlds=()
if [ "${SHIPPED:-1}" = 1 ]; then
  worlds=(coop_like orkla_like two_halls eval/eval_cross_aisles eval/eval_l_hall)
fi
mkdir -p "$work"
for kind in "${kinds[@]}"; do
  for seed in "${seeds[@]}"; do
    w=$work/${kind}_$seed.yaml
    [ -f "$w" ] || $semmap generate-world --seed "$seed" --kind "$kind" --out "$w" > /dev/null
    worlds+=("$w")
  done
done
list=$(IFS=,; echo "${worlds[*]}")
# shellcheck disable=SC2086
exec $bench --worlds "$list" ${ARGS:-}
