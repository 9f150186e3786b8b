#!/usr/bin/env bash
# Lockstep round trip of the deployment options, measured with `stiction bench
# latency` (joint + PD controller, two processes): plain shared memory
# (control_loop), UDP only (udp_only), DDS Security (secure_joint /
# secure_controller), and UDP across two network namespaces linked by a veth
# pair (root). Runs the configurations interleaved, ROUNDS times each, and
# prints the median of the runs' medians, the ratio to shared memory and the
# ratio to Cyclone's ddsperf ping/pong (64 B, reliable, on this host), which
# the shared-memory run measures right after itself (--reference ddsperf).
#
# Usage: bash scripts/bench-deployment.sh [BUILD_DIR] [ROUNDS] [DURATION_S]
# Writes out/bench-deployment/<config>-<round>/latency.json and summary.txt.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
rounds="${2:-3}"
duration="${3:-10}"
bin="$build/bin/stiction"
out="$repo/out/bench-deployment"
[ -x "$bin" ] || { echo "bench-deployment: $bin not built" >&2; exit 2; }
mkdir -p "$out"

security="$out/security"
bash "$repo/config/security/make-security.sh" "$security" >/dev/null

configs=(shm udp secure)
if [ "$(id -u)" -eq 0 ] && ip netns list >/dev/null 2>&1; then
  ns_a="stiction-bench-$$-joint"
  ns_b="stiction-bench-$$-control"
  cleanup() { ip netns del "$ns_a" 2>/dev/null || true; ip netns del "$ns_b" 2>/dev/null || true; }
  trap cleanup EXIT
  ip netns add "$ns_a"
  ip netns add "$ns_b"
  ip -n "$ns_a" link set lo up
  ip -n "$ns_b" link set lo up
  ip link add "bj$$" netns "$ns_a" type veth peer name "bc$$" netns "$ns_b"
  ip -n "$ns_a" addr add 10.254.1.1/24 dev "bj$$"
  ip -n "$ns_b" addr add 10.254.1.2/24 dev "bc$$"
  ip -n "$ns_a" link set "bj$$" up
  ip -n "$ns_b" link set "bc$$" up
  ip -n "$ns_a" route add 224.0.0.0/4 dev "bj$$"  # SPDP multicast over the veth
  ip -n "$ns_b" route add 224.0.0.0/4 dev "bc$$"
  configs+=(netns)
else
  echo "bench-deployment: not root or no ip netns: skipping the namespace configuration" >&2
fi

args_for() {
  case "$1" in
    shm)    echo "--qos $repo/config/qos/control_loop.xml --profile control_loop" ;;
    udp)    echo "--qos $repo/config/qos/udp_only.xml --profile udp_only" ;;
    secure) echo "--qos $security/secure.xml --profile secure_joint --control-profile secure_controller" ;;
    netns)  echo "--qos $repo/config/qos/udp_only.xml --profile udp_only --joint-netns $ns_a --control-netns $ns_b" ;;
  esac
}

for ((r = 1; r <= rounds; r++)); do
  for c in "${configs[@]}"; do
    reference=""
    [ "$c" = shm ] && reference="--reference ddsperf --rounds 1"
    # shellcheck disable=SC2046,SC2086
    line="$("$bin" --log-level warn bench latency --out "$out/$c-$r" --duration "$duration" $reference $(args_for "$c"))"
    echo "$c round $r: $line"
  done
done

# The top-level value of KEY in latency.json (its keys are sorted: before "rounds").
value() { sed -n "s/.*\"$2\": \([0-9.e+-]*\).*/\1/p" "$1" | head -1; }
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
{
  ref="$(for ((r = 1; r <= rounds; r++)); do value "$out/shm-$r/latency.json" reference_median_us; done | median)"
  echo "| configuration | median round trip [us] | p99 [us] | rate [Hz] | vs shm | vs ddsperf (median ${ref} us) |"
  echo "|---|---:|---:|---:|---:|---:|"
  base=""
  for c in "${configs[@]}"; do
    m="$(for ((r = 1; r <= rounds; r++)); do value "$out/$c-$r/latency.json" median_us; done | median)"
    p="$(for ((r = 1; r <= rounds; r++)); do value "$out/$c-$r/latency.json" p99_us; done | median)"
    h="$(for ((r = 1; r <= rounds; r++)); do value "$out/$c-$r/latency.json" rate_hz; done | median)"
    [ -n "$base" ] || base="$m"
    printf '| %s | %.1f | %.1f | %.0f | %.2fx | %.2fx |\n' "$c" "$m" "$p" "$h" \
      "$(awk -v a="$m" -v b="$base" 'BEGIN {print a / b}')" "$(awk -v a="$m" -v b="$ref" 'BEGIN {print (b > 0) ? a / b : 0}')"
  done
} | tee "$out/summary.txt"
