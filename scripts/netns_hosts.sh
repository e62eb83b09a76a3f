#!/usr/bin/env bash
# Simulated hosts on this machine: one network namespace per host, joined by a bridge in a
# namespace of its own, each host with one address on 10.231.0.0/24 and nothing else (no route
# out, no other interface). Used by the multi-host fleet test; also handy for trying a fleet by
# hand (docs/fleet.md).
#
#   scripts/netns_hosts.sh up TAG HOST...   e.g. up t1 fleet robot1 robot2
#       namespace "TAG-HOST" per host, address 10.231.0.(index+1), printed as "HOST ADDRESS NAMESPACE"
#   scripts/netns_hosts.sh down TAG HOST...
#
# Run a process on a host with its own /dev/shm too (a host does not share memory with another):
#   ip netns exec TAG-HOST unshare -m sh -c 'mount -t tmpfs tmpfs /dev/shm && exec CMD'
# Needs root (CAP_NET_ADMIN, CAP_SYS_ADMIN) and iproute2.
set -euo pipefail

usage() {
  echo "usage: $0 up|down TAG HOST..." >&2
  exit 2
}
[[ $# -ge 3 ]] || usage
action=$1
tag=$2
shift 2
hosts=("$@")
switch="${tag}-switch"
[[ ${#tag} -le 8 ]] || { echo "$0: TAG '$tag' is longer than 8 characters" >&2; exit 2; }
[[ ${#hosts[@]} -le 250 ]] || { echo "$0: at most 250 hosts" >&2; exit 2; }

# IPv4 only: IPv6 would send its own link-local multicast (neighbour discovery), and the test
# counts multicast frames on the switch to show semmap sends none.
no_ipv6() {
  ip netns exec "$1" sh -c 'echo 1 > /proc/sys/net/ipv6/conf/all/disable_ipv6 && echo 1 > /proc/sys/net/ipv6/conf/default/disable_ipv6'
}

case "$action" in
  up)
    ip netns add "$switch"
    no_ipv6 "$switch"
    ip -n "$switch" link set lo up
    ip -n "$switch" link add br0 type bridge
    ip -n "$switch" link set br0 up
    index=0
    for host in "${hosts[@]}"; do
      ns="${tag}-${host}"
      address="10.231.0.$((index + 1))"
      ip netns add "$ns"
      no_ipv6 "$ns"
      ip -n "$ns" link set lo up
      # The host's end is eth0 in its namespace; the switch's end is port<index> on the bridge.
      ip -n "$switch" link add "port${index}" type veth peer name eth0 netns "$ns"
      ip -n "$switch" link set "port${index}" master br0 up
      ip -n "$ns" addr add "${address}/24" dev eth0
      ip -n "$ns" link set eth0 up
      echo "$host $address $ns"
      index=$((index + 1))
    done
    ;;
  down)
    status=0
    for host in "${hosts[@]}"; do
      ip netns del "${tag}-${host}" 2>/dev/null || status=1
    done
    ip netns del "$switch" 2>/dev/null || status=1
    exit $status
    ;;
  *) usage ;;
esac
