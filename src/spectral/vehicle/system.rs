//! The one vehicle abstraction: a linear system assembled from bodies, springs and wheels, which
//! every model (the half-car, a vehicle on axles) builds and every computation downstream (modes,
//! inertance, ride response, comfort, tyre load, sweeps, simulation) takes.
//!
//! A system is its DOFs q (names in order), a diagonal mass matrix M, damping C and stiffness K
//! (Hessians of the dissipation function and the potential energy), and its wheels: each wheel
//! has an unsprung DOF, a tyre (k_t, c_t) between that DOF and its road input u_w, a position
//! (x ahead of the CG, y to the left), the track it runs on and its distance d_w behind the
//! front axle, so the equations of motion are
//! `M q'' + C q' + K q = sum_w e_w (k_t,w u_w + c_t,w u_w')`, e_w the unit vector of the wheel's DOF.
//! The body outputs are heave (DOF 0, at the CG) and pitch (DOF 1, front up), and roll (DOF 2,
//! left up) where the model has it; a body point (x, y) moves z_b + x theta + y phi.

use nalgebra::{DMatrix, DVector};

/// Which wheel path a wheel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Track {
    /// The half-car's one wheel path.
    Centre,
    /// The left wheel path (a profile's first track).
    Left,
    /// The right wheel path (a profile's second track).
    Right,
}

/// What kind of model a system is: it decides the modes' labels and the JSON names of the
/// per-wheel figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The 4-DOF half-car of §1.5: wheels `front` and `rear`.
    HalfCar,
    /// A rigid body on axles (§1.13): wheels `axle_1_left`, `axle_1_right`, ...
    Axles,
}

/// One wheel of a system.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// `front`, `rear` (half-car) or `axle_1_left`, `axle_1_right`, ...
    pub name: String,
    /// 0-based axle index, front to rear.
    pub axle: usize,
    /// Position ahead of the CG (m).
    pub x_m: f64,
    /// Position to the left of the centre line (m; 0 for the half-car).
    pub y_m: f64,
    pub track: Track,
    /// d_w = x_1 - x_w, the distance behind the front axle (m): its input is the front axle's
    /// delayed by d_w / V.
    pub behind_front_m: f64,
    /// The wheel's unsprung DOF.
    pub dof: usize,
    pub tyre_stiffness_n_m: f64,
    pub tyre_damping_n_s_m: f64,
    /// The suspension travel, body point minus unsprung mass, as (DOF, coefficient) pairs in
    /// DOF order, zero coefficients left out.
    pub travel: Vec<(usize, f64)>,
    /// The static tyre load (N), g = 9.80665 m/s^2.
    pub static_load_n: f64,
}

/// A vehicle as a linear system.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    pub kind: Kind,
    /// The DOF names, as the modal table's shapes name them.
    pub dofs: Vec<String>,
    /// The diagonal of M (kg, kg m^2).
    pub mass: Vec<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    pub wheels: Vec<Wheel>,
    /// Whether DOF 2 is the body's roll.
    pub roll: bool,
    /// Front axle to rear axle (m): the `axle_delay_s` of a response is this over V.
    pub wheelbase_m: f64,
}

/// Hessians assembled spring by spring: each spring of rate s whose elongation has gradient g in
/// q adds s g g^T (the EoM.jl way: one system assembled from its elements).
#[derive(Debug, Clone)]
pub(crate) struct Assembly {
    pub stiffness: DMatrix<f64>,
    pub damping: DMatrix<f64>,
}

impl Assembly {
    pub fn new(n: usize) -> Self {
        Self {
            stiffness: DMatrix::zeros(n, n),
            damping: DMatrix::zeros(n, n),
        }
    }

    /// A spring-damper (k, c) whose elongation is sum g_i q_i over the sparse gradient `g`.
    pub fn spring(&mut self, k: f64, c: f64, g: &[(usize, f64)]) {
        for &(i, gi) in g {
            for &(j, gj) in g {
                self.stiffness[(i, j)] += k * gi * gj;
                self.damping[(i, j)] += c * gi * gj;
            }
        }
    }
}

impl System {
    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// The 2n x 2n state matrix [[0, I], [-M^-1 K, -M^-1 C]].
    pub fn state_matrix(&self) -> DMatrix<f64> {
        let n = self.n();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, i + n)] = 1.0;
            for j in 0..n {
                a[(i + n, j)] = -self.stiffness[(i, j)] / self.mass[i];
                a[(i + n, j + n)] = -self.damping[(i, j)] / self.mass[i];
            }
        }
        a
    }

    /// The static deflection under gravity, K q_s = -g M e_vertical (the body's heave and every
    /// unsprung mass pulled down), with the road at zero: each wheel's static load is the tyre
    /// force -k_t z_u,s that holds it up. `None` for a singular K (not a validated vehicle).
    pub(crate) fn static_tyre_loads(&self, vertical: &[usize], g: f64) -> Option<Vec<f64>> {
        let n = self.n();
        let mut f = DVector::zeros(n);
        for &i in vertical {
            f[i] = -self.mass[i] * g;
        }
        let q = self.stiffness.clone().lu().solve(&f)?;
        Some(
            self.wheels
                .iter()
                .map(|w| -w.tyre_stiffness_n_m * q[w.dof])
                .collect(),
        )
    }
}
