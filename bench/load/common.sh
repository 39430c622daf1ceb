# Shared by bench/load/*.sh (sourced, not run): build, the test profile, the server, RSS.
#
# Everything stays on loopback: the server listens on 127.0.0.1:$PORT and the load generator
# (bench/load/loadgen.rs) refuses any other address. Every loop here is bounded in count and time.

set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
OUT=${OUT:-$TARGET/load}
PORT=${PORT:-18080}
ADDR=127.0.0.1:$PORT
URL=http://$ADDR
BIN=$TARGET/release/ridespec
LOADGEN=$OUT/loadgen
PROFILE=$OUT/profile20k.csv
SERVER_PID=
mkdir -p "$OUT"

log() { echo "== $*" >&2; }

# The release server and the load generator (std only: rustc, no crates).
build() {
    log "building the release server"
    (cd "$ROOT" && cargo build --release --bin ridespec >&2)
    if [ ! -x "$LOADGEN" ] || [ "$ROOT/bench/load/loadgen.rs" -nt "$LOADGEN" ]; then
        log "building the load generator"
        rustc --edition 2021 -O -o "$LOADGEN" "$ROOT/bench/load/loadgen.rs"
    fi
}

# 2 km at 0.1 m: 20 000 samples, columns station,elevation (m). A seeded random walk, whose PSD
# falls as n^-2 (ISO 8608 waviness 2), scaled to G_d(n0) = 256e-6 m^3 (class C).
profile_csv() {
    if [ -s "$PROFILE" ]; then return; fi
    log "writing $PROFILE"
    python3 - "$PROFILE" <<'EOF'
import math, random, sys
rng = random.Random(2026)
dx, n, gd_n0 = 0.1, 20000, 256e-6
# One-sided PSD of a random walk with step sigma: sigma^2 / (2 pi^2 n^2 dx) (for n dx << 1).
sigma = math.sqrt(gd_n0 * 2 * math.pi ** 2 * 0.1 ** 2 * dx)
z = 0.0
with open(sys.argv[1], "w") as f:
    f.write("station,elevation\n")
    for i in range(n):
        f.write(f"{i * dx:.1f},{z:.6f}\n")
        z += rng.gauss(0.0, sigma)
EOF
}

# launch BIN ADDR LOG [VAR=value ...]: the ridespec build BIN on ADDR with default settings but
# those given, its output in LOG, once its /healthz answers (10 s at most); its pid in LAUNCHED_PID.
launch() {
    local bin=$1 addr=$2 log=$3
    shift 3
    if curl -s -o /dev/null --max-time 1 "http://$addr/healthz"; then
        echo "something already answers on $addr; set its port" >&2
        exit 1
    fi
    env NO_COLOR=1 RIDESPEC_ADDR="$addr" "$@" "$bin" >"$log" 2>&1 &
    LAUNCHED_PID=$!
    for _ in $(seq 1 100); do
        if curl -sf -o /dev/null --max-time 1 "http://$addr/healthz"; then return; fi
        if ! kill -0 "$LAUNCHED_PID" 2>/dev/null; then
            cat "$log" >&2
            echo "$bin did not start" >&2
            exit 1
        fi
        sleep 0.1
    done
    kill -KILL "$LAUNCHED_PID" 2>/dev/null || true
    echo "$bin did not answer /healthz on $addr within 10 s" >&2
    exit 1
}

# start_server [VAR=value ...]: the release server on $ADDR with default settings but those given.
start_server() {
    launch "$BIN" "$ADDR" "$OUT/server.log" "$@"
    SERVER_PID=$LAUNCHED_PID
    trap stop_server EXIT
}

# SIGTERM (graceful), then the exit status of the server; KILL if it does not stop in 40 s.
stop_server() {
    if [ -z "$SERVER_PID" ]; then return 0; fi
    kill -TERM "$SERVER_PID" 2>/dev/null || true
    for _ in $(seq 1 400); do
        if ! kill -0 "$SERVER_PID" 2>/dev/null; then break; fi
        sleep 0.1
    done
    kill -KILL "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
    SERVER_PID=
    trap - EXIT
}

# The server's workers and queue, from its startup log (default: the cores, and 4 per worker).
admission_capacity() {
    local w q
    w=$(grep -o 'workers=[0-9]*' "$OUT/server.log" | head -1 | cut -d= -f2 || true)
    q=$(grep -o 'queue=[0-9]*' "$OUT/server.log" | head -1 | cut -d= -f2 || true)
    w=${w:-$(nproc)}
    q=${q:-$((4 * w))}
    echo $((w + q))
}

# rss_kb FIELD: VmRSS or VmHWM of the server, in kB.
rss_kb() {
    awk -v f="$1:" '$1 == f { print $2 }' "/proc/$SERVER_PID/status"
}

# cpu_of PID: CPU time the process has used (user + system), in seconds.
cpu_of() {
    awk -v hz="$(getconf CLK_TCK)" '{ printf "%.2f\n", ($14 + $15) / hz }' "/proc/$1/stat"
}

# CPU time the server has used, in seconds.
cpu_s() { cpu_of "$SERVER_PID"; }

# sample_rss SECONDS FILE: "VmRSS-kB open-fds" every 0.25 s for SECONDS (run in the background).
sample_rss() {
    local n rss fds
    n=$(python3 -c "print(int($1 * 4) + 1)")
    : >"$2"
    for _ in $(seq 1 "$n"); do
        if [ -r "/proc/$SERVER_PID/status" ]; then
            rss=$(rss_kb VmRSS || true)
            fds=$(find "/proc/$SERVER_PID/fd" -mindepth 1 -maxdepth 1 2>/dev/null | wc -l)
            echo "${rss:-0} $fds" >>"$2"
        fi
        sleep 0.25
    done
}

# The machine, and what else is running on it (the figures are only as quiet as it is).
machine() {
    echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo); load average $(cut -d' ' -f1-3 /proc/loadavg)"
}
