"""The Python client openapi-python-client generates from openapi/openapi.json, used against a
running ridespec (.ci/openapi.sh generates it into generated/, starts the server and sets
RIDESPEC_URL): the typed answers must parse, and their figures must be the ones the server sent.

Reference values: the IRI of Sorel and Sroubek's profile_1 is published as 3.3355 m/km
(tests/fixtures/README.md); the `barbosa-2011` modes are the paper's Table 2 (1.03, 1.88, 11.72,
11.86 Hz).
"""

import json
import math
import os
from pathlib import Path

import pytest
from ridespec_client import Client
from ridespec_client.api.analyses import create
from ridespec_client.api.vehicle import modes as modes_api
from ridespec_client.models import (
    AnalysisRequest,
    IriInput,
    ModesRequest,
    OneUniformTrack,
    PresetByName,
    PresetByNamePreset,
    Problem,
    Report,
    Summary,
)
from ridespec_client.types import File

ROOT = Path(__file__).resolve().parents[3]
SOREL = ROOT / "examples/profiles/sorel_profile_1.txt"


@pytest.fixture(scope="module")
def client():
    return Client(base_url=os.environ["RIDESPEC_URL"], timeout=60.0, raise_on_unexpected_status=True)


def profile_1km():
    """The README's 1 km profile made on the spot, 4000 samples at 0.25 m."""
    return [0.004 * math.sin(0.07 * i) + 0.001 * math.sin(1.3 * i) for i in range(4000)]


def test_a_json_analysis_parses_as_a_typed_report(client):
    body = AnalysisRequest(
        profile=OneUniformTrack(elevations=profile_1km(), spacing_m=0.25),
        vehicle=PresetByName(preset=PresetByNamePreset("barbosa-2011")),
        speeds_kmh=[60.0, 120.0],
        iri=IriInput(segment_length_m=100.0),
    )
    r = create.sync_detailed(client=client, body=body)
    assert r.status_code == 200, r.content[:300]
    report, raw = r.parsed, json.loads(r.content)
    assert isinstance(report, Report), type(report)
    # What a dashboard reads, typed, equal to the JSON the server sent.
    assert report.iso8608.class_ == raw["iso8608"]["class"]
    assert report.iso8608.class_ in "ABCDEFGH"
    assert report.iri.m_per_km == raw["iri"]["m_per_km"] > 0
    assert [s.m_per_km for s in report.iri.segments] == [s["m_per_km"] for s in raw["iri"]["segments"]]
    assert len(report.iri.segments) == 10  # 1000 m in segments of 100 m
    assert [x.speed_kmh for x in report.responses] == [60.0, 120.0]
    for typed, sent in zip(report.responses, raw["responses"]):
        assert typed.vertical_acceleration_rms_m_s2 == sent["vertical_acceleration_rms_m_s2"]
        assert typed.vertical_acceleration_rms_m_s2 > 0
        assert typed.comfort.vibration_total_value_m_s2 == sent["comfort"]["vibration_total_value_m_s2"]
        # Keyed by wheel (`front`, `rear`; `axle_1_left`, ... on axles).
        assert typed.tyre_load["front"].dlc == sent["tyre_load"]["front"]["dlc"]
    # Nothing the server sent is outside the model: the typed report writes back the same JSON.
    assert report.to_dict() == raw


def test_an_upload_gives_the_published_iri_and_the_summary_parses(client):
    upload = File(payload=SOREL.open("rb"), file_name=SOREL.name, mime_type="application/octet-stream")
    r = create.sync_detailed(client=client, body=upload, speeds_kmh="25.6,120")
    assert r.status_code == 200, r.content[:300]
    assert isinstance(r.parsed, Report)
    assert abs(r.parsed.iri.m_per_km - 3.3355) < 5e-5 * 3.3355 + 1e-3
    upload = File(payload=SOREL.open("rb"), file_name=SOREL.name, mime_type="application/octet-stream")
    r = create.sync_detailed(client=client, body=upload, include="summary")
    assert r.status_code == 200, r.content[:300]
    assert isinstance(r.parsed, Summary), type(r.parsed)
    assert r.parsed.iri.m_per_km == json.loads(r.content)["iri"]["m_per_km"]
    assert r.parsed.responses.speed_kmh == [25.6, 80.0, 120.0]


def test_a_refusal_parses_as_a_problem_naming_the_field(client):
    body = AnalysisRequest(profile=OneUniformTrack(elevations=profile_1km(), spacing_m=0.0))
    r = create.sync_detailed(client=client, body=body)
    assert r.status_code == 422
    assert isinstance(r.parsed, Problem)
    assert r.parsed.field == "profile.spacing_m"
    assert r.parsed.type_ == "urn:ridespec:problem:invalid-input"


def test_the_default_vehicle_modes_are_the_papers(client):
    r = modes_api.sync_detailed(client=client, body=ModesRequest())
    assert r.status_code == 200, r.content[:300]
    hz = sorted(m.natural_frequency_hz for m in r.parsed.modes)
    assert [round(f, 2) for f in hz] == [1.03, 1.88, 11.72, 11.86]
