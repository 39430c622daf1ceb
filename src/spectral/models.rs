//! The frequency models of the last few (vehicle, grid) pairs analysed, and the modal tables of
//! the last few vehicles, kept: a service answers the same vehicle on the same grid request after
//! request (the default half-car on the default grid, a fleet's preset), and the model (one
//! complex LU per frequency) and the table (an eigendecomposition) are the same bits each time.
//! Kept only on an exact match of every number's bits, so a kept one gives exactly the answer a
//! new one would.

use super::recent::Recent;
use super::ride::FrequencyModel;
use super::vehicle::{modes, Mode, System, Wheel};
use super::InvalidInput;
use std::sync::Arc;

/// Models kept (the truck's, the largest, is about 350 KB).
pub const KEPT_MODELS: usize = 8;

static KEPT: Recent<FrequencyModel> = Recent::new(KEPT_MODELS);

/// The model of `system` on `freqs`: a kept one when the same bits were asked for before,
/// otherwise [`FrequencyModel::new`]'s (then kept).
pub fn frequency_model(system: System, freqs: &[f64]) -> Arc<FrequencyModel> {
    KEPT.get_or_make(
        |m| same_system(m.system(), &system) && same_bits(m.frequencies(), freqs.iter().copied()),
        || FrequencyModel::new(system.clone(), freqs),
    )
}

/// Modal tables kept (with their systems): the table was 0.23 M of the 13.5 M instructions of a
/// request of the load bench's profile.
pub const KEPT_TABLES: usize = 8;

static KEPT_MODES: Recent<(System, Vec<Mode>)> = Recent::new(KEPT_TABLES);

/// The modal table of `system` ([`modes::modes`]): a kept one when the same bits were asked for
/// before, otherwise a new one (then kept; a refusal is not).
///
/// # Errors
/// As [`modes::modes`].
pub fn modal_table(system: &System) -> Result<Vec<Mode>, InvalidInput> {
    let kept = KEPT_MODES.get_or_try_make(
        |(s, _)| same_system(s, system),
        || Ok((system.clone(), modes::modes(system)?)),
    )?;
    Ok(kept.1.clone())
}

fn same_bits(a: impl IntoIterator<Item = f64>, b: impl IntoIterator<Item = f64>) -> bool {
    let (mut a, mut b) = (a.into_iter(), b.into_iter());
    loop {
        match (a.next(), b.next()) {
            (None, None) => return true,
            (Some(x), Some(y)) if x.to_bits() == y.to_bits() => {}
            _ => return false,
        }
    }
}

/// Equal bit for bit (a -0.0 is not a 0.0), names included.
fn same_system(a: &System, b: &System) -> bool {
    let wheel = |a: &Wheel, b: &Wheel| {
        a.name == b.name
            && a.axle == b.axle
            && a.track == b.track
            && a.dof == b.dof
            && same_bits(
                [
                    a.x_m,
                    a.y_m,
                    a.behind_front_m,
                    a.tyre_stiffness_n_m,
                    a.tyre_damping_n_s_m,
                    a.static_load_n,
                ],
                [
                    b.x_m,
                    b.y_m,
                    b.behind_front_m,
                    b.tyre_stiffness_n_m,
                    b.tyre_damping_n_s_m,
                    b.static_load_n,
                ],
            )
            && a.travel.len() == b.travel.len()
            && a.travel
                .iter()
                .zip(&b.travel)
                .all(|(p, q)| p.0 == q.0 && p.1.to_bits() == q.1.to_bits())
    };
    a.kind == b.kind
        && a.dofs == b.dofs
        && a.roll == b.roll
        && a.wheelbase_m.to_bits() == b.wheelbase_m.to_bits()
        && same_bits(a.mass.iter().copied(), b.mass.iter().copied())
        && a.damping.shape() == b.damping.shape()
        && same_bits(a.damping.iter().copied(), b.damping.iter().copied())
        && a.stiffness.shape() == b.stiffness.shape()
        && same_bits(a.stiffness.iter().copied(), b.stiffness.iter().copied())
        && a.wheels.len() == b.wheels.len()
        && a.wheels.iter().zip(&b.wheels).all(|(p, q)| wheel(p, q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::vehicle::HalfCar;

    /// A kept model is the one asked for before; a system that differs in one bit (a -0.0
    /// for a 0.0) or a grid that differs in one frequency gets its own.
    #[test]
    fn a_model_is_kept_for_the_same_bits_only() {
        let system = HalfCar::default().system();
        let freqs: Vec<f64> = (1..=50).map(|i| 0.37 * f64::from(i)).collect();
        let a = frequency_model(system.clone(), &freqs);
        let b = frequency_model(system.clone(), &freqs);
        assert!(Arc::ptr_eq(&a, &b));
        let mut signed = system.clone();
        let zero = signed
            .damping
            .iter()
            .position(|&d| d == 0.0)
            .expect("a zero entry");
        signed.damping.as_mut_slice()[zero] = -0.0;
        assert_eq!(signed, system, "the two compare equal as numbers");
        assert!(!Arc::ptr_eq(&a, &frequency_model(signed, &freqs)));
        let mut other = freqs.clone();
        other[7] = f64::from_bits(other[7].to_bits() + 1);
        assert!(!Arc::ptr_eq(&a, &frequency_model(system.clone(), &other)));
    }

    /// A kept table is the one a new decomposition gives, for the system asked for: two systems
    /// asked for in turn (one stiffer spring) each get their own table.
    #[test]
    fn a_kept_modal_table_is_the_tables_of_its_own_system() {
        let soft = HalfCar::default().system();
        let mut stiff = soft.clone();
        let k = stiff
            .stiffness
            .iter()
            .position(|&v| v > 0.0)
            .expect("a positive stiffness");
        stiff.stiffness.as_mut_slice()[k] *= 1.5;
        for _ in 0..2 {
            for system in [&soft, &stiff] {
                assert_eq!(modal_table(system).unwrap(), modes::modes(system).unwrap());
            }
        }
        assert_ne!(modal_table(&soft).unwrap(), modal_table(&stiff).unwrap());
    }
}
