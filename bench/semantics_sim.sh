#!/usr/bin/env bash
# Traversability, flow and storage on the simulated warehouses, as a user runs the tools: semmap's
# own 2D map (semmap occupancy on semmap map's keyframes, put in the truth's frame with --align-to),
# decluttered (semmap declutter) and scored against the simulator's structure / rack goods /
# clutter layers (eval-declutter); a CLiFF-map of the walkers' true tracks (semmap flow); storage
# from both and the pick-slots found on the true-pose cloud (semmap shelves), scored against the
# truth and the walkers' tracks (eval-storage). Prints markdown table rows.
#   bench/semantics_sim.sh [WORK_DIR] [WORLDS...]   (defaults: /tmp/shelves_seeds, orkla_like coop_like)
# Reuses WORK_DIR/<world>/seed0 from bench/shelves_seeds.sh (simulated and mapped there); runs the
# simulation and mapping itself where they are missing (about 5 minutes per world).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/shelves_seeds}
shift || true
worlds=("$@")
[ ${#worlds[@]} -eq 0 ] && worlds=(orkla_like coop_like)
semmap=${SEMMAP:-build/bin/semmap}
declare -A site=([orkla_like]=config/sites/orkla.yaml [coop_like]=config/sites/coop.yaml)
rows_declutter=() rows_storage=()
for world in "${worlds[@]}"; do
  d=$work/$world/seed0
  if [ ! -f "$d/map/trajectory.tum" ]; then
    mkdir -p "$d"
    $semmap simulate --world config/worlds/$world.yaml --out "$d/sim" > "$d/simulate.log" 2>&1
    $semmap map --scans "$d/sim/robot1/scans" --odometry "$d/sim/robot1/odometry.tum" --out "$d/map" > "$d/map.log" 2>&1
    rm -rf "$d/sim/robot1/scans"
  fi
  # Ground truth of this build's simulator (layers added after a run was made are written too).
  $semmap simulate --world config/worlds/$world.yaml --out "$d/sim" --ground-truth-only > /dev/null 2>&1
  gt=$d/sim/ground_truth
  s=$d/semantics
  mkdir -p "$s"
  $semmap occupancy --map-dir "$d/map" --out "$s/occupancy" --truth "$gt/map.yaml" \
      --align-to "$d/sim/robot1/poses.tum" > "$s/occupancy.log" 2>&1
  decl=$($semmap declutter "$s/occupancy/occupancy.yaml" --out "$s/declutter")
  ms=$(echo "$decl" | grep -oE '[0-9]+ ms' | head -1)
  thr=$(echo "$decl" | grep -oE 'threshold [0-9.]+' | head -1 | cut -d' ' -f2)
  dirs=$(echo "$decl" | grep -oE 'directions \(map frame, deg\): .*' | sed 's/.*: //')
  ev=$($semmap eval-declutter --input "$s/occupancy/occupancy.yaml" --decluttered "$s/declutter/decluttered.yaml" --truth "$gt" --json)
  rows_declutter+=("$(python3 -c "import json,sys; r=json.loads(sys.argv[1]); print('| $world | $dirs | $thr | %.1f %% (%d) | %.1f %% (%d) | %.1f %% (%d) | $ms |' % (100*r['clutter_removed_share'], r['clutter_cells'], 100*r['structure_kept_share'], r['structure_cells'], 100*r['goods_removed_share'], r['goods_cells']))" "$ev")")
  if [ ! -f "$d/true/slots.json" ]; then
    $semmap shelves "$d/sim/robot1/true_map.pcd" --site "${site[$world]}" --out "$d/true/slots.json" > /dev/null 2>&1
  fi
  $semmap flow "$d/sim/people/tracks.csv" --out "$s/flow/cliff.csv" --png "$s/flow/flow.png" > "$s/flow.log" 2>&1
  flow=$(grep -oE '[0-9.]+ s$' "$s/flow.log" | head -1 | cut -d' ' -f1)
  # The robot's path: its true poses, in the truth's frame as the aligned map (a user gives the
  # map's own trajectory, in the map's frame).
  st=$($semmap storage --map "$s/declutter/decluttered.yaml" --flow "$s/flow/cliff.csv" --slots "$d/true/slots.json" \
      --poses "$d/sim/robot1/poses.tum" --out "$s/storage" 2> "$s/storage.log")
  regions=$(echo "$st" | grep -oE '^[0-9]+ storage regions' | cut -d' ' -f1)
  es=$($semmap eval-storage "$s/storage/storage_mask.yaml" --truth "$gt" --tracks "$d/sim/people/tracks.csv" \
      --poses "$d/sim/robot1/poses.tum" --json)
  rows_storage+=("$(python3 -c "import json,sys; r=json.loads(sys.argv[1]); print('| $world | $regions | %.1f | %.2f | %.2f | %.2f | %.1f %% | %.2f | %.2f | %.2f | %.1f / %.1f | %.2f | $flow |' % (r['storage_m2'], r['on_structure_m2'], r['on_flow_m2'], r['on_clutter_m2'], 100*r['free_and_quiet_share'], r['min_distance_to_structure_m'], r['min_distance_to_flow_m'], r['near_path_m2'], r['reachable_m2'], r['reachable_with_storage_m2'], r['cut_off_m2']))" "$es")")
done
echo "| world | directions (deg) | threshold | clutter removed (cells) | structure kept (cells) | rack goods removed (cells) | declutter time |"
echo "|---|---|---|---|---|---|---|"
printf '%s\n' "${rows_declutter[@]}"
echo
echo "| world | regions | storage m² | on racks/walls m² | where people walked m² | on clutter m² | free and quiet | nearest structure m | nearest walked cell m | within 1 m of the robot's path m² | reachable m² (with storage) | cut off m² | flow s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows_storage[@]}"
