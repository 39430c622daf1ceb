#!/usr/bin/env bash
# Contract fuzzing: schemathesis generates requests from the committed openapi/openapi.json (the
# file, not the served copy, so the document clients read is the one under test) and sends them to
# a real `ridespec` on a free loopback port. Every response must be no server error, have a status
# the document declares for that operation, that status's content type, and a body that conforms
# to that status's schema (error responses included: problem+json). Exits non-zero on any failure.
#
# Knobs (environment): CONTRACT_MAX_EXAMPLES (cases per operation and phase, default 1000),
# CONTRACT_SEED (default fixed).
#
# One worker: with more, schemathesis 4.32 often stops fuzzing an operation after a handful of
# cases (seen on POST /v1/analyses), and the run would pass having tested little. The summary
# below fails the run when any operation was fuzzed less than asked.
set -euo pipefail
cd "$(dirname "$0")/.."

SCHEMATHESIS_VERSION=4.32.5
max_examples=${CONTRACT_MAX_EXAMPLES:-1000}
seed=${CONTRACT_SEED:-8608}
min_cases=500
venv=target/contract-venv
work=target/contract
server_bin=${CARGO_TARGET_DIR:-target}/debug/ridespec

# The debug server binary, as `cargo test` builds it for the integration tests: after .ci/run's
# test step this is a no-op, where `cargo build --bin ridespec` would rebuild the dependencies
# (a build without dev-dependencies resolves their features differently: minutes on 2 cores).
cargo test --locked --no-run --quiet

if ! "$venv/bin/schemathesis" --version 2>/dev/null | grep -qF "version $SCHEMATHESIS_VERSION"; then
    rm -rf "$venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check "schemathesis==$SCHEMATHESIS_VERSION"
fi
"$venv/bin/schemathesis" --version

rm -rf "$work"
mkdir -p "$work"

# No crash cache in the work tree (schemathesis keeps one in ./.schemathesis by default).
printf '[cache]\nenabled = false\n' >"$work/schemathesis.toml"

# What the OpenAPI document cannot say, told to the generator for POST /v1/analyses: a JSON body
# carries its own options (query parameters with it are refused), so it also goes without them,
# and with the generated options around a profile an analysis can take; text and multipart
# uploads are numeric tables, which a `string`/`binary` schema alone almost never makes. The
# generated cases go as they are too.
cat >"$work/hooks.py" <<'PY'
import math

import schemathesis
from hypothesis import strategies as st

# A road: a few sinusoids, with a few samples anywhere in the documented range (the extremes,
# subnormals, zeros). Cheap to draw, so the generator does not discard it as too large.
SPIKE = st.one_of(
    st.floats(min_value=-1e9, max_value=1e9, allow_nan=False, allow_infinity=False),
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 1e-300, 1e9, -1e9]),
)
SPACINGS = [0.01, 0.1, 0.25, 0.3, 1.0]


@st.composite
def track(draw, n):
    waves = draw(
        st.lists(
            st.tuples(st.floats(0.0, 0.05), st.integers(1, n // 2), st.floats(0.0, 6.3)),
            min_size=0,
            max_size=5,
        )
    )
    z = [sum(a * math.sin(2 * math.pi * k * i / n + p) for a, k, p in waves) for i in range(n)]
    for i, v in draw(st.lists(st.tuples(st.integers(0, n - 1), SPIKE), max_size=3)):
        z[i] = v
    return z


@st.composite
def profile(draw):
    """Samples per track, spacing, start, stations (None when uniform) and tracks."""
    n = draw(st.integers(min_value=64, max_value=600))
    dx = draw(st.sampled_from(SPACINGS))
    tracks = draw(st.integers(min_value=1, max_value=2))
    start = draw(st.sampled_from([0.0, 478.0, -12.5]))
    z = [draw(track(n)) for _ in range(tracks)]
    stations = None
    if draw(st.booleans()):
        irregular = draw(st.booleans())
        stations = [start + dx * (i + (0.4 * (i % 2) if irregular else 0.0)) for i in range(n)]
    return n, dx, start, stations, z


@st.composite
def table(draw):
    """A delimited profile: one column (elevations), station + elevation, or station + 2 tracks."""
    n, dx, start, stations, z = draw(profile())
    if len(z) > 1 and stations is None:
        stations = [start + i * dx for i in range(n)]
    sep = draw(st.sampled_from([",", ";", "\t", "   "]))
    lines = []
    if draw(st.booleans()):
        lines.append(sep.join(["station", "left", "right"][: len(z) + 1] if stations else ["z"]))
    for i in range(n):
        row = ([repr(stations[i])] if stations else []) + [repr(t[i]) for t in z]
        lines.append(sep.join(row))
    return "\n".join(lines) + "\n", dx, stations is None


@st.composite
def json_profile(draw):
    n, dx, start, stations, z = draw(profile())
    out = {"elevations": z[0]} if len(z) == 1 else {"tracks": z}
    if stations is None:
        out["spacing_m"] = dx
        if draw(st.booleans()):
            out["start_m"] = start
    else:
        out["stations_m"] = stations
        if draw(st.booleans()):
            out["spacing_m"] = dx
    if draw(st.booleans()):
        out["units"] = draw(st.sampled_from(["m", "mm"]))
    return out


@st.composite
def table_query(draw, dx, one_column, with_settings):
    query = {}
    if one_column or draw(st.booleans()):
        query["spacing_m"] = dx
    if draw(st.booleans()):
        query["units"] = draw(st.sampled_from(["m", "mm"]))
    if with_settings:
        if draw(st.booleans()):
            query["speeds_kmh"] = draw(st.sampled_from(["25.6", "25.6,120", "80", "1,500"]))
        if draw(st.booleans()):
            query["vehicle"] = "barbosa-2011"
        if draw(st.booleans()):
            query["frequency_points"] = draw(st.integers(min_value=2, max_value=300))
            query["frequency_scale"] = draw(st.sampled_from(["linear", "log"]))
    return query


def _replace(case, body=None, query=None):
    if body is not None:
        case.body = body
    if query is not None:
        case.query = query
    return case


@schemathesis.hook
def flatmap_case(context, case):
    if case.path != "/v1/analyses" or case.method.upper() != "POST":
        return st.just(case)
    media = (case.media_type or "").lower()
    if media == "application/json":
        variants = [st.just(case)]
        if case.query:
            variants.append(st.just(case).map(lambda c: _replace(c, query={})))
        if isinstance(case.body, dict):
            # The generated options, on a profile that an analysis can take.
            variants.append(
                json_profile().map(lambda p: _replace(case, body={**case.body, "profile": p}, query={}))
            )
        return st.one_of(*variants)
    if media in ("text/csv", "text/plain"):
        return st.one_of(
            st.just(case),
            table().flatmap(
                lambda t: table_query(t[1], t[2], True).map(
                    lambda q: _replace(case, body=t[0], query=q)
                )
            ),
        )
    if media.startswith("multipart/") and isinstance(case.body, dict):
        def upload(t, q, keep_options):
            body = {"profile": t[0].encode()}
            if keep_options and "options" in case.body:
                body["options"] = case.body["options"]
            return _replace(case, body=body, query=q)

        return st.one_of(
            st.just(case),
            st.tuples(table(), st.booleans()).flatmap(
                lambda tk: table_query(tk[0][1], tk[0][2], not tk[1]).map(
                    lambda q: upload(tk[0], q, tk[1])
                )
            ),
        )
    return st.just(case)
PY

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"
RIDESPEC_ADDR="127.0.0.1:$port" RUST_LOG=${RUST_LOG:-warn} "$server_bin" >"$work/server.log" 2>&1 &
server=$!
stop_server() {
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
}
trap stop_server EXIT

python3 - "$base/healthz" "$server" <<'PY'
import os, sys, time, urllib.request
url, pid = sys.argv[1], int(sys.argv[2])
deadline = time.monotonic() + 60
while True:
    try:
        with urllib.request.urlopen(url, timeout=2) as r:
            if r.status == 200:
                break
    except OSError:
        pass
    try:
        os.kill(pid, 0)
    except OSError:
        sys.exit("ridespec exited before /healthz answered")
    if time.monotonic() > deadline:
        sys.exit(f"{url} did not answer within 60 s")
    time.sleep(0.2)
PY
echo "ridespec is up on $base"

set +e
SCHEMATHESIS_HOOKS="$work/hooks.py" "$venv/bin/schemathesis" --config-file "$work/schemathesis.toml" \
    run openapi/openapi.json \
    --url "$base" \
    --checks not_a_server_error,status_code_conformance,content_type_conformance,response_schema_conformance \
    --phases examples,coverage,fuzzing \
    --max-examples "$max_examples" \
    --seed "$seed" \
    --workers 1 \
    --generation-database none \
    --suppress-health-check all \
    --request-timeout 60 \
    --report junit,ndjson --report-dir "$work/report" \
    --no-color 2>&1 | tee "$work/schemathesis.log"
status=${PIPESTATUS[0]}
set -e

# Cases per operation and phase, and the statuses they got; the fuzzing of each operation must
# have run its cases (an operation without parameters or body has one case to run).
python3 - "$work"/report/ndjson-*.ndjson "$max_examples" "$min_cases" <<'PY' || status=1
import collections, json, sys
path, max_examples, min_cases = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
cases = collections.Counter()
statuses = collections.defaultdict(collections.Counter)
for line in open(path):
    event = json.loads(line)
    if "ScenarioFinished" not in event:
        continue
    scenario = event["ScenarioFinished"]
    recorder = scenario.get("recorder") or {}
    label, phase = recorder.get("label", "?"), scenario["phase"]
    for case_id, interaction in recorder.get("interactions", {}).items():
        cases[(label, phase)] += 1
        response = interaction.get("response") or {}
        statuses[label][response.get("status_code", "none")] += 1
labels = sorted({label for label, _ in cases})
print(f"{'operation':28} {'examples':>8} {'coverage':>8} {'fuzzing':>8}  statuses")
for label in labels:
    row = [cases[(label, p)] for p in ("examples", "coverage", "fuzzing")]
    by_status = " ".join(f"{k}:{v}" for k, v in sorted(statuses[label].items(), key=str))
    print(f"{label:28} {row[0]:>8} {row[1]:>8} {row[2]:>8}  {by_status}")
total = sum(cases.values())
print(f"contract: {total} cases sent and checked")
short = [l for l in labels if l.startswith("POST") and cases[(l, "fuzzing")] < max_examples // 2]
if short:
    sys.exit(f"contract: FAILED: fuzzing stopped early for {', '.join(short)}")
if total < min_cases:
    sys.exit(f"contract: FAILED: only {total} cases (fewer than {min_cases})")
PY
cases=$(grep -oE '[0-9]+ generated' "$work/schemathesis.log" | tail -n1 | grep -oE '[0-9]+' || echo 0)
echo "contract: schemathesis reports $cases cases generated (seed $seed, at most $max_examples per operation and phase)"
if grep -q 'panicked' "$work/server.log"; then
    echo "contract: the server panicked:" >&2
    grep -B2 -A8 'panicked' "$work/server.log" | head -n 60 >&2
    status=1
fi
if [ "$status" -ne 0 ]; then
    echo "contract: FAILED (schemathesis exit or summary above; server log: $work/server.log)" >&2
    exit 1
fi
echo "contract: passed"
