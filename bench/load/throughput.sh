#!/usr/bin/env bash
# Throughput: 16 connections for $DURATION s at full speed (wrk, closed loop) POSTing the 20k-sample
# CSV to /v1/analyses -> requests/s, p50/p99 latency, errors; $REPEATS runs, medians reported.
# Target (issue "Hardening"): >= 1000 req/s and p99 <= 50 ms on 2 cores.
#
# Two server configurations:
#   default  -- every setting at its default. It admits workers + 4 x workers requests (10 on 2
#               cores), so of 16 connections some are refused 503 by design; those count as
#               errors (wrk: non-2xx), and "ok/s" is the rate of 200s;
#   admit16  -- RIDESPEC_QUEUE raised so that all 16 connections are admitted (16 - workers):
#               the service's throughput with no refusals.
#
# Usage: bench/load/throughput.sh        # PORT=18080 DURATION=30 REPEATS=3 CONFIGS="default admit16"
# Exit status 1 when the target is missed in the admit16 configuration. Results in $OUT.
source "$(dirname "$0")/common.sh"

DURATION=${DURATION:-30}
REPEATS=${REPEATS:-3}
CONNECTIONS=${CONNECTIONS:-16}
THREADS=${THREADS:-2}
CONFIGS=${CONFIGS:-default admit16}
command -v wrk >/dev/null || { echo "wrk not found (apt-get install wrk)" >&2; exit 1; }

build
profile_csv
machine
: >"$OUT/throughput.jsonl"
for config in $CONFIGS; do
    case $config in
        default) start_server ;;
        admit16) start_server RIDESPEC_QUEUE=$((CONNECTIONS - $(nproc) > 0 ? CONNECTIONS - $(nproc) : 0)) ;;
        *) echo "unknown config $config" >&2; exit 2 ;;
    esac
    log "$config: admits $(admission_capacity); warm-up (3 s)"
    BODY=$PROFILE wrk -t"$THREADS" -c"$CONNECTIONS" -d3s -s "$ROOT/bench/load/post.lua" "$URL/v1/analyses" >/dev/null
    for i in $(seq 1 "$REPEATS"); do
        log "$config: run $i/$REPEATS, $CONNECTIONS connections, $DURATION s; load average $(cut -d' ' -f1 /proc/loadavg)"
        cpu0=$(cpu_s)
        BODY=$PROFILE wrk -t"$THREADS" -c"$CONNECTIONS" -d"${DURATION}s" --timeout 10s \
            -s "$ROOT/bench/load/post.lua" "$URL/v1/analyses" | tee "$OUT/wrk-$config-$i.txt" >&2
        cpu1=$(cpu_s)
        tail -1 "$OUT/wrk-$config-$i.txt" |
            python3 -c "import json, sys; d = json.load(sys.stdin); d['config'] = '$config'; d['rss_hwm_kb'] = $(rss_kb VmHWM); d['server_cpu_s'] = $cpu1 - $cpu0; d['loadavg'] = '$(cut -d' ' -f1-3 /proc/loadavg)'; print(json.dumps(d))" \
            >>"$OUT/throughput.jsonl"
    done
    stop_server
done

python3 - "$OUT/throughput.jsonl" <<'EOF2'
import json, os, statistics, sys
ncpu = os.cpu_count()
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
missed = False
for config in dict.fromkeys(r["config"] for r in runs):
    rs = [r for r in runs if r["config"] == config]
    med = lambda f: statistics.median(f(r) for r in rs)
    errs = lambda r: sum(r["errors"].values())
    ok = lambda r: (r["requests"] - r["errors"]["non_2xx_3xx"]) / r["duration_s"]
    print(f"{config}: {len(rs)} runs; median {med(lambda r: r['requests_per_s']):.0f} answers/s, "
          f"{med(ok):.0f} ok/s (200); p50 {med(lambda r: r['p50_ms']):.1f} ms, "
          f"p99 {med(lambda r: r['p99_ms']):.1f} ms (all answers); errors per run "
          f"{[r['errors'] for r in rs]}; server VmHWM {max(r['rss_hwm_kb'] for r in rs) / 1024:.0f} MiB")
    print(f"    runs (ok/s, p99 ms): {[(round(ok(r)), r['p99_ms']) for r in rs]}; load average after each: "
          f"{[r['loadavg'] for r in rs]}")
    cpu_ms = med(lambda r: 1000 * r["server_cpu_s"] / max(r["requests"] - r["errors"]["non_2xx_3xx"], 1))
    print(f"    server CPU per 200 (refusals included): {cpu_ms:.2f} ms (median), i.e. at most {ncpu * 1000 / cpu_ms:.0f} /s "
          f"if the server had all {ncpu} cores to itself (no load generator, nothing else running)")
    if config == "admit16":
        hit = med(ok) >= 1000 and med(lambda r: r["p99_ms"]) <= 50 and all(errs(r) == 0 for r in rs)
        missed = not hit
        print(f"    target >= 1000 req/s, p99 <= 50 ms, no errors: {'met' if hit else 'MISSED'}")
sys.exit(1 if missed else 0)
EOF2
