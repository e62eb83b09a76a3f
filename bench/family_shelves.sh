#!/usr/bin/env bash
# Shelf detection on generated warehouses (semmap generate-world), on the simulator's true-pose
# cloud, with one site profile for every world. Prints a markdown row per world, then the median
# and worst F1.
#   bench/family_shelves.sh [WORK_DIR] [SEEDS...]   (defaults: /tmp/family, evaluation seeds 100 101)
#   PROFILE=config/sites/coop.yaml KINDS="narrow mixed open two-halls" RATE=2.5
# Seeds 0-99 are for tuning, 100 and up for evaluation (docs/performance.md reports only those).
# A world already simulated in WORK_DIR is reused. About 1 minute per world on this machine's kind.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/family}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(100 101)
semmap=${SEMMAP:-build/bin/semmap}
profile=${PROFILE:-config/sites/coop.yaml}
kinds=(${KINDS:-narrow mixed open two-halls})
rate=${RATE:-2.5}
echo "| kind | seed | racks (truth) | slots (truth) | racks found | TP | FP | FN | F1 | detection s |"
echo "|---|---|---|---|---|---|---|---|---|---|"
f1s=()
for kind in "${kinds[@]}"; do
  for seed in "${seeds[@]}"; do
    d=$work/$kind/seed$seed
    mkdir -p "$d"
    if [ ! -f "$d/sim/robot1/true_map.pcd" ]; then
      $semmap generate-world --seed "$seed" --kind "$kind" --out "$d/world.yaml" --png "$d/world.png" > "$d/generate.log"
      $semmap simulate --world "$d/world.yaml" --out "$d/sim" --rate "$rate" > "$d/simulate.log" 2>&1
      rm -rf "$d/sim/robot1/scans"  # the true-pose cloud is what is used
    fi
    truth_racks=$(python3 -c "import json; print(len(json.load(open('$d/sim/ground_truth/racks.json'))['racks']))" 2>/dev/null || echo "?")
    out=$($semmap shelves "$d/sim/robot1/true_map.pcd" --site "$profile" --out "$d/slots.json" --png "$d/overlay.png" 2>/dev/null)
    first_line=${out%%$'\n'*}  # not `echo | head -1`: under pipefail echo's SIGPIPE ended the run
    racks=$(sed -E 's/^([0-9]+) racks.*/\1/' <<< "$first_line")
    secs=$(sed -E 's/.*; ([0-9.]+) s$/\1/' <<< "$first_line")
    json=$($semmap eval-shelves --detected "$d/slots.json" --truth "$d/sim/ground_truth/pick_slots.json" --json)
    row=$(python3 -c "import json,sys; r=json.loads(sys.argv[1]); n=r['true_positives']+r['false_negatives']; print('| $kind | $seed | $truth_racks | %d | $racks | %d | %d | %d | %.3f | $secs |' % (n, r['true_positives'], r['false_positives'], r['false_negatives'], r['f1']))" "$json")
    echo "$row"
    f1s+=("$(echo "$row" | awk -F'|' '{print $10}')")
  done
done
python3 -c "import sys,statistics; v=[float(x) for x in sys.argv[1:]]; print('median F1 %.3f, worst %.3f over %d worlds (profile $profile)' % (statistics.median(v), min(v), len(v)))" "${f1s[@]}"
