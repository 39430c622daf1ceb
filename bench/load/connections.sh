#!/usr/bin/env bash
# A connection flood: memory follows RIDESPEC_MAX_CONNECTIONS, not the clients.
#
# $CLIENTS clients each open a connection and send $HEAD_KB KiB of request head without its end
# (the most a connection's read buffer holds, 64 KiB, is what each may cost), then hold it for
# $HOLD_S s (under the 10 s header-read timeout). Run twice, one server each: capped at $CAP
# connections, and with the cap out of the way ($CLIENTS * 10). Reports the server's peak RSS and
# open descriptors for both; the capped run must stay within its idle RSS plus 128 KiB per allowed
# connection plus 32 MiB, and hold at most $CAP + 32 descriptors. Exit status 1 when it does not.
#
# Usage: bench/load/connections.sh        # PORT=18080 CLIENTS=3000 CAP=256 HEAD_KB=60 HOLD_S=6
source "$(dirname "$0")/common.sh"

CLIENTS=${CLIENTS:-3000}
CAP=${CAP:-256}
HEAD_KB=${HEAD_KB:-60}
HOLD_S=${HOLD_S:-6}
ulimit -n $((CLIENTS * 2 + 256))

build
machine

flood() {  # label, max_connections
    start_server RIDESPEC_MAX_CONNECTIONS="$2"
    local idle
    idle=$(rss_kb VmRSS)
    sample_rss $((HOLD_S + 3)) "$OUT/rss-connections-$1.txt" &
    local sampler=$!
    python3 - "$PORT" "$CLIENTS" "$HEAD_KB" "$HOLD_S" <<'PY'
import asyncio, sys
port, clients, head_kb, hold = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
head = b"GET /healthz HTTP/1.1\r\nhost: t\r\n" + b"".join(
    b"x-pad-%05d: %s\r\n" % (i, b"a" * 1000) for i in range(head_kb))
async def one():
    try:
        _, w = await asyncio.wait_for(asyncio.open_connection("127.0.0.1", port), hold)
        w.write(head)
        await asyncio.wait_for(w.drain(), hold)
        await asyncio.sleep(hold)
        w.close()
        return 1
    except (OSError, asyncio.TimeoutError):
        return 0
async def main():
    done = await asyncio.gather(*(one() for _ in range(clients)))
    print(f"{sum(done)} of {clients} clients connected and sent their head", file=sys.stderr)
asyncio.run(main())
PY
    wait "$sampler"
    local hwm
    hwm=$(rss_kb VmHWM)
    stop_server
    python3 - "$1" "$2" "$idle" "$hwm" "$OUT/rss-connections-$1.txt" <<'PY'
import sys
label, cap, idle, hwm, path = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
fds = max((int(l.split()[1]) for l in open(path) if len(l.split()) == 2), default=0)
print(f"{label:8} max_connections {cap:6}: idle RSS {idle / 1024:6.1f} MiB, peak RSS {hwm / 1024:6.1f} MiB, "
      f"peak open fds {fds}")
open(f"{path}.summary", "w").write(f"{cap} {idle} {hwm} {fds}\n")
PY
}

flood capped "$CAP"
flood uncapped $((CLIENTS * 10))

python3 - "$OUT" "$CAP" <<'PY'
import sys
out, cap = sys.argv[1], int(sys.argv[2])
_, idle, hwm, fds = (int(x) for x in open(f"{out}/rss-connections-capped.txt.summary").read().split())
bound = idle + cap * 128 + 32 * 1024
ok = hwm <= bound and fds <= cap + 32
print(f"capped: peak RSS {hwm / 1024:.1f} MiB <= {bound / 1024:.1f} MiB and fds {fds} <= {cap + 32}: "
      f"{'met' if ok else 'MISSED'}")
sys.exit(0 if ok else 1)
PY
