//! The 4-DOF half-car of Barbosa (2011): its parameters, [`HalfCar`] (a vehicle whose parameters
//! have been checked once, which is what the model takes) and its [`System`].
//!
//! DOFs q = [z_b, theta, z_f, z_r]: body bounce at the CG (up +), pitch (front up +), front and
//! rear unsprung masses. The front body point moves z_b + a theta, the rear z_b - b theta.
//! With T = 1/2 (m_b z_b'^2 + J theta'^2 + m_f z_f'^2 + m_r z_r'^2) and
//! V = 1/2 [k_sf (z_b + a theta - z_f)^2 + k_sr (z_b - b theta - z_r)^2 + k_tf (z_f - u_f)^2 +
//! k_tr (z_r - u_r)^2] (the dissipation function likewise), Lagrange gives
//! `M q'' + C q' + K q = f(u, u')`. The paper's eqs. 5-9 mix b and c and flip a pitch sign; this
//! module does not use them.

use super::system::{Assembly, Kind, System, Track, Wheel};
use crate::spectral::roadholding::static_loads_n;
use crate::spectral::InvalidInput;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Largest accepted mass (kg), inertia (kg m^2), stiffness (N/m) or damping (N s/m).
pub const MAX_PARAMETER: f64 = 1e9;
/// Largest accepted CG-to-axle distance (m).
pub const MAX_LENGTH_M: f64 = 100.0;
/// Smallest accepted mass (kg) or pitch inertia (kg m^2): 1 g. Lighter ones overflow the state
/// matrix (1e-300 kg), long before they stop being a vehicle.
pub const MIN_MASS: f64 = 1e-3;

/// One axle's suspension, unsprung mass and tyre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Axle {
    pub suspension_stiffness_n_m: f64,
    pub suspension_damping_n_s_m: f64,
    pub unsprung_mass_kg: f64,
    pub tyre_stiffness_n_m: f64,
    #[serde(default)]
    pub tyre_damping_n_s_m: f64,
}

/// Half-car parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub body_mass_kg: f64,
    pub pitch_inertia_kg_m2: f64,
    pub cg_to_front_axle_m: f64,
    pub cg_to_rear_axle_m: f64,
    pub front: Axle,
    pub rear: Axle,
}

/// Barbosa (2011) Table 1's passenger car, the default vehicle (preset `barbosa-2011`).
pub fn barbosa_2011() -> Vehicle {
    let axle = Axle {
        suspension_stiffness_n_m: 18_250.0,
        suspension_damping_n_s_m: 912.5,
        unsprung_mass_kg: 30.0,
        tyre_stiffness_n_m: 150_000.0,
        tyre_damping_n_s_m: 0.0,
    };
    Vehicle {
        body_mass_kg: 750.0,
        pitch_inertia_kg_m2: 360.0,
        cg_to_front_axle_m: 1.0,
        cg_to_rear_axle_m: 1.4,
        front: axle,
        rear: axle,
    }
}

/// The default vehicle (`barbosa-2011`).
impl Default for Vehicle {
    fn default() -> Self {
        barbosa_2011()
    }
}

/// A vehicle whose every parameter has been checked: the only form of a vehicle the model's
/// functions take (through its [`System`]), so none of them checks again.
///
/// It dereferences to its [`Vehicle`] parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfCar(Vehicle);

impl HalfCar {
    /// Check `vehicle`, naming a refused parameter `{prefix}.{name}` (`vehicle.front.unsprung_mass_kg`).
    ///
    /// # Errors
    /// A non-finite parameter; a mass or inertia below [`MIN_MASS`]; a non-positive stiffness or
    /// length; a negative damping; anything above [`MAX_PARAMETER`] (lengths: [`MAX_LENGTH_M`]).
    pub fn new(vehicle: Vehicle, prefix: &str) -> Result<Self, InvalidInput> {
        vehicle.check(prefix)?;
        Ok(Self(vehicle))
    }

    /// The parameters.
    pub fn parameters(&self) -> &Vehicle {
        &self.0
    }

    /// The half-car as a linear system: DOFs [z_body, pitch, z_front_wheel, z_rear_wheel], the
    /// springs in the order suspension front, rear, tyre front, rear; static loads by the lever
    /// rule (§1.8).
    pub fn system(&self) -> System {
        let v = &self.0;
        let (a, b) = (v.cg_to_front_axle_m, v.cg_to_rear_axle_m);
        let mut asm = Assembly::new(4);
        asm.spring(
            v.front.suspension_stiffness_n_m,
            v.front.suspension_damping_n_s_m,
            &[(0, 1.0), (1, a), (2, -1.0)],
        );
        asm.spring(
            v.rear.suspension_stiffness_n_m,
            v.rear.suspension_damping_n_s_m,
            &[(0, 1.0), (1, -b), (3, -1.0)],
        );
        asm.spring(
            v.front.tyre_stiffness_n_m,
            v.front.tyre_damping_n_s_m,
            &[(2, 1.0)],
        );
        asm.spring(
            v.rear.tyre_stiffness_n_m,
            v.rear.tyre_damping_n_s_m,
            &[(3, 1.0)],
        );
        let (w_front, w_rear) = static_loads_n(v);
        let wheel = |name: &str, x_m: f64, behind: f64, dof: usize, axle: &Axle, load: f64| Wheel {
            name: name.to_string(),
            axle: dof - 2,
            x_m,
            y_m: 0.0,
            track: Track::Centre,
            behind_front_m: behind,
            dof,
            tyre_stiffness_n_m: axle.tyre_stiffness_n_m,
            tyre_damping_n_s_m: axle.tyre_damping_n_s_m,
            travel: vec![(0, 1.0), (1, x_m), (dof, -1.0)],
            static_load_n: load,
        };
        System {
            kind: Kind::HalfCar,
            dofs: ["z_body", "pitch", "z_front_wheel", "z_rear_wheel"]
                .map(String::from)
                .to_vec(),
            mass: vec![
                v.body_mass_kg,
                v.pitch_inertia_kg_m2,
                v.front.unsprung_mass_kg,
                v.rear.unsprung_mass_kg,
            ],
            stiffness: asm.stiffness,
            damping: asm.damping,
            wheels: vec![
                wheel("front", a, 0.0, 2, &v.front, w_front),
                wheel("rear", -b, v.wheelbase_m(), 3, &v.rear, w_rear),
            ],
            roll: false,
            wheelbase_m: v.wheelbase_m(),
        }
    }
}

impl TryFrom<Vehicle> for HalfCar {
    type Error = InvalidInput;

    /// [`HalfCar::new`] with the fields named `vehicle.*`.
    fn try_from(vehicle: Vehicle) -> Result<Self, InvalidInput> {
        Self::new(vehicle, "vehicle")
    }
}

/// The default vehicle (`barbosa-2011`), checked by a test.
impl Default for HalfCar {
    fn default() -> Self {
        Self(Vehicle::default())
    }
}

impl std::ops::Deref for HalfCar {
    type Target = Vehicle;
    fn deref(&self) -> &Vehicle {
        &self.0
    }
}

impl Vehicle {
    /// The wheelbase L = a + b (m).
    pub fn wheelbase_m(&self) -> f64 {
        self.cg_to_front_axle_m + self.cg_to_rear_axle_m
    }

    /// Every parameter finite and in range: masses and inertia from [`MIN_MASS`], stiffnesses and
    /// lengths > 0, dampings >= 0, all at most [`MAX_PARAMETER`] (lengths [`MAX_LENGTH_M`]).
    fn check(&self, prefix: &str) -> Result<(), InvalidInput> {
        let check = |name: &str, v: f64, zero_ok: bool, max: f64| -> Result<(), InvalidInput> {
            let field = format!("{prefix}.{name}");
            let is_mass = name.ends_with("mass_kg") || name == "pitch_inertia_kg_m2";
            if !v.is_finite() {
                Err(InvalidInput::new(field, v, "must be a finite number"))
            } else if is_mass && v > 0.0 && v < MIN_MASS {
                Err(InvalidInput::new(
                    field,
                    v,
                    format!("must be from {MIN_MASS:e} to {max:e}"),
                ))
            } else if v < 0.0 || (v == 0.0 && !zero_ok) {
                Err(InvalidInput::new(
                    field,
                    v,
                    if zero_ok {
                        "must not be negative"
                    } else {
                        "must be greater than zero"
                    },
                ))
            } else if v > max {
                Err(InvalidInput::new(
                    field,
                    v,
                    format!("must be at most {max:e}"),
                ))
            } else {
                Ok(())
            }
        };
        check("body_mass_kg", self.body_mass_kg, false, MAX_PARAMETER)?;
        check(
            "pitch_inertia_kg_m2",
            self.pitch_inertia_kg_m2,
            false,
            MAX_PARAMETER,
        )?;
        check(
            "cg_to_front_axle_m",
            self.cg_to_front_axle_m,
            false,
            MAX_LENGTH_M,
        )?;
        check(
            "cg_to_rear_axle_m",
            self.cg_to_rear_axle_m,
            false,
            MAX_LENGTH_M,
        )?;
        for (side, axle) in [("front", &self.front), ("rear", &self.rear)] {
            check(
                &format!("{side}.suspension_stiffness_n_m"),
                axle.suspension_stiffness_n_m,
                false,
                MAX_PARAMETER,
            )?;
            check(
                &format!("{side}.suspension_damping_n_s_m"),
                axle.suspension_damping_n_s_m,
                true,
                MAX_PARAMETER,
            )?;
            check(
                &format!("{side}.unsprung_mass_kg"),
                axle.unsprung_mass_kg,
                false,
                MAX_PARAMETER,
            )?;
            check(
                &format!("{side}.tyre_stiffness_n_m"),
                axle.tyre_stiffness_n_m,
                false,
                MAX_PARAMETER,
            )?;
            check(
                &format!("{side}.tyre_damping_n_s_m"),
                axle.tyre_damping_n_s_m,
                true,
                MAX_PARAMETER,
            )?;
        }
        Ok(())
    }
}
