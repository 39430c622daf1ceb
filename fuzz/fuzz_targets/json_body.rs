//! Arbitrary bytes as the JSON body of each POST resource, through the same calls the handlers make:
//! * `POST /v1/analyses`: `AnalysisInputs::from_json`, the request path of the handler and the
//!   CLI, then `analyze`;
//! * `ModesRequest` (`POST /v1/vehicle/modes`): the vehicle resolved, `modes::modes`;
//! * `ResponseRequest` (`POST /v1/vehicle/response`): vehicle and road resolved, `response::responses`.
//!
//! Asserted: no panic; a profile has at most the limit's samples per track, however it was
//! resampled; every number of every result finite (a rejection is an `InvalidInput`, or a
//! resampling over the limit, which is fine).

#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use ridespec::request::{
    parse_json, AnalysisInputs, ModesRequest, QueryOptions, ResponseRequest, VehicleSpec,
};
use ridespec::spectral::vehicle::modes;
use ridespec::spectral::response;

/// The fuzz service's sample limit, as the handler's `max_samples`.
const MAX_SAMPLES: usize = 20_000;

fn analysis(data: &[u8]) {
    let Ok(inputs) = AnalysisInputs::from_json(data, &QueryOptions::default(), MAX_SAMPLES) else {
        return;
    };
    // Irregular stations are resampled, never beyond the limit.
    assert!(
        inputs.profile.samples() <= MAX_SAMPLES,
        "{} samples per track",
        inputs.profile.samples()
    );
    if let Ok(report) = inputs.analyze() {
        if let Err(e) = common::check_report(&report) {
            panic!("non-finite analysis output: {e}");
        }
    }
}

fn modes(data: &[u8]) {
    let Ok(request) = parse_json::<ModesRequest>(data) else {
        return;
    };
    let Ok(vehicle) = VehicleSpec::resolve(request.vehicle.as_ref()) else {
        return;
    };
    if let Ok(modes) = modes::modes(&vehicle.system()) {
        if let Err(e) = common::check_modes(&modes) {
            panic!("non-finite modes for {vehicle:?}: {e}");
        }
    }
}

fn responses(data: &[u8]) {
    let Ok(request) = parse_json::<ResponseRequest>(data) else {
        return;
    };
    // As the handler: the request resolved (checked), then the core.
    let Ok(inputs) = request.resolve() else {
        return;
    };
    let Some(speeds) = &inputs.speeds else {
        return;
    };
    let out = response::responses(
        &inputs.vehicle,
        speeds,
        &inputs.grid,
        &inputs.road,
        &inputs.comfort,
    );
    let json = serde_json::to_value(&out).expect("responses serialise");
    if let Err(e) = common::check_responses(&out)
        .and_then(|()| common::check_json_nulls(&json, "", common::RESPONSES_NULLABLE))
    {
        panic!("non-finite response output: {e}");
    }
}

fuzz_target!(|data: &[u8]| {
    analysis(data);
    modes(data);
    responses(data);
});
