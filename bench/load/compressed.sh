#!/usr/bin/env bash
# Compressed answers at full speed (issue 22): the 20 k-sample CSV (2 km at 0.1 m, 300 KB; its
# answer is 201 KB of JSON) POSTed to /v1/analyses by wrk, $CONNECTIONS connections for
# $DURATION s after a 3 s warm-up, with three Accept-Encoding headers, one after the other on the
# same server, the three in turn $ROUNDS times (ratios within a round, medians over the rounds):
#   none                     -- wrk, curl;
#   gzip, deflate            -- Python requests;
#   gzip, deflate, br, zstd  -- a browser.
# For each: requests/s (200s), server CPU per 200 (utime + stime of /proc/<pid>/stat over the
# run), the answer's bytes; during the two compressed runs, /healthz probed by curl every 50 ms
# (its max and p99). Unless FASTAPI=0, each round then runs the FastAPI + numpy/scipy peer
# (bench/fastapi/, idle beside ridespec until then) on the same CSV without compression.
# Targets: compressed >= 0.8 x uncompressed requests/s for both headers; CPU per uncompressed
# request <= 1.2 ms; /healthz max <= 20 ms during the compressed load; >= 20 x the FastAPI peer.
#
# BASELINE_BIN=<a release binary>: each round also runs that build (say the one issue 22 was
# measured on, 38a1076^) uncompressed on BASELINE_PORT, idle beside the others until its turn, and
# the CPU target is then its machine-independent form: CPU per uncompressed request at most 0.5
# times the baseline's in the same round (the issue's 1.2 ms against its 2.40 ms), the absolute
# figure printed beside it. The machine's speed moves by twice within days (2.67 ms a request on
# 2026-12-22 for the code that took 1.11 ms on 2026-12-20), a ratio within a round does not.
#
# The server: the release build, default settings but RIDESPEC_QUEUE so that every connection is
# admitted (as throughput.sh's admit16). Everything on loopback; every loop bounded.
#
# Usage: bench/load/compressed.sh   # PORT=18080 FASTAPI_PORT=18090 DURATION=10 ROUNDS=3 CONNECTIONS=16 FASTAPI=1
#        BASELINE_BIN= BASELINE_PORT=18081
# Exit status 1 when a target is missed. Results in $OUT/compressed.jsonl.
source "$(dirname "$0")/common.sh"

DURATION=${DURATION:-10}
ROUNDS=${ROUNDS:-3}
CONNECTIONS=${CONNECTIONS:-16}
THREADS=${THREADS:-2}
FASTAPI=${FASTAPI:-1}
FASTAPI_PORT=${FASTAPI_PORT:-18090}
VENV=$ROOT/bench/fastapi/.venv
if ! command -v wrk >/dev/null; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null
fi
command -v wrk >/dev/null || { echo "wrk not found (apt-get install wrk)" >&2; exit 1; }

# NO_BUILD=1: the release binary as it is (when it is known to be fresh).
[ "${NO_BUILD:-0}" = 1 ] || build
profile_csv
machine
RESULTS=$OUT/compressed.jsonl
: >"$RESULTS"

# probe_healthz SECONDS FILE: the time of one GET /healthz (s), every 50 ms for SECONDS.
probe_healthz() {
    local n
    n=$(python3 -c "print(int($1 * 20))")
    : >"$2"
    for _ in $(seq 1 "$n"); do
        curl -s -o /dev/null --max-time 5 -w '%{http_code} %{time_total}\n' "$URL/healthz" >>"$2" || true
        sleep 0.05
    done
}

# run LABEL ACCEPT_ENCODING URL: warm-up, then the measured run with the server's CPU and the
# health probes; its JSON summary appended to the results.
run() {
    local label=$1 accept=$2 url=$3 cpu0 cpu1 probe_pid bytes
    BODY=$PROFILE ACCEPT_ENCODING=$accept wrk -t"$THREADS" -c"$CONNECTIONS" -d3s \
        -s "$ROOT/bench/load/post.lua" "$url" >/dev/null
    bytes=$(curl -s -o /dev/null -w '%{size_download}' -H 'content-type: text/csv' \
        ${accept:+-H "accept-encoding: $accept"} --data-binary "@$PROFILE" "$url")
    log "$label: $CONNECTIONS connections, $DURATION s; load average $(cut -d' ' -f1-3 /proc/loadavg)"
    probe_healthz "$((DURATION - 1))" "$OUT/healthz-$label.txt" &
    probe_pid=$!
    cpu0=$(cpu_s)
    BODY=$PROFILE ACCEPT_ENCODING=$accept wrk -t"$THREADS" -c"$CONNECTIONS" -d"${DURATION}s" \
        --timeout 10s --latency -s "$ROOT/bench/load/post.lua" "$url" | tee "$OUT/wrk-compressed-$label.txt" >&2
    cpu1=$(cpu_s)
    wait "$probe_pid"
    tail -1 "$OUT/wrk-compressed-$label.txt" | python3 -c "
import json, sys
d = json.load(sys.stdin)
d.update(side='$label', accept='$accept', server_cpu_s=$cpu1 - $cpu0, answer_bytes=$bytes,
         loadavg='$(cut -d' ' -f1-3 /proc/loadavg)')
probes = [l.split() for l in open('$OUT/healthz-$label.txt') if l.strip()]
times = sorted(1e3 * float(t) for _, t in probes)
d['healthz'] = dict(n=len(times), ok=sum(c == '200' for c, _ in probes),
                    max_ms=times[-1] if times else None,
                    p99_ms=times[min(len(times) - 1, int(0.99 * len(times)))] if times else None)
print(json.dumps(d))" >>"$RESULTS"
}

# The FastAPI peer, started first and kept idle beside ridespec: a round runs it after the three
# headers, so that its ratio is taken within a round like theirs.
if [ "$FASTAPI" = 1 ]; then
    [ -x "$VENV/bin/uvicorn" ] || { python3 -m venv "$VENV" && "$VENV/bin/pip" install --quiet \
        --disable-pip-version-check -r "$ROOT/bench/fastapi/requirements.txt"; }
    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
        "$VENV/bin/uvicorn" --app-dir "$ROOT/bench/fastapi" app:app --host 127.0.0.1 \
        --port "$FASTAPI_PORT" --workers "$(nproc)" --no-access-log --log-level warning \
        >"$OUT/fastapi.log" 2>&1 &
    FASTAPI_PID=$!
    trap 'kill "$FASTAPI_PID" 2>/dev/null; wait "$FASTAPI_PID" 2>/dev/null' EXIT
    for _ in $(seq 1 200); do
        curl -sf -o /dev/null --max-time 1 "http://127.0.0.1:$FASTAPI_PORT/healthz" && break
        kill -0 "$FASTAPI_PID" 2>/dev/null || { cat "$OUT/fastapi.log" >&2; exit 1; }
        sleep 0.1
    done
fi
URL_FA=http://127.0.0.1:$FASTAPI_PORT

# Every connection admitted, on ridespec and on the baseline build alike.
QUEUE=$((CONNECTIONS > $(nproc) ? CONNECTIONS - $(nproc) : 0))
# Stop the peers (the FastAPI one, the baseline build) on any exit.
BASELINE_PID=
stop_peers() {
    local p
    for p in ${FASTAPI_PID:-} $BASELINE_PID; do
        kill "$p" 2>/dev/null || true
        wait "$p" 2>/dev/null || true
    done
    return 0
}
trap stop_peers EXIT
# The baseline build, idle beside the others until its turn in each round.
BASELINE_BIN=${BASELINE_BIN:-}
BASELINE_PORT=${BASELINE_PORT:-18081}
URL_BASE=http://127.0.0.1:$BASELINE_PORT
if [ -n "$BASELINE_BIN" ]; then
    [ -x "$BASELINE_BIN" ] || { echo "BASELINE_BIN=$BASELINE_BIN is not an executable" >&2; exit 1; }
    launch "$BASELINE_BIN" "127.0.0.1:$BASELINE_PORT" "$OUT/baseline.log" RIDESPEC_QUEUE=$QUEUE
    BASELINE_PID=$LAUNCHED_PID
fi
# CPU of the uvicorn workers: the master and its children.
fastapi_cpu_s() {
    local hz total=0 p
    hz=$(getconf CLK_TCK)
    for p in $FASTAPI_PID $(pgrep -P "$FASTAPI_PID"); do
        total=$((total + $(awk '{ print $14 + $15 }' "/proc/$p/stat")))
    done
    python3 -c "print($total / $hz)"
}

start_server RIDESPEC_QUEUE=$QUEUE
trap 'stop_server; stop_peers' EXIT
# The three headers in turn, then the peer, ROUNDS times: a ratio is taken within a round (the
# machine's speed drifts over minutes on a shared host), the figures are the rounds' medians.
for round in $(seq 1 "$ROUNDS"); do
    run "none.$round" "" "$URL/v1/analyses"
    run "requests.$round" "gzip, deflate" "$URL/v1/analyses"
    run "browser.$round" "gzip, deflate, br, zstd" "$URL/v1/analyses"
    if [ -n "$BASELINE_BIN" ]; then
        (
            URL=$URL_BASE
            cpu_s() { cpu_of "$BASELINE_PID"; }
            run "baseline.$round" "" "$URL_BASE/v1/analyses"
        )
    fi
    if [ "$FASTAPI" = 1 ]; then
        (
            URL=$URL_FA
            cpu_s() { fastapi_cpu_s; }
            run "fastapi.$round" "" "$URL_FA/v1/analyses"
        )
    fi
done
stop_server
stop_peers
trap - EXIT

python3 - "$RESULTS" <<'PY'
import json, sys
from statistics import median
rounds = {}
for r in map(json.loads, open(sys.argv[1])):
    side, n = r["side"].rsplit(".", 1)
    rounds.setdefault(side, {})[int(n)] = r
def ok_s(r): return (r["requests"] - r["errors"]["non_2xx_3xx"]) / r["duration_s"]
def cpu_ms(r): return 1e3 * r["server_cpu_s"] / max(r["requests"] - r["errors"]["non_2xx_3xx"], 1)
print("| Accept-Encoding | round | 200s/s | server CPU per 200 | answer bytes | p99 | /healthz max, p99 (n) | errors | load average after |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |")
for side, by_round in rounds.items():
    for n, r in sorted(by_round.items()):
        h = r["healthz"]
        hz = f"{h['max_ms']:.1f}, {h['p99_ms']:.1f} ms ({h['ok']}/{h['n']})" if h["n"] else "-"
        print(f"| {side}: `{r['accept'] or '(none)'}` | {n} | {ok_s(r):.1f} | {cpu_ms(r):.2f} ms | {r['answer_bytes']} | "
              f"{r['p99_ms']:.1f} ms | {hz} | {r['errors']} | {r['loadavg']} |")
base = rounds["none"]
hits = []
print(f"medians over {len(base)} rounds:")
for side in ("requests", "browser"):
    ratios = [ok_s(r) / ok_s(base[n]) for n, r in sorted(rounds[side].items())]
    ratio = median(ratios)
    hits.append(ratio >= 0.8)
    print(f"{side} / none: {ratio:.2f} x (target >= 0.8; rounds {', '.join(f'{x:.2f}' for x in ratios)}); "
          f"{median(ok_s(r) for r in rounds[side].values()):.1f} 200s/s, "
          f"{median(cpu_ms(r) for r in rounds[side].values()):.2f} ms of CPU a request")
    probes = [r["healthz"] for r in rounds[side].values()]
    worst = max(h["max_ms"] for h in probes if h["n"])
    ok, n = sum(h["ok"] for h in probes), sum(h["n"] for h in probes)
    hits.append(n > 0 and ok == n and worst <= 20)
    print(f"/healthz during {side}: max {worst:.1f} ms, {ok}/{n} answered 200 (target <= 20 ms)")
cpu = median(cpu_ms(r) for r in base.values())
rate = median(ok_s(r) for r in base.values())
print(f"none: {rate:.1f} 200s/s; CPU per uncompressed 200: {cpu:.2f} ms (target <= 1.2 ms; rounds "
      f"{', '.join(f'{cpu_ms(r):.2f}' for _, r in sorted(base.items()))})")
if "baseline" in rounds:
    ratios = [cpu_ms(r) / cpu_ms(rounds["baseline"][n]) for n, r in sorted(base.items())]
    ratio = median(ratios)
    print(f"CPU per uncompressed 200 / the baseline build's: {ratio:.2f} (target <= 0.5, the issue's "
          f"1.2 ms against its 2.40 ms; rounds {', '.join(f'{x:.2f}' for x in ratios)}; the baseline "
          f"{median(cpu_ms(r) for r in rounds['baseline'].values()):.2f} ms)")
    hits.append(ratio <= 0.5)
else:
    hits.append(cpu <= 1.2)
if "fastapi" in rounds:
    fa = rounds["fastapi"]
    ratios = [ok_s(base[n]) / ok_s(r) for n, r in sorted(fa.items())]
    ratio = median(ratios)
    print(f"ridespec / fastapi (no compression): {ratio:.1f} x (target >= 20 x; rounds "
          f"{', '.join(f'{x:.1f}' for x in ratios)}); CPU per request "
          f"{median(cpu_ms(r) for r in fa.values()):.1f} ms vs {cpu:.2f} ms")
    hits.append(ratio >= 20)
print("targets:", "met" if all(hits) else "MISSED (some)")
sys.exit(0 if all(hits) else 1)
PY
