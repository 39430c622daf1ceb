#!/usr/bin/env python3
"""Regenerate tests/fixtures/csv_missing.json with numpy as the independent oracle of
`missing=interpolate`.

    python3 -m venv scripts/.venv && scripts/.venv/bin/pip install numpy scipy
    scripts/.venv/bin/python scripts/gen_csv_fixtures.py

The measured profile examples/profiles/sorel_profile_1.txt (station_m elevation_m, 0.25 m apart)
loses the elevations of the rows listed below (gaps of one, two and three samples: at most 1 m
between the measured neighbours); numpy.interp over the remaining rows gives each lost elevation.
The Rust test writes the profile as CSV with those cells blank (or `NaN`), reads it with
missing=interpolate, and compares.
"""
import json
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCE = "examples/profiles/sorel_profile_1.txt"
OUT = ROOT / "tests" / "fixtures" / "csv_missing.json"

# 0-based data rows whose elevation is blank; NAN_ROWS are written `NaN` instead.
BLANK_ROWS = [100, 500, 501, 1000, 1001, 1002, 2000]
NAN_ROWS = [1500, 1501]


def main():
    data = np.loadtxt(ROOT / SOURCE)
    x, z = data[:, 0], data[:, 1]
    lost = sorted(BLANK_ROWS + NAN_ROWS)
    keep = np.ones(len(x), dtype=bool)
    keep[lost] = False
    filled = np.interp(x[lost], x[keep], z[keep])
    OUT.write_text(
        json.dumps(
            {
                "source": SOURCE,
                "blank_rows": BLANK_ROWS,
                "nan_rows": NAN_ROWS,
                "stations_m": x[lost].tolist(),
                "expected_elevation_m": filled.tolist(),
                "gaps": 5,
            },
            indent=1,
        )
        + "\n"
    )


if __name__ == "__main__":
    main()
