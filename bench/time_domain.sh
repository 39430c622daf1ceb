#!/usr/bin/env bash
# The cost of the time domain in `ridespec analyze` (issue 20's target: at most 2 times the same
# analysis without it): the 2 M-sample CSV of bench/pipeline.sh (100 km at 0.05 m, ~39 MB) at one
# speed, 80 km/h (444 samples/s of simulation), with and without --time-domain, alternating, in
# one run: whole-process wall time (bash's EPOCHREALTIME), the median of ROUNDS (5) each, and the
# ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${ROUNDS:-5}
venv=bench/.venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check numpy
cargo build --release --quiet --bin ridespec
csv=target/bench-profile-2M.csv
[ -f "$csv" ] || "$venv/bin/python" bench/profile_csv.py "$csv" 2000000
bin=target/release/ridespec
run() {  # the wall time (s, to the microsecond) of one analysis with the extra flags "$@"
    local t0=$EPOCHREALTIME
    "$bin" analyze "$csv" --units mm --speeds-kmh 80 "$@" >/dev/null 2>&1
    echo "$EPOCHREALTIME - $t0" | bc -l | xargs printf '%.4f\n'
}
without=() with=()
for _ in $(seq "$ROUNDS"); do
    without+=("$(run)")
    with+=("$(run --time-domain)")
done
median() { printf '%s\n' "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }
a=$(median "${without[@]}") b=$(median "${with[@]}")
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
printf 'ridespec analyze, 2 M samples, 80 km/h:        median %6.4f s (%s)\n' "$a" "${without[*]}"
printf 'the same with --time-domain:                   median %6.4f s (%s)\n' "$b" "${with[*]}"
printf 'ratio %.2f (target at most 2)\n' "$(echo "$b / $a" | bc -l)"
