"""Oracles of the time domain of an analysis (src/spectral/time/drive.rs, SPEC 1.15): the vehicle
driven along a profile by scipy.signal.lsim (interp=True, the input linear between samples), its
outputs weighted by scipy's own filters, and the ISO 2631-1 figures, peaks and contact-loss
intervals computed here by numpy from their definitions.

Cases:
* bump: the half-car (barbosa-2011 with c_t = 250 N s/m) on a 4 km smooth road (random phase,
  G_d(n0) = 1e-6 m^3, smoother than class A, so that the bump stands out) with and without the
  WTP-46 bump (tests/fixtures/bump_profile_dx0.25_mm.csv) set in at 2000 m, at 72 km/h
  (80 samples/s) and, with the bump, 20 km/h (22 per second: three substeps a sample, 66.7 per
  second);
* class_f: the preset barbosa-2011 (no tyre damping) on an ISO class F road at 110 km/h, where
  the front wheel leaves the road;
* full_car: eom-full-car on two independent class C tracks at 0.05 m, 60 km/h (333 samples/s,
  the 100 Hz band limit kept), seat (0.3, 0.35) m.

The weightings are the sections of SPEC 1.7 / ISO 8041-1 Table 3 mapped by
scipy.signal.bilinear, each prewarped at its own frequency (f1, f2, f4, sqrt(f5 f6)), the 100 Hz
low-pass left out at 200 samples/s or fewer, as docs/time-domain.md says, and run by
scipy.signal.lfilter from rest. Static loads by linear statics, K q = -g M e (g = 9.80665).

    scripts/.venv/bin/python scripts/gen_drive_fixtures.py   # writes tests/fixtures/drive.json
"""

import csv
import json
import pathlib
import sys

import numpy as np
import scipy
import scipy.signal

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import gen_axle_fixtures as axles  # noqa: E402  (the full car's M, C, K from its energies)

ROOT = HERE.parent
OUT = ROOT / "tests" / "fixtures" / "drive.json"
G = 9.80665
rng = np.random.default_rng(1815)


def iso_road(n, dx, gd_n0, w=2.0):
    """Random-phase sum of cosines with G_d(n) = G_d(n0) (n / 0.1)^-w (m)."""
    k = np.arange(1, n // 2)
    nk = k / (n * dx)
    dn = 1.0 / (n * dx)
    amp = np.sqrt(2 * gd_n0 * (nk / 0.1) ** -w * dn)
    phase = rng.uniform(0, 2 * np.pi, len(k))
    x = np.arange(n) * dx
    return (amp[:, None] * np.cos(2 * np.pi * nk[:, None] * x[None, :] + phase[:, None])).sum(0)


def half_car(ct):
    mb, j, a, b = 750.0, 360.0, 1.0, 1.4
    ks, cs, mu, kt = 18250.0, 912.5, 30.0, 150000.0
    n = 4

    def hess(springs):
        h = np.zeros((n, n))
        for s, g in springs:
            g = np.asarray(g, float)
            h += s * np.outer(g, g)
        return h

    def mat(s, t):
        return hess([(s, [1, a, -1, 0]), (s, [1, -b, 0, -1]), (t, [0, 0, 1, 0]), (t, [0, 0, 0, 1])])

    e = np.zeros((n, 2))
    e[2, 0] = e[3, 1] = 1.0
    return dict(
        m=np.diag([mb, j, mu, mu]), c=mat(cs, ct), k=mat(ks, kt),
        bk=e * kt, bc=e * ct, kt=[kt, kt], ct=[ct, ct], dofs=[2, 3],
        behind=[0.0, a + b], track=[0, 0], names=["front", "rear"], vertical=[0, 2, 3],
        roll=False,
    )


def full_car():
    v = axles.EOM
    m, c, k, bk, bc = axles.matrices(v)
    ws = axles.wheels(v)
    x1 = v["axles"][0]["x_m"]
    names = [f"axle_{i + 1}_{s}" for i in range(len(v["axles"])) for s in ("left", "right")]
    return dict(
        m=m, c=c, k=k, bk=bk, bc=bc,
        kt=[a["tyre_stiffness_n_m"] for (_, _, a) in ws],
        ct=[a["tyre_damping_n_s_m"] for (_, _, a) in ws],
        dofs=[3 + i for i in range(len(ws))],
        behind=[x1 - x for (x, _, _) in ws], track=[0 if y > 0 else 1 for (_, y, _) in ws],
        names=names, vertical=[0] + [3 + i for i in range(len(ws))], roll=True,
    )


def static_loads(model):
    m, k = model["m"], model["k"]
    f = np.zeros(m.shape[0])
    for i in model["vertical"]:
        f[i] = -G * m[i, i]
    q = np.linalg.solve(k, f)
    return [-kt * q[d] for kt, d in zip(model["kt"], model["dofs"])]


def weighting(name, fs):
    """The sections of `name` as (b, a) of z, prewarped each at its own frequency."""
    w = lambda f: 2 * np.pi * f
    q = 1 / np.sqrt(2)
    params = {
        "Wk": ((12.5, 12.5, 0.63), (2.37, 0.91, 3.35, 0.91)),
        "We": ((1.0, 1.0, 0.63), None),
    }[name]
    secs = []

    def add(num, den, fc):
        c = 2 * np.pi * fc / np.tan(np.pi * fc / fs)
        secs.append(scipy.signal.bilinear(num, den, fs=c / 2))

    w1, w2 = w(0.4), w(100.0)
    add([1.0, 0.0, 0.0], [1.0, w1 / q, w1 * w1], 0.4)
    if fs > 200.0:
        add([w2 * w2], [1.0, w2 / q, w2 * w2], 100.0)
    (f3, f4, q4), step = params
    add([1 / w(f3), 1.0], [1 / w(f4) ** 2, 1 / (q4 * w(f4)), 1.0], f4)
    if step:
        f5, q5, f6, q6 = step
        add([1.0, w(f5) / q5, w(f5) ** 2], [1.0, w(f6) / q6, w(f6) ** 2], np.sqrt(f5 * f6))
    return secs


def weigh(name, fs, x):
    for b, a in weighting(name, fs):
        x = scipy.signal.lfilter(b, a, x)
    return x


def figures(a, dt, duration):
    rms = np.sqrt(np.mean(a * a))
    n = max(int(round(1.0 / dt)), 1)
    ms = np.convolve(a * a, np.ones(n))[: len(a)] / n
    decay = np.exp(-dt)
    ems = scipy.signal.lfilter([1 - decay], [1, -decay], a * a)
    mtvv, mtvv_e = np.sqrt(ms.max()), np.sqrt(ems.max())
    vdv = (np.sum(a ** 4) * dt) ** 0.25
    crest = np.abs(a).max() / rms
    return dict(
        weighted_rms=rms, mtvv=mtvv, mtvv_exponential=mtvv_e, vdv=vdv, crest_factor=crest,
        mtvv_ratio=mtvv / rms, vdv_ratio=vdv / (rms * duration ** 0.25),
        basic_method_sufficient=bool(crest <= 9 and mtvv / rms <= 1.5 and vdv / (rms * duration ** 0.25) <= 1.75),
    )


def peaks(a, dt, start_m, dx_run):
    """The 5 largest samples whose |a| is above every earlier and at least every later one within
    0.5 s either side, largest first (the earlier on ties)."""
    h = max(int(round(0.5 / dt)), 1)
    m = np.abs(a)
    n = len(m)
    out = []
    for i in range(n):
        if m[i] == 0:
            continue
        lo, hi = max(0, i - h), min(n, i + h + 1)
        if (m[lo:i] < m[i]).all() and (m[i + 1:hi] <= m[i]).all():
            out.append(i)
    out.sort(key=lambda i: (-m[i], i))
    return [dict(station_m=start_m + i * dx_run, time_s=i * dt, weighted=float(a[i])) for i in out[:5]]


def intervals(force, start_m, dx_run):
    lost = force <= 0
    runs = []
    i, n = 0, len(lost)
    while i < n:
        if lost[i]:
            j = i
            while j + 1 < n and lost[j + 1]:
                j += 1
            runs.append(dict(start_m=start_m + i * dx_run, end_m=start_m + j * dx_run))
            i = j + 1
        else:
            i += 1
    return runs


def drive(model, tracks, dx, speed_kmh, seat=(0.0, 0.0), start_m=0.0):
    v = speed_kmh / 3.6
    rate = v / dx
    sub = 1 if rate >= 50.0 else int(np.ceil(50.0 / rate))
    samples = len(tracks[0])
    length = (samples - 1) * sub + 1
    dx_run = dx / sub
    dt = dx_run / v
    m, c, k, bk, bc = model["m"], model["c"], model["k"], model["bk"], model["bc"]
    n, nw = m.shape[0], bk.shape[1]
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    b0 = np.vstack([np.zeros((n, nw)), minv @ bk])
    b1 = np.vstack([np.zeros((n, nw)), minv @ bc])
    s = np.arange(samples) * dx
    front = np.arange(length) * dx_run
    u = np.array([
        np.interp(front - d, s, tracks[t], left=tracks[t][0]) - tracks[t][0]
        for d, t in zip(model["behind"], model["track"])
    ])
    t = np.arange(length) * dt
    sys_ = scipy.signal.StateSpace(a, a @ b1 + b0, np.eye(2 * n), np.zeros((2 * n, nw)))
    _, _, xs = scipy.signal.lsim(sys_, u.T, t, interp=True)
    x = xs.T + b1 @ u
    q, qd = x[:n], x[n:]
    du = np.zeros_like(u)
    du[:, 1:] = np.diff(u, axis=1) / dt
    acc = minv @ (-k @ q - c @ qd + bk @ u + bc @ du)
    seat_acc = acc[0] + seat[0] * acc[1] + (seat[1] * acc[2] if model["roll"] else 0.0)
    fs = 1.0 / dt
    duration = (samples - 1) * dx / v
    aw = weigh("Wk", fs, seat_acc)
    pw = weigh("We", fs, acc[1])
    out = dict(
        speed_kmh=speed_kmh, substeps=sub, sample_rate_hz=fs, duration_s=duration,
        seat=dict(figures(aw, dt, duration), peaks=peaks(aw, dt, start_m, dx_run)),
        pitch=dict(figures(pw, dt, duration), peaks=peaks(pw, dt, start_m, dx_run)),
    )
    if model["roll"]:
        rw = weigh("We", fs, acc[2])
        out["roll"] = dict(figures(rw, dt, duration), peaks=peaks(rw, dt, start_m, dx_run))
    loads = static_loads(model)
    wheels = {}
    for i, name in enumerate(model["names"]):
        d = model["dofs"][i]
        f = loads[i] + model["kt"][i] * (u[i] - q[d]) + model["ct"][i] * (du[i] - qd[d])
        wheel_start = start_m - model["behind"][i]
        wheels[name] = dict(
            static_load_n=loads[i], min_force_n=f.min(), max_force_n=f.max(),
            contact_lost=intervals(f, wheel_start, dx_run),
        )
    out["wheels"] = wheels
    return out


def main():
    with open(ROOT / "tests" / "fixtures" / "bump_profile_dx0.25_mm.csv") as fh:
        bump = np.array([float(r[1]) for r in list(csv.reader(fh))[1:] if r]) * 1e-3
    dx = 0.25
    smooth = iso_road(16000, dx, 1e-6)
    at = 8000
    bumped = smooth.copy()
    bumped[at:at + len(bump)] += bump
    hc = half_car(250.0)
    class_f = iso_road(4000, dx, 4096e-6)
    dxc = 0.05
    left, right = iso_road(10000, dxc, 256e-6), iso_road(10000, dxc, 256e-6)
    out = dict(
        generator=f"scripts/gen_drive_fixtures.py, numpy {np.__version__}, scipy {scipy.__version__}",
        smooth=dict(dx_m=dx, road_m=smooth.tolist(), bump_at=at),
        bump=dict(
            smooth=drive(hc, [smooth], dx, 72.0), bumped=drive(hc, [bumped], dx, 72.0),
            bumped_slow=drive(hc, [bumped], dx, 20.0),
        ),
        class_f=dict(dx_m=dx, road_m=class_f.tolist(), run=drive(half_car(0.0), [class_f], dx, 110.0)),
        full_car=dict(
            dx_m=dxc, left_m=left.tolist(), right_m=right.tolist(), seat=[0.3, 0.35],
            run=drive(full_car(), [left, right], dxc, 60.0, seat=(0.3, 0.35)),
        ),
    )

    def clean(o):
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, (np.floating,)):
            return float(o)
        if isinstance(o, (np.integer,)):
            return int(o)
        if isinstance(o, np.bool_):
            return bool(o)
        return o

    OUT.write_text(json.dumps(clean(out)))
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes)")
    for name, r in [("bump smooth", out["bump"]["smooth"]), ("bumped", out["bump"]["bumped"]),
                    ("bumped slow", out["bump"]["bumped_slow"]), ("class F", out["class_f"]["run"]),
                    ("full car", out["full_car"]["run"])]:
        s = r["seat"]
        print(name, "a_w %.4g mtvv/a_w %.3f crest %.2f" % (s["weighted_rms"], s["mtvv_ratio"], s["crest_factor"]),
              {w: len(x["contact_lost"]) for w, x in r["wheels"].items()})


if __name__ == "__main__":
    main()
