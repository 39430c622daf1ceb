//! Speed sweeps: a row is the listed-speed response at the same speed, bit for bit; bad ranges
//! are refused by field; `analyze` gives the table only when asked.

use ridespec::close::assert_close;
use ridespec::spectral::comfort::Comfort;
use ridespec::spectral::response::{self, FrequencyGrid, Road, SpeedResponse, Speeds};
use ridespec::spectral::sweep::{self, SpeedRange, SweepRow, MAX_SWEEP_SPEEDS};
use ridespec::spectral::synthetic;
use ridespec::spectral::Model;
use ridespec::spectral::{analyze, AnalysisOptions, InvalidInput, Profile, Units};

fn range(from_kmh: f64, to_kmh: f64, step_kmh: f64) -> SpeedRange {
    SpeedRange::new(from_kmh, to_kmh, step_kmh).unwrap()
}

fn seat(seat_x_m: f64) -> Comfort {
    Comfort::new(seat_x_m).unwrap()
}

/// The listed response's figures as a row, to compare whole rows with `assert_eq!` (bit for bit).
fn row_of(r: &SpeedResponse) -> SweepRow {
    SweepRow {
        speed_kmh: r.speed_kmh,
        vertical_acceleration_rms_m_s2: r.vertical_acceleration_rms_m_s2,
        pitch_acceleration_rms_rad_s2: r.pitch_acceleration_rms_rad_s2,
        weighted_vertical_rms_m_s2: r.comfort.as_ref().map(|c| c.weighted_vertical_rms_m_s2),
        vibration_total_value_m_s2: r.comfort.as_ref().map(|c| c.vibration_total_value_m_s2),
        dlc_front: r.tyre_load.as_ref().map(|l| l.front().dlc),
        dlc_rear: r.tyre_load.as_ref().map(|l| l.rear().dlc),
        contact_loss_probability_front: r
            .tyre_load
            .as_ref()
            .map(|l| l.front().contact_loss_probability),
        contact_loss_probability_rear: r
            .tyre_load
            .as_ref()
            .map(|l| l.rear().contact_loss_probability),
        roll_acceleration_rms_rad_s2: None,
        wheels: None,
    }
}

#[test]
fn a_sweep_row_is_the_listed_speeds_figures_bit_for_bit() {
    let v = Model::default();
    let grid = FrequencyGrid::default();
    let road = Road::iso_class("C").unwrap();
    let comfort = seat(0.6);
    let rows = sweep::speed_sweep(&v, &range(20.0, 120.0, 5.0), &grid, &road, &comfort);
    assert_eq!(rows.len(), 21);
    let listed = Speeds::new(vec![25.0, 80.0, 120.0]).unwrap();
    let responses = response::responses(&v, &listed, &grid, &road, &comfort);
    for r in &responses {
        let row = rows
            .iter()
            .find(|row| row.speed_kmh == r.speed_kmh)
            .unwrap();
        assert_eq!(*row, row_of(r));
        assert!(row.weighted_vertical_rms_m_s2.is_some());
    }
}

#[test]
fn contact_loss_probability_is_in_0_1_and_rises_with_dlc_across_a_sweep() {
    // A rough road (class F) at 1 to 500 km/h spans DLCs from small to large on both axles.
    let rows = sweep::speed_sweep(
        &Model::default(),
        &range(1.0, 500.0, 1.0),
        &FrequencyGrid::default(),
        &Road::iso_class("F").unwrap(),
        &Comfort::default(),
    );
    assert_eq!(rows.len(), MAX_SWEEP_SPEEDS);
    let mut pairs: Vec<(f64, f64)> = rows
        .iter()
        .flat_map(|r| {
            [
                (
                    r.dlc_front.unwrap(),
                    r.contact_loss_probability_front.unwrap(),
                ),
                (
                    r.dlc_rear.unwrap(),
                    r.contact_loss_probability_rear.unwrap(),
                ),
            ]
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(pairs.iter().all(|&(_, p)| (0.0..=1.0).contains(&p)));
    assert!(pairs.windows(2).all(|w| w[1].1 >= w[0].1), "not monotone");
    assert!(
        pairs[0].1 < 1e-3 && pairs[pairs.len() - 1].1 > 0.1,
        "{:?}",
        (pairs[0], pairs[pairs.len() - 1])
    );
}

#[test]
fn bad_sweeps_are_refused_naming_the_field() {
    let field = |r: Result<SpeedRange, InvalidInput>| r.unwrap_err().field;
    assert_eq!(field(SpeedRange::new(20.0, 120.0, 0.0)), "speeds.step_kmh");
    assert_eq!(field(SpeedRange::new(120.0, 20.0, 5.0)), "speeds.to_kmh");
    assert_eq!(field(SpeedRange::new(1.0, 501.0, 1.0)), "speeds.to_kmh");
    let too_many = SpeedRange::new(1.0, 1.0 + MAX_SWEEP_SPEEDS as f64 * 0.5, 0.5);
    assert_eq!(field(too_many), "speeds");
    assert_eq!(Comfort::new(-150.0).unwrap_err().field, "comfort.seat_x_m");
}

fn profile() -> Profile {
    let z = synthetic::iso_profile(8_000, 0.25, 256e-6, 2.0, 7);
    Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap()
}

#[test]
fn analyze_gives_a_sweep_only_when_asked_and_its_rows_match_the_listed_speeds() {
    let (p, v) = (profile(), Model::default());
    let plain = analyze(&p, &v, &AnalysisOptions::default()).unwrap();
    assert!(plain.speed_sweep.is_none());
    let json = serde_json::to_value(&plain).unwrap();
    assert!(json.get("speed_sweep").is_none());
    assert!(plain.responses.iter().all(|r| r.comfort.is_some()));

    let options = AnalysisOptions {
        speeds: Some(Speeds::new(vec![40.0, 80.0]).unwrap()),
        speed_sweep: Some(range(20.0, 120.0, 10.0)),
        comfort: seat(-0.5),
        ..AnalysisOptions::default()
    };
    let report = analyze(&p, &v, &options).unwrap();
    let rows = report.speed_sweep.as_ref().unwrap();
    assert_eq!(rows.len(), 11);
    for r in &report.responses {
        let row = rows
            .iter()
            .find(|row| row.speed_kmh == r.speed_kmh)
            .unwrap();
        assert_eq!(*row, row_of(r));
        assert_eq!(r.comfort.as_ref().unwrap().seat_x_m, -0.5);
    }
    // The listed responses are those of the default analysis at the same speeds, but the seat.
    let at_80 = |rs: &[SpeedResponse]| rs.iter().find(|r| r.speed_kmh == 80.0).cloned().unwrap();
    let (a, b) = (at_80(&plain.responses), at_80(&report.responses));
    assert_eq!(
        a.vertical_acceleration_rms_m_s2,
        b.vertical_acceleration_rms_m_s2
    );
    assert_eq!(a.tyre_load, b.tyre_load);
    assert_close(
        "a_wtheta does not depend on the seat",
        b.comfort.as_ref().unwrap().weighted_pitch_rms_rad_s2,
        a.comfort.as_ref().unwrap().weighted_pitch_rms_rad_s2,
        0.0,
        0.0,
    );

    // A range alone: no listed speeds, no spectra.
    let only = AnalysisOptions {
        speeds: None,
        speed_sweep: Some(range(20.0, 120.0, 50.0)),
        ..AnalysisOptions::default()
    };
    let report = analyze(&p, &v, &only).unwrap();
    assert!(report.responses.is_empty());
    assert_eq!(report.speed_sweep.unwrap().len(), 3);
}
