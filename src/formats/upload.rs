//! One reader for any profile upload, its format detected from the content.
//!
//! The first bytes decide, whatever the content type or file name: `ERDFILEV2` (after an
//! optional UTF-8 byte order mark and blanks) is an ERD file ([`super::erd`]); a first line
//! opening `$CT` or `$ROAD_CRG` is an OpenCRG file ([`super::opencrg`]); anything else is
//! delimited text ([`super::TextReader`]). Text and ERD are parsed as the chunks arrive; a CRG
//! file (binary, and read by lateral position) is buffered whole, up to
//! [`MAX_CRG_BYTES`](super::opencrg::MAX_CRG_BYTES) (the request body limit bounds it first).

use super::erd::{ErdReader, ERD_MAGIC};
use super::opencrg::{self, MAX_CRG_BYTES};
use super::{table_to_upload, ReadOptions, TableOptions, TextReader, UploadError, BOM};
use crate::spectral::report::ProfileColumns;
use crate::spectral::route::Route;
use crate::spectral::{InvalidInput, Profile, ProfileError};

/// Bytes held back to decide the format (a CRG or ERD first line starts within them).
pub const DETECT_BYTES: usize = 16;
/// Most leading blank bytes looked through to find the first line.
pub const MAX_LEADING_BLANKS: usize = 4096;

/// Everything an upload needs to become a profile.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UploadOptions {
    /// How to read delimited text (spacing, units, start, distance units); ERD uses the units and
    /// distance units where its header gives none, and the start.
    pub table: TableOptions,
    /// Lateral positions (m) of the CRG long sections to read as tracks; default the section
    /// nearest v = 0.
    pub crg_v_m: Option<Vec<f64>>,
    /// How to read delimited text and which of its columns to use; refused for ERD and OpenCRG
    /// files, which name their own channels.
    pub read: ReadOptions,
}

/// The format detected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Text,
    Erd,
    OpenCrg,
}

/// A profile read from an upload, and what the reading changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Upload {
    pub profile: Profile,
    pub format: Format,
    /// The columns of delimited text used as stations and tracks (`None` for ERD and OpenCRG).
    pub columns: Option<ProfileColumns>,
    /// For the response's `warnings` (e.g. a CRG section trimmed at its NaN ends, missing values
    /// filled).
    pub warnings: Vec<String>,
    /// Where the profile lies, when delimited text has latitude and longitude columns.
    pub route: Option<Route>,
}

/// Why an upload did not become a profile.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReadError {
    #[error(transparent)]
    Upload(#[from] UploadError),
    #[error(transparent)]
    Profile(#[from] ProfileError),
}

#[derive(Debug)]
enum State {
    Detecting(Vec<u8>),
    Text(TextReader),
    Erd(ErdReader),
    Crg(Vec<u8>),
}

/// An incremental reader of any upload: `feed` chunks as they arrive, then `finish`.
#[derive(Debug)]
pub struct UploadReader {
    max_samples: usize,
    options: UploadOptions,
    /// The upload's length in bytes, when known ([`size_hint`](Self::size_hint)).
    size_hint: Option<usize>,
    state: State,
}

impl UploadReader {
    /// A reader with the default [`UploadOptions`]: see [`with_options`](Self::with_options).
    pub fn new(max_samples: usize) -> Self {
        Self {
            max_samples,
            options: UploadOptions::default(),
            size_hint: None,
            state: State::Detecting(Vec::new()),
        }
    }

    /// A reader that refuses more than `max_samples` samples per track (rows of text or CRG, an
    /// ERD's declared count) before holding them, and reads the upload as `options` say (for
    /// delimited text, `decimal`, `delimiter` and `missing` as it streams, the columns at
    /// [`finish`](Self::finish)).
    ///
    /// # Errors
    /// Read options that contradict each other ([`ReadOptions::check`]), checked before a byte
    /// is read whatever the format turns out to be.
    pub fn with_options(max_samples: usize, options: UploadOptions) -> Result<Self, UploadError> {
        options.read.check()?;
        Ok(Self {
            max_samples,
            options,
            size_hint: None,
            state: State::Detecting(Vec::new()),
        })
    }

    /// The format, once the first bytes have decided it.
    pub fn format(&self) -> Option<Format> {
        match self.state {
            State::Detecting(_) => None,
            State::Text(_) => Some(Format::Text),
            State::Erd(_) => Some(Format::Erd),
            State::Crg(_) => Some(Format::OpenCrg),
        }
    }

    /// The upload's whole length in bytes, when known before it arrives (a request's
    /// `Content-Length`, a file's size): delimited text then sizes its columns once
    /// ([`TextReader::size_hint`]). Only a hint: it never changes what is read.
    pub fn size_hint(&mut self, bytes: usize) {
        self.size_hint = Some(bytes);
        if let State::Text(r) = &mut self.state {
            r.size_hint(bytes);
        }
    }

    /// Read one chunk.
    ///
    /// # Errors
    /// What the format's reader refuses as it reads (see [`TextReader::feed`],
    /// [`ErdReader::feed`]); a CRG upload over [`MAX_CRG_BYTES`].
    pub fn feed(&mut self, chunk: &[u8]) -> Result<(), UploadError> {
        match &mut self.state {
            // A first chunk that tells the format is read as it is, not copied first; one that
            // does not is held (and not looked at again until more comes).
            State::Detecting(held) if held.is_empty() => match detect(chunk, false) {
                Some(format) => self.start(format, chunk),
                None => {
                    held.extend_from_slice(chunk);
                    Ok(())
                }
            },
            State::Detecting(held) => {
                held.extend_from_slice(chunk);
                if let Some(format) = detect(held, false) {
                    let held = std::mem::take(held);
                    self.start(format, &held)?;
                }
                Ok(())
            }
            State::Text(r) => r.feed(chunk),
            State::Erd(r) => r.feed(chunk),
            State::Crg(buf) => push_crg(buf, chunk),
        }
    }

    fn start(&mut self, format: Format, held: &[u8]) -> Result<(), UploadError> {
        self.state = match format {
            Format::Text => {
                let mut r = TextReader::with_options(self.max_samples, &self.options.read)?;
                if let Some(bytes) = self.size_hint {
                    r.size_hint(bytes);
                }
                State::Text(r)
            }
            Format::Erd => State::Erd(ErdReader::new(self.max_samples)),
            Format::OpenCrg => State::Crg(Vec::new()),
        };
        self.feed(held)
    }

    /// The profile.
    ///
    /// # Errors
    /// What the format's reader refuses (an [`UploadError`] naming the line, the column or the
    /// lateral position), or what the core refuses of the profile ([`ProfileError`]).
    pub fn finish(mut self) -> Result<Upload, ReadError> {
        if let State::Detecting(held) = &mut self.state {
            let held = std::mem::take(held);
            let format = detect(&held, true).unwrap_or(Format::Text);
            self.start(format, &held)?;
        }
        let options = &self.options;
        if !matches!(self.state, State::Text(_)) {
            refuse_text_options(&options.read, self.format())?;
        }
        match self.state {
            State::Detecting(_) => unreachable!("started above"),
            State::Text(r) => {
                let table =
                    table_to_upload(r.finish()?, &options.table, &options.read, self.max_samples)?;
                Ok(Upload {
                    profile: table.profile,
                    format: Format::Text,
                    columns: Some(table.columns),
                    warnings: table.warnings,
                    route: table.route,
                })
            }
            State::Erd(r) => Ok(Upload {
                profile: r.finish(&options.table)?,
                format: Format::Erd,
                columns: None,
                warnings: Vec::new(),
                route: None,
            }),
            State::Crg(buf) => {
                let crg = opencrg::read_crg(&buf, options.crg_v_m.as_deref(), self.max_samples)?;
                Ok(Upload {
                    profile: crg.profile,
                    format: Format::OpenCrg,
                    columns: None,
                    warnings: crg.warnings,
                    route: None,
                })
            }
        }
    }
}

/// The options of delimited text are refused for an ERD or OpenCRG file rather than ignored: its
/// channels are its own (`crg_v_m` picks CRG sections).
fn refuse_text_options(read: &ReadOptions, format: Option<Format>) -> Result<(), UploadError> {
    let given = [
        ("station", read.station.is_some()),
        ("tracks", read.tracks.is_some()),
        ("lat", read.lat.is_some()),
        ("lon", read.lon.is_some()),
        ("decimal", read.decimal != super::Decimal::Auto),
        ("delimiter", read.delimiter.is_some()),
        ("missing", read.missing != super::Missing::Error),
    ];
    let Some((name, _)) = given.iter().find(|(_, g)| *g) else {
        return Ok(());
    };
    let format = match format {
        Some(Format::Erd) => "an ERD file",
        _ => "an OpenCRG file",
    };
    Err(InvalidInput::new(
        *name,
        "given",
        format!("reads delimited text; this upload is {format}, whose channels are its own"),
    )
    .into())
}

fn push_crg(buf: &mut Vec<u8>, chunk: &[u8]) -> Result<(), UploadError> {
    if buf.len() + chunk.len() > MAX_CRG_BYTES {
        return Err(InvalidInput::new(
            "profile",
            format!("over {MAX_CRG_BYTES} bytes"),
            format!("a CRG upload has at most {MAX_CRG_BYTES} bytes"),
        )
        .into());
    }
    buf.extend_from_slice(chunk);
    Ok(())
}

/// The format of an upload starting with `held`, or `None` while more bytes could change it
/// (`at_end`: there are no more).
pub fn detect(held: &[u8], at_end: bool) -> Option<Format> {
    if !at_end && held.len() < BOM.len() && BOM.starts_with(held) {
        return None;
    }
    let s = held.strip_prefix(BOM).unwrap_or(held);
    let blanks = s.iter().take_while(|b| b.is_ascii_whitespace()).count();
    let s = &s[blanks..];
    if s.is_empty() {
        return (at_end || blanks > MAX_LEADING_BLANKS).then_some(Format::Text);
    }
    let upper = s[..s.len().min(DETECT_BYTES)].to_ascii_uppercase();
    let prefixes: [(&[u8], Format); 3] = [
        (ERD_MAGIC, Format::Erd),
        (b"$CT", Format::OpenCrg),
        (b"$ROAD_CRG", Format::OpenCrg),
    ];
    for (p, f) in prefixes {
        if upper.starts_with(p) {
            return Some(f);
        }
    }
    let undecided = prefixes
        .iter()
        .any(|(p, _)| upper.len() < p.len() && p.starts_with(&upper));
    if undecided && !at_end && !upper.contains(&b'\n') {
        return None;
    }
    Some(Format::Text)
}

/// Read a whole upload held in memory.
///
/// # Errors
/// As [`UploadReader::with_options`], [`UploadReader::feed`] and [`UploadReader::finish`].
pub fn read_upload(
    bytes: &[u8],
    options: &UploadOptions,
    max_samples: usize,
) -> Result<Upload, ReadError> {
    let mut reader = UploadReader::with_options(max_samples, options.clone())?;
    reader.feed(bytes)?;
    reader.finish()
}
