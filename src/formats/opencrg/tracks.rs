//! The data part of a CRG file, read only for the long sections a request picks.

use super::{CrgProfile, Header, MAX_CRG_POSITIONS};
use crate::formats::{parse_number, UploadError};
use crate::spectral::{InvalidInput, Profile, Units};

/// Bytes in a record of a CRG data part.
const RECORD_BYTES: usize = 80;
/// Within this distance (m) a requested position is the section itself.
pub const V_TOLERANCE_M: f64 = 1e-6;

/// A track: section `lo`, or `(1 - t)` of section `lo` plus `t` of section `lo + 1`.
#[derive(Debug, Clone, Copy)]
struct Pick {
    v: f64,
    lo: usize,
    t: f64,
}

/// The tracks at the lateral positions `crg_v_m` (m), or, when `None`, the one long section
/// nearest v = 0.
///
/// A position within [`V_TOLERANCE_M`] of a section is that section; one between two sections
/// is their linear interpolation, row by row (`(1 - t) z_a + t z_b`); one outside the outermost
/// sections is refused. A track whose elevations are NaN only at its ends is trimmed to its
/// finite part (all tracks to the rows every one of them has), with a warning; a NaN between
/// finite elevations is refused, naming the position and the station.
///
/// # Errors
/// An empty, non-finite or out-of-range position; more than [`MAX_CRG_POSITIONS`]; data that do
/// not fill the rows the header declares, or more; a number that cannot be read; a NaN inside a
/// track: an [`UploadError`]. More rows than `max_samples` is [`UploadError::TooManySamples`].
pub fn select(
    bytes: &[u8],
    header: &Header,
    crg_v_m: Option<&[f64]>,
    max_samples: usize,
) -> Result<CrgProfile, UploadError> {
    let sections = &header.sections;
    let field = |i: usize| match crg_v_m {
        Some(_) => format!("crg_v_m[{i}]"),
        None => "crg_v_m".to_string(),
    };
    let picks: Vec<Pick> = match crg_v_m {
        None => {
            let (lo, _) = sections
                .iter()
                .enumerate()
                .min_by(|a, b| a.1 .0.abs().total_cmp(&b.1 .0.abs()))
                .expect("read_header makes at least one section");
            vec![Pick {
                v: sections[lo].0,
                lo,
                t: 0.0,
            }]
        }
        Some([]) => {
            return Err(
                InvalidInput::new("crg_v_m", "[]", "needs at least one lateral position").into(),
            )
        }
        Some(list) if list.len() > MAX_CRG_POSITIONS => {
            return Err(InvalidInput::new(
                "crg_v_m",
                format!("{} positions", list.len()),
                format!("at most {MAX_CRG_POSITIONS} lateral positions"),
            )
            .into())
        }
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(i, &v)| pick(sections, v).ok_or_else(|| out_of_range(&field(i), v, sections)))
            .collect::<Result<_, _>>()?,
    };
    let rows = declared_rows(header, max_samples)?;
    let mut wanted: Vec<usize> = picks
        .iter()
        .flat_map(|p| [p.lo, if p.t > 0.0 { p.lo + 1 } else { p.lo }])
        .collect();
    wanted.sort_unstable();
    wanted.dedup();
    let columns: Vec<usize> = wanted.iter().map(|&s| sections[s].1).collect();
    let data = &bytes[header.data_offset..];
    let read = if header.format.text {
        read_text(data, header, &columns, rows, max_samples)?
    } else {
        read_binary(data, header, &columns, rows.expect("binary needs end_u"))?
    };
    let column_of = |section: usize| &read[wanted.binary_search(&section).expect("wanted")];
    let n = read[0].len();
    let mut tracks = Vec::with_capacity(picks.len());
    let mut range = (0, n);
    let mut trimmed = false;
    for (i, p) in picks.iter().enumerate() {
        let a = column_of(p.lo);
        let z: Vec<f64> = if p.t > 0.0 {
            let b = column_of(p.lo + 1);
            a.iter()
                .zip(b)
                .map(|(za, zb)| header.scale_z * ((1.0 - p.t) * za + p.t * zb))
                .collect()
        } else {
            a.iter().map(|z| header.scale_z * z).collect()
        };
        let Some(first) = z.iter().position(|v| v.is_finite()) else {
            return Err(InvalidInput::new(
                field(i),
                format!("{} m", p.v),
                "the long section there holds no elevation (every value is NaN)",
            )
            .into());
        };
        let last = z.iter().rposition(|v| v.is_finite()).unwrap_or(first);
        if let Some(k) = z[first..=last].iter().position(|v| !v.is_finite()) {
            let row = first + k;
            return Err(InvalidInput::new(
                field(i),
                format!("{} m", p.v),
                format!(
                    "the long section there has no elevation (NaN) at u = {} m (data row {}), \
                     between finite ones",
                    header.start_u_m + row as f64 * header.increment_m,
                    row + 1
                ),
            )
            .into());
        }
        trimmed |= first > 0 || last + 1 < n;
        range = (range.0.max(first), range.1.min(last + 1));
        tracks.push(z);
    }
    if range.0 >= range.1 {
        return Err(InvalidInput::new(
            "crg_v_m",
            format!("{:?}", picks.iter().map(|p| p.v).collect::<Vec<_>>()),
            "the long sections picked share no station where all have elevations",
        )
        .into());
    }
    let mut warnings = header.warnings.clone();
    let start = header.start_u_m + range.0 as f64 * header.increment_m;
    if trimmed {
        for t in &mut tracks {
            t.truncate(range.1);
            t.drain(..range.0);
        }
        warnings.push(format!(
            "the CRG long sections picked have no elevation (NaN) at their ends: the profile is \
             trimmed to u = {start} to {} m ({} of {n} rows)",
            header.start_u_m + (range.1 - 1) as f64 * header.increment_m,
            range.1 - range.0
        ));
    }
    let profile = Profile::uniform(tracks, header.increment_m, start, Units::M)?;
    Ok(CrgProfile {
        profile,
        v_m: picks.iter().map(|p| p.v).collect(),
        warnings,
    })
}

fn pick(sections: &[(f64, usize)], v: f64) -> Option<Pick> {
    if !v.is_finite() {
        return None;
    }
    if let Some(lo) = sections
        .iter()
        .position(|s| (s.0 - v).abs() <= V_TOLERANCE_M)
    {
        return Some(Pick { v, lo, t: 0.0 });
    }
    let lo = sections.windows(2).position(|w| w[0].0 < v && v < w[1].0)?;
    let t = (v - sections[lo].0) / (sections[lo + 1].0 - sections[lo].0);
    Some(Pick { v, lo, t })
}

fn out_of_range(field: &str, v: f64, sections: &[(f64, usize)]) -> UploadError {
    InvalidInput::new(
        field,
        v,
        format!(
            "must be a lateral position within the long sections, {} to {} m",
            sections[0].0,
            sections[sections.len() - 1].0
        ),
    )
    .into()
}

/// Rows the header declares (from start, end and increment), held to `max_samples`.
fn declared_rows(header: &Header, max_samples: usize) -> Result<Option<usize>, UploadError> {
    let Some(end) = header.end_u_m else {
        if header.format.text {
            return Ok(None);
        }
        return Err(InvalidInput::new(
            "$ROAD_CRG.reference_line_end_u",
            "missing",
            "a binary CRG file needs it to count its rows",
        )
        .into());
    };
    let steps = ((end - header.start_u_m) / header.increment_m + 0.5).floor();
    if steps.is_nan() || steps < 0.0 {
        return Err(InvalidInput::new(
            "$ROAD_CRG.reference_line_end_u",
            end,
            format!(
                "must not be before reference_line_start_u ({} m)",
                header.start_u_m
            ),
        )
        .into());
    }
    if steps + 1.0 > max_samples as f64 {
        return Err(UploadError::TooManySamples { limit: max_samples });
    }
    Ok(Some(steps as usize + 1))
}

fn read_binary(
    data: &[u8],
    header: &Header,
    columns: &[usize],
    rows: usize,
) -> Result<Vec<Vec<f64>>, UploadError> {
    let width = if header.format.double { 8 } else { 4 };
    let mut record = header.channels * width;
    if header.format.long {
        record = record.div_ceil(RECORD_BYTES) * RECORD_BYTES;
    }
    let need = rows as u128 * record as u128;
    let have = data.len() as u128;
    if have < need || have - need >= RECORD_BYTES as u128 {
        return Err(InvalidInput::new(
            format!("line {} (binary data)", header.data_line),
            format!("{} bytes", data.len()),
            format!(
                "the header's {rows} rows of {} channels take {need} bytes (and less than {RECORD_BYTES} of padding)",
                header.channels
            ),
        )
        .into());
    }
    let mut out: Vec<Vec<f64>> = columns.iter().map(|_| Vec::with_capacity(rows)).collect();
    for (col, c) in out.iter_mut().zip(columns) {
        let mut at = c * width;
        for _ in 0..rows {
            let v = if header.format.double {
                f64::from_be_bytes(data[at..at + 8].try_into().expect("8 bytes"))
            } else {
                f64::from(f32::from_be_bytes(
                    data[at..at + 4].try_into().expect("4 bytes"),
                ))
            };
            col.push(v);
            at += record;
        }
    }
    Ok(out)
}

fn read_text(
    data: &[u8],
    header: &Header,
    columns: &[usize],
    rows: Option<usize>,
    max_samples: usize,
) -> Result<Vec<Vec<f64>>, UploadError> {
    let width = if header.format.double { 20 } else { 10 };
    let channels = header.channels;
    // Which data column goes to which output, if any.
    let mut slot = vec![usize::MAX; channels];
    for (i, &c) in columns.iter().enumerate() {
        slot[c] = i;
    }
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let limit = rows.unwrap_or(max_samples);
    let mut col = 0;
    let mut count = 0;
    let mut line = header.data_line - 1;
    for raw in data.split(|&b| b == b'\n') {
        line += 1;
        let text = raw.strip_suffix(b"\r").unwrap_or(raw);
        let len = text.iter().rposition(|&b| b != b' ').map_or(0, |p| p + 1);
        for (k, cell) in text[..len].chunks(width).enumerate() {
            let at = || format!("line {line}, column {}", k + 1);
            if col == 0 && count == limit {
                return Err(match rows {
                    Some(r) => InvalidInput::new(
                        format!("line {line}"),
                        "one row more",
                        format!("the header's u range holds {r} rows"),
                    )
                    .into(),
                    None => UploadError::TooManySamples { limit: max_samples },
                });
            }
            let cell = cell.trim_ascii();
            let v = if cell.first() == Some(&b'*') {
                f64::NAN
            } else {
                match parse_number::<b'.'>(cell) {
                    Some((v, n)) if n == cell.len() && !cell.is_empty() => v,
                    _ => {
                        return Err(InvalidInput::new(
                            at(),
                            String::from_utf8_lossy(cell),
                            format!("is not a number (fields are {width} characters wide)"),
                        )
                        .into())
                    }
                }
            };
            if slot[col] != usize::MAX {
                out[slot[col]].push(v);
            }
            col += 1;
            if col == channels {
                col = 0;
                count += 1;
                if header.format.long && (k + 1) * width < len {
                    return Err(InvalidInput::new(
                        at(),
                        String::from_utf8_lossy(&text[(k + 1) * width..len]),
                        format!(
                            "a row of {channels} values ends here; the next starts on a new line"
                        ),
                    )
                    .into());
                }
            }
        }
    }
    if col != 0 {
        return Err(InvalidInput::new(
            format!("line {line}"),
            format!("{col} of {channels} values"),
            "the last row is short",
        )
        .into());
    }
    if let Some(r) = rows {
        if count != r {
            return Err(InvalidInput::new(
                format!("line {line}"),
                format!("{count} rows"),
                format!("the header's u range holds {r} rows"),
            )
            .into());
        }
    }
    if out.first().is_none_or(|c| c.is_empty()) && count == 0 {
        return Err(
            InvalidInput::new("profile", "no data rows", "the CRG file holds no data").into(),
        );
    }
    Ok(out)
}
