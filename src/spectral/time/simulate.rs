//! The exact discretisation of a linear vehicle driven along a profile (SPEC §1.15), generic over
//! the model: plain M, C, K matrices (n x n, row-major) and a list of wheels, each on one DOF with
//! its tyre's stiffness k_t and damping c_t, so the generalised force of the road is
//! f = sum_w e_{dof(w)} (k_t u_w + c_t u_w') (M, C and K include the tyres' own terms, as the
//! Hessians of V and R do).
//!
//! With x = [q; q'] the state equation is x' = A x + B0 u + B1 u', A = [[0, I], [-M^-1 K,
//! -M^-1 C]], B0 = [0; M^-1 E K_t], B1 = [0; M^-1 E C_t]. **The input is linear between samples**
//! (a first-order hold: each wheel's elevation is interpolated linearly along the road, so at a
//! constant speed it is linear in time between steps), so over a step u' is the constant slope
//! s_k = (u_{k+1} - u_k)/h and the step is exact: with the augmented matrix
//! F = [[A h, B0 h, B1], [0, 0, I], [0, 0, 0]] (state [x; u; u_{k+1} - u_k], time in steps) and
//! exp(F) = [[Phi, G0, H], ...], x_{k+1} = Phi x_k + (G0 - H) u_k + H u_{k+1}. No noise is
//! differenced: the tyre damping enters through the exact slope of the piecewise-linear input.
//! The matrix exponential is nalgebra's (`Matrix::exp`: scaling and squaring with Pade
//! approximants up to degree 13, Al-Mohy and Higham's refinement of Higham 2005, as
//! scipy.linalg.expm), checked against scipy.linalg.expm in the tests.
//!
//! The vehicle starts at rest in static equilibrium: elevations are taken relative to the first
//! one, so the state starts at zero, and gravity (balanced by the static deflection) is left out
//! of every output (a caller adds the static wheel load to the dynamic tyre force).
//!
//! Outputs are rows over (q, q', u, u') evaluated at each sample, u' taken as the slope of the
//! step that ends at the sample (zero at the first): accelerations q'' = M^-1 (-K q - C q' +
//! E (K_t u + C_t u')) of chosen DOFs, displacements, and the dynamic tyre forces
//! k_t (u - z_u) + c_t (u' - z_u').

use crate::spectral::InvalidInput;
use nalgebra::DMatrix;

/// Most degrees of freedom of a model (a 5-axle vehicle with roll has 13).
pub const MAX_DOFS: usize = 16;

/// One wheel: on which DOF its tyre acts, and the tyre's stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    /// The index of the unsprung DOF the tyre pushes (0-based, in q).
    pub dof: usize,
    /// k_t (N/m).
    pub tyre_stiffness_n_m: f64,
    /// c_t (N s/m).
    pub tyre_damping_n_s_m: f64,
}

/// A linear model M q'' + C q' + K q = sum_w e_dof (k_t u_w + c_t u_w').
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    n: usize,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    wheels: Vec<Wheel>,
}

impl LinearModel {
    /// The model of a vehicle [`System`](crate::spectral::vehicle::System): its M, C, K and its
    /// wheels' tyres, whatever the model (the half-car, a vehicle on axles).
    ///
    /// # Errors
    /// As [`LinearModel::new`] (not for a validated vehicle).
    pub fn of(system: &crate::spectral::vehicle::System) -> Result<Self, InvalidInput> {
        let n = system.n();
        let mass: Vec<f64> = (0..n * n)
            .map(|ij| {
                if ij / n == ij % n {
                    system.mass[ij / n]
                } else {
                    0.0
                }
            })
            .collect();
        let row_major =
            |m: &DMatrix<f64>| -> Vec<f64> { (0..n * n).map(|ij| m[(ij / n, ij % n)]).collect() };
        let wheels: Vec<Wheel> = system
            .wheels
            .iter()
            .map(|w| Wheel {
                dof: w.dof,
                tyre_stiffness_n_m: w.tyre_stiffness_n_m,
                tyre_damping_n_s_m: w.tyre_damping_n_s_m,
            })
            .collect();
        Self::new(
            &mass,
            &row_major(&system.damping),
            &row_major(&system.stiffness),
            &wheels,
        )
    }

    /// The model from M, C, K (each n x n, row-major) and its wheels.
    ///
    /// # Errors
    /// `model` when the matrices are not n x n for one n from 1 to [`MAX_DOFS`], hold a
    /// non-finite number, or M is singular; `wheels` when there is none, a DOF is out of range, or
    /// a tyre's stiffness or damping is negative or not finite.
    pub fn new(
        mass: &[f64],
        damping: &[f64],
        stiffness: &[f64],
        wheels: &[Wheel],
    ) -> Result<Self, InvalidInput> {
        let n = (mass.len() as f64).sqrt().round() as usize;
        if n == 0 || n > MAX_DOFS || n * n != mass.len() {
            return Err(InvalidInput::new(
                "model.mass",
                format!("{} entries", mass.len()),
                format!("must be n x n for n from 1 to {MAX_DOFS}"),
            ));
        }
        for (name, m) in [
            ("model.mass", mass),
            ("model.damping", damping),
            ("model.stiffness", stiffness),
        ] {
            if m.len() != n * n {
                return Err(InvalidInput::new(
                    name,
                    format!("{} entries", m.len()),
                    format!("must be {n} x {n}"),
                ));
            }
            if let Some(i) = m.iter().position(|v| !v.is_finite()) {
                return Err(InvalidInput::new(
                    format!("{name}[{i}]"),
                    m[i],
                    "must be a finite number",
                ));
            }
        }
        if wheels.is_empty() {
            return Err(InvalidInput::new(
                "wheels",
                "none",
                "must list at least one wheel",
            ));
        }
        for (i, w) in wheels.iter().enumerate() {
            if w.dof >= n {
                return Err(InvalidInput::new(
                    format!("wheels[{i}].dof"),
                    w.dof,
                    format!("must be below {n}"),
                ));
            }
            for (name, v) in [
                ("tyre_stiffness_n_m", w.tyre_stiffness_n_m),
                ("tyre_damping_n_s_m", w.tyre_damping_n_s_m),
            ] {
                if !v.is_finite() || v < 0.0 {
                    return Err(InvalidInput::new(
                        format!("wheels[{i}].{name}"),
                        v,
                        "must be a finite number, zero or more",
                    ));
                }
            }
        }
        let mat = |m: &[f64]| DMatrix::from_row_slice(n, n, m);
        let model = Self {
            n,
            mass: mat(mass),
            damping: mat(damping),
            stiffness: mat(stiffness),
            wheels: wheels.to_vec(),
        };
        if model.mass.clone().try_inverse().is_none() {
            return Err(InvalidInput::new(
                "model.mass",
                "singular",
                "must be invertible",
            ));
        }
        Ok(model)
    }

    /// The number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// The wheels.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// (A, B0, B1) of the first-order form.
    fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = self.n;
        let nw = self.wheels.len();
        let minv = self
            .mass
            .clone()
            .try_inverse()
            .expect("checked invertible when made");
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-&minv * &self.stiffness));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-&minv * &self.damping));
        let mut b0 = DMatrix::zeros(2 * n, nw);
        let mut b1 = DMatrix::zeros(2 * n, nw);
        for (j, w) in self.wheels.iter().enumerate() {
            for i in 0..n {
                b0[(n + i, j)] = minv[(i, w.dof)] * w.tyre_stiffness_n_m;
                b1[(n + i, j)] = minv[(i, w.dof)] * w.tyre_damping_n_s_m;
            }
        }
        (a, b0, b1)
    }

    /// The model discretised with the step `dt_s` (input linear between samples).
    ///
    /// # Errors
    /// `dt_s` when it is not finite and positive.
    pub fn discretise(&self, dt_s: f64) -> Result<Discrete, InvalidInput> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(InvalidInput::new(
                "dt_s",
                dt_s,
                "must be a finite number above zero",
            ));
        }
        let (a, b0, b1) = self.state_space();
        let (ns, nw) = (2 * self.n, self.wheels.len());
        // In the step's own time sigma = t/h, with d = u_{k+1} - u_k: dx/dsigma = h A x + h B0 u
        // + B1 d, du/dsigma = d, dd/dsigma = 0, so exp(F) with F = [[h A, h B0, B1], [0, 0, I],
        // [0, 0, 0]] maps [x_k; u_k; d] to [x_{k+1}; u_{k+1}; d]: its first block row is
        // [Phi, G0, H], and x_{k+1} = Phi x_k + (G0 - H) u_k + H u_{k+1}.
        let size = ns + 2 * nw;
        let mut f = DMatrix::zeros(size, size);
        f.view_mut((0, 0), (ns, ns)).copy_from(&(&a * dt_s));
        f.view_mut((0, ns), (ns, nw)).copy_from(&(&b0 * dt_s));
        f.view_mut((0, ns + nw), (ns, nw)).copy_from(&b1);
        f.view_mut((ns, ns + nw), (nw, nw))
            .copy_from(&DMatrix::identity(nw, nw));
        let e = f.exp();
        let phi = e.view((0, 0), (ns, ns)).into_owned();
        let g0 = e.view((0, ns), (ns, nw)).into_owned();
        let h = e.view((0, ns + nw), (ns, nw)).into_owned();
        let gamma_k = &g0 - &h;
        Ok(Discrete {
            n: self.n,
            wheels: self.wheels.len(),
            dt_s,
            phi,
            gamma_k,
            gamma_next: h,
            minv: self
                .mass
                .clone()
                .try_inverse()
                .expect("checked invertible when made"),
            model: self.clone(),
        })
    }
}

/// What a simulation reports at every sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// q_i (m or rad).
    Displacement(usize),
    /// q_i'' (m/s^2 or rad/s^2).
    Acceleration(usize),
    /// The dynamic force of wheel w's tyre, k_t (u - z_u) + c_t (u' - z_u') (N; compressive
    /// positive, the static load left out).
    TyreForce(usize),
}

/// A model discretised at one step.
#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    n: usize,
    wheels: usize,
    dt_s: f64,
    /// Phi = exp(A h).
    pub phi: DMatrix<f64>,
    /// The input's weight at the step's start, G0 - H.
    pub gamma_k: DMatrix<f64>,
    /// The input's weight at the step's end, H.
    pub gamma_next: DMatrix<f64>,
    minv: DMatrix<f64>,
    model: LinearModel,
}

impl Discrete {
    /// The step (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The output's row over the sample vector (q, q', u, u') (lengths n, n, wheels, wheels)
    /// that [`Discrete::run`] hands on: the output at a sample is the row's dot product with it.
    ///
    /// # Errors
    /// `what` for a DOF or a wheel out of range.
    pub fn row(&self, output: Output, what: &str) -> Result<Vec<f64>, InvalidInput> {
        let (n, nw) = (self.n, self.wheels);
        let mut row = vec![0.0; 2 * n + 2 * nw];
        match output {
            Output::Displacement(i) | Output::Acceleration(i) if i >= n => {
                return Err(InvalidInput::new(
                    what,
                    i,
                    format!("must be a DOF below {n}"),
                ));
            }
            Output::TyreForce(w) if w >= nw => {
                return Err(InvalidInput::new(
                    what,
                    w,
                    format!("must be a wheel below {nw}"),
                ));
            }
            Output::Displacement(i) => row[i] = 1.0,
            Output::Acceleration(i) => {
                let m = &self.model;
                let mk = &self.minv * &m.stiffness;
                let mc = &self.minv * &m.damping;
                for (r, v) in row[..n].iter_mut().zip(mk.row(i).iter()) {
                    *r = -v;
                }
                for (r, v) in row[n..2 * n].iter_mut().zip(mc.row(i).iter()) {
                    *r = -v;
                }
                for (w, wheel) in m.wheels.iter().enumerate() {
                    row[2 * n + w] = self.minv[(i, wheel.dof)] * wheel.tyre_stiffness_n_m;
                    row[2 * n + nw + w] = self.minv[(i, wheel.dof)] * wheel.tyre_damping_n_s_m;
                }
            }
            Output::TyreForce(w) => {
                let wheel = self.model.wheels[w];
                row[wheel.dof] = -wheel.tyre_stiffness_n_m;
                row[n + wheel.dof] = -wheel.tyre_damping_n_s_m;
                row[2 * n + w] = wheel.tyre_stiffness_n_m;
                row[2 * n + nw + w] = wheel.tyre_damping_n_s_m;
            }
        }
        Ok(row)
    }

    /// Drive the model from rest with `inputs[w][k]`, wheel w's elevation at sample k (m,
    /// relative to the static position: zero at k = 0 for a start in equilibrium), and give
    /// each output's series.
    ///
    /// # Errors
    /// `inputs` when there is not one series per wheel, all of one length; `outputs[i]` for an
    /// output naming a DOF or a wheel the model does not have.
    pub fn simulate(
        &self,
        inputs: &[Vec<f64>],
        outputs: &[Output],
    ) -> Result<Vec<Vec<f64>>, InvalidInput> {
        let nw = self.wheels;
        if inputs.len() != nw {
            return Err(InvalidInput::new(
                "inputs",
                inputs.len(),
                format!("must be one series per wheel ({nw})"),
            ));
        }
        let len = inputs[0].len();
        if let Some(w) = inputs.iter().position(|u| u.len() != len) {
            return Err(InvalidInput::new(
                format!("inputs[{w}]"),
                inputs[w].len(),
                format!("must hold {len} samples as the first"),
            ));
        }
        let rows = outputs
            .iter()
            .enumerate()
            .map(|(i, &o)| self.row(o, &format!("outputs[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let mut out = vec![Vec::with_capacity(len); outputs.len()];
        self.run(
            len,
            |k, u| {
                for (slot, series) in u.iter_mut().zip(inputs) {
                    *slot = series[k];
                }
            },
            |_, v| {
                for (series, row) in out.iter_mut().zip(&rows) {
                    series.push(dot(row, v));
                }
            },
        );
        Ok(out)
    }

    /// Drive the model from rest over `len` samples, `input(k, u)` writing each wheel's elevation
    /// at sample k into `u` (m, relative to the static position: zero at k = 0 for a start in
    /// equilibrium), and hand `sink(k, v)` the sample vector v = (q, q', u, u') at every sample,
    /// u' the slope of the step that ends there (zero at the first): an output is the dot product
    /// of its [`Discrete::row`] with v. Nothing is held but one step's vectors.
    pub fn run(
        &self,
        len: usize,
        mut input: impl FnMut(usize, &mut [f64]),
        mut sink: impl FnMut(usize, &[f64]),
    ) {
        let (ns, nw) = (2 * self.n, self.wheels);
        let mut stepper = Stepper::new(self);
        // v = [x; u_k; u'_k], the step's scratch [x; u_k; u_{k+1}].
        let mut v = vec![0.0; ns + 2 * nw];
        if len == 0 {
            return;
        }
        input(0, &mut v[ns..ns + nw]);
        for k in 0..len {
            sink(k, &v);
            if k + 1 == len {
                break;
            }
            input(k + 1, &mut stepper.next_input);
            {
                let (x, rest) = v.split_at_mut(ns);
                let (u, du) = rest.split_at_mut(nw);
                stepper.step(x, u);
                for ((u, du), next) in u.iter_mut().zip(du.iter_mut()).zip(&stepper.next_input) {
                    *du = (next - *u) / self.dt_s;
                    *u = *next;
                }
            }
        }
    }

    /// The states alone: x_k for k = 0..len (row k holds [q; q']), from rest; the bench's loop.
    ///
    /// # Panics
    /// When `inputs` is not one series per wheel, all of one length.
    pub fn states(&self, inputs: &[Vec<f64>]) -> Vec<f64> {
        let (ns, nw) = (2 * self.n, self.wheels);
        assert_eq!(inputs.len(), nw, "one input series per wheel");
        let len = inputs[0].len();
        let mut out = vec![0.0; ns * len];
        let mut stepper = Stepper::new(self);
        let mut u = vec![0.0; nw];
        for k in 1..len {
            for ((now, next), series) in u.iter_mut().zip(stepper.next_input.iter_mut()).zip(inputs)
            {
                *now = series[k - 1];
                *next = series[k];
            }
            let (done, rest) = out.split_at_mut(k * ns);
            let x = &mut rest[..ns];
            x.copy_from_slice(&done[(k - 1) * ns..]);
            stepper.step(x, &u);
        }
        out
    }
}

/// The dot product of a row with a sample vector.
#[inline]
pub fn dot(row: &[f64], v: &[f64]) -> f64 {
    row.iter().zip(v).map(|(a, b)| a * b).sum()
}

/// One step x <- Phi x + Gk u_k + Gn u_{k+1} on a dense column-major copy of [Phi | Gk | Gn]:
/// x' accumulates column j times the j-th entry of [x; u_k; u_{k+1}], so the inner loop runs
/// over the states (contiguous, vectorised). The state counts of the models the service has (the half-car's
/// 8, and 14 to 26 on 2 to 5 axles) get a loop of their own length the compiler unrolls;
/// nalgebra's general product allocates.
struct Stepper {
    ns: usize,
    /// Column-major [Phi | Gk | Gn]: column j at j ns .. (j + 1) ns.
    columns: Vec<f64>,
    next_input: Vec<f64>,
}

impl Stepper {
    fn new(d: &Discrete) -> Self {
        let (ns, nw) = (2 * d.n, d.wheels);
        let cols = ns + 2 * nw;
        let mut columns = vec![0.0; ns * cols];
        for i in 0..ns {
            for j in 0..ns {
                columns[j * ns + i] = d.phi[(i, j)];
            }
            for w in 0..nw {
                columns[(ns + w) * ns + i] = d.gamma_k[(i, w)];
                columns[(ns + nw + w) * ns + i] = d.gamma_next[(i, w)];
            }
        }
        Self {
            ns,
            columns,
            next_input: vec![0.0; nw],
        }
    }

    #[inline]
    fn step(&mut self, x: &mut [f64], u: &[f64]) {
        match self.ns {
            8 => self.step_fixed::<8, 12>(x, u),
            14 => self.step_fixed::<14, 22>(x, u),
            18 => self.step_fixed::<18, 30>(x, u),
            22 => self.step_fixed::<22, 38>(x, u),
            26 => self.step_fixed::<26, 46>(x, u),
            _ => self.step_any(x, u),
        }
    }

    /// NS states, C columns (NS + 2 wheels): two partial sums over the columns (even and odd
    /// j), so that a state's sum is a chain of C/2 dependent additions, not C (the step's
    /// latency bounds a simulation, each step needing the last), in registers.
    #[inline(always)]
    fn step_fixed<const NS: usize, const C: usize>(&self, x: &mut [f64], u: &[f64]) {
        let nw = (C - NS) / 2;
        if self.columns.len() != NS * C || u.len() != nw || x.len() != NS {
            return self.step_any(x, u);
        }
        let mut v = [0.0f64; C];
        v[..NS].copy_from_slice(x);
        v[NS..NS + nw].copy_from_slice(u);
        v[NS + nw..].copy_from_slice(&self.next_input);
        let col = |j: usize| -> &[f64; NS] {
            self.columns[j * NS..(j + 1) * NS]
                .try_into()
                .expect("a column of NS")
        };
        let (mut even, mut odd) = ([0.0f64; NS], [0.0f64; NS]);
        let mut j = 0;
        while j + 1 < C {
            let (c0, c1, s0, s1) = (col(j), col(j + 1), v[j], v[j + 1]);
            for i in 0..NS {
                even[i] += c0[i] * s0;
                odd[i] += c1[i] * s1;
            }
            j += 2;
        }
        if j < C {
            let (c0, s0) = (col(j), v[j]);
            for i in 0..NS {
                even[i] += c0[i] * s0;
            }
        }
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = even[i] + odd[i];
        }
    }

    fn step_any(&self, x: &mut [f64], u: &[f64]) {
        let ns = self.ns;
        let mut acc = vec![0.0f64; ns];
        let inputs = x.iter().chain(u).chain(&self.next_input);
        for (column, &s) in self.columns.chunks_exact(ns).zip(inputs) {
            for (a, c) in acc.iter_mut().zip(column) {
                *a += c * s;
            }
        }
        x.copy_from_slice(&acc);
    }
}

/// The elevation of `z` at position `p` (in samples), linear between samples, relative to the
/// first, and the first before the profile (a level lead-in).
#[inline]
pub fn elevation(z: &[f64], p: f64) -> f64 {
    if p <= 0.0 {
        return 0.0;
    }
    let i = p as usize;
    let f = p - i as f64;
    let now = z[i];
    let next = z[(i + 1).min(z.len() - 1)];
    now + f * (next - now) - z[0]
}

/// Each wheel's input from its track: `tracks[track[w]]` sampled every `dx_m` (m), taken
/// `delays_m[w]` behind the front axle (linear interpolation between samples; the first
/// elevation before the profile starts, a level lead-in), relative to the track's first
/// elevation, at every step of the front axle (one step per sample).
///
/// # Errors
/// `delays_m[w]` negative or not finite; `track[w]` naming no track; `tracks` empty or of
/// unequal lengths; `dx_m` not finite and positive.
pub fn wheel_inputs(
    tracks: &[&[f64]],
    dx_m: f64,
    track: &[usize],
    delays_m: &[f64],
) -> Result<Vec<Vec<f64>>, InvalidInput> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(InvalidInput::new(
            "dx_m",
            dx_m,
            "must be a finite number above zero",
        ));
    }
    let Some(first) = tracks.first() else {
        return Err(InvalidInput::new("tracks", "none", "must hold a track"));
    };
    let len = first.len();
    if len == 0 || tracks.iter().any(|t| t.len() != len) {
        return Err(InvalidInput::new(
            "tracks",
            len,
            "must be non-empty and of one length",
        ));
    }
    if track.len() != delays_m.len() {
        return Err(InvalidInput::new(
            "delays_m",
            delays_m.len(),
            "must be one per wheel, as track",
        ));
    }
    track
        .iter()
        .zip(delays_m)
        .enumerate()
        .map(|(w, (&t, &d))| {
            let Some(z) = tracks.get(t) else {
                return Err(InvalidInput::new(
                    format!("track[{w}]"),
                    t,
                    "names no track",
                ));
            };
            if !(d.is_finite() && d >= 0.0) {
                return Err(InvalidInput::new(
                    format!("delays_m[{w}]"),
                    d,
                    "must be a finite number, zero or more",
                ));
            }
            let shift = d / dx_m;
            Ok((0..len).map(|k| elevation(z, k as f64 - shift)).collect())
        })
        .collect()
}
