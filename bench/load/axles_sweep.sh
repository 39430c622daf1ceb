#!/usr/bin/env bash
# A 500-speed sweep (1 to 500 km/h, step 1, the default 400-point grid) of the half-car and of a
# 3-axle rigid truck (9 DOFs, six wheels; the vehicle of tests/api/axles.rs and benches/spectral.rs)
# over HTTP, side by side in one run on one server (issue 19 item 6: the truck's sweep costs at most
# 3 times the half-car's):
#   measured -- POST /v1/analyses, the same JSON two-track profile (2 km at 0.1 m, two independent
#               class C random walks): the half-car on the first track, the truck's left and right
#               wheels on their own tracks with the cross-spectrum;
#   class_c  -- POST /v1/vehicle/response on ISO 8608 class C (the truck with the isotropic road's
#               coherence between its four wheel paths).
# Each pair is run REPEATS times, alternating half-car and truck (wrk, closed loop, CONNECTIONS
# connections: at most the server's admission, so no 503s), DURATION s each; the medians of
# requests/s and the ratio half-car / truck (the truck's cost per request in half-car requests).
#
# Usage: bench/load/axles_sweep.sh       # PORT=18080 DURATION=10 REPEATS=3 CONNECTIONS=4
source "$(dirname "$0")/common.sh"

DURATION=${DURATION:-10}
REPEATS=${REPEATS:-3}
CONNECTIONS=${CONNECTIONS:-4}
command -v wrk >/dev/null || { echo "wrk not found (apt-get install wrk)" >&2; exit 1; }

build
machine
python3 - "$OUT" <<'PY'
import json, math, random, sys
out = sys.argv[1]
def walk(seed, n=20000, dx=0.1, gd_n0=256e-6):
    # As common.sh's profile: a random walk's PSD falls as n^-2, scaled to class C.
    rng = random.Random(seed)
    sigma = math.sqrt(gd_n0 * 2 * math.pi ** 2 * 0.1 ** 2 * dx)
    z, zs = 0.0, []
    for _ in range(n):
        zs.append(round(z, 6))
        z += rng.gauss(0.0, sigma)
    return zs
def axle(x, t, k, m, kt):
    return {"x_m": x, "track_width_m": t, "suspension_stiffness_n_m": k,
            "suspension_damping_n_s_m": 0.04 * k, "unsprung_mass_kg": m,
            "tyre_stiffness_n_m": kt, "tyre_damping_n_s_m": 500.0}
truck = {"body_mass_kg": 9000.0, "pitch_inertia_kg_m2": 40000.0, "roll_inertia_kg_m2": 6000.0,
         "axles": [axle(2.8, 2.05, 3e5, 350.0, 9e5), axle(-1.6, 1.85, 5e5, 500.0, 1.8e6),
                   axle(-2.95, 1.85, 4.5e5, 480.0, 1.7e6)]}
speeds = {"from_kmh": 1, "to_kmh": 500, "step_kmh": 1}
profile = {"tracks": [walk(2026), walk(2027)], "spacing_m": 0.1}
for name, vehicle in [("half_car", None), ("truck", truck)]:
    body = {"profile": profile, "speeds": speeds}
    model = {"speeds": speeds, "road": {"iso_class": "C"}}
    if vehicle:
        body["vehicle"] = vehicle
        model["vehicle"] = vehicle
    json.dump(body, open(f"{out}/sweep-measured-{name}.json", "w"))
    json.dump(model, open(f"{out}/sweep-class_c-{name}.json", "w"))
PY
start_server
: >"$OUT/axles_sweep.jsonl"
for road in measured class_c; do
    case $road in
        measured) path=/v1/analyses ;;
        class_c) path=/v1/vehicle/response ;;
    esac
    for vehicle in half_car truck; do
        body=$OUT/sweep-$road-$vehicle.json
        code=$(curl -s -o "$OUT/sweep-$road-$vehicle.out" -w '%{http_code}' -H 'Content-Type: application/json' --data-binary "@$body" "$URL$path")
        rows=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['speed_sweep']))" "$OUT/sweep-$road-$vehicle.out" 2>/dev/null || echo '?')
        log "$road $vehicle: HTTP $code, $rows sweep rows; warm-up (2 s)"
        [ "$code" = 200 ] || { head -c 400 "$OUT/sweep-$road-$vehicle.out" >&2; exit 1; }
        BODY=$body CONTENT_TYPE=application/json wrk -t2 -c"$CONNECTIONS" -d2s -s "$ROOT/bench/load/post.lua" "$URL$path" >/dev/null
    done
    for i in $(seq 1 "$REPEATS"); do
        for vehicle in half_car truck; do
            log "$road $vehicle: run $i/$REPEATS, $CONNECTIONS connections, $DURATION s; load average $(cut -d' ' -f1 /proc/loadavg)"
            BODY=$OUT/sweep-$road-$vehicle.json CONTENT_TYPE=application/json wrk -t2 -c"$CONNECTIONS" \
                -d"${DURATION}s" --timeout 30s -s "$ROOT/bench/load/post.lua" "$URL$path" |
                tail -1 |
                python3 -c "import json, sys; d = json.load(sys.stdin); d.update(road='$road', vehicle='$vehicle', loadavg='$(cut -d' ' -f1-3 /proc/loadavg)'); print(json.dumps(d))" \
                >>"$OUT/axles_sweep.jsonl"
        done
    done
done
stop_server

python3 - "$OUT/axles_sweep.jsonl" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
for road in dict.fromkeys(r["road"] for r in runs):
    med = {}
    for v in ("half_car", "truck"):
        rs = [r for r in runs if r["road"] == road and r["vehicle"] == v]
        errors = [sum(r["errors"].values()) for r in rs]
        med[v] = statistics.median(r["requests_per_s"] for r in rs)
        print(f"{road} {v}: median {med[v]:.1f} requests/s, p50 {statistics.median(r['p50_ms'] for r in rs):.1f} ms "
              f"(runs {[round(r['requests_per_s'], 1) for r in rs]}, errors {errors}, load after each "
              f"{[r['loadavg'] for r in rs]})")
    print(f"{road}: truck / half-car cost per request = {med['half_car'] / med['truck']:.2f} (target at most 3)")
PY
