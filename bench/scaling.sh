#!/usr/bin/env bash
# How `ridespec analyze` grows with samples, whole process: wall time (median of 3) and peak RSS
# at 20 k, 200 k, 2 M and 20 M samples (1 km to 1000 km at 0.05 m, bench/profile_csv.py), with
# the bytes of peak RSS per sample. The 20 M file is ~377 MB (target/, generated once).
# Usage: bench/scaling.sh        SIZES="200000 2000000" bench/scaling.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=bench/.venv
SIZES=${SIZES:-20000 200000 2000000 20000000}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check numpy
[ -x /usr/bin/time ] || { echo "needs /usr/bin/time (apt-get install time)"; exit 1; }
cargo build --release --quiet --bin ridespec
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'); load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%10s %10s %10s %12s %14s\n' samples "CSV MB" "median s" "peak MiB" "bytes/sample"
for n in $SIZES; do
    csv=target/bench-scaling-$n.csv
    case $n in
        2000000) csv=target/bench-profile-2M.csv ;;
        20000000) csv=target/bench-profile-20M.csv ;;
    esac
    [ -f "$csv" ] || "$venv/bin/python" bench/profile_csv.py "$csv" "$n"
    times=() rss=()
    for _ in 1 2 3; do
        t0=$EPOCHREALTIME
        /usr/bin/time -o target/bench-time.txt -f '%M' target/release/ridespec analyze "$csv" --units mm >/dev/null
        t1=$EPOCHREALTIME
        times+=("$(python3 -c "print($t1 - $t0)")"); rss+=("$(tail -1 target/bench-time.txt)")
    done
    t=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
    m=$(printf '%s\n' "${rss[@]}" | sort -g | tail -1)
    python3 -c "import os; n=$n; print(f'{n:10d} {os.path.getsize(\"$csv\")/1e6:10.1f} {$t:10.4f} {$m/1024:12.1f} {$m*1024/n:14.1f}')"
done
