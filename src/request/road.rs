//! The requests about the vehicle alone: its modes, and its response on a model road.

use super::json::{object_only, present};
use super::options::FrequencyInput;
use super::schema::{closed_object, iso_class_schema, positive, speeds_schema};
use super::sweep::{resolve_speeds, ComfortInput, SpeedRangeInput};
use super::vehicle::VehicleSpec;
use crate::spectral::comfort::Comfort;
use crate::spectral::response::{FrequencyGrid, Road, Speeds, MAX_GD_N0_M3, MAX_WAVINESS};
use crate::spectral::sweep::SpeedRange;
use crate::spectral::{InvalidInput, Model};
use serde::Deserialize;
use std::borrow::Cow;
use utoipa::openapi::schema::{OneOfBuilder, Schema};
use utoipa::openapi::RefOr;
use utoipa::{PartialSchema, ToSchema};

/// A model road for `POST /v1/vehicle/response`: an ISO 8608 class, or G_d(n0) and a waviness.
///
/// Its schema allows no `null`: an optional field is absent or a value.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct RoadSpec {
    /// A class A-H: its geometric-mean G_d(n0), w = 2.
    #[serde(default, deserialize_with = "present")]
    pub iso_class: Option<String>,
    /// G_d(n0) at n0 = 0.1 cycles/m (m^3).
    #[serde(default, deserialize_with = "present")]
    pub gd_n0_m3: Option<f64>,
    /// The waviness w (default 2).
    #[serde(default, deserialize_with = "present")]
    pub waviness: Option<f64>,
}

impl PartialSchema for RoadSpec {
    fn schema() -> RefOr<Schema> {
        OneOfBuilder::new()
            .item(
                closed_object()
                    .title(Some("ISO 8608 class"))
                    .property("iso_class", iso_class_schema())
                    .required("iso_class"),
            )
            .item(
                closed_object()
                    .title(Some("Model"))
                    .property(
                        "gd_n0_m3",
                        positive(MAX_GD_N0_M3)
                            .description(Some("G_d(n0) at n0 = 0.1 cycles/m (m^3).")),
                    )
                    .required("gd_n0_m3")
                    .property(
                        "waviness",
                        positive(MAX_WAVINESS)
                            .default(Some(2.0.into()))
                            .description(Some("The waviness w (default 2).")),
                    ),
            )
            .description(Some(
                "A model road: an ISO 8608 class, or G_d(n) = G_d(n0) (n/n0)^(-w).",
            ))
            .into()
    }
}

impl ToSchema for RoadSpec {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("RoadSpec")
    }
}

impl RoadSpec {
    /// The model road.
    ///
    /// # Errors
    /// Both or neither of `iso_class` and `gd_n0_m3`; `waviness` with a class; whatever
    /// [`Road::iso_class`] or [`Road::model`] refuses.
    pub fn resolve(&self) -> Result<Road<'static>, InvalidInput> {
        match (&self.iso_class, self.gd_n0_m3) {
            (Some(_), Some(_)) => Err(InvalidInput::new(
                "road",
                "iso_class and gd_n0_m3",
                "give one of them",
            )),
            (Some(class), None) => {
                if self.waviness.is_some() {
                    return Err(InvalidInput::new(
                        "road.waviness",
                        "given with iso_class",
                        "a class fixes w = 2",
                    ));
                }
                Road::iso_class(class)
            }
            (None, Some(g)) => Road::model(g, self.waviness.unwrap_or(2.0)),
            (None, None) => Err(InvalidInput::new(
                "road",
                "{}",
                "give iso_class or gd_n0_m3",
            )),
        }
    }
}

/// `POST /v1/vehicle/modes`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ModesRequest {
    pub vehicle: Option<VehicleSpec>,
}

/// `POST /v1/vehicle/response`.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ResponseRequest {
    pub vehicle: Option<VehicleSpec>,
    /// The listed speeds; required unless `speeds` gives a range.
    #[schema(schema_with = speeds_schema)]
    #[serde(default, deserialize_with = "present")]
    pub speeds_kmh: Option<Vec<f64>>,
    pub frequency: Option<FrequencyInput>,
    /// Without a road the response is the inertance alone.
    pub road: Option<RoadSpec>,
    /// The seat point of the comfort figures (default the CG).
    pub comfort: Option<ComfortInput>,
    /// A range of speeds for the compact `speed_sweep` table (a road required); not with
    /// `speeds_kmh`.
    pub speeds: Option<SpeedRangeInput>,
}

/// What `POST /v1/vehicle/response` computes, checked.
#[derive(Debug, Clone)]
pub struct ResponseInputs {
    pub vehicle: Model,
    /// The listed speeds; `None` with a range alone.
    pub speeds: Option<Speeds>,
    pub grid: FrequencyGrid,
    pub road: Road<'static>,
    pub comfort: Comfort,
    pub sweep: Option<SpeedRange>,
}

impl ResponseRequest {
    /// Every input checked once by the core.
    ///
    /// # Errors
    /// `speeds_kmh` with neither a list nor a range, `speeds` with both, `road` for a range
    /// without a road; whatever the vehicle, the speeds, the range, the grid, the road or the
    /// seat refuse.
    pub fn resolve(self) -> Result<ResponseInputs, InvalidInput> {
        let vehicle = VehicleSpec::resolve(self.vehicle.as_ref())?;
        let (speeds, sweep) =
            resolve_speeds(self.speeds_kmh.as_ref(), self.speeds.as_ref(), || {
                Err(InvalidInput::new(
                    "speeds_kmh",
                    "absent",
                    "give speeds_kmh, or a range of speeds in speeds",
                ))
            })?;
        let grid = match &self.frequency {
            None => FrequencyGrid::default(),
            Some(f) => f.resolve()?,
        };
        let road = match &self.road {
            None => Road::None,
            Some(r) => r.resolve()?,
        };
        if sweep.is_some() && self.road.is_none() {
            return Err(InvalidInput::new(
                "road",
                "absent",
                "a speed sweep needs a road: its figures are RMS values on that road",
            ));
        }
        Ok(ResponseInputs {
            vehicle,
            speeds,
            grid,
            road,
            comfort: ComfortInput::resolve(self.comfort.as_ref())?,
            sweep,
        })
    }
}

object_only!(RoadSpec);
object_only!(ModesRequest);
object_only!(ResponseRequest);
