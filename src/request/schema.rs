//! Schemas written by hand, where a derive cannot say it: alternatives, bounds on array items.
//! Each bound is the core's constant, so the OpenAPI document states exactly what is checked.

use crate::spectral::response::{MAX_SPEEDS, MAX_SPEED_KMH, MIN_SPEED_KMH};
use crate::spectral::vehicle as halfcar;
use utoipa::openapi::schema::{
    AdditionalProperties, ArrayBuilder, ObjectBuilder, Schema, SchemaType, Type,
};
use utoipa::openapi::RefOr;

pub(crate) fn number(lo: f64, hi: f64) -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::Number)
        .format(Some(utoipa::openapi::SchemaFormat::KnownFormat(
            utoipa::openapi::KnownFormat::Double,
        )))
        .minimum(Some(lo))
        .maximum(Some(hi))
}

pub(crate) fn positive(hi: f64) -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::Number)
        .format(Some(utoipa::openapi::SchemaFormat::KnownFormat(
            utoipa::openapi::KnownFormat::Double,
        )))
        .exclusive_minimum(Some(0.0))
        .maximum(Some(hi))
}

pub(crate) fn array(
    items: impl Into<RefOr<Schema>>,
    min: usize,
    max: Option<usize>,
) -> ArrayBuilder {
    ArrayBuilder::new()
        .items(items.into())
        .min_items(Some(min))
        .max_items(max)
}

pub(crate) fn closed_object() -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::Object)
        .additional_properties(Some(AdditionalProperties::FreeForm(false)))
}

/// `speeds_kmh`: 1 to 16 speeds, each from 1 to 500 km/h.
pub(crate) fn speeds_schema() -> ArrayBuilder {
    array(number(MIN_SPEED_KMH, MAX_SPEED_KMH), 1, Some(MAX_SPEEDS)).description(Some(format!(
        "Speeds (km/h), 1 to {}, each from {MIN_SPEED_KMH} to {}.",
        MAX_SPEEDS, MAX_SPEED_KMH
    )))
}

pub(crate) fn optional_speeds_schema() -> ArrayBuilder {
    speeds_schema().schema_type(SchemaType::from_iter([Type::Array, Type::Null]))
}

/// A preset's name: one of `GET /v1/vehicle/presets`.
pub(crate) fn preset_name_schema() -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::String)
        .enum_values(Some(halfcar::presets().into_iter().map(|p| p.name)))
        .description(Some("A name from `GET /v1/vehicle/presets`."))
}

/// An ISO 8608 class letter (case does not matter).
pub(crate) fn iso_class_schema() -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::String)
        .enum_values(Some(["A", "B", "C", "D", "E", "F", "G", "H"]))
        .description(Some(
            "A class A-H (its geometric-mean G_d(n0), w = 2); lower case is accepted too.",
        ))
}
