#!/usr/bin/env python3
"""Regenerate tests/fixtures/axles.json: vehicles on axles and the two-dimensional road, with
numpy/scipy as the independent oracle (venv as in tests/fixtures/README.md).

    scripts/.venv/bin/python scripts/gen_axle_fixtures.py

* M, C, K and the input matrices of a 3-axle rigid truck come from its energies (SPEC §1.13) by
  polarisation of the quadratic forms, V(e_i + e_j) - V(e_i) - V(e_j), not from any assembly of
  gradients; the static wheel loads by numpy.linalg.solve under gravity.
* Its response on isotropic model roads (w = 2 and w = 2.5) at two speeds: per frequency a direct
  solve of (K - w^2 M + i w C) H = B(w), the wheels' spectral matrix
  S_ww' = G_d(n) gamma(2 pi n |y_w - y_w'|) e^(-i w (d_w - d_w')/V) / V with gamma from
  scipy.special.kv and scipy.special.gamma, and every output's PSD as the full double sum
  T S T^H (no factorisation); RMS by the trapezoid rule; DLC, road stress factor 1 + 6 DLC^2 + 3 DLC^4.
* The preset eom-full-car's undamped natural frequencies (numpy.linalg.eigvals of M^-1 K).
* gamma(x) at several x and w against scipy.special.kv, and for w = 2 (x K_1(x), which ridespec
  evaluates on its own) at 600 log-spaced x from 1e-60 to 700 against scipy.special.k1.
* Two correlated tracks and scipy.signal.csd(right, left), scipy.signal.welch of each.
"""
import json
import pathlib

import numpy as np
import scipy.signal
import scipy.special

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "fixtures" / "axles.json"
G = 9.80665

TRUCK = {
    "body_mass_kg": 9000.0,
    "pitch_inertia_kg_m2": 40000.0,
    "roll_inertia_kg_m2": 6000.0,
    "axles": [
        {"x_m": 2.8, "track_width_m": 2.05, "suspension_stiffness_n_m": 300000.0,
         "suspension_damping_n_s_m": 10000.0, "unsprung_mass_kg": 350.0,
         "tyre_stiffness_n_m": 900000.0, "tyre_damping_n_s_m": 500.0,
         "anti_roll_stiffness_n_m_per_rad": 150000.0},
        {"x_m": -1.6, "track_width_m": 1.85, "suspension_stiffness_n_m": 500000.0,
         "suspension_damping_n_s_m": 15000.0, "unsprung_mass_kg": 500.0,
         "tyre_stiffness_n_m": 1800000.0, "tyre_damping_n_s_m": 800.0,
         "anti_roll_stiffness_n_m_per_rad": 0.0},
        {"x_m": -2.95, "track_width_m": 1.85, "suspension_stiffness_n_m": 450000.0,
         "suspension_damping_n_s_m": 14000.0, "unsprung_mass_kg": 480.0,
         "tyre_stiffness_n_m": 1700000.0, "tyre_damping_n_s_m": 800.0,
         "anti_roll_stiffness_n_m_per_rad": 80000.0},
    ],
}

EOM = {
    "body_mass_kg": 16975.0 / 9.81, "pitch_inertia_kg_m2": 3267.0, "roll_inertia_kg_m2": 818.0,
    "axles": [
        {"x_m": 1.189, "track_width_m": 1.595, "suspension_stiffness_n_m": 17000.0,
         "suspension_damping_n_s_m": 1000.0, "unsprung_mass_kg": 35.0,
         "tyre_stiffness_n_m": 180000.0, "tyre_damping_n_s_m": 0.0,
         "anti_roll_stiffness_n_m_per_rad": 0.0},
        {"x_m": -1.696, "track_width_m": 1.631, "suspension_stiffness_n_m": 19000.0,
         "suspension_damping_n_s_m": 1200.0, "unsprung_mass_kg": 30.0,
         "tyre_stiffness_n_m": 180000.0, "tyre_damping_n_s_m": 0.0,
         "anti_roll_stiffness_n_m_per_rad": 0.0},
    ],
}


def wheels(v):
    """(x, y, axle) per wheel: axle 1 left, axle 1 right, ..."""
    out = []
    for a in v["axles"]:
        out.append((a["x_m"], a["track_width_m"] / 2, a))
        out.append((a["x_m"], -a["track_width_m"] / 2, a))
    return out


def energy(v, q, u, key_s, key_t, key_roll):
    """The potential energy (key_s/key_t the stiffnesses) or dissipation (the dampings) at
    displacements (or velocities) q of the 3 + 2N DOFs and road inputs u, written from §1.13."""
    zb, th, ph = q[0], q[1], q[2]
    e = 0.0
    for w, (x, y, a) in enumerate(wheels(v)):
        zu = q[3 + w]
        e += 0.5 * a[key_s] * (zb + x * th + y * ph - zu) ** 2
        e += 0.5 * a[key_t] * (zu - u[w]) ** 2
    if key_roll:
        for i, a in enumerate(v["axles"]):
            t = a["track_width_m"]
            e += 0.5 * a[key_roll] * (ph - (q[3 + 2 * i] - q[4 + 2 * i]) / t) ** 2
    return e


def hessian(f, size):
    """The symmetric matrix of the quadratic form f (f(0) = 0) by polarisation."""
    h = np.zeros((size, size))
    eye = np.eye(size)
    for i in range(size):
        for j in range(size):
            h[i, j] = f(eye[i] + eye[j]) - f(eye[i]) - f(eye[j])
    return h


def matrices(v):
    n = 3 + 2 * len(v["axles"])
    nw = n - 3
    size = n + nw

    def form(key_s, key_t, key_roll):
        return hessian(lambda z: energy(v, z[:n], z[n:], key_s, key_t, key_roll), size)

    hk = form("suspension_stiffness_n_m", "tyre_stiffness_n_m", "anti_roll_stiffness_n_m_per_rad")
    hc = form("suspension_damping_n_s_m", "tyre_damping_n_s_m", None)
    m = np.diag([v["body_mass_kg"], v["pitch_inertia_kg_m2"], v["roll_inertia_kg_m2"]]
                + [a["unsprung_mass_kg"] for a in v["axles"] for _ in (0, 1)])
    # M q'' + C q' + K q = Bk u + Bc u', the input matrices minus the mixed Hessian blocks.
    return m, hc[:n, :n], hk[:n, :n], -hk[:n, n:], -hc[:n, n:]


def wk(f, f3, f4, q4, step):
    p = 2j * np.pi * f
    w = lambda fk: 2 * np.pi * fk
    sec = lambda wk_, q: p * p + p * wk_ / q + wk_ * wk_
    w1, w2 = w(0.4), w(100.0)
    hh = p * p / sec(w1, 1 / np.sqrt(2))
    hl = w2 * w2 / sec(w2, 1 / np.sqrt(2))
    ht = (1 + p / w(f3)) / (1 + p / (q4 * w(f4)) + p * p / w(f4) ** 2)
    hs = sec(w(step[0]), step[1]) / sec(w(step[2]), step[3]) if step else 1.0
    return hh * hl * ht * hs


def gamma_iso(nu, x):
    x = np.asarray(x, dtype=float)
    out = np.ones_like(x)
    pos = x > 0
    out[pos] = 2 ** (1 - nu) / scipy.special.gamma(nu) * x[pos] ** nu * scipy.special.kv(nu, x[pos])
    return out


def responses(v, gd_n0, waviness, speeds_kmh, freqs, seat):
    m, c, k, bk, bc = matrices(v)
    n = m.shape[0]
    ws = wheels(v)
    nw = len(ws)
    x1 = v["axles"][0]["x_m"]
    d = np.array([x1 - x for x, _, _ in ws])
    y = np.array([yy for _, yy, _ in ws])
    kt = np.array([a["tyre_stiffness_n_m"] for _, _, a in ws])
    ct = np.array([a["tyre_damping_n_s_m"] for _, _, a in ws])
    # Static loads: K q = -g (m_b e_zb + sum m_u e_zu), W = -k_t z_u.
    fg = -G * np.diag(m).copy()
    fg[1] = fg[2] = 0.0
    qs = np.linalg.solve(k, fg)
    static = -kt * qs[3:]
    nu = waviness / 2
    out = []
    for s in speeds_kmh:
        vv = s / 3.6
        rows = {key: [] for key in ["heave", "pitch", "roll", "seat_wk", "pitch_we", "roll_we"]}
        force = [[] for _ in range(nw)]
        travel = [[] for _ in range(nw)]
        for f in freqs:
            om = 2 * np.pi * f
            nn = f / vv
            a = k - om * om * m + 1j * om * c
            hu = np.linalg.solve(a, bk + 1j * om * bc)  # n x nw: DOFs per unit wheel input
            gd = gd_n0 * (nn / 0.1) ** (-waviness)
            b = np.abs(y[:, None] - y[None, :])
            delay = np.exp(-1j * om * (d[:, None] - d[None, :]) / vv)
            sm = gd / vv * gamma_iso(nu, 2 * np.pi * nn * b) * delay
            psd = lambda t: float(np.real(t @ sm @ t.conj()))
            acc = -om * om * hu
            rows["heave"].append(psd(acc[0]))
            rows["pitch"].append(psd(acc[1]))
            rows["roll"].append(psd(acc[2]))
            w_k = abs(wk(f, 12.5, 12.5, 0.63, (2.37, 0.91, 3.35, 0.91))) ** 2
            w_e = abs(wk(f, 1.0, 1.0, 0.63, None)) ** 2
            rows["seat_wk"].append(w_k * psd(acc[0] + seat[0] * acc[1] + seat[1] * acc[2]))
            rows["pitch_we"].append(w_e * psd(acc[1]))
            rows["roll_we"].append(w_e * psd(acc[2]))
            for w, (x, yy, _) in enumerate(ws):
                e = np.zeros(nw)
                e[w] = 1.0
                force[w].append(psd((kt[w] + 1j * om * ct[w]) * (e - hu[3 + w])))
                travel[w].append(psd(hu[0] + x * hu[1] + yy * hu[2] - hu[3 + w]))
        rms = lambda g: float(np.sqrt(np.trapezoid(g, freqs)))
        sigma = [rms(g) for g in force]
        dlc = [sg / w for sg, w in zip(sigma, static)]
        a_wz, a_wth, a_wph = rms(rows["seat_wk"]), rms(rows["pitch_we"]), rms(rows["roll_we"])
        out.append({
            "speed_kmh": s,
            "vertical_acceleration_psd": rows["heave"],
            "roll_acceleration_psd": rows["roll"],
            "vertical_acceleration_rms_m_s2": rms(rows["heave"]),
            "pitch_acceleration_rms_rad_s2": rms(rows["pitch"]),
            "roll_acceleration_rms_rad_s2": rms(rows["roll"]),
            "weighted_vertical_rms_m_s2": a_wz,
            "weighted_pitch_rms_rad_s2": a_wth,
            "weighted_roll_rms_rad_s2": a_wph,
            "vibration_total_value_m_s2": float(np.sqrt(a_wz**2 + (0.4 * a_wth) ** 2 + (0.63 * a_wph) ** 2)),
            "dynamic_force_rms_n": sigma,
            "dlc": dlc,
            "road_stress_factor": [1 + 6 * x**2 + 3 * x**4 for x in dlc],
            "suspension_travel_rms_m": [rms(g) for g in travel],
        })
    return {"static_load_n": static.tolist(), "speeds": out}


def main():
    freqs = np.linspace(0.5, 30.0, 60)
    cases = []
    for gd_n0, waviness in [(256e-6, 2.0), (64e-6, 2.5)]:
        r = responses(TRUCK, gd_n0, waviness, [30.0, 80.0], freqs, (1.2, 0.4))
        cases.append({"gd_n0_m3": gd_n0, "waviness": waviness, **r})
    m, _, k, _, _ = matrices(EOM)
    lam = np.linalg.eigvals(np.linalg.solve(m, k))
    eom_hz = sorted(float(np.sqrt(l.real) / (2 * np.pi)) for l in lam)

    xs = [0.0, 1e-3, 0.1, 0.5, 1.0, 1.2572, 2.0, 5.0, 20.0, 60.0]
    coherence = [{"waviness": w, "x": xs, "gamma": gamma_iso(w / 2, xs).tolist()}
                 for w in (2.0, 2.5, 3.0, 1.5)]
    xk1 = np.concatenate([np.geomspace(1e-60, 699.9, 600), [2.0, 4.0, 12.0]])
    coherence_w2 = {"x": xk1.tolist(), "gamma": (xk1 * scipy.special.k1(xk1)).tolist()}

    rng = np.random.default_rng(19)
    nsamp, dx = 6000, 0.25
    common = np.cumsum(rng.normal(size=nsamp)) * 1e-4
    left = common + np.cumsum(rng.normal(size=nsamp)) * 3e-5 + 1e-3 * np.sin(0.3 * np.arange(nsamp))
    right = 0.8 * np.roll(common, 3) + np.cumsum(rng.normal(size=nsamp)) * 3e-5
    nperseg = 512
    kw = dict(fs=1 / dx, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend="linear",
              scaling="density")
    fr, pxy = scipy.signal.csd(right, left, **kw)
    _, pll = scipy.signal.welch(left, **kw)
    _, prr = scipy.signal.welch(right, **kw)
    json.dump({
        "truck": TRUCK,
        "frequency_hz": freqs.tolist(),
        "seat": [1.2, 0.4],
        "model_roads": cases,
        "eom_full_car_undamped_hz": eom_hz,
        "coherence": coherence,
        "coherence_w2": coherence_w2,
        "tracks": {"spacing_m": dx, "nperseg": nperseg, "left": left.tolist(), "right": right.tolist(),
                   "frequency_cpm": fr.tolist(), "csd_re": pxy.real.tolist(), "csd_im": pxy.imag.tolist(),
                   "welch_left": pll.tolist(), "welch_right": prr.tolist()},
    }, open(OUT, "w"))
    print("wrote", OUT, eom_hz)


if __name__ == "__main__":
    main()
