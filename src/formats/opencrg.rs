//! OpenCRG road surfaces (ASAM OpenCRG 1.x), text (`LRFI`, `LDFI`) and binary (`KRBI`, `KDBI`).
//!
//! A CRG file is a header of named blocks, each opened by a line starting with `$`, then a line
//! of `$$$$...` after which the data follow. As the format's own reader (`crgLoader.c` of
//! asam-ev/OpenCRG) reads them:
//!
//! * `$CT`: comment text, skipped up to the next line starting with `$`. Outside it, a line whose
//!   first non-blank character is `*` is a comment, and `!` starts a comment to the end of a line.
//! * `$ROAD_CRG`: `key = value` lines (keys in any case). ridespec uses
//!   `reference_line_start_u` (the station of the first row, m; default 0),
//!   `reference_line_end_u` (the last; with the start and increment it fixes the row count, which
//!   the data must match), `reference_line_increment` (the spacing along u, m) and
//!   `long_section_v_right`, `long_section_v_left`, `long_section_v_increment` (the lateral
//!   positions of sections numbered 1..n). The reference line's x, y, phi, geodetic position and
//!   offsets describe its course in the plane and do not change a longitudinal profile.
//! * `$KD_DEFINITION`: `#:` the data format (`L`ong rows each starting a new 80-byte record, or
//!   `K`ernel records filled continuously; `R`eal or `D`ouble; `F`ormatted text or `B`inary; IEEE
//!   big-endian when binary; text numbers 10 or 20 characters wide, a NaN written as a placeholder
//!   starting with `*`); `U:` the virtual u channel (not in the data); `D:` one data column each,
//!   in order: `long section N,m` (at v = right + (N - 1) increment), `long section at v = X,m`,
//!   or a reference line channel (`reference line x|y|u|phi|banking|slope`), which is not a track.
//! * `$ROAD_CRG_MODS`: modifiers; `scale_z_grid` (a factor on the elevations) is applied, others
//!   are reported in a warning, not applied. `$ROAD_CRG_OPTS` (evaluation options) is skipped;
//!   `$ROAD_CRG_FILE` (include files) cannot be followed in an upload and is refused.
//!
//! Each long section is a track; `crg_v_m` picks them by lateral position (see [`select`]).
//! Elevations are the grid's z along each section, in metres; a reference line slope or banking
//! channel (a grade or a cross fall added on top) is not applied, and a warning says so.

mod sections;
mod tracks;

use sections::{channel, lateral};

pub use tracks::select;

use super::{UploadError, MAX_COLUMNS};
use crate::spectral::{InvalidInput, Profile};

/// Most data channels (columns) a CRG header may define.
pub const MAX_CRG_CHANNELS: usize = 65_536;
/// Most header lines before the `$$$$` separator.
pub const MAX_CRG_HEADER_LINES: usize = 200_000;
/// Most lateral positions `crg_v_m` may ask for (tracks).
pub const MAX_CRG_POSITIONS: usize = MAX_COLUMNS;
/// Most bytes of a CRG upload (buffered whole: the request body limit bounds it first).
pub const MAX_CRG_BYTES: usize = 1 << 30;

/// How the data part is written (`#:` in `$KD_DEFINITION`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DataFormat {
    /// Each row starts a new 80-byte record (`L`), else records are filled continuously (`K`).
    pub long: bool,
    /// 8-byte (`D`) rather than 4-byte (`R`) numbers.
    pub double: bool,
    /// Text (`F`) rather than big-endian binary.
    pub text: bool,
}

/// What a data column holds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Channel {
    /// A long section by number (1-based).
    Numbered(usize),
    /// A long section at a lateral position (m).
    At(f64),
    /// A reference line channel; `name` for a warning when it would change elevations.
    Reference(&'static str),
}

/// The header of a CRG file, as far as ridespec reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub format: DataFormat,
    pub start_u_m: f64,
    pub end_u_m: Option<f64>,
    pub increment_m: f64,
    /// The long sections: (lateral position v in m, data column), sorted by v.
    pub sections: Vec<(f64, usize)>,
    /// Data columns per row.
    pub channels: usize,
    /// The `scale_z_grid` modifier (1 when absent).
    pub scale_z: f64,
    /// Byte offset of the data (after the `$$$$` line) and its line number.
    pub data_offset: usize,
    pub data_line: usize,
    pub warnings: Vec<String>,
}

/// A profile read from a CRG upload, and what the reading changed or left out.
#[derive(Debug, Clone, PartialEq)]
pub struct CrgProfile {
    pub profile: Profile,
    /// The lateral position of each track (m).
    pub v_m: Vec<f64>,
    pub warnings: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Block {
    None,
    Comment,
    Road,
    Definition,
    Mods,
    Skipped,
}

fn bad(line: usize, value: impl std::fmt::Display, message: impl Into<String>) -> UploadError {
    InvalidInput::new(format!("line {line}"), value, message).into()
}

/// The number at the start of `s` (after blanks), as C's `atof` reads it, if any.
fn leading_number(s: &str) -> Option<f64> {
    let s = s.trim_start();
    let end = s
        .char_indices()
        .find(|&(_, c)| !(c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E')))
        .map_or(s.len(), |(i, _)| i);
    (0..=end).rev().find_map(|e| s[..e].parse::<f64>().ok())
}

/// Read the header up to and including the `$$$$` line.
///
/// # Errors
/// A missing `$$$$` line, a `$KD_DEFINITION` without `#:` or without long sections, a value that
/// is not a number, an unknown `D:` channel, inconsistent section numbers: an [`UploadError`]
/// naming the line.
pub fn read_header(bytes: &[u8]) -> Result<Header, UploadError> {
    let mut block = Block::None;
    let (mut start_u, mut end_u, mut inc_u) = (None, None, None);
    let (mut v_right, mut v_left, mut v_inc) = (None, None, None);
    let mut format = None;
    let mut channels: Vec<Channel> = Vec::new();
    let mut scale_z = 1.0;
    let mut warnings = Vec::new();
    let mut offset = 0;
    let mut line = 0;
    loop {
        if offset >= bytes.len() {
            return Err(bad(
                line + 1,
                "end of upload",
                "no $$$$ line ends the CRG header",
            ));
        }
        line += 1;
        if line > MAX_CRG_HEADER_LINES {
            return Err(bad(
                line,
                "header",
                format!("a CRG header has at most {MAX_CRG_HEADER_LINES} lines"),
            ));
        }
        let end = memchr::memchr(b'\n', &bytes[offset..]).map_or(bytes.len(), |e| offset + e);
        let raw = &bytes[offset..end];
        offset = (end + 1).min(bytes.len());
        let text = String::from_utf8_lossy(raw.strip_suffix(b"\r").unwrap_or(raw));
        let trimmed = text.trim_start();
        if trimmed.starts_with('$') {
            let tag = trimmed.to_ascii_uppercase();
            if tag.starts_with("$$$$") {
                break;
            }
            block = if tag.starts_with("$ROAD_CRG_MODS") {
                Block::Mods
            } else if tag.starts_with("$ROAD_CRG_FILE") {
                return Err(bad(
                    line,
                    trimmed,
                    "include files ($ROAD_CRG_FILE) cannot be read from an upload",
                ));
            } else if tag.starts_with("$ROAD_CRG_") {
                Block::Skipped
            } else if tag.starts_with("$ROAD_CRG") {
                Block::Road
            } else if tag.starts_with("$CT") {
                Block::Comment
            } else if tag.starts_with("$KD_DEFINITION") {
                Block::Definition
            } else {
                Block::None
            };
            continue;
        }
        if block == Block::Comment || trimmed.starts_with('*') {
            continue;
        }
        let content = trimmed.split('!').next().unwrap_or("").trim_end();
        if content.is_empty() {
            continue;
        }
        match block {
            Block::Road | Block::Mods => {
                let Some((key, value)) = content.split_once('=') else {
                    continue;
                };
                let key = key.trim().to_ascii_lowercase();
                let number = || {
                    leading_number(value)
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            bad(line, value.trim(), format!("{key} must be a finite number"))
                        })
                };
                match (block, key.as_str()) {
                    (Block::Road, "reference_line_start_u") => start_u = Some(number()?),
                    (Block::Road, "reference_line_end_u") => end_u = Some(number()?),
                    (Block::Road, "reference_line_increment") => inc_u = Some(number()?),
                    (Block::Road, "long_section_v_right") => v_right = Some(number()?),
                    (Block::Road, "long_section_v_left") => v_left = Some(number()?),
                    (Block::Road, "long_section_v_increment") => v_inc = Some(number()?),
                    (Block::Mods, "scale_z_grid") => scale_z = number()?,
                    (Block::Mods, _) => warnings.push(format!(
                        "the CRG modifier {key} (line {line}) is not applied"
                    )),
                    _ => {}
                }
            }
            Block::Definition => {
                let upper = content.to_ascii_uppercase();
                if let Some(f) = upper.strip_prefix("#:") {
                    // The first four characters (not bytes: a corrupt header may hold any
                    // UTF-8, and a byte slice could cut a character).
                    let f: String = f.trim_start().chars().take(4).collect();
                    format = Some(DataFormat {
                        long: f.contains('L'),
                        double: f.contains('D'),
                        text: f.contains('F'),
                    });
                } else if let Some(def) = upper.strip_prefix("D:") {
                    if channels.len() == MAX_CRG_CHANNELS {
                        return Err(bad(
                            line,
                            content,
                            format!("a CRG file has at most {MAX_CRG_CHANNELS} data channels"),
                        ));
                    }
                    channels.push(channel(def, line, content)?);
                }
            }
            _ => {}
        }
    }
    let format = format.ok_or_else(|| {
        bad(
            line,
            "no #: line",
            "$KD_DEFINITION must give the data format (#:KRBI, #:LRFI, ...)",
        )
    })?;
    let increment_m = inc_u.unwrap_or(0.01);
    if increment_m.is_nan() || increment_m <= 0.0 {
        return Err(InvalidInput::new(
            "reference_line_increment",
            increment_m,
            "must be greater than zero",
        )
        .into());
    }
    let mut sections = Vec::new();
    let numbered = channels
        .iter()
        .filter(|c| matches!(c, Channel::Numbered(_)))
        .count();
    for (column, c) in channels.iter().enumerate() {
        match *c {
            Channel::Numbered(n) => {
                let expected = sections.len() + 1;
                if n != expected {
                    return Err(InvalidInput::new(
                        "$KD_DEFINITION",
                        format!("long section {n}"),
                        format!(
                            "long sections are numbered 1, 2, ... in order (expected {expected})"
                        ),
                    )
                    .into());
                }
                let (right, inc) = lateral(v_right, v_left, v_inc, numbered)?;
                sections.push((right + (n - 1) as f64 * inc, column));
            }
            Channel::At(v) => sections.push((v, column)),
            Channel::Reference(name) => {
                if matches!(name, "slope" | "banking") {
                    warnings.push(format!("the reference line {name} channel is not applied: elevations are the grid's along each section"));
                }
            }
        }
    }
    if sections.is_empty() {
        return Err(InvalidInput::new(
            "$KD_DEFINITION",
            "no long section",
            "a CRG file needs at least one D:long section channel",
        )
        .into());
    }
    if numbered > 0 && numbered != sections.len() {
        return Err(InvalidInput::new(
            "$KD_DEFINITION",
            "long sections by number and by position",
            "define the sections one way only",
        )
        .into());
    }
    sections.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(w) = sections.windows(2).find(|w| w[1].0 - w[0].0 <= 1e-6) {
        return Err(InvalidInput::new(
            "$KD_DEFINITION",
            format!("v = {} m twice", w[1].0),
            "long sections must be at least 1e-6 m apart",
        )
        .into());
    }
    Ok(Header {
        format,
        start_u_m: start_u.unwrap_or(0.0),
        end_u_m: end_u,
        increment_m,
        sections,
        channels: channels.len(),
        scale_z,
        data_offset: offset,
        data_line: line + 1,
        warnings,
    })
}

/// Read a whole CRG upload: the header, then the tracks at `crg_v_m` (see [`select`]).
///
/// # Errors
/// As [`read_header`] and [`select`]; more than `max_samples` rows is
/// [`UploadError::TooManySamples`], refused before the data are read.
pub fn read_crg(
    bytes: &[u8],
    crg_v_m: Option<&[f64]>,
    max_samples: usize,
) -> Result<CrgProfile, UploadError> {
    if bytes.len() > MAX_CRG_BYTES {
        return Err(InvalidInput::new(
            "profile",
            format!("{} bytes", bytes.len()),
            format!("a CRG upload has at most {MAX_CRG_BYTES} bytes"),
        )
        .into());
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let header = read_header(bytes)?;
    select(bytes, &header, crg_v_m, max_samples)
}

#[cfg(test)]
mod regression {
    /// Found by the property `uploads_cut_or_changed_anywhere_never_panic` in CI: a changed byte
    /// in the `#:LRFI` line made the format a non-ASCII character, and taking its first four
    /// bytes cut that character (a panic). Now a 422 or a reading, never a panic.
    #[test]
    fn a_non_ascii_data_format_is_not_cut_inside_a_character() {
        let text = "$CT\n$\n$ROAD_CRG\nreference_line_start_u = 0\nreference_line_end_u = 1\n\
                    reference_line_increment = 0.5\nlong_section_v_right = -0.5\n\
                    long_section_v_left = 0.5\nlong_section_v_increment = 1\n$\n\
                    $KD_Definition\n#:LR\u{fffd}I\nD:reference line u,m\nD:long section 1,m\n\
                    D:long section 2,m\n$\n$$$$\n";
        let mut reader = crate::formats::upload::UploadReader::new(1000);
        let _ = reader.feed(text.as_bytes()).map(|()| reader.finish());
    }
}
