#!/usr/bin/env bash
# CSV parsing: ridespec's streaming reader against pandas.read_csv on the SAME bytes, in one run.
#
#   1. bench/.venv with numpy and pandas (created on first use; gitignored);
#   2. the 2 M-row benchmark profile (bench/profile_csv.py, ~36 MB, as bench/pipeline.sh uses);
#   3. pandas.read_csv(BytesIO) with the C engine, median of REPEATS runs (bench/parse_baseline.py);
#   4. cargo bench --bench formats 'parse/file' with RIDESPEC_BENCH_CSV pointing at the same file
#      (the reader fed 64 KiB chunks as a request body arrives), criterion's median;
#   5. both medians, MB/s and the ratio. Exit status 1 when ridespec is under 500 MB/s or under
#      twice pandas.read_csv's (C engine) speed.
#
# Usage: bench/parse.sh            REPEATS=15 bench/parse.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=bench/.venv
REPEATS=${REPEATS:-9}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check numpy pandas
csv=target/bench-profile-2M.csv
[ -f "$csv" ] || "$venv/bin/python" bench/profile_csv.py "$csv" 2000000
out=target/bench-parse
mkdir -p "$out"

echo "== building the benchmark" >&2
cargo bench --bench formats --no-run >&2
echo "== pandas.read_csv, $REPEATS runs" >&2
"$venv/bin/python" bench/parse_baseline.py "$csv" --repeats "$REPEATS" >"$out/pandas.json"
bytes=$(stat -c %s "$csv")
echo "== ridespec: cargo bench --bench formats -- parse/file" >&2
RIDESPEC_BENCH_CSV=$csv cargo bench --bench formats -- --noplot "^parse/file/$bytes\$" \
    >"$out/criterion.log" 2>&1 || { cat "$out/criterion.log" >&2; exit 2; }

echo
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores visible), $(rustc --version)"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
"$venv/bin/python" - "$out/pandas.json" "target/criterion/parse/file/$bytes/new/estimates.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))["median"]["point_estimate"] / 1e9
mb = p["bytes"] / 1e6
print(f"{p['rows']} rows, {mb:.1f} MB (pandas {p['pandas']})")
print(f"{'':28} {'median':>10} {'MB/s':>8} {'ratio':>7}")
print(f"{'ridespec TextReader':28} {r * 1e3:8.1f} ms {mb / r:8.0f} {1:7.1f}")
for k, label in [("pandas_c", "pandas.read_csv (C)"), ("pandas_pyarrow", "pandas.read_csv (pyarrow)")]:
    if k in p:
        t = p[k]["median_s"]
        print(f"{label:28} {t * 1e3:8.1f} ms {mb / t:8.0f} {t / r:7.1f}x slower")
ok = mb / r >= 500
print(f"target >= 500 MB/s: {'met' if ok else 'MISSED'}")
fast = p["pandas_c"]["median_s"] / r >= 2
print(f"target >= 2x pandas.read_csv (C): {'met' if fast else 'MISSED'}")
sys.exit(0 if ok and fast else 1)
PY
