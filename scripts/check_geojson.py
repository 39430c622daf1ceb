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
    if f["properties"]["kind"] == "time_domain_peak":
        assert g.geom_type == "Point" and g.is_valid, f["properties"]
    else:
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

# The time domain (SPEC 1.15), when the report has it: per speed a Point per seat peak at its
# station, then per wheel a LineString per listed contact-lost interval from half a simulated
# sample's spacing before its first sample to half one after its last.
peaks = [f for f in collection["features"] if f["properties"]["kind"] == "time_domain_peak"]
lost = [f for f in collection["features"] if f["properties"]["kind"] == "contact_lost"]
want_peaks, want_lost = [], []
for r in report["responses"]:
    t = r.get("time_domain")
    if t is None:
        continue
    half = r["speed_mps"] / t["sample_rate_hz"] / 2
    want_peaks += [(r["speed_kmh"], p) for p in t["seat"]["peaks"]]
    want_lost += [(r["speed_kmh"], w, c, half) for w, v in t["wheels"].items() for c in v["contact_lost"]]
assert len(peaks) == len(want_peaks), (len(peaks), len(want_peaks))
assert len(lost) == len(want_lost), (len(lost), len(want_lost))
td_worst = 0.0
for f, (v, p) in zip(peaks, want_peaks):
    props = f["properties"]
    assert props["speed_kmh"] == v and props["station_m"] == p["station_m"], (props, p)
    assert props["time_s"] == p["time_s"] and props["weighted_m_s2"] == p["weighted_m_s2"], (props, p)
    pos = f["geometry"]["coordinates"]
    want = (np.interp(p["station_m"], x, lon), np.interp(p["station_m"], x, lat))
    td_worst = max(td_worst, abs(pos[0] - want[0]), abs(pos[1] - want[1]))
for f, (v, wheel, c, half) in zip(lost, want_lost):
    props = f["properties"]
    assert (props["speed_kmh"], props["wheel"]) == (v, wheel), (props, v, wheel)
    assert (props["start_m"], props["end_m"]) == (c["start_m"], c["end_m"]), (props, c)
    coords = f["geometry"]["coordinates"]
    for pos, station in ((coords[0], c["start_m"] - half), (coords[-1], c["end_m"] + half)):
        want = (np.interp(station, x, lon), np.interp(station, x, lat))
        td_worst = max(td_worst, abs(pos[0] - want[0]), abs(pos[1] - want[1]))
assert td_worst < 1e-9, f"time-domain positions {td_worst} degrees from numpy's interpolation"
if want_peaks:
    print(f"{answer}: {len(peaks)} time-domain peaks, {len(lost)} contact-lost intervals within {td_worst:.2e} deg of numpy.interp")
print(f"{answer}: {len(features)} segments, {len(areas)} rough areas valid; ends within {worst:.2e} deg of numpy.interp")
