#!/usr/bin/env bash
# The batch, whole process: `ridespec analyze --jobs 1 DIR` beside `--jobs 2 DIR` on the same
# FILES (12) profiles of 20 k to 200 k samples at 0.25 m (5 to 50 km each: the measured
# examples/profiles/sorel_profile_1.txt tiled, every other copy reversed so that the road stays
# continuous, each file's roughness at its own scale), timed by hyperfine (median of RUNS, after
# 3 warm-up runs). Prints the medians, the speed-up jobs 1 / jobs 2 (target: at least 1.8 on 2
# cores), and the km of profile analysed per second and per core-second (user + system CPU).
# The machine is shared: it prints the load before and after; rerun when it is above about 1.
# Usage: bench/batch.sh        RUNS=30 FILES=24 bench/batch.sh
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-15}
FILES=${FILES:-12}
if ! command -v hyperfine >/dev/null; then
    echo "hyperfine is not installed: installing the Debian package (apt-get install hyperfine)"
    apt-get install -y -qq hyperfine >/dev/null ||
        { apt-get update -qq && apt-get install -y -qq hyperfine >/dev/null; }
fi
command -v jq >/dev/null || { echo "needs jq (apt-get install jq)"; exit 1; }
cargo build --release --quiet --bin ridespec
bin=target/release/ridespec

dir=target/bench-batch/$FILES
if [ ! -f "$dir/.complete" ]; then
    rm -rf "$dir" && mkdir -p "$dir"
    for k in $(seq 0 $((FILES - 1))); do
        n=$((20000 + k * 180000 / (FILES - 1)))
        scale=$(awk -v k="$k" -v f="$FILES" 'BEGIN { printf "%.3f", 0.7 + 0.8 * k / (f - 1) }')
        awk -v n="$n" -v s="$scale" '
            { z[NR - 1] = $2; sum += $2 }
            END {
                c = NR; mean = sum / c
                for (i = 0; i < n; i++) {
                    t = int(i / c); j = i % c; if (t % 2) j = c - 1 - j
                    printf "%.2f %.4f\n", i * 0.25, mean + s * (z[j] - mean)
                }
            }' examples/profiles/sorel_profile_1.txt >"$(printf '%s/road-%02d.txt' "$dir" "$k")"
    done
    touch "$dir/.complete"
fi

# What the batch analyses, from its own output: samples and km over every file, none failed.
summary=$("$bin" analyze --summary "$dir")
files=$(jq -s 'length' <<<"$summary")
errors=$(jq -s 'map(select(has("error"))) | length' <<<"$summary")
[ "$errors" -eq 0 ] || { echo "$errors inputs failed"; exit 1; }
samples=$(jq -s 'map(.profile.samples) | add' <<<"$summary")
km=$(jq -s 'map(.profile.length_m) | add / 1000' <<<"$summary")
mb=$(du -sm "$dir" | cut -f1)

echo "machine: $(nproc) cores, $(lscpu | grep 'Model name' | sed 's/.*: *//'); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "input: $files files, $samples samples, $km km, ${mb} MB ($dir)"
json=target/bench-batch/hyperfine.json
hyperfine --style basic --warmup 3 --runs "$RUNS" --export-json "$json" \
    -n 'jobs 1' "$bin analyze --jobs 1 $dir" \
    -n 'jobs 2' "$bin analyze --jobs 2 $dir" >/dev/null
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
jq -r --argjson km "$km" '
    (["", "median s", "user+sys s", "km/s", "km per core-s"] | @tsv),
      (.results[] | [.command, (.median | . * 1000 | round / 1000),
                     ((.user + .system) | . * 1000 | round / 1000),
                     ($km / .median | round), ($km / (.user + .system) | round)] | @tsv)
' "$json" | column -t -s $'\t'
jq -r '"speed-up jobs 1 / jobs 2: \(.results[0].median / .results[1].median * 100 | round / 100) (target: at least 1.8 on 2 cores)"' "$json"
