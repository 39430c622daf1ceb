"""Check a ridespec GeoJSON answer with independent implementations.

Usage: python scripts/check_geojson.py PROFILE.csv ANSWER.geojson REPORT.json STEP_M
(PyPI geojson, shapely and numpy; run by .ci/geojson.sh in its own venv).

* geojson.loads(...).is_valid: an RFC 7946 FeatureCollection;
* shapely: every LineString is valid, with at least two positions;
* order: every position is [longitude, latitude] inside the profile's own bounding box;
* the ends of each segment are numpy.interp of the profile's lat and lon columns at the report's
  segment stations (to 1e-9 degrees), the positions inside are the profile's own, at most one
  every STEP_M; the segments' condition and IRI are the report's.
"""
import csv
import json
import sys

import geojson
import numpy as np
from shapely.geometry import shape

profile, answer, report_path, step = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
with open(profile) as f:
    rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
header, rows = rows[0], rows[1:]
x = np.array([float(r[header.index("station_m")]) for r in rows])
lat = np.array([float(r[header.index("lat")]) for r in rows])
lon = np.array([float(r[header.index("lon")]) for r in rows])
own = {(round(a, 9), round(b, 9)) for a, b in zip(lon, lat)}

with open(answer) as f:
    text = f.read()
# The geojson package checks validity; its objects round coordinates (to 6 decimals by default),
# so the numbers are compared on the plain JSON.
checked = geojson.loads(text)
assert checked.is_valid, checked.errors()
collection = json.loads(text)
assert collection["type"] == "FeatureCollection"
report = json.load(open(report_path))
segments = report["iri"]["segments"]
features = [f for f in collection["features"] if f["properties"]["kind"] == "iri_segment"]
areas = [f for f in collection["features"] if f["properties"]["kind"] == "localized_roughness"]
assert len(features) == len(segments), (len(features), len(segments))
assert len(areas) == len(report["iri"]["localized_roughness"]["areas"])
for f in collection["features"]:
    g = shape(f["geometry"])
    assert g.geom_type == "LineString" and g.is_valid and len(g.coords) >= 2, f["properties"]
    for p in g.coords:
        assert lon.min() - 1e-9 <= p[0] <= lon.max() + 1e-9, f"not a longitude first: {p}"
        assert lat.min() - 1e-9 <= p[1] <= lat.max() + 1e-9, f"not a latitude second: {p}"
worst = 0.0
for f, s in zip(features, segments):
    c = f["geometry"]["coordinates"]
    for pos, station in ((c[0], s["start_m"]), (c[-1], s["end_m"])):
        want = (np.interp(station, x, lon), np.interp(station, x, lat))
        worst = max(worst, abs(pos[0] - want[0]), abs(pos[1] - want[1]))
    inside = c[1:-1]
    assert all((round(p[0], 9), round(p[1], 9)) in own for p in inside), "an inside position is not the profile's"
    assert len(inside) <= (s["end_m"] - s["start_m"]) / step + 1e-9, (len(inside), s)
    assert f["properties"]["condition"] == s["condition"]
    assert f["properties"]["m_per_km"] == s["m_per_km"]
assert worst < 1e-9, f"segment ends {worst} degrees from numpy's interpolation"
print(f"{answer}: {len(features)} segments, {len(areas)} rough areas valid; ends within {worst:.2e} deg of numpy.interp")
