//! trackride: ride dynamics of tracked vehicles with torsion-bar suspension.
//!
//! The engine: vehicle files and their validation ([`vehicle`]), the 2N + 4
//! DOF linear model ([`model`]), static equilibrium ([`statics`]) and modal
//! analysis ([`modal`]). It never prints, exits or reads the environment.
//!
//! Coordinates (docs/model.md §1): body axes at the hull CG, x forward, y left,
//! z up; `q = [Z_h, θ, φ, Z_s, z_1 … z_2N]`. SI units throughout.

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop)]

pub mod comfort;
pub mod dof;
pub mod dsp;
pub mod elements;
pub mod input;
pub mod linalg;
pub mod loads;
pub mod measured;
pub mod metrics;
pub mod mobility;
pub mod modal;
pub mod model;
pub mod output;
pub mod paper;
pub mod physical;
pub mod sim;
pub mod statics;
pub mod study;
pub mod terrain;
pub mod transmissibility;
pub mod units;
pub mod user_error;
pub mod vehicle;

pub use input::InputError;
pub use model::Model;
pub use vehicle::{Vehicle, VehicleError};
