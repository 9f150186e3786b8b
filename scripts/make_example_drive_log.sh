#!/usr/bin/env bash
# Makes the example drive logs of config/examples/ (README: "Identify your own
# drive"): stiction's simulator runs the sweep and presliding experiments of
# config/examples/experiments/ on config/examples/drive_joint.yaml at 10 kHz,
# and each lane CSV is rewritten as a drive's scope export would be: 2 kHz
# with jitter (consecutive samples 0.4, 0.5 or 0.6 ms apart, at random), time
# in ms, position in degrees, torque in mN·m, other column names in another
# order, and a text column the fit ignores.
# Usage: scripts/make_example_drive_log.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/bin/stiction"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for experiment in velocity-sweep presliding; do
  "$bin" --log-level warn excite --experiment "$experiment" \
    --experiments config/examples/experiments --out "$tmp"
done
# Lane CSV → scope export. Columns are found by name in the header.
to_scope() {
  awk -F, -v seed="$2" '
    NR == 1 {
      for (i = 1; i <= NF; ++i) col[$i] = i
      print "sample,drive_state,motor_torque_mNm,joint_pos_deg,time_ms"
      srand(seed); next_row = 2; n = 0
      next
    }
    NR == next_row {
      printf "%d,OP,%.4f,%.7f,%.1f\n", n++, 1e3 * $col["applied_torque_nm"],
             $col["measured_position_rad"] * 57.29577951308232, 1e3 * $col["time_s"]
      next_row += 4 + int(3 * rand())
    }' "$1"
}
to_scope "$tmp/velocity_sweep.csv" 17 > config/examples/drive_sweep.csv
to_scope "$tmp/presliding.csv" 18 > config/examples/drive_presliding.csv
wc -l config/examples/drive_sweep.csv config/examples/drive_presliding.csv
