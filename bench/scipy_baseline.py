#!/usr/bin/env python3
"""The numpy/scipy baseline that bench/baseline.sh compares ridespec against.

Times, as the median of several runs in this one process, on a profile of N samples at dx:

* welch: scipy.signal.welch(z, fs=1/dx, window='hann', nperseg=2048, noverlap=1024,
  detrend='linear', scaling='density') -- the estimator ridespec's psd::welch reproduces;
* iri_lfilter: the Golden Car IRI as a scientist would write it with scipy: ST = expm(A dx/V),
  PR = A^-1 (ST - I) B, the 250 mm moving-average slope, the state space turned into a 4th-order
  transfer function (scipy.signal.ss2tf) from slope to x1 - x3 and run by scipy.signal.lfilter,
  started in the steady state of the initial slope s0 (which is exactly x0 = [s0, 0, s0, 0]), then
  mean |x1 - x3| and the 100 m segment means;
* iri_dlsim: the same recurrence by scipy.signal.dlsim((ST, PR, C ST, C PR, dt), s, x0=x0) -- a
  Python-level loop inside scipy, so far fewer repeats.

Before timing, it checks that both IRI versions implement ridespec's IRI: against a plain Python
loop of x <- ST x + PR s on the first samples, and against the published WTP-46 bump (2.04955 m/km
over 30 m, tests/fixtures/). The timings do not depend on the profile's values; the profile is a
seeded random walk of the right order of magnitude.

`measure` prints one JSON object on stdout (times in seconds; progress on stderr). `table` reads
that JSON and criterion's medians (target/criterion/<group>/<function>/<samples>/new/estimates.json,
"median" -> "point_estimate", in ns) and prints the comparison. bench/baseline.sh runs both.
"""

import argparse
import json
import math
import os
import platform
import statistics
import sys
import time

import numpy as np
import scipy
import scipy.linalg
import scipy.signal

K1, K2, C, MU = 653.0, 63.3, 6.0, 0.15
SPEED_MPS = 80.0 / 3.6
BASE_LENGTH_M = 0.25
INIT_LENGTH_M = 11.0
SEGMENT_M = 100.0

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(HERE, "..", "tests", "fixtures")


def rust_round(x):
    """f64::round: half away from zero (Python's round() is half to even)."""
    return math.floor(x + 0.5) if x >= 0 else math.ceil(x - 0.5)


def golden_car(dx):
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-K2, -C, K2, C],
            [0.0, 0.0, 0.0, 1.0],
            [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
        ]
    )
    b = np.array([0.0, 0.0, 0.0, K1 / MU])
    st = scipy.linalg.expm(a * dx / SPEED_MPS)
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    k = max(1, rust_round(BASE_LENGTH_M / dx))
    return st, pr, k


def slope_and_s0(z, dx, k):
    s = (z[k:] - z[:-k]) / (k * dx)
    i11 = max(1, min(rust_round(INIT_LENGTH_M / dx), len(z) - 1))
    s0 = (z[i11] - z[0]) / (i11 * dx)
    return s, s0


def segment_means(y_abs, dx):
    per = rust_round(SEGMENT_M / dx)
    starts = np.arange(0, len(y_abs), per)
    counts = np.diff(np.append(starts, len(y_abs)))
    return 1000.0 * np.add.reduceat(y_abs, starts) / counts


def iri_lfilter(z, dx):
    """IRI (m/km) and 100 m segment IRIs via ss2tf + lfilter."""
    st, pr, k = golden_car(dx)
    s, s0 = slope_and_s0(z, dx, k)
    c = np.array([1.0, 0.0, -1.0, 0.0])
    # y_i = x1 - x3 after step i = C ST x_i + C PR s_i.
    num, den = scipy.signal.ss2tf(st, pr.reshape(4, 1), (c @ st).reshape(1, 4), np.array([[c @ pr]]))
    num = num[0]
    zi = scipy.signal.lfilter_zi(num, den) * s0
    y, _ = scipy.signal.lfilter(num, den, s, zi=zi)
    y = np.abs(y)
    return 1000.0 * y.mean(), segment_means(y, dx)


def iri_dlsim(z, dx):
    """IRI (m/km) and 100 m segment IRIs via dlsim."""
    st, pr, k = golden_car(dx)
    s, s0 = slope_and_s0(z, dx, k)
    c = np.array([1.0, 0.0, -1.0, 0.0])
    system = (st, pr.reshape(4, 1), (c @ st).reshape(1, 4), np.array([[c @ pr]]), dx / SPEED_MPS)
    _, y, _ = scipy.signal.dlsim(system, s, x0=np.array([s0, 0.0, s0, 0.0]))
    y = np.abs(y[:, 0])
    return 1000.0 * y.mean(), segment_means(y, dx)


def iri_loop(z, dx):
    """The recurrence written out: the reference the two scipy versions are checked against."""
    st, pr, k = golden_car(dx)
    s, s0 = slope_and_s0(z, dx, k)
    x = np.array([s0, 0.0, s0, 0.0])
    total = 0.0
    for si in s:
        x = st @ x + pr * si
        total += abs(x[0] - x[2])
    return 1000.0 * total / len(s)


def welch(z, dx):
    return scipy.signal.welch(
        z, fs=1.0 / dx, window="hann", nperseg=2048, noverlap=1024, detrend="linear", scaling="density"
    )


def median_time(fn, repeats):
    fn()  # warm-up: imports, caches, page faults
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times


def profile(samples, dx, seed):
    rng = np.random.default_rng(seed)
    # A random walk of ~1 mm steps plus white noise: the order of magnitude of a measured road.
    return np.cumsum(rng.normal(0.0, 1e-3 * math.sqrt(dx), samples)) + rng.normal(0.0, 1e-4, samples)


def self_check(dx):
    """Both scipy IRIs must compute ridespec's IRI, or the comparison means nothing."""
    rows = np.loadtxt(os.path.join(FIXTURES, "bump_profile_dx0.25_mm.csv"), delimiter=",", skiprows=1)
    bump = rows[:, 1] * 1e-3
    published = 2.04955
    checks = {"wtp46_published_m_per_km": published}
    for name, fn in (("lfilter", iri_lfilter), ("dlsim", iri_dlsim)):
        value = fn(bump, 0.25)[0]
        checks[f"wtp46_{name}_m_per_km"] = value
        if abs(value - published) > 1e-4:
            raise SystemExit(f"iri_{name} gives {value} m/km on the WTP-46 bump, published {published}")
    z = profile(20_000, dx, 1)
    loop = iri_loop(z, dx)
    for name, fn in (("lfilter", iri_lfilter), ("dlsim", iri_dlsim)):
        rel = abs(fn(z, dx)[0] / loop - 1.0)
        checks[f"loop_vs_{name}_relative"] = rel
        if rel > 1e-6:
            raise SystemExit(f"iri_{name} differs from the plain recurrence by {rel:.3g} (relative)")
    return checks


# ridespec's criterion benchmark for each baseline operation (benches/spectral.rs).
def criterion_id(op, samples):
    if op == "welch":
        # psd::welch(z, 0.05, 2048) is benchmarked at 1M samples; at other sizes road_psd with the
        # default segment, which at 0.05 m is also 2048 samples (plus the 1/3-octave bands).
        return ("welch", "welch_2048" if samples == 1_000_000 else "road_psd", str(samples))
    return ("iri", "track_iri", str(samples))


LABELS = {
    "welch": "Welch PSD, nperseg 2048 (scipy.signal.welch)",
    "iri_lfilter": "IRI, 100 m segments (scipy ss2tf + lfilter)",
    "iri_dlsim": "IRI, 100 m segments (scipy dlsim)",
}


def fmt_time(s):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if s >= scale:
            return f"{s / scale:.3f} {unit}"
    return f"{s / 1e-9:.1f} ns"


def table(args):
    with open(args.scipy) as f:
        base = json.load(f)
    rows = []
    for r in base["results"]:
        group, function, param = criterion_id(r["op"], r["samples"])
        path = os.path.join(args.criterion, group, function, param, "new", "estimates.json")
        if not os.path.exists(path):
            raise SystemExit(f"no criterion estimate at {path}: is {group}/{function}/{param} in benches/spectral.rs?")
        if os.path.getmtime(path) < args.since:
            raise SystemExit(f"{path} predates this run: the cargo bench step did not run {group}/{function}/{param}")
        with open(path) as f:
            rust_s = json.load(f)["median"]["point_estimate"] * 1e-9
        n = r["samples"]
        rows.append(
            (LABELS[r["op"]], f"{n:,}", f"{group}/{function}/{param}", fmt_time(rust_s), fmt_time(r["median_s"]),
             f"{r['median_s'] / rust_s:.1f}x", f"{n / rust_s / 1e6:.0f} M/s", f"{n / r['median_s'] / 1e6:.1f} M/s",
             r["op"], rust_s, r["median_s"])
        )
    head = ("operation", "samples", "ridespec bench", "ridespec median", "scipy median", "scipy/ridespec",
            "ridespec samples/s", "scipy samples/s")
    widths = [max(len(head[i]), *(len(row[i]) for row in rows)) for i in range(len(head))]
    line = lambda cells: "| " + " | ".join(c.ljust(w) for c, w in zip(cells, widths)) + " |"
    print(line(head))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for row in rows:
        print(line(row[: len(head)]))
    print()
    print(f"python {base['python']}, numpy {base['numpy']}, scipy {base['scipy']}; "
          f"scipy medians of {base['repeats']} runs (dlsim: fewer), ridespec medians from criterion")
    c = base["check"]
    print(f"check: WTP-46 bump IRI by lfilter {c['wtp46_lfilter_m_per_km']:.5f}, by dlsim {c['wtp46_dlsim_m_per_km']:.5f} "
          f"(published {c['wtp46_published_m_per_km']}); vs the plain recurrence: lfilter {c['loop_vs_lfilter_relative']:.1e}, "
          f"dlsim {c['loop_vs_dlsim_relative']:.1e} relative")
    ok = True
    for row in rows:
        op, rust_s, scipy_s = row[8], row[9], row[10]
        n = int(row[1].replace(",", ""))
        if op == "iri_lfilter":
            rate = n / rust_s / 1e6
            good = rate >= 100
            print(f"target IRI >= 100 M samples/s at {n:,}: {rate:.0f} M/s  {'PASS' if good else 'FAIL'}")
        elif op == "welch":
            ratio = scipy_s / rust_s
            good = ratio >= 20
            print(f"target Welch >= 20x scipy at {n:,}: {ratio:.1f}x  {'PASS' if good else 'FAIL'}")
        else:
            continue
        ok &= good
    return 0 if ok else 1


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("measure", help="time the scipy baseline; JSON on stdout")
    m.add_argument("--samples", type=int, nargs="+", default=[1_000_000])
    m.add_argument("--dx", type=float, default=0.05)
    m.add_argument("--repeats", type=int, default=9, help="runs per timing (median of them)")
    m.add_argument("--dlsim-repeats", type=int, default=3, help="runs of the slow dlsim version; 0 skips it")
    m.add_argument("--seed", type=int, default=2011)
    t = sub.add_parser("table", help="compare a measure JSON with criterion's medians")
    t.add_argument("--scipy", required=True, help="the JSON `measure` printed")
    t.add_argument("--criterion", default="target/criterion")
    t.add_argument("--since", type=float, default=0.0, help="reject estimates older than this Unix time")
    args = p.parse_args()
    if args.cmd == "table":
        sys.exit(table(args))
    measure(args)


def measure(args):
    out = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "openblas_env": {k: v for k, v in os.environ.items() if k.startswith("OPENBLAS")},
        "dx_m": args.dx,
        "repeats": args.repeats,
        "check": self_check(args.dx),
        "results": [],
    }
    for n in args.samples:
        z = profile(n, args.dx, args.seed)
        ops = [("welch", lambda: welch(z, args.dx), args.repeats),
               ("iri_lfilter", lambda: iri_lfilter(z, args.dx), args.repeats)]
        if args.dlsim_repeats > 0:
            ops.append(("iri_dlsim", lambda: iri_dlsim(z, args.dx), args.dlsim_repeats))
        for op, fn, repeats in ops:
            print(f"scipy: {op} on {n} samples, {repeats} runs ...", file=sys.stderr, flush=True)
            med, times = median_time(fn, repeats)
            out["results"].append({"op": op, "samples": n, "median_s": med, "times_s": times})
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
