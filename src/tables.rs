//! The report's arrays as CSV tables: a header row with the unit in each column name, then one
//! row per value. Numbers are written in their shortest round-trip form (ryu, as the JSON writes
//! them), so a value read back from a cell is the JSON's value to the last bit; an absent value
//! (`null` in the JSON) is an empty cell.

use crate::output::Needs;
use crate::spectral::time::drive::TimeSeries;
use crate::spectral::{InvalidInput, Report};

/// The tables, by their names in `table=`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableKind {
    Psd,
    Bands,
    IriSegments,
    ContinuousIri,
    LocalizedRoughness,
    Responses,
    SpeedSweep,
    TimeDomain,
}

impl TableKind {
    pub const ALL: [TableKind; 8] = [
        TableKind::Psd,
        TableKind::Bands,
        TableKind::IriSegments,
        TableKind::ContinuousIri,
        TableKind::LocalizedRoughness,
        TableKind::Responses,
        TableKind::SpeedSweep,
        TableKind::TimeDomain,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TableKind::Psd => "psd",
            TableKind::Bands => "bands",
            TableKind::IriSegments => "iri_segments",
            TableKind::ContinuousIri => "continuous_iri",
            TableKind::LocalizedRoughness => "localized_roughness",
            TableKind::Responses => "responses",
            TableKind::SpeedSweep => "speed_sweep",
            TableKind::TimeDomain => "time_domain",
        }
    }

    /// The report field this table needs that an analysis computes only when asked.
    pub fn needs(self) -> Option<Needs> {
        match self {
            TableKind::ContinuousIri => Some(Needs::ContinuousIri),
            TableKind::SpeedSweep => Some(Needs::SpeedSweep),
            TableKind::TimeDomain => Some(Needs::TimeSeries),
            _ => None,
        }
    }

    /// The table named `name`.
    ///
    /// # Errors
    /// An [`InvalidInput`] for field `table` naming the tables when none has that name.
    pub fn parse(name: &str) -> Result<Self, InvalidInput> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                InvalidInput::new(
                    "table",
                    name,
                    format!("is not a table (tables: {})", Self::names()),
                )
            })
    }

    /// The tables' names, comma-separated.
    pub fn names() -> String {
        Self::ALL.map(TableKind::name).join(", ")
    }
}

/// A CSV document being written: the header, then rows of numbers.
struct Csv {
    out: csv::Writer<Vec<u8>>,
    buf: ryu::Buffer,
}

impl Csv {
    fn new(header: &[&str]) -> Self {
        let mut out = csv::Writer::from_writer(Vec::new());
        out.write_record(header).expect("writing to memory");
        Self {
            out,
            buf: ryu::Buffer::new(),
        }
    }

    fn row(&mut self, cells: impl IntoIterator<Item = Option<f64>>) {
        self.row_then(cells, None);
    }

    /// A row of numbers, then a text cell when `text` is given (quoted as CSV needs).
    fn row_then(&mut self, cells: impl IntoIterator<Item = Option<f64>>, text: Option<&str>) {
        for cell in cells {
            let text = match cell {
                Some(v) if v.is_finite() => self.buf.format_finite(v),
                _ => "",
            };
            self.out.write_field(text).expect("writing to memory");
        }
        if let Some(text) = text {
            self.out.write_field(text).expect("writing to memory");
        }
        self.out
            .write_record(None::<&[u8]>)
            .expect("writing to memory");
    }

    fn finish(self) -> String {
        let bytes = self.out.into_inner().expect("writing to memory");
        String::from_utf8(bytes).expect("numbers, headers and UTF-8 names")
    }
}

/// The PSD bins: `spatial_frequency_cpm,gd_m3`.
pub fn psd(report: &Report) -> String {
    let mut csv = Csv::new(&["spatial_frequency_cpm", "gd_m3"]);
    let psd = &report.psd;
    for (n, g) in psd.spatial_frequency_cpm.iter().zip(&psd.gd_m3) {
        csv.row([Some(*n), Some(*g)]);
    }
    csv.finish()
}

/// The 1/3-octave bands: centre, edges, mean G_d and the bins averaged.
pub fn bands(report: &Report) -> String {
    let mut csv = Csv::new(&["center_cpm", "lower_cpm", "upper_cpm", "gd_m3", "bins"]);
    for b in &report.psd.bands {
        csv.row([
            Some(b.center_cpm),
            Some(b.lower_cpm),
            Some(b.upper_cpm),
            Some(b.gd_m3),
            Some(b.bins as f64),
        ]);
    }
    csv.finish()
}

/// Column names `track_1_<unit>`, ... for a report of several tracks; none for one track.
fn track_columns(report: &Report, unit: &str) -> Vec<String> {
    let tracks = report.iri.tracks.len();
    if tracks > 1 {
        (1..=tracks).map(|t| format!("track_{t}_{unit}")).collect()
    } else {
        Vec::new()
    }
}

/// A header row: the `base` columns, then the in/mi column when the report has it, then the
/// tracks' columns.
fn header<'a>(base: &[&'a str], in_per_mi: Option<&'a str>, tracks: &'a [String]) -> Vec<&'a str> {
    base.iter()
        .copied()
        .chain(in_per_mi)
        .chain(tracks.iter().map(String::as_str))
        .collect()
}

/// The segment IRIs (the MRI with several tracks; `in_per_mi` beside it when the report has
/// it), then each track's when there are several, then the segment's `condition` (last, so the
/// numeric columns keep their places).
pub fn iri_segments(report: &Report) -> String {
    let iri = &report.iri;
    let in_per_mi = iri.segments.first().is_some_and(|s| s.in_per_mi.is_some());
    let tracks = track_columns(report, "m_per_km");
    let mut columns = header(
        &["start_m", "end_m", "m_per_km"],
        in_per_mi.then_some("in_per_mi"),
        &tracks,
    );
    columns.push("condition");
    let mut csv = Csv::new(&columns);
    for (i, s) in iri.segments.iter().enumerate() {
        let each = iri
            .tracks
            .iter()
            .filter(|_| !tracks.is_empty())
            .map(|t| t.segments.get(i).map(|s| s.m_per_km));
        csv.row_then(
            [Some(s.start_m), Some(s.end_m), Some(s.m_per_km)]
                .into_iter()
                .chain(in_per_mi.then_some(s.in_per_mi))
                .chain(each),
            Some(s.condition.as_deref().unwrap_or("")),
        );
    }
    csv.finish()
}

/// One row per speed and frequency: the inertances, the road input and the acceleration PSDs.
pub fn responses(report: &Report) -> String {
    // A vehicle on axles adds its roll: inertance to the anti-phase input and acceleration PSD.
    let rolls = report.responses.iter().any(|r| r.roll_inertance.is_some());
    let mut columns = vec![
        "speed_kmh",
        "frequency_hz",
        "vertical_inertance_magnitude_m_s2_per_m",
        "vertical_inertance_phase_deg",
        "pitch_inertance_magnitude_rad_s2_per_m",
        "pitch_inertance_phase_deg",
        "road_input_psd_m2_hz",
        "vertical_acceleration_psd_m2_s4_hz",
        "pitch_acceleration_psd_rad2_s4_hz",
    ];
    if rolls {
        columns.extend([
            "roll_inertance_magnitude_rad_s2_per_m",
            "roll_inertance_phase_deg",
            "roll_acceleration_psd_rad2_s4_hz",
        ]);
    }
    let mut csv = Csv::new(&columns);
    let at = |v: &Option<Vec<Option<f64>>>, j: usize| v.as_ref().and_then(|v| v[j]);
    for r in &report.responses {
        for (j, f) in r.frequency_hz.iter().enumerate() {
            let roll = r.roll_inertance.as_ref().map(|i| {
                [
                    Some(i.magnitude[j]),
                    Some(i.phase_deg[j]),
                    r.roll_acceleration_psd.as_ref().and_then(|p| at(p, j)),
                ]
            });
            csv.row(
                [
                    Some(r.speed_kmh),
                    Some(*f),
                    Some(r.vertical_inertance.magnitude[j]),
                    Some(r.vertical_inertance.phase_deg[j]),
                    Some(r.pitch_inertance.magnitude[j]),
                    Some(r.pitch_inertance.phase_deg[j]),
                    at(&r.road_input_psd_m2_hz, j),
                    at(&r.vertical_acceleration_psd, j),
                    at(&r.pitch_acceleration_psd, j),
                ]
                .into_iter()
                .chain(roll.into_iter().flatten()),
            );
        }
    }
    csv.finish()
}

/// The continuous IRI at its stations (the continuous MRI with several tracks, then each
/// track's), with `in_per_mi` beside it when the report has it.
///
/// # Errors
/// An [`InvalidInput`] for field `table` naming the option to set when the report has no
/// continuous IRI (it is computed only when asked).
pub fn continuous_iri(report: &Report) -> Result<String, InvalidInput> {
    let Some(c) = &report.iri.continuous else {
        return Err(Needs::ContinuousIri.refusal("table", TableKind::ContinuousIri.name()));
    };
    let tracks = track_columns(report, "m_per_km");
    let columns = header(
        &["station_m", "m_per_km"],
        c.in_per_mi.is_some().then_some("in_per_mi"),
        &tracks,
    );
    let each: Vec<&[f64]> = report
        .iri
        .tracks
        .iter()
        .filter(|_| !tracks.is_empty())
        .map(|t| t.continuous.as_ref().map_or(&[][..], |c| &c.m_per_km))
        .collect();
    let mut csv = Csv::new(&columns);
    for (i, (x, v)) in c.station_m.iter().zip(&c.m_per_km).enumerate() {
        csv.row(
            [Some(*x), Some(*v)]
                .into_iter()
                .chain(c.in_per_mi.as_ref().map(|m| m.get(i).copied()))
                .chain(each.iter().map(|t| t.get(i).copied())),
        );
    }
    Ok(csv.finish())
}

/// The rough areas of `iri.localized_roughness` (the continuous MRI's with several tracks),
/// with `max_in_per_mi` when the report has it. Always in the report; as in the JSON, at most
/// [`MAX_ROUGH_AREAS`](crate::spectral::iri::MAX_ROUGH_AREAS) areas are listed.
pub fn localized_roughness(report: &Report) -> String {
    let lr = &report.iri.localized_roughness;
    let in_per_mi = lr.threshold_in_per_mi.is_some();
    let mut csv = Csv::new(&header(
        &["start_m", "end_m", "length_m", "max_m_per_km"],
        in_per_mi.then_some("max_in_per_mi"),
        &[],
    ));
    for a in &lr.areas {
        csv.row(
            [
                Some(a.start_m),
                Some(a.end_m),
                Some(a.length_m),
                Some(a.max_m_per_km),
            ]
            .into_iter()
            .chain(in_per_mi.then_some(a.max_in_per_mi)),
        );
    }
    csv.finish()
}

/// The speed sweep, one row per speed, with the field names of the JSON (`null` figures are
/// empty cells).
///
/// # Errors
/// An [`InvalidInput`] for field `table` naming the option to set when the report has no sweep
/// (it is computed only for a range of speeds).
pub fn speed_sweep(report: &Report) -> Result<String, InvalidInput> {
    let Some(rows) = &report.speed_sweep else {
        return Err(Needs::SpeedSweep.refusal("table", TableKind::SpeedSweep.name()));
    };
    let mut columns: Vec<String> = [
        "speed_kmh",
        "vertical_acceleration_rms_m_s2",
        "pitch_acceleration_rms_rad_s2",
        "weighted_vertical_rms_m_s2",
        "vibration_total_value_m_s2",
        "dlc_front",
        "dlc_rear",
        "contact_loss_probability_front",
        "contact_loss_probability_rear",
    ]
    .map(String::from)
    .to_vec();
    // A vehicle on axles adds its roll and, per wheel, the DLC, contact loss and road stress.
    let rolls = rows
        .iter()
        .any(|r| r.roll_acceleration_rms_rad_s2.is_some());
    let wheels: Vec<String> = rows
        .iter()
        .find_map(|r| r.wheels.as_ref())
        .map(|w| w.0.iter().map(|(name, _)| name.clone()).collect())
        .unwrap_or_default();
    if rolls {
        columns.push("roll_acceleration_rms_rad_s2".into());
        for w in &wheels {
            columns.push(format!("dlc_{w}"));
            columns.push(format!("contact_loss_probability_{w}"));
            columns.push(format!("road_stress_factor_{w}"));
        }
    }
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&names);
    for r in rows {
        let per_wheel = wheels.iter().flat_map(|w| {
            let l = r.wheels.as_ref().and_then(|l| l.get(w));
            [
                l.map(|l| l.dlc),
                l.map(|l| l.contact_loss_probability),
                l.and_then(|l| l.road_stress_factor),
            ]
        });
        csv.row(
            [
                Some(r.speed_kmh),
                r.vertical_acceleration_rms_m_s2,
                r.pitch_acceleration_rms_rad_s2,
                r.weighted_vertical_rms_m_s2,
                r.vibration_total_value_m_s2,
                r.dlc_front,
                r.dlc_rear,
                r.contact_loss_probability_front,
                r.contact_loss_probability_rear,
            ]
            .into_iter()
            .chain(rolls.then(|| r.roll_acceleration_rms_rad_s2.flatten()))
            .chain(per_wheel),
        );
    }
    Ok(csv.finish())
}

/// The time domain's series, one row per point of every listed speed's series:
/// `speed_kmh,station_m,time_s,seat_weighted_m_s2,pitch_weighted_rad_s2` (and
/// `roll_weighted_rad_s2` for a vehicle on axles), then `tyre_force_n_{wheel}` per wheel.
///
/// # Errors
/// An [`InvalidInput`] for field `table` naming the option to set when the report has no series
/// (computed only when asked).
pub fn time_domain(report: &Report) -> Result<String, InvalidInput> {
    let runs: Vec<(f64, &TimeSeries)> = report
        .responses
        .iter()
        .filter_map(|r| {
            let s = r.time_domain.as_ref()?.series.as_ref()?;
            Some((r.speed_kmh, s))
        })
        .collect();
    let Some((_, first)) = runs.first() else {
        return Err(Needs::TimeSeries.refusal("table", TableKind::TimeDomain.name()));
    };
    let rolls = first.roll_weighted_rad_s2.is_some();
    let mut columns: Vec<String> = [
        "speed_kmh",
        "station_m",
        "time_s",
        "seat_weighted_m_s2",
        "pitch_weighted_rad_s2",
    ]
    .map(String::from)
    .to_vec();
    if rolls {
        columns.push("roll_weighted_rad_s2".into());
    }
    columns.extend(
        first
            .tyre_force_n
            .keys()
            .map(|w| format!("tyre_force_n_{w}")),
    );
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&names);
    for (speed, s) in runs {
        for i in 0..s.station_m.len() {
            csv.row(
                [
                    Some(speed),
                    Some(s.station_m[i]),
                    Some(s.time_s[i]),
                    Some(s.seat_weighted_m_s2[i]),
                    Some(s.pitch_weighted_rad_s2[i]),
                ]
                .into_iter()
                .chain(s.roll_weighted_rad_s2.as_ref().map(|r| Some(r[i])))
                .chain(s.tyre_force_n.values().map(|f| Some(f[i]))),
            );
        }
    }
    Ok(csv.finish())
}

/// The table `kind` of `report`.
///
/// # Errors
/// An [`InvalidInput`] for field `table` naming the option to set when the table is of a field
/// the request did not ask for (see [`TableKind::needs`]).
pub fn table(kind: TableKind, report: &Report) -> Result<String, InvalidInput> {
    match kind {
        TableKind::Psd => Ok(psd(report)),
        TableKind::Bands => Ok(bands(report)),
        TableKind::IriSegments => Ok(iri_segments(report)),
        TableKind::ContinuousIri => continuous_iri(report),
        TableKind::LocalizedRoughness => Ok(localized_roughness(report)),
        TableKind::Responses => Ok(responses(report)),
        TableKind::SpeedSweep => speed_sweep(report),
        TableKind::TimeDomain => time_domain(report),
    }
}
