#!/usr/bin/env bash
# Oversized uploads: a 200 MB CSV body sent to a server with the default 64 MiB body limit must be
# refused 413 (a problem document) while the server's RSS stays bounded by the limit -- it must not
# grow with the body.
#
#   streamed  -- chunked (no Content-Length), by curl from a pipe: the server parses as the body
#                arrives and refuses at the 64 MiB mark; RSS may rise by what 64 MiB of text parses
#                into (f64 columns), never by the 200 MB;
#   declared  -- Content-Length: 200000000, from a raw socket: refused on the header, before the
#                body is read; the client stops sending when the answer arrives.
#
# Usage: bench/load/oversize.sh          # PORT=18080 SIZE_MB=200
# Exit status 1 when a check fails. Results in $OUT.
source "$(dirname "$0")/common.sh"

SIZE=$((${SIZE_MB:-200} * 1000 * 1000))
LIMIT=$((64 * 1024 * 1024))

build
machine
start_server
idle=$(rss_kb VmRSS)
log "server pid $SERVER_PID, idle RSS $idle kB"

# station,elevation lines (~16 bytes), repeated up to $SIZE bytes.
body() {
    python3 -c "
import sys
block = b''.join(b'%d.%d,%.6f\n' % (i // 10, i % 10, (i % 997) * 1e-6) for i in range(100000))
out, left = sys.stdout.buffer, $SIZE
try:
    while left > 0:
        out.write(block[:left]); left -= len(block)
except BrokenPipeError:
    pass
" 2>/dev/null
}

log "streamed: $SIZE bytes, chunked, by curl"
sample_rss 20 "$OUT/rss-oversize-streamed.txt" &
sampler=$!
started=$(date +%s.%N)
body | curl -sS -X POST -T - -H 'content-type: text/csv' --max-time 60 \
    -o "$OUT/oversize-streamed.body" -w '%{http_code} %{size_upload}\n' "$URL/v1/analyses" \
    >"$OUT/oversize-streamed.txt" || true
streamed_s=$(python3 -c "import time; print(round(time.time() - $started, 2))")
read -r streamed_code streamed_up <"$OUT/oversize-streamed.txt" || true
sleep 1
after_streamed=$(rss_kb VmRSS)
hwm_streamed=$(rss_kb VmHWM)
kill "$sampler" 2>/dev/null || true
wait "$sampler" 2>/dev/null || true

log "declared: Content-Length $SIZE, raw socket"
python3 - "$PORT" "$SIZE" >"$OUT/oversize-declared.txt" <<'EOF2'
import socket, select, sys, time
port, size = int(sys.argv[1]), int(sys.argv[2])
s = socket.create_connection(("127.0.0.1", port), timeout=30)
s.sendall(f"POST /v1/analyses HTTP/1.1\r\nhost: 127.0.0.1\r\ncontent-type: text/csv\r\n"
          f"content-length: {size}\r\n\r\n".encode())
block = b"0.0,0.0\n" * 8192
sent, answer, deadline = 0, b"", time.time() + 60
while time.time() < deadline:
    readable, writable, _ = select.select([s], [s] if sent < size else [], [], 1.0)
    if readable:
        chunk = s.recv(65536)
        if not chunk:
            break
        answer += chunk
        if b"\r\n\r\n" in answer:
            head, _, rest = answer.partition(b"\r\n\r\n")
            length = [int(l.split(b":")[1]) for l in head.split(b"\r\n") if l.lower().startswith(b"content-length:")]
            if length and len(rest) >= length[0]:
                break
    elif writable:
        try:
            sent += s.send(block[: size - sent])
        except (BrokenPipeError, ConnectionResetError):
            break
status = answer.split(b" ")[1].decode() if answer.startswith(b"HTTP/") else "none"
print(status, sent)
print(answer.partition(b"\r\n\r\n")[2].decode(errors="replace"))
EOF2
read -r declared_code declared_sent <"$OUT/oversize-declared.txt" || true
hwm_declared=$(rss_kb VmHWM)
after_declared=$(rss_kb VmRSS)
stop_server

peak_sampled=$(sort -n "$OUT/rss-oversize-streamed.txt" | tail -1)
python3 - <<EOF3
import sys
idle, hwm_s, after_s, peak = $idle, $hwm_streamed, $after_streamed, ${peak_sampled:-0}
hwm_d, after_d = $hwm_declared, $after_declared
limit, size = $LIMIT, $SIZE
failures = []
print(f"streamed: HTTP {'$streamed_code'} after {'$streamed_up'} bytes uploaded of {size} ({$streamed_s} s); "
      f"RSS idle {idle / 1024:.1f} MiB, peak {hwm_s / 1024:.1f} MiB (sampled {peak / 1024:.1f}), "
      f"{after_s / 1024:.1f} MiB 1 s after")
print(f"    body: {open('$OUT/oversize-streamed.body', errors='replace').read()[:200]}")
print(f"declared: HTTP {'$declared_code'} after {'$declared_sent'} bytes sent of {size}; "
      f"VmHWM {hwm_d / 1024:.1f} MiB (unchanged: {hwm_d == hwm_s}), RSS after {after_d / 1024:.1f} MiB")
# 64 MiB of 16-byte lines parse into 2 f64 columns: limit / 16 * 16 bytes; allow twice that (Vec
# growth) plus 32 MiB of buffers. A server that buffered the body would need > 200 MB.
bound = idle * 1024 + 2 * limit + 32 * 2**20
if "$streamed_code" != "413":
    failures.append("streamed: not refused 413")
if "$declared_code" != "413":
    failures.append("declared: not refused 413")
if hwm_s * 1024 > bound:
    failures.append(f"streamed: RSS peak {hwm_s} kB over the bound {bound // 1024} kB")
if hwm_d > hwm_s + 8 * 1024:
    failures.append("declared: RSS rose for a body refused on its header")
if after_s > idle + 32 * 1024:
    failures.append(f"streamed: RSS still {after_s} kB a second after the refusal")
for f in failures:
    print("FAIL:", f)
print("oversize: " + ("FAIL" if failures else "ok"))
sys.exit(1 if failures else 0)
EOF3
