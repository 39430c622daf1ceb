//! The modal table of any vehicle [`System`]: the state matrix's oscillatory eigenpairs, each
//! with its natural and damped frequency, damping ratio, mode shape and dominant motion.

use super::system::{Kind, System};
use crate::spectral::InvalidInput;
use faer::Mat;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::borrow::Cow;
use std::f64::consts::PI;
use utoipa::openapi::schema::{AdditionalProperties, ObjectBuilder};
use utoipa::openapi::{Ref, RefOr, Schema};
use utoipa::{PartialSchema, ToSchema};

/// A complex amplitude as magnitude and phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct Phasor {
    pub magnitude: f64,
    pub phase_deg: f64,
}

impl From<Complex64> for Phasor {
    fn from(c: Complex64) -> Self {
        Self {
            magnitude: c.norm(),
            phase_deg: c.arg().to_degrees(),
        }
    }
}

/// A mode shape's displacement components in DOF order, largest magnitude 1 at phase 0: JSON
/// an object keyed by DOF (`z_body`, `pitch`, then `z_front_wheel`, `z_rear_wheel` for the
/// half-car, or `roll`, `axle_1_left`, `axle_1_right`, ... for a vehicle on axles).
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape(pub Vec<(String, Phasor)>);

impl ModeShape {
    /// The component of DOF `name`.
    pub fn get(&self, name: &str) -> Option<&Phasor> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, p)| p)
    }
}

impl Serialize for ModeShape {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, p) in &self.0 {
            map.serialize_entry(name, p)?;
        }
        map.end()
    }
}

impl PartialSchema for ModeShape {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .description(Some(
                "Each DOF's displacement component (m or rad per unit), in DOF order: z_body, \
                 pitch, z_front_wheel, z_rear_wheel for the half-car; z_body, pitch, roll, \
                 axle_1_left, axle_1_right, ... for a vehicle on axles.",
            ))
            .additional_properties(Some(AdditionalProperties::RefOr(RefOr::Ref(
                Ref::from_schema_name(Phasor::name()),
            ))))
            .into()
    }
}

impl ToSchema for ModeShape {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("ModeShape")
    }
    fn schemas(schemas: &mut Vec<(String, RefOr<Schema>)>) {
        schemas.push((Phasor::name().into_owned(), Phasor::schema()));
    }
}

/// One row of the modal table.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Mode {
    /// 1-based, in order of natural frequency.
    pub index: usize,
    /// The dominant motion: body bounce, body pitch, body roll; for the half-car front wheel
    /// hop, rear wheel hop, wheel hop in phase or wheel hop anti-phase; for a vehicle on axles
    /// `axle N wheel hop` (its wheels in phase) or `axle N tramp` (left against right).
    pub label: String,
    /// |lambda| / 2 pi.
    pub natural_frequency_hz: f64,
    /// Im(lambda) / 2 pi.
    pub damped_frequency_hz: f64,
    /// -Re(lambda) / |lambda|.
    pub damping_ratio: f64,
    pub shape: ModeShape,
    /// |A v - lambda v| / (|lambda| |v|), the eigenpair's relative residual.
    pub residual: f64,
}

/// An eigenpair of the state matrix with Im(lambda) > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenpair {
    pub value: Complex64,
    /// The 2n-component state eigenvector (displacements, then velocities).
    pub vector: Vec<Complex64>,
}

/// The oscillatory eigenpairs (Im > 0) of the state matrix, by faer's non-symmetric eigensolver
/// (nalgebra computes no eigenvectors of non-symmetric matrices), by increasing |lambda|.
///
/// # Errors
/// When faer's eigensolver does not converge (not seen for any checked vehicle).
pub fn eigenpairs(system: &System) -> Result<Vec<Eigenpair>, InvalidInput> {
    let a = system.state_matrix();
    let size = a.nrows();
    let mat = Mat::<f64>::from_fn(size, size, |i, j| a[(i, j)]);
    let evd = mat.eigen().map_err(|e| {
        InvalidInput::new(
            "vehicle",
            format!("{e:?}"),
            "its eigenvalue problem did not converge",
        )
    })?;
    let (u, s) = (evd.U(), evd.S());
    let s = s.column_vector();
    let mut pairs: Vec<Eigenpair> = (0..size)
        .filter(|&j| s[j].im > 0.0)
        .map(|j| Eigenpair {
            value: s[j],
            vector: (0..size).map(|i| u[(i, j)]).collect(),
        })
        .collect();
    pairs.sort_by(|p, q| p.value.norm().total_cmp(&q.value.norm()));
    Ok(pairs)
}

/// |A v - lambda v| / (|lambda| |v|).
pub fn relative_residual(a: &DMatrix<f64>, p: &Eigenpair) -> f64 {
    let mut r2 = 0.0;
    let mut v2 = 0.0;
    for (i, vi) in p.vector.iter().enumerate() {
        let av: Complex64 = (0..a.ncols()).map(|j| p.vector[j] * a[(i, j)]).sum();
        r2 += (av - p.value * vi).norm_sqr();
        v2 += vi.norm_sqr();
    }
    (r2 / v2).sqrt() / p.value.norm()
}

/// The modal table: every oscillatory mode, sorted by natural frequency.
///
/// # Errors
/// As [`eigenpairs`].
pub fn modes(system: &System) -> Result<Vec<Mode>, InvalidInput> {
    let a = system.state_matrix();
    let n = system.n();
    let pairs = eigenpairs(system)?;
    Ok(pairs
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let lambda = p.value;
            let wn = lambda.norm();
            let d = &p.vector[..n];
            let big = d
                .iter()
                .copied()
                .max_by(|x, y| x.norm().total_cmp(&y.norm()))
                .expect("at least one DOF");
            let q: Vec<Complex64> = d.iter().map(|x| x / big).collect();
            Mode {
                index: i + 1,
                label: label(system, &q),
                natural_frequency_hz: wn / (2.0 * PI),
                damped_frequency_hz: lambda.im / (2.0 * PI),
                damping_ratio: -lambda.re / wn,
                shape: ModeShape(
                    system
                        .dofs
                        .iter()
                        .cloned()
                        .zip(q.iter().map(|&x| Phasor::from(x)))
                        .collect(),
                ),
                residual: relative_residual(&a, p),
            }
        })
        .collect())
}

/// Share of a wheel's kinetic energy below which the other wheel alone names the mode.
const SHARED_WHEEL_FRACTION: f64 = 0.25;

/// The dominant motion of a mode, by each DOF's share of the modal kinetic energy m_i |q_i|^2
/// (which puts heave in m and rotations in rad on one footing).
fn label(system: &System, q: &[Complex64]) -> String {
    let e: Vec<f64> = system
        .mass
        .iter()
        .zip(q)
        .map(|(m, x)| m * x.norm_sqr())
        .collect();
    let body_dofs = if system.roll { 3 } else { 2 };
    let body: f64 = e[..body_dofs].iter().sum();
    let wheels: f64 = e[body_dofs..].iter().sum();
    if body >= wheels {
        let names = ["body bounce", "body pitch", "body roll"];
        let k = (0..body_dofs)
            .max_by(|&i, &j| e[i].total_cmp(&e[j]).then(j.cmp(&i)))
            .expect("a body DOF");
        return names[k].to_string();
    }
    match system.kind {
        Kind::HalfCar => {
            let (front, rear) = (e[2], e[3]);
            if front.min(rear) < SHARED_WHEEL_FRACTION * front.max(rear) {
                return if front > rear {
                    "front wheel hop"
                } else {
                    "rear wheel hop"
                }
                .to_string();
            }
            // Both wheels move: in phase when their relative phase is within 90 degrees.
            if (q[2] * q[3].conj()).re >= 0.0 {
                "wheel hop in phase"
            } else {
                "wheel hop anti-phase"
            }
            .to_string()
        }
        Kind::Axles => {
            // The axle whose two wheels hold the most energy; in phase or tramp by their phase.
            let axles = system.wheels.len() / 2;
            let axle = (0..axles)
                .max_by(|&i, &j| {
                    let ei = e[body_dofs + 2 * i] + e[body_dofs + 2 * i + 1];
                    let ej = e[body_dofs + 2 * j] + e[body_dofs + 2 * j + 1];
                    ei.total_cmp(&ej).then(j.cmp(&i))
                })
                .expect("two axles at least");
            let (l, r) = (q[body_dofs + 2 * axle], q[body_dofs + 2 * axle + 1]);
            if (l * r.conj()).re >= 0.0 {
                format!("axle {} wheel hop", axle + 1)
            } else {
                format!("axle {} tramp", axle + 1)
            }
        }
    }
}
