#!/usr/bin/env bash
# The golden outputs change only by the condition fields (23 CFR 490.313 categories):
#   scripts/compare_golden_conditions.sh OLD_DIR tests/golden
# JSON bodies: equal after deleting `condition` from every IRI segment and `conditions` from the
# IRI (report and summary), compared by jq on the parsed documents (numbers to the last bit).
# The iri_segments CSV: equal to the old bytes once its last column (`condition`) is cut.
# Needs jq. Exits non-zero on the first difference.
set -euo pipefail
old=$1 new=$2
strip='del(.. | objects | .condition?) | del(.. | objects | select(has("conditions")) | .conditions)'
changed=0
for path in "$new"/*; do
  name=$(basename "$path")
  if cmp -s "$old/$name" "$path"; then continue; fi
  case "$name" in
    *.csv)
      # Status line, then the table: cut the last field of every line after the first.
      diff <(cat "$old/$name") \
           <(awk 'NR == 1 { print; next } { sub(/,[^,]*$/, ""); print }' "$path") \
        || { echo "$name: differs beyond its condition column" >&2; exit 1; }
      ;;
    *.json)
      body() { if head -c1 "$1" | grep -q '{'; then cat "$1"; else tail -n +2 "$1"; fi; }
      head_old=$(head -c1 "$old/$name" | grep -q '{' && echo "" || head -n1 "$old/$name")
      head_new=$(head -c1 "$path" | grep -q '{' && echo "" || head -n1 "$path")
      [ "$head_old" = "$head_new" ] || { echo "$name: status line differs" >&2; exit 1; }
      a=$(body "$old/$name" | jq -S "$strip")
      b=$(body "$path" | jq -S "$strip")
      [ "$a" = "$b" ] || { echo "$name: differs beyond the condition fields" >&2; diff <(echo "$a") <(echo "$b") | head; exit 1; }
      # The new fields are there.
      body "$path" | jq -e '(.iri // {}) | (has("conditions") or (. == {}))' > /dev/null \
        || { echo "$name: no iri.conditions" >&2; exit 1; }
      ;;
    *) echo "$name: differs and is neither JSON nor CSV" >&2; exit 1 ;;
  esac
  changed=$((changed + 1))
  echo "$name: only the condition fields added"
done
echo "$changed golden files changed, each only by the condition fields"
