# shellcheck shell=bash disable=SC2034  # sourced by tests/lab/lab.sh, which reads LAB_* and NS_*
# The network lab's hosts (tests/lab/lab.sh): one Linux network namespace per host (the
# tracking server, the master, replicas 0..7) and one more, the switch, holding a bridge;
# each host has one veth pair, `eth0` in the host and `pNAME` on the bridge. All of it is
# made here and deleted by lab_down, on every exit path (the caller's trap). The hosts'
# addresses (TEST-NET-1, 192.0.2.0/24, RFC 5737) exist only inside these namespaces:
# nothing is added to the namespace this script runs in, and nothing routes out.
#
#   lab_can_run        0 where namespaces can be made (root, `ip netns add` works)
#   lab_up             make the switch and the ten hosts (LAB_HOSTS)
#   lab_exec HOST CMD  run CMD inside HOST's namespace (exec: the pid is CMD's)
#   lab_rate HOST RATE rate-limit HOST's link both ways with tc tbf (e.g. 1gbit, 100mbit)
#   lab_link HOST up|down   take HOST's link down (a partition) and back
#   lab_down           delete every namespace made (their veths go with them)

LAB_PREFIX="imclab$$"
LAB_NET=192.0.2
LAB_GROUP=239.255.77.1  # the sync buffer's multicast group
LAB_HOSTS=(track master r0 r1 r2 r3 r4 r5 r6 r7)
declare -A LAB_ADDR=([track]=$LAB_NET.1 [master]=$LAB_NET.2)
for _i in 0 1 2 3 4 5 6 7; do LAB_ADDR[r$_i]=$LAB_NET.$((10 + _i)); done
unset _i
LAB_MADE=()

lab_ns() { echo "$LAB_PREFIX-$1"; }

# lab_can_run: prints why not (on stdout) and fails where this user cannot make namespaces.
lab_can_run() {
  if [ "$(id -u)" != 0 ]; then
    echo "network namespaces need root (uid $(id -u))"
    return 1
  fi
  if ! command -v ip >/dev/null; then
    echo "no 'ip' command (iproute2)"
    return 1
  fi
  local probe="$LAB_PREFIX-probe" why
  if ! why=$(ip netns add "$probe" 2>&1); then
    echo "'ip netns add' failed: $why"
    return 1
  fi
  if ! why=$(ip -n "$probe" link add lab-probe type bridge 2>&1); then
    ip netns del "$probe" 2>/dev/null
    echo "no bridge device in a namespace: $why"
    return 1
  fi
  ip netns del "$probe"
}

lab_add_ns() {
  ip netns add "$(lab_ns "$1")" || return 1
  LAB_MADE+=("$(lab_ns "$1")")
  ip -n "$(lab_ns "$1")" link set lo up
}

lab_up() {
  local sw host ns
  sw=$(lab_ns sw)
  lab_add_ns sw || return 1
  ip -n "$sw" link add br0 type bridge || return 1
  # No IGMP snooping: the group's datagrams flood to every port, as on a plain switch.
  ip -n "$sw" link set br0 type bridge mcast_snooping 0 || return 1
  ip -n "$sw" link set br0 up || return 1
  for host in "${LAB_HOSTS[@]}"; do
    ns=$(lab_ns "$host")
    lab_add_ns "$host" || return 1
    ip -n "$sw" link add "p$host" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$sw" link set "p$host" master br0 up || return 1
    ip -n "$ns" addr add "${LAB_ADDR[$host]}/24" dev eth0 || return 1
    ip -n "$ns" link set eth0 up || return 1
    # The multicast sync buffer leaves (and is joined) on eth0, the host's only link.
    ip -n "$ns" route add 224.0.0.0/4 dev eth0 || return 1
  done
}

lab_exec() {
  local host=$1
  shift
  exec ip netns exec "$(lab_ns "$host")" "$@"
}

# lab_rate HOST RATE: a token bucket on both ends of HOST's link (what the bridge sends
# to HOST and what HOST sends), 10 ms of RATE as its burst (at least 64 KiB).
lab_rate() {
  local host=$1 rate=$2 bits burst
  case "$rate" in
    *gbit) bits=$((${rate%gbit} * 1000000000)) ;;
    *mbit) bits=$((${rate%mbit} * 1000000)) ;;
    *) echo "lab_rate: RATE like 1gbit or 100mbit, got '$rate'" >&2 && return 1 ;;
  esac
  burst=$((bits / 8 / 100))
  [ "$burst" -ge 65536 ] || burst=65536
  ip netns exec "$(lab_ns sw)" tc qdisc replace dev "p$host" root tbf rate "$rate" burst "$burst" latency 200ms &&
    ip netns exec "$(lab_ns "$host")" tc qdisc replace dev eth0 root tbf rate "$rate" burst "$burst" latency 200ms
}

lab_link() { ip -n "$(lab_ns sw)" link set "p$1" "$2"; }

lab_down() {
  local ns
  for ns in "${LAB_MADE[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  LAB_MADE=()
}
