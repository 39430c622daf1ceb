#!/usr/bin/env python3
"""The numpy/scipy pipeline a scientist would write for ridespec's outputs on one CSV profile.

    python bench/pipeline.py PROFILE.csv OUT.json

pandas.read_csv; scipy.signal.welch (periodic Hann, 50 % overlap, linear detrend); the Golden Car IRI
as a discrete filter of the 250 mm slope (scipy.signal.lfilter of the exact discretisation, with the
11 m initial state); numpy eig for the half-car's modes and numpy solve for the inertance at three
speeds on 400 frequencies; the ride PSDs and RMS; json.dump of the lot.
"""
import json
import sys

import numpy as np
import pandas as pd
import scipy.linalg
import scipy.signal


def main(path, out):
    df = pd.read_csv(path, comment="#")
    x, z = df.iloc[:, 0].to_numpy(), df.iloc[:, 1].to_numpy() * 1e-3  # mm to m
    dx = (x[-1] - x[0]) / (len(x) - 1)

    nseg = 1 << int(np.ceil(np.log2((1 / 0.011) / dx)))
    nseg = min(nseg, 1 << int(np.floor(np.log2(len(z) // 4))))
    n, gd = scipy.signal.welch(z, fs=1 / dx, window="hann", nperseg=nseg, noverlap=nseg // 2,
                               detrend="linear", scaling="density")

    k1, k2, c, mu, v = 653.0, 63.3, 6.0, 0.15, 80 / 3.6
    a = np.array([[0, 1, 0, 0], [-k2, -c, k2, c], [0, 0, 0, 1], [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    b = np.array([0, 0, 0, k1 / mu])
    st = scipy.linalg.expm(a * dx / v)
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    k = max(1, round(0.25 / dx))
    s = (z[k:] - z[:-k]) / (k * dx)
    i11 = min(round(11 / dx), len(z) - 1)
    s0 = (z[i11] - z[0]) / (i11 * dx)
    x0 = np.array([s0, 0, s0, 0])
    # y_i = C x_{i+1}, x_{i+1} = ST x_i + PR s_i: a state-space filter, run as lfilter with the state's
    # initial conditions; lfilter needs the transfer function and the equivalent initial state.
    cc = np.array([1, 0, -1, 0])
    num, den = scipy.signal.ss2tf(st, pr[:, None], (cc @ st)[None, :], np.array([[cc @ pr]]))
    zi = scipy.signal.lfiltic(num[0], den, [], [])
    # The free response of x0 added separately (linear): y_free_i = C ST^(i+1) x0, decays in a few s.
    y = scipy.signal.lfilter(num[0], den, s, zi=zi)[0]
    free = np.empty(min(len(s), 20000))
    state = x0.copy()
    for i in range(len(free)):
        state = st @ state
        free[i] = cc @ state
    y[: len(free)] += free
    iri = 1000 * np.abs(y).mean()

    axle = dict(ks=18250.0, cs=912.5, mu=30.0, kt=150000.0, ct=0.0)
    mb, j, aa, bb = 750.0, 360.0, 1.0, 1.4
    m = np.diag([mb, j, axle["mu"], axle["mu"]])

    def coupling(sf, sr, tf, tr):
        return np.array([[sf + sr, aa * sf - bb * sr, -sf, -sr],
                         [aa * sf - bb * sr, aa * aa * sf + bb * bb * sr, -aa * sf, bb * sr],
                         [-sf, -aa * sf, sf + tf, 0], [-sr, bb * sr, 0, sr + tr]])

    kk = coupling(axle["ks"], axle["ks"], axle["kt"], axle["kt"])
    cm = coupling(axle["cs"], axle["cs"], axle["ct"], axle["ct"])
    minv = np.linalg.inv(m)
    lam = np.linalg.eig(np.block([[np.zeros((4, 4)), np.eye(4)], [-minv @ kk, -minv @ cm]]))[0]
    lam = sorted((l for l in lam if l.imag > 0), key=abs)
    modes = [{"natural_frequency_hz": abs(l) / 2 / np.pi, "damping_ratio": -l.real / abs(l)} for l in lam]

    f = np.linspace(0.1, 40, 400)
    lo, hi = 2 / (nseg * dx), 0.8 / (2 * dx)
    responses = []
    for kmh in (25.6, 80.0, 120.0):
        vv = kmh / 3.6
        w = 2 * np.pi * f
        iz, ith = np.empty(len(f), complex), np.empty(len(f), complex)
        for q, wq in enumerate(w):
            rhs = np.array([0, 0, axle["kt"], axle["kt"] * np.exp(-1j * wq * (aa + bb) / vv)])
            h = np.linalg.solve(kk - wq * wq * m + 1j * wq * cm, rhs)
            iz[q], ith[q] = -wq * wq * h[0], -wq * wq * h[1]
        nn = f / vv
        inside = (nn >= lo) & (nn <= hi)
        su = np.where(inside, np.exp(np.interp(np.log(nn), np.log(n[1:]), np.log(gd[1:]))) / vv, np.nan)
        gz, gth = np.abs(iz) ** 2 * su, np.abs(ith) ** 2 * su
        rms = float(np.sqrt(np.trapezoid(gz[inside], f[inside])))
        responses.append({"speed_kmh": kmh, "vertical_inertance": np.abs(iz).tolist(),
                          "pitch_inertance": np.abs(ith).tolist(), "vertical_acceleration_psd": gz.tolist(),
                          "pitch_acceleration_psd": gth.tolist(), "vertical_rms": rms})
    with open(out, "w") as fh:
        json.dump({"psd": {"n": n.tolist(), "gd": gd.tolist()}, "iri_m_per_km": iri, "modes": modes,
                   "responses": responses}, fh)
    print(f"IRI {iri:.4f} m/km", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
