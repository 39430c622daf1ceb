//! Arbitrary bytes as a `POST /v1/vibration` body, through the one request path the handler and
//! the CLI call (`request::vibration::vibration`): byte 0 picks the form (bit 0: JSON or text)
//! and the text's query (bits 1-3: none, a sample rate of 10, 100, 250, 1000 or 40000 Hz, an
//! angular record, factors); the rest is the body.
//!
//! Asserted: no panic; an answer's every figure is finite or absent (a rejection is a
//! `RequestError`, which is fine).

#![no_main]

use libfuzzer_sys::fuzz_target;
use ridespec::request::vibration::{vibration, VibrationBody, VibrationQuery};

fn query(byte: u8) -> VibrationQuery {
    let rate = [None, Some(10.0), Some(100.0), Some(250.0), Some(1000.0), Some(40000.0), Some(1000.0), Some(500.0)];
    let pick = usize::from((byte >> 1) & 7);
    VibrationQuery {
        sample_rate_hz: rate[pick],
        angular: (pick == 6).then_some(true),
        factor_x: (pick == 7).then_some(1.4),
        ..VibrationQuery::default()
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&head, body)) = data.split_first() else {
        return;
    };
    let answer = if head & 1 == 0 {
        vibration(VibrationBody::Json(body), &VibrationQuery::default())
    } else {
        vibration(VibrationBody::Text(body), &query(head))
    };
    if let Ok(report) = answer {
        let json = serde_json::to_value(&report).expect("the report serialises");
        fn finite(v: &serde_json::Value, path: &str) {
            match v {
                serde_json::Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{path}"),
                serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| finite(x, &format!("{path}[{i}]"))),
                serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| {
                    // Only a zero record's crest factor and ratios may be null.
                    if x.is_null() {
                        assert!(matches!(k.as_str(), "crest_factor" | "mtvv" | "vdv"), "{path}.{k} is null");
                    }
                    finite(x, &format!("{path}.{k}"))
                }),
                _ => {}
            }
        }
        finite(&json, "");
    }
});
