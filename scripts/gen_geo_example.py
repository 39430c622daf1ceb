"""Write examples/profiles/geo_route.csv: a synthetic, geo-referenced road profile.

Usage: scripts/.venv/bin/python scripts/gen_geo_example.py (numpy).

1.2 km at 0.25 m, one track, in three stretches of 400 m whose roughness rises (ISO 8608
random-phase roads, w = 2, G_d(n0) of 2e-6, 8e-6 and 32e-6 m^3, so that their IRIs fall in the
good, fair and poor categories of 23 CFR 490.313), joined without a step. The coordinates are
made up: a route starting at 45.0 N, 7.0 E that bends from heading north-east to east and back
(WGS 84 degrees on a sphere of 6371 km, seven decimals, about a centimetre). Not a real road.
"""
import math
from pathlib import Path

import numpy as np

DX = 0.25
LENGTH = 1200.0
N0 = 0.1
R = 6_371_000.0


def road(n, gd_n0, rng):
    """Random-phase sum of cosines of the ISO 8608 PSD G(n) = gd_n0 (n/n0)^-2, 0.011-2.83 c/m."""
    x = np.arange(n) * DX
    freqs = np.linspace(0.011, 2.83, 2000)
    dn = freqs[1] - freqs[0]
    amp = np.sqrt(2 * gd_n0 * (freqs / N0) ** -2 * dn)
    phase = rng.uniform(0, 2 * np.pi, freqs.size)
    z = np.zeros(n)
    for a, f, p in zip(amp, freqs, phase):
        z += a * np.cos(2 * np.pi * f * x + p)
    return z


def main():
    rng = np.random.default_rng(21)
    n = int(LENGTH / DX) + 1
    x = np.arange(n) * DX
    per = n // 3 + 1
    parts = [road(per, g, rng) for g in (2e-6, 8e-6, 32e-6)]
    z = np.empty(n)
    offset = 0.0
    for k, part in enumerate(parts):
        lo, hi = k * per, min((k + 1) * per, n)
        seg = part[: hi - lo] + offset
        if k > 0:
            seg += z[lo - 1] - seg[0]
        z[lo:hi] = seg
    # Heading (degrees from north) bending 45 -> 90 -> 60 along the route.
    heading = np.radians(45 + 45 * np.sin(np.pi * x / LENGTH) - 15 * x / LENGTH)
    lat = np.empty(n)
    lon = np.empty(n)
    lat[0], lon[0] = 45.0, 7.0
    for i in range(1, n):
        h = heading[i - 1]
        lat[i] = lat[i - 1] + math.degrees(DX * math.cos(h) / R)
        lon[i] = lon[i - 1] + math.degrees(DX * math.sin(h) / (R * math.cos(math.radians(lat[i - 1]))))
    out = Path(__file__).resolve().parent.parent / "examples/profiles/geo_route.csv"
    with out.open("w") as f:
        f.write("# synthetic road, made-up route (not a real road): see examples/profiles/README.md\n")
        f.write("station_m,elevation_mm,lat,lon\n")
        for i in range(n):
            f.write(f"{x[i]:.2f},{1000 * z[i]:.4f},{lat[i]:.7f},{lon[i]:.7f}\n")


if __name__ == "__main__":
    main()
