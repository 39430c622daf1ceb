#!/usr/bin/env bash
# Overload: POST /v1/analyses with a 20k-sample CSV at four times the rate the server sustains.
#
#   1. builds the release server and bench/load/loadgen.rs; writes the profile once
#      ($OUT/profile20k.csv: 2 km at 0.1 m, station,elevation);
#   2. starts the server on 127.0.0.1:$PORT with default settings;
#   3. saturation: a closed loop with as many connections as the server admits (workers + queue)
#      for $SAT_S s; the rate of 200s is the saturation rate;
#   4. overload: an open loop at $FACTOR x that rate for $OVER_S s over $OVER_CONNS connections,
#      each request's latency counted from when it was due;
#   5. reports the share of 2xx and 503 (any other status, or a request with no answer, fails the
#      run), whether every 503 has Retry-After, p50/p99 of the accepted requests, and the server's
#      RSS (VmRSS sampled, VmHWM at the end): the peak under overload must stay within the peak at
#      saturation plus $CONN_KB KiB per open connection plus $RSS_SLACK_MB MiB, i.e. bounded by the
#      admission limit and the connections, not by the offered load.
#
# Usage: bench/load/overload.sh          # PORT=18080 SAT_S=15 OVER_S=60 FACTOR=4
# Exit status 1 when a check fails. Results in $OUT (default target/load).
source "$(dirname "$0")/common.sh"

SAT_S=${SAT_S:-15}
OVER_S=${OVER_S:-60}
FACTOR=${FACTOR:-4}
OVER_CONNS=${OVER_CONNS:-128}
# Memory beyond the admitted requests' is per open connection (a read buffer of at most 64 KiB,
# the lingering body, the task): the bound allows 128 KiB per connection at the most connections
# seen open (sampled), plus 32 MiB, over the peak at saturation.
CONN_KB=${CONN_KB:-128}
RSS_SLACK_MB=${RSS_SLACK_MB:-32}
QUERY=${QUERY:-}

build
profile_csv
start_server
capacity=$(admission_capacity)
machine
log "server pid $SERVER_PID, admits $capacity requests at once; idle RSS $(rss_kb VmRSS) kB"

gen() { "$LOADGEN" --addr "$ADDR" --path "/v1/analyses$QUERY" --body "$PROFILE" --content-type text/csv "$@"; }

log "warm-up (3 s)"
gen --connections "$capacity" --duration 3 >"$OUT/warmup.json"

log "saturation: closed loop, $capacity connections, $SAT_S s"
sample_rss "$SAT_S" "$OUT/rss-saturation.txt" &
sampler=$!
cpu0=$(cpu_s)
gen --connections "$capacity" --duration "$SAT_S" >"$OUT/saturation.json"
cpu1=$(cpu_s)
wait "$sampler"
sat_cpu_s=$(python3 -c "print($cpu1 - $cpu0)")
hwm_saturation=$(rss_kb VmHWM)
rate=$(python3 -c "import json; print(round(json.load(open('$OUT/saturation.json'))['ok_per_s'] * $FACTOR, 1))")

log "overload: $rate req/s ($FACTOR x saturation) for $OVER_S s over $OVER_CONNS connections"
sample_rss "$OVER_S" "$OUT/rss-overload.txt" &
sampler=$!
cpu0=$(cpu_s)
gen --connections "$OVER_CONNS" --duration "$OVER_S" --rate "$rate" >"$OUT/overload.json"
cpu1=$(cpu_s)
wait "$sampler"
over_cpu_s=$(python3 -c "print($cpu1 - $cpu0)")
hwm_overload=$(rss_kb VmHWM)
stop_server

python3 - "$OUT" "$hwm_saturation" "$hwm_overload" "$RSS_SLACK_MB" "$FACTOR" "$sat_cpu_s" "$over_cpu_s" "$CONN_KB" <<'EOF'
import json, sys
out, hwm_sat, hwm_over, slack_mb, factor = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
sat_cpu, over_cpu, conn_kb = float(sys.argv[6]), float(sys.argv[7]), int(sys.argv[8])
sat = json.load(open(f"{out}/saturation.json"))
over = json.load(open(f"{out}/overload.json"))
def samples(name):
    return [tuple(int(x) for x in l.split()) for l in open(f"{out}/{name}") if len(l.split()) == 2]
def rss(name):
    return max((r for r, _ in samples(name)), default=0)
def fds(name):
    return max((f for _, f in samples(name)), default=0)
failures = []
def line(name, d):
    ok = d["latency_2xx"]
    n = d["answers"]
    statuses = d["statuses"]
    s2 = sum(v for k, v in statuses.items() if k.startswith("2"))
    s503 = statuses.get("503", 0)
    other = {k: v for k, v in statuses.items() if not k.startswith("2") and k != "503"}
    print(f"{name}: {n} answers in {d['elapsed_s']} s ({d['answers_per_s']} /s, target {d['rate_target'] or 'closed loop'}), "
          f"2xx {s2} ({100 * s2 / max(n, 1):.1f} %), 503 {s503} ({100 * s503 / max(n, 1):.1f} %), "
          f"other {other or 0}, no answer {d['errors']} {d['error_kinds'] or ''}")
    print(f"    2xx: {ok['count']} at {d['ok_per_s']} /s, latency p50 {ok['p50_ms']} ms, p90 {ok['p90_ms']} ms, "
          f"p99 {ok['p99_ms']} ms, max {ok['max_ms']} ms")
    if s503:
        r = d["latency_503"]
        print(f"    503: latency p50 {r['p50_ms']} ms, p99 {r['p99_ms']} ms; without Retry-After: "
              f"{d['503_without_retry_after']}")
    if d["late"]:
        print(f"    {d['late']} requests sent > 10 ms after due (generator or connections saturated)")
    if other:
        failures.append(f"{name}: statuses other than 2xx and 503: {other}")
    if d["errors"]:
        failures.append(f"{name}: {d['errors']} requests without an answer")
    if d["503_without_retry_after"]:
        failures.append(f"{name}: {d['503_without_retry_after']} 503s without Retry-After")
line("saturation", sat)
line(f"overload ({factor}x)", over)
print(f"saturation rate: {sat['ok_per_s']} req/s (200s); under overload the server still answered "
      f"{over['ok_per_s']} req/s with 200 ({100 * over['ok_per_s'] / max(sat['ok_per_s'], 1e-9):.0f} % of it)")
print(f"server CPU: {1000 * sat_cpu / max(sat['answers'], 1):.2f} ms per answer at saturation "
      f"({sat_cpu / sat['elapsed_s']:.2f} cores busy); under overload {over_cpu / over['elapsed_s']:.2f} cores busy, "
      f"{1000 * over_cpu / max(over['statuses'].get('200', 0), 1):.2f} ms per 200 including the refusals")
print(f"server RSS: peak sampled {rss('rss-saturation.txt') / 1024:.1f} MiB at saturation, "
      f"{rss('rss-overload.txt') / 1024:.1f} MiB under overload; VmHWM {hwm_sat / 1024:.1f} MiB after saturation, "
      f"{hwm_over / 1024:.1f} MiB after overload")
open_fds = fds("rss-overload.txt")
bound = hwm_sat + open_fds * conn_kb + slack_mb * 1024
print(f"open file descriptors: at most {fds('rss-saturation.txt')} at saturation, {open_fds} under overload; "
      f"RSS bound under overload {bound / 1024:.1f} MiB (saturation peak + {conn_kb} KiB x {open_fds} + {slack_mb} MiB)")
if hwm_over > bound:
    failures.append(f"RSS grew under overload: VmHWM {hwm_over} kB > {bound} kB")
for f in failures:
    print("FAIL:", f)
print("overload: " + ("FAIL" if failures else "ok"))
sys.exit(1 if failures else 0)
EOF
