#!/usr/bin/env bash
# Real-time recovery, measured (issue 13): every lane against stalls of its
# joint and its controller (20, 100, 500 ms at t = 8 s), SIGSTOP of the joint,
# and killed-and-restarted peers — the recovery tests' own runs, their
# "[ measured ]" lines collected — then the suite's transport entry
# (transport.yaml, dds-realtime, 1 % DATA loss) RUNS times in a row, each
# lane's peak error against its in-process one (in-process peak / real-time
# peak: 1 is as good as in process, 0.5 twice the error; the improvement over
# pd would divide by the run's own pd lane, which is itself at the stability
# edge in real time), and a figure of one 500 ms controller stall.
#
# Usage: bash scripts/bench-recovery.sh [BUILD_DIR] [RUNS]   (as root: SCHED_FIFO)
# Writes out/bench-recovery/: recovery.md, transport.md, transport.png,
# stall.png (+ their .gp scripts and data), and the runs' own directories.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
runs="${2:-10}"
bin="$build/bin/stiction"
out="$repo/out/bench-recovery"
[ -x "$bin" ] || { echo "bench-recovery: $bin not built" >&2; exit 2; }
[ -f "$repo/out/identification/fitted_lugre.yaml" ] || bash "$repo/scripts/identify.sh" "$build" >/dev/null
export STICTION_FIT_DIR="$repo/out/identification"
rm -rf "$out"
mkdir -p "$out"
domain=$((100 + $$ % 100))

# 1. The stall / stop / restart matrix (recovery_test, one run of each case,
#    every lane group in every case; CI runs one group per case).
STICTION_RECOVERY_ALL_GROUPS=1 "$build/bin/recovery_test" --gtest_filter='RecoveryStall.*:Recovery.JointStopped*:Recovery.*Killed*' \
  >"$out/recovery_test.log" 2>&1 || echo "bench-recovery: some recovery tests failed (see $out/recovery_test.log)" >&2
{
  echo "| case | lane | armed after the stall's end [s] | later safe-state entries | peak error 12–18 s [rad] | in process [rad] | ratio | peak torque after [N·m] | longest rejected run |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
  sed -n 's/^\[ measured \] \(.*\) lane \([^:]*\): armed \([0-9.na-]*\) s after the stall.s end (later safe-state entries \([0-9]*\)), peak error \([0-9.e+-]*\) rad (in process \([0-9.e+-]*\), ratio \([0-9.na-]*\); [0-9.e+-]* with the later entries), peak |τ| after the stall \([0-9.]*\) N·m .*longest rejected run \([0-9]*\)$/| \1 | \2 | \3 | \4 | \5 | \6 | \7 | \8 | \9 |/p' \
    "$out/recovery_test.log"
} >"$out/recovery.md"
cat "$out/recovery.md"

# 2. The suite's transport entry, RUNS times (as the suite runs it: no recorder).
scenario="$repo/config/scenarios/transport.yaml"
"$bin" --log-level warn compare --scenario "$scenario" --out "$out/transport-inproc" >/dev/null
for i in $(seq 1 "$runs"); do
  "$bin" --log-level warn compare --scenario "$scenario" --transport dds-realtime --drop-data-percent 1 --no-recorder \
    --domain "$domain" --out "$out/transport-$i" >/dev/null 2>"$out/transport-$i.err" ||
    echo "bench-recovery: transport run $i failed: $(tail -1 "$out/transport-$i.err")" >&2
done
# lane and peak error, from a report.md table row ("| lane | … | 4.851e-03 | …").
improvements() {
  awk -F'|' '/^\| [^-]/ && $6 ~ /×/ {gsub(/ /, "", $2); v = $4; gsub(/ /, "", v); print $2, v}' "$1" | sort
}
improvements "$out/transport-inproc/report.md" >"$out/transport-inproc.txt"
{
  printf "| run |"
  awk '{printf " %s |", $1}' "$out/transport-inproc.txt"
  echo
  printf "|---|"
  awk '{printf "---:|"}' "$out/transport-inproc.txt"
  echo
  printf "| in process |"
  awk '{printf " %.3e |", $2}' "$out/transport-inproc.txt"
  echo
  for i in $(seq 1 "$runs"); do
    if [ -f "$out/transport-$i/report.md" ]; then
      improvements "$out/transport-$i/report.md" >"$out/transport-$i.txt"
      printf "| %d |" "$i"
      join "$out/transport-inproc.txt" "$out/transport-$i.txt" 2>/dev/null |
        awk '{r = ($3 > 0) ? $2 / $3 : 0; printf " %.3e (%.2f) |", $3, r}'
      echo
      join "$out/transport-inproc.txt" "$out/transport-$i.txt" 2>/dev/null |
        awk -v run="$i" -v dir="$out" '{r = ($3 > 0) ? $2 / $3 : 0; print run, r >>(dir "/transport-" $1 ".dat")}' 
    else
      echo "| $i | failed: $(tail -1 "$out/transport-$i.err") |"
    fi
  done
} >"$out/transport.md"
echo
echo "transport.yaml over dds-realtime, 1 % DATA loss: peak error [rad] (in-process peak / this peak)"
cat "$out/transport.md"

plots=""
while read -r lane _; do
  [ -f "$out/transport-$lane.dat" ] || continue
  plots="$plots, '$out/transport-$lane.dat' using 1:2 with linespoints pt 7 title '$lane'"
done <"$out/transport-inproc.txt"
cat >"$out/transport.gp" <<EOF
set terminal pngcairo size 900,500
set output '$out/transport.png'
set title "transport.yaml, dds-realtime, 1 % DATA loss: in-process peak error / real-time peak error"
set xlabel 'run'
set ylabel 'ratio to in process'
set yrange [0:1.3]
set xrange [0.5:$runs.5]
set key outside right
set grid ytics
plot 0.5 with lines dt 2 lc rgb 'red' title 'bound 0.5'$plots
EOF
gnuplot "$out/transport.gp" 2>/dev/null || echo "bench-recovery: gnuplot failed on transport.gp" >&2

# 3. One 500 ms controller stall, seen in the lanes' CSVs.
cat >"$out/stall.yaml" <<EOF
name: stall
servo_period_s: 0.001
duration_s: 12.0
steady_state_from_s: 6.0
seed: 1
joint: $repo/config/joints/nominal.yaml
trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}
lanes:
  - {name: model, compensator: $repo/config/compensators/model_lugre.yaml}
  - {name: srwnn-tuned, compensator: $repo/config/compensators/srwnn_tuned.yaml}
EOF
"$bin" --log-level warn compare --scenario "$out/stall.yaml" --transport dds-realtime --no-recorder \
  --inject-stall-ms 500 --inject-stall-at-s 8 --inject-stall-node control --domain "$domain" \
  --out "$out/stall" >/dev/null
cat >"$out/stall.gp" <<EOF
set terminal pngcairo size 1000,700
set output '$out/stall.png'
set datafile separator ','
set multiplot layout 2,1 title "500 ms controller stall at t = 8 s (dds-realtime): safe state, re-entry, tracking again"
set xrange [7.8:9.6]
set ylabel 'error θd − θ [rad]'
set grid
plot '$out/stall/model.csv' using 1:8 every ::1 with lines title 'model', \\
     '$out/stall/srwnn-tuned.csv' using 1:8 every ::1 with lines title 'srwnn-tuned'
set ylabel 'applied torque [N·m]'
set xlabel 't [s]'
plot '$out/stall/model.csv' using 1:11 every ::1 with lines title 'model', \\
     '$out/stall/srwnn-tuned.csv' using 1:11 every ::1 with lines title 'srwnn-tuned'
unset multiplot
EOF
gnuplot "$out/stall.gp" 2>/dev/null || echo "bench-recovery: gnuplot failed on stall.gp" >&2
echo
echo "wrote $out/recovery.md, transport.md, transport.png, stall.png"
