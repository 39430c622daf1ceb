//! A vehicle in a request: a preset by name, or every parameter; resolved once into the core's
//! checked [`HalfCar`].

use super::json::object_only;
use super::schema::{closed_object, preset_name_schema};
use crate::spectral::halfcar::{self, Axle, HalfCar, Vehicle};
use crate::spectral::InvalidInput;
use serde::{Deserialize, Deserializer};
use std::borrow::Cow;
use utoipa::openapi::schema::{OneOfBuilder, Schema};
use utoipa::openapi::{Ref, RefOr};
use utoipa::{PartialSchema, ToSchema};

/// A vehicle: a preset by name, or every parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleSpec {
    Preset {
        /// A name from `GET /v1/vehicle/presets`, e.g. `barbosa-2011`.
        preset: String,
    },
    Parameters(VehicleParameters),
}

impl<'de> Deserialize<'de> for VehicleSpec {
    /// An object with `preset` is a preset; any other is the parameters, whose errors keep their
    /// path (`front.unsprung_mass_kg`) rather than an untagged enum's "no variant matched".
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        if let Some(preset) = value.as_object().and_then(|o| o.get("preset")) {
            let Some(name) = preset.as_str() else {
                return Err(D::Error::custom("preset: must be a string"));
            };
            if value.as_object().is_some_and(|o| o.len() > 1) {
                return Err(D::Error::custom("a preset takes no other fields"));
            }
            return Ok(VehicleSpec::Preset {
                preset: name.to_string(),
            });
        }
        serde_path_to_error::deserialize(value)
            .map(VehicleSpec::Parameters)
            .map_err(|e| match e.path().to_string().as_str() {
                "." => D::Error::custom(e.inner()),
                path => D::Error::custom(format!("{path}: {}", e.inner())),
            })
    }
}

impl PartialSchema for VehicleSpec {
    fn schema() -> RefOr<Schema> {
        OneOfBuilder::new()
            .item(
                closed_object()
                    // Not "Preset": generators name a model after its title, and `Preset` is
                    // already the component of `GET /v1/vehicle/presets`.
                    .title(Some("Preset by name"))
                    .property("preset", preset_name_schema())
                    .required("preset"),
            )
            .item(Ref::from_schema_name(VehicleParameters::name()))
            .description(Some(
                "A vehicle: a preset by name (`{\"preset\": \"barbosa-2011\"}`), or every parameter.",
            ))
            .into()
    }
}

impl ToSchema for VehicleSpec {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("VehicleSpec")
    }

    fn schemas(schemas: &mut Vec<(String, RefOr<Schema>)>) {
        schemas.push((
            VehicleParameters::name().into_owned(),
            VehicleParameters::schema(),
        ));
        VehicleParameters::schemas(schemas);
    }
}

impl VehicleSpec {
    /// The vehicle, checked; the default preset when `None`.
    ///
    /// # Errors
    /// `vehicle.preset` that names no preset; any parameter [`HalfCar::new`] refuses.
    pub fn resolve(spec: Option<&VehicleSpec>) -> Result<HalfCar, InvalidInput> {
        let v = match spec {
            None => Vehicle::default(),
            Some(VehicleSpec::Parameters(p)) => Vehicle::from(*p),
            Some(VehicleSpec::Preset { preset }) => halfcar::preset(preset).ok_or_else(|| {
                let names: Vec<_> = halfcar::presets().iter().map(|p| p.name).collect();
                InvalidInput::new(
                    "vehicle.preset",
                    preset,
                    format!("is not a preset (presets: {})", names.join(", ")),
                )
            })?,
        };
        HalfCar::new(v, "vehicle")
    }
}

/// One axle's suspension, unsprung mass and tyre, SI.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct AxleParameters {
    #[schema(exclusive_minimum = 0.0, maximum = 1e9)]
    pub suspension_stiffness_n_m: f64,
    #[schema(minimum = 0.0, maximum = 1e9)]
    pub suspension_damping_n_s_m: f64,
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub unsprung_mass_kg: f64,
    #[schema(exclusive_minimum = 0.0, maximum = 1e9)]
    pub tyre_stiffness_n_m: f64,
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1e9, default = 0.0)]
    pub tyre_damping_n_s_m: f64,
}

/// Half-car parameters, SI: masses and inertia from 1e-3 to 1e9, stiffnesses above 0 and
/// dampings from 0, both to 1e9, CG-to-axle distances above 0 and at most 100 m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct VehicleParameters {
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub body_mass_kg: f64,
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub pitch_inertia_kg_m2: f64,
    #[schema(exclusive_minimum = 0.0, maximum = 100.0)]
    pub cg_to_front_axle_m: f64,
    #[schema(exclusive_minimum = 0.0, maximum = 100.0)]
    pub cg_to_rear_axle_m: f64,
    pub front: AxleParameters,
    pub rear: AxleParameters,
}

impl From<AxleParameters> for Axle {
    fn from(a: AxleParameters) -> Self {
        Axle {
            suspension_stiffness_n_m: a.suspension_stiffness_n_m,
            suspension_damping_n_s_m: a.suspension_damping_n_s_m,
            unsprung_mass_kg: a.unsprung_mass_kg,
            tyre_stiffness_n_m: a.tyre_stiffness_n_m,
            tyre_damping_n_s_m: a.tyre_damping_n_s_m,
        }
    }
}

impl From<VehicleParameters> for Vehicle {
    fn from(p: VehicleParameters) -> Self {
        Vehicle {
            body_mass_kg: p.body_mass_kg,
            pitch_inertia_kg_m2: p.pitch_inertia_kg_m2,
            cg_to_front_axle_m: p.cg_to_front_axle_m,
            cg_to_rear_axle_m: p.cg_to_rear_axle_m,
            front: p.front.into(),
            rear: p.rear.into(),
        }
    }
}

object_only!(AxleParameters);
object_only!(VehicleParameters);
