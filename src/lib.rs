//! ridespec: road-profile PSD, ISO 8608 class, IRI and half-car ride response.
//!
//! [`spectral`] is the numerical core (pure, synchronous); [`formats`] reads uploads into a
//! profile; [`http`] is the REST service that exposes them.

pub mod cli;
pub mod config;
pub mod formats;
pub mod http;
pub mod request;
pub mod spectral;
