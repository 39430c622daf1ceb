//! The HTTP API, end to end: every endpoint and upload form through `oneshot`, the published
//! known answers through the API, a catalogue of bad inputs, a real socket, and the
//! binary as the container runs it (non-root, read-only root filesystem).

mod helpers;

mod axles;
mod batch;
mod charts;
mod comfort;
mod compression;
mod deploy;
mod docs_examples;
mod endpoints;
mod errors;
mod formats;
mod geo;
mod golden;
mod gzip;
mod known_answers;
mod one_path;
mod openapi;
mod readonly;
mod roughness;
mod socket;
mod tables;
mod time_domain;
mod uploads;
mod vibration;
