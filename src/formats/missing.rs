//! `missing=interpolate`: short gaps of a track filled linearly between their measured
//! neighbours.

use crate::spectral::InvalidInput;

/// Longest gap filled (m): the distance between the two measured samples around the missing ones
/// (at 0.25 m spacing, up to three missing samples in a row).
pub const MAX_GAP_M: f64 = 1.0;
/// Relative slack on [`MAX_GAP_M`] for stations written in decimals (`478.1 - 477.1` is not
/// exactly 1 in binary).
pub const GAP_TOLERANCE: f64 = 1e-9;

/// Where the samples are.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Stations<'a> {
    Given(&'a [f64]),
    Uniform { start: f64, dx: f64 },
}

impl Stations<'_> {
    fn at(&self, i: usize) -> f64 {
        match *self {
            Stations::Given(x) => x[i],
            Stations::Uniform { start, dx } => start + i as f64 * dx,
        }
    }
}

/// What was filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Filled {
    pub cells: usize,
    pub gaps: usize,
}

/// Fill every NaN of `tracks` (table columns `track_columns`, rows with a missing cell listed in
/// `missing` as (row, line)); stations in metres.
pub(crate) fn fill(
    stations: Stations<'_>,
    tracks: &mut [Vec<f64>],
    track_columns: &[usize],
    station_column: Option<usize>,
    missing: &[(usize, usize)],
) -> Result<Filled, InvalidInput> {
    let line_of = |row: usize| {
        missing
            .binary_search_by_key(&row, |m| m.0)
            .map_or(0, |i| missing[i].1)
    };
    if let (Stations::Given(x), Some(c)) = (stations, station_column) {
        if let Some(&(_, line)) = missing.iter().find(|m| x[m.0].is_nan()) {
            return Err(InvalidInput::new(
                format!("line {line}, column {}", c + 1),
                "missing",
                "is a station: a missing station cannot be interpolated",
            ));
        }
    }
    let mut filled = Filled { cells: 0, gaps: 0 };
    for (z, &column) in tracks.iter_mut().zip(track_columns) {
        let n = z.len();
        let mut i = 0;
        while i < n {
            if !z[i].is_nan() {
                i += 1;
                continue;
            }
            let a = i;
            while i < n && z[i].is_nan() {
                i += 1;
            }
            let field = format!("line {}, column {}", line_of(a), column + 1);
            if a == 0 || i == n {
                return Err(InvalidInput::new(
                    field,
                    "missing",
                    "is at the start or the end of the profile: missing=interpolate fills only \
                     gaps between two measured values",
                ));
            }
            let (x0, x1) = (stations.at(a - 1), stations.at(i));
            let gap = x1 - x0;
            if gap.is_nan() || gap <= 0.0 {
                return Err(InvalidInput::new(
                    field,
                    format!("stations {x0} to {x1}"),
                    "stations must increase across a gap to interpolate it",
                ));
            }
            if gap > MAX_GAP_M * (1.0 + GAP_TOLERANCE) {
                return Err(InvalidInput::new(
                    field,
                    format!(
                        "a gap of {gap} m (lines {} to {})",
                        line_of(a),
                        line_of(i - 1)
                    ),
                    format!("is longer than the {MAX_GAP_M} m missing=interpolate fills"),
                ));
            }
            let (z0, z1) = (z[a - 1], z[i]);
            let slope = (z1 - z0) / (x1 - x0);
            for (k, v) in z.iter_mut().enumerate().take(i).skip(a) {
                *v = slope * (stations.at(k) - x0) + z0;
            }
            filled.cells += i - a;
            filled.gaps += 1;
        }
    }
    Ok(filled)
}
