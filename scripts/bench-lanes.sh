#!/usr/bin/env bash
# Lanes per machine, measured (issue 15): N SRWNN lanes (the paper's
# compensator, the nominal joint) over dds-realtime in one joint process and
# one controller process (compare's default layout, no recorder), for N in
# LANES; per N the late wake-ups of the joint's loop, the worst lane's applied
# and missing commands, the safe-state entries of all lanes, and the CPU the
# processes used (user + system of compare and the nodes it waited for). Then
# lockstep cycles per second at 1, 16 and 64 lanes, and the old layout (a
# joint and a controller process per lane) against the new one at 3 lanes,
# in the same run. Before and after, `stiction bench wakeup` measures the
# machine's own timer (a SCHED_FIFO thread sleeping to a 1 ms schedule, no
# DDS): a host whose hypervisor is busy wakes that thread late too, and the
# lanes' figures must be read against it.
#
# Usage: bash scripts/bench-lanes.sh [BUILD_DIR] [DURATION_S] [LANES...]
#        (as root: the nodes run SCHED_FIFO)
# Writes out/bench-lanes/: lanes.md, lanes.png (+ lanes.gp, lanes.dat) and the
# runs' own directories (report.md of each, with its per-lane transport table).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
duration="${2:-10}"
shift $(($# > 2 ? 2 : $#))
lanes_list=("$@")
[ ${#lanes_list[@]} -gt 0 ] || lanes_list=(1 3 6 16 32 64)
bin="$build/bin/stiction"
out="$repo/out/bench-lanes"
[ -x "$bin" ] || { echo "bench-lanes: $bin not built" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out"
domain=$((120 + $$ % 100))

# scenario N FILE: N srwnn lanes j1..jN on the nominal joint. The paper's
# fixed-scale network (srwnn_paper.yaml), kept so that the capacity table is
# comparable across sessions; on this trajectory and joint it is the right
# scale. The self-scaling srwnn.yaml costs about 2 % more per step
# (`build/bin/core_bench --benchmark_filter=Srwnn --benchmark_repetitions=5`:
# median CPU 199 ns against 195 ns, session 10, host busy with builds).
scenario() {
  {
    echo "name: lanes-$1"
    echo "description: \"$1 SRWNN lanes on the nominal joint (bench-lanes.sh)\""
    echo "servo_period_s: 0.001"
    echo "duration_s: $duration"
    echo "steady_state_from_s: 0.0"
    echo "seed: 1"
    echo "joint: $repo/config/joints/nominal.yaml"
    echo "trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}"
    echo "lanes:"
    for ((i = 1; i <= $1; i++)); do
      echo "  - name: j$i"
      echo "    compensator: $repo/config/compensators/srwnn_paper.yaml"
    done
  } >"$2"
}

# run NAME N TRANSPORT [ARGS...]: one compare, timed; prints
# "exit cpu_s wall_s".
run() {
  local name="$1" n="$2" transport="$3"
  shift 3
  scenario "$n" "$out/$name.yaml"
  local status=0
  /usr/bin/time -f "%U %S %e" -o "$out/$name.time" \
    "$bin" --log-level warn compare --scenario "$out/$name.yaml" --transport "$transport" \
    --no-recorder --allow-overcommit --domain "$domain" --out "$out/$name" "$@" \
    >"$out/$name.out" 2>"$out/$name.err" || status=$?
  tail -1 "$out/$name.time" | awk -v s="$status" '{printf "%d %.2f %.2f\n", s, $1 + $2, $3}' 
}

# The per-lane transport rows of a report.md: lane cycles applied late
# missing rejected late_wakeups max_lateness safe_entries.
transport_rows() {
  awk -F'|' '/^\| [^-]/ && NF == 11 && $3 ~ /^ *[0-9]+ *$/ {
    for (i = 2; i <= 10; i++) { gsub(/ /, "", $i) } print $2, $3, $4, $5, $6, $7, $8, $9, $10 }' "$1"
}

# A number of the joint's stats JSON (one key per line).
stat() { sed -n "s/^  \"$2\": \([0-9.e+-]*\),\{0,1\}$/\1/p" "$1" | head -1; }

baseline() {
  "$bin" bench wakeup --duration 5 --out "$out/wakeup-$1.json" | sed 's/^bench wakeup: //'
}
echo "machine before: $(baseline before)" >"$out/baseline.txt"
{
  echo "| lanes | late wake-ups | max lateness [ms] | worst lane applied | worst lane missing | safe-state entries (all lanes) | CPU [cores] | CPU per lane [% of a core] | result |"
  echo "|---:|---:|---:|---:|---:|---:|---:|---:|---|"
} >"$out/lanes.md"
: >"$out/lanes.dat"
cycles=$(awk -v d="$duration" 'BEGIN { printf "%d", d * 1000 }')
for n in "${lanes_list[@]}"; do
  read -r status cpu wall < <(run "rt-$n" "$n" dds-realtime)
  stats="$out/rt-$n/nodes/joint.stats.json"
  if [ "$status" -eq 0 ] && [ -f "$stats" ]; then
    late=$(stat "$stats" late_cycles)
    lateness=$(stat "$stats" max_wakeup_lateness_us)
    read -r applied missing safe < <(transport_rows "$out/rt-$n/report.md" |
      awk 'NR == 1 || $3 < a { a = $3 } { if ($5 > m) m = $5; s += $9 } END { print a, m, s }')
    awk -v n="$n" -v late="$late" -v lat="$lateness" -v a="$applied" -v m="$missing" -v s="$safe" \
      -v cpu="$cpu" -v wall="$wall" -v c="$cycles" 'BEGIN {
        cores = cpu / wall
        printf "| %d | %d (%.2f %%) | %.2f | %.2f %% | %d | %d | %.2f | %.1f | completed |\n",
          n, late, 100 * late / c, lat / 1000, 100 * a / c, m, s, cores, 100 * cores / n }' >>"$out/lanes.md"
    awk -v n="$n" -v late="$late" -v a="$applied" -v cpu="$cpu" -v wall="$wall" -v c="$cycles" \
      'BEGIN { printf "%d %.3f %.3f %.3f\n", n, 100 * late / c, 100 * (c - a) / c, 100 * cpu / wall / n }' >>"$out/lanes.dat"
  else
    reason=$(tail -1 "$out/rt-$n.err" | cut -c1-120)
    awk -v n="$n" -v cpu="$cpu" -v wall="$wall" -v r="$reason" \
      'BEGIN { printf "| %d | — | — | — | — | — | %.2f | %.1f | failed: %s |\n", n, cpu / wall, 100 * cpu / wall / n, r }' >>"$out/lanes.md"
  fi
done

{
  echo
  echo "| lockstep lanes | cycles per second (every lane answered each cycle) | cycle round trip median [µs] | p99 [µs] |"
  echo "|---:|---:|---:|---:|"
} >>"$out/lanes.md"
for n in 1 16 64; do
  read -r status _ _ < <(run "lockstep-$n" "$n" dds-lockstep --timeout 900)
  stats="$out/lockstep-$n/nodes/joint.stats.json"
  if [ "$status" -eq 0 ] && [ -f "$stats" ]; then
    awk -v n="$n" -v r="$(stat "$stats" rate_hz)" -v m="$(stat "$stats" round_trip_median_us)" \
      -v p="$(stat "$stats" round_trip_p99_us)" 'BEGIN { printf "| %d | %.0f | %.0f | %.0f |\n", n, r, m, p }' >>"$out/lanes.md"
  else
    echo "| $n | failed: $(tail -1 "$out/lockstep-$n.err" | cut -c1-120) | | |" >>"$out/lanes.md"
  fi
done

{
  echo
  echo "| 3 lanes, dds-realtime | processes | late wake-ups (worst process) | worst lane applied | safe-state entries | CPU [cores] |"
  echo "|---|---:|---:|---:|---:|---:|"
} >>"$out/lanes.md"
for layout in old new; do
  if [ "$layout" = old ]; then extra=(--lanes-per-process 1); else extra=(); fi
  read -r status cpu wall < <(run "layout-$layout" 3 dds-realtime "${extra[@]}")
  report="$out/layout-$layout/report.md"
  if [ "$status" -eq 0 ] && [ -f "$report" ]; then
    read -r late applied safe < <(transport_rows "$report" |
      awk 'NR == 1 || $3 < a { a = $3 } { if ($7 > l) l = $7; s += $9 } END { print l, a, s }')
    awk -v l="$layout" -v p="$(grep -o '[0-9]* processes' "$report" | cut -d' ' -f1)" -v late="$late" \
      -v a="$applied" -v s="$safe" -v cpu="$cpu" -v wall="$wall" -v c="$cycles" \
      'BEGIN { printf "| %s | %d | %d | %.2f %% | %d | %.2f |\n", l == "old" ? "a pair of processes per lane" : "one joint + one controller process", p, late, 100 * a / c, s, cpu / wall }' >>"$out/lanes.md"
  else
    echo "| $layout | failed: $(tail -1 "$out/layout-$layout.err" | cut -c1-120) | | | | |" >>"$out/lanes.md"
  fi
done
echo "machine after:  $(baseline after)" >>"$out/baseline.txt"
{
  echo
  echo "Timer baseline (\`stiction bench wakeup --duration 5\`, no DDS):"
  echo
  sed 's/^/    /' "$out/baseline.txt"
} >>"$out/lanes.md"
cat "$out/lanes.md"

cat >"$out/lanes.gp" <<EOF
set terminal pngcairo size 900,520
set output '$out/lanes.png'
set title "dds-realtime, one joint + one controller process, ${duration} s at 1 kHz, $(nproc) cores"
set xlabel 'lanes'
set logscale x 2
set ylabel '% of cycles'
set y2label 'CPU per lane [% of a core]'
set ytics nomirror
set y2tics
set key top left
set grid
plot '$out/lanes.dat' using 1:2 with linespoints pt 7 lw 2 title 'late wake-ups', \
     '$out/lanes.dat' using 1:3 with linespoints pt 5 lw 2 title 'worst lane: not applied', \
     '$out/lanes.dat' using 1:4 axes x1y2 with linespoints pt 9 lw 2 dt 2 title 'CPU per lane (right axis)'
EOF
gnuplot "$out/lanes.gp" 2>/dev/null || echo "bench-lanes: gnuplot failed on lanes.gp" >&2
echo "bench-lanes: wrote $out/lanes.md and $out/lanes.png"
