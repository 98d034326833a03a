//! Measured data against the model: import a measurement set (a
//! folder with `manifest.toml` and CSV files), put it on the simulation's
//! clock, and compare channel by channel.
//!
//! - [`manifest`]: the manifest schema and its validation into a
//!   [`MeasurementSet`] (vehicle, course, speed, alignment, conditioning,
//!   channels); errors name the file, the field or column and the line.
//! - [`synthetic`]: SYNTHETIC sets made from a simulation with a known
//!   lag, gain error, noise and sample rate (tests and the example set).
//! - [`unit`](mod@unit): accepted units and their conversion to the model's units.
//! - [`record`]: one CSV channel, its time checks (monotonic, uniform,
//!   long enough); the time bounds it shares with the manifest live in a
//!   private `limits` module (re-exported as `manifest::MAX_TIME_S` and
//!   `manifest::MAX_DURATION_S`).
//! - [`compare`](mod@compare): resampling to the simulation's rate, offset removal,
//!   zero-phase band-pass, alignment by FFT cross-correlation or a given
//!   offset, and the comparison tables (Tables 7–12 layout, road loads).
//!
//! Inside, every value is in the model channel's unit: m/s² for
//! accelerations, rad/s for angular rates (the simulation's SI unit), N
//! for forces (strain through the calibration), m for displacements.

pub mod compare;
mod limits;
pub mod manifest;
pub mod record;
pub mod synthetic;
pub mod unit;

pub use compare::{
    ChannelComparison, Comparison, Lag, LoadComparison, MeasuredError, PathTransmissibility,
    compare,
};
pub use manifest::{Alignment, Conditioning, FieldRef, MANIFEST_FILE, MeasurementSet, load};
pub use record::Record;
pub use unit::Unit;
