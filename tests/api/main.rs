//! The HTTP API, end to end: every endpoint and upload form through `oneshot`, the published
//! known answers through the API, a catalogue of bad inputs, and a real socket.

mod helpers;

mod endpoints;
mod errors;
mod known_answers;
mod openapi;
mod socket;
mod uploads;
