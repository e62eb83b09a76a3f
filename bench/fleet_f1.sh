#!/usr/bin/env bash
# Pick-slot F1 of the fleet's merged map (two simulated robots, config/fleet_two_robots.yaml)
# beside one robot's (the same config with robot2 left out: the fleet map of robot1 alone), on the
# same world and the same simulated duration, each scored by semmap eval-shelves against the
# simulator's pick-slots: over the whole warehouse (which counts every slot a robot never came
# near as missed), and where the robots drove: recall over the truth slots within SEEN_M (x-y) of
# the run's true trajectories, F1 of that recall with the whole run's precision.
# Also one robot for twice the duration (the distance both robots drove together). Prints a
# markdown table, then the serialized bytes per robot and topic during the two-robot run
# (build/bin/fleet_wire_bench).
#   bench/fleet_f1.sh [WORK_DIR] [DURATION_S]   (defaults: /tmp/fleet_f1, 60)
#   EVAL_ONLY=1 bench/fleet_f1.sh ...           scores the runs already in WORK_DIR again
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/fleet_f1}
duration=${2:-60}
seen_m=${SEEN_M:-3.0}
launch=${SEMMAP_LAUNCH:-build/bin/semmap-launch}
semmap=${SEMMAP:-build/bin/semmap}
export SEMMAP_DOMAIN_ID=${SEMMAP_DOMAIN_ID:-91}
mkdir -p "$work"
$semmap simulate --world config/worlds/coop_like.yaml --out "$work/sim" --ground-truth-only > /dev/null
truth=$work/sim/ground_truth/pick_slots.json

# A copy of the two-robot config: duration, out dirs under WORK/RUN, optionally robot1 alone.
make_config() {  # RUN DURATION ROBOTS(1|2)
  python3 - "$1" "$2" "$3" "$work" <<'PY'
import sys, yaml
run, duration, robots, work = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
c = yaml.safe_load(open("config/fleet_two_robots.yaml"))
c["launch"]["run_until_done"] = [f"robot{k}/sim" for k in range(1, robots + 1)]
c["robots"] = [r for r in c["robots"] if r["id"] in [f"robot{k}" for k in range(1, robots + 1)] + ["fleet"]]
for r in c["robots"]:
    for comp in r["components"]:
        p = comp.setdefault("params", {})
        if comp["type"] == "sim":
            p["simulation"]["duration_s"] = duration
            p["wait_for_readers"] = robots + 1          # every odometry and the fleet's places
        if comp["type"] == "odometry":
            # every pose graph, fleet_map, fleet occupancy (and fleet_wire_bench in the two-robot run)
            p["wait_for_keyframe_readers"] = robots + 2 + (1 if run == "two" else 0)
        if comp["type"] == "fleet_map":
            p["robots"] = p["robots"][:robots]
            p["wait_for_keyframe_readers"] = robots + 1
        if "out_dir" in p:
            p["out_dir"] = p["out_dir"].replace("../output/fleet", f"{work}/{run}")
yaml.safe_dump(c, open(f"config/.fleet_f1_{run}.yaml", "w"), sort_keys=False)
PY
}

row() {  # RUN LABEL ROBOTS DURATION
  local run=$1
  local wire_pid=""
  if [ "$run" = two ] && [ -z "${EVAL_ONLY:-}" ]; then  # bytes on the wire per robot, counted during the two-robot run
    ${WIRE_BENCH:-build/bin/fleet_wire_bench} > "$work/wire.md" 2> "$work/wire.log" &
    wire_pid=$!
    sleep 1
  fi
  [ -n "${EVAL_ONLY:-}" ] || $launch "config/.fleet_f1_$run.yaml" > "$work/$run.log" 2>&1
  if [ -n "$wire_pid" ]; then kill -INT "$wire_pid"; wait "$wire_pid" || true; fi
  # The truth slots near the run's true trajectories.
  python3 - "$truth" "$work/$run" "$seen_m" "$work/$run/truth_seen.json" <<'PY'
import json, math, glob, sys
truth, run, seen_m, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
pts = []
for f in glob.glob(f"{run}/robot*/ground_truth.tum"):
    for line in open(f):
        if line.startswith("#") or not line.strip(): continue
        v = line.split(); pts.append((float(v[1]), float(v[2])))
j = json.load(open(truth))
j["pick_slots"] = [s for s in j["pick_slots"] if any(math.hypot(s["x"] - x, s["y"] - y) <= seen_m for x, y in pts[::5])]
json.dump(j, open(out, "w"))
PY
  local all seen kf
  all=$($semmap eval-shelves --detected "$work/$run/shelves/slots.json" --truth "$truth" --json)
  seen=$($semmap eval-shelves --detected "$work/$run/shelves/slots.json" --truth "$work/$run/truth_seen.json" --json)
  kf=$(grep -oE 'fleet/fleet_map stopped: .*' "$work/$run.log" | sed 's/fleet\/fleet_map stopped: //')
  python3 -c "import json,sys; a=json.loads(sys.argv[1]); s=json.loads(sys.argv[2]); n=s['true_positives']+s['false_negatives']; r=s['true_positives']/n if n else 0; p=a['precision']; print('| $2 | $4 s | %d | %d | %d | %d | %.3f | %.3f | %d | %.3f | %.3f | $kf |' % (a['true_positives']+a['false_negatives'], a['true_positives'], a['false_positives'], a['false_negatives'], p, a['f1'], n, r, 2*p*r/(p+r) if p+r else 0))" "$all" "$seen"
}

make_config two "$duration" 2
make_config one "$duration" 1
make_config one_long "$((duration * 2))" 1
echo "| run | simulated | truth slots | TP | FP | FN | precision | F1 (whole warehouse) | slots within ${seen_m} m of the route driven | recall there | F1 there | fleet keyframes |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
row two "two robots (fleet)" 2 "$duration"
row one "robot1 alone (fleet of one)" 1 "$duration"
row one_long "robot1 alone, twice as long" 1 "$((duration * 2))"
rm -f config/.fleet_f1_*.yaml
echo
echo "Bytes on the wire during the two-robot run (fleet_wire_bench):"
echo
cat "$work/wire.md"
