//! ridespec: road-profile PSD, ISO 8608 class, IRI and half-car ride response.
//!
//! [`spectral`] is the numerical core (pure, synchronous); [`formats`] reads uploads into a
//! profile; [`request`] turns any request form into the core's validated inputs; [`http`] is the
//! REST service that exposes them and [`cli`] the command line; [`close`] is the one closeness
//! check of the accuracy tests.

pub mod charts;
pub mod cli;
pub mod close;
pub mod formats;
pub mod geo;
pub mod http;
pub mod json_out;
pub mod output;
pub mod request;
pub mod spectral;
pub mod summary;
pub mod tables;
