use crate::helpers::*;

/// The committed openapi/openapi.json is the document the code generates; regenerate it with
/// `cargo run -- openapi > openapi/openapi.json` (or run this test with RIDESPEC_WRITE_OPENAPI=1).
#[tokio::test]
async fn committed_openapi_matches_the_code() {
    let generated = ridespec::http::openapi().to_pretty_json().unwrap();
    let path = format!("{MANIFEST}/openapi/openapi.json");
    if std::env::var_os("RIDESPEC_WRITE_OPENAPI").is_some() {
        std::fs::create_dir_all(format!("{MANIFEST}/openapi")).unwrap();
        std::fs::write(&path, format!("{generated}\n")).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    let parse = |s: &str| serde_json::from_str::<serde_json::Value>(s).ok();
    assert!(
        parse(&committed).is_some() && parse(&committed) == parse(&generated),
        "openapi/openapi.json differs from the code: run `cargo run -- openapi > openapi/openapi.json`"
    );
    // The document served is the same one, OpenAPI 3.1.
    let served = spawn_app().get("/openapi.json").await.json();
    assert_eq!(Some(served.clone()), parse(&generated));
    assert!(served["openapi"].as_str().unwrap().starts_with("3.1"));
    for path in [
        "/v1/analyses",
        "/v1/vehicle/modes",
        "/v1/vehicle/response",
        "/v1/vehicle/presets",
        "/v1/iso8608/classes",
        "/healthz",
        "/readyz",
        "/metrics",
    ] {
        assert!(!served["paths"][path].is_null(), "{path} not documented");
    }
}

/// Every `$ref` of the document (committed and generated alike) points at something in it: a
/// dangling `#/components/schemas/X` makes validators refuse the document and client generators
/// stop there.
#[test]
fn openapi_has_no_dangling_ref() {
    fn refs<'a>(value: &'a serde_json::Value, out: &mut Vec<&'a str>) {
        match value {
            serde_json::Value::Object(map) => {
                for (key, v) in map {
                    match (key.as_str(), v) {
                        ("$ref", serde_json::Value::String(r)) => out.push(r),
                        _ => refs(v, out),
                    }
                }
            }
            serde_json::Value::Array(items) => items.iter().for_each(|v| refs(v, out)),
            _ => {}
        }
    }
    let generated = serde_json::to_value(ridespec::http::openapi()).unwrap();
    let committed: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{MANIFEST}/openapi/openapi.json")).unwrap(),
    )
    .unwrap();
    for doc in [&generated, &committed] {
        let mut found = Vec::new();
        refs(doc, &mut found);
        assert!(
            found.iter().any(|r| r.starts_with("#/components/schemas/")),
            "no schema reference found: the walk is broken"
        );
        let dangling: Vec<&str> = found
            .into_iter()
            .filter(|r| {
                // A local reference is a JSON pointer into the document (RFC 6901).
                r.strip_prefix('#')
                    .is_none_or(|pointer| doc.pointer(pointer).is_none())
            })
            .collect();
        assert!(dangling.is_empty(), "dangling $ref: {dangling:?}");
    }
}

#[test]
fn every_operation_id_is_unique() {
    // Client generators name their functions by operationId; two alike is an invalid document
    // (openapi-spec-validator refuses it).
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{MANIFEST}/openapi/openapi.json")).unwrap(),
    )
    .unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for (path, ops) in doc["paths"].as_object().unwrap() {
        for (method, op) in ops.as_object().unwrap() {
            if let Some(id) = op.get("operationId").and_then(|v| v.as_str()) {
                assert!(
                    seen.insert(id.to_string()),
                    "{method} {path}: operationId {id} used twice"
                );
            }
        }
    }
}
