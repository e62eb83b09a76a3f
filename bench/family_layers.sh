#!/usr/bin/env bash
# Every semantic layer on generated warehouses (semmap generate-world): each world is simulated with
# its people (RATE scans per second), then, as a user runs the tools with one site profile for
# every world:
#   shelves  semmap shelves on the true-pose cloud, eval-shelves against the true pick-slots (F1);
#   ROSE     semmap occupancy on the true-pose scans (every second scan a keyframe at its true
#            pose: the map a perfect mapper would give), semmap declutter, eval-declutter
#            (structure kept, clutter removed);
#   storage  semmap flow on the walkers' tracks, semmap storage from the decluttered map, the flow,
#            the pick-slots found and the robot's path, eval-storage (m² within 1 m of the path,
#            reachable free space with and without the suggestions, floor cut off);
#   places   semmap places on every EVERY-th scan (default descriptor, Δ at the labels' count),
#            ARI against the aisle labels.
# The poses are the simulator's truth, not semmap's own map's: mapping is measured on its own
# (docs/performance.md); here the layers are. (The simulator's ground_truth/map.yaml is no ROSE input:
# it fills racks solid, where a lidar sees their faces.) Prints a markdown row per world, then median and worst.
#   bench/family_layers.sh [WORK_DIR] [SEEDS...]   (defaults: /tmp/family_layers, evaluation seeds 100..104)
#   PROFILE=config/sites/coop.yaml KINDS="narrow mixed open two-halls" RATE=2.5 EVERY=3
# Seeds 0-99 are for tuning, 100 and up for evaluation (docs/performance.md reports only those).
# A world already simulated in WORK_DIR is reused. About 2 minutes per world on this machine's kind.
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/family_layers}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(100 101 102 103 104)
semmap=${SEMMAP:-build/bin/semmap}
profile=${PROFILE:-config/sites/coop.yaml}
kinds=(${KINDS:-narrow mixed open two-halls})
rate=${RATE:-2.5}
every=${EVERY:-3}
rows=()
echo "| kind | seed | shelf F1 | structure kept | clutter removed | storage m² | within 1 m of the path m² | reachable m² (with storage) | cut off m² | places ARI (aisle) |" >&2
for kind in "${kinds[@]}"; do
  for seed in "${seeds[@]}"; do
    d=$work/$kind/seed$seed
    mkdir -p "$d"
    if [ ! -f "$d/sim/robot1/places.csv" ]; then
      $semmap generate-world --seed "$seed" --kind "$kind" --out "$d/world.yaml" --png "$d/world.png" > "$d/generate.log"
      $semmap simulate --world "$d/world.yaml" --out "$d/sim" --rate "$rate" > "$d/simulate.log" 2>&1
    fi
    gt=$d/sim/ground_truth
    $semmap shelves "$d/sim/robot1/true_map.pcd" --site "$profile" --out "$d/slots.json" > "$d/shelves.log" 2>&1
    shelves=$($semmap eval-shelves --detected "$d/slots.json" --truth "$gt/pick_slots.json" --json)
    if [ ! -f "$d/occupancy/occupancy.yaml" ]; then
      # A map folder as semmap map writes it (keyframes.tum + keyframes/), from the true poses.
      python3 - "$d" <<'PY'
import os, sys
d = sys.argv[1]
scans = sorted(f for f in os.listdir(f"{d}/sim/robot1/scans") if f.endswith(".pcd"))
poses = [l for l in open(f"{d}/sim/robot1/poses.tum") if l.strip() and not l.startswith("#")]
os.makedirs(f"{d}/true_pose_map/keyframes", exist_ok=True)
with open(f"{d}/true_pose_map/keyframes.tum", "w") as out:
    for k, scan in enumerate(scans[::2]):
        link = f"{d}/true_pose_map/keyframes/{k:06d}.pcd"
        if not os.path.lexists(link):
            os.symlink(os.path.abspath(f"{d}/sim/robot1/scans/{scan}"), link)
        out.write(poses[int(scan[:-4])])
PY
      $semmap occupancy --map-dir "$d/true_pose_map" --out "$d/occupancy" > "$d/occupancy.log" 2>&1
    fi
    $semmap declutter "$d/occupancy/occupancy.yaml" --out "$d/declutter" > "$d/declutter.log" 2>&1
    declutter=$($semmap eval-declutter --input "$d/occupancy/occupancy.yaml" --decluttered "$d/declutter/decluttered.yaml" \
        --truth "$gt" --json)
    $semmap flow "$d/sim/people/tracks.csv" --out "$d/flow/cliff.csv" > "$d/flow.log" 2>&1
    $semmap storage --map "$d/declutter/decluttered.yaml" --flow "$d/flow/cliff.csv" --slots "$d/slots.json" \
        --poses "$d/sim/robot1/poses.tum" --out "$d/storage" > "$d/storage.log" 2>&1
    storage=$($semmap eval-storage "$d/storage/storage_mask.yaml" --truth "$gt" --tracks "$d/sim/people/tracks.csv" \
        --poses "$d/sim/robot1/poses.tum" --json)
    # The ARI at the labels' count ends the "aisle:" line; "-" where no cut gives that many.
    places=$($semmap places --scans "$d/sim/robot1/scans" --every "$every" --delta 0.2 --out "$d/places" \
        --labels "$d/sim/robot1/places.csv" 2> /dev/null | grep -E '^aisle: ' | grep -oE ': [-0-9.]+$' | cut -c3- || true)
    row=$(python3 -c "
import json, sys
s, dc, st = (json.loads(a) for a in sys.argv[1:4])
clutter = '%.3f' % dc['clutter_removed_share'] if dc['clutter_cells'] > 0 else '-'  # a world without clutter
print('| $kind | $seed | %.3f | %.3f | %s | %.1f | %.2f | %.1f (%.1f) | %.2f | %s |' % (
    s['f1'], dc['structure_kept_share'], clutter, st['storage_m2'], st['near_path_m2'],
    st['reachable_m2'], st['reachable_with_storage_m2'], st['cut_off_m2'], sys.argv[4]))" "$shelves" "$declutter" "$storage" "${places:--}")
    echo "$row" >&2
    rows+=("$row")
  done
done
printf '%s\n' "${rows[@]}" | python3 -c "
import statistics, sys
rows = [[c.strip() for c in l.strip().strip('|').split('|')] for l in sys.stdin if l.strip()]
def col(i): return [float(r[i].split()[0]) for r in rows if r[i] != '-']
def line(name, v, worst):
    print('%s: median %.3f, worst %.3f over %d worlds' % (name, statistics.median(v), worst(v), len(v)))
line('shelf F1', col(2), min)
line('ROSE structure kept', col(3), min)
line('ROSE clutter removed (worlds with clutter)', col(4), min)
line('storage m2 within 1 m of the path', col(6), max)
line('storage floor cut off m2', col(8), max)
line('places ARI (aisle)', col(9), min)
"
