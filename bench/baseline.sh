#!/usr/bin/env bash
# ridespec against numpy/scipy on the same operations and sizes, in ONE run of this script:
#
#   1. a virtualenv at bench/.venv with numpy and scipy (created on first use; gitignored);
#   2. bench/scipy_baseline.py measure: scipy.signal.welch (hann, nperseg 2048, noverlap 1024,
#      detrend linear, density) and the Golden Car IRI by ss2tf + lfilter and by dlsim, each the
#      median of several runs on a 1M-sample profile at 0.05 m (after checking that the Python IRI
#      reproduces the published WTP-46 value);
#   3. cargo bench --bench spectral for the matching criterion benchmarks (iri/track_iri/<N>,
#      welch/welch_2048/1000000 or welch/road_psd/<N>);
#   4. a table of both medians, the ratio and the throughput, and the targets
#      (IRI >= 100 M samples/s; Welch >= 20x scipy). Exit status 1 when a target is missed.
#
# Usage: bench/baseline.sh                      # 1M samples
#        SAMPLES="100000 1000000 2000000" REPEATS=15 bench/baseline.sh
# SAMPLES must be sizes benches/spectral.rs benchmarks: 10000 100000 1000000 2000000.
set -euo pipefail

cd "$(dirname "$0")/.."
SAMPLES=${SAMPLES:-1000000}
REPEATS=${REPEATS:-9}
DLSIM_REPEATS=${DLSIM_REPEATS:-3}
VENV=bench/.venv
OUT=target/bench-baseline
mkdir -p "$OUT"

if ! "$VENV/bin/python" -c 'import numpy, scipy' 2>/dev/null; then
    echo "== creating $VENV with numpy and scipy" >&2
    python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
    "$VENV/bin/python" -m pip install --quiet numpy scipy
fi

echo "== building the benchmark" >&2
cargo bench --bench spectral --no-run >&2

echo "== scipy baseline (samples: $SAMPLES)" >&2
since=$(date +%s)
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, where the environment sets them, slow numpy down: unset
# them for the baseline alone.
# shellcheck disable=SC2086
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$VENV/bin/python" bench/scipy_baseline.py measure \
    --samples $SAMPLES --repeats "$REPEATS" --dlsim-repeats "$DLSIM_REPEATS" >"$OUT/scipy.json"

ids=()
for n in $SAMPLES; do
    ids+=("iri/track_iri/$n")
    if [ "$n" = 1000000 ]; then ids+=("welch/welch_2048/$n"); else ids+=("welch/road_psd/$n"); fi
done
filter="^($(IFS='|'; echo "${ids[*]}"))\$"
echo "== ridespec: cargo bench --bench spectral -- --noplot '$filter'" >&2
cargo bench --bench spectral -- --noplot "$filter" >"$OUT/criterion.log" 2>&1 || {
    cat "$OUT/criterion.log" >&2
    exit 2
}

echo
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores visible), $(rustc --version)"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
"$VENV/bin/python" bench/scipy_baseline.py table --scipy "$OUT/scipy.json" --criterion target/criterion --since "$since"
