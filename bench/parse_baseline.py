#!/usr/bin/env python3
"""pandas.read_csv on a profile CSV held in memory: the baseline bench/parse.sh sets beside
ridespec's reader on the same bytes.

Prints JSON: bytes, rows, and the median (and all) wall times in seconds of `repeats` runs of
pandas.read_csv(io.BytesIO(data)) with its default C engine and float64 columns, and, where
pyarrow is installed, engine="pyarrow" too. Each run's result is checked (row count and the sum of
the elevations against numpy.loadtxt of the same bytes) so that what is timed is a full parse.
Usage: parse_baseline.py FILE [--repeats N]
"""
import argparse
import io
import json
import statistics
import time

import numpy as np
import pandas as pd

ap = argparse.ArgumentParser()
ap.add_argument("file")
ap.add_argument("--repeats", type=int, default=9)
args = ap.parse_args()

data = open(args.file, "rb").read()
reference = np.loadtxt(io.BytesIO(data), delimiter=",", skiprows=1)


def timed(**kw):
    times = []
    for _ in range(args.repeats):
        t = time.perf_counter()
        df = pd.read_csv(io.BytesIO(data), dtype="float64", **kw)
        times.append(time.perf_counter() - t)
        assert len(df) == len(reference)
        assert abs(df.iloc[:, 1].sum() - reference[:, 1].sum()) <= 1e-9 * abs(reference[:, 1]).sum()
    return {"median_s": statistics.median(times), "times_s": times}


out = {"bytes": len(data), "rows": len(reference), "pandas_c": timed(), "pandas": pd.__version__}
try:
    import pyarrow  # noqa: F401

    out["pandas_pyarrow"] = timed(engine="pyarrow")
except ImportError:
    pass
print(json.dumps(out))
