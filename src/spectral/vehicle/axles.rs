//! A rigid body on 2 to 5 axles, each with a left and a right wheel (§1.13): the full car, the
//! bus, the rigid truck.
//!
//! DOFs q = [z_b (heave at the CG, up +), theta (pitch, front up +), phi (roll, left up +), then
//! one unsprung z_u per wheel: axle 1 left, axle 1 right, axle 2 left, ...]. The body point above
//! a wheel at (x, y) moves z_b + x theta + y phi; the left wheel of axle i sits at y = +t_i/2 on
//! the left track, the right at y = -t_i/2 on the right track. With
//! T = 1/2 (m_b z_b'^2 + J_y theta'^2 + J_x phi'^2 + sum m_u z_u'^2) and
//! V = 1/2 sum_wheels [k_s (z_b + x theta + y phi - z_u)^2 + k_t (z_u - u)^2] plus
//! 1/2 sum_axles k_phi (phi - (z_uL - z_uR)/t)^2 (the dissipation function likewise with c_s, c_t), Lagrange gives M q'' + C q' + K q = f(u, u').
//! The axles are independent (no tandem load sharing).

use super::halfcar::{MAX_LENGTH_M, MAX_PARAMETER, MIN_MASS};
use super::system::{Assembly, Kind, System, Track, Wheel};
use crate::spectral::roadholding::STANDARD_GRAVITY_M_S2;
use crate::spectral::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// Fewest axles of a vehicle on axles.
pub const MIN_AXLES: usize = 2;
/// Most axles of a vehicle on axles.
pub const MAX_AXLES: usize = 5;
/// Largest accepted track width (m).
pub const MAX_TRACK_WIDTH_M: f64 = 20.0;
/// Largest accepted anti-roll stiffness (N m/rad).
pub const MAX_ANTI_ROLL_N_M_PER_RAD: f64 = 1e9;

/// One axle of a vehicle on axles: its position and track, and the parameters of each of its two
/// wheels (both alike), SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct AxleSpec {
    /// Ahead of the CG (m; behind is negative).
    pub x_m: f64,
    /// Between the wheel centres (m).
    pub track_width_m: f64,
    /// Per wheel (N/m).
    pub suspension_stiffness_n_m: f64,
    /// Per wheel (N s/m).
    pub suspension_damping_n_s_m: f64,
    /// Per wheel (kg).
    pub unsprung_mass_kg: f64,
    /// Per wheel (N/m).
    pub tyre_stiffness_n_m: f64,
    /// Per wheel (N s/m).
    pub tyre_damping_n_s_m: f64,
    /// The axle's anti-roll bar (N m/rad of body roll against the axle's own roll).
    pub anti_roll_stiffness_n_m_per_rad: f64,
}

/// A vehicle on axles, SI: axles front to rear.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct AxleVehicle {
    pub axles: Vec<AxleSpec>,
    pub body_mass_kg: f64,
    pub pitch_inertia_kg_m2: f64,
    pub roll_inertia_kg_m2: f64,
}

/// A vehicle on axles whose every parameter has been checked.
#[derive(Debug, Clone, PartialEq)]
pub struct OnAxles(AxleVehicle);

impl OnAxles {
    /// Check `vehicle`, naming a refused parameter `{prefix}.axles[i].name` or `{prefix}.name`.
    ///
    /// # Errors
    /// Fewer than [`MIN_AXLES`] or more than [`MAX_AXLES`] axles; axles not strictly ordered
    /// front to rear; a non-finite parameter; a mass or inertia below [`MIN_MASS`]; a
    /// non-positive stiffness or track width; a negative damping or anti-roll stiffness; anything
    /// above [`MAX_PARAMETER`] (positions [`MAX_LENGTH_M`] from the CG, track widths
    /// [`MAX_TRACK_WIDTH_M`], anti-roll [`MAX_ANTI_ROLL_N_M_PER_RAD`]).
    pub fn new(vehicle: AxleVehicle, prefix: &str) -> Result<Self, InvalidInput> {
        let n = vehicle.axles.len();
        if !(MIN_AXLES..=MAX_AXLES).contains(&n) {
            return Err(InvalidInput::new(
                format!("{prefix}.axles"),
                format!("{n} axles"),
                format!("must hold {MIN_AXLES} to {MAX_AXLES} axles"),
            ));
        }
        let check = |field: String, v: f64, min: Bound, max: f64| -> Result<(), InvalidInput> {
            let refuse = |m: String| Err(InvalidInput::new(&field, v, m));
            if !v.is_finite() {
                return refuse("must be a finite number".into());
            }
            match min {
                Bound::Mass if v < MIN_MASS => {
                    refuse(format!("must be from {MIN_MASS:e} to {max:e}"))
                }
                Bound::Positive if v <= 0.0 => refuse("must be greater than zero".into()),
                Bound::NonNegative if v < 0.0 => refuse("must not be negative".into()),
                Bound::Any if v.abs() > max => {
                    refuse(format!("must be within {max} m of the CG (ahead positive)"))
                }
                _ if v > max => refuse(format!("must be at most {max:e}")),
                _ => Ok(()),
            }
        };
        let p = |name: &str| format!("{prefix}.{name}");
        check(
            p("body_mass_kg"),
            vehicle.body_mass_kg,
            Bound::Mass,
            MAX_PARAMETER,
        )?;
        check(
            p("pitch_inertia_kg_m2"),
            vehicle.pitch_inertia_kg_m2,
            Bound::Mass,
            MAX_PARAMETER,
        )?;
        check(
            p("roll_inertia_kg_m2"),
            vehicle.roll_inertia_kg_m2,
            Bound::Mass,
            MAX_PARAMETER,
        )?;
        for (i, a) in vehicle.axles.iter().enumerate() {
            let f = |name: &str| format!("{prefix}.axles[{i}].{name}");
            check(f("x_m"), a.x_m, Bound::Any, MAX_LENGTH_M)?;
            check(
                f("track_width_m"),
                a.track_width_m,
                Bound::Positive,
                MAX_TRACK_WIDTH_M,
            )?;
            check(
                f("suspension_stiffness_n_m"),
                a.suspension_stiffness_n_m,
                Bound::Positive,
                MAX_PARAMETER,
            )?;
            check(
                f("suspension_damping_n_s_m"),
                a.suspension_damping_n_s_m,
                Bound::NonNegative,
                MAX_PARAMETER,
            )?;
            check(
                f("unsprung_mass_kg"),
                a.unsprung_mass_kg,
                Bound::Mass,
                MAX_PARAMETER,
            )?;
            check(
                f("tyre_stiffness_n_m"),
                a.tyre_stiffness_n_m,
                Bound::Positive,
                MAX_PARAMETER,
            )?;
            check(
                f("tyre_damping_n_s_m"),
                a.tyre_damping_n_s_m,
                Bound::NonNegative,
                MAX_PARAMETER,
            )?;
            check(
                f("anti_roll_stiffness_n_m_per_rad"),
                a.anti_roll_stiffness_n_m_per_rad,
                Bound::NonNegative,
                MAX_ANTI_ROLL_N_M_PER_RAD,
            )?;
            if i > 0 && a.x_m >= vehicle.axles[i - 1].x_m {
                return Err(InvalidInput::new(
                    f("x_m"),
                    a.x_m,
                    format!(
                        "axles go front to rear: must be less than axles[{}].x_m ({})",
                        i - 1,
                        vehicle.axles[i - 1].x_m
                    ),
                ));
            }
        }
        Ok(Self(vehicle))
    }

    /// The parameters.
    pub fn parameters(&self) -> &AxleVehicle {
        &self.0
    }

    /// The vehicle as a linear system (DOF order of the module doc), static loads by linear
    /// statics under gravity.
    pub fn system(&self) -> System {
        let v = &self.0;
        let axles = &v.axles;
        let n = 3 + 2 * axles.len();
        let mut dofs: Vec<String> = ["z_body", "pitch", "roll"].map(String::from).to_vec();
        let mut mass = vec![v.body_mass_kg, v.pitch_inertia_kg_m2, v.roll_inertia_kg_m2];
        let mut asm = Assembly::new(n);
        let mut wheels = Vec::with_capacity(2 * axles.len());
        let x_front = axles[0].x_m;
        for (i, a) in axles.iter().enumerate() {
            let half = 0.5 * a.track_width_m;
            let (left, right) = (3 + 2 * i, 4 + 2 * i);
            for (side, y, dof, track) in [
                ("left", half, left, Track::Left),
                ("right", -half, right, Track::Right),
            ] {
                let name = format!("axle_{}_{side}", i + 1);
                dofs.push(name.clone());
                mass.push(a.unsprung_mass_kg);
                let travel = vec![(0, 1.0), (1, a.x_m), (2, y), (dof, -1.0)];
                asm.spring(
                    a.suspension_stiffness_n_m,
                    a.suspension_damping_n_s_m,
                    &travel,
                );
                asm.spring(a.tyre_stiffness_n_m, a.tyre_damping_n_s_m, &[(dof, 1.0)]);
                wheels.push(Wheel {
                    name,
                    axle: i,
                    x_m: a.x_m,
                    y_m: y,
                    track,
                    behind_front_m: x_front - a.x_m,
                    dof,
                    tyre_stiffness_n_m: a.tyre_stiffness_n_m,
                    tyre_damping_n_s_m: a.tyre_damping_n_s_m,
                    travel,
                    static_load_n: f64::NAN,
                });
            }
            if a.anti_roll_stiffness_n_m_per_rad > 0.0 {
                let t = a.track_width_m;
                asm.spring(
                    a.anti_roll_stiffness_n_m_per_rad,
                    0.0,
                    &[(2, 1.0), (left, -1.0 / t), (right, 1.0 / t)],
                );
            }
        }
        let mut system = System {
            kind: Kind::Axles,
            dofs,
            mass,
            stiffness: asm.stiffness,
            damping: asm.damping,
            wheels,
            roll: true,
            wheelbase_m: x_front - axles[axles.len() - 1].x_m,
        };
        let vertical: Vec<usize> = std::iter::once(0).chain(3..n).collect();
        let loads = system
            .static_tyre_loads(&vertical, STANDARD_GRAVITY_M_S2)
            .unwrap_or_else(|| vec![f64::NAN; system.wheels.len()]);
        for (w, load) in system.wheels.iter_mut().zip(loads) {
            w.static_load_n = load;
        }
        system
    }
}

/// The lower bound a parameter is checked against.
#[derive(Debug, Clone, Copy)]
enum Bound {
    /// From [`MIN_MASS`].
    Mass,
    Positive,
    NonNegative,
    /// Any sign, |v| at most the bound (a position).
    Any,
}

/// B. P. Minaker's EoM.jl example full car (preset `eom-full-car`, SPEC §1.13 (c)).
pub fn eom_full_car() -> AxleVehicle {
    let axle = |x_m, track_width_m, k_s, c_s, m_u| AxleSpec {
        x_m,
        track_width_m,
        suspension_stiffness_n_m: k_s,
        suspension_damping_n_s_m: c_s,
        unsprung_mass_kg: m_u,
        tyre_stiffness_n_m: 180_000.0,
        tyre_damping_n_s_m: 0.0,
        anti_roll_stiffness_n_m_per_rad: 0.0,
    };
    AxleVehicle {
        axles: vec![
            axle(1.189, 1.595, 17_000.0, 1_000.0, 35.0),
            axle(-1.696, 1.631, 19_000.0, 1_200.0, 30.0),
        ],
        body_mass_kg: 16_975.0 / 9.81,
        pitch_inertia_kg_m2: 3_267.0,
        roll_inertia_kg_m2: 818.0,
    }
}
