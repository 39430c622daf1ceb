-- wrk script for bench/load/*.sh: POST the file named by $BODY as text/csv, and print a
-- JSON summary (requests/s, latency percentiles, errors) on the last line.
local path = os.getenv("BODY") or error("set BODY to the file to POST")
local f = assert(io.open(path, "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
-- $CONTENT_TYPE, when set and not empty, instead of text/csv (axles_sweep.sh posts JSON).
local content_type = os.getenv("CONTENT_TYPE")
wrk.headers["Content-Type"] = (content_type and content_type ~= "") and content_type or "text/csv"
-- $ACCEPT_ENCODING, when set and not empty, as the request's Accept-Encoding (compressed.sh).
local accept = os.getenv("ACCEPT_ENCODING")
if accept and accept ~= "" then
  wrk.headers["Accept-Encoding"] = accept
end

function done(summary, latency, requests)
  local e = summary.errors
  local s = summary.duration / 1e6
  io.write(string.format(
    '{"requests": %d, "duration_s": %.3f, "requests_per_s": %.1f, "bytes_read": %d, ' ..
    '"p50_ms": %.3f, "p90_ms": %.3f, "p99_ms": %.3f, "max_ms": %.3f, "mean_ms": %.3f, ' ..
    '"errors": {"connect": %d, "read": %d, "write": %d, "timeout": %d, "non_2xx_3xx": %d}}\n',
    summary.requests, s, summary.requests / s, summary.bytes,
    latency:percentile(50) / 1e3, latency:percentile(90) / 1e3, latency:percentile(99) / 1e3,
    latency.max / 1e3, latency.mean / 1e3,
    e.connect, e.read, e.write, e.timeout, e.status))
end
