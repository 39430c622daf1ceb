//! The API's requests, apart from any transport, and the one conversion from every input form —
//! a JSON body, an upload (delimited text, ERD or OpenCRG) with its query string, a multipart
//! upload, the CLI's file and flags —
//! into the core's checked inputs. The HTTP handlers and the CLI call [`AnalysisInputs`] and
//! nothing else, so the same request gives the same report, or the same refusal, whoever asks.
//!
//! * [`json`] — JSON bodies read as the contract says: paths in errors, objects only where an
//!   object is declared, `null` only where a schema allows it.
//! * [`vehicle`] — a preset, the half-car's parameters or a vehicle on axles, resolved into the
//!   core's [`Model`].
//! * [`profile`] — a profile in JSON, into the core's [`Profile`].
//! * [`options`] — speeds, segments, the frequency grid; the rule for an option given twice.
//! * [`iri`] — the IRI's segments, continuous series and localized roughness.
//! * [`sweep`] — the comfort seat and the range of speeds of a speed sweep.
//! * [`query`] — an upload's query string (and the CLI's flags).
//! * [`road`] — the vehicle-alone requests and their model roads.
//! * [`schema`] — the schemas a derive cannot write.
//! * [`vibration`] — an acceleration record (`/v1/vibration`), JSON or text, into the core's record.
//!
//! Every bound is checked once, where the core type is made ([`Profile`], [`Model`],
//! [`Speeds`](crate::spectral::Speeds), [`FrequencyGrid`](crate::spectral::FrequencyGrid),
//! [`Road`](crate::spectral::response::Road)); this layer only maps shapes and names. The bounds
//! are far beyond any real road or vehicle and keep every intermediate and every number of a
//! response finite (a spacing of 1e-320 m makes the Nyquist frequency infinite, a body mass of
//! 1e-300 kg overflows the state matrix); the OpenAPI document states each of them.

pub mod iri;
pub mod json;
pub mod options;
pub mod profile;
pub mod query;
pub mod road;
pub mod schema;
pub mod sweep;
pub mod vehicle;
pub mod vibration;

pub use iri::{ConditionInput, ContinuousInput, IriInput, RoughnessInput};
pub use json::parse_json;
pub use options::{AnalysisRequest, AnalysisSettings, FrequencyInput, SegmentInput, GIVEN_TWICE};
pub use profile::ProfileInput;
pub use query::{split_query, QueryOptions, UploadQuery};
pub use road::{ModesRequest, ResponseInputs, ResponseRequest, RoadSpec};
pub use sweep::{ComfortInput, SpeedRangeInput, TimeDomainInput};
pub use vehicle::{AxleParameters, VehicleParameters, VehicleSpec};

use crate::formats::upload::{ReadError, UploadReader};
use crate::formats::{table_to_upload, Table, UploadError};
use crate::spectral::report::ProfileColumns;
use crate::spectral::route::Route;
use crate::spectral::{
    analyze, AnalysisOptions, InvalidInput, Model, Profile, ProfileError, Report, TooManySamples,
};

/// Why a request could not become the core's inputs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// A value, or a shape, the contract does not allow (422).
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    /// Text that is not JSON (400).
    #[error("malformed JSON: {0}")]
    MalformedJson(String),
    /// More samples per track than the caller's limit (413).
    #[error("more than {limit} samples")]
    TooManySamples { limit: usize },
    /// A resampling of irregular stations to more samples than the limit (413, naming the spacing).
    #[error(transparent)]
    TooManyResampled(TooManySamples),
}

impl From<ProfileError> for RequestError {
    fn from(e: ProfileError) -> Self {
        match e {
            ProfileError::Invalid(i) => RequestError::Invalid(i),
            ProfileError::TooManySamples(t) => RequestError::TooManyResampled(t),
        }
    }
}

impl From<UploadError> for RequestError {
    fn from(e: UploadError) -> Self {
        match e {
            UploadError::Invalid(i) => RequestError::Invalid(i),
            UploadError::TooManySamples { limit } => RequestError::TooManySamples { limit },
        }
    }
}

impl From<ReadError> for RequestError {
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Upload(e) => e.into(),
            ReadError::Profile(e) => e.into(),
        }
    }
}

/// What an analysis computes on, every part checked: the only input of [`AnalysisInputs::analyze`].
#[derive(Debug, Clone)]
pub struct AnalysisInputs {
    pub profile: Profile,
    pub vehicle: Model,
    pub options: AnalysisOptions,
    /// The columns of a table upload used as stations and tracks, for the report's
    /// `profile.columns` (`None` for a JSON profile).
    pub columns: Option<ProfileColumns>,
    /// What reading the upload warns of (missing values filled), put first in the report's
    /// `warnings`.
    pub warnings: Vec<String>,
    /// Where the profile lies, when a text upload has latitude and longitude columns (for the
    /// GeoJSON answer).
    pub route: Option<Route>,
}

impl AnalysisInputs {
    /// A JSON analysis request (an HTTP body, or the CLI's file), with the query string (or the
    /// CLI's flags) beside it: options combined by [`AnalysisSettings::combine`]; the query's
    /// upload-reading parameters (`spacing_m`, `units`, `start_m`, `distance_units`, `crg_v_m`)
    /// are refused, as a JSON profile carries its own.
    ///
    /// # Errors
    /// Malformed JSON; any field the contract refuses; more than `max_samples` samples per track,
    /// as sent or as resampled.
    pub fn from_json(
        bytes: &[u8],
        query: &QueryOptions,
        max_samples: usize,
    ) -> Result<Self, RequestError> {
        if let Some(name) = query.reads_table {
            return Err(InvalidInput::new(
                name,
                "given with a JSON body",
                "reads a text upload; a JSON profile carries its own (give it in `profile`)",
            )
            .into());
        }
        let request: AnalysisRequest = parse_json(bytes)?;
        if request.profile.samples() > max_samples {
            return Err(RequestError::TooManySamples { limit: max_samples });
        }
        let (profile, body) = request.split();
        let settings = query.imply(AnalysisSettings::combine(body, query.settings.clone())?);
        Self::new(profile.into_profile(max_samples)?, &settings, max_samples)
    }

    /// A table read from an upload, with the options of a multipart `options` part (if any) and
    /// the query string (or the CLI's flags), combined by [`AnalysisSettings::combine`]; the
    /// columns and the missing values as `query.read` says (the table itself read by a
    /// [`TextReader::with_options`](crate::formats::TextReader::with_options) of the same
    /// options).
    ///
    /// # Errors
    /// Any option the contract refuses, or an option given twice; whatever
    /// [`table_to_upload`] refuses; more than `max_samples` samples per track.
    pub fn from_table(
        table: Table,
        body: Option<AnalysisSettings>,
        query: &QueryOptions,
        max_samples: usize,
    ) -> Result<Self, RequestError> {
        let upload = table_to_upload(table, &query.table, &query.read, max_samples)?;
        let (profile, columns) = (upload.profile, Some(upload.columns));
        let mut inputs = Self::read(profile, columns, upload.warnings, body, query, max_samples)?;
        inputs.route = upload.route;
        Ok(inputs)
    }

    /// An upload (delimited text, ERD or OpenCRG, its format detected from the content) fed to
    /// `reader`, which was made with the query's upload options ([`QueryOptions::upload_options`]:
    /// `spacing_m`, `units`, `start_m`, `distance_units`, `crg_v_m`, and how to read and choose
    /// the columns of delimited text), with the options of a multipart `options` part (if any) and
    /// the query string (or the CLI's flags), combined by [`AnalysisSettings::combine`]. The
    /// reader's warnings lead the report's.
    ///
    /// This is where the CPU of a whole upload is spent (an OpenCRG file is buffered by `feed` and
    /// parsed here; a table is resampled here): call it where that may block.
    ///
    /// # Errors
    /// Any option the contract refuses, or an option given twice; whatever
    /// [`UploadReader::finish`] refuses (naming the line, the column or the lateral position); more
    /// than `max_samples` samples per track.
    pub fn from_upload(
        reader: UploadReader,
        body: Option<AnalysisSettings>,
        query: &QueryOptions,
        max_samples: usize,
    ) -> Result<Self, RequestError> {
        let upload = reader.finish()?;
        let (profile, columns) = (upload.profile, upload.columns);
        let mut inputs = Self::read(profile, columns, upload.warnings, body, query, max_samples)?;
        inputs.route = upload.route;
        Ok(inputs)
    }

    /// A profile read from an upload, with the columns and warnings of its reading, and the
    /// options of the body (if any) and the query combined.
    fn read(
        profile: Profile,
        columns: Option<ProfileColumns>,
        warnings: Vec<String>,
        body: Option<AnalysisSettings>,
        query: &QueryOptions,
        max_samples: usize,
    ) -> Result<Self, RequestError> {
        let settings = AnalysisSettings::combine(body.unwrap_or_default(), query.settings.clone())?;
        let settings = query.imply(settings);
        let mut inputs = Self::new(profile, &settings, max_samples)?;
        inputs.columns = columns;
        inputs.warnings = warnings;
        Ok(inputs)
    }

    /// The limit holds for the profile analysed, resampled or not, not only for the rows read (a
    /// resampling is held to it before it allocates, in [`Profile::from_stations`]).
    fn new(
        profile: Profile,
        settings: &AnalysisSettings,
        max_samples: usize,
    ) -> Result<Self, RequestError> {
        if profile.samples() > max_samples {
            return Err(RequestError::TooManySamples { limit: max_samples });
        }
        let (vehicle, options) = settings.resolve()?;
        Ok(Self {
            profile,
            vehicle,
            options,
            columns: None,
            warnings: Vec::new(),
            route: None,
        })
    }

    /// Samples analysed, all tracks together.
    pub fn samples(&self) -> usize {
        self.profile.samples() * self.profile.tracks().len()
    }

    /// The report, with the columns used and the reading's warnings (before the analysis's own).
    ///
    /// # Errors
    /// What depends on the profile: see [`analyze`].
    pub fn analyze(&self) -> Result<Report, InvalidInput> {
        let mut report = analyze(&self.profile, &self.vehicle, &self.options)?;
        report.profile.columns.clone_from(&self.columns);
        if !self.warnings.is_empty() {
            report.warnings.splice(0..0, self.warnings.iter().cloned());
        }
        Ok(report)
    }
}

#[cfg(test)]
mod tests;
