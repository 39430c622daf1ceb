#!/usr/bin/env bash
# The GeoJSON answer checked by independent implementations: PyPI's geojson (is_valid) and shapely
# (geometry validity), and numpy's interp of the example's own coordinates at the segment ends
# (scripts/check_geojson.py). The CLI and the server both answer for examples/profiles/geo_route.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/geojson-venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import geojson, shapely, numpy' 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check geojson shapely numpy
fi
bin=${CARGO_TARGET_DIR:-target}/debug/ridespec
[ -x "$bin" ] || cargo build --locked --quiet
work=target/geojson
mkdir -p "$work"
example=examples/profiles/geo_route.csv

"$bin" analyze "$example" --units mm --format geojson > "$work/cli.geojson"
"$bin" analyze "$example" --units mm > "$work/cli.json"
"$venv/bin/python" scripts/check_geojson.py "$example" "$work/cli.geojson" "$work/cli.json" 10
# The time domain's peaks and contact losses: the example's millimetres read as metres make a
# road rough enough for the wheels to leave it.
"$bin" analyze "$example" --time-domain --speeds-kmh 60,90 --format geojson > "$work/cli-td.geojson"
"$bin" analyze "$example" --time-domain --speeds-kmh 60,90 > "$work/cli-td.json"
"$venv/bin/python" scripts/check_geojson.py "$example" "$work/cli-td.geojson" "$work/cli-td.json" 10

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
RIDESPEC_ADDR="127.0.0.1:$port" RUST_LOG=warn "$bin" >"$work/server.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do
    curl -fsS "http://127.0.0.1:$port/healthz" >/dev/null 2>&1 && break
    kill -0 "$server" || { cat "$work/server.log"; exit 1; }
    sleep 0.1
done
curl -fsS -H 'Accept: application/geo+json' -H 'Content-Type: text/csv' --data-binary @"$example" \
    "http://127.0.0.1:$port/v1/analyses?units=mm&geo_step_m=2" > "$work/http.geojson"
"$venv/bin/python" scripts/check_geojson.py "$example" "$work/http.geojson" "$work/cli.json" 2
curl -fsS -H 'Accept: application/geo+json' -H 'Content-Type: text/csv' --data-binary @"$example" \
    "http://127.0.0.1:$port/v1/analyses?time_domain=true&speeds_kmh=60,90" > "$work/http-td.geojson"
"$venv/bin/python" scripts/check_geojson.py "$example" "$work/http-td.geojson" "$work/cli-td.json" 10
echo "geojson: the CLI's and the server's collections are valid RFC 7946 with the segment ends, time-domain peaks and contact losses numpy interpolates"
