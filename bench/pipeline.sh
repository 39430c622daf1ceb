#!/usr/bin/env bash
# ridespec analyze against the numpy/scipy pipeline (bench/pipeline.py) on the same 2 M-sample CSV
# (100 km at 0.05 m, ~39 MB): whole-process wall time (median of 5) and peak RSS, side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=bench/.venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy pandas
cargo build --release --quiet --bin ridespec
csv=target/bench-profile-2M.csv
[ -f "$csv" ] || "$venv/bin/python" bench/profile_csv.py "$csv" 2000000
ls -l "$csv"
measure() {  # label, command...: prints the median wall time (s) and the peak RSS (MiB) of 5 runs
    local label=$1; shift
    local times=() rss=()
    for _ in 1 2 3 4 5; do
        /usr/bin/time -o target/bench-time.txt -f '%e %M' "$@" >/dev/null 2>&1
        local out
        out=$(tail -1 target/bench-time.txt)
        times+=("${out% *}"); rss+=("${out#* }")
    done
    local t m
    t=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 3p)
    m=$(printf '%s\n' "${rss[@]}" | sort -g | tail -1)
    printf '%-28s median %6.3f s   peak RSS %6.1f MiB\n' "$label" "$t" "$(echo "$m / 1024" | bc -l)"
    echo "$t" > "target/bench-$label.time"
}
[ -x /usr/bin/time ] || { echo "needs /usr/bin/time (apt-get install time)"; exit 1; }
measure ridespec target/release/ridespec analyze "$csv" --units mm
measure numpy-scipy env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$venv/bin/python" bench/pipeline.py "$csv" target/bench-pipeline.json
echo "ratio (numpy-scipy / ridespec): $(echo "$(cat target/bench-numpy-scipy.time) / $(cat target/bench-ridespec.time)" | bc -l | cut -c1-5)"
