#!/usr/bin/env bash
# Topics for multi-lane processes, measured (issue 15): `stiction bench
# topics` runs N lanes (default 16) in lockstep between a joint and a
# controller process (one participant each) in three layouts, interleaved:
# per-lane topics (the nodes' layout: a JointState and a TorqueCommand topic
# per lane), one keyed topic per kind (lane_id the key,
# idl/bench/keyed_lanes.idl), and per-lane topics with data-sharing off (the
# control: Fast DDS 2.9 uses no data-sharing for keyed types). Per run:
# discovery time, CPU of each process over the measured cycles, cycle round
# trip median and p99; the medians over the repetitions and the ratio
# keyed / per-lane.
#
# Usage: bash scripts/bench-topics.sh [BUILD_DIR] [REPETITIONS] [CYCLES] [LANES]
#        (defaults: build, 7, 5000, 16; as root the processes run SCHED_FIFO 50)
# Writes out/bench-topics/: topics.md, topics.json, topics.png (+ topics.gp,
# topics.dat) and each run's logs and JSON under runs/.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
repetitions="${2:-7}"
cycles="${3:-5000}"
lanes="${4:-16}"
bin="$build/bin/stiction"
out="$repo/out/bench-topics"
[ -x "$bin" ] || { echo "bench-topics: $bin not built" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out"
domain=$((120 + $$ % 100))

"$bin" bench topics --out "$out" --lanes "$lanes" --cycles "$cycles" --warmup 500 \
  --repetitions "$repetitions" --domain "$domain" --qos "$repo/config/qos/control_loop.xml" \
  --profile control_loop | tee "$out/summary.txt"
cat "$out/topics.md"

cat >"$out/topics.gp" <<GP
set terminal pngcairo size 1260,480
set output '$out/topics.png'
set multiplot layout 1,3 title "${lanes} lanes in lockstep, joint + controller process, ${cycles} cycles per run, $(nproc) cores (points: runs)"
set key below
set grid
set xlabel 'repetition'
set xtics 1
set style data points
set ylabel 'discovery [ms]'
plot '$out/topics.dat' using (\$2==0?\$1:1/0):3 pt 7 title 'per-lane', \
     '' using (\$2==1?\$1:1/0):3 pt 5 title 'keyed', \
     '' using (\$2==2?\$1:1/0):3 pt 9 title 'per-lane, no data-sharing'
set ylabel 'CPU of both processes per cycle [us]'
plot '$out/topics.dat' using (\$2==0?\$1:1/0):4 pt 7 title 'per-lane', \
     '' using (\$2==1?\$1:1/0):4 pt 5 title 'keyed', \
     '' using (\$2==2?\$1:1/0):4 pt 9 title 'per-lane, no data-sharing'
set ylabel 'round trip [us] (filled: median, open: p99)'
plot '$out/topics.dat' using (\$2==0?\$1:1/0):5 pt 7 lc 1 title 'per-lane', \
     '' using (\$2==0?\$1:1/0):6 pt 6 lc 1 notitle, \
     '' using (\$2==1?\$1:1/0):5 pt 5 lc 2 title 'keyed', \
     '' using (\$2==1?\$1:1/0):6 pt 4 lc 2 notitle, \
     '' using (\$2==2?\$1:1/0):5 pt 9 lc 3 title 'per-lane, no data-sharing', \
     '' using (\$2==2?\$1:1/0):6 pt 8 lc 3 notitle
unset multiplot
GP
gnuplot "$out/topics.gp" 2>/dev/null || echo "bench-topics: gnuplot failed on topics.gp" >&2
echo "bench-topics: wrote $out/topics.md, topics.json and topics.png"
