#!/usr/bin/env bash
# Server CPU per request of two release binaries in one run: a baseline (say the previous
# commit's build, copied aside) and the current build, each serving the 20 k-sample CSV of
# bench/load to wrk ($CONNECTIONS connections, $DURATION s after a 2 s warm-up), the two taken in
# turn for $ROUNDS rounds so that both see the same machine load. Prints each round, then the
# medians of 200s/s and of server CPU per 200 (utime + stime of /proc/<pid>/stat) and the ratio
# current / baseline. CPU time rather than wall time: other work on the machine slows a run but
# adds little to the server's own CPU.
#
# Usage: bench/load/ab_cpu.sh BASELINE_BIN [BIN]   # ROUNDS=3 DURATION=8 CONNECTIONS=16
#        ACCEPT_ENCODING= (none; "gzip, deflate" or "gzip, deflate, br, zstd" for a coded answer)
source "$(dirname "$0")/common.sh"

BASE_BIN=${1:?usage: ab_cpu.sh BASELINE_BIN [BIN]}
NEW_BIN=${2:-$BIN}
ROUNDS=${ROUNDS:-3}
DURATION=${DURATION:-8}
CONNECTIONS=${CONNECTIONS:-16}
ACCEPT_ENCODING=${ACCEPT_ENCODING:-}
command -v wrk >/dev/null || { echo "wrk not found (apt-get install wrk)" >&2; exit 1; }
profile_csv
machine

# one BINARY: "200s-per-s cpu-ms-per-200" of one run.
one() {
    local cpu0 cpu1 out
    BIN=$1
    start_server RIDESPEC_QUEUE=$((CONNECTIONS > $(nproc) ? CONNECTIONS - $(nproc) : 0))
    BODY=$PROFILE ACCEPT_ENCODING=$ACCEPT_ENCODING wrk -t2 -c"$CONNECTIONS" -d2s \
        -s "$ROOT/bench/load/post.lua" "$URL/v1/analyses" >/dev/null
    cpu0=$(cpu_s)
    out=$(BODY=$PROFILE ACCEPT_ENCODING=$ACCEPT_ENCODING wrk -t2 -c"$CONNECTIONS" \
        -d"${DURATION}s" --timeout 10s -s "$ROOT/bench/load/post.lua" "$URL/v1/analyses" | tail -1)
    cpu1=$(cpu_s)
    stop_server
    python3 -c "
import json, sys
d = json.loads(sys.argv[1])
ok = d['requests'] - d['errors']['non_2xx_3xx']
print(f\"{ok / d['duration_s']:.1f} {1e3 * ($cpu1 - $cpu0) / max(ok, 1):.3f}\")" "$out"
}

b=() n=()
for i in $(seq "$ROUNDS"); do
    b+=("$(one "$BASE_BIN")")
    n+=("$(one "$NEW_BIN")")
    log "round $i: baseline ${b[-1]}, current ${n[-1]} (200s/s, CPU ms per 200; load $(cut -d' ' -f1-3 /proc/loadavg))"
done
python3 - "${b[*]}" "${n[*]}" "$ACCEPT_ENCODING" <<'PY'
import statistics, sys
def pairs(s):
    v = [float(x) for x in s.split()]
    return v[0::2], v[1::2]
(br, bc), (nr, nc) = pairs(sys.argv[1]), pairs(sys.argv[2])
m = statistics.median
print(f"Accept-Encoding {sys.argv[3] or '(none)'!r}, medians of {len(br)} rounds: "
      f"baseline {m(br):.1f} 200s/s, {m(bc):.3f} ms CPU per 200; "
      f"current {m(nr):.1f} 200s/s, {m(nc):.3f} ms CPU per 200; "
      f"current / baseline: throughput {m(nr) / m(br):.2f}, CPU per 200 {m(nc) / m(bc):.2f}")
PY
machine
