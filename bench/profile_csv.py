#!/usr/bin/env python3
"""Write the benchmark profile: N samples at 0.05 m, `station_m,elevation_mm` rows (%.2f, %.4f),
a seeded random walk plus a long wave. Used by bench/pipeline.sh and bench/parse.sh so both time
the same bytes.  Usage: profile_csv.py OUT.csv [N]"""
import sys

import numpy as np

out = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 2_000_000
dx = 0.05
rng = np.random.default_rng(1)
z = np.cumsum(rng.normal(0, 1e-4, n)) + 0.002 * np.sin(np.arange(n) * dx * 0.3)
np.savetxt(out, np.column_stack([np.arange(n) * dx, z * 1e3]), fmt=["%.2f", "%.4f"],
           delimiter=",", header="station_m,elevation_mm", comments="")
