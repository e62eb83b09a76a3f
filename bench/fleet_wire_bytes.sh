#!/usr/bin/env bash
# Bytes per second per robot on the wire: two simulated robot hosts and a fleet host in network
# namespaces (scripts/netns_hosts.sh), each robot running sim + odometry + pose_graph, the fleet
# host reading what a fleet map needs from every robot. The figure is what the switch port of each
# robot host received from it — every UDP datagram the robot sent: user data, RTPS headers,
# discovery, heartbeats and acknowledgements — divided by the simulated seconds driven (the run is
# at real time, real_time_factor 1, so this is the robot's real rate).
#
#   bench/fleet_wire_bytes.sh [SECONDS] [BUILD_DIR]     (root; default 60 s, build/)
#
# Two cases, each a fresh run: "keyframes" (the fleet host reads semmap/keyframes, semmap/poses and
# semmap/people: what the fleet map merges) and "keyframes + map cloud" (also semmap/map_cloud, the
# pose graph's assembled map, which a fleet map does not need).
set -euo pipefail
seconds=${1:-60}
build=${2:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
launcher="$root/$build/bin/semmap-launch"
[[ -x "$launcher" ]] || { echo "$0: no $launcher (build first)" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "$0: needs root (network namespaces)" >&2; exit 2; }
world="$root/config/worlds/coop_like.yaml"
tag="wb$(( $$ % 100000 ))"
work=$(mktemp -d /tmp/fleet_wire.XXXXXX)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  sleep 1
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  pids=()
  "$root/scripts/netns_hosts.sh" down "$tag" fleet robot1 robot2 >/dev/null 2>&1 || true
}
trap cleanup EXIT

run_case() {
  local name=$1 topics=$2
  cleanup
  "$root/scripts/netns_hosts.sh" up "$tag" fleet robot1 robot2 >/dev/null
  local dir="$work/${name//[^a-z]/_}"
  mkdir -p "$dir"
  cat >"$dir/fleet.yaml" <<EOF
dds: {profile: semmap_network, interfaces: [10.231.0.1], peers: [10.231.0.2, 10.231.0.3]}
robots:
  - id: fleet
    components:
      - {type: recorder, params: {out_dir: $dir/recorded, all_robots: true, topics: [$topics]}}
EOF
  local index=0
  for robot in robot1 robot2; do
    local address="10.231.0.$((index + 2))" peers
    peers=$([[ $robot == robot1 ]] && echo "10.231.0.1, 10.231.0.3" || echo "10.231.0.1, 10.231.0.2")
    cat >"$dir/$robot.yaml" <<EOF
dds: {profile: semmap_network, interfaces: [$address], peers: [$peers]}
launch: {run_until_done: [$robot/sim], linger_s: 2}
robots:
  - id: $robot
    components:
      - {type: sim, params: {world: $world, robot_index: $index, real_time_factor: 1, qos: lossless, wait_for_readers: 1, simulation: {duration_s: $seconds}}}
      - {type: odometry, params: {wait_for_keyframe_readers: 3}}  # both pose graphs and the fleet's recorder
      - {type: pose_graph}
EOF
    index=$((index + 1))
  done
  local on_host="unshare -m sh -c"
  ip netns exec "$tag-fleet" $on_host "mount -t tmpfs tmpfs /dev/shm && exec $launcher $dir/fleet.yaml" \
    >"$dir/fleet.log" 2>&1 &
  local fleet_pid=$!
  pids+=("$fleet_pid")
  sleep 1
  ip netns exec "$tag-robot1" $on_host "mount -t tmpfs tmpfs /dev/shm && exec $launcher $dir/robot1.yaml" \
    >"$dir/robot1.log" 2>&1 &
  local r1=$!
  ip netns exec "$tag-robot2" $on_host "mount -t tmpfs tmpfs /dev/shm && exec $launcher $dir/robot2.yaml" \
    >"$dir/robot2.log" 2>&1 &
  local r2=$!
  pids+=("$r1" "$r2")
  wait "$r1" || { echo "$0: robot1 failed; logs in $dir" >&2; exit 1; }
  wait "$r2" || { echo "$0: robot2 failed; logs in $dir" >&2; exit 1; }
  sleep 2
  kill -INT $fleet_pid
  wait $fleet_pid || true
  for port in 1 2; do
    local robot="robot$port" rx_bytes rx_packets
    read -r rx_bytes rx_packets < <(ip -s -n "$tag-switch" link show "port$port" | sed -n 4p | awk '{print $1, $2}')
    local keyframes
    keyframes=0
    if [[ -s "$dir/recorded/$robot/keyframes.tum" ]]; then
      keyframes=$(( $(grep -c . "$dir/recorded/$robot/keyframes.tum") - 1 ))  # less the header
    fi
    printf '| %s | %s | %d | %d | %.1f | %d |\n' "$name" "$robot" "$keyframes" "$rx_packets" \
      "$(echo "$rx_bytes / $seconds / 1024" | bc -l)" "$rx_bytes"
  done
}

echo "$seconds s of coop_like per robot at real time; logs and recordings in $work"
echo
echo "| fleet host reads | robot | keyframes | datagrams | KiB/s | bytes |"
echo "|---|---|---:|---:|---:|---:|"
run_case "keyframes" "{topic: semmap/keyframes, write_clouds: false}, {topic: semmap/poses}, {topic: semmap/people}"
run_case "keyframes + map cloud" "{topic: semmap/keyframes, write_clouds: false}, {topic: semmap/poses}, {topic: semmap/people}, {topic: semmap/map_cloud, write_clouds: false}"
