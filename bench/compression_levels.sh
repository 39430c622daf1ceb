#!/usr/bin/env bash
# The table of docs/compression.md: each coding's levels, ratio against CPU, on the service's
# real answers for the 20 k-sample CSV of bench/load (2 km at 0.1 m): the report (JSON), a CSV
# table (psd), an SVG chart (psd), and the page. The answers are fetched from the release server
# on loopback and saved under $OUT/answers/; examples/compression_levels.rs measures them.
#
# Usage: bench/compression_levels.sh     # PORT=18080
source "$(dirname "$0")/load/common.sh"

build
profile_csv
(cd "$ROOT" && cargo build --release --example compression_levels >&2)
machine
ANSWERS=$OUT/answers
mkdir -p "$ANSWERS"
start_server
post() { curl -sf -H 'content-type: text/csv' --data-binary "@$PROFILE" "$@"; }
post "$URL/v1/analyses" -o "$ANSWERS/report.json"
post -H 'accept: text/csv' "$URL/v1/analyses?table=psd" -o "$ANSWERS/psd.csv"
post "$URL/v1/charts/psd" -o "$ANSWERS/psd.svg"
curl -sf "$URL/" -o "$ANSWERS/page.html"
curl -sf "$URL/page/app.js" -o "$ANSWERS/app.js"
stop_server
"$TARGET/release/examples/compression_levels" "$ANSWERS"/report.json "$ANSWERS"/psd.csv \
    "$ANSWERS"/psd.svg "$ANSWERS"/page.html "$ANSWERS"/app.js
