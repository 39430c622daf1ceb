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
    use crate::spectral::kept::Kept;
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

    /// A kept model's spectra at a speed are the ones a new model computes, bit for bit, shared
    /// by every report at that speed; a model keeps [`KEPT_SPECTRA_POINTS`] / points speeds at
    /// most (the least recently asked go first), and none on a grid finer than that.
    #[test]
    fn kept_spectra_are_a_new_models_and_bounded() {
        use crate::spectral::comfort::Comfort;
        use crate::spectral::response::{responses_on, Road};
        use crate::spectral::ride::KEPT_SPECTRA_POINTS;
        use crate::spectral::vehicle::{preset, Model};
        let road = Road::iso_class("C").unwrap();
        let comfort = Comfort::default();
        for vehicle in [Model::default(), preset("eom-full-car").unwrap()] {
            let system = vehicle.system();
            let freqs: Vec<f64> = (1..=400).map(|i| 0.05 * f64::from(i)).collect();
            let kept = FrequencyModel::new(system.clone(), &freqs);
            let speeds = [25.6, 80.0, 120.0];
            let first = responses_on(&kept, &speeds, &road, &comfort);
            let again = responses_on(&kept, &speeds, &road, &comfort);
            let fresh = responses_on(
                &FrequencyModel::new(system, &freqs),
                &speeds,
                &road,
                &comfort,
            );
            for ((a, b), c) in first.iter().zip(&again).zip(&fresh) {
                assert!(Kept::same(&a.vertical_inertance, &b.vertical_inertance));
                assert!(Kept::same(&a.pitch_inertance, &b.pitch_inertance));
                assert!(Kept::same(&a.frequency_hz, &b.frequency_hz));
                for (x, y) in [
                    (&a.vertical_inertance, &c.vertical_inertance),
                    (&a.pitch_inertance, &c.pitch_inertance),
                ]
                .into_iter()
                .chain(a.roll_inertance.iter().zip(&c.roll_inertance))
                {
                    assert!(same_bits(
                        x.magnitude.iter().copied(),
                        y.magnitude.iter().copied()
                    ));
                    assert!(same_bits(
                        x.phase_deg.iter().copied(),
                        y.phase_deg.iter().copied()
                    ));
                }
                assert_eq!(a.roll_inertance.is_some(), vehicle.system().roll);
                assert_eq!(b, c, "the whole response, road figures and all");
                // The figures from kept factors, bit for bit.
                let bits = |r: &crate::spectral::response::SpeedResponse| {
                    let psd = |x: &Option<Vec<Option<f64>>>| {
                        x.iter()
                            .flatten()
                            .flatten()
                            .map(|v| v.to_bits())
                            .collect::<Vec<_>>()
                    };
                    (
                        r.vertical_acceleration_rms_m_s2.map(f64::to_bits),
                        r.pitch_acceleration_rms_rad_s2.map(f64::to_bits),
                        psd(&r.vertical_acceleration_psd),
                        psd(&r.pitch_acceleration_psd),
                        format!(
                            "{:?} {:?} {:?}",
                            r.comfort, r.tyre_load, r.suspension_travel_rms_m
                        ),
                    )
                };
                assert_eq!(bits(a), bits(c));
                assert_eq!(bits(b), bits(c));
            }
            assert_eq!(kept.kept_speeds(), speeds.len());
            // The half-car's road is one line (factors kept, one seat: the CG); the full car's
            // model road has a line per wheel track (the figures by its quadratic form).
            let one_line = vehicle.system().kind == crate::spectral::vehicle::Kind::HalfCar;
            let factors = if one_line { speeds.len() } else { 0 };
            assert_eq!(kept.kept_factors(), factors);
        }
        // The bound: 16 speeds on 400 points; the 17th pushes out the least recently asked.
        let system = HalfCar::default().system();
        let freqs: Vec<f64> = (1..=400).map(|i| 0.05 * f64::from(i)).collect();
        let model = FrequencyModel::new(system.clone(), &freqs);
        let share = KEPT_SPECTRA_POINTS / freqs.len();
        assert_eq!(share, 16);
        let speeds: Vec<f64> = (1..=share + 1).map(|i| 5.0 * i as f64).collect();
        let first = responses_on(&model, &speeds[..1], &road, &comfort);
        responses_on(&model, &speeds[1..], &road, &comfort);
        assert_eq!(model.kept_speeds(), share);
        let later = responses_on(&model, &speeds[..1], &road, &comfort);
        assert!(!Kept::same(
            &first[0].vertical_inertance,
            &later[0].vertical_inertance
        ));
        assert_eq!(first[0], later[0]);
        // A grid of more points than the budget keeps none.
        let fine: Vec<f64> = (1..=KEPT_SPECTRA_POINTS + 1)
            .map(|i| 1e-3 * i as f64)
            .collect();
        let model = FrequencyModel::new(system, &fine);
        let a = responses_on(&model, &[80.0], &Road::None, &comfort);
        let b = responses_on(&model, &[80.0], &Road::None, &comfort);
        assert_eq!(model.kept_speeds(), 0);
        assert!(!Kept::same(
            &a[0].vertical_inertance,
            &b[0].vertical_inertance
        ));
        assert_eq!(a, b);
    }

    /// The JSON of a report whose spectra are kept, with their text, is the report's JSON as
    /// serde_json writes it without the text: on the first answer and the ones after.
    #[test]
    fn a_report_with_kept_spectra_writes_the_same_bytes() {
        use crate::spectral::synthetic::iso_profile;
        use crate::spectral::vehicle::preset;
        use crate::spectral::{analyze, AnalysisOptions, Model, Profile, Units};
        let z = iso_profile(4000, 0.25, 64e-6, 2.0, 2011);
        let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
        for vehicle in [Model::default(), preset("eom-full-car").unwrap()] {
            for _ in 0..3 {
                let report = analyze(&profile, &vehicle, &AnalysisOptions::default()).unwrap();
                assert!(report.responses[0].vertical_inertance.magnitude.len() > 100);
                assert_eq!(
                    crate::json_out::to_vec(&report).unwrap(),
                    serde_json::to_vec(&report).unwrap()
                );
            }
            let report = analyze(&profile, &vehicle, &AnalysisOptions::default()).unwrap();
            assert!(report.responses[0].vertical_inertance.has_text());
            // On the profile's measured PSD (one line, under the full car too): the figures
            // of the kept model's kept factors are a new model's, bit for bit.
            let fresh = crate::spectral::response::responses(
                &vehicle,
                &Default::default(),
                &Default::default(),
                &crate::spectral::response::Road::Measured(&report.psd),
                &Default::default(),
            );
            assert_eq!(
                serde_json::to_vec(&fresh).unwrap(),
                serde_json::to_vec(&report.responses).unwrap()
            );
        }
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
