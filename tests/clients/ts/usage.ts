// What a dashboard writes against the TypeScript types openapi-typescript generates from
// openapi/openapi.json (.ci/openapi.sh generates them into generated/ and runs `tsc --noEmit`).
// A field renamed, retyped or dropped in the contract fails this type-check; the
// `@ts-expect-error` lines fail it too if the types stop catching a misspelt field (if the
// generated types were `any`, say).
import type { components, paths } from "./generated/ridespec";

type Schemas = components["schemas"];
type Analyses = paths["/v1/analyses"]["post"];
export type AnalysisRequest = NonNullable<Analyses["requestBody"]>["content"]["application/json"];
export type AnalysisAnswer = Analyses["responses"][200]["content"]["application/json"];
export type Report = Schemas["Report"];
export type Problem = Analyses["responses"][422]["content"]["application/problem+json"];

/** A 1 km profile at 0.25 m, two speeds, segment IRIs of 100 m and the continuous IRI. */
export function analysisRequest(elevations: number[]): AnalysisRequest {
  const request: AnalysisRequest = {
    profile: { elevations, spacing_m: 0.25, units: "m" },
    vehicle: { preset: "barbosa-2011" },
    speeds_kmh: [25.6, 120],
    iri: { segment_length_m: 100, continuous: { step_m: 1 } },
    iri_units: "in_per_mi",
    comfort: { seat_x_m: 0.6, seat_y_m: 0 },
  };
  return request;
}

/** The query of an upload, typed: the CSV dialect's parameters are enums. */
export const uploadQuery: NonNullable<Analyses["parameters"]["query"]> = {
  units: "mm",
  delimiter: "semicolon",
  decimal: "comma",
  missing: "interpolate",
  speeds_kmh: "80",
};

// @ts-expect-error `spacing` is not a field: the profile's is `spacing_m`.
export const misspelt: AnalysisRequest = { profile: { elevations: [0, 1], spacing: 0.25 } };

// @ts-expect-error the delimiter is one of comma, semicolon, tab, whitespace.
export const badDelimiter: NonNullable<Analyses["parameters"]["query"]> = { delimiter: "pipe" };

/** The whole report (not `include=summary` nor sections): it has modes and the vehicle. */
export function isReport(answer: AnalysisAnswer): answer is Report {
  return "modes" in answer && "vehicle" in answer && "psd" in answer && answer.iri !== undefined && "segments" in answer.iri;
}

/** The figures a dashboard tile shows, read from the report. */
export interface Tile {
  isoClass: string | null;
  gdN0M3: number | null;
  iriMPerKm: number;
  iriInPerMi: number | null;
  segments: { startM: number; endM: number; mPerKm: number }[];
  roughPercent: number;
  rms: { speedKmh: number; verticalMS2: number | null; vibrationTotalMS2: number | null; dlcFront: number | null }[];
}

export function tile(report: Report): Tile {
  const iso: Schemas["Iso8608"] | null | undefined = report.iso8608;
  const iri: Schemas["IriReport"] = report.iri;
  return {
    isoClass: iso ? iso.class : null,
    gdN0M3: iso ? iso.gd_n0_m3 : null,
    iriMPerKm: iri.m_per_km,
    iriInPerMi: iri.in_per_mi ?? null,
    segments: iri.segments.map((s: Schemas["IriSegment"]) => ({
      startM: s.start_m,
      endM: s.end_m,
      mPerKm: s.m_per_km,
    })),
    roughPercent: iri.localized_roughness.percent,
    rms: report.responses.map((r: Schemas["SpeedResponse"]) => ({
      speedKmh: r.speed_kmh,
      verticalMS2: r.vertical_acceleration_rms_m_s2 ?? null,
      vibrationTotalMS2: r.comfort?.vibration_total_value_m_s2 ?? null,
      // Keyed by wheel: `front` and `rear` for the half-car, `axle_1_left`, ... on axles.
      dlcFront: r.tyre_load?.front?.dlc ?? null,
    })),
  };
}

/** A refusal names the field and the value. */
export function explain(problem: Problem): string {
  return `${problem.status} ${problem.title}: ${problem.field ?? ""} ${problem.detail ?? ""}`;
}
