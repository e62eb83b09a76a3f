#!/usr/bin/env bash
# Shelf detection on the simulated warehouses, several simulation seeds, on the true-pose cloud
# (the simulator's true_map.pcd) and on semmap's own map (semmap map), as a user runs the tools.
# Prints one markdown table row per world, seed and cloud.
#   bench/shelves_seeds.sh [WORK_DIR] [SEEDS...]     (defaults: /tmp/shelves_seeds, seeds 0 2 3; 0 is the world's own)
# A world and seed already simulated and mapped in WORK_DIR are reused (delete it to start over).
# About 5 minutes per world and seed on this machine's kind (simulation 2-3 min, mapping 1 min).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/shelves_seeds}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(0 2 3)
semmap=${SEMMAP:-build/bin/semmap}  # SEMMAP=path: another build
declare -A site=([orkla_like]=config/sites/orkla.yaml [coop_like]=config/sites/coop.yaml)
echo "| world | seed | cloud | racks | TP | FP | FN | F1 | detection s |"
echo "|---|---|---|---|---|---|---|---|---|"
for world in orkla_like coop_like; do
  for seed in "${seeds[@]}"; do
    d=$work/$world/seed$seed
    if [ ! -f "$d/map/trajectory.tum" ]; then
      mkdir -p "$d"
      $semmap simulate --world config/worlds/$world.yaml --out "$d/sim" --seed "$seed" > "$d/simulate.log" 2>&1
      $semmap map --scans "$d/sim/robot1/scans" --odometry "$d/sim/robot1/odometry.tum" --out "$d/map" > "$d/map.log" 2>&1
      rm -rf "$d/sim/robot1/scans"  # 2-4 GB; the map and the true-pose cloud are what is used
    fi
    for cloud in true own; do
      if [ $cloud = true ]; then input=$d/sim/robot1/true_map.pcd; align=(); else
        input=$d/map/map.pcd; align=(--trajectory "$d/map/trajectory.tum" --align-to "$d/sim/robot1/poses.tum"); fi
      out=$($semmap shelves "$input" --site "${site[$world]}" --out "$d/$cloud/slots.json" --png "$d/$cloud/overlay.png" 2>/dev/null)
      first_line=${out%%$'\n'*}  # not `echo | head -1`: under pipefail echo's SIGPIPE can end the run
      racks=$(sed -E 's/^([0-9]+) racks.*/\1/' <<< "$first_line")
      secs=$(sed -E 's/.*; ([0-9.]+) s$/\1/' <<< "$first_line")
      json=$($semmap eval-shelves --detected "$d/$cloud/slots.json" --truth "$d/sim/ground_truth/pick_slots.json" "${align[@]}" --json)
      python3 -c "import json,sys; r=json.loads(sys.argv[1]); print('| $world | $seed | $cloud | $racks | %d | %d | %d | %.3f | $secs |' % (r['true_positives'], r['false_positives'], r['false_negatives'], r['f1']))" "$json"
    done
  done
done
