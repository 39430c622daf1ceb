//! A vehicle in a request: a preset by name, the half-car's parameters, or a vehicle on axles;
//! resolved once into the core's checked [`Model`].

use super::json::object_only;
use super::schema::{closed_object, preset_name_schema};
use crate::spectral::vehicle::axles::{
    MAX_ANTI_ROLL_N_M_PER_RAD, MAX_AXLES, MAX_TRACK_WIDTH_M, MIN_AXLES,
};
use crate::spectral::vehicle::{
    self, Axle, AxleSpec, AxleVehicle, HalfCar, Model, OnAxles, Vehicle,
};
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
    /// A rigid body on 2 to 5 axles.
    Axles(AxleVehicleParameters),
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
        let path_error = |e: serde_path_to_error::Error<serde_json::Error>| match e
            .path()
            .to_string()
            .as_str()
        {
            "." => D::Error::custom(e.inner()),
            path => D::Error::custom(format!("{path}: {}", e.inner())),
        };
        if value.as_object().is_some_and(|o| o.contains_key("axles")) {
            return serde_path_to_error::deserialize(value)
                .map(VehicleSpec::Axles)
                .map_err(path_error);
        }
        serde_path_to_error::deserialize(value)
            .map(VehicleSpec::Parameters)
            .map_err(path_error)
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
            .item(Ref::from_schema_name(AxleVehicleParameters::name()))
            .description(Some(
                "A vehicle: a preset by name (`{\"preset\": \"barbosa-2011\"}`, \
                 `{\"preset\": \"eom-full-car\"}`), every parameter of the half-car, or a vehicle \
                 on axles (`axles`).",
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
        schemas.push((
            AxleVehicleParameters::name().into_owned(),
            AxleVehicleParameters::schema(),
        ));
        AxleVehicleParameters::schemas(schemas);
    }
}

impl VehicleSpec {
    /// The vehicle, checked; the default preset when `None`.
    ///
    /// # Errors
    /// `vehicle.preset` that names no preset; any parameter [`HalfCar::new`] or
    /// [`OnAxles::new`] refuses.
    pub fn resolve(spec: Option<&VehicleSpec>) -> Result<Model, InvalidInput> {
        match spec {
            None => Ok(Model::default()),
            Some(VehicleSpec::Parameters(p)) => {
                HalfCar::new(Vehicle::from(*p), "vehicle").map(Model::HalfCar)
            }
            Some(VehicleSpec::Axles(p)) => {
                OnAxles::new(AxleVehicle::from(p.clone()), "vehicle").map(Model::Axles)
            }
            Some(VehicleSpec::Preset { preset }) => vehicle::preset(preset).ok_or_else(|| {
                let names: Vec<_> = vehicle::presets().iter().map(|p| p.name).collect();
                InvalidInput::new(
                    "vehicle.preset",
                    preset,
                    format!("is not a preset (presets: {})", names.join(", ")),
                )
            }),
        }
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

/// One axle of a vehicle on axles: its position and track width, and each of its two wheels'
/// parameters (both alike), SI.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct AxlePositionParameters {
    /// Ahead of the CG (m; behind is negative), at most 100 m either way; axles front to rear.
    #[schema(minimum = -100.0, maximum = 100.0)]
    pub x_m: f64,
    /// Between the wheel centres (m): the left wheel runs on the left track at +t/2, the right
    /// on the right track at -t/2.
    #[schema(exclusive_minimum = 0.0, maximum = 20.0)]
    pub track_width_m: f64,
    /// Per wheel (N/m).
    #[schema(exclusive_minimum = 0.0, maximum = 1e9)]
    pub suspension_stiffness_n_m: f64,
    /// Per wheel (N s/m).
    #[schema(minimum = 0.0, maximum = 1e9)]
    pub suspension_damping_n_s_m: f64,
    /// Per wheel (kg).
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub unsprung_mass_kg: f64,
    /// Per wheel (N/m).
    #[schema(exclusive_minimum = 0.0, maximum = 1e9)]
    pub tyre_stiffness_n_m: f64,
    /// Per wheel (N s/m).
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1e9, default = 0.0)]
    pub tyre_damping_n_s_m: f64,
    /// The axle's anti-roll bar (N m/rad of body roll against the axle's roll).
    #[serde(default)]
    #[schema(minimum = 0.0, maximum = 1e9, default = 0.0)]
    pub anti_roll_stiffness_n_m_per_rad: f64,
}

/// A vehicle on 2 to 5 axles (SPEC §1.13), SI: a rigid body (heave, pitch, roll) and a left and
/// a right wheel per axle; masses and inertias from 1e-3 to 1e9.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct AxleVehicleParameters {
    /// 2 to 5 axles, front to rear.
    #[schema(min_items = 2, max_items = 5)]
    pub axles: Vec<AxlePositionParameters>,
    /// The sprung body (kg).
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub body_mass_kg: f64,
    /// About the lateral axis through the CG (kg m^2).
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub pitch_inertia_kg_m2: f64,
    /// About the longitudinal axis through the CG (kg m^2).
    #[schema(minimum = 1e-3, maximum = 1e9)]
    pub roll_inertia_kg_m2: f64,
}

impl From<AxlePositionParameters> for AxleSpec {
    fn from(a: AxlePositionParameters) -> Self {
        AxleSpec {
            x_m: a.x_m,
            track_width_m: a.track_width_m,
            suspension_stiffness_n_m: a.suspension_stiffness_n_m,
            suspension_damping_n_s_m: a.suspension_damping_n_s_m,
            unsprung_mass_kg: a.unsprung_mass_kg,
            tyre_stiffness_n_m: a.tyre_stiffness_n_m,
            tyre_damping_n_s_m: a.tyre_damping_n_s_m,
            anti_roll_stiffness_n_m_per_rad: a.anti_roll_stiffness_n_m_per_rad,
        }
    }
}

impl From<AxleVehicleParameters> for AxleVehicle {
    fn from(p: AxleVehicleParameters) -> Self {
        AxleVehicle {
            axles: p.axles.into_iter().map(AxleSpec::from).collect(),
            body_mass_kg: p.body_mass_kg,
            pitch_inertia_kg_m2: p.pitch_inertia_kg_m2,
            roll_inertia_kg_m2: p.roll_inertia_kg_m2,
        }
    }
}

// The schema's bounds are the core's constants.
const _: () = {
    assert!(MIN_AXLES == 2 && MAX_AXLES == 5);
    assert!(MAX_TRACK_WIDTH_M == 20.0 && MAX_ANTI_ROLL_N_M_PER_RAD == 1e9);
};

object_only!(AxleParameters);
object_only!(AxlePositionParameters);
object_only!(AxleVehicleParameters);
object_only!(VehicleParameters);
