//! Vehicles: the one abstraction ([`System`]) and the models that build it.
//!
//! * [`system`] — a vehicle as a linear system: DOFs, M, C, K, wheels and body outputs.
//! * [`halfcar`] — the 4-DOF half-car of Barbosa (2011), the default.
//! * [`axles`] — a rigid body on 2 to 5 axles with left and right wheels (full car, bus, truck).
//! * [`modes`] — the modal table of any system.
//!
//! A request's vehicle resolves into a [`Model`], which every computation takes through
//! [`Model::system`].

pub mod axles;
pub mod halfcar;
pub mod modes;
pub mod system;

pub use axles::{AxleSpec, AxleVehicle, OnAxles};
pub use halfcar::{Axle, HalfCar, Vehicle};
pub use modes::{Mode, ModeShape, Phasor};
pub use system::{Kind, System, Track, Wheel};

use crate::spectral::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// A checked vehicle of any model.
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    HalfCar(HalfCar),
    Axles(OnAxles),
}

impl Default for Model {
    /// The default vehicle (`barbosa-2011`).
    fn default() -> Self {
        Model::HalfCar(HalfCar::default())
    }
}

impl From<HalfCar> for Model {
    fn from(v: HalfCar) -> Self {
        Model::HalfCar(v)
    }
}

impl From<OnAxles> for Model {
    fn from(v: OnAxles) -> Self {
        Model::Axles(v)
    }
}

impl Model {
    /// The vehicle as a linear system.
    pub fn system(&self) -> System {
        match self {
            Model::HalfCar(v) => v.system(),
            Model::Axles(v) => v.system(),
        }
    }

    /// The parameters as the answers echo them.
    pub fn parameters(&self) -> Parameters {
        match self {
            Model::HalfCar(v) => Parameters::HalfCar(*v.parameters()),
            Model::Axles(v) => Parameters::Axles(v.parameters().clone()),
        }
    }
}

/// A vehicle's parameters, as a request gives them and an answer echoes them: the half-car's, or
/// a vehicle on axles.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum Parameters {
    HalfCar(Vehicle),
    Axles(AxleVehicle),
}

/// A named vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Preset {
    pub name: &'static str,
    pub description: &'static str,
    /// `half-car` or `axles`.
    pub model: &'static str,
    /// Degrees of freedom: 4 for the half-car, 3 + 2 N on N axles.
    pub dofs: usize,
    /// Where the values come from.
    pub source: &'static str,
    pub vehicle: Parameters,
}

/// The default vehicle's preset name.
pub const DEFAULT_PRESET: &str = "barbosa-2011";

/// The presets; the first is the default.
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: DEFAULT_PRESET,
            description:
                "Barbosa (2011) Table 1 passenger car; a = 1.0 m, b = 1.4 m (L = 2.4 m), the split \
                 that reproduces the paper's Tables 2 and 3",
            model: "half-car",
            dofs: 4,
            source:
                "R. S. Barbosa, Vehicle Dynamic Response Due to Pavement Roughness, J. Braz. Soc. \
                     Mech. Sci. & Eng. 33(3), 2011, Table 1",
            vehicle: Parameters::HalfCar(halfcar::barbosa_2011()),
        },
        Preset {
            name: "eom-full-car",
            description: "A full car on two axles (7 DOFs: heave, pitch, roll, four wheels), \
                          no anti-roll bars, undamped tyres",
            model: "axles",
            dofs: 7,
            source:
                "B. P. Minaker, EoM.jl (equations of motion of multibody systems), its example \
                     full car: m_b 16975/9.81 kg, J_x 818, J_y 3267 kg m^2, a 1.189 m, b 1.696 m",
            vehicle: Parameters::Axles(axles::eom_full_car()),
        },
    ]
}

/// A preset's vehicle by name, checked.
pub fn preset(name: &str) -> Option<Model> {
    presets()
        .into_iter()
        .find(|p| p.name == name)
        .map(|p| match p.vehicle {
            Parameters::HalfCar(v) => {
                Model::HalfCar(HalfCar::new(v, "vehicle").expect("a preset is valid"))
            }
            Parameters::Axles(v) => {
                Model::Axles(OnAxles::new(v, "vehicle").expect("a preset is valid"))
            }
        })
}

/// Check a vehicle's parameters into a [`Model`], the fields named `{prefix}.*`.
///
/// # Errors
/// As [`HalfCar::new`] and [`OnAxles::new`].
pub fn check(parameters: Parameters, prefix: &str) -> Result<Model, InvalidInput> {
    Ok(match parameters {
        Parameters::HalfCar(v) => Model::HalfCar(HalfCar::new(v, prefix)?),
        Parameters::Axles(v) => Model::Axles(OnAxles::new(v, prefix)?),
    })
}
