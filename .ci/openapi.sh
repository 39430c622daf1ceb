#!/usr/bin/env bash
# The contract a client builds on, checked by tools independent of the code that writes it:
#  (a) openapi-spec-validator (PyPI) validates openapi/openapi.json (OpenAPI 3.1, every $ref
#      resolved);
#  (b) openapi-typescript (npm) generates the TypeScript types, and `tsc --noEmit` type-checks
#      tests/clients/ts/usage.ts against them (versions pinned in its package-lock.json);
#  (c) openapi-python-client (PyPI) generates a Python client, which tests/clients/python/
#      test_client.py (pytest) uses against a real `ridespec` on a free loopback port.
# A generator that drops a schema or an operation fails the run (its warnings about content types
# it does not handle, text/csv or image/svg+xml, do not). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

SPEC_VALIDATOR_VERSION=0.9.0
PYTHON_CLIENT_VERSION=0.29.1
PYTEST_VERSION=8.4.2
doc=openapi/openapi.json
venv=target/openapi-venv
work=$PWD/target/openapi
server_bin=${CARGO_TARGET_DIR:-target}/debug/ridespec
start=$SECONDS

rm -rf "$work"
mkdir -p "$work"

want="openapi-spec-validator==$SPEC_VALIDATOR_VERSION openapi-python-client==$PYTHON_CLIENT_VERSION pytest==$PYTEST_VERSION"
if [ ! -f "$venv/.installed" ] || [ "$(cat "$venv/.installed")" != "$want" ]; then
    rm -rf "$venv"
    python3 -m venv "$venv"
    # shellcheck disable=SC2086
    "$venv/bin/pip" install --quiet --disable-pip-version-check $want
    echo "$want" >"$venv/.installed"
fi

echo "-- (a) openapi-spec-validator $SPEC_VALIDATOR_VERSION"
"$venv/bin/openapi-spec-validator" "$doc"

echo "-- (b) openapi-typescript and tsc (tests/clients/ts)"
(
    cd tests/clients/ts
    npm ci --no-audit --no-fund --loglevel=error
    rm -rf generated
    npx --no-install openapi-typescript "../../../$doc" -o generated/ridespec.d.ts
    npx --no-install tsc --version
    npx --no-install tsc --noEmit -p .
)
echo "usage.ts type-checks against the generated types"

echo "-- (c) openapi-python-client $PYTHON_CLIENT_VERSION and pytest (tests/clients/python)"
rm -rf tests/clients/python/generated
"$venv/bin/openapi-python-client" generate --path "$doc" \
    --output-path tests/clients/python/generated --overwrite >"$work/python-client.log" 2>&1 || {
    cat "$work/python-client.log" >&2
    echo "openapi: FAILED: openapi-python-client did not generate the client" >&2
    exit 1
}
if grep -nE 'Unable to (parse|process)|will not be generated|removal of|Could not find reference|Invalid property' \
    "$work/python-client.log" >&2; then
    echo "openapi: FAILED: openapi-python-client dropped part of the document (log: $work/python-client.log)" >&2
    exit 1
fi

# The debug server binary, as `cargo test` builds it: a no-op after .ci/run's test step.
cargo test --locked --no-run --quiet
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"
RIDESPEC_ADDR="127.0.0.1:$port" RUST_LOG=${RUST_LOG:-warn} "$server_bin" >"$work/server.log" 2>&1 &
server=$!
stop_server() {
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
}
trap stop_server EXIT
for _ in $(seq 1 300); do
    if curl -sf -o /dev/null --max-time 1 "$base/healthz"; then break; fi
    kill -0 "$server" 2>/dev/null || { echo "openapi: FAILED: ridespec exited before /healthz answered" >&2; exit 1; }
    sleep 0.2
done
curl -sf -o /dev/null "$base/healthz" || { echo "openapi: FAILED: $base/healthz did not answer" >&2; exit 1; }

RIDESPEC_URL="$base" PYTHONPATH=tests/clients/python/generated \
    "$venv/bin/python" -m pytest -q -p no:cacheprovider tests/clients/python/test_client.py
echo "openapi: passed ($((SECONDS - start)) s)"
