#!/usr/bin/env bash
# One criterion benchmark at a baseline git revision and at HEAD, in one run on one machine:
# "at most N x before" as a measured ratio rather than a figure from another day or machine.
#
#   1. the baseline revision checked out in target/vs-rev/<rev> (a git worktree, removed at the
#      end; its build directory is kept for the next run), its bench built --release;
#   2. HEAD's bench built;
#   3. the benchmark run ROUNDS times on each, alternating, criterion --noplot; each round's
#      median read from criterion's estimates.json;
#   4. the medians of the rounds, the ratio HEAD / baseline, and exit 1 when it exceeds MAX_RATIO.
#
# Usage: bench/vs_rev.sh BENCH ID [REV]    e.g. bench/vs_rev.sh spectral report/analyze/2000000 014ab2d
# Environment: ROUNDS (3), MAX_RATIO (1.5).
set -euo pipefail
cd "$(dirname "$0")/.."
bench=$1 id=$2 rev=${3:-014ab2d}
ROUNDS=${ROUNDS:-3} MAX_RATIO=${MAX_RATIO:-1.5}
base=target/vs-rev/$rev
root=$PWD

if [ ! -d "$base/.git" ] && [ ! -f "$base/.git" ]; then
    rm -rf "$base"
    git worktree add --detach "$base" "$rev" >&2
fi
trap 'git -C "$root" worktree remove --force "$base" >/dev/null 2>&1 || true' EXIT
# The baseline's target directory outside its worktree, so that removing the worktree keeps it.
export CARGO_TARGET_DIR_BASE=$root/target/vs-rev-target/$rev
echo "== building $bench at $rev and at HEAD" >&2
(cd "$base" && CARGO_TARGET_DIR=$CARGO_TARGET_DIR_BASE cargo bench --bench "$bench" --no-run >&2)
cargo bench --bench "$bench" --no-run >&2

# run DIR TARGET_DIR: one criterion run of the benchmark; prints its median in seconds.
run() {
    (cd "$1" && CARGO_TARGET_DIR=$2 cargo bench --bench "$bench" -- --noplot "^$id\$" >/dev/null 2>&1)
    python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["median"]["point_estimate"]/1e9)' \
        "$2/criterion/$id/new/estimates.json"
}

b=() h=()
for i in $(seq "$ROUNDS"); do
    b+=("$(run "$base" "$CARGO_TARGET_DIR_BASE")")
    h+=("$(run "$root" "$root/target")")
    echo "round $i: $rev ${b[-1]} s, HEAD ${h[-1]} s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
done

echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores), $(rustc --version)"
python3 - "$rev" "$MAX_RATIO" "$id" "${b[*]}" "${h[*]}" <<'PY'
import statistics, sys
rev, max_ratio, bench_id = sys.argv[1], float(sys.argv[2]), sys.argv[3]
b = [float(x) for x in sys.argv[4].split()]
h = [float(x) for x in sys.argv[5].split()]
mb, mh = statistics.median(b), statistics.median(h)
print(f"{bench_id}: {rev} {mb * 1e3:.2f} ms, HEAD {mh * 1e3:.2f} ms (medians of {len(b)} rounds), "
      f"HEAD / {rev} = {mh / mb:.2f} (at most {max_ratio})")
sys.exit(0 if mh / mb <= max_ratio else 1)
PY
