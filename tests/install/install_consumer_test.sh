#!/usr/bin/env bash
# ctest install_consumer: `cmake --install BUILD --prefix TMP`, then builds
# tests/install/consumer against TMP (find_package(stiction)), runs it and
# checks what it prints; also runs the installed `stiction` binary, which must
# find its config in TMP/share/stiction/config, and runs the installed paper
# scenario with --fit-dir (fits made by the installed excite and fit; without
# them, one line saying what to run). Every step is time-bounded.
#   install_consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/stiction_install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

fail() { echo "install_consumer: FAIL: $*" >&2; exit 1; }

timeout 120 cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" ||
  { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/stiction share/stiction/config/qos/ros2_mirror.xml \
         share/stiction/config/scenarios/paper.yaml include/stiction/core/friction.h \
         include/stiction/identification/fit.h lib/cmake/stiction/stictionConfig.cmake \
         lib/cmake/stiction/stictionConfigVersion.cmake lib/cmake/stiction/stictionTargets.cmake; do
  [ -e "$prefix/$f" ] || fail "missing $prefix/$f"
done

timeout 120 cmake -S "$source_dir/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; fail "configuring the consumer against $prefix"; }
timeout 400 cmake --build "$work/consumer" >"$work/build.log" 2>&1 ||
  { cat "$work/build.log"; fail "building the consumer"; }
timeout 120 "$work/consumer/stiction_consumer" "$prefix/share/stiction/config" >"$work/out.txt" ||
  { cat "$work/out.txt"; fail "the consumer exited non-zero"; }
cat "$work/out.txt"

value() { awk -v k="$1" '$1 == k { print $2 }' "$work/out.txt"; }
# |value − expected| <= tolerance, or fail.
near() {
  local v
  v=$(value "$1")
  [ -n "$v" ] || fail "no '$1' line"
  awk -v v="$v" -v e="$2" -v t="$3" 'BEGIN { d = v - e; if (d < 0) d = -d; exit !(d <= t) }' ||
    fail "$1 = $v, expected $2 ± $3"
}
near lugre_friction_nm 0.88 1e-6         # Stribeck curve at 0.1 rad/s
near srwnn_torque_nm 2 1e-9              # kv·Λ·e = 40·5·0.01 (ė = 0 on the first step)
near srwnn_tracking_error_rad 0.01 1e-12
near fit_usable 1 0
near fit_coulomb_nm 0.85 0.0085          # the nominal joint, within 1 %
near fit_static_nm 1.2 0.012
near fit_sigma2_nm_s_rad 0.3 0.003

# The installed binary runs from the prefix and finds its installed config.
"$prefix/bin/stiction" --version | grep -q '^stiction ' || fail "stiction --version"
timeout 30 "$prefix/bin/stiction" joint --help >"$work/help.txt" || fail "stiction joint --help"
grep -q "$prefix/share/stiction/config/qos/control_loop.xml" "$work/help.txt" ||
  { cat "$work/help.txt"; fail "the installed stiction does not default to its installed config"; }

# The installed stiction runs the paper scenario from its installed config, with
# the fit directory given; the fits are made by the installed stiction too. It
# runs in an empty working directory: no out/identification, as on a fresh
# machine, and STICTION_FIT_DIR unset.
config=$prefix/share/stiction/config
stiction() { (cd "$work" && env -u STICTION_FIT_DIR timeout 120 "$prefix/bin/stiction" "$@"); }
set +e
stiction compare --scenario "$config/scenarios/paper.yaml" --out "$work/paper" \
  >"$work/nofit.out" 2>"$work/nofit.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || { cat "$work/nofit.err"; fail "compare without a fit: exit $rc, expected 2"; }
[ "$(wc -l <"$work/nofit.err")" -eq 1 ] ||
  { cat "$work/nofit.err"; fail "compare without a fit: not one line"; }
grep -q "fitted_lugre.yaml does not exist yet.*make it with scripts/identify.sh" "$work/nofit.err" ||
  { cat "$work/nofit.err"; fail "compare without a fit does not say what to run"; }
[ ! -e "$work/paper" ] || fail "compare without a fit wrote $work/paper"
stiction --log-level warn excite --experiment all --out "$work/fits" >"$work/excite.log" ||
  { cat "$work/excite.log"; fail "installed stiction excite"; }
stiction --log-level warn fit --data "$work/fits/velocity_sweep.csv" \
  --data "$work/fits/presliding.csv" --model lugre --out "$work/fits/fitted_lugre.yaml" \
  >"$work/fit.log" || { cat "$work/fit.log"; fail "installed stiction fit"; }
stiction --log-level warn compare --scenario "$config/scenarios/paper.yaml" \
  --fit-dir "$work/fits" --out "$work/paper" >"$work/paper.md" ||
  { cat "$work/paper.md"; fail "installed stiction compare --fit-dir"; }
cat "$work/paper.md"
for lane in pd model srwnn srwnn-tuned; do
  grep -q "^| $lane | " "$work/paper.md" || fail "no lane $lane in the installed paper run"
done
# The model lane compensates (the README's paper table: far below pd's 4.9e-3 rad).
model_peak=$(awk -F'|' '$2 == " model " { gsub(/ /, "", $4); print $4 }' "$work/paper.md")
awk -v v="$model_peak" 'BEGIN { exit !(v > 0 && v < 1e-4) }' ||
  fail "installed paper run: model peak error $model_peak rad, expected < 1e-4"
echo "install_consumer: ok"
