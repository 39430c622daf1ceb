#!/usr/bin/env python3
"""Regenerate tests/fixtures/{welch,inertance}.json with numpy/scipy as the independent oracle.

    python3 -m venv scripts/.venv && scripts/.venv/bin/pip install numpy scipy
    scripts/.venv/bin/python scripts/gen_fixtures.py

welch.json: profiles (stored, so the Rust tests need no Python) and scipy.signal.welch of each with
a periodic Hann window, nperseg N, noverlap N//2, linear detrend, density scaling.

inertance.json: vehicles, and for two speeds the vertical and pitch inertance -w^2 H(w) from a
direct numpy.linalg.solve of (K - w^2 M + i w C) H = [0, 0, k_tf + i w c_tf, (k_tr + i w c_tr) e^(-i w L/V)],
with M, C, K written out entry by entry from the half-car's energies; and the eigenvalues of the
8x8 state matrix from numpy.linalg.eigvals.
"""
import json
import pathlib

import numpy as np
import scipy
import scipy.signal

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "fixtures"


def synthetic_road(n, dx, gd_n0, seed):
    """A random-phase sum of cosines with the ISO 8608 spectrum G_d(n0) (n/0.1)^-2 plus a grade."""
    rng = np.random.default_rng(seed)
    x = np.arange(n) * dx
    length = n * dx
    dn = 1.0 / length
    freqs = np.arange(1, n // 2) * dn
    amp = np.sqrt(2.0 * gd_n0 * (freqs / 0.1) ** -2.0 * dn)
    phase = rng.uniform(0, 2 * np.pi, freqs.size)
    z = np.zeros(n)
    for chunk in range(0, freqs.size, 512):
        f = freqs[chunk:chunk + 512, None]
        z += (amp[chunk:chunk + 512, None] * np.cos(2 * np.pi * f * x[None, :] + phase[chunk:chunk + 512, None])).sum(0)
    return z + 0.01 * x + 5.0


def welch_case(name, z, dx, nperseg):
    f, p = scipy.signal.welch(z, fs=1.0 / dx, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                              detrend="linear", scaling="density")
    return {"name": name, "spacing_m": dx, "nperseg": nperseg, "elevations_m": z.tolist(),
            "spatial_frequency_cpm": f.tolist(), "gd_m3": p.tolist()}


def matrices(v):
    a, b = v["cg_to_front_axle_m"], v["cg_to_rear_axle_m"]
    fr, re = v["front"], v["rear"]

    def coupling(sf, sr, tf, tr):
        return np.array([
            [sf + sr, a * sf - b * sr, -sf, -sr],
            [a * sf - b * sr, a * a * sf + b * b * sr, -a * sf, b * sr],
            [-sf, -a * sf, sf + tf, 0.0],
            [-sr, b * sr, 0.0, sr + tr],
        ])

    m = np.diag([v["body_mass_kg"], v["pitch_inertia_kg_m2"], fr["unsprung_mass_kg"], re["unsprung_mass_kg"]])
    k = coupling(fr["suspension_stiffness_n_m"], re["suspension_stiffness_n_m"],
                 fr["tyre_stiffness_n_m"], re["tyre_stiffness_n_m"])
    c = coupling(fr["suspension_damping_n_s_m"], re["suspension_damping_n_s_m"],
                 fr["tyre_damping_n_s_m"], re["tyre_damping_n_s_m"])
    return m, c, k


def inertance_case(name, v, speeds_kmh, freqs):
    m, c, k = matrices(v)
    length = v["cg_to_front_axle_m"] + v["cg_to_rear_axle_m"]
    out = {"name": name, "vehicle": v, "frequency_hz": list(freqs), "speeds": []}
    for s in speeds_kmh:
        delay = length / (s / 3.6)
        vert, pitch = [], []
        for f in freqs:
            w = 2 * np.pi * f
            rhs = np.array([0, 0, v["front"]["tyre_stiffness_n_m"] + 1j * w * v["front"]["tyre_damping_n_s_m"],
                            (v["rear"]["tyre_stiffness_n_m"] + 1j * w * v["rear"]["tyre_damping_n_s_m"])
                            * np.exp(-1j * w * delay)])
            h = np.linalg.solve(k - w * w * m + 1j * w * c, rhs)
            i = -w * w * h
            vert.append([i[0].real, i[0].imag])
            pitch.append([i[1].real, i[1].imag])
        out["speeds"].append({"speed_kmh": s, "vertical": vert, "pitch": pitch})
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((4, 4)), np.eye(4)], [-minv @ k, -minv @ c]])
    ev = np.linalg.eigvals(a)
    ev = sorted((e for e in ev if e.imag > 0), key=abs)
    out["eigenvalues"] = [[e.real, e.imag] for e in ev]
    return out


def main():
    sorel = np.loadtxt(ROOT / "examples" / "profiles" / "sorel_profile_1.txt")
    welch = [
        welch_case("synthetic class C, 0.25 m, N 512", synthetic_road(8000, 0.25, 256e-6, 1), 0.25, 512),
        welch_case("synthetic class E, 0.05 m, N 2048", synthetic_road(20000, 0.05, 4096e-6, 2), 0.05, 2048),
        welch_case("synthetic class A, 0.1 m, odd N 301", synthetic_road(5000, 0.1, 16e-6, 3), 0.1, 301),
        welch_case("measured (Sorel profile 1), 0.25 m, N 512", sorel[:, 1], 0.25, 512),
    ]
    axle = {"suspension_stiffness_n_m": 18250.0, "suspension_damping_n_s_m": 912.5, "unsprung_mass_kg": 30.0,
            "tyre_stiffness_n_m": 150000.0, "tyre_damping_n_s_m": 0.0}
    barbosa = {"body_mass_kg": 750.0, "pitch_inertia_kg_m2": 360.0, "cg_to_front_axle_m": 1.0,
               "cg_to_rear_axle_m": 1.4, "front": axle, "rear": axle}
    asymmetric = {"body_mass_kg": 1210.0, "pitch_inertia_kg_m2": 1830.0, "cg_to_front_axle_m": 1.17,
                  "cg_to_rear_axle_m": 1.63,
                  "front": {"suspension_stiffness_n_m": 26500.0, "suspension_damping_n_s_m": 1520.0,
                            "unsprung_mass_kg": 41.0, "tyre_stiffness_n_m": 205000.0, "tyre_damping_n_s_m": 140.0},
                  "rear": {"suspension_stiffness_n_m": 21800.0, "suspension_damping_n_s_m": 1290.0,
                           "unsprung_mass_kg": 46.5, "tyre_stiffness_n_m": 198000.0, "tyre_damping_n_s_m": 95.0}}
    lin = [0.1 + j * (40.0 - 0.1) / 399 for j in range(400)]
    log = [0.1 * (40.0 / 0.1) ** (j / 299) for j in range(300)]
    inert = [
        inertance_case("barbosa-2011, linear grid", barbosa, [25.6, 120.0], lin),
        inertance_case("asymmetric with tyre damping, log grid", asymmetric, [25.6, 120.0], log),
    ]
    meta = {"numpy": np.__version__, "scipy": scipy.__version__}
    (OUT / "welch.json").write_text(json.dumps({"generated_by": "scripts/gen_fixtures.py", **meta, "cases": welch}))
    (OUT / "inertance.json").write_text(json.dumps({"generated_by": "scripts/gen_fixtures.py", **meta, "cases": inert}))


if __name__ == "__main__":
    main()
